//! Thread CPU time per step of the plant (models 1 and 2) and of the controllers 1–5, for
//! `pathfmu bench` (rows 4 and 5 of its table, docs/performance.md).
//!
//! ```text
//! cargo run --release -p control --example step_cost -- ROUNDS PLANT_STEPS
//! ```
//!
//! Prints one line `sample NAME CPU_US WALL_US` per variant and round: the µs per step of this
//! thread's CPU time (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, which excludes waiting for a
//! core) and of wall time. The variants alternate within a round, their order reversed every other round.
//! Plant: `PLANT_STEPS` 10 ms steps (default parameters: 1 ms explicit midpoint substeps; model
//! 2 also with classical RK4 substeps, `integrator` = 1) of a plant in a steady turn (the setup of vehicle's
//! `benches/step.rs`). Controllers: one pass along the `dlc` path
//! of `benches/controller.rs` (999 timed steps after a reset and one untimed first step;
//! controllers 1 and 2 with fixed test gains, 5 with its default blocked QP).

use std::hint::black_box;
use std::time::Instant;

use control::{Measurement, PathController};
use vehicle::{Integrator, ModelKind, Plant};

#[path = "../../vehicle/benches/support/mod.rs"]
mod plant_support;
#[path = "../tests/support/mod.rs"]
mod support;

/// What one variant steps.
enum Subject {
    Plant(Box<Plant>, usize),
    Controller(Box<PathController>, Vec<Measurement>),
}

impl Subject {
    /// Steps taken and (CPU, wall) seconds of one timed pass.
    fn pass(&mut self) -> (usize, f64, f64) {
        let clock = || {
            let cpu = plant_support::thread_cpu_ns().expect("thread CPU clock");
            (cpu as f64 * 1e-9, Instant::now())
        };
        match self {
            Subject::Plant(plant, n) => {
                let u = plant_support::inputs();
                let (c0, w0) = clock();
                for _ in 0..*n {
                    plant.step(black_box(&u), black_box(0.01)).expect("step");
                    black_box(plant.outputs().r);
                }
                let (c1, _) = clock();
                (*n, c1 - c0, w0.elapsed().as_secs_f64())
            }
            Subject::Controller(ctrl, meas) => {
                ctrl.reset();
                ctrl.step(&meas[0], 0.01).expect("step");
                let (c0, w0) = clock();
                for m in &meas[1..] {
                    black_box(ctrl.step(black_box(m), 0.01).expect("step"));
                }
                let (c1, _) = clock();
                (meas.len() - 1, c1 - c0, w0.elapsed().as_secs_f64())
            }
        }
    }
}

fn main() {
    let args: Vec<usize> = std::env::args()
        .skip(1)
        .map(|a| a.parse().unwrap_or(0))
        .collect();
    let (rounds, plant_steps) = match args[..] {
        [r, n] if r >= 1 && n >= 1 => (r, n),
        _ => {
            eprintln!("usage: step_cost ROUNDS PLANT_STEPS (whole numbers >= 1)");
            std::process::exit(2);
        }
    };
    if plant_support::thread_cpu_ns().is_none() {
        eprintln!("step_cost: the thread CPU clock is not available");
        std::process::exit(1);
    }
    let mut subjects: Vec<(String, Subject)> = [
        (
            "plant_model_1",
            ModelKind::SingleTrack,
            Integrator::default(),
        ),
        ("plant_model_2", ModelKind::TwoTrack, Integrator::default()),
        ("plant_model_2_rk4", ModelKind::TwoTrack, Integrator::Rk4),
    ]
    .into_iter()
    .map(|(name, model, integrator)| {
        let plant = plant_support::warm_plant_with(model, integrator);
        (
            name.to_string(),
            Subject::Plant(Box::new(plant), plant_steps),
        )
    })
    .chain((1..=5).map(|kind| {
        let (ctrl, meas) = support::dlc_setup(kind, 1000);
        (
            format!("controller_{kind}"),
            Subject::Controller(Box::new(ctrl), meas),
        )
    }))
    .collect();
    for round in 0..rounds {
        let order: Vec<usize> = if round % 2 == 0 {
            (0..subjects.len()).collect()
        } else {
            (0..subjects.len()).rev().collect()
        };
        for i in order {
            let (name, subject) = &mut subjects[i];
            let (n, cpu, wall) = subject.pass();
            let us = |s: f64| s * 1e6 / n as f64;
            println!("sample {name} {:.4} {:.4}", us(cpu), us(wall));
        }
    }
}
