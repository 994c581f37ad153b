use super::*;
use crate::design::from_gains;
use crate::lateral::scheduling::{ScheduledGains, SpeedPolytope};
use crate::longitudinal::rbf_smc::NODES;
use crate::path::{PathBuilder, dlc};

/// Test gains: a mild state feedback, the same at every vertex.
fn gains() -> ScheduledGains {
    ScheduledGains {
        polytope: SpeedPolytope {
            vx_min: 5.0,
            vx_max: 30.0,
        },
        k: [[-0.05, -0.6, -0.01, -0.05]; 4],
    }
}

/// The paper's design (`lateral_design = 1`, plain LQR): these tests pin its law; the default
/// design has its own (tests/aware_closed_loop.rs, lateral/aware.rs).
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

fn controller(kind: i32) -> PathController {
    let p = ControllerParams {
        controller: kind,
        ..paper()
    };
    from_gains(p, straight(), gains()).unwrap()
}

fn meas(x: f64, y: f64, psi: f64, vx: f64) -> Measurement {
    Measurement {
        x,
        y,
        psi,
        vx,
        vy: 0.0,
        r: 0.0,
    }
}

#[test]
fn construction_checks_the_parameters() {
    let d = paper();
    let law = LateralLaw::LmiScheduled(gains());
    let bad = ControllerParams { m_min: 2000.0, ..d };
    match PathController::new(bad, straight(), law.clone()) {
        Err(crate::design::DesignError::Param(e)) => assert_eq!(e.name, "m_min"),
        other => panic!("{other:?}"),
    }
    let c = PathController::new(d, straight(), law.clone()).unwrap();
    assert_eq!(c.lateral(), &law);
    assert_eq!(c.state_len(), STATE_LEN);
}

#[test]
fn steering_sign_left_of_path_steers_right_for_all_controllers() {
    for k in 1..=4 {
        let mut c = controller(k);
        let cmd = c.step(&meas(50.0, 0.5, 0.0, 20.0), 0.01).unwrap();
        assert!((cmd.e_y - 0.5).abs() < 1e-9 && cmd.e_psi.abs() < 1e-12);
        assert!(cmd.delta_cmd < 0.0, "controller {k}: δ = {}", cmd.delta_cmd);
        let mut c = controller(k);
        let cmd = c.step(&meas(50.0, 0.0, 0.05, 20.0), 0.01).unwrap();
        assert!(
            cmd.delta_cmd < 0.0,
            "controller {k} heading left: δ = {}",
            cmd.delta_cmd
        );
    }
}

#[test]
fn non_finite_measurement_and_bad_dt_leave_state_unchanged() {
    let mut c = controller(1);
    c.step(&meas(10.0, 0.2, 0.0, 20.0), 0.01).unwrap();
    let mut before = Vec::new();
    c.save(&mut before);
    let e = c
        .step(
            &Measurement {
                vy: f64::NAN,
                ..meas(10.2, 0.2, 0.0, 20.0)
            },
            0.01,
        )
        .unwrap_err();
    assert!(
        matches!(e, ControlError::NonFiniteMeasurement { name: "vy", .. }),
        "{e}"
    );
    assert!(matches!(
        c.step(&meas(10.2, 0.2, 0.0, 20.0), 0.0),
        Err(ControlError::InvalidStep { .. })
    ));
    assert!(matches!(
        c.step(&meas(10.2, 0.2, 0.0, 20.0), f64::INFINITY),
        Err(ControlError::InvalidStep { .. })
    ));
    let mut after = Vec::new();
    c.save(&mut after);
    assert_eq!(before, after);
}

#[test]
fn save_restore_reproduces_the_continuation() {
    for k in 1..=4 {
        let p = ControllerParams {
            controller: k,
            ..paper()
        };
        let mut c = from_gains(p, dlc(), gains()).unwrap();
        // A crude kinematic drive along the path with an offset, at 22 m/s (below the reference).
        let drive = |c: &mut PathController, i0: usize, n: usize| -> Vec<Command> {
            (i0..i0 + n)
                .map(|i| {
                    let t = i as f64 * 0.01;
                    let x = 22.0 * t;
                    c.step(
                        &Measurement {
                            x,
                            y: 0.3 * (0.5 * t).sin(),
                            psi: 0.01,
                            vx: 22.0 + 0.1 * t,
                            vy: 0.05,
                            r: 0.01,
                        },
                        0.01,
                    )
                    .unwrap()
                })
                .collect()
        };
        drive(&mut c, 0, 200);
        let mut saved = Vec::new();
        c.save(&mut saved);
        assert_eq!(saved.len(), STATE_LEN);
        let first = drive(&mut c, 200, 100);
        c.restore(&saved).unwrap();
        let second = drive(&mut c, 200, 100);
        assert_eq!(first, second, "controller {k}");
        // Restoring into a fresh controller gives the same continuation too.
        let mut fresh = from_gains(p, dlc(), gains()).unwrap();
        fresh.restore(&saved).unwrap();
        assert_eq!(drive(&mut fresh, 200, 100), first, "controller {k} fresh");
    }
}

#[test]
fn restore_rejects_bad_state() {
    let mut c = controller(1);
    let mut s = Vec::new();
    c.save(&mut s);
    assert_eq!(
        c.restore(&s[1..]),
        Err(ControlError::StateLength {
            expected: STATE_LEN,
            found: STATE_LEN - 1
        })
    );
    let mut bad = s.clone();
    bad[5] = f64::NAN;
    assert!(matches!(
        c.restore(&bad),
        Err(ControlError::StateValue { index: 5, .. })
    ));
    let mut bad = s.clone();
    bad[0] = 99.0;
    assert!(matches!(
        c.restore(&bad),
        Err(ControlError::StateValue { index: 0, .. })
    ));
    let mut bad = s.clone();
    bad[7 + NODES] = 1.0; // τ̂ weight far outside the band
    assert!(matches!(
        c.restore(&bad),
        Err(ControlError::StateValue { .. })
    ));
    let mut bad = s;
    bad[2] = 1e6; // s beyond the path
    assert!(matches!(
        c.restore(&bad),
        Err(ControlError::StateValue { index: 2, .. })
    ));
}

#[test]
fn path_end_is_reported() {
    let mut c = controller(1);
    assert!(
        !c.step(&meas(150.0, 0.0, 0.0, 20.0), 0.01)
            .unwrap()
            .path_end_reached
    );
    let mut c = controller(1);
    let cmd = c.step(&meas(205.0, 1.0, 0.0, 20.0), 0.01).unwrap();
    assert!(cmd.path_end_reached);
    assert!((cmd.e_y - 1.0).abs() < 1e-9);
}

#[test]
fn first_step_sets_entry_speed_of_profile() {
    let p = ControllerParams {
        controller: 1,
        v_cruise: 25.0,
        ..paper()
    };
    let mut c = from_gains(p, straight(), gains()).unwrap();
    let cmd = c.step(&meas(20.0, 0.0, 0.0, 15.0), 0.01).unwrap();
    assert!((cmd.vx_ref - 15.0).abs() < 0.05, "vx_ref {}", cmd.vx_ref);
    assert!(cmd.ax_ref > 0.0 && cmd.fx_cmd > 0.0);
    c.reset();
    let cmd = c.step(&meas(20.0, 0.0, 0.0, 25.0), 0.01).unwrap();
    assert!((cmd.vx_ref - 25.0).abs() < 1e-9);
}

#[test]
fn feedforward_and_limits_enter_command() {
    // On an arc with zero errors, the command is the feedforward (feedback 0 for zero state).
    let r = 60.0;
    let path = PathBuilder::new(0.0, 0.0, 0.0)
        .arc(1.0 / r, 150.0)
        .build()
        .unwrap();
    let mut c = from_gains(
        ControllerParams {
            v_cruise: 10.0,
            ..paper()
        },
        path,
        gains(),
    )
    .unwrap();
    let th: f64 = 0.5;
    let cmd = c
        .step(
            &Measurement {
                x: r * th.sin(),
                y: r - r * th.cos(),
                psi: th,
                vx: 10.0,
                vy: 0.0,
                r: 0.0,
            },
            0.01,
        )
        .unwrap();
    assert!(cmd.e_y.abs() < 1e-6 && cmd.e_psi.abs() < 1e-9);
    let ff = c.feedforward();
    assert!(
        (cmd.delta_ffw - ff.cornering.steer_factor(10.0) / r).abs() < 1e-9,
        "{}",
        cmd.delta_ffw
    );
    assert!((cmd.delta_cmd - cmd.delta_ffw - cmd.delta_fb).abs() < 1e-12);
    assert!(cmd.delta_limit > 0.0 && cmd.delta_limit <= 0.9 * 0.6 + 1e-12);
    assert_eq!(cmd.delta_limit, c.params().steering_limits().bound(10.0));
}

#[test]
fn heading_error_is_wrapped() {
    let mut c = controller(4);
    let two_pi = 2.0 * std::f64::consts::PI;
    let cmd = c.step(&meas(50.0, 0.0, two_pi + 0.02, 20.0), 0.01).unwrap();
    assert!((cmd.e_psi - 0.02).abs() < 1e-12, "{}", cmd.e_psi);
    let cmd = c
        .step(&meas(50.2, 0.0, -two_pi - 0.03, 20.0), 0.01)
        .unwrap();
    assert!((cmd.e_psi + 0.03).abs() < 1e-12, "{}", cmd.e_psi);
}
