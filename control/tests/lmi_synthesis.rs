//! Reference synthesis (the FMU's default design of controller 1, VertexExact, errata 11–13):
//! verified, sane gains, closed loop stable on an independent frozen grid and with the plant's
//! steering actuator.

use control::design::{self, DesignOptions, design_model};
use control::lmi::{
    ActuatorModel, DesignModel, SynthesisError, SynthesisOptions, SynthesisResult, actuator_margin,
    synthesize,
};
use control::model::error_model::FrozenParams;
use control::{ControllerKind, ControllerParams};
use nalgebra::{DMatrix, SMatrix};

/// The FMU's default design of controller 1 and its synthesis (through the design step).
fn fmu_design() -> (DesignModel, SynthesisResult) {
    let p = ControllerParams::default();
    let r = design::synthesis(&p, &DesignOptions::default())
        .expect("default synthesis")
        .expect("controller 1 has LMI gains");
    (design_model(&p, ControllerKind::Integrated), r)
}

fn max_re(m: DMatrix<f64>) -> f64 {
    m.complex_eigenvalues()
        .iter()
        .map(|z| z.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// |x − reference| ≤ 1e-4·|reference|: the solver stops at 1e-7 gaps, and the references are
/// given to 5 significant digits.
fn assert_close(what: &str, x: f64, reference: f64) {
    assert!(
        (x - reference).abs() <= 1e-4 * reference.abs(),
        "{what} = {x}, expected {reference}"
    );
}

#[test]
fn default_design_is_verified_with_sane_gains() {
    // The FMU's controller-1 design (`ControllerParams::default()`).
    let (_, r) = fmu_design();
    // γ* of the re-weighted problem (cross-checked against cvxpy in tests/python) and the
    // certified γ = 2.5·γ* (docs/controller.md §3.8).
    assert_close("γ*", r.gamma_star, 2.4606);
    assert_close("γ", r.gamma, 6.1515);
    // The default f = 2.5 passes the actuator check without relaxation.
    assert!(
        (r.gamma / r.gamma_star - 2.5).abs() < 1e-12,
        "f = {}",
        r.gamma / r.gamma_star
    );
    assert!(
        r.status == "Solved" || r.status == "AlmostSolved",
        "{}",
        r.status
    );
    let v = &r.verification;
    assert_eq!(v.lmi_count, 64, "4 speed vertices × 16 corners");
    assert!(v.lmi_max_eig < 0.0, "{} at {}", v.lmi_max_eig, v.lmi_worst);
    assert_eq!(v.lmi_max_eigs.len(), 64);
    assert!(v.lmi_max_eigs.iter().all(|e| *e <= v.lmi_max_eig));
    assert!(v.q_min_eig > 0.0);
    assert!(v.closed_loop_max_re < 0.0);
    assert!(v.actuator_max_re.expect("actuator check on by default") < 0.0);
    // Sane magnitudes: of order 0.01–1 rad per unit, not 10³ (errata 12).
    for (i, k) in r.gains.k.iter().enumerate() {
        for (j, x) in k.iter().enumerate() {
            assert!(x.is_finite() && x.abs() < 3.0, "K_{}[{j}] = {x}", i + 1);
        }
        // Negative feedback on lateral and heading error (δ > 0 steers left, e_y > 0 is left).
        assert!(k[0] < -1e-3 && k[1] < -1e-2, "K_{} = {k:?}", i + 1);
    }
}

#[test]
fn closed_loop_is_stable_on_an_independent_random_grid() {
    let (model, r) = fmu_design();
    // Interior points not on the verification grid (deterministic LCG).
    let mut s: u64 = 12345;
    let mut u = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst = f64::NEG_INFINITY;
    for _ in 0..300 {
        let vx = model.vx_min + (model.vx_max - model.vx_min) * u();
        let m = model.m_min + (model.m_max - model.m_min) * u();
        let iz = model.iz_min + (model.iz_max - model.iz_min) * u();
        let cf = model.cf0 * (1.0 + model.c_unc * (2.0 * u() - 1.0));
        let cr = model.cr0 * (1.0 + model.c_unc * (2.0 * u() - 1.0));
        let p = model.matrices(
            vx,
            1.0 / vx,
            &FrozenParams {
                cf,
                cr,
                a: 1.0 / m,
                b: 1.0 / iz,
            },
        );
        let k = SMatrix::<f64, 1, 4>::from_row_slice(&r.gains.gain(vx));
        let acl = p.A + p.B1 * k;
        worst = worst.max(max_re(DMatrix::from_fn(4, 4, |i, j| acl[(i, j)])));
    }
    assert!(
        worst < -0.05,
        "max Re λ over random frozen points = {worst}"
    );
}

/// Time-domain check of errata 14: the linear design model with the plant's actuator
/// (0.05 s dead time + 0.1 s first-order lag) under 10 ms sample-and-hold control recovers from a
/// 1 m lateral offset at several speeds and at the stiffness/mass extremes.
#[test]
fn sampled_loop_with_steering_lag_and_dead_time_converges() {
    let (model, r) = fmu_design();
    let (dt, ts, delay_steps, tau): (f64, f64, usize, f64) = (1e-3, 0.01, 5, 0.1);
    for &vx in &[5.0, 12.0, 20.0, 30.0] {
        for &(cs, m, iz) in &[
            (0.7, 1600.0, 1900.0),
            (1.3, 1200.0, 1081.0),
            (1.0, 1400.0, 1500.0),
        ] {
            let p = model.matrices(
                vx,
                1.0 / vx,
                &FrozenParams {
                    cf: model.cf0 * cs,
                    cr: model.cr0 * cs,
                    a: 1.0 / m,
                    b: 1.0 / iz,
                },
            );
            let k = r.gains.gain(vx);
            let mut x = SMatrix::<f64, 4, 1>::new(1.0, 0.0, 0.0, 0.0);
            let mut delta = 0.0;
            let mut queue = vec![0.0; delay_steps];
            let mut u_held = 0.0;
            let steps_per_sample = (ts / dt).round() as usize;
            let mut peak_late = 0.0f64;
            for n in 0..(15.0 / dt) as usize {
                if n % steps_per_sample == 0 {
                    let u = (0..4).map(|j| k[j] * x[j]).sum::<f64>();
                    queue.push(u);
                    u_held = queue.remove(0);
                }
                delta += dt * (u_held - delta) / tau;
                x += (p.A * x + p.B1 * delta) * dt;
                if n as f64 * dt > 12.0 {
                    peak_late = peak_late.max(x[0].abs());
                }
                assert!(
                    x.iter().all(|v| v.is_finite() && v.abs() < 1e3),
                    "diverged at vx {vx}"
                );
            }
            assert!(
                peak_late < 0.2,
                "vx = {vx}, stiffness ×{cs}, m = {m}: |e_y| after 12 s = {peak_late}"
            );
        }
    }
}

/// Errata 14 with numbers: the gain-energy design at γ = 1.3·γ* is stable on the bicycle model
/// but not with the steering actuator; the default options refuse it with a precise message.
#[test]
fn low_gamma_factor_is_destabilised_by_the_actuator_and_rejected() {
    // Options beyond the parameters: the synthesis itself, on the FMU's design model.
    let model = design_model(&ControllerParams::default(), ControllerKind::Integrated);
    let loose = SynthesisOptions {
        gamma_factor: 1.3,
        actuator: None,
        ..Default::default()
    };
    let r = synthesize(&model, &loose).expect("synthesis without actuator check");
    assert!(r.verification.closed_loop_max_re < 0.0);
    let m = actuator_margin(&model, &r.gains, &ActuatorModel::default());
    assert!(m > 0.0, "expected instability with lag, max Re λ = {m}");

    let strict = SynthesisOptions {
        gamma_factor: 1.3,
        relax_for_actuator: false,
        ..Default::default()
    };
    match synthesize(&model, &strict) {
        Err(SynthesisError::VerificationFailed { which, by }) => {
            assert!(which.contains("actuator"), "{which}");
            assert!(by > 0.0);
        }
        other => panic!("expected VerificationFailed, got {other:?}"),
    }
    let msg = synthesize(&model, &strict).unwrap_err().to_string();
    assert!(
        msg.contains("verification failed") && msg.contains("value"),
        "{msg}"
    );

    // With relaxation (default) γ is raised until the actuator check passes.
    let relaxed = SynthesisOptions {
        gamma_factor: 1.3,
        ..Default::default()
    };
    let r = synthesize(&model, &relaxed).expect("relaxed synthesis");
    assert!(
        r.gamma / r.gamma_star > 1.3 * 1.2,
        "f = {}",
        r.gamma / r.gamma_star
    );
    assert!(r.verification.actuator_max_re.unwrap() < 0.0);
}
