//! The dense QP solver on small problems whose solutions are known: in closed form, or by
//! enumerating every active set (the unique KKT point of a strictly convex QP).

use super::*;
use nalgebra::{DMatrix, DVector};

/// Dense P (symmetric) to the packed upper triangle.
fn packed(p: &DMatrix<f64>) -> Vec<f64> {
    let n = p.nrows();
    let mut out = vec![0.0; n * (n + 1) / 2];
    for j in 0..n {
        for i in 0..=j {
            out[j * (j + 1) / 2 + i] = p[(i, j)];
        }
    }
    out
}

/// Dense A to columns of (row, value), zeros left out.
fn columns(a: &DMatrix<f64>) -> Vec<Vec<(usize, f64)>> {
    (0..a.ncols())
        .map(|c| {
            (0..a.nrows())
                .filter(|&r| a[(r, c)] != 0.0)
                .map(|r| (r, a[(r, c)]))
                .collect()
        })
        .collect()
}

fn solver(a: &DMatrix<f64>, max_iter: u32) -> DenseQp {
    DenseQp::new(a.ncols(), a.nrows(), &columns(a), max_iter, 0.0).unwrap()
}

fn solve(
    p: &DMatrix<f64>,
    q: &[f64],
    a: &DMatrix<f64>,
    b: &[f64],
) -> (Result<(), DenseQpError>, DenseQp) {
    let mut s = solver(a, 50);
    let r = s.solve(&packed(p), q, b);
    (r, s)
}

fn box_rows(n: usize) -> DMatrix<f64> {
    // x_i ≤ b_i, then −x_i ≤ b_{n+i}.
    DMatrix::from_fn(2 * n, n, |r, c| {
        if r == c {
            1.0
        } else if r == n + c {
            -1.0
        } else {
            0.0
        }
    })
}

#[test]
fn unconstrained_minimiser_solves_p_x_equals_minus_q() {
    let p = DMatrix::from_row_slice(3, 3, &[4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0]);
    let q = [1.0, -2.0, 0.5];
    let expect = p
        .clone()
        .cholesky()
        .unwrap()
        .solve(&(-DVector::from_row_slice(&q)));
    // No rows at all, and far-away box rows (inactive).
    for (a, b) in [(DMatrix::zeros(0, 3), vec![]), (box_rows(3), vec![10.0; 6])] {
        let (r, s) = solve(&p, &q, &a, &b);
        r.unwrap();
        for i in 0..3 {
            assert!(
                (s.x()[i] - expect[i]).abs() < 1e-8,
                "rows {}: x {:?} vs {expect}",
                a.nrows(),
                s.x()
            );
        }
        if a.nrows() == 0 {
            assert_eq!(s.iterations(), 0, "the start point is the solution");
        } else {
            assert!(
                s.z().iter().all(|&z| z.abs() < 1e-8),
                "inactive rows: z {:?}",
                s.z()
            );
        }
    }
}

#[test]
fn active_box_gives_the_projection_and_its_multipliers() {
    // min ½‖x − c‖² over |x_i| ≤ 1: x = clamp(c), z = |c_i| − 1 on the active side.
    let c = [2.0, -3.0, 0.5];
    let p = DMatrix::identity(3, 3);
    let q: Vec<f64> = c.iter().map(|v| -v).collect();
    let (r, s) = solve(&p, &q, &box_rows(3), &[1.0; 6]);
    r.unwrap();
    let x = s.x();
    assert!((x[0] - 1.0).abs() < 1e-8 && (x[1] + 1.0).abs() < 1e-8 && (x[2] - 0.5).abs() < 1e-8);
    let z: Vec<f64> = s.z().iter().map(|z| z * s.scale()).collect();
    let expect = [1.0, 0.0, 0.0, 0.0, 2.0, 0.0];
    for (zi, ei) in z.iter().zip(expect) {
        assert!((zi - ei).abs() < 1e-7, "z {z:?} vs {expect:?}");
    }
}

#[test]
fn degenerate_and_redundant_rows() {
    // min ½‖x − c‖², c = (1, 0.2): row 0 x_0 ≤ 1 twice (duplicate, weakly active: c_0 on it,
    // z = 0 and s = 0), x_0 + x_1 ≤ 1 and −x_0 − x_1 ≤ −1 (an equality as two rows), and a
    // zero row 0 ≤ 1. Solution: x on x_0 + x_1 = 1 nearest c: (0.9, 0.1).
    let a = DMatrix::from_row_slice(5, 2, &[1.0, 0.0, 1.0, 0.0, 1.0, 1.0, -1.0, -1.0, 0.0, 0.0]);
    let b = [1.0, 1.0, 1.0, -1.0, 1.0];
    let p = DMatrix::identity(2, 2);
    let (r, s) = solve(&p, &[-1.0, -0.2], &a, &b);
    r.unwrap();
    assert!(
        (s.x()[0] - 0.9).abs() < 1e-7 && (s.x()[1] - 0.1).abs() < 1e-7,
        "{:?}",
        s.x()
    );
    // The equality's multiplier: z_2 − z_3 = 0.1 (the gradient (−0.1, −0.1) balanced); the
    // duplicated row is inactive.
    let z: Vec<f64> = s.z().iter().map(|z| z * s.scale()).collect();
    assert!((z[2] - z[3] - 0.1).abs() < 1e-7, "z {z:?}");
    assert!(z[0].abs() < 1e-8 && z[1].abs() < 1e-8, "z {z:?}");
    // Only the duplicated row, c = (1, 0) on it: the optimum lies on both copies with zero
    // multipliers (degenerate: no strict complementarity).
    let (r, s) = solve(&p, &[-1.0, 0.0], &a.rows(0, 2).into_owned(), &b[..2]);
    r.unwrap();
    assert!(
        (s.x()[0] - 1.0).abs() < 1e-6 && s.x()[1].abs() < 1e-8,
        "{:?}",
        s.x()
    );
}

/// Tiny deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// The optimum of a strictly convex QP by enumerating active sets: the unique KKT point.
fn by_active_sets(
    p: &DMatrix<f64>,
    q: &DVector<f64>,
    a: &DMatrix<f64>,
    b: &DVector<f64>,
) -> DVector<f64> {
    let (n, m) = (p.nrows(), a.nrows());
    for mask in 0u32..1 << m {
        let act: Vec<usize> = (0..m).filter(|r| mask >> r & 1 == 1).collect();
        let k = act.len();
        if k > n {
            continue;
        }
        let mut kkt = DMatrix::zeros(n + k, n + k);
        kkt.view_mut((0, 0), (n, n)).copy_from(p);
        let mut rhs = DVector::zeros(n + k);
        rhs.rows_mut(0, n).copy_from(&(-q));
        for (i, &r) in act.iter().enumerate() {
            for c in 0..n {
                kkt[(n + i, c)] = a[(r, c)];
                kkt[(c, n + i)] = a[(r, c)];
            }
            rhs[n + i] = b[r];
        }
        let Some(sol) = kkt.lu().solve(&rhs) else {
            continue;
        };
        let x = sol.rows(0, n).into_owned();
        let primal = (a * &x - b).iter().all(|&v| v <= 1e-10);
        let dual = sol.rows(n, k).iter().all(|&v| v >= -1e-10);
        if primal && dual {
            return x;
        }
    }
    panic!("no KKT point")
}

#[test]
fn random_small_qps_match_the_active_set_enumeration() {
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let (n, m) = (3, 7);
    let mut worst = 0.0f64;
    let mut active_total = 0;
    for case in 0..200 {
        let g = DMatrix::from_fn(n, n, |_, _| rng.next());
        let p = &g * g.transpose() + DMatrix::identity(n, n) * 0.1;
        let q = DVector::from_fn(n, |_, _| 3.0 * rng.next());
        let a = DMatrix::from_fn(m, n, |_, _| rng.next());
        // b > 0: x = 0 is strictly feasible.
        let b = DVector::from_fn(m, |_, _| 0.1 + rng.next().abs());
        let expect = by_active_sets(&p, &q, &a, &b);
        active_total += (&a * &expect - &b)
            .iter()
            .filter(|v| v.abs() < 1e-9)
            .count();
        let (r, s) = solve(&p, q.as_slice(), &a, b.as_slice());
        r.unwrap_or_else(|e| panic!("case {case}: {e}"));
        for i in 0..n {
            worst = worst.max((s.x()[i] - expect[i]).abs());
        }
        assert!(
            s.iterations() <= 30,
            "case {case}: {} iterations",
            s.iterations()
        );
    }
    println!("200 random QPs: max |x − x*| {worst:.2e}, {active_total} active rows in all");
    assert!(
        active_total > 100,
        "too few active constraints ({active_total}) to test anything"
    );
    assert!(worst < 1e-7, "max |x − x*| = {worst:.3e}");
}

#[test]
fn infeasible_rows_are_certified() {
    // x ≤ −1 and −x ≤ −1 (x ≥ 1).
    let a = DMatrix::from_row_slice(2, 1, &[1.0, -1.0]);
    let p = DMatrix::identity(1, 1);
    let (r, _) = solve(&p, &[0.0], &a, &[-1.0, -1.0]);
    assert_eq!(r, Err(DenseQpError::Infeasible));
    // A box with an empty intersection in two variables, and a strongly convex cost.
    let a = DMatrix::from_row_slice(3, 2, &[1.0, 1.0, -1.0, 0.0, 0.0, -1.0]);
    let (r, _) = solve(
        &DMatrix::identity(2, 2),
        &[0.3, -0.1],
        &a,
        &[1.0, -0.7, -0.7],
    );
    assert_eq!(r, Err(DenseQpError::Infeasible));
}

#[test]
fn non_finite_data_are_refused_before_solving() {
    let p = DMatrix::identity(2, 2);
    let a = box_rows(2);
    for (pv, qv, bv) in [
        (f64::NAN, 0.0, 1.0),
        (1.0, f64::INFINITY, 1.0),
        (1.0, 0.0, f64::NEG_INFINITY),
    ] {
        let mut pp = packed(&p);
        pp[0] = pv;
        let mut b = vec![1.0; 4];
        b[2] = bv;
        let (r, s) = {
            let mut s = solver(&a, 50);
            (s.solve(&pp, &[qv, 0.0], &b), s)
        };
        assert_eq!(r, Err(DenseQpError::NonFiniteData));
        assert_eq!(s.iterations(), 0);
    }
    let mut s = solver(&a, 50);
    assert!(matches!(
        s.solve(&[1.0; 2], &[0.0; 2], &[1.0; 4]),
        Err(DenseQpError::DataSize { p: 2, q: 2, b: 4 })
    ));
    // A non-finite entry of A is refused when the solver is built.
    let err = DenseQp::new(1, 1, &[vec![(0, f64::NAN)]], 10, 0.0).unwrap_err();
    assert!(err.to_string().contains("NaN"), "{err}");
}

#[test]
fn budget_and_breakdown_are_failures() {
    let p = DMatrix::identity(3, 3);
    let q = [-2.0, 3.0, 0.5];
    let mut s = solver(&box_rows(3), 1);
    assert_eq!(
        s.solve(&packed(&p), &q, &[1.0; 6]),
        Err(DenseQpError::IterationLimit)
    );
    assert_eq!(s.iterations(), 1);
    // Unbounded below: P = diag(1, 0), q = (0, 1), no row bounds x_1.
    let p = DMatrix::from_diagonal(&DVector::from_row_slice(&[1.0, 0.0]));
    let a = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, -1.0, 0.0]);
    let (r, _) = solve(&p, &[0.0, 1.0], &a, &[1.0, 1.0]);
    assert!(
        matches!(r, Err(DenseQpError::NonPositivePivot { column: 1, .. })),
        "{r:?}"
    );
}

#[test]
fn the_wall_clock_limit_is_a_failure() {
    // 1e-12 s: spent before the first iteration (the start point's factorisation alone takes
    // longer), so the check after it always fires.
    let p = DMatrix::identity(3, 3);
    let a = box_rows(3);
    let mut s = DenseQp::new(3, 6, &columns(&a), 50, 1e-12).unwrap();
    assert_eq!(
        s.solve(&packed(&p), &[-2.0, 3.0, 0.5], &[1.0; 6]),
        Err(DenseQpError::TimeLimit)
    );
    assert_eq!(s.iterations(), 0);
}

#[test]
fn solves_are_deterministic_and_independent_of_the_previous_one() {
    let p = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
    let a = box_rows(2);
    let mut s = solver(&a, 50);
    s.solve(&packed(&p), &[-3.0, 1.0], &[0.5; 4]).unwrap();
    let first = s.x().to_vec();
    s.solve(&packed(&p), &[7.0, -9.0], &[2.0; 4]).unwrap();
    s.solve(&packed(&p), &[-3.0, 1.0], &[0.5; 4]).unwrap();
    assert_eq!(s.x(), &first[..]);
}
