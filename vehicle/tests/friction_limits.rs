//! Issue 3 check 5: friction limits.
//! - maximum quasi-steady lateral acceleration (slow steering ramp at 20 m/s, speed held) is
//!   0.9–1.05 μg at μ = 1, and about halves at μ = 0.5 (each within 0.9–1.05 μg, ratio 0.45–0.55);
//! - a drop of μ during a run (1 → 0.3 in a 0.5 g turn) acts at once: within 1 s the lateral
//!   acceleration is below 1.1·0.3 g, and every tyre's utilisation |F|/(μ Fz) stays below
//!   1.07 × its own pure-slip peak friction max(μx, μy) at its load (the MF's peak friction is
//!   above 1 at light loads, so utilisation can exceed 1);
//! - the MF combined-slip resultant √(Fx² + Fy²) never exceeds the larger pure-slip peak
//!   max(Dx, Dy) by more than 7 % over a (κ, α, Fz) grid.

mod common;
use common::*;
use vehicle::{G, ModelKind, Plant, PlantInputs, TyreParams};

/// Largest 0.5 s mean of a_y and largest tyre utilisation during a steering ramp of `rate`
/// deg/s over 30 s.
fn max_lateral_acceleration(mu: f64, rate_deg: f64) -> (f64, f64) {
    let v = 20.0;
    let p = params(ModelKind::TwoTrack, v);
    let mut plant = Plant::new(&p).unwrap();
    let mut hold = SpeedHold::new(v);
    let mut window = std::collections::VecDeque::new();
    let mut best: f64 = 0.0;
    let mut util: f64 = 0.0;
    run(
        &mut plant,
        3000,
        |t, o| PlantInputs {
            delta_cmd: (rate_deg * t).to_radians(),
            fx_cmd: hold.fx(&p, o),
            mu,
            grade: 0.0,
        },
        |o| {
            window.push_back(o.ay);
            if window.len() > 50 {
                window.pop_front();
            }
            best = best.max(window.iter().sum::<f64>() / window.len() as f64);
            util = util.max(o.util_max);
        },
    );
    (best, util)
}

#[test]
fn maximum_lateral_acceleration_scales_with_mu() {
    let (a1, u1) = max_lateral_acceleration(1.0, 0.5);
    let (a05, u05) = max_lateral_acceleration(0.5, 0.3);
    println!(
        "max a_y: mu = 1: {a1:.3} m/s^2 = {:.3} g; mu = 0.5: {a05:.3} m/s^2 = {:.3} mu g; ratio {:.3}",
        a1 / G,
        a05 / (0.5 * G),
        a05 / a1
    );
    println!("largest tyre utilisation during the ramps: {u1:.3} (mu = 1), {u05:.3} (mu = 0.5)");
    assert!((0.9..=1.05).contains(&(a1 / G)));
    assert!((0.9..=1.05).contains(&(a05 / (0.5 * G))));
    assert!((0.45..=0.55).contains(&(a05 / a1)));
}

#[test]
fn friction_drop_during_a_turn_limits_the_forces() {
    let v = 20.0;
    let p = params(ModelKind::TwoTrack, v);
    let mut plant = Plant::new(&p).unwrap();
    let mut hold = SpeedHold::new(v);
    let (mut ay_before, mut ay_after, mut util_after): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let mut util_margin: f64 = 0.0;
    run(
        &mut plant,
        600,
        |t, o| PlantInputs {
            delta_cmd: 0.04,
            fx_cmd: hold.fx(&p, o),
            mu: if t < 3.0 - 1e-9 { 1.0 } else { 0.3 },
            grade: 0.0,
        },
        |o| {
            if o.time <= 3.0 + 1e-9 {
                ay_before = o.ay;
            } else if o.time > 4.0 {
                ay_after = ay_after.max(o.ay.abs());
                util_after = util_after.max(o.util_max);
                for i in 0..4 {
                    let peak = p
                        .tyre
                        .peak_fx(o.fz[i], 1.0)
                        .max(p.tyre.peak_fy(o.fz[i], 1.0));
                    util_margin = util_margin.max(o.util[i] * o.fz[i] / peak);
                }
            }
            assert!(o.vx.is_finite() && o.r.is_finite());
        },
    );
    println!(
        "mu 1 -> 0.3 at 3 s: a_y {ay_before:.3} m/s^2 before, max |a_y| {ay_after:.3} m/s^2 = {:.3} mu g after 4 s; max utilisation {util_after:.3} = {util_margin:.3} x the tyre's own peak",
        ay_after / (0.3 * G)
    );
    assert!(ay_before > 0.45 * G);
    assert!(ay_after < 1.1 * 0.3 * G);
    assert!(util_margin <= 1.07);
}

#[test]
fn combined_slip_resultant_stays_near_the_pure_slip_peak() {
    let t = TyreParams::default();
    let mut worst: f64 = 0.0;
    let mut at = (0.0, 0.0, 0.0);
    for fz in [1000.0, 2500.0, 4000.0, 5500.0, 7000.0] {
        let lt = t.load_terms(fz);
        let peak = t.peak_fx(fz, 1.0).max(t.peak_fy(fz, 1.0));
        for i in -100..=100 {
            let kappa = i as f64 * 0.01;
            for j in -60..=60 {
                let tan_a = (j as f64 * 0.01).tan();
                let f = t.forces(&lt, kappa, tan_a, 1.0);
                let ratio = f.fx.hypot(f.fy) / peak;
                if ratio > worst {
                    worst = ratio;
                    at = (fz, kappa, j as f64 * 0.01);
                }
            }
        }
    }
    println!(
        "largest combined resultant / pure peak = {worst:.4} at Fz = {} N, kappa = {}, alpha = {} rad",
        at.0, at.1, at.2
    );
    assert!(worst <= 1.07);
}
