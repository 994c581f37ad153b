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

#[test]
fn overrides_parse_like_the_python_runner_and_name_bad_sections() {
    use master::parse_set;
    assert_eq!(
        parse_set("plant.m=1500").unwrap(),
        ("plant.m".into(), toml::Value::Integer(1500))
    );
    assert_eq!(
        parse_set("road.mu = 0.5").unwrap(),
        ("road.mu".into(), toml::Value::Float(0.5))
    );
    assert_eq!(
        parse_set("controller.adapt_stiffness=false").unwrap().1,
        toml::Value::Boolean(false)
    );
    assert_eq!(
        parse_set("controller.path=a.csv").unwrap().1,
        toml::Value::String("a.csv".into())
    );
    assert!(
        parse_set("m=1500")
            .unwrap_err()
            .contains("section.key=value")
    );
    let text = "[scenario]\nduration = 1.0\n";
    let e = Scenario::from_toml_with(text, &[parse_set("vehicle.m=1").unwrap()]).unwrap_err();
    assert!(e.contains("section must be one of"), "{e}");
    let sc = Scenario::from_toml_with(
        text,
        &[
            parse_set("plant.m=1500").unwrap(),
            parse_set("road.mu=0.5").unwrap(),
        ],
    )
    .unwrap();
    assert_eq!(sc.plant["m"], StartValue::Integer(1500));
    assert_eq!(sc.mu, 0.5);
}

/// A batch through one session gives, run for run, the trajectory metrics of separate runs
/// with fresh libraries, reuses the controller's synthesis after the first run, and survives a
/// failing run in the middle.
#[test]
fn a_batch_in_one_session_equals_separate_runs_and_survives_a_bad_run() {
    use master::batch::{read_batch, run_one};
    let dir = std::env::temp_dir().join(format!("pathfmu-batch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = std::fs::canonicalize(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scripts/scenarios/dlc.toml"
    ))
    .unwrap();
    let file = dir.join("runs.toml");
    std::fs::write(
        &file,
        format!(
            "scenario = {:?}\nset = {{ \"scenario.duration\" = 3.0 }}\n\n\
             [[run]]\nname = \"light\"\nset = {{ \"plant.m\" = 1250.0 }}\n\n\
             [[run]]\nname = \"refused\"\nset = {{ \"plant.m\" = -5.0 }}\n\n\
             [[run]]\nname = \"heavy\"\nset = {{ \"plant.m\" = 1650.0, \"plant.tyre_lky\" = 0.75 }}\n",
            scenario.display().to_string()
        ),
    )
    .unwrap();
    let runs = read_batch(&file, &[]).unwrap();
    assert_eq!(runs.len(), 3);
    let mut session = master::Session::load(&fmu_dir()).unwrap();
    let rows: Vec<_> = runs.iter().map(|r| run_one(&mut session, r)).collect();
    assert_eq!(rows[0].status, "ok", "{}", rows[0].error);
    assert_eq!(rows[1].status, "error");
    assert!(rows[1].error.contains("fmi2"), "{}", rows[1].error);
    assert_eq!(rows[2].status, "ok", "{}", rows[2].error);
    assert_eq!(rows[0].steps, 300);
    assert_eq!(rows[2].synthesis_reused, 1.0); // same design, same loaded library
    // each ok row equals a run with freshly loaded FMUs, bit for bit
    for (row, run) in [(&rows[0], &runs[0]), (&rows[2], &runs[2])] {
        let mut fresh = master::Session::load(&fmu_dir()).unwrap();
        let alone = run_one(&mut fresh, run);
        assert_eq!(
            (
                alone.steps,
                alone.max_ey,
                alone.rms_ey,
                alone.max_epsi,
                alone.max_util
            ),
            (
                row.steps,
                row.max_ey,
                row.rms_ey,
                row.max_epsi,
                row.max_util
            ),
            "{}",
            row.name
        );
    }
    assert!(rows[0].max_ey != rows[2].max_ey); // the plant did change between runs
    std::fs::remove_dir_all(&dir).ok();
}
