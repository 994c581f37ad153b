//! Issue 3 check 9: in the linear range (small δ, μ = 1) the single-track model (`model = 1`,
//! Cf, Cr = the MF tyre's axle stiffness at static load, the defaults) and the two-track model
//! agree. Manoeuvre: 20 m/s, 0.5° road-wheel step at 0.5 s, speed held, both models with the
//! same actuators. Stated tolerance: steady yaw rate and lateral acceleration within 5 %
//! (the two-track's low-a_y understeer gradient is ≈ 9 % above the static-stiffness value, see
//! `steady_state_cornering`; with K vx² ≈ 0.09 L at 20 m/s that moves r by ≈ 1 %), and the
//! largest yaw-rate difference during the transient within 15 % of the steady value (tyre
//! relaxation delays the two-track response by ≈ σα/v ≈ 25 ms on a rise of ≈ 0.2 s).

mod common;
use common::*;
use vehicle::{ModelKind, Plant, PlantInputs, PlantOutputs};

fn response(model: ModelKind) -> Vec<PlantOutputs> {
    let v = 20.0;
    let p = params(model, v);
    let mut plant = Plant::new(&p).unwrap();
    let mut hold = SpeedHold::new(v);
    let mut out = vec![];
    run(
        &mut plant,
        300,
        |t, o| PlantInputs {
            delta_cmd: if t >= 0.5 - 1e-9 {
                0.5f64.to_radians()
            } else {
                0.0
            },
            fx_cmd: hold.fx(&p, o),
            mu: 1.0,
            grade: 0.0,
        },
        |o| out.push(*o),
    );
    out
}

#[test]
fn single_and_two_track_agree_in_the_linear_range() {
    let a = response(ModelKind::SingleTrack);
    let b = response(ModelKind::TwoTrack);
    let tail = |v: &[PlantOutputs], f: fn(&PlantOutputs) -> f64| {
        mean(&v.iter().filter(|o| o.time > 2.5).map(f).collect::<Vec<_>>())
    };
    let (r1, r2) = (tail(&a, |o| o.r), tail(&b, |o| o.r));
    let (ay1, ay2) = (tail(&a, |o| o.ay), tail(&b, |o| o.ay));
    let (b1, b2) = (tail(&a, |o| o.beta), tail(&b, |o| o.beta));
    let max_dr = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x.r - y.r).abs())
        .fold(0.0, f64::max);
    println!(
        "steady r: model 1 {r1:.5}, model 2 {r2:.5} rad/s ({:+.2} %); a_y {ay1:.4} / {ay2:.4} m/s^2 ({:+.2} %); beta {b1:.5} / {b2:.5} rad",
        100.0 * (r2 / r1 - 1.0),
        100.0 * (ay2 / ay1 - 1.0)
    );
    println!(
        "largest yaw-rate difference in the transient: {max_dr:.5} rad/s = {:.1} % of steady r",
        100.0 * max_dr / r1
    );
    assert!((r2 / r1 - 1.0).abs() < 0.05);
    assert!((ay2 / ay1 - 1.0).abs() < 0.05);
    assert!(max_dr < 0.15 * r1);
}
