//! Seeded random well-posed problems, native against clarabel: blocks of mixed sizes (1 × 1 to
//! 12 × 12), each variable in one to three blocks, dense, sparse and low-rank coefficients.
//! Built around a strictly feasible primal point x₀ (F₀ = S₀ − Σ x₀ᵢFᵢ, S₀ ≻ 0) and a strictly
//! feasible dual point (c = 𝓕*(Z₀), Z₀ ≻ 0), so both have optima and there is no duality gap.

mod support;

use nalgebra::DMatrix;
use sdp::{Backend, LmiBlock, Problem, Settings, Solver, Status};
use support::{Rng, assert_close, assert_optimal, both};

/// A random problem with `m` variables and `k` blocks of sizes 1..=max_n.
fn random_problem(rng: &mut Rng, m: usize, k: usize, max_n: usize) -> Problem {
    let dims: Vec<usize> = (0..k).map(|_| 1 + rng.below(max_n)).collect();
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); k];
    for i in 0..m {
        let count = 1 + rng.below(3.min(k));
        let mut chosen = Vec::new();
        while chosen.len() < count {
            let b = rng.below(k);
            if !chosen.contains(&b) {
                chosen.push(b);
            }
        }
        for b in chosen {
            members[b].push(i);
        }
    }
    for (b, mem) in members.iter_mut().enumerate() {
        if mem.is_empty() {
            mem.push(b % m);
        }
        mem.sort_unstable();
        mem.dedup();
    }
    let x0: Vec<f64> = (0..m).map(|_| rng.normal()).collect();
    let mut cost = vec![0.0; m];
    let mut blocks = Vec::with_capacity(k);
    for (b, mem) in members.iter().enumerate() {
        let n = dims[b];
        let s0 = rng.spd(n, 0.5, 2.0);
        let z0 = rng.spd(n, 0.5, 2.0);
        let mut f0 = s0;
        let mut terms = Vec::new();
        for &i in mem {
            let f = match rng.below(3) {
                0 => rng.symmetric(n),
                1 => {
                    // A few entries.
                    let mut f = DMatrix::zeros(n, n);
                    for _ in 0..1 + rng.below(3) {
                        let (p, q) = (rng.below(n), rng.below(n));
                        let v = rng.normal();
                        f[(p, q)] += v;
                        if p != q {
                            f[(q, p)] += v;
                        }
                    }
                    f
                }
                _ => {
                    // u vᵀ + v uᵀ.
                    let u = DMatrix::from_fn(n, 1, |_, _| rng.normal());
                    let v = DMatrix::from_fn(n, 1, |_, _| rng.normal());
                    &u * v.transpose() + &v * u.transpose()
                }
            };
            if f.iter().all(|v| *v == 0.0) {
                continue;
            }
            f0 -= &f * x0[i];
            cost[i] += f.dot(&z0);
            terms.push((i, f));
        }
        blocks.push(LmiBlock {
            constant: f0,
            terms,
        });
    }
    // A variable whose only coefficients cancelled to zero is dropped by giving it a 1 × 1 bound.
    let mut used = vec![false; m];
    for b in &blocks {
        for (i, _) in &b.terms {
            used[*i] = true;
        }
    }
    for (i, u) in used.iter().enumerate() {
        if !u {
            let one = DMatrix::from_element(1, 1, 1.0);
            blocks.push(LmiBlock {
                constant: DMatrix::from_element(1, 1, 1.0 + x0[i]),
                terms: vec![(i, -one)],
            });
        }
    }
    Problem {
        n_vars: m,
        cost,
        blocks,
    }
}

const CASES: [(u64, usize, usize, usize); 8] = [
    (1, 5, 3, 4),
    (2, 12, 6, 6),
    (3, 30, 20, 8),
    (4, 20, 40, 3),
    (5, 8, 2, 12),
    (6, 40, 10, 8),
    (7, 3, 12, 1),
    (8, 27, 65, 8),
];

#[test]
fn random_problems_agree_with_clarabel() {
    let s = Settings::default();
    for (seed, m, k, max_n) in CASES {
        let p = random_problem(&mut Rng(seed), m, k, max_n);
        let (n, c) = both(&p, &s);
        assert_eq!(n.status, Status::Solved, "seed {seed}: native {}", n.status);
        assert_eq!(
            c.status,
            Status::Solved,
            "seed {seed}: clarabel {}",
            c.status
        );
        // Both stop at relative gaps and residuals ≤ 1e-8; x itself need not be unique (a face
        // of optima), so the native (x, Z) is checked as an optimality certificate instead.
        assert_optimal(&p, &n, 1e-7);
        assert_optimal(&p, &c, 1e-7);
        assert_close(
            &format!("seed {seed} objective"),
            n.primal_objective,
            c.primal_objective,
            1e-7,
        );
    }
}

#[test]
fn a_solver_can_be_reused_and_is_deterministic() {
    let p = random_problem(&mut Rng(42), 15, 8, 6);
    let s = Settings::default();
    let mut solver = Solver::new(&p, &s).unwrap();
    let first = solver.solve().clone();
    let second = solver.solve().clone();
    assert_eq!(first, second, "same solve twice on one solver");
    assert_eq!(
        Backend::Native.solve(&p, &s).unwrap(),
        first,
        "fresh solver"
    );
    assert_eq!(first.status, Status::Solved);
}
