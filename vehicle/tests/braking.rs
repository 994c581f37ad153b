//! Issue 3 check 4: straight braking from 100 km/h to standstill at μ = 1.
//!
//! Below the friction limit (demand 0.8 g) the stopping distance must be within 10 % of
//! v₀ (T_d + τ) + v₀²/(2a), a = F/m_eff (dead time T_d and lag τ of the force actuator; drag and
//! rolling resistance, ≈ 1 %, neglected). Above it (demand 1.5 g, no ABS) the wheels lock
//! (κ → −1) and the deceleration drops to the tyres' sliding friction, predicted from the MF at
//! κ = −1 with the braking load transfer; the measured mean deceleration must be within 5 %.

mod common;
use common::*;
use vehicle::{G, ModelKind, Plant, PlantInputs};

struct Stop {
    distance: f64,
    kappa_min: f64,
    omega_end: [f64; 4],
    mean_decel_20_to_5: f64,
}

fn stop(demand_g: f64) -> Stop {
    let v0 = 100.0 / 3.6;
    let p = params(ModelKind::TwoTrack, v0);
    let mut plant = Plant::new(&p).unwrap();
    let u = PlantInputs {
        fx_cmd: -demand_g * p.m * G,
        ..PlantInputs::default()
    };
    let mut kappa_min: f64 = 0.0;
    let (mut t20, mut t5) = (None, None);
    while plant.outputs().vx > 0.01 {
        plant.step(&u, H).unwrap();
        let o = plant.outputs();
        kappa_min = kappa_min.min(o.kappa[0]);
        if o.vx < 20.0 && t20.is_none() {
            t20 = Some(o.time);
        }
        if o.vx < 5.0 && t5.is_none() {
            t5 = Some(o.time);
        }
        assert!(o.time < 10.0, "did not stop");
    }
    let o = plant.outputs();
    Stop {
        distance: o.x,
        kappa_min,
        omega_end: o.omega,
        mean_decel_20_to_5: 15.0 / (t5.unwrap() - t20.unwrap()),
    }
}

#[test]
fn braking_distance_below_the_limit() {
    let p = params(ModelKind::TwoTrack, 0.0);
    let v0: f64 = 100.0 / 3.6;
    let demand = 0.8;
    let s = stop(demand);
    let m_eff = p.m + 4.0 * p.iw / (p.r_wheel * p.r_wheel);
    let a = demand * p.m * G / m_eff;
    let d_theory = v0 * (p.fx_delay + p.fx_tau) + v0 * v0 / (2.0 * a);
    let rel = s.distance / d_theory - 1.0;
    println!(
        "0.8 g demand: stopping distance {:.2} m, theory {d_theory:.2} m ({:+.2} %), min kappa {:.4}",
        s.distance,
        100.0 * rel,
        s.kappa_min
    );
    assert!(rel.abs() < 0.10);
    assert!(s.kappa_min > -0.1, "wheels must not lock at 0.8 g");
}

#[test]
fn wheels_lock_above_the_limit_and_slide_at_mf_sliding_friction() {
    let p = params(ModelKind::TwoTrack, 0.0);
    let s = stop(1.5);
    // Sliding deceleration: Σ|Fx(κ = −1)|/m with loads from the braking load transfer at
    // that deceleration (fixed-point iteration).
    let l = p.lf + p.lr;
    let n = p.m * G;
    let mut a = 0.8 * G;
    for _ in 0..50 {
        let shift = p.h_cg * p.m * a / l;
        let fzf = 0.5 * (n * p.lr / l + shift);
        let fzr = 0.5 * (n * p.lf / l - shift);
        let slide = |fz: f64| {
            let lt = p.tyre.load_terms(fz);
            -p.tyre.forces(&lt, -1.0, 0.0, 1.0).fx
        };
        a = 2.0 * (slide(fzf) + slide(fzr)) / p.m;
    }
    let rel = s.mean_decel_20_to_5 / a - 1.0;
    println!(
        "1.5 g demand: min kappa {:.3}, wheel speeds at stop {:?} rad/s, distance {:.2} m",
        s.kappa_min,
        s.omega_end.map(|w| (w * 1000.0).round() / 1000.0),
        s.distance
    );
    println!(
        "locked: mean deceleration 20 -> 5 m/s {:.3} m/s^2, MF sliding prediction {a:.3} m/s^2 ({:+.2} %)",
        s.mean_decel_20_to_5,
        100.0 * rel
    );
    assert!(
        s.kappa_min < -0.9,
        "wheels should lock, kappa_min = {}",
        s.kappa_min
    );
    assert!(rel.abs() < 0.05);
}
