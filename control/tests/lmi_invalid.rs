//! Bad design parameters are rejected with `InvalidParameters` naming the parameter, before any
//! solver runs.

use control::design::design_model;
use control::lmi::{DesignModel, SynthesisError, SynthesisOptions, synthesize};
use control::{ControllerKind, ControllerParams};

/// The FMU's default design of controller 1.
fn fmu_design() -> DesignModel {
    design_model(&ControllerParams::default(), ControllerKind::Integrated)
}

fn expect_invalid(model: DesignModel, opts: SynthesisOptions, needle: &str) {
    match synthesize(&model, &opts) {
        Err(SynthesisError::InvalidParameters(msg)) => {
            assert!(
                msg.contains(needle),
                "message {msg:?} should mention {needle}"
            )
        }
        other => panic!("expected InvalidParameters({needle}), got {other:?}"),
    }
}

#[test]
fn inverted_intervals_are_rejected() {
    let d = fmu_design();
    expect_invalid(
        DesignModel { m_min: 1700.0, ..d },
        Default::default(),
        "m_min",
    );
    expect_invalid(
        DesignModel {
            iz_min: 2000.0,
            ..d
        },
        Default::default(),
        "iz_min",
    );
    expect_invalid(
        DesignModel { vx_min: 40.0, ..d },
        Default::default(),
        "vx_min",
    );
}

#[test]
fn non_positive_speed_is_rejected() {
    let d = fmu_design();
    expect_invalid(
        DesignModel { vx_min: 0.0, ..d },
        Default::default(),
        "vx_min",
    );
    expect_invalid(
        DesignModel { vx_min: -5.0, ..d },
        Default::default(),
        "vx_min",
    );
}

#[test]
fn nan_and_infinite_values_are_rejected() {
    let d = fmu_design();
    expect_invalid(
        DesignModel { cf0: f64::NAN, ..d },
        Default::default(),
        "cf0",
    );
    expect_invalid(
        DesignModel {
            lr: f64::INFINITY,
            ..d
        },
        Default::default(),
        "lr",
    );
    expect_invalid(DesignModel { c_unc: 1.0, ..d }, Default::default(), "c_unc");
}

#[test]
fn bad_options_are_rejected() {
    let d = fmu_design();
    expect_invalid(
        d,
        SynthesisOptions {
            gamma_factor: 1.0,
            ..Default::default()
        },
        "gamma_factor = 1 must be > 1 and ≤ max_gamma_factor = 20",
    );
    expect_invalid(
        d,
        SynthesisOptions {
            gamma_factor: 8.0,
            max_gamma_factor: 5.0,
            ..Default::default()
        },
        "gamma_factor = 8 must be > 1 and ≤ max_gamma_factor = 5",
    );
    // Without the relaxation there is no upper limit.
    expect_invalid(
        d,
        SynthesisOptions {
            gamma_factor: f64::INFINITY,
            relax_for_actuator: false,
            ..Default::default()
        },
        "gamma_factor = inf must be > 1 (",
    );
    expect_invalid(
        d,
        SynthesisOptions {
            tol: f64::NAN,
            ..Default::default()
        },
        "tol",
    );
    let neg = SynthesisOptions {
        w_weights: [1.0, -1.0, 1.0, 1.0, 0.0],
        ..Default::default()
    };
    expect_invalid(d, neg, "weights");
}
