//! Control LMIs of small systems: the bounded-real lemma (H∞ norm of a lag and of a resonant
//! second-order system, analytically known), H∞ state feedback of a scalar plant (closed-form
//! optimum), the minimum-trace Lyapunov certificate (the Lyapunov equation's solution), and an
//! unstable system whose Lyapunov LMI is infeasible.
#![allow(non_snake_case)]

mod support;

use nalgebra::DMatrix;
use sdp::{Lmi, Problem, ProblemBuilder, Settings, Status, SymVar, Var};
use support::{Rng, assert_close, assert_primal_certificate, assert_solved_both, both};

/// Adds the coefficient of every entry of the symmetric variable P to `lmi` through `f(E)`,
/// where E = E_ij + E_ji (or E_ii) and `f` returns the LMI's coefficient matrix for P = E.
fn add_sym_var(lmi: &mut Lmi, p: &SymVar, f: impl Fn(&DMatrix<f64>) -> DMatrix<f64>) {
    let n = p.dim();
    for i in 0..n {
        for j in i..n {
            let mut e = DMatrix::zeros(n, n);
            e[(i, j)] = 1.0;
            e[(j, i)] = 1.0;
            lmi.add_term(p.at(i, j), &f(&e));
        }
    }
}

/// min γ² s.t. P ⪰ 0, −[AᵀP + PA, PB, Cᵀ; BᵀP, −γ²I, Dᵀ; C, D, −I] ⪰ 0 (bounded-real lemma):
/// γ* = ‖C(sI − A)⁻¹B + D‖∞.
fn hinf_norm(
    A: &DMatrix<f64>,
    B: &DMatrix<f64>,
    C: &DMatrix<f64>,
    D: &DMatrix<f64>,
) -> (Problem, Var) {
    let (n, m, p) = (A.nrows(), B.ncols(), C.nrows());
    let dim = n + m + p;
    let mut b = ProblemBuilder::new();
    let P = b.sym_var(n);
    let g = b.var();
    b.minimise(g, 1.0);
    let mut pos = Lmi::new(n);
    add_sym_var(&mut pos, &P, |e| e.clone());
    b.lmi(pos);
    let mut brl = Lmi::new(dim);
    add_sym_var(&mut brl, &P, |e| {
        let mut f = DMatrix::zeros(dim, dim);
        let ap = A.transpose() * e + e * A;
        f.view_mut((0, 0), (n, n)).copy_from(&(-ap));
        let pb = e * B;
        f.view_mut((0, n), (n, m)).copy_from(&(-&pb));
        f.view_mut((n, 0), (m, n)).copy_from(&(-pb.transpose()));
        f
    });
    let mut f0 = DMatrix::zeros(dim, dim);
    f0.view_mut((0, n + m), (n, p)).copy_from(&(-C.transpose()));
    f0.view_mut((n + m, 0), (p, n)).copy_from(&(-C));
    f0.view_mut((n, n + m), (m, p)).copy_from(&(-D.transpose()));
    f0.view_mut((n + m, n), (p, m)).copy_from(&(-D));
    for k in n + m..dim {
        f0[(k, k)] = 1.0;
    }
    brl.add_constant(&f0);
    let mut fg = DMatrix::zeros(dim, dim);
    for k in n..n + m {
        fg[(k, k)] = 1.0;
    }
    brl.add_term(g, &fg);
    b.lmi(brl);
    (b.build().unwrap(), g)
}

#[test]
fn hinf_norm_of_a_first_order_lag() {
    // G(s) = c b / (s − a), a < 0: ‖G‖∞ = |c b / a| (peak at ω = 0).
    let (a, bb, c) = (-2.0, 3.0, 0.5);
    let m = |v: f64| DMatrix::from_element(1, 1, v);
    let (p, g) = hinf_norm(&m(a), &m(bb), &m(c), &m(0.0));
    let reference = (c * bb / a).powi(2);
    let (n, cl) = assert_solved_both(&p, &Settings::default(), reference, 1e-7);
    assert_close("γ² native", n.x[g.index()], reference, 1e-7);
    assert_close("γ² clarabel", cl.x[g.index()], reference, 1e-7);
}

#[test]
fn hinf_norm_of_a_resonant_second_order_system() {
    // G(s) = ω²/(s² + 2ζωs + ω²): ‖G‖∞ = 1/(2ζ√(1 − ζ²)) for ζ < 1/√2.
    for (zeta, omega) in [(0.3, 2.0), (0.1, 0.5), (0.5, 10.0)] {
        let A = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega * omega, -2.0 * zeta * omega]);
        let B = DMatrix::from_row_slice(2, 1, &[0.0, omega * omega]);
        let C = DMatrix::from_row_slice(1, 2, &[1.0, 0.0]);
        let (p, _) = hinf_norm(&A, &B, &C, &DMatrix::zeros(1, 1));
        let peak = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
        assert_solved_both(&p, &Settings::default(), peak * peak, 1e-6);
    }
}

#[test]
fn hinf_state_feedback_of_a_scalar_plant() {
    // ẋ = a x + b1 w + b2 u, z = [c x; d u], u = k x, a < 0. ‖T_zw‖∞² = b1²(c² + d²k²)/(a + b2 k)²
    // is minimised at a + b2 k = −(|a| + c² b2²/(d²|a|)), giving γ*² = b1² c² β / (β a² + c²)
    // with β = d²/b2². LMI in (Q, Y = kQ, γ²):
    // −[2(aQ + b2 Y), b1, cQ, dY; b1, −γ², 0, 0; cQ, 0, −1, 0; dY, 0, 0, −1] ⪰ 0, Q ⪰ 0.
    let (a, b1, b2, c, d) = (-1.5, 0.8, 2.0, 1.2, 0.5);
    let beta = d * d / (b2 * b2);
    let reference = b1 * b1 * c * c * beta / (beta * a * a + c * c);
    let mut b = ProblemBuilder::new();
    let (q, y, g) = (b.var(), b.var(), b.var());
    b.minimise(g, 1.0);
    b.lower_bound(q, 0.0);
    let mut lmi = Lmi::new(4);
    lmi.add_entry(Some(q), 0, 0, -2.0 * a)
        .add_entry(Some(y), 0, 0, -2.0 * b2);
    lmi.add_entry(None, 0, 1, -b1);
    lmi.add_entry(Some(q), 0, 2, -c)
        .add_entry(Some(y), 0, 3, -d);
    lmi.add_entry(Some(g), 1, 1, 1.0);
    lmi.add_entry(None, 2, 2, 1.0).add_entry(None, 3, 3, 1.0);
    b.lmi(lmi);
    let p = b.build().unwrap();
    let (n, cl) = assert_solved_both(&p, &Settings::default(), reference, 1e-7);
    // The gain k = Y/Q is optimal: its closed-loop ‖T_zw‖∞² is the optimum to the solver's
    // tolerance (k itself sits at a flat quadratic minimum and is only determined to ≈ 1e-3).
    let norm2 = |k: f64| b1 * b1 * (c * c + d * d * k * k) / (a + b2 * k).powi(2);
    let k_opt = -(a.abs() + c * c / (beta * a.abs()) + a) / b2;
    assert_close("‖T‖∞²(k*)", norm2(k_opt), reference, 1e-12);
    for sol in [n, cl] {
        let k = sol.x[y.index()] / sol.x[q.index()];
        assert!(a + b2 * k < 0.0, "closed loop unstable with k = {k}");
        assert_close("‖T‖∞²(k)", norm2(k), reference, 1e-7);
        assert_close("k", k, k_opt, 1e-2);
    }
}

#[test]
fn minimum_trace_lyapunov_certificate_solves_the_lyapunov_equation() {
    // min tr P s.t. −(AᵀP + PA + I) ⪰ 0: every feasible P ⪰ P_L (AᵀP_L + P_L A + I = 0), so the
    // optimum is P_L, here from the Kronecker form (I⊗Aᵀ + Aᵀ⊗I) vec P = −vec I.
    let mut rng = Rng(3);
    for n in [2, 3, 5] {
        let mut A = DMatrix::from_fn(n, n, |_, _| rng.normal());
        let shift = A
            .complex_eigenvalues()
            .iter()
            .map(|z| z.re)
            .fold(f64::MIN, f64::max)
            + 0.5;
        for i in 0..n {
            A[(i, i)] -= shift;
        }
        let at = A.transpose();
        let kron = DMatrix::from_fn(n * n, n * n, |r, c| {
            let (i, j, k, l) = (r % n, r / n, c % n, c / n);
            let mut v = 0.0;
            if j == l {
                v += at[(i, k)];
            }
            if i == k {
                v += at[(j, l)];
            }
            v
        });
        let rhs =
            -DMatrix::<f64>::identity(n, n).reshape_generic(nalgebra::Dyn(n * n), nalgebra::Dyn(1));
        let pl = kron.lu().solve(&rhs).unwrap();
        let trace: f64 = (0..n).map(|i| pl[i + i * n]).sum();
        let mut b = ProblemBuilder::new();
        let P = b.sym_var(n);
        for i in 0..n {
            b.minimise(P.at(i, i), 1.0);
        }
        let mut lmi = Lmi::new(n);
        lmi.add_constant(&(-DMatrix::identity(n, n)));
        add_sym_var(&mut lmi, &P, |e| -(&at * e + e * &A));
        b.lmi(lmi);
        let p = b.build().unwrap();
        let (sol, _) = assert_solved_both(&p, &Settings::default(), trace, 1e-7);
        let got = P.value(&sol.x);
        let want = DMatrix::from_column_slice(n, n, pl.as_slice());
        assert!(
            (got - &want).amax() <= 1e-5 * want.amax(),
            "P differs from P_L"
        );
    }
}

#[test]
fn unstable_system_has_no_lyapunov_certificate() {
    // A with an eigenvalue at +0.5: AᵀP + PA ⪯ −I, P ⪰ I has no solution.
    let A = DMatrix::from_row_slice(2, 2, &[0.5, 1.0, 0.0, -1.0]);
    let mut b = ProblemBuilder::new();
    let P = b.sym_var(2);
    b.minimise(P.at(0, 0), 1.0);
    let mut pos = Lmi::new(2);
    pos.add_constant(&(-DMatrix::identity(2, 2)));
    add_sym_var(&mut pos, &P, |e| e.clone());
    b.lmi(pos);
    let mut lyap = Lmi::new(2);
    lyap.add_constant(&(-DMatrix::identity(2, 2)));
    add_sym_var(&mut lyap, &P, |e| -(A.transpose() * e + e * &A));
    b.lmi(lyap);
    let p = b.build().unwrap();
    let (n, cl) = both(&p, &Settings::default());
    assert_eq!(n.status, Status::PrimalInfeasible);
    assert_eq!(cl.status, Status::PrimalInfeasible);
    assert_primal_certificate(&p, &n, 1e-7);
    assert_primal_certificate(&p, &cl, 1e-7);
}
