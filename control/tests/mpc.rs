//! Controller 5's MPC law, sample by sample: the unconstrained QP equals the finite-horizon LQ
//! solution computed independently (dynamic programming on the augmented state), the condensed
//! and sparse forms agree with and without active constraints, forced QP failures give the
//! documented fallback and throttled warnings, the saved state continues bit-identically, and
//! bad parameters are refused with a clear error.

use control::design;
use control::lateral::LateralLaw;
use control::lateral::mpc::horizon::Horizon;
use control::lateral::mpc::model::V5;
use control::lateral::mpc::{Fallback, MpcConfig, MpcLaw, QpFailure, QpForm, WARN_EVERY};
use control::path::dlc;
use control::{Command, ControllerParams, DesignError, Measurement, PathController};
use nalgebra::{SMatrix, SVector};

const H: f64 = 0.01;

/// Controller 5 with clarabel (`mpc_qp_solver` = 1): these tests pin the clarabel path (the
/// sparse form, which only clarabel solves, and its budget and fallback behaviour); the native
/// solver, the default, has its own in `mpc_native.rs` and `mpc_closed_loop.rs`.
fn params() -> ControllerParams {
    ControllerParams {
        controller: 5,
        mpc_qp_solver: 1,
        ..ControllerParams::default()
    }
}

fn controller(p: ControllerParams, form: QpForm) -> PathController {
    let law = MpcLaw::design(&p, form).unwrap();
    PathController::new(p, dlc(), LateralLaw::Mpc(Box::new(law))).unwrap()
}

/// As [`controller`] without the disturbance estimate (T_w = 0): the synthetic measurements of
/// the QP tests do not follow any vehicle's dynamics, so an estimate would only chase them.
fn controller_without_estimate(p: ControllerParams, form: QpForm) -> PathController {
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

/// A vehicle at arc length s with lateral offset `dy`, heading error `dpsi`, 24.8 m/s.
fn meas_at(c: &PathController, s: f64, dy: f64, dpsi: f64) -> Measurement {
    meas_at_speed(c, s, dy, dpsi, 24.8)
}

/// As [`meas_at`] at speed `vx`, turning with the path (r = vx ρ(s), v_y = 0).
fn meas_at_speed(c: &PathController, s: f64, dy: f64, dpsi: f64, vx: f64) -> Measurement {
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

fn drive(c: &mut PathController, i0: usize, n: usize, dy: f64) -> Vec<Command> {
    (i0..i0 + n)
        .map(|i| {
            let s = 50.0 + 0.248 * i as f64;
            let m = meas_at(c, s, dy * (0.3 * i as f64 * H).cos(), 0.01);
            c.step(&m, H).unwrap()
        })
        .collect()
}

type M6 = SMatrix<f64, 6, 6>;
type V6 = SVector<f64, 6>;

/// The finite-horizon LQ solution of `hz` by dynamic programming on z = [x; u_{k−1}]:
/// V_k(z) = zᵀ S_k z + 2 s_kᵀ z + c, u_k = −K_k z_k − f_k; then simulated forward from
/// z_0 = [x_0; u_{−1}]. Independent of the QP builders: it reads the horizon's raw data.
fn lq_by_dynamic_programming(
    hz: &Horizon,
    q_ey: f64,
    q_epsi: f64,
    r: f64,
    r_delta: f64,
) -> Vec<f64> {
    let n = hz.n;
    let lift = |x: &V5, u: f64| V6::new(x[0], x[1], x[2], x[3], x[4], u);
    let mut w = M6::zeros();
    w[(0, 0)] = q_ey;
    w[(1, 1)] = q_epsi;
    // Terminal cost on x only.
    let mut s_mat = M6::zeros();
    s_mat.fixed_view_mut::<5, 5>(0, 0).copy_from(&hz.terminal);
    let xr = lift(&hz.x_ref[n], 0.0);
    let mut s_vec = -(s_mat * xr);
    let mut gains = vec![(V6::zeros(), 0.0); n];
    for k in (0..n).rev() {
        let st = &hz.steps[k];
        let mut a = M6::zeros();
        a.fixed_view_mut::<5, 5>(0, 0).copy_from(&st.phi);
        let b = lift(&st.gamma, 1.0);
        let c = lift(&hz.affine(k), 0.0);
        // Stage cost.
        let wk = if k == 0 { M6::zeros() } else { w };
        let xr = lift(&hz.x_ref[k], 0.0);
        let mut lzz = wk;
        lzz[(5, 5)] += r_delta;
        let mut lzu = V6::zeros();
        lzu[5] = -r_delta;
        let luu = r + r_delta;
        let lz = -(wk * xr);
        let lu = -r * hz.u_ref[k];
        // Plus V_{k+1}(a z + b u + c).
        let sc = s_mat * c + s_vec;
        let huu = luu + (b.transpose() * s_mat * b)[0];
        let hzu = lzu + a.transpose() * s_mat * b;
        let hzz = lzz + a.transpose() * s_mat * a;
        let gz = lz + a.transpose() * sc;
        let gu = lu + b.dot(&sc);
        let kk = hzu / huu;
        let f = gu / huu;
        gains[k] = (kk, f);
        s_mat = hzz - hzu * hzu.transpose() / huu;
        s_vec = gz - hzu * gu / huu;
    }
    let mut z = lift(&hz.x0, hz.u_prev);
    let mut u = Vec::with_capacity(n);
    for (k, (kk, f)) in gains.iter().enumerate() {
        let uk = -kk.dot(&z) - f;
        let st = &hz.steps[k];
        let x = V5::new(z[0], z[1], z[2], z[3], z[4]);
        let xn = st.phi * x + st.gamma * uk + hz.affine(k);
        z = lift(&xn, uk);
        u.push(uk);
    }
    u
}

#[test]
fn unconstrained_mpc_equals_the_finite_horizon_lq_solution() {
    // The fastest steering rate the parameters allow, so that small errors leave every
    // constraint inactive (checked below).
    let p = ControllerParams {
        steer_rate_max: 10.0,
        ..params()
    };
    for form in [QpForm::Condensed, QpForm::Sparse] {
        let mut c = controller_without_estimate(p, form);
        // Small errors along the DLC at 15 m/s (at 25 m/s the rollover bound of eq. 38 comes
        // close to the steering the curvature needs): no constraint is active (checked).
        let (mut worst_first, mut worst_plan, mut worst_cost): (f64, f64, f64) = (0.0, 0.0, 0.0);
        let mut checked = 0;
        for i in 0..1000 {
            let (t, s) = (i as f64 * H, 50.0 + 0.15 * i as f64);
            let m = meas_at_speed(&c, s, 0.05 * (0.7 * t).sin(), 0.002, 15.0);
            c.step(&m, H).unwrap();
            if i % 50 != 25 {
                continue;
            }
            checked += 1;
            let m = law(&c);
            let hz = m.horizon();
            let plan = m.plan();
            assert!(m.stats().last_failure.is_none());
            for k in 0..hz.n {
                let prev = if k == 0 { hz.u_prev } else { plan[k - 1] };
                assert!(
                    plan[k].abs() < 0.9 * hz.bound,
                    "s {s} k {k}: {} vs {}",
                    plan[k],
                    hz.bound
                );
                assert!(
                    (plan[k] - prev).abs() < 0.9 * hz.rate_bound(k),
                    "s {s} k {k}: rate"
                );
            }
            let w = m.config().weights;
            let lq = lq_by_dynamic_programming(hz, w.q_ey, w.q_epsi, w.r, w.r_delta);
            worst_first = worst_first.max((plan[0] - lq[0]).abs());
            for k in 0..hz.n {
                worst_plan = worst_plan.max((plan[k] - lq[k]).abs());
            }
            // The DP's inputs are the exact optimum: the QP's cost is not lower, and only by
            // the solver's tolerance higher.
            let (jq, jl) = (hz.cost(plan, &w), hz.cost(&lq, &w));
            assert!(
                jl <= jq * (1.0 + 1e-12),
                "s {s}: LQ cost {jl} above the QP's {jq}"
            );
            worst_cost = worst_cost.max((jq - jl) / jl);
        }
        assert_eq!(checked, 20);
        println!(
            "{form:?}: |u_0 QP − LQ| ≤ {worst_first:.3e} rad, plan ≤ {worst_plan:.3e} rad, relative cost excess ≤ {worst_cost:.3e}"
        );
        assert!(
            worst_first < 1e-7,
            "{form:?}: u_0 differs by {worst_first:.3e} rad"
        );
        assert!(
            worst_plan < 1e-7,
            "{form:?}: plan differs by {worst_plan:.3e} rad"
        );
        assert!(worst_cost < 1e-12, "{form:?}: cost excess {worst_cost:.3e}");
    }
}

#[test]
fn condensed_and_sparse_agree_with_active_constraints() {
    // At a 0.5° heading tolerance (mpc_q_epsi 13131). With the default 0.125° (16 times the
    // weight) the two forms' δ_cmd differ by up to 8.8e-6 rad: the same optimum within the
    // solver's tolerance on a worse-conditioned cost, above this test's 1e-6 rad.
    let p = ControllerParams {
        mpc_q_epsi: control::params::bryson(0.5f64.to_radians()),
        ..params()
    };
    let mut a = controller_without_estimate(p, QpForm::Condensed);
    let mut b = controller_without_estimate(p, QpForm::Sparse);
    let mut active = 0;
    let (mut worst, mut worst_first, mut worst_cost): (f64, f64, f64) = (0.0, 0.0, 0.0);
    // 1.5 m off the path: the rate bound is active at the start of every plan.
    for i in 0..60 {
        let s = 50.0 + 0.248 * i as f64;
        let ma = meas_at(&a, s, 1.5, 0.0);
        let (ca, cb) = (a.step(&ma, H).unwrap(), b.step(&ma, H).unwrap());
        let (la, lb) = (law(&a), law(&b));
        let hz = la.horizon();
        assert!(hz.feasible(la.plan(), 1e-9) && lb.horizon().feasible(lb.plan(), 1e-9));
        let plan = la.plan();
        if (0..hz.n).any(|k| {
            let prev = if k == 0 { hz.u_prev } else { plan[k - 1] };
            hz.bound - plan[k].abs() < 1e-6 || hz.rate_bound(k) - (plan[k] - prev).abs() < 1e-6
        }) {
            active += 1;
        }
        for (x, y) in la.plan().iter().zip(lb.plan()) {
            worst = worst.max((x - y).abs());
        }
        worst_first = worst_first.max((ca.delta_cmd - cb.delta_cmd).abs());
        let w = la.config().weights;
        let (ja, jb) = (hz.cost(la.plan(), &w), hz.cost(lb.plan(), &w));
        worst_cost = worst_cost.max((ja - jb).abs() / ja.min(jb));
    }
    println!(
        "condensed vs sparse: δ_cmd differs ≤ {worst_first:.3e} rad, plan ≤ {worst:.3e} rad, cost ≤ {worst_cost:.3e} relative; {active} of 60 plans with an active constraint"
    );
    // Equal optima up to the solver's tolerance (a relative gap of 1e-8): the cost agrees
    // closely; the plan's later moves lie in flat directions of the cost and agree less.
    assert!(worst_first < 1e-6, "δ_cmd differs by {worst_first:.3e}");
    assert!(worst < 1e-4, "plans differ by {worst:.3e}");
    assert!(worst_cost < 1e-7, "costs differ by {worst_cost:.3e}");
    assert!(active > 30, "constraints active in {active} plans only");
}

#[test]
fn iteration_cap_of_one_falls_back_to_the_reference_then_warns_once_per_interval() {
    let p = ControllerParams {
        mpc_max_iter: 1.0,
        ..params()
    };
    let mut c = controller(p, QpForm::default());
    let n = 2 * WARN_EVERY as usize + 5;
    let mut warnings = Vec::new();
    let mut prev = 0.0;
    for i in 0..n {
        let s = 55.0 + 0.248 * i as f64;
        let cmd = c.step(&meas_at(&c, s, 0.2, 0.0), H).unwrap();
        let m = law(&c);
        let st = m.stats();
        assert_eq!(st.fallbacks, i as u64 + 1);
        assert_eq!(
            st.last_failure,
            Some(QpFailure::Status(
                clarabel::solver::SolverStatus::MaxIterations
            ))
        );
        // No plan ever: the reference steering, rate- and magnitude-limited.
        let hz = m.horizon();
        let expect = hz.u_ref[0]
            .clamp(prev - hz.rate_first, prev + hz.rate_first)
            .clamp(-hz.bound, hz.bound);
        assert!((cmd.delta_cmd - expect).abs() < 1e-15, "sample {i}");
        prev = cmd.delta_cmd;
        if let Some(w) = m.warning() {
            assert_eq!(w.source, Fallback::Reference);
            warnings.push((i, w.suppressed));
            assert!(w.to_string().contains("MaxIterations"), "{w}");
        }
    }
    assert_eq!(
        warnings,
        vec![
            (0, 0),
            (WARN_EVERY as usize, WARN_EVERY - 1),
            (2 * WARN_EVERY as usize, WARN_EVERY - 1)
        ]
    );
}

#[test]
fn failing_qp_follows_the_previous_plan_shifted_by_its_age() {
    // A normal controller computes a plan; its state goes into one whose QP always fails.
    let mut good = controller(params(), QpForm::default());
    drive(&mut good, 0, 30, 0.3);
    let plan = law(&good).plan().to_vec();
    let mut saved = Vec::new();
    good.save(&mut saved);
    let failing = ControllerParams {
        mpc_time_limit: 1e-9,
        ..params()
    };
    let mut bad = controller(failing, QpForm::default());
    bad.restore(&saved).unwrap();
    let dt_p = params().mpc_dt;
    // The restored previous command u_{−1} (value 1 of the MPC's state).
    let mut prev = saved[control::controller::STATE_LEN + 1];
    for j in 0..((plan.len() as f64 * dt_p / H) as usize + 20) {
        let cmd = drive(&mut bad, 30 + j, 1, 0.3)[0];
        let m = law(&bad);
        assert!(matches!(m.stats().last_failure, Some(QpFailure::Status(_))));
        let hz = m.horizon();
        let age = (j + 1) as f64 * H;
        let k = (age / dt_p + 1e-9).floor() as usize;
        let target = if k < plan.len() { plan[k] } else { hz.u_ref[0] };
        let expect = target
            .clamp(prev - hz.rate_first, prev + hz.rate_first)
            .clamp(-hz.bound, hz.bound);
        assert!(
            (cmd.delta_cmd - expect).abs() < 1e-15,
            "sample {j}: {} vs {expect}",
            cmd.delta_cmd
        );
        prev = cmd.delta_cmd;
    }
}

#[test]
fn saved_state_continues_bit_identically() {
    let mut a = design::build(params(), dlc()).unwrap().controller;
    drive(&mut a, 0, 40, 0.4);
    let mut saved = Vec::new();
    a.save(&mut saved);
    assert_eq!(saved.len(), a.state_len());
    let mut b = design::build(params(), dlc()).unwrap().controller;
    b.restore(&saved).unwrap();
    let ca = drive(&mut a, 40, 150, 0.4);
    let cb = drive(&mut b, 40, 150, 0.4);
    for (i, (x, y)) in ca.iter().zip(&cb).enumerate() {
        assert_eq!(x.delta_cmd.to_bits(), y.delta_cmd.to_bits(), "sample {i}");
        assert_eq!(x.fx_cmd.to_bits(), y.fx_cmd.to_bits(), "sample {i}");
    }
    // A clone continues identically too (the solver is rebuilt from the design data).
    let mut c = a.clone();
    let (x, y) = (drive(&mut a, 190, 5, 0.4), drive(&mut c, 190, 5, 0.4));
    assert!(
        x.iter()
            .zip(&y)
            .all(|(x, y)| x.delta_cmd.to_bits() == y.delta_cmd.to_bits())
    );
}

#[test]
fn restore_rejects_an_invalid_mpc_state() {
    let mut a = design::build(params(), dlc()).unwrap().controller;
    drive(&mut a, 0, 10, 0.4);
    let mut saved = Vec::new();
    a.save(&mut saved);
    let base = control::controller::STATE_LEN;
    for (offset, value) in [
        (0, 2.0),
        (2, 0.5),
        (3, -1.0),
        (4, 1.5),
        (5, 1e9),
        (8, 0.0),
        (8, 1e6),
        (9, f64::INFINITY),
        (13, 0.5),
        (14, 2.0),
        (15, -0.01),
    ] {
        let mut bad = saved.clone();
        bad[base + offset] = value;
        let mut before = Vec::new();
        a.save(&mut before);
        let e = a.restore(&bad).unwrap_err();
        assert!(
            e.to_string().contains(&format!("value {}", base + offset)),
            "{e}"
        );
        let mut after = Vec::new();
        a.save(&mut after);
        assert_eq!(before, after, "state changed by a refused restore");
    }
}

#[test]
fn bad_parameters_are_refused_with_the_name() {
    let d = params();
    for (name, value, p) in [
        (
            "mpc_horizon",
            0.0,
            ControllerParams {
                mpc_horizon: 0.0,
                ..d
            },
        ),
        (
            "mpc_horizon",
            2.5,
            ControllerParams {
                mpc_horizon: 2.5,
                ..d
            },
        ),
        (
            "mpc_horizon",
            f64::NAN,
            ControllerParams {
                mpc_horizon: f64::NAN,
                ..d
            },
        ),
        ("mpc_dt", 0.0, ControllerParams { mpc_dt: 0.0, ..d }),
        ("mpc_dt", -0.05, ControllerParams { mpc_dt: -0.05, ..d }),
        (
            "mpc_dt",
            f64::NAN,
            ControllerParams {
                mpc_dt: f64::NAN,
                ..d
            },
        ),
        (
            "mpc_max_iter",
            0.0,
            ControllerParams {
                mpc_max_iter: 0.0,
                ..d
            },
        ),
        ("mpc_r", 0.0, ControllerParams { mpc_r: 0.0, ..d }),
        (
            "mpc_q_ey",
            f64::INFINITY,
            ControllerParams {
                mpc_q_ey: f64::INFINITY,
                ..d
            },
        ),
        (
            "mpc_time_limit",
            -1.0,
            ControllerParams {
                mpc_time_limit: -1.0,
                ..d
            },
        ),
        (
            "steer_tau",
            0.0,
            ControllerParams {
                steer_tau: 0.0,
                ..d
            },
        ),
    ] {
        match design::build(p, dlc()) {
            Err(DesignError::Param(e)) => {
                assert_eq!(e.name, name);
                assert!(
                    e.to_string().starts_with(&format!("parameter {name} = ")),
                    "{e}"
                );
            }
            Err(e) => panic!("{name} = {value}: {e}"),
            Ok(_) => panic!("{name} = {value} accepted"),
        }
    }
}
