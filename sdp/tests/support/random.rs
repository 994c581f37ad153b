//! Seeded random well-posed problems: blocks of mixed sizes, each variable in one to three
//! blocks, dense, sparse and low-rank coefficients. Built around a strictly feasible primal point
//! x₀ (F₀ = S₀ − Σ x₀ᵢFᵢ, S₀ ≻ 0) and a strictly feasible dual point (c = 𝓕*(Z₀), Z₀ ≻ 0), so
//! both have optima and there is no duality gap.

use nalgebra::DMatrix;
use sdp::{LmiBlock, Problem};

use super::Rng;

/// A random problem with `m` variables and `k` blocks of sizes 1..=max_n.
pub fn random_problem(rng: &mut Rng, m: usize, k: usize, max_n: usize) -> Problem {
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
