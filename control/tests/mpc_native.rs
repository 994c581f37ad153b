//! Controller 5 with the native QP solver (`mpc_qp_solver` = 2, `lateral::mpc::dense_qp`):
//!
//! - agreement with clarabel on the MPC's own QPs: controller 5 (clarabel, default settings)
//!   drives today's plant (1410 kg, `tyre_lky` 0.8) through the DLC, and through the DLC with a
//!   rate limit the manoeuvre needs more of (constraints active); at every sample the native
//!   solver solves the same problem (`MpcLaw::horizon`) and its plan is compared with clarabel's,
//!   in the blocked (default) and the full condensed form;
//! - the native solver with the sparse form is a design error naming both, an invalid
//!   `mpc_qp_solver` is refused with its name, and an exhausted iteration budget gives the
//!   fallback with a warning that says so.
//!
//! Tolerances of the agreement, from what was measured (the figures are printed:
//! `cargo test -p control --test mpc_native -- --nocapture`): in the blocked form the exact
//! optimum of each sample's QP is computed independently (the KKT system on the active set,
//! verified feasible with nonnegative multipliers); the native solver's block values lie within
//! 4.1e-5 rad of it, clarabel's within 2.2e-4 rad (clarabel accepts `AlmostSolved` and runs
//! without iterative refinement, `qp.rs`). Agreement between the two can therefore be no tighter
//! than clarabel's own error: plans within 5e-4 rad (0.03° of road-wheel angle, measured ≤ 2.5e-4),
//! costs within 2e-4 relative (measured ≤ 7.9e-5), and the native solver within 1e-4 rad of the
//! verified exact optimum.

use control::lateral::LateralLaw;
use control::lateral::mpc::blocking::Blocking;
use control::lateral::mpc::condensed;
use control::lateral::mpc::horizon::{Horizon, Weights};
use control::lateral::mpc::qp::Qp;
use control::lateral::mpc::{MpcConfig, MpcError, MpcLaw, QpFailure, QpForm, QpSolver, WARN_EVERY};
use control::path::dlc;
use control::{ControllerParams, DesignError, Measurement, PathController, design};
use nalgebra::{DMatrix, DVector};
use vehicle::{Plant, PlantParams};

#[path = "support/plant_loop.rs"]
mod plant_loop;
use plant_loop::{measurement, step_plant};

const DT: f64 = 0.01;

/// Largest u_0 difference between the solvers \[rad\].
const TOL_U0: f64 = 5e-4;
/// Largest difference over the whole plan \[rad\].
const TOL_PLAN: f64 = 5e-4;
/// Largest relative cost difference.
const TOL_COST: f64 = 2e-4;
/// Largest distance of the native block values from the verified exact optimum \[rad\].
const TOL_EXACT: f64 = 1e-4;

/// The blocked QP of `hz` as dense P, q, A, b (the data both solvers are given).
fn blocked_qp(
    hz: &Horizon,
    w: &Weights,
) -> (DMatrix<f64>, DVector<f64>, DMatrix<f64>, DVector<f64>) {
    let n = hz.n;
    let blk = Blocking::schedule(n);
    let nb = blk.blocks();
    let mut sc = condensed::Scratch::new(n);
    let (mut pf, mut qf) = (vec![0.0; n * (n + 1) / 2], vec![0.0; n]);
    condensed::fill_cost(hz, w, &mut sc, &mut pf, &mut qf);
    let (mut pb, mut qb) = (vec![0.0; nb * (nb + 1) / 2], vec![0.0; nb]);
    blk.compress(&pf, &qf, &mut pb, &mut qb);
    let mut b = vec![0.0; condensed::rows(nb)];
    condensed::fill_rhs(hz, nb, &mut b);
    let p = DMatrix::from_fn(nb, nb, |i, j| pb[i.max(j) * (i.max(j) + 1) / 2 + i.min(j)]);
    let mut a = DMatrix::zeros(b.len(), nb);
    for (c, col) in condensed::a_matrix(nb).into_iter().enumerate() {
        for (r, v) in col {
            a[(r, c)] = v;
        }
    }
    (p, DVector::from_vec(qb), a, DVector::from_vec(b))
}

/// The exact optimum of the blocked QP on the active set of block values `v` (rows within 1e-7
/// rad of their bound): the KKT system solved by SVD (active rows may be dependent), accepted if
/// it is feasible (1e-12) with multipliers ≥ −1e-9 of the largest; else None.
fn exact_optimum(hz: &Horizon, w: &Weights, v: &[f64]) -> Option<DVector<f64>> {
    let (p, q, a, b) = blocked_qp(hz, w);
    let nb = p.nrows();
    let slack = &b - &a * DVector::from_row_slice(v);
    let act: Vec<usize> = (0..b.len()).filter(|&r| slack[r] < 1e-7).collect();
    let k = act.len();
    let mut kkt = DMatrix::zeros(nb + k, nb + k);
    kkt.view_mut((0, 0), (nb, nb)).copy_from(&p);
    let mut rhs = DVector::zeros(nb + k);
    rhs.rows_mut(0, nb).copy_from(&(-&q));
    for (i, &r) in act.iter().enumerate() {
        for c in 0..nb {
            kkt[(nb + i, c)] = a[(r, c)];
            kkt[(c, nb + i)] = a[(r, c)];
        }
        rhs[nb + i] = b[r];
    }
    let sol = kkt.svd(true, true).solve(&rhs, 1e-14).ok()?;
    let x = sol.rows(0, nb).into_owned();
    let lam = sol.rows(nb, k);
    let lmax = lam.iter().fold(1e-300, |m: f64, l| m.max(l.abs()));
    let feasible = (&a * &x - &b).iter().all(|&e| e <= 1e-12);
    (feasible && lam.iter().all(|&l| l >= -1e-9 * lmax)).then_some(x)
}

fn law(c: &PathController) -> &MpcLaw {
    match c.lateral() {
        LateralLaw::Mpc(m) => m,
        other => panic!("not the MPC: {other:?}"),
    }
}

#[derive(Debug, Default)]
struct Agreement {
    samples: usize,
    active: usize,
    u0: f64,
    plan: f64,
    cost: f64,
    native_lower: f64,
    clarabel_lower: f64,
    native_iter: u32,
    clarabel_iter: u32,
    /// Native solves accepted at the reduced tolerances.
    reduced: usize,
    /// Blocked form: samples whose exact optimum was verified, and the largest distance of each
    /// solver's block values from it \[rad\].
    verified: usize,
    native_exact: f64,
    clarabel_exact: f64,
}

/// The DLC on today's plant with controller 5 (clarabel, `form`), steering-rate limit `rate`
/// \[rad/s\]; at each sample the native solver solves the same QP.
fn compare(form: QpForm, rate: f64) -> Agreement {
    let p = ControllerParams {
        controller: 5,
        steer_rate_max: rate,
        mpc_qp_solver: 1,
        ..ControllerParams::default()
    };
    let cfg = MpcConfig::from_params(&p, form);
    assert_eq!(cfg.solver, QpSolver::Clarabel);
    let mpc = MpcLaw::new(cfg).unwrap();
    let mut native = Qp::with_solver(
        form,
        QpSolver::Native,
        mpc.horizon(),
        &cfg.weights,
        cfg.budget,
    )
    .unwrap();
    let mut ctrl = PathController::new(p, dlc(), LateralLaw::Mpc(Box::new(mpc))).unwrap();
    let d = PlantParams::default();
    let mut plant_params = PlantParams {
        m: 1410.0,
        iz: d.iz * 1410.0 / d.m,
        vx0: p.v_cruise,
        steer_rate_max: rate,
        ..d
    };
    plant_params.tyre.lky = 0.8;
    let mut plant = Plant::new(&plant_params).unwrap();
    let mut plan = vec![0.0; cfg.horizon];
    let mut a = Agreement::default();
    for _ in 0..1200 {
        let o = plant.outputs();
        let meas = measurement(&o);
        let cmd = ctrl.step(&meas, DT).unwrap();
        let l = law(&ctrl);
        assert!(l.stats().last_failure.is_none(), "clarabel failed");
        let hz = l.horizon();
        native
            .solve(hz, &cfg.weights, &mut plan)
            .unwrap_or_else(|e| panic!("native solver failed at sample {}: {e}", a.samples));
        assert!(hz.feasible(&plan, 1e-9), "native plan infeasible");
        let reference = l.plan();
        a.samples += 1;
        a.u0 = a.u0.max((plan[0] - reference[0]).abs());
        for (x, y) in plan.iter().zip(reference) {
            a.plan = a.plan.max((x - y).abs());
        }
        let (jn, jc) = (
            hz.cost(&plan, &cfg.weights),
            hz.cost(reference, &cfg.weights),
        );
        a.cost = a.cost.max((jn - jc).abs() / jn.min(jc));
        a.native_lower = a.native_lower.max((jc - jn) / jc);
        a.clarabel_lower = a.clarabel_lower.max((jn - jc) / jc);
        if (0..hz.n).any(|k| {
            let prev = if k == 0 { hz.u_prev } else { reference[k - 1] };
            hz.bound - reference[k].abs() < 1e-6
                || hz.rate_bound(k) - (reference[k] - prev).abs() < 1e-6
        }) {
            a.active += 1;
        }
        if form == QpForm::Blocked {
            let blk = Blocking::schedule(hz.n);
            let starts = |u: &[f64]| -> Vec<f64> {
                (0..blk.blocks()).map(|k| u[blk.range(k).start]).collect()
            };
            let (vn, vc) = (starts(&plan), starts(reference));
            if let Some(x) = exact_optimum(hz, &cfg.weights, &vn) {
                a.verified += 1;
                for k in 0..x.len() {
                    a.native_exact = a.native_exact.max((vn[k] - x[k]).abs());
                    a.clarabel_exact = a.clarabel_exact.max((vc[k] - x[k]).abs());
                }
            }
        }
        a.native_iter = a.native_iter.max(native.iterations);
        a.reduced += usize::from(native.reduced);
        a.clarabel_iter = a.clarabel_iter.max(l.stats().iterations);
        if cmd.path_end_reached {
            break;
        }
        step_plant(&mut plant, &cmd, 0.75, DT).unwrap();
    }
    if form == QpForm::Blocked {
        println!(
            "{form:?}, rate {rate:.3} rad/s: exact optimum verified at {} samples: native within {:.2e} rad of it, clarabel within {:.2e} rad",
            a.verified, a.native_exact, a.clarabel_exact
        );
    }
    println!(
        "{form:?}, rate {rate:.3} rad/s: {} samples ({} with an active constraint): u_0 differs ≤ {:.2e} rad, plan ≤ {:.2e} rad, cost ≤ {:.2e} relative (native lower by ≤ {:.2e}, clarabel lower by ≤ {:.2e}); iterations ≤ {} native, ≤ {} clarabel; {} native solves at the reduced tolerances",
        a.samples,
        a.active,
        a.u0,
        a.plan,
        a.cost,
        a.native_lower,
        a.clarabel_lower,
        a.native_iter,
        a.clarabel_iter,
        a.reduced
    );
    a
}

fn check(a: &Agreement) {
    assert!(a.samples > 1000, "{a:?}");
    assert!(a.u0 < TOL_U0, "u_0 differs by {:.3e} rad", a.u0);
    assert!(a.plan < TOL_PLAN, "plans differ by {:.3e} rad", a.plan);
    assert!(a.cost < TOL_COST, "costs differ by {:.3e}", a.cost);
    assert!(
        a.native_exact < TOL_EXACT,
        "native plan {:.3e} rad from the exact optimum",
        a.native_exact
    );
}

#[test]
fn blocked_plans_agree_with_clarabel_in_the_dlc() {
    let a = compare(QpForm::Blocked, 30f64.to_radians());
    check(&a);
    assert!(
        a.verified > 900,
        "exact optimum verified at {} samples only",
        a.verified
    );
}

#[test]
fn blocked_plans_agree_with_clarabel_with_active_constraints() {
    let a = compare(QpForm::Blocked, 0.12);
    check(&a);
    assert!(
        a.active > 100,
        "constraints active in {} plans only",
        a.active
    );
    assert!(
        a.verified > 700,
        "exact optimum verified at {} samples only",
        a.verified
    );
}

#[test]
fn condensed_plans_agree_with_clarabel_in_the_dlc() {
    check(&compare(QpForm::Condensed, 30f64.to_radians()));
}

#[test]
fn condensed_plans_agree_with_clarabel_with_active_constraints() {
    let a = compare(QpForm::Condensed, 0.12);
    check(&a);
    assert!(
        a.active > 100,
        "constraints active in {} plans only",
        a.active
    );
}

fn native_params() -> ControllerParams {
    ControllerParams {
        controller: 5,
        mpc_qp_solver: 2,
        ..ControllerParams::default()
    }
}

#[test]
fn the_native_solver_refuses_the_sparse_form() {
    let err = MpcLaw::design(&native_params(), QpForm::Sparse).unwrap_err();
    assert_eq!(
        err,
        MpcError::SolverForm {
            solver: QpSolver::Native,
            form: QpForm::Sparse
        }
    );
    let text = err.to_string();
    assert!(text.contains("Native") && text.contains("Sparse"), "{text}");
    // The dense forms are accepted, and the FMU's path (design::build) selects the native solver.
    for form in [QpForm::Blocked, QpForm::Condensed] {
        assert_eq!(
            MpcLaw::design(&native_params(), form).unwrap().solver(),
            QpSolver::Native
        );
    }
    let built = design::build(native_params(), dlc()).unwrap().controller;
    assert_eq!(law(&built).solver(), QpSolver::Native);
}

#[test]
fn an_invalid_solver_code_is_refused_with_its_name() {
    for code in [0, 3, -1] {
        let p = ControllerParams {
            mpc_qp_solver: code,
            ..native_params()
        };
        match design::build(p, dlc()) {
            Err(DesignError::Param(e)) => {
                assert_eq!(e.name, "mpc_qp_solver");
                assert!(e.to_string().contains("must be 1 (clarabel) or 2"), "{e}");
            }
            Err(e) => panic!("mpc_qp_solver = {code}: {e}"),
            Ok(_) => panic!("mpc_qp_solver = {code} accepted"),
        }
    }
    // Not read, not checked: another controller ignores it.
    let p = ControllerParams {
        controller: 4,
        mpc_qp_solver: 3,
        ..ControllerParams::default()
    };
    assert!(design::build(p, dlc()).is_ok());
}

#[test]
fn an_exhausted_budget_falls_back_with_a_warning() {
    let p = ControllerParams {
        mpc_max_iter: 1.0,
        ..native_params()
    };
    let mut c = design::build(p, dlc()).unwrap().controller;
    let path = c.path().clone();
    let mut warnings = 0;
    for i in 0..(WARN_EVERY as usize + 5) {
        let s = 55.0 + 0.248 * i as f64;
        let (x, y) = path.point_at(s);
        let psi = path.heading_at(s);
        let m = Measurement {
            x: x - 0.2 * psi.sin(),
            y: y + 0.2 * psi.cos(),
            psi,
            vx: 24.8,
            vy: 0.0,
            r: 24.8 * path.kappa_at(s),
        };
        let cmd = c.step(&m, DT).unwrap();
        assert!(cmd.delta_cmd.is_finite());
        let l = law(&c);
        assert_eq!(l.stats().last_failure, Some(QpFailure::IterationLimit));
        assert_eq!(l.stats().fallbacks, i as u64 + 1);
        assert_eq!(l.stats().iterations, 1);
        if let Some(w) = l.warning() {
            warnings += 1;
            assert!(w.to_string().contains("iteration budget exhausted"), "{w}");
        }
    }
    assert_eq!(warnings, 2, "a warning at samples 0 and {WARN_EVERY}");
}
