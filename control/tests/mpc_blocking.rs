//! Controller 5's default QP, the condensed form with move blocking: without active constraints
//! its plan is the exact optimum of the full problem's cost over plans that are constant on the
//! blocks (computed independently here from `Horizon::cost`, which knows nothing of blocking),
//! and with active constraints its plans are blocked, feasible, and cost no less than the full
//! condensed form's optimum.

use control::lateral::LateralLaw;
use control::lateral::mpc::blocking::Blocking;
use control::lateral::mpc::horizon::Horizon;
use control::lateral::mpc::qp::Qp;
use control::lateral::mpc::{MpcConfig, MpcLaw, QpForm};
use control::path::dlc;
use control::{ControllerParams, Measurement, PathController};
use nalgebra::{DMatrix, DVector};

const H: f64 = 0.01;

fn controller(p: ControllerParams, form: QpForm) -> PathController {
    // Without the disturbance estimate: the synthetic measurements follow no vehicle.
    let cfg = MpcConfig {
        t_dist: 0.0,
        ..MpcConfig::from_params(&p, form)
    };
    let law = MpcLaw::new(cfg).unwrap();
    PathController::new(p, dlc(), LateralLaw::Mpc(Box::new(law))).unwrap()
}

fn law(c: &PathController) -> &MpcLaw {
    match c.lateral() {
        LateralLaw::Mpc(m) => m,
        other => panic!("not the MPC: {other:?}"),
    }
}

/// A vehicle at arc length s, offset `dy`, heading error `dpsi`, speed `vx`, turning with the path.
fn meas(c: &PathController, s: f64, dy: f64, dpsi: f64, vx: f64) -> Measurement {
    let path = c.path();
    let (x, y) = path.point_at(s);
    let psi = path.heading_at(s);
    Measurement {
        x: x - dy * psi.sin(),
        y: y + dy * psi.cos(),
        psi: psi + dpsi,
        vx,
        vy: 0.0,
        r: vx * path.kappa_at(s),
    }
}

/// The minimiser over block values v of the full cost J(T v), with J read off `Horizon::cost`
/// (a quadratic: its Hessian and gradient at 0 from exact differences of J).
fn blocked_optimum(hz: &Horizon, law: &MpcLaw, blocking: &Blocking) -> Vec<f64> {
    let w = law.config().weights;
    let nb = blocking.blocks();
    let cost = |v: &DVector<f64>| {
        let mut u = vec![0.0; hz.n];
        blocking.expand(v.as_slice(), &mut u);
        hz.cost(&u, &w)
    };
    let e = |i: usize| DVector::from_fn(nb, |k, _| if k == i { 1.0 } else { 0.0 });
    let zero = DVector::zeros(nb);
    let j0 = cost(&zero);
    let mut hess = DMatrix::zeros(nb, nb);
    let mut grad = DVector::zeros(nb);
    for i in 0..nb {
        grad[i] = 0.5 * (cost(&e(i)) - cost(&(-e(i))));
        for j in 0..nb {
            hess[(i, j)] = cost(&(e(i) + e(j))) - cost(&e(i)) - cost(&e(j)) + j0;
        }
    }
    let v = hess.cholesky().expect("positive definite").solve(&(-grad));
    let mut u = vec![0.0; hz.n];
    blocking.expand(v.as_slice(), &mut u);
    u
}

#[test]
fn unconstrained_blocked_plan_is_the_optimum_over_blocked_plans() {
    // As the unconstrained LQ comparison of tests/mpc.rs: fast steering rate, 15 m/s, small
    // errors, so that no constraint is active (checked).
    let p = ControllerParams {
        controller: 5,
        steer_rate_max: 10.0,
        ..ControllerParams::default()
    };
    let mut c = controller(p, QpForm::Blocked);
    let blocking = Blocking::schedule(p.mpc_horizon as usize);
    assert!(blocking.blocks() < blocking.steps());
    let (mut worst, mut checked) = (0.0f64, 0);
    for i in 0..1000 {
        let (t, s) = (i as f64 * H, 50.0 + 0.15 * i as f64);
        let m = meas(&c, s, 0.05 * (0.7 * t).sin(), 0.002, 15.0);
        c.step(&m, H).unwrap();
        if i % 50 != 25 {
            continue;
        }
        checked += 1;
        let m = law(&c);
        let (hz, plan) = (m.horizon(), m.plan());
        assert!(m.stats().last_failure.is_none());
        for k in 0..hz.n {
            let prev = if k == 0 { hz.u_prev } else { plan[k - 1] };
            assert!(plan[k].abs() < 0.9 * hz.bound, "s {s} k {k}: magnitude");
            assert!(
                (plan[k] - prev).abs() < 0.9 * hz.rate_bound(k),
                "s {s} k {k}: rate"
            );
        }
        let opt = blocked_optimum(hz, m, &blocking);
        for k in 0..hz.n {
            worst = worst.max((plan[k] - opt[k]).abs());
        }
    }
    assert_eq!(checked, 20);
    println!("blocked QP vs the optimum over blocked plans: plan ≤ {worst:.3e} rad");
    assert!(worst < 1e-7, "plan differs by {worst:.3e} rad");
}

#[test]
fn blocked_plans_are_feasible_and_cost_no_less_than_the_full_optimum() {
    let p = ControllerParams {
        controller: 5,
        ..ControllerParams::default()
    };
    let mut c = controller(p, QpForm::Blocked);
    let blocking = Blocking::schedule(p.mpc_horizon as usize);
    let cfg = *law(&c).config();
    // The full condensed QP solved on each of the blocked law's problems.
    let mut full = Qp::new(
        QpForm::Condensed,
        law(&c).horizon(),
        &cfg.weights,
        cfg.budget,
    );
    let mut full_plan = vec![0.0; blocking.steps()];
    let (mut active, mut worst_excess) = (0, 0.0f64);
    // 1.5 m off the path: magnitude or rate bounds are active in the plans (counted).
    for i in 0..60 {
        let s = 50.0 + 0.248 * i as f64;
        let m = meas(&c, s, 1.5, 0.0, 24.8);
        c.step(&m, H).unwrap();
        let l = law(&c);
        let (hz, plan) = (l.horizon(), l.plan());
        assert!(l.stats().last_failure.is_none());
        assert!(
            hz.feasible(plan, 1e-9),
            "sample {i}: blocked plan infeasible"
        );
        for blk in 0..blocking.blocks() {
            let r = blocking.range(blk);
            assert!(plan[r.clone()].iter().all(|&u| u == plan[r.start]));
        }
        if (0..hz.n).any(|k| {
            let prev = if k == 0 { hz.u_prev } else { plan[k - 1] };
            hz.bound - plan[k].abs() < 1e-6 || hz.rate_bound(k) - (plan[k] - prev).abs() < 1e-6
        }) {
            active += 1;
        }
        full.solve(hz, &cfg.weights, &mut full_plan).unwrap();
        assert!(hz.feasible(&full_plan, 1e-9));
        let (jb, jf) = (
            hz.cost(plan, &cfg.weights),
            hz.cost(&full_plan, &cfg.weights),
        );
        // Within the solvers' relative tolerance (1e-8) the blocked optimum is not below the
        // full one: it minimises over a subset of the full problem's plans.
        assert!(
            jb >= jf * (1.0 - 1e-7),
            "sample {i}: blocked cost {jb} below the full optimum {jf}"
        );
        worst_excess = worst_excess.max((jb - jf) / jf);
    }
    println!(
        "blocked vs full condensed on the same problems: {active} of 60 plans with an active constraint; blocked cost excess ≤ {worst_excess:.3e} relative"
    );
    assert!(active > 30, "constraints active in {active} plans only");
}
