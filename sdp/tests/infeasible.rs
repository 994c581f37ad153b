//! Primal- and dual-infeasible SDPs: both backends return the status and a certificate that
//! passes an independent check.

mod support;

use nalgebra::DMatrix;
use sdp::{Lmi, ProblemBuilder, Settings, Status};
use support::{assert_dual_certificate, assert_primal_certificate, both};

#[test]
fn lmi_without_solution() {
    // [x, 1; 1, −x] ⪰ 0 needs x ≥ 0 and −x ≥ 0 and −x² ≥ 1. Certificates: Z = [a, −½; −½, a],
    // a ≥ ½ (⟨F₁, Z⟩ = Z₁₁ − Z₂₂ = 0, ⟨F₀, Z⟩ = 2 Z₁₂ = −1).
    let mut b = ProblemBuilder::new();
    let x = b.var();
    b.minimise(x, 1.0);
    let mut lmi = Lmi::new(2);
    lmi.add_entry(Some(x), 0, 0, 1.0)
        .add_entry(Some(x), 1, 1, -1.0);
    lmi.add_entry(None, 0, 1, 1.0);
    b.lmi(lmi);
    let p = b.build().unwrap();
    let (n, c) = both(&p, &Settings::default());
    for sol in [&n, &c] {
        assert_eq!(sol.status, Status::PrimalInfeasible);
        assert_primal_certificate(&p, sol, 1e-8);
        assert!(
            sol.x.iter().all(|v| v.is_nan()),
            "no primal point is returned"
        );
    }
    let z = &n.z[0];
    assert!(
        (z[(0, 1)] + 0.5).abs() < 1e-9 && (z[(0, 0)] - z[(1, 1)]).abs() < 1e-8,
        "{z}"
    );
}

#[test]
fn two_lmis_that_contradict_each_other() {
    // X ⪰ I and tr-like bound X₁₁ + X₂₂ ≤ 1 (as a 1 × 1 block): infeasible.
    let mut b = ProblemBuilder::new();
    let x = b.sym_var(2);
    b.minimise(x.at(0, 1), 1.0);
    let mut big = Lmi::new(2);
    big.add_constant(&(-DMatrix::identity(2, 2)));
    for i in 0..2 {
        for j in i..2 {
            big.add_entry(Some(x.at(i, j)), i, j, 1.0);
        }
    }
    b.lmi(big);
    b.inequality(&[(x.at(0, 0), 1.0), (x.at(1, 1), 1.0)], 1.0);
    let p = b.build().unwrap();
    let (n, c) = both(&p, &Settings::default());
    assert_eq!(n.status, Status::PrimalInfeasible);
    assert_eq!(c.status, Status::PrimalInfeasible);
    assert_primal_certificate(&p, &n, 1e-8);
    assert_primal_certificate(&p, &c, 1e-8);
}

#[test]
fn unbounded_sdp_returns_a_ray() {
    // min −x₁ s.t. [1 + x₁, x₂; x₂, 1] ⪰ 0: unbounded along d = (1, 0) (𝓕(d) = diag(1, 0) ⪰ 0).
    let mut b = ProblemBuilder::new();
    let (x1, x2) = (b.var(), b.var());
    b.minimise(x1, -1.0);
    let mut lmi = Lmi::new(2);
    lmi.add_entry(None, 0, 0, 1.0).add_entry(None, 1, 1, 1.0);
    lmi.add_entry(Some(x1), 0, 0, 1.0)
        .add_entry(Some(x2), 0, 1, 1.0);
    b.lmi(lmi);
    let p = b.build().unwrap();
    let (n, c) = both(&p, &Settings::default());
    for sol in [&n, &c] {
        assert_eq!(sol.status, Status::DualInfeasible);
        assert_dual_certificate(&p, sol, 1e-8);
        assert!(
            sol.z.iter().all(|z| z.iter().all(|v| v.is_nan())),
            "no dual point is returned"
        );
    }
}

#[test]
fn unbounded_in_a_matrix_direction() {
    // min −tr X s.t. X − I ⪰ 0 (X 3 × 3 symmetric): unbounded along X = I.
    let mut b = ProblemBuilder::new();
    let x = b.sym_var(3);
    let mut lmi = Lmi::new(3);
    lmi.add_constant(&(-DMatrix::identity(3, 3)));
    for i in 0..3 {
        b.minimise(x.at(i, i), -1.0);
        for j in i..3 {
            lmi.add_entry(Some(x.at(i, j)), i, j, 1.0);
        }
    }
    b.lmi(lmi);
    let p = b.build().unwrap();
    let (n, c) = both(&p, &Settings::default());
    for sol in [&n, &c] {
        assert_eq!(sol.status, Status::DualInfeasible);
        assert_dual_certificate(&p, sol, 1e-8);
    }
}
