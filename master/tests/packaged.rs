//! Loads the packaged `.fmu` files (`cargo xtask fmu` writes them; `scripts/test.sh` runs it
//! first) with the `fmi` crate's importer and simulates them.

use master::{Scenario, Slave, StartValue, run};
use std::path::PathBuf;

fn fmu_dir() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
        .join("fmu");
    assert!(
        dir.join("VehiclePlant.fmu").is_file() && dir.join("PathController.fmu").is_file(),
        "no packaged FMUs in {}: run `cargo xtask fmu` first",
        dir.display()
    );
    dir
}

#[test]
fn packaged_plant_matches_the_single_track_yaw_rate_gain() {
    let mut p = Slave::load(&fmu_dir().join("VehiclePlant.fmu"), "plant").expect("load");
    p.set("model", &StartValue::Integer(1)).unwrap();
    p.set("f_roll", &StartValue::Real(0.0)).unwrap();
    p.set("CdA", &StartValue::Real(0.0)).unwrap();
    let vr = p
        .vrs(&["delta_cmd", "Fx_cmd", "vx", "r", "delta", "vy"])
        .unwrap();
    p.begin(0.0, 20.0).unwrap();
    p.finish_init().unwrap();
    let (m, lf, lr, cf, cr) = (1412.0, 1.06, 1.85, 160_000.0, 103_500.0);
    let mut y = [0.0; 6];
    let h = 0.01;
    for k in 0..1500 {
        p.get_reals(&vr, &mut y).unwrap();
        let fx = 20_000.0 * (20.0 - y[2]) - m * y[3] * y[5];
        p.set_reals(&vr[..2], &[0.01, fx]).unwrap();
        p.do_step(k as f64 * h, h).unwrap();
    }
    p.get_reals(&vr, &mut y).unwrap();
    let (vx, r, d) = (y[2], y[3], y[4]);
    let l = lf + lr;
    let g = m * (cr * lr - cf * lf) / (cf * cr * l);
    let expected = vx / (l + g * vx * vx);
    assert!(
        (r / d / expected - 1.0).abs() < 2e-3,
        "r/delta {} vs eq. 6 {expected}",
        r / d
    );
}

#[test]
fn packaged_fmus_run_the_dlc_in_closed_loop() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scripts/scenarios/dlc.toml"
    ))
    .unwrap();
    let mut sc = Scenario::from_toml(&text).unwrap();
    sc.duration = 6.0;
    let t = run(
        &fmu_dir(),
        &sc,
        &["X", "Y", "psi", "vx", "vy", "r"],
        &["delta_cmd", "Fx_cmd", "e_y", "vx_ref"],
    )
    .unwrap();
    assert_eq!(t.rows.len(), 600);
    let ey = t.columns.iter().position(|c| c == "e_y").unwrap();
    let max_ey = t.rows.iter().map(|r| r[ey].abs()).fold(0.0, f64::max);
    assert!(max_ey < 1.0, "left the 1 m corridor: max |e_y| {max_ey}");
    let y = t.columns.iter().position(|c| c == "Y").unwrap();
    let max_y = t.rows.iter().map(|r| r[y]).fold(f64::MIN, f64::max);
    assert!(max_y > 2.0, "the lane change was driven: max Y {max_y}");
}
