//! Seeded random well-posed problems (`support/random.rs`), native against clarabel.

mod support;

use sdp::{Backend, Settings, Solver, Status};
use support::random::random_problem;
use support::{Rng, assert_close, assert_optimal, both};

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
