//! PathController with `controller = 5` (LTV MPC) through its C ABI: bad MPC parameters fail
//! exit of initialization with the parameter's name, a QP that always fails gives the fallback
//! command with the `mpc_fallbacks` count and at most one logged warning per 100 samples, and the
//! FMU state (with the MPC's command history and previous plan) continues bit-identically in
//! another instance.

use fmi2::sys::*;
use fmi2::testing::Level;

mod common;
use common::{Ctrl, feed};

/// An instance running controller 5, with logging on or off.
fn mpc(logging: bool) -> Ctrl {
    let c = Ctrl::with("mpc", logging, None);
    assert_eq!(c.set_integer("controller", 5), 0);
    c
}

#[test]
fn bad_mpc_parameters_fail_exit_initialization_with_the_name() {
    for (name, value) in [("mpc_horizon", 2.5), ("mpc_max_iter", 10.5)] {
        let c = mpc(false);
        assert_eq!(c.set_real(name, value), 0);
        assert_eq!(c.try_init(), fmi2Status_fmi2Error, "{name} = {value}");
        let errors = c.errors();
        assert!(
            errors.iter().any(|e| e.contains(name)),
            "{name}: {errors:?}"
        );
    }
    // Outside the declared range (horizon 0, dt ≤ 0, NaN): rejected when set, value unchanged
    // (the instance then initialises with the defaults).
    let c = mpc(false);
    for (name, value) in [
        ("mpc_horizon", 0.0),
        ("mpc_dt", 0.0),
        ("mpc_dt", -0.05),
        ("mpc_dt", f64::NAN),
    ] {
        assert_eq!(c.set_real(name, value), fmi2Status_fmi2Error, "{name}");
    }
    feed(&c, 0.0, 0.0);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    assert_eq!((c.real("mpc_horizon"), c.real("mpc_dt")), (40.0, 0.05));
}

#[test]
fn the_native_qp_solver_runs_and_bad_codes_are_refused() {
    let c = mpc(false);
    for bad in [0, 3] {
        assert_eq!(
            c.set_integer("mpc_qp_solver", bad),
            fmi2Status_fmi2Error,
            "{bad}"
        );
    }
    assert_eq!(c.set_integer("mpc_qp_solver", 2), 0);
    feed(&c, 0.0, 0.3);
    assert_eq!(c.try_init(), fmi2Status_fmi2OK);
    let h = 0.01;
    for i in 0..100 {
        let t = i as f64 * h;
        feed(&c, t, 0.3);
        assert_eq!(c.step(t, h), fmi2Status_fmi2OK, "step {i}");
        assert!(
            c.real("mpc_iterations") >= 1.0,
            "step {i}: the QP was solved"
        );
    }
    assert_eq!(c.real("mpc_fallbacks"), 0.0);
    assert_eq!(c.integer("mpc_qp_solver"), 2);
}

#[test]
fn failing_qp_falls_back_counts_and_warns_once_per_100_samples() {
    // Both QP solvers: each names its own reason for the exhausted budget.
    for (solver, reason) in [(2, "iteration budget exhausted"), (1, "MaxIterations")] {
        let c = mpc(true);
        assert_eq!(c.set_integer("mpc_qp_solver", solver), 0);
        assert_eq!(c.set_real("mpc_max_iter", 1.0), 0);
        feed(&c, 0.0, 0.3);
        assert_eq!(c.try_init(), fmi2Status_fmi2OK);
        c.clear_logs();
        let h = 0.01;
        for i in 0..250 {
            let t = i as f64 * h;
            feed(&c, t, 0.3);
            assert_eq!(c.step(t, h), fmi2Status_fmi2OK, "solver {solver}, step {i}");
            assert_eq!(c.real("mpc_fallbacks"), (i + 1) as f64);
            let d = c.real("delta_cmd");
            assert!(d.is_finite() && d.abs() <= c.real("delta_limit"));
        }
        let warnings: Vec<_> = c
            .logs()
            .into_iter()
            .filter(|r| r.level == Level::Warn)
            .map(|r| r.message)
            .collect();
        assert_eq!(warnings.len(), 3, "solver {solver}: {warnings:?}");
        assert!(
            warnings.iter().all(|w| w.contains(reason)),
            "solver {solver}: {warnings:?}"
        );
    }
}

#[test]
fn mpc_fmu_state_restores_into_another_instance_bit_exactly() {
    let a = mpc(false);
    feed(&a, 0.0, 0.3);
    assert_eq!(a.try_init(), 0);
    let h = 0.01;
    for i in 0..50 {
        feed(&a, i as f64 * h, 0.3);
        assert_eq!(a.step(i as f64 * h, h), 0);
    }
    assert_eq!(a.real("mpc_fallbacks"), 0.0);
    assert!(a.real("mpc_iterations") >= 1.0);
    let st = a.get_state();
    let bytes = a.serialize(st);
    a.free_state(st);
    let b = mpc(false);
    let (s, st2) = b.deserialize(&bytes);
    assert_eq!(s, 0);
    assert_eq!(b.set_state(st2), 0);
    b.free_state(st2);
    for i in 50..150 {
        let t = i as f64 * h;
        feed(&a, t, 0.3 - 0.003 * i as f64);
        feed(&b, t, 0.3 - 0.003 * i as f64);
        assert_eq!(a.step(t, h), 0);
        assert_eq!(b.step(t, h), 0);
        for n in [
            "delta_cmd",
            "delta_fb",
            "Fx_cmd",
            "mpc_iterations",
            "mpc_fallbacks",
        ] {
            assert_eq!(a.real(n).to_bits(), b.real(n).to_bits(), "{n} at step {i}");
        }
    }
}
