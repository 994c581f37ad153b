//! Whether syntheses of controller instances initialised at the same time on several threads run
//! in parallel: per round, two designs one after the other, then two on two threads, and the
//! ratio of the wall times (≈ 0.5 on two free cores when nothing serialises them, ≈ 1 when they
//! run one after the other, as clarabel's solves do behind the process-wide BLAS/LAPACK lock of
//! `control/src/lmi/blas.rs`).
//!
//! `cargo run --release -p control --example concurrent_synthesis [native|clarabel]
//! [lateral_design]` (defaults: `native`, 2 — the FMU's defaults). No reuse: every call solves.
use control::ControllerParams;
use control::design::{self, DesignOptions};
use control::lmi::LmiSolver;
use std::time::Instant;

const ROUNDS: usize = 5;

fn design_once(p: ControllerParams, opts: DesignOptions) -> f64 {
    let t = Instant::now();
    let d = design::build_with(p, control::path::dlc(), &opts).expect("the design succeeds");
    std::hint::black_box(&d);
    t.elapsed().as_secs_f64()
}

fn main() {
    let solver = match std::env::args().nth(1).as_deref() {
        Some("clarabel") => LmiSolver::Clarabel,
        _ => LmiSolver::Native,
    };
    let lateral_design: i32 = std::env::args()
        .nth(2)
        .and_then(|s| s.parse().ok())
        .unwrap_or(2);
    let opts = DesignOptions {
        lmi_solver: solver,
        reuse_synthesis: false,
        ..DesignOptions::default()
    };
    let p = ControllerParams {
        lateral_design,
        ..ControllerParams::default()
    };
    println!("solver {solver:?}, lateral_design {lateral_design}");
    println!("| round | two in sequence [s] | two on two threads [s] | ratio |");
    println!("|---|---|---|---|");
    for round in 1..=ROUNDS {
        let t = Instant::now();
        design_once(p, opts);
        design_once(p, opts);
        let sequence = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let a = std::thread::spawn(move || design_once(p, opts));
        let b = std::thread::spawn(move || design_once(p, opts));
        a.join().expect("thread a");
        b.join().expect("thread b");
        let threads = t.elapsed().as_secs_f64();
        println!(
            "| {round} | {sequence:.3} | {threads:.3} | {:.2} |",
            threads / sequence
        );
    }
}
