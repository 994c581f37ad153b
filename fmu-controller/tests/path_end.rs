//! What PathController does past the end of its path (issue 14 item 4), through its C ABI in a
//! closed loop with `vehicle::Plant` (the two-track default plant, 0.01 s Gauss–Seidel steps,
//! as the in-repo masters couple them):
//! - `path_end_mode` = 1 (the default): every `fmi2DoStep` returns `fmi2OK`; `path_end` turns
//!   true and stays true; from the step after the one that first reports it, the speed
//!   reference is the closed-form stop on the end tangent
//!   (vx_ref = √(max(0, v_L² − 2 a d)), `control::PathController::set_stop_past_end`); the
//!   vehicle comes to rest near the distance v_L²/(2a) past the end, on the end tangent;
//! - `path_end_mode` = 2: the step after the one that reports `path_end` returns `fmi2Discard`
//!   with `fmi2Terminated` = true, as in the first release.

use fmi2::sys::*;
use fmi2::testing::Fmu;
use fmu_controller::*;
use vehicle::{Plant, PlantInputs, PlantParams};

type Ctrl = Fmu<ControllerModel>;

const H: f64 = 0.01;

/// One closed-loop sample per row.
struct Row {
    status: fmi2Status,
    path_end: bool,
    x: f64,
    y: f64,
    vx: f64,
    e_y: f64,
    e_psi: f64,
    vx_ref: f64,
    ax_ref: f64,
}

/// Runs the DLC for `seconds` with `controller` and `mode` (None: the default), stepping on
/// whatever the controller answers until it is not fmi2OK.
fn run(controller: i32, mode: Option<i32>, seconds: f64) -> (Ctrl, Vec<Row>) {
    let c = Ctrl::with("ctrl", false, None);
    assert_eq!(c.set_integer("controller", controller), 0);
    if let Some(m) = mode {
        assert_eq!(c.set_integer("path_end_mode", m), 0, "path_end_mode exists");
    }
    let mut plant = Plant::new(&PlantParams::default()).unwrap();
    plant.preset_inputs(&PlantInputs::default()).unwrap();
    let feed = |c: &Ctrl, p: &Plant| {
        let o = p.outputs();
        for (n, x) in [
            ("X", o.x),
            ("Y", o.y),
            ("psi", o.psi),
            ("vx", o.vx),
            ("vy", o.vy),
            ("r", o.r),
        ] {
            assert_eq!(c.set_real(n, x), 0);
        }
    };
    feed(&c, &plant);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    let end = c.vr("path_end");
    let mut rows = Vec::new();
    let n = (seconds / H).round() as usize;
    for k in 0..n {
        let t = k as f64 * H;
        feed(&c, &plant);
        let status = c.step(t, H);
        let path_end = c.get_booleans(&[end]).1[0] != 0;
        let o = plant.outputs();
        rows.push(Row {
            status,
            path_end,
            x: o.x,
            y: o.y,
            vx: o.vx,
            e_y: c.real("e_y"),
            e_psi: c.real("e_psi"),
            vx_ref: c.real("vx_ref"),
            ax_ref: c.real("ax_ref"),
        });
        if status != fmi2Status_fmi2OK {
            break;
        }
        let u = PlantInputs {
            delta_cmd: c.real("delta_cmd"),
            fx_cmd: c.real("Fx_cmd"),
            ..PlantInputs::default()
        };
        plant.step(&u, H).unwrap();
    }
    (c, rows)
}

/// The DLC's end point and end heading, and the profile's straight-line deceleration limit
/// (eq. 55 at zero curvature with the default parameters: min(ax_max, sf_ax sf_v² mu_est g)).
fn dlc_end() -> ((f64, f64), f64, f64) {
    let path = control::Path::from_spec("dlc").unwrap();
    let l = path.length();
    let p = path.project(1.0e9, 0.0);
    assert!(p.beyond_end && (p.s - l).abs() < 1e-9);
    let d = control::params::ControllerParams::default();
    let a = (d.sf_ax * d.sf_v * d.sf_v * d.mu_est * 9.81).min(d.ax_max);
    ((p.x, p.y), p.psi_d, a)
}

fn check_stop(controller: i32, mode: Option<i32>) {
    let (_c, rows) = run(controller, mode, 30.0);
    assert_eq!(rows.len(), 3000, "controller {controller}: every step ran");
    let bad: Vec<_> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.status != 0)
        .collect();
    assert!(
        bad.is_empty(),
        "controller {controller}: step {} status {}",
        bad[0].0,
        bad[0].1.status
    );
    let first = rows
        .iter()
        .position(|r| r.path_end)
        .expect("the end is reached");
    assert!(first < 1500, "controller {controller}: end at step {first}");
    assert!(
        rows[first..].iter().all(|r| r.path_end),
        "path_end stays true"
    );
    let ((ex, ey), psi_end, a) = dlc_end();
    let (tx, ty) = (psi_end.cos(), psi_end.sin());
    // v_L, the profile's speed at the end, from the first reference past the end.
    let along = |r: &Row| ((r.x - ex) * tx + (r.y - ey) * ty).max(0.0);
    let v_l = (rows[first + 1].vx_ref.powi(2) + 2.0 * a * along(&rows[first + 1])).sqrt();
    let mut d_prev = f64::NEG_INFINITY;
    for (k, r) in rows.iter().enumerate().skip(first + 1) {
        // The reference is the closed-form stop at the position measured for step k.
        let d = along(r);
        let v2 = v_l * v_l - 2.0 * a * d;
        let expected = if v2 > 0.0 { v2.sqrt() } else { 0.0 };
        assert!(
            (r.vx_ref - expected).abs() < 1e-6,
            "step {k}: vx_ref {} vs {expected}",
            r.vx_ref
        );
        assert_eq!(r.ax_ref, if v2 > 0.0 { -a } else { 0.0 }, "step {k}");
        assert!(
            d >= d_prev - 1e-9,
            "step {k}: the vehicle moves back ({d} < {d_prev})"
        );
        d_prev = d;
        assert!(
            r.e_y.abs() < 0.5,
            "controller {controller}, step {k}: e_y = {}",
            r.e_y
        );
        assert!(
            r.e_psi.abs() < 0.1,
            "controller {controller}, step {k}: e_psi = {}",
            r.e_psi
        );
    }
    let last = rows.last().unwrap();
    assert!(
        last.vx.abs() < 0.05,
        "controller {controller}: at rest, vx = {}",
        last.vx
    );
    let d_stop = (last.x - ex) * tx + (last.y - ey) * ty;
    let theory = v_l * v_l / (2.0 * a);
    assert!(
        (d_stop - theory).abs() < 0.1 * theory,
        "controller {controller}: stopped {d_stop:.2} m past the end, v_L^2/(2a) = {theory:.2} m"
    );
    eprintln!(
        "controller {controller}: end at step {first}, v_L = {v_l:.3} m/s, a = {a:.3} m/s2, stopped {d_stop:.2} m past the end (theory {theory:.2} m), |e_y| max {:.4} m",
        rows[first..]
            .iter()
            .map(|r| r.e_y.abs())
            .fold(0.0, f64::max)
    );
}

#[test]
fn by_default_the_vehicle_brakes_to_a_stop_on_the_end_tangent() {
    check_stop(3, None);
}

#[test]
fn mode_1_stops_with_the_integrated_controller_too() {
    check_stop(1, Some(1));
}

#[test]
fn mode_2_discards_the_step_after_the_end() {
    let (c, rows) = run(3, Some(2), 30.0);
    let first = rows
        .iter()
        .position(|r| r.path_end)
        .expect("the end is reached");
    assert_eq!(rows.len(), first + 2, "the step after the end is the last");
    assert!(rows[..=first].iter().all(|r| r.status == fmi2Status_fmi2OK));
    assert_eq!(rows[first + 1].status, fmi2Status_fmi2Discard);
    assert!(c.terminated(), "fmi2Terminated after the discard");
}

#[test]
fn mode_1_and_mode_2_agree_up_to_the_end() {
    let (_, stop) = run(3, Some(1), 30.0);
    let (_, discard) = run(3, Some(2), 30.0);
    let first = discard.iter().position(|r| r.path_end).unwrap();
    for k in 0..=first {
        let (a, b) = (&stop[k], &discard[k]);
        // The step that reports the end is today's too: what a runner that stops on `path_end`
        // records does not depend on the mode.
        for (x, y) in [
            (a.x, b.x),
            (a.y, b.y),
            (a.vx, b.vx),
            (a.vx_ref, b.vx_ref),
            (a.ax_ref, b.ax_ref),
            (a.e_y, b.e_y),
        ] {
            assert_eq!(x.to_bits(), y.to_bits(), "step {k}");
        }
    }
}
