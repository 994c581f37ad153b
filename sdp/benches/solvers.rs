//! Native solver vs the clarabel backend on the pathfmu design LMIs (step 1 min γ², step 2 min
//! gain energy, controllers 1 and 2; the whole controller-1 synthesis = build + solve of both
//! steps) and on seeded random problems of a few sizes: criterion's statistics, then a table of
//! min/median wall time over alternating runs (native, clarabel, native, …) so that both see the
//! same machine load.
//!
//! Usage: `cargo bench -p sdp --bench solvers` (`-- --table-only` skips criterion;
//! `SDP_BENCH_RUNS=n` sets the alternating runs per row, default 30).
// `criterion_group!` generates an undocumented `pub fn`.
#![allow(missing_docs)]

#[path = "../tests/support/mod.rs"]
#[allow(unused_imports)]
mod support;

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group};
use sdp::{Backend, Problem, Settings, Solution};
use support::pathfmu::{self, Design, GAMMA_FACTOR_C1, GAMMA_FACTOR_C2, Step, TODAY_C1, TODAY_C2};
use support::{Rng, random::random_problem};

fn settings() -> Settings {
    Settings::with_tol(1e-7)
}

/// The whole synthesis with one backend: build step 1, solve, build step 2 at γ = f·γ*, solve.
fn synthesis(backend: Backend, design: &Design, factor: f64) -> (Solution, Solution) {
    let (p1, v1) = pathfmu::problem(design, Step::MinGamma);
    let s1 = backend.solve(&p1, &settings()).expect("step 1");
    let g = factor * s1.x[v1.s.index()].sqrt();
    let (p2, _) = pathfmu::problem(design, Step::MinGain { g2: g * g });
    let s2 = backend.solve(&p2, &settings()).expect("step 2");
    (s1, s2)
}

/// A benchmark row: a problem (or the synthesis) and what it is.
enum Case {
    Solve(String, Problem),
    Synthesis(String, Design, f64),
}

impl Case {
    fn name(&self) -> &str {
        match self {
            Self::Solve(n, _) | Self::Synthesis(n, _, _) => n,
        }
    }

    /// Runs once; returns (seconds, iterations, status name).
    fn run(&self, backend: Backend) -> (f64, u32, &'static str) {
        let t = Instant::now();
        let (it, st) = match self {
            Self::Solve(_, p) => {
                let s = backend.solve(black_box(p), &settings()).expect("solve");
                (s.iterations, s.status.name())
            }
            Self::Synthesis(_, d, f) => {
                let (a, b) = synthesis(backend, black_box(d), *f);
                (a.iterations + b.iterations, b.status.name())
            }
        };
        (t.elapsed().as_secs_f64(), it, st)
    }
}

fn cases() -> Vec<Case> {
    let c1 = Design::controller1();
    let c2 = Design::controller2();
    let g1 = TODAY_C1.1;
    let g2 = TODAY_C2.1;
    let mut v = vec![
        Case::Solve(
            "c1 step 1 (27 vars, 64×8² + 4²)".into(),
            pathfmu::problem(&c1, Step::MinGamma).0,
        ),
        Case::Solve(
            "c1 step 2 (27 vars, 64×8² + 4² + 4×5²)".into(),
            pathfmu::problem(&c1, Step::MinGain { g2: g1 * g1 }).0,
        ),
        Case::Solve(
            "c2 step 1 (27 vars, 16×8² + 4²)".into(),
            pathfmu::problem(&c2, Step::MinGamma).0,
        ),
        Case::Solve(
            "c2 step 2 (27 vars, 16×8² + 4² + 4×5²)".into(),
            pathfmu::problem(&c2, Step::MinGain { g2: g2 * g2 }).0,
        ),
        Case::Synthesis(
            "c1 synthesis (build + both steps)".into(),
            c1,
            GAMMA_FACTOR_C1,
        ),
        Case::Synthesis(
            "c2 synthesis (build + both steps)".into(),
            c2,
            GAMMA_FACTOR_C2,
        ),
    ];
    for (seed, m, k, n) in [
        (11, 10, 8, 4),
        (12, 40, 30, 8),
        (13, 100, 60, 12),
        (14, 60, 20, 30),
    ] {
        let p = random_problem(&mut Rng(seed), m, k, n);
        let dims: usize = p.blocks.iter().map(|b| b.dim()).sum();
        v.push(Case::Solve(
            format!("random m={m}, {k} blocks ≤ {n}² (Σn = {dims})"),
            p,
        ));
    }
    v
}

fn bench_criterion(c: &mut Criterion) {
    for case in cases() {
        for backend in [Backend::Native, Backend::Clarabel] {
            c.bench_function(&format!("{} / {}", case.name(), backend.name()), |b| {
                b.iter(|| case.run(backend))
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(std::time::Duration::from_secs(1))
        .measurement_time(std::time::Duration::from_secs(3));
    targets = bench_criterion
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            let model = s
                .lines()
                .find(|l| l.starts_with("model name"))?
                .split(':')
                .nth(1)?
                .trim()
                .to_string();
            let mhz = s
                .lines()
                .find(|l| l.starts_with("cpu MHz"))?
                .split(':')
                .nth(1)?
                .trim()
                .to_string();
            let cores = s.lines().filter(|l| l.starts_with("processor")).count();
            Some(format!("{model}, {cores} logical CPUs, {mhz} MHz"))
        })
        .unwrap_or_else(|| "unknown CPU".into())
}

fn min_median(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

fn table() {
    let runs: usize = std::env::var("SDP_BENCH_RUNS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(30);
    println!(
        "\nCPU: {}; load average: {}",
        cpu_model(),
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
    println!(
        "min / median wall time of {runs} alternating runs (native, clarabel, native, …), tol 1e-7\n"
    );
    println!(
        "| {:<44} | {:>10} | {:>10} | {:>12} | {:>12} | {:>13} | {:>11} |",
        "problem", "native min", "median", "clarabel min", "median", "ratio", "iterations"
    );
    println!(
        "|{}|{}|{}|{}|{}|{}|{}|",
        "-".repeat(46),
        "-".repeat(12),
        "-".repeat(12),
        "-".repeat(14),
        "-".repeat(14),
        "-".repeat(15),
        "-".repeat(13)
    );
    for case in cases() {
        let (mut tn, mut tc) = (Vec::new(), Vec::new());
        let (mut itn, mut itc) = (0, 0);
        let (mut stn, mut stc) = ("", "");
        for _ in 0..runs {
            let (t, it, st) = case.run(Backend::Native);
            tn.push(t);
            (itn, stn) = (it, st);
            let (t, it, st) = case.run(Backend::Clarabel);
            tc.push(t);
            (itc, stc) = (it, st);
        }
        let (nmin, nmed) = min_median(tn);
        let (cmin, cmed) = min_median(tc);
        let ms = |t: f64| format!("{:.2} ms", 1e3 * t);
        println!(
            "| {:<44} | {:>10} | {:>10} | {:>12} | {:>12} | {:>4.1}× / {:>4.1}× | {:>4} / {:<4} |",
            case.name(),
            ms(nmin),
            ms(nmed),
            ms(cmin),
            ms(cmed),
            cmin / nmin,
            cmed / nmed,
            itn,
            itc
        );
        if stn != "Solved" || !matches!(stc, "Solved" | "AlmostSolved") {
            println!("|   status: native {stn}, clarabel {stc}");
        }
    }
    println!(
        "\nratio = clarabel / native: of the minima / of the medians; iterations native / clarabel"
    );
}

fn main() {
    if !std::env::args().any(|a| a == "--table-only") {
        benches();
        Criterion::default().configure_from_args().final_summary();
    }
    table();
}
