//! Issue 3 check 8: standstill start with positive Fx_cmd, and hold on a grade: no NaN and the
//! acceleration expected from the force balance.

mod common;
use common::*;
use vehicle::{G, ModelKind, Plant, PlantInputs};

/// Runs 5 s from standstill; returns (vx at the end, mean ax over 3..5 s, min x, all finite).
fn start(model: ModelKind, fx: f64, grade: f64) -> (f64, f64, f64, bool) {
    let p = params(model, 0.0);
    let mut plant = Plant::new(&p).unwrap();
    let (mut ax, mut x_min, mut finite) = (vec![], f64::MAX, true);
    run(
        &mut plant,
        500,
        |_, _| PlantInputs {
            fx_cmd: fx,
            grade,
            ..PlantInputs::default()
        },
        |o| {
            finite &= [o.x, o.vx, o.vy, o.r, o.ax, o.ay, o.beta, o.util_max]
                .iter()
                .chain(&o.kappa)
                .chain(&o.alpha)
                .chain(&o.omega)
                .all(|v| v.is_finite());
            x_min = x_min.min(o.x);
            if o.time > 3.0 {
                ax.push(o.ax);
            }
        },
    );
    (plant.outputs().vx, mean(&ax), x_min, finite)
}

#[test]
fn standstill_start_accelerates_as_the_force_balance_says() {
    for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
        let p = params(model, 0.0);
        let fx = 2000.0;
        for grade in [0.0f64, 0.1] {
            let f_cmd = fx + p.m * G * grade.sin();
            let (vx, ax, _, finite) = start(model, f_cmd, grade);
            // Over 3..5 s the speed is 3.5..6 m/s: rolling resistance and mean drag included.
            let v_mid = 4.8;
            let m_eff = match model {
                ModelKind::TwoTrack => p.m + 4.0 * p.iw / (p.r_wheel * p.r_wheel),
                ModelKind::SingleTrack => p.m,
            };
            let resist =
                p.f_roll * p.m * G * grade.cos() + 0.5 * p.rho_air * p.cd_a * v_mid * v_mid;
            let ax_theory = (fx - resist) / m_eff;
            println!(
                "{model:?} grade {grade}: vx(5 s) = {vx:.3} m/s, ax = {ax:.4} m/s^2, theory {ax_theory:.4}"
            );
            assert!(finite);
            assert!((ax / ax_theory - 1.0).abs() < 0.01, "{ax} vs {ax_theory}");
        }
    }
}

#[test]
fn grade_hold_with_the_gravity_force() {
    for model in [ModelKind::SingleTrack, ModelKind::TwoTrack] {
        let p = params(model, 0.0);
        let grade: f64 = 0.1;
        let (vx, _, x_min, finite) = start(model, p.m * G * grade.sin(), grade);
        // The car rolls back only while the force actuator's dead time and lag build up the
        // hold force (≈ ½ g sin θ (T_d + τ)² ≈ 0.1 m), then stands still.
        println!("{model:?}: roll-back {x_min:.4} m, vx(5 s) = {vx:.2e} m/s");
        assert!(finite);
        assert!(x_min > -0.25, "rolled back {x_min} m");
        assert!(vx.abs() < 5e-3, "creeping at {vx} m/s");
    }
}
