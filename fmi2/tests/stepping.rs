//! `fmi2DoStep` through the exported C ABI: argument checks (communication point, step size,
//! stopTime), the `t0 + n·h` time bookkeeping, variable step sizes, a discarded step with the
//! status queries of FMI 2.0.4 section 4.2.3, and the functions pathfmu does not support.

mod common;

use common::*;
use std::ptr::{null, null_mut};

/// An initialized instance with u = 1 (x' = k·u = 1).
fn ready(start: f64, stop: Option<f64>) -> Fmu {
    let f = Fmu::new("step");
    assert_eq!(f.set_real(U, 1.0), OK);
    f.init_with(start, stop);
    f
}

#[test]
fn communication_point_must_match_the_fmu_time() {
    let f = ready(0.0, None);
    assert_eq!(f.step(0.0, 0.1), OK);
    let x = f.real(X);
    f.clear_logs();
    for t in [0.0, 0.2, 0.1 + 1e-6, -0.1, f64::NAN, f64::INFINITY] {
        assert_eq!(f.step(t, 0.1), ERROR, "t = {t}");
        assert!(
            has(
                &f.logs(),
                log::Level::Error,
                &[
                    "fmi2DoStep",
                    "currentCommunicationPoint",
                    &format!("{t}"),
                    "does not match"
                ]
            ),
            "t = {t}"
        );
    }
    assert_eq!(f.real(X), x, "refused steps change nothing");
    assert_eq!(f.last_successful_time(), 0.1);
    // Within the tolerance (1e-9 relative) the master's rounding is accepted.
    assert_eq!(f.step(0.1 + 1e-12, 0.1), OK, "{:?}", f.logs());
    assert_eq!(f.last_successful_time(), 2.0 * 0.1);
}

#[test]
fn step_size_must_be_positive_and_finite() {
    let f = ready(0.0, None);
    for h in [0.0, -0.0, -0.1, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(f.step(0.0, h), ERROR, "h = {h}");
        assert!(
            has(
                &f.logs(),
                log::Level::Error,
                &[
                    "fmi2DoStep",
                    "communicationStepSize",
                    "> 0",
                    &format!("{h}")
                ]
            ),
            "h = {h}"
        );
    }
    assert_eq!(f.last_successful_time(), 0.0);
    assert_eq!(f.real(X), 0.0);
    // Tiny steps are fine.
    assert_eq!(f.step(0.0, 1e-300), OK);
}

#[test]
fn stepping_past_stop_time_is_an_error() {
    let f = ready(0.0, Some(1.0));
    // 1000 steps of 1 ms end exactly at stopTime.
    for n in 0..1000 {
        assert_eq!(f.step(n as f64 * 0.001, 0.001), OK, "step {n}");
    }
    assert_eq!(f.last_successful_time(), 1000.0 * 0.001);
    f.clear_logs();
    assert_eq!(f.step(1.0, 0.001), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2DoStep", "would pass stopTime 1"]
    ));
    // A big step from the middle.
    let g = ready(0.0, Some(1.0));
    assert_eq!(g.step(0.0, 1.5), ERROR);
    assert_eq!(g.step(0.0, 1.0), OK, "exactly to stopTime");
}

#[test]
fn setup_experiment_arguments_are_checked() {
    let f = Fmu::new("step");
    let cases = [
        (0, 0.0, f64::NAN, 0, 0.0, "startTime must be finite"),
        (0, 0.0, f64::INFINITY, 0, 0.0, "startTime must be finite"),
        (1, -1e-6, 0.0, 0, 0.0, "tolerance must be finite and > 0"),
        (1, f64::NAN, 0.0, 0, 0.0, "tolerance must be finite and > 0"),
        (
            0,
            0.0,
            1.0,
            1,
            0.5,
            "stopTime must be finite and >= startTime",
        ),
        (
            0,
            0.0,
            0.0,
            1,
            f64::NAN,
            "stopTime must be finite and >= startTime",
        ),
    ];
    for (tol_defined, tol, start, stop_defined, stop, msg) in cases {
        assert_eq!(
            fmi2SetupExperiment(f.c(), tol_defined, tol, start, stop_defined, stop),
            ERROR,
            "{msg}"
        );
        assert!(
            has(&f.logs(), log::Level::Error, &["fmi2SetupExperiment", msg]),
            "{msg}"
        );
    }
    // Undefined tolerance/stop values are ignored, whatever they hold.
    assert_eq!(
        fmi2SetupExperiment(f.c(), 0, f64::NAN, 2.0, 0, f64::NAN),
        OK
    );
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(2.0, 0.5), OK, "time starts at startTime");
    assert_eq!(f.last_successful_time(), 2.5);
}

/// 10⁴ steps of 0.001: the time is t0 + n·h exactly, not an accumulated sum (which drifts).
#[test]
fn time_is_start_plus_n_times_h() {
    for t0 in [0.0, 0.3, 1e4] {
        let f = ready(t0, None);
        let h = 0.001;
        let mut sum = t0;
        let mut drifted = false;
        for n in 1..=10_000u32 {
            let t = t0 + f64::from(n - 1) * h;
            assert_eq!(f.step(t, h), OK, "t0 {t0}, step {n}: {:?}", f.logs());
            let exact = t0 + f64::from(n) * h;
            let got = f.last_successful_time();
            assert_eq!(
                got.to_bits(),
                exact.to_bits(),
                "t0 {t0}, step {n}: {got} != {exact}"
            );
            sum += h;
            drifted |= sum != exact;
        }
        assert!(
            drifted,
            "t0 {t0}: the accumulated sum drifts, so this test tells the two apart"
        );
        // x integrates u = 1 (k = 1): x = n·h to rounding.
        assert!((f.real(X) - 10.0).abs() < 1e-9, "x = {}", f.real(X));
    }
}

#[test]
fn variable_step_sizes() {
    let f = ready(0.0, None);
    // (h, steps): after a change of h the time base is the time reached so far.
    let plan = [(0.1, 3), (0.05, 4), (0.2, 1), (0.1, 2), (1e-3, 7)];
    let mut base = 0.0;
    for (h, steps) in plan {
        for n in 1..=steps {
            let t = f.last_successful_time();
            assert_eq!(f.step(t, h), OK, "h {h} step {n}: {:?}", f.logs());
            let expected = base + f64::from(n) * h;
            assert_eq!(
                f.last_successful_time().to_bits(),
                expected.to_bits(),
                "h {h} step {n}"
            );
        }
        base += f64::from(steps) * h;
    }
    let total: f64 = plan.iter().map(|(h, n)| h * f64::from(*n)).sum();
    assert!((f.real(X) - total).abs() < 1e-12);
}

#[test]
fn discarded_step_enters_step_failed_with_status_answers() {
    let f = ready(0.0, None);
    assert_eq!(f.step(0.0, 0.5), OK);
    assert_eq!(f.set_real(U, 1e7), OK);
    f.clear_logs();
    assert_eq!(f.step(0.5, 0.5), DISCARD, "|x| would exceed 1e6");
    assert!(
        has(
            &f.logs(),
            log::Level::Trace,
            &["fmi2DoStep at t = 0.5", "x would reach"]
        ),
        "logged under logStatusDiscard"
    );
    // x is as before the failed step; outputs may be read in stepFailed.
    assert_eq!(f.real(X), 0.5);
    assert_eq!(
        f.last_successful_time(),
        0.5,
        "fmi2LastSuccessfulTime = start of the failed step"
    );
    let mut terminated = 7;
    // SAFETY: valid out-pointers.
    unsafe {
        assert_eq!(
            fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2Terminated, &mut terminated),
            OK
        );
        assert_eq!(terminated, 0, "the demo does not ask to terminate");
        let mut s: fmi2Status = 99;
        assert_eq!(
            fmi2GetStatus(f.c(), fmi2StatusKind_fmi2DoStepStatus, &mut s),
            DISCARD
        );
        let mut i = 0;
        assert_eq!(
            fmi2GetIntegerStatus(f.c(), fmi2StatusKind_fmi2DoStepStatus, &mut i),
            DISCARD
        );
        let mut p = null();
        assert_eq!(
            fmi2GetStringStatus(f.c(), fmi2StatusKind_fmi2PendingStatus, &mut p),
            DISCARD
        );
        let mut r = 0.0;
        assert_eq!(
            fmi2GetRealStatus(f.c(), fmi2StatusKind_fmi2DoStepStatus, &mut r),
            DISCARD
        );
        assert_eq!(
            fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2DoStepStatus, &mut terminated),
            DISCARD
        );
    }
    // No further steps; terminate and reset are allowed.
    f.clear_logs();
    assert_eq!(f.step(0.5, 0.1), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2DoStep", "in state stepFailed"]
    ));
    assert_eq!(f.terminate(), OK);
    assert_eq!(f.reset(), OK);
    f.init();
    assert_eq!(f.step(0.0, 0.1), OK, "usable again after reset");
}

#[test]
fn a_model_that_asks_to_stop_answers_terminated() {
    let f = ready(0.0, None);
    assert_eq!(f.step(0.0, 0.5), OK);
    assert_eq!(f.set_real(U, 1e13), OK);
    f.clear_logs();
    assert_eq!(
        f.step(0.5, 0.5),
        DISCARD,
        "the demo stops when |x| would exceed 1e12"
    );
    assert!(has(
        &f.logs(),
        log::Level::Trace,
        &["fmi2DoStep at t = 0.5", "stopping"]
    ));
    let mut terminated = 0;
    // SAFETY: valid out-pointer.
    let s = unsafe { fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2Terminated, &mut terminated) };
    assert_eq!((s, terminated), (OK, 1), "fmi2Terminated = fmi2True");
    assert_eq!(f.last_successful_time(), 0.5);
    assert_eq!(f.real(X), 0.5, "state as before the failed step");
    assert_eq!(f.terminate(), OK);
    // Reset clears the request.
    assert_eq!(f.reset(), OK);
    f.init();
    assert_eq!(f.step(0.0, 0.1), OK);
    // SAFETY: valid out-pointer.
    let s = unsafe { fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2Terminated, &mut terminated) };
    assert_eq!((s, terminated), (OK, 0));
}

#[test]
fn status_queries_answer_discard_where_unsupported() {
    let f = ready(0.0, None);
    assert_eq!(f.step(0.0, 0.25), OK);
    f.clear_logs();
    let mut s: fmi2Status = 99;
    let mut i = 5;
    let mut p = null();
    let mut r = f64::NAN;
    let mut b = 5;
    // SAFETY: valid out-pointers (and NULL ones the layer must reject).
    unsafe {
        for kind in [0, 1, 2, 3, 99] {
            assert_eq!(fmi2GetStatus(f.c(), kind, &mut s), DISCARD, "kind {kind}");
            assert_eq!(
                fmi2GetIntegerStatus(f.c(), kind, &mut i),
                DISCARD,
                "kind {kind}"
            );
            assert_eq!(
                fmi2GetStringStatus(f.c(), kind, &mut p),
                DISCARD,
                "kind {kind}"
            );
        }
        assert_eq!((s, i, p), (99, 5, null()), "nothing written on fmi2Discard");
        assert!(has(
            &f.logs(),
            log::Level::Trace,
            &["fmi2GetStatus", "not available"]
        ));
        assert_eq!(
            fmi2GetRealStatus(f.c(), fmi2StatusKind_fmi2LastSuccessfulTime, &mut r),
            OK
        );
        assert_eq!(r, 0.25);
        assert_eq!(
            fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2Terminated, &mut b),
            OK
        );
        assert_eq!(b, 0);
        assert_eq!(
            fmi2GetRealStatus(f.c(), fmi2StatusKind_fmi2Terminated, &mut r),
            DISCARD
        );
        assert_eq!(
            fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2LastSuccessfulTime, &mut b),
            DISCARD
        );
        f.clear_logs();
        assert_eq!(
            fmi2GetRealStatus(f.c(), fmi2StatusKind_fmi2LastSuccessfulTime, null_mut()),
            ERROR
        );
        assert_eq!(
            fmi2GetBooleanStatus(f.c(), fmi2StatusKind_fmi2Terminated, null_mut()),
            ERROR
        );
        assert_eq!(fmi2GetStatus(f.c(), 0, null_mut()), ERROR);
        assert!(has(
            &f.logs(),
            log::Level::Error,
            &["fmi2GetRealStatus", "NULL"]
        ));
    }
}

#[test]
fn unsupported_functions_are_errors_with_a_message() {
    let f = ready(0.0, None);
    f.clear_logs();
    let mut dv = [0.0];
    let mut v = [0.0];
    assert_eq!(
        fmi2GetDirectionalDerivative(f.c(), &X, 1, &U, 1, &1.0, dv.as_mut_ptr()),
        ERROR
    );
    assert_eq!(fmi2SetRealInputDerivatives(f.c(), &U, 1, &1, &0.5), ERROR);
    assert_eq!(
        fmi2GetRealOutputDerivatives(f.c(), &X, 1, &1, v.as_mut_ptr()),
        ERROR
    );
    assert_eq!(fmi2CancelStep(f.c()), ERROR);
    let logs = f.logs();
    for (name, why) in [
        (
            "fmi2GetDirectionalDerivative",
            "providesDirectionalDerivative = false",
        ),
        (
            "fmi2SetRealInputDerivatives",
            "canInterpolateInputs = false",
        ),
        (
            "fmi2GetRealOutputDerivatives",
            "maxOutputDerivativeOrder = 0",
        ),
    ] {
        assert!(
            has(&logs, log::Level::Error, &[name, "not supported", why]),
            "{name}: {logs:?}"
        );
    }
    assert!(
        has(&logs, log::Level::Error, &["fmi2CancelStep"]),
        "{logs:?}"
    );
    assert_eq!((dv, v), ([0.0], [0.0]), "nothing written");
    // None of them breaks the instance.
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn no_step_before_initialization_or_after_termination() {
    let f = Fmu::new("step");
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert_eq!(f.exit_init(), OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(f.terminate(), OK);
    f.clear_logs();
    assert_eq!(f.step(0.1, 0.1), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2DoStep", "in state terminated"]
    ));
}

/// A step whose end time overflows to infinity must be refused: `h` is finite, but
/// `t + h` is not. Otherwise the FMU time becomes infinite, fmi2LastSuccessfulTime reports
/// it with fmi2OK, and the FMU state of the instance can be serialized but not deserialized.
#[test]
fn steps_whose_end_time_overflows_are_refused() {
    let f = ready(0.0, None);
    assert_eq!(f.set_real(U, 0.0), OK, "x stays 0: only the time is huge");
    assert_eq!(f.step(0.0, f64::MAX), OK, "ends at f64::MAX: finite");
    f.clear_logs();
    let s = f.step(f64::MAX, f64::MAX);
    let t = f.last_successful_time();
    assert!(
        t.is_finite(),
        "the FMU time became {t} (doStep returned {})",
        status_name(s)
    );
    assert_eq!(s, ERROR);
    assert!(has(&f.logs(), log::Level::Error, &["fmi2DoStep"]));
}

/// The same through the FMU state: whatever the time, a serialized state must deserialize.
#[test]
fn serialized_state_after_a_huge_step_deserializes() {
    let f = ready(0.0, None);
    assert_eq!(f.set_real(U, 0.0), OK);
    assert_eq!(f.step(0.0, f64::MAX), OK);
    let _ = f.step(f64::MAX, f64::MAX);
    let st = f.get_state();
    let bytes = f.serialize(st);
    f.free_state(st);
    let (s, st) = f.deserialize(&bytes);
    assert_eq!(s, OK, "{:?}", f.logs());
    f.free_state(st);
}

/// A model computation that yields NaN must not be reported with fmi2OK (issue 6: "never NaN
/// outputs reported as OK"). The demo's x + h·k·u is NaN for h·k = inf and u = 0; the demo
/// does not catch it (its discard test is |x| > 1e6, false for NaN), so only a check in the
/// layer (finite Real outputs after fmi2DoStep, else fmi2Error/fmi2Discard) would.
#[test]
fn non_finite_outputs_are_never_reported_with_ok() {
    let f = Fmu::new("step");
    f.init();
    assert_eq!(f.set_reals(&[U, K], &[0.0, 10.0]), OK);
    let s = f.step(0.0, f64::MAX); // h·k = inf, inf·0 = NaN
    let (g, x) = f.get_reals(&[X]);
    assert!(
        !(s == OK && g == OK && !x[0].is_finite()),
        "doStep fmi2OK and then fmi2GetReal fmi2OK with x = {}",
        x[0]
    );
}
