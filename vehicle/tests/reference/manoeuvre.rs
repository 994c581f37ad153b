//! A demanding open-loop manoeuvre for regression runs of either model, 16 s at 10 ms steps.
//!
//! Phases: straight acceleration; sine steer; a double-lane-change-like steer with throttle;
//! a friction drop to μ = 0.6 with a locking brake and steering; μ = 0.9 with full throttle
//! and a ramped steer; an uphill grade with a 1 Hz sine steer; a hard stop to standstill on
//! the grade (low-speed tyre damping, brake and rolling-resistance smooth signs).
// Included by several tests (`#[path]`); each uses part of it.
#![allow(dead_code)]

use std::f64::consts::PI;
use vehicle::{ModelKind, Plant, PlantInputs, PlantOutputs, PlantParams};

/// Communication step [s].
pub const H: f64 = 0.01;
/// Number of steps (16 s).
pub const STEPS: usize = 1600;

/// Open-loop inputs at time `t` [s].
pub fn inputs(t: f64) -> PlantInputs {
    let (delta_cmd, fx_cmd, mu, grade) = if t < 1.0 {
        (0.0, 800.0, 1.0, 0.0)
    } else if t < 3.0 {
        (0.06 * (PI * (t - 1.0)).sin(), 800.0, 1.0, 0.0)
    } else if t < 5.0 {
        (0.08 * (2.0 * PI * (t - 3.0)).sin(), 1500.0, 1.0, 0.0)
    } else if t < 7.0 {
        (0.03 * (2.0 * PI * (t - 5.0)).sin(), -12_000.0, 0.6, 0.0)
    } else if t < 9.0 {
        (0.1 * ((t - 7.0) / 0.5).min(1.0), 3000.0, 0.9, 0.0)
    } else if t < 12.0 {
        (0.05 * (2.0 * PI * (t - 9.0)).sin(), 500.0, 0.9, 0.04)
    } else {
        (0.02, -8000.0, 0.9, 0.04)
    };
    PlantInputs {
        delta_cmd,
        fx_cmd,
        mu,
        grade,
    }
}

/// Names of the values [`row`] returns, in order.
pub fn columns() -> Vec<String> {
    let mut c: Vec<String> = [
        "time", "x", "y", "psi", "vx", "vy", "r", "ax", "ay", "delta", "beta",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    for name in ["fz", "kappa", "alpha", "util"] {
        for w in ["fl", "fr", "rl", "rr"] {
            c.push(format!("{name}_{w}"));
        }
    }
    c.push("util_max".into());
    for w in ["fl", "fr", "rl", "rr"] {
        c.push(format!("omega_{w}"));
    }
    c.push("fx_actual".into());
    c
}

/// Every output of `o` as one row (order of [`columns`]).
pub fn row(o: &PlantOutputs) -> Vec<f64> {
    let mut v = vec![
        o.time, o.x, o.y, o.psi, o.vx, o.vy, o.r, o.ax, o.ay, o.delta, o.beta,
    ];
    for a in [o.fz, o.kappa, o.alpha, o.util] {
        v.extend_from_slice(&a);
    }
    v.push(o.util_max);
    v.extend_from_slice(&o.omega);
    v.push(o.fx_actual);
    v
}

/// Runs the manoeuvre from 25 m/s with default parameters and `model`; calls `each` with the
/// step number (1-based) and the outputs after every step.
pub fn run(model: ModelKind, each: impl FnMut(usize, &PlantOutputs)) {
    run_with(
        &PlantParams {
            model,
            ..PlantParams::default()
        },
        each,
    );
}

/// [`run`] with other parameters `base` (its `vx0` is replaced by the manoeuvre's 25 m/s).
pub fn run_with(base: &PlantParams, mut each: impl FnMut(usize, &PlantOutputs)) {
    let p = PlantParams { vx0: 25.0, ..*base };
    let mut plant = Plant::new(&p).expect("valid parameters");
    for k in 0..STEPS {
        let t = k as f64 * H;
        plant.step(&inputs(t), H).expect("step");
        each(k + 1, &plant.outputs());
    }
}
