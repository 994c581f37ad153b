//! Issue 3 check 2: step steer, 2° road-wheel command at 25 m/s (speed held).
//!
//! Yaw-rate rise time (10 → 90 % of the steady value, counted from the command step, so it
//! includes the 0.05 s dead time and 0.10 s lag of the steering actuator) must lie in 0.2–0.4 s,
//! the overshoot must be plausible for an understeering car (< 15 %), and the steady yaw rate
//! must be within 5 % of the steady-state prediction. The linear prediction r = vx δ/(L + K vx²)
//! (paper eq. 6) is printed too; at a_y ≈ 6 m/s² it is outside the linear range, so the
//! prediction used is the algebraic steady state of the same tyre and load-transfer laws
//! (`common::steady_state`, no time integration).

mod common;
use common::*;
use vehicle::{ModelKind, Plant, PlantInputs};

#[test]
fn step_steer_rise_time_overshoot_and_steady_yaw_rate() {
    let v = 25.0;
    let delta = 2f64.to_radians();
    let t_step = 0.5;
    let p = params(ModelKind::TwoTrack, v);
    let mut plant = Plant::new(&p).unwrap();
    let mut hold = SpeedHold::new(v);
    let mut trace: Vec<(f64, f64)> = vec![];
    run(
        &mut plant,
        450,
        |t, o| PlantInputs {
            delta_cmd: if t >= t_step - 1e-9 { delta } else { 0.0 },
            fx_cmd: hold.fx(&p, o),
            mu: 1.0,
            grade: 0.0,
        },
        |o| trace.push((o.time, o.r)),
    );
    let r_ss = mean(
        &trace
            .iter()
            .filter(|x| x.0 > 4.0)
            .map(|x| x.1)
            .collect::<Vec<_>>(),
    );
    let r_peak = trace.iter().map(|x| x.1).fold(f64::MIN, f64::max);
    let t_at = |frac: f64| trace.iter().find(|x| x.1 >= frac * r_ss).unwrap().0 - t_step;
    let (t10, t50, t90) = (t_at(0.1), t_at(0.5), t_at(0.9));
    let rise = t90 - t10;
    let overshoot = r_peak / r_ss - 1.0;
    let (_, r_pred) = steady_state(&p, v, delta, 1.0);
    let (cf, cr) = static_axle_stiffness(&p);
    let k = understeer_gradient(&p, cf, cr);
    let r_lin = v * delta / (p.lf + p.lr + k * v * v);
    println!("t10 = {t10:.3} s, t50 = {t50:.3} s, t90 = {t90:.3} s after the command");
    println!(
        "rise time 10-90 % = {rise:.3} s, overshoot = {:.1} %",
        100.0 * overshoot
    );
    println!(
        "r_ss = {r_ss:.5} rad/s, steady-state prediction {r_pred:.5} ({:+.2} %), linear eq. 6 {r_lin:.5} ({:+.1} %)",
        100.0 * (r_ss / r_pred - 1.0),
        100.0 * (r_ss / r_lin - 1.0)
    );
    assert!((0.2..=0.4).contains(&rise), "rise time {rise}");
    assert!((0.0..0.15).contains(&overshoot), "overshoot {overshoot}");
    assert!((r_ss / r_pred - 1.0).abs() < 0.05, "{r_ss} vs {r_pred}");
}
