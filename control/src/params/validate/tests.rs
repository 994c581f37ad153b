use super::*;
use crate::params::ControllerKind;

#[test]
fn defaults_are_valid_for_every_controller() {
    for k in ControllerKind::ALL {
        ControllerParams {
            controller: k.index(),
            ..ControllerParams::default()
        }
        .validate()
        .unwrap_or_else(|e| panic!("controller {k:?}: {e}"));
    }
    ControllerParams::default()
        .validate_parts(&Part::ALL)
        .unwrap();
}

#[test]
fn precise_errors() {
    let d = ControllerParams::default();
    let e = ControllerParams { m_min: 1700.0, ..d }
        .validate()
        .unwrap_err();
    assert_eq!(e.name, "m_min");
    assert!(
        e.to_string().contains("1700") && e.to_string().contains("m_max = 1600"),
        "{e}"
    );
    let e = ControllerParams { vx_min: 0.0, ..d }
        .validate()
        .unwrap_err();
    assert_eq!((e.name, e.value), ("vx_min", 0.0));
    let e = ControllerParams { vx_max: 4.0, ..d }
        .validate()
        .unwrap_err();
    assert_eq!(e.name, "vx_max");
    let e = ControllerParams { controller: 7, ..d }
        .validate()
        .unwrap_err();
    assert_eq!((e.name, e.value), ("controller", 7.0));
    let e = ControllerParams {
        mu_est: f64::NAN,
        ..d
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.name, "mu_est");
    let e = ControllerParams {
        iz_min: 2000.0,
        ..d
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.name, "Iz_min");
    let e = ControllerParams { s_delta: 1.2, ..d }
        .validate()
        .unwrap_err();
    assert_eq!(e.name, "S_delta");
    let e = ControllerParams { fx_min: 10.0, ..d }
        .validate()
        .unwrap_err();
    assert_eq!(e.name, "Fx_min");
}

/// Zero switches a term off where the maths allows it (issue 14 item 3): no force in one
/// direction, no integral, no reaching term of one kind, no disturbance adaptation.
#[test]
fn zero_switches_a_term_off_where_the_maths_allows_it() {
    let d = ControllerParams::default();
    let zeros = [
        ControllerParams { fx_max: 0.0, ..d },
        ControllerParams { fx_min: 0.0, ..d },
        ControllerParams { xi: 0.0, ..d },
        ControllerParams { int_max: 0.0, ..d },
        ControllerParams { eta: 0.0, ..d },
        ControllerParams { k_s: 0.0, ..d },
        ControllerParams { w_max: 0.0, ..d },
    ];
    for p in zeros {
        for k in ControllerKind::ALL {
            ControllerParams {
                controller: k.index(),
                ..p
            }
            .validate()
            .unwrap_or_else(|e| panic!("controller {k:?}: {e}"));
        }
    }
    // ... but not both reaching terms at once (eq. 45: S would not be attracted).
    let e = ControllerParams {
        eta: 0.0,
        k_s: 0.0,
        ..d
    }
    .validate()
    .unwrap_err();
    assert_eq!(e.name, "k_s");
    assert!(e.requirement.contains("eta = 0"), "{e}");
    // Where the maths needs > 0, 0 stays refused, by the controller that reads it.
    for (p, name, kind) in [
        (ControllerParams { lqr_q_ey: 0.0, ..d }, "lqr_q_ey", 3),
        (
            ControllerParams {
                lqr_q_epsi: 0.0,
                ..d
            },
            "lqr_q_epsi",
            3,
        ),
        (ControllerParams { lqr_r: 0.0, ..d }, "lqr_r", 3),
        (
            ControllerParams {
                k_stanley: 0.0,
                ..d
            },
            "k_stanley",
            4,
        ),
        (ControllerParams { k_soft: 0.0, ..d }, "k_soft", 4),
    ] {
        let e = ControllerParams {
            controller: kind,
            ..p
        }
        .validate()
        .unwrap_err();
        assert_eq!(e.name, name);
    }
}

/// Issue 14 item 3: a parameter the selected controller does not read is not checked.
#[test]
fn only_the_parameters_the_controller_reads_are_checked() {
    let d = ControllerParams::default();
    let cases = [
        (ControllerParams { lqr_q_ey: 0.0, ..d }, "lqr_q_ey"),
        (ControllerParams { k_soft: 0.0, ..d }, "k_soft"),
        (ControllerParams { c_unc: 1.5, ..d }, "C_unc"),
        (
            ControllerParams {
                iz_min: 3000.0,
                ..d
            },
            "Iz_min",
        ),
        (ControllerParams { vx_min: 0.0, ..d }, "vx_min"),
        (
            ControllerParams {
                rbf_width: 0.0,
                ..d
            },
            "rbf_width",
        ),
        (
            ControllerParams {
                steer_tau: 0.0,
                ..d
            },
            "steer_tau",
        ),
    ];
    for (p, name) in cases {
        for k in ControllerKind::ALL {
            let p = ControllerParams {
                controller: k.index(),
                ..p
            };
            match p.validate() {
                Ok(()) => assert!(!k.uses(name), "{k:?} reads {name} but accepted it"),
                Err(e) => {
                    assert!(k.uses(name), "{k:?} does not read {name}: {e}");
                    assert_eq!(e.name, name);
                }
            }
        }
    }
    // The steering-actuator parameters are read by no controller: every part's check refuses
    // them, no controller's check does.
    let e = ControllerParams {
        steer_tau: 0.0,
        ..d
    }
    .validate_parts(&Part::ALL)
    .unwrap_err();
    assert_eq!(e.name, "steer_tau");
}
