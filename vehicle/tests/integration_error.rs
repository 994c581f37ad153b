//! Integration error of the two substep methods (`integrator` 1 = RK4, 2 = explicit midpoint) on
//! the demanding open-loop manoeuvre of `reference/manoeuvre.rs` (16 s: sine and lane-change
//! steering, a friction drop with locking brakes, full throttle, grade, a stop to standstill),
//! each model against the same plant integrated by RK4 with 0.1 ms substeps. The midpoint rule
//! is the default (issue 12: half the derivative evaluations); this is its accuracy study.
//!
//! Every substep grid here (1, 0.5, 0.1 ms) divides the 10 ms communication step and the 50 ms
//! dead times, and the actuator lags are discretised exactly per substep, so the runs differ in
//! the integration of the chassis, wheel, tyre and load-transfer states alone.
//!
//! What is pinned:
//! - the midpoint rule is second order on the whole plant: halving its substep divides its
//!   largest error by 3–5 (2² = 4 for a smooth solution; the braking phase's smooth sign
//!   functions and the stop keep it from being exact);
//! - at the default 1 ms its largest errors stay below what any closed-loop figure of the
//!   project resolves: 1 mm in position, 1e-4 rad in yaw, 1e-3 m/s in speed, 1e-3 rad/s in yaw
//!   rate (the leaderboard prints e_y to 0.1 mm and settles at 0.05 m);
//! - RK4 at 1 ms (`integrator` = 1) is closer to the fine reference than the midpoint rule in
//!   every state (what its extra evaluations buy; by 3–32× on model 2 and 1.7–3× on model 1,
//!   not 2⁴: the manoeuvre's locking brake and stop, and model 1's low-speed blend, are not
//!   smooth enough for RK4's order to show).
//!
//! Both models are held to the same order and bounds.
//!
//! `cargo test -p vehicle --release --test integration_error -- --nocapture` prints the table of
//! `docs/plant.md`, "Performance".

#[path = "reference/manoeuvre.rs"]
mod manoeuvre;

use vehicle::{Integrator, ModelKind, PlantOutputs, PlantParams};

/// Reads one output.
type Accessor = fn(&PlantOutputs) -> f64;

/// Names of the compared outputs and their accessors.
const STATES: [(&str, Accessor); 6] = [
    ("x [m]", |o| o.x),
    ("y [m]", |o| o.y),
    ("psi [rad]", |o| o.psi),
    ("vx [m/s]", |o| o.vx),
    ("vy [m/s]", |o| o.vy),
    ("r [rad/s]", |o| o.r),
];

fn trajectory(model: ModelKind, integrator: Integrator, dt_max: f64) -> Vec<[f64; 6]> {
    let p = PlantParams {
        model,
        integrator,
        dt_max,
        ..PlantParams::default()
    };
    let mut out = Vec::with_capacity(manoeuvre::STEPS);
    manoeuvre::run_with(&p, |_, o| {
        out.push(std::array::from_fn(|i| (STATES[i].1)(o)));
    });
    out
}

/// Largest absolute difference of each state over the run.
fn largest_error(run: &[[f64; 6]], reference: &[[f64; 6]]) -> [f64; 6] {
    assert_eq!(run.len(), reference.len());
    let mut e = [0.0f64; 6];
    for (a, b) in run.iter().zip(reference) {
        for i in 0..6 {
            e[i] = e[i].max((a[i] - b[i]).abs());
        }
    }
    e
}

/// Largest errors of RK4 at 1 ms, the midpoint rule at 1 ms and at 0.5 ms against RK4 at
/// 0.1 ms, for `model`; prints them as the table of `docs/plant.md`.
fn study(model: ModelKind, id: &str) -> ([f64; 6], [f64; 6], [f64; 6]) {
    let reference = trajectory(model, Integrator::Rk4, 1e-4);
    let rk4 = largest_error(&trajectory(model, Integrator::Rk4, 1e-3), &reference);
    let mid = largest_error(&trajectory(model, Integrator::Midpoint, 1e-3), &reference);
    let mid_half = largest_error(&trajectory(model, Integrator::Midpoint, 5e-4), &reference);
    println!(
        "largest |difference| to RK4 with 0.1 ms substeps over the 16 s manoeuvre, model {id}:"
    );
    println!("| output | RK4, 1 ms | midpoint, 1 ms | midpoint, 0.5 ms | ratio 1 ms / 0.5 ms |");
    println!("|---|---|---|---|---|");
    for i in 0..6 {
        println!(
            "| {} | {:.2e} | {:.2e} | {:.2e} | {:.2} |",
            STATES[i].0,
            rk4[i],
            mid[i],
            mid_half[i],
            mid[i] / mid_half[i]
        );
    }
    (rk4, mid, mid_half)
}

/// The pinned properties (module doc) of one model's study.
fn check(model: ModelKind, id: &str) {
    let (rk4, mid, mid_half) = study(model, id);
    for i in 0..6 {
        let ratio = mid[i] / mid_half[i];
        assert!(
            (3.0..=5.0).contains(&ratio),
            "model {id}, {}: halving the midpoint substep divides the error by {ratio}",
            STATES[i].0
        );
    }
    let bounds = [1e-3, 1e-3, 1e-4, 1e-3, 1e-3, 1e-3];
    for i in 0..6 {
        assert!(
            mid[i] <= bounds[i],
            "model {id}, {}: midpoint error {} above {}",
            STATES[i].0,
            mid[i],
            bounds[i]
        );
    }
    for i in 0..6 {
        assert!(
            rk4[i] < mid[i],
            "model {id}, {}: RK4 {} against midpoint {}",
            STATES[i].0,
            rk4[i],
            mid[i]
        );
    }
}

#[test]
fn midpoint_substeps_are_second_order_and_within_the_studies_resolution() {
    check(ModelKind::TwoTrack, "2");
}

#[test]
fn single_track_midpoint_substeps_are_second_order_and_within_the_studies_resolution() {
    check(ModelKind::SingleTrack, "1");
}
