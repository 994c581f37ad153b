//! Linear programs (every block 1 × 1) with known optima, and their infeasible and unbounded
//! variants, on both backends.

mod support;

use sdp::{Backend, ProblemBuilder, Settings, Status};
use support::{
    assert_close, assert_dual_certificate, assert_primal_certificate, assert_solved_both, both,
};

#[test]
fn two_variable_lp_has_its_optimum_at_the_vertex() {
    // min −x1 − 2x2 s.t. x1 + x2 ≤ 4, x1 + 3x2 ≤ 6, x ≥ 0: vertices (0,0), (4,0), (0,2), (3,1);
    // optimum −5 at (3, 1).
    let mut b = ProblemBuilder::new();
    let (x1, x2) = (b.var(), b.var());
    b.minimise(x1, -1.0).minimise(x2, -2.0);
    b.inequality(&[(x1, 1.0), (x2, 1.0)], 4.0);
    b.inequality(&[(x1, 1.0), (x2, 3.0)], 6.0);
    b.lower_bound(x1, 0.0);
    b.lower_bound(x2, 0.0);
    let p = b.build().unwrap();
    let (n, c) = assert_solved_both(&p, &Settings::default(), -5.0, 1e-8);
    for sol in [&n, &c] {
        assert_close("x1", sol.x[0], 3.0, 1e-7);
        assert_close("x2", sol.x[1], 1.0, 1e-7);
    }
    // Dual: the multipliers of the two active rows are (1/2, 1/2).
    assert_close("y1", n.z[0][(0, 0)], 0.5, 1e-7);
    assert_close("y2", n.z[1][(0, 0)], 0.5, 1e-7);
}

#[test]
fn fractional_knapsack_matches_the_greedy_solution() {
    // max Σ v_i x_i s.t. Σ w_i x_i ≤ W, 0 ≤ x ≤ 1: fill by decreasing v/w (closed form).
    let v = [10.0, 7.0, 25.0, 3.0, 14.0, 9.0, 1.0, 12.0];
    let w = [5.0, 4.0, 10.0, 3.0, 6.0, 2.0, 1.0, 7.0];
    let cap = 21.5;
    let mut b = ProblemBuilder::new();
    let x = b.vars(v.len());
    for (xi, vi) in x.iter().zip(&v) {
        b.minimise(*xi, -vi);
        b.lower_bound(*xi, 0.0);
        b.inequality(&[(*xi, 1.0)], 1.0);
    }
    let row: Vec<_> = x.iter().zip(&w).map(|(xi, wi)| (*xi, *wi)).collect();
    b.inequality(&row, cap);
    let p = b.build().unwrap();
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&i, &j| (v[j] / w[j]).total_cmp(&(v[i] / w[i])));
    let (mut left, mut best) = (cap, 0.0);
    for &i in &order {
        let take = (left / w[i]).min(1.0);
        best += take * v[i];
        left -= take * w[i];
        if left <= 0.0 {
            break;
        }
    }
    assert_solved_both(&p, &Settings::default(), -best, 1e-8);
}

#[test]
fn degenerate_lp_with_a_face_of_optima() {
    // min x1 + x2 s.t. x1 + x2 ≥ 1, x ≥ 0: every point of the segment is optimal.
    let mut b = ProblemBuilder::new();
    let (x1, x2) = (b.var(), b.var());
    b.minimise(x1, 1.0).minimise(x2, 1.0);
    b.inequality(&[(x1, -1.0), (x2, -1.0)], -1.0);
    b.lower_bound(x1, 0.0);
    b.lower_bound(x2, 0.0);
    let p = b.build().unwrap();
    assert_solved_both(&p, &Settings::default(), 1.0, 1e-8);
}

#[test]
fn infeasible_lp_returns_a_farkas_certificate() {
    // x ≥ 1 and x ≤ 0.
    let mut b = ProblemBuilder::new();
    let x = b.var();
    b.minimise(x, 1.0);
    b.lower_bound(x, 1.0);
    b.inequality(&[(x, 1.0)], 0.0);
    let p = b.build().unwrap();
    let (n, c) = both(&p, &Settings::default());
    assert_eq!(n.status, Status::PrimalInfeasible);
    assert_eq!(c.status, Status::PrimalInfeasible);
    assert_primal_certificate(&p, &n, 1e-8);
    assert_primal_certificate(&p, &c, 1e-8);
}

#[test]
fn unbounded_lp_returns_a_ray() {
    // min −x1 + x2 s.t. x1 − x2 ≥ −1, x ≥ 0: unbounded along (1, 0) (and (1, 1)·…).
    let mut b = ProblemBuilder::new();
    let (x1, x2) = (b.var(), b.var());
    b.minimise(x1, -1.0).minimise(x2, 1.0);
    b.inequality(&[(x1, -1.0), (x2, 1.0)], 1.0);
    b.lower_bound(x1, 0.0);
    b.lower_bound(x2, 0.0);
    let p = b.build().unwrap();
    let (n, c) = both(&p, &Settings::default());
    assert_eq!(n.status, Status::DualInfeasible);
    assert_eq!(c.status, Status::DualInfeasible);
    assert_dual_certificate(&p, &n, 1e-8);
    assert_dual_certificate(&p, &c, 1e-8);
}

#[test]
fn native_is_deterministic() {
    let mut b = ProblemBuilder::new();
    let x = b.vars(3);
    for (i, xi) in x.iter().enumerate() {
        b.minimise(*xi, 1.0 + i as f64);
        b.lower_bound(*xi, i as f64 - 1.0);
    }
    b.inequality(&[(x[0], -1.0), (x[1], -1.0), (x[2], -1.0)], -4.0);
    let p = b.build().unwrap();
    let s = Settings::default();
    let a = Backend::Native.solve(&p, &s).unwrap();
    let b2 = Backend::Native.solve(&p, &s).unwrap();
    assert_eq!(a, b2);
}
