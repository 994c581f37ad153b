//! The communication-step limit of the layer ([`fmi2::StepLimit`]), through the exported C ABI
//! on the demo model, whose tunable parameter `h_max` backs it: a step above the limit is
//! `fmi2Error` naming `h`, the limit and the parameter, and changes nothing (time, values,
//! state); steps up to the limit work; a change of `h_max` after initialization applies from
//! the next step.

mod common;

use common::*;

/// An initialized demo instance with `h_max` = `limit` and u = 1.
fn limited(limit: f64) -> Fmu {
    let f = Fmu::new("limit");
    assert_eq!(f.set_real(H_MAX, limit), OK);
    f.init();
    assert_eq!(f.set_real(U, 1.0), OK);
    f
}

#[test]
fn a_step_above_the_limit_is_an_error_naming_h_and_the_limit() {
    let f = limited(0.5);
    let before = f.snapshot().expect("snapshot");
    assert_eq!(f.step(0.0, 0.75), ERROR);
    assert!(
        has(
            &f.logs(),
            log::Level::Error,
            &[
                "fmi2DoStep: communicationStepSize 0.75 s exceeds the largest step this FMU accepts, 0.5 s",
                "(parameter 'h_max')"
            ]
        ),
        "message names h, the limit and the parameter"
    );
    assert_eq!(f.snapshot().expect("snapshot"), before, "nothing changed");
    // The instance stays usable: the limit itself and smaller steps work.
    assert_eq!(f.step(0.0, 0.5), OK);
    assert_eq!(f.step(0.5, 0.25), OK);
    assert_eq!(f.last_successful_time(), 0.75);
    assert_eq!(f.real(X), 0.75, "x' = k·u = 1");
    assert!(f.errors().is_empty());
}

#[test]
fn a_huge_step_is_refused_before_any_work() {
    // What a master that passes milliseconds for seconds sends: refused at once.
    let f = limited(10.0);
    for h in [10.000_000_001, 1e3, 1e10, 1e300] {
        assert_eq!(f.step(0.0, h), ERROR, "h = {h}");
        assert!(
            has(&f.logs(), log::Level::Error, &["exceeds the largest step"]),
            "h = {h}"
        );
    }
    assert_eq!(f.last_successful_time(), 0.0);
    assert_eq!(f.step(0.0, 10.0), OK);
}

#[test]
fn a_tuned_limit_applies_from_the_next_step() {
    let f = limited(0.1);
    assert_eq!(f.step(0.0, 0.2), ERROR);
    f.clear_logs();
    assert_eq!(f.set_real(H_MAX, 0.2), OK, "h_max is tunable");
    assert_eq!(f.step(0.0, 0.2), OK);
    assert_eq!(f.set_real(H_MAX, 0.05), OK);
    assert_eq!(f.step(0.2, 0.1), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["communicationStepSize 0.1 s exceeds", "0.05 s"]
    ));
    assert_eq!(f.step(0.2, 0.05), OK);
}

#[test]
fn the_default_limit_accepts_every_finite_step() {
    // The demo's h_max defaults to the largest finite value: no practical limit.
    let f = Fmu::new("limit-default");
    f.init();
    assert_eq!(f.step(0.0, 1e300), OK, "{:?}", f.logs());
}
