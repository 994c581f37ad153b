//! Small SDPs with closed-form optima: λ_max minimisation, Lovász θ and the max-cut SDP bound
//! of cycles and the Petersen graph, the nearest PSD matrix in the spectral norm, extreme
//! entries of a 3 × 3 correlation matrix. Both backends, against the formulas.

mod support;

use std::f64::consts::PI;

use nalgebra::DMatrix;
use sdp::{Lmi, Problem, ProblemBuilder, Settings};
use support::{Rng, assert_close, assert_solved_both};

/// min t s.t. t·I − (A₀ + Σ x_i A_i) ⪰ 0: the smallest λ_max over the affine family.
fn min_lambda_max(a0: &DMatrix<f64>, a: &[DMatrix<f64>]) -> Problem {
    let n = a0.nrows();
    let mut b = ProblemBuilder::new();
    let t = b.var();
    let x = b.vars(a.len());
    b.minimise(t, 1.0);
    let mut lmi = Lmi::new(n);
    lmi.add_constant(&(-a0));
    lmi.add_term(t, &DMatrix::identity(n, n));
    for (xi, ai) in x.iter().zip(a) {
        lmi.add_term(*xi, &(-ai));
    }
    b.lmi(lmi);
    b.build().unwrap()
}

#[test]
fn lambda_max_of_a_fixed_matrix() {
    let mut rng = Rng(11);
    for n in [1, 3, 6, 12] {
        let a = rng.symmetric(n);
        let lmax = a.clone().symmetric_eigen().eigenvalues.max();
        assert_solved_both(&min_lambda_max(&a, &[]), &Settings::default(), lmax, 1e-8);
    }
}

#[test]
fn lambda_max_of_a_2x2_family() {
    // λ_max([a + x, b; b, c − x]) = (a + c)/2 + √(((a − c)/2 + x)² + b²): minimum (a + c)/2 + |b|
    // at x = (c − a)/2.
    let (a, b, c) = (2.0, -0.7, -1.0);
    let a0 = DMatrix::from_row_slice(2, 2, &[a, b, b, c]);
    let a1 = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
    let p = min_lambda_max(&a0, &[a1]);
    let (n, cl) = assert_solved_both(&p, &Settings::default(), (a + c) / 2.0 + b.abs(), 1e-8);
    for sol in [n, cl] {
        assert_close("x*", sol.x[1], (c - a) / 2.0, 1e-6);
    }
}

/// Lovász θ(G) = min λ_max(J + Σ_{ij∈E} x_ij (E_ij + E_ji)).
fn theta(n: usize, edges: &[(usize, usize)]) -> Problem {
    let j = DMatrix::from_element(n, n, 1.0);
    let a: Vec<DMatrix<f64>> = edges
        .iter()
        .map(|&(u, v)| {
            let mut e = DMatrix::zeros(n, n);
            e[(u, v)] = 1.0;
            e[(v, u)] = 1.0;
            e
        })
        .collect();
    min_lambda_max(&j, &a)
}

fn cycle(n: usize) -> Vec<(usize, usize)> {
    (0..n).map(|i| (i, (i + 1) % n)).collect()
}

fn petersen() -> Vec<(usize, usize)> {
    let mut e: Vec<(usize, usize)> = (0..5).map(|i| (i, (i + 1) % 5)).collect();
    e.extend((0..5).map(|i| (5 + i, 5 + (i + 2) % 5)));
    e.extend((0..5).map(|i| (i, i + 5)));
    e
}

#[test]
fn lovasz_theta_of_odd_cycles_and_the_petersen_graph() {
    // θ(C_n) = n cos(π/n) / (1 + cos(π/n)) for odd n (Lovász 1979); θ(Petersen) = 4.
    for n in [5, 7, 9] {
        let c = (PI / n as f64).cos();
        let reference = n as f64 * c / (1.0 + c);
        assert_solved_both(&theta(n, &cycle(n)), &Settings::default(), reference, 1e-7);
    }
    assert_close(
        "θ(C5)",
        5.0 * (PI / 5.0).cos() / (1.0 + (PI / 5.0).cos()),
        5f64.sqrt(),
        1e-15,
    );
    assert_solved_both(&theta(10, &petersen()), &Settings::default(), 4.0, 1e-7);
}

#[test]
fn max_cut_sdp_bound_of_odd_cycles() {
    // max-cut SDP bound in LMI (dual) form: min Σ y_i s.t. Diag(y) − L/4 ⪰ 0; for an odd cycle
    // C_n it is (n/2)(1 + cos(π/n)) (Delorme–Poljak), e.g. (25 + 5√5)/8 for n = 5.
    for n in [5, 7] {
        let mut lap = DMatrix::zeros(n, n);
        for (u, v) in cycle(n) {
            lap[(u, u)] += 1.0;
            lap[(v, v)] += 1.0;
            lap[(u, v)] -= 1.0;
            lap[(v, u)] -= 1.0;
        }
        let mut b = ProblemBuilder::new();
        let y = b.vars(n);
        let mut lmi = Lmi::new(n);
        lmi.add_constant(&(-lap / 4.0));
        for (i, yi) in y.iter().enumerate() {
            b.minimise(*yi, 1.0);
            lmi.add_entry(Some(*yi), i, i, 1.0);
        }
        b.lmi(lmi);
        let reference = n as f64 / 2.0 * (1.0 + (PI / n as f64).cos());
        assert_solved_both(&b.build().unwrap(), &Settings::default(), reference, 1e-7);
    }
    assert_close(
        "C5",
        2.5 * (1.0 + (PI / 5.0).cos()),
        (25.0 + 5.0 * 5f64.sqrt()) / 8.0,
        1e-15,
    );
}

#[test]
fn nearest_psd_matrix_in_the_spectral_norm() {
    // min ‖X − A‖₂ over X ⪰ 0 is max(0, −λ_min(A)): X = A + |λ_min| I attains it, and
    // vᵀ(X − A)v ≥ −λ_min for the eigenvector v of λ_min bounds it below.
    let mut rng = Rng(5);
    for n in [2, 4, 7] {
        let a = rng.symmetric(n);
        let lmin = a.clone().symmetric_eigen().eigenvalues.min();
        let mut b = ProblemBuilder::new();
        let t = b.var();
        b.minimise(t, 1.0);
        let x = b.sym_var(n);
        let (mut px, mut up, mut lo) = (Lmi::new(n), Lmi::new(n), Lmi::new(n));
        // X ⪰ 0, t I − (X − A) ⪰ 0, t I + (X − A) ⪰ 0.
        up.add_constant(&a);
        lo.add_constant(&(-&a));
        for i in 0..n {
            for j in i..n {
                let v = x.at(i, j);
                px.add_entry(Some(v), i, j, 1.0);
                up.add_entry(Some(v), i, j, -1.0);
                lo.add_entry(Some(v), i, j, 1.0);
            }
        }
        up.add_term(t, &DMatrix::identity(n, n));
        lo.add_term(t, &DMatrix::identity(n, n));
        for l in [px, up, lo] {
            b.lmi(l);
        }
        assert_solved_both(
            &b.build().unwrap(),
            &Settings::default(),
            (-lmin).max(0.0),
            1e-7,
        );
    }
}

#[test]
fn extreme_entry_of_a_correlation_matrix() {
    // [1, a, y; a, 1, a; y, a, 1] ⪰ 0 with a = cos θ: y ∈ [cos 2θ, 1] (angles between unit
    // vectors add up). min y = 2a² − 1, max y = 1.
    let a = (0.6f64).cos();
    for (sign, reference) in [(1.0, 2.0 * a * a - 1.0), (-1.0, -1.0)] {
        let mut b = ProblemBuilder::new();
        let y = b.var();
        b.minimise(y, sign);
        let mut lmi = Lmi::new(3);
        for i in 0..3 {
            lmi.add_entry(None, i, i, 1.0);
        }
        lmi.add_entry(None, 0, 1, a).add_entry(None, 1, 2, a);
        lmi.add_entry(Some(y), 0, 2, 1.0);
        b.lmi(lmi);
        assert_solved_both(&b.build().unwrap(), &Settings::default(), reference, 1e-7);
    }
}
