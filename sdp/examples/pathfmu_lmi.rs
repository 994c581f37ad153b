//! The pathfmu design LMIs (step 1: min γ², step 2: min gain energy at γ = f·γ*) of
//! controllers 1 and 2, solved by both backends; prints γ*, γ, K_1..K_4, status, iterations and
//! the solve times of one run each, then step 2 at today's γ (the same problem for both
//! backends) and the largest gain differences against each other and today's synthesis.
//!
//! Usage: `cargo run --release -p sdp --example pathfmu_lmi`

#[path = "../tests/support/pathfmu.rs"]
mod pathfmu;

use std::time::Instant;

use pathfmu::{Design, GAMMA_FACTOR_C1, GAMMA_FACTOR_C2, Step, TODAY_C1, TODAY_C2, gains, problem};
use sdp::{Backend, Settings};

fn main() {
    let settings = Settings::with_tol(1e-7);
    for (name, design, f, today) in [
        (
            "controller 1",
            Design::controller1(),
            GAMMA_FACTOR_C1,
            TODAY_C1,
        ),
        (
            "controller 2",
            Design::controller2(),
            GAMMA_FACTOR_C2,
            TODAY_C2,
        ),
    ] {
        for backend in [Backend::Native, Backend::Clarabel] {
            let (p1, v1) = problem(&design, Step::MinGamma);
            let t0 = Instant::now();
            let s1 = backend.solve(&p1, &settings).expect("step 1");
            let t1 = t0.elapsed().as_secs_f64();
            let gamma_star = s1.x[v1.s.index()].sqrt();
            let gamma = f * gamma_star;
            let (p2, v2) = problem(&design, Step::MinGain { g2: gamma * gamma });
            let t0 = Instant::now();
            let s2 = backend.solve(&p2, &settings).expect("step 2");
            let t2 = t0.elapsed().as_secs_f64();
            println!(
                "{name} {:8}: step 1 {} in {} it, {:.2} ms: γ* = {gamma_star:.10}; step 2 {} in {} it, {:.2} ms: γ = {gamma:.10}",
                backend.name(),
                s1.status,
                s1.iterations,
                1e3 * t1,
                s2.status,
                s2.iterations,
                1e3 * t2
            );
            if s2.status.is_usable() {
                for k in gains(&design, &v2, &s2.x) {
                    println!(
                        "    K = [{:+.10e}, {:+.10e}, {:+.10e}, {:+.10e}]",
                        k[0], k[1], k[2], k[3]
                    );
                }
            }
        }
        let (p2, v2) = problem(
            &design,
            Step::MinGain {
                g2: today.1 * today.1,
            },
        );
        let kn = gains(
            &design,
            &v2,
            &Backend::Native.solve(&p2, &settings).expect("native").x,
        );
        let kc = gains(
            &design,
            &v2,
            &Backend::Clarabel.solve(&p2, &settings).expect("clarabel").x,
        );
        let diff = |a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]| {
            a.iter()
                .flatten()
                .zip(b.iter().flatten())
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        println!(
            "{name}, step 2 at today's γ = {:.10}: max |K_native − K_clarabel| = {:.2e}, max |K_native − K_today| = {:.2e}, max |K_clarabel − K_today| = {:.2e}; γ* today {:.10}",
            today.1,
            diff(&kn, &kc),
            diff(&kn, &today.2),
            diff(&kc, &today.2),
            today.0
        );
    }
}
