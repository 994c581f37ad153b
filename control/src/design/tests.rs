use super::*;
use crate::lmi::FMU_DEFAULT;
use crate::path::{PathBuilder, dlc};
use crate::signals::Measurement;

/// The paper's design (`lateral_design = 1`, plain LQR), which most tests here pin.
fn paper() -> ControllerParams {
    ControllerParams {
        lateral_design: 1,
        lqr_actuator: false,
        ..ControllerParams::default()
    }
}

fn straight() -> Path {
    PathBuilder::new(0.0, 0.0, 0.0).line(200.0).build().unwrap()
}

/// Test gains: a mild state feedback, the same at every vertex.
fn gains() -> ScheduledGains {
    ScheduledGains {
        polytope: crate::lateral::scheduling::SpeedPolytope {
            vx_min: 5.0,
            vx_max: 30.0,
        },
        k: [[-0.05, -0.6, -0.01, -0.05]; 4],
    }
}

#[test]
fn design_models_per_controller() {
    let d = paper();
    assert_eq!(design_model(&d, ControllerKind::Integrated), FMU_DEFAULT);
    let m2 = design_model(&d, ControllerKind::Comparison);
    assert_eq!(
        (m2.m_min, m2.m_max, m2.iz_min, m2.iz_max),
        (1200.0, 1200.0, 1081.0, 1081.0)
    );
    assert_eq!((m2.c_unc, m2.cf0, m2.vx_min), (0.3, 160_000.0, 5.0));
    let p4 = ControllerParams { controller: 4, ..d };
    assert!(synthesis(&p4, &DesignOptions::default()).unwrap().is_none());
    let o = synthesis_options(
        &ControllerParams {
            gamma_factor: 3.0,
            ..d
        },
        &DesignOptions {
            formulation: Formulation::PaperTheorem1,
            ..DesignOptions::default()
        },
    );
    assert_eq!(
        (o.gamma_factor, o.formulation),
        (3.0, Formulation::PaperTheorem1)
    );
}

#[test]
fn gamma_factor_is_checked_once_with_the_synthesis_rule() {
    let d = paper();
    for f in [1.0, 0.5, 25.0, f64::NAN] {
        let p = ControllerParams {
            gamma_factor: f,
            ..d
        };
        let e = p.validate().unwrap_err();
        assert_eq!(e.name, "gamma_factor");
        assert_eq!(
            e.to_string(),
            format!(
                "parameter gamma_factor = {f}: must be > 1 and ≤ max_gamma_factor = 20 \
                 (γ = gamma_factor·γ*, errata 12)"
            )
        );
        // The synthesis applies the same rule with the same words.
        let s = crate::lmi::synthesize(
            &design_model(&p, ControllerKind::Integrated),
            &synthesis_options(&p, &DesignOptions::default()),
        )
        .unwrap_err()
        .to_string();
        assert!(s.ends_with(&e.requirement), "{s}");
    }
    for f in [1.01, 2.5, 20.0] {
        ControllerParams {
            gamma_factor: f,
            ..d
        }
        .validate()
        .unwrap();
    }
}

#[test]
fn construction_errors() {
    let d = paper();
    let g = ScheduledGains {
        polytope: crate::lateral::scheduling::SpeedPolytope {
            vx_min: 5.0,
            vx_max: 40.0,
        },
        ..gains()
    };
    let e = from_gains(d, straight(), g).unwrap_err();
    assert!(matches!(e, DesignError::BadGains { .. }), "{e}");
    assert!(e.to_string().contains("vx_max = 30"), "{e}");
    let mut nan = gains();
    nan.k[2][1] = f64::NAN;
    let e = from_gains(ControllerParams { controller: 2, ..d }, straight(), nan).unwrap_err();
    assert!(
        e.to_string().starts_with("feedback gains: non-finite"),
        "{e}"
    );
    let bad = ControllerParams { m_min: 2000.0, ..d };
    assert!(matches!(
        from_gains(bad, straight(), gains()),
        Err(DesignError::Param(_))
    ));
    assert!(matches!(build(bad, straight()), Err(DesignError::Param(_))));
    // LQR and Stanley: no synthesis, and the given gains are not used (not even checked).
    for k in [3, 4] {
        let p = ControllerParams { controller: k, ..d };
        let built = build(p, straight()).unwrap();
        assert!(built.synthesis.is_none());
        from_gains(p, straight(), g).unwrap();
    }
}

#[test]
fn laws_per_controller() {
    let d = paper();
    for (k, want) in [
        (1, "LmiScheduled"),
        (2, "LmiScheduled"),
        (3, "Lqr"),
        (4, "Stanley"),
        (5, "Mpc"),
    ] {
        let c = from_gains(ControllerParams { controller: k, ..d }, straight(), gains()).unwrap();
        let name = match c.lateral() {
            LateralLaw::LmiScheduled(g) => {
                assert_eq!(*g, gains());
                "LmiScheduled"
            }
            LateralLaw::Lqr(_) => "Lqr",
            LateralLaw::Stanley(s) => {
                assert_eq!((s.k, s.k_soft, s.k_yaw, s.lf), (1.0, 1.0, 0.05, 1.06));
                "Stanley"
            }
            LateralLaw::Mpc(_) => "Mpc",
            LateralLaw::Aware(_) => "Aware",
        };
        assert_eq!(name, want, "controller {k}");
    }
}

/// The FMU's restore path: a controller rebuilt from its parameters and the synthesised gains
/// (no new synthesis) steps bit for bit like the designed one.
#[test]
fn from_gains_rebuilds_the_designed_controller() {
    let p = ControllerParams {
        controller: 2,
        ..paper()
    };
    let Design {
        controller: mut a,
        synthesis,
        ..
    } = build(p, dlc()).unwrap();
    let r = synthesis.expect("controller 2 is synthesised");
    assert!(r.verification.lmi_max_eig < 0.0);
    let mut b = from_gains(p, dlc(), r.gains).unwrap();
    for i in 0..200 {
        let t = i as f64 * 0.01;
        let m = Measurement {
            x: 22.0 * t,
            y: 0.3 * (0.5 * t).sin(),
            psi: 0.01,
            vx: 22.0,
            vy: 0.05,
            r: 0.01,
        };
        assert_eq!(a.step(&m, 0.01).unwrap(), b.step(&m, 0.01).unwrap());
    }
}
