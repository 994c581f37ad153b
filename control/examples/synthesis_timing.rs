//! Wall time of the FMU's syntheses, solve and verification, in alternating rounds: the paper's
//! design of controllers 1 and 2 with the native solver (`lateral_design` 1, `lmi_solver` 2; the
//! time includes its verification) and the default actuator-aware design of controller 1
//! (`lateral_design` 2: solve, then verification = total − solve). Prints min / median over the
//! rounds and γ*, γ and the gains in full precision (to compare two builds).
//!
//! `cargo run --release -p control --example synthesis_timing [rounds] [paper|aware]` (default 11
//! rounds, both designs).
//! No reuse: every call solves.
use control::ControllerParams;
use control::design::{self, DesignOptions};
use control::lmi::LmiSolver;
use control::params::ControllerKind;
use std::time::Instant;

fn stats(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[0], v[v.len() / 2])
}

fn main() {
    let rounds: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(11);
    let only = std::env::args().nth(2);
    let (run_paper, run_aware) = match only.as_deref() {
        Some("paper") => (true, false),
        Some("aware") => (false, true),
        _ => (true, true),
    };
    let opts = DesignOptions {
        lmi_solver: LmiSolver::Native,
        reuse_synthesis: false,
        ..DesignOptions::default()
    };
    let paper = |controller| ControllerParams {
        controller,
        lateral_design: 1,
        ..ControllerParams::default()
    };
    let aware = ControllerParams::default();
    let (mut t1, mut t2, mut ta, mut ts) = (vec![], vec![], vec![], vec![]);
    let mut last = None;
    for _ in 0..rounds {
        for (c, t) in [(1, &mut t1), (2, &mut t2)] {
            if !run_paper {
                continue;
            }
            let t0 = Instant::now();
            let r = design::synthesis(&paper(c), &opts).expect("paper synthesis");
            t.push(t0.elapsed().as_secs_f64());
            if c == 1 {
                last = r;
            }
        }
        if !run_aware {
            continue;
        }
        let t0 = Instant::now();
        let rep = design::aware_synthesis(&aware, ControllerKind::Integrated).expect("aware");
        ta.push(t0.elapsed().as_secs_f64());
        ts.push(rep.solution.solve_time_s);
        if ta.len() == rounds {
            let s = &rep.solution;
            println!(
                "aware: gamma* = {:.12e}, gamma = {:.12e}, {} iterations",
                s.gamma_star, s.gamma, s.iterations
            );
            for k in &s.gains.k {
                println!("  K = {k:?}");
            }
            let v = &rep.verification;
            println!(
                "  lmi_max_eig {:e}, q_min_eig {:e}, sampled_max_radius {:.15}, coverage {:?} radius {:.15}",
                v.lmi_max_eig, v.q_min_eig, v.sampled_max_radius, v.actuator_box, v.coverage_radius
            );
        }
    }
    if let Some(r) = last {
        println!(
            "paper c1: gamma* = {:.12e}, gamma = {:.12e}, {} iterations",
            r.gamma_star, r.gamma, r.iterations
        );
        println!("  K = {:?}", r.gains);
    }
    let ms = |v: &[f64]| {
        let (a, b) = stats(v.to_vec());
        format!("{:.1} / {:.1} ms", 1e3 * a, 1e3 * b)
    };
    println!("rounds {rounds}, min / median:");
    if run_paper {
        println!("  paper design, controller 1, native: {}", ms(&t1));
        println!("  paper design, controller 2, native: {}", ms(&t2));
    }
    if run_aware {
        let verif: Vec<f64> = ta.iter().zip(&ts).map(|(a, s)| a - s).collect();
        println!("  default design (aware), total:      {}", ms(&ta));
        println!("    solve:                            {}", ms(&ts));
        println!("    verification:                     {}", ms(&verif));
    }
}
