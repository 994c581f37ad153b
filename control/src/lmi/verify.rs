//! A-posteriori verification of a synthesis (STYLE §3, issue 4): never trust `Solved` alone.
//!
//! 1. Every LMI is rebuilt in physical units from the returned Q, H_i = K_i Q and γ, and its
//!    largest eigenvalue must be < −tolerance (Q's smallest must be > tolerance).
//! 2. The frozen closed loop A(vx, m, Iz, Cf, Cr) + B1 K(vx), with K(vx) = Σ h_i(vx) K_i the
//!    scheduled gain of eq. (36) (errata 8 weights), must be Hurwitz on a grid of frozen
//!    parameters including interior points.
//! 3. Errata 14: the same grid with the actuator model (first-order lag τ and dead time d,
//!    first-order Padé) in the loop; the margin is always reported and, if an actuator model is
//!    given in the options, a positive real part is a failure.
#![allow(non_snake_case)]

use nalgebra::{DMatrix, SMatrix};

use super::design_model::{DesignModel, dense};
use super::vertex::{Performance, VertexPoint, brl_matrix, point_name};
use super::{ActuatorModel, SynthesisError};
use crate::lateral::scheduling::ScheduledGains;
use crate::model::error_model::{FrozenParams, NX};

/// Margins measured by the verification (all in physical units).
#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    /// Number of LMIs rebuilt and checked.
    pub lmi_count: usize,
    /// Largest eigenvalue over all rebuilt BRL LMIs (must be < 0).
    pub lmi_max_eig: f64,
    /// The LMI attaining `lmi_max_eig`.
    pub lmi_worst: String,
    /// Largest eigenvalue of each rebuilt LMI, in vertex order (speed vertex major, corner minor).
    pub lmi_max_eigs: Vec<f64>,
    /// Smallest eigenvalue of Q (must be > 0).
    pub q_min_eig: f64,
    /// Number of frozen grid points checked.
    pub grid_points: usize,
    /// Largest real part of the closed-loop eigenvalues over the frozen grid (must be < 0) [1/s].
    pub closed_loop_max_re: f64,
    /// Grid point attaining `closed_loop_max_re`.
    pub closed_loop_worst: String,
    /// Largest real part with the actuator model in the loop, if one was given [1/s].
    pub actuator_max_re: Option<f64>,
    /// Grid point attaining `actuator_max_re`.
    pub actuator_worst: String,
    /// Largest |K_i| entry [rad per state unit].
    pub gain_max_abs: f64,
}

/// Largest eigenvalue of a symmetric matrix.
pub(crate) fn max_eig(M: &DMatrix<f64>) -> f64 {
    crate::eigen::symmetric_max(M)
}

fn max_re<const N: usize>(M: SMatrix<f64, N, N>) -> f64 {
    crate::eigen::max_real_part(&M)
}

/// Closed loop of the design model with the actuator: u_cmd = K x, Padé dead time
/// p' = (2/d)(u_cmd − p), y = 2p − u_cmd, first-order lag δ' = (y − δ)/τ, ẋ = A x + B1 δ.
/// State [x (4), δ, p]. With d = 0 the Padé state is dropped (δ' = (K x − δ)/τ).
fn actuator_loop_max_re(
    A: &SMatrix<f64, NX, NX>,
    B1: &SMatrix<f64, NX, 1>,
    K: &[f64; NX],
    act: &ActuatorModel,
) -> f64 {
    let mut M = SMatrix::<f64, 6, 6>::zeros();
    M.fixed_view_mut::<NX, NX>(0, 0).copy_from(A);
    for i in 0..NX {
        M[(i, 4)] = B1[i];
    }
    let tau = act.lag_s.max(1e-6);
    if act.delay_s > 0.0 {
        let d = act.delay_s;
        for j in 0..NX {
            M[(4, j)] = -K[j] / tau;
            M[(5, j)] = 2.0 / d * K[j];
        }
        M[(4, 4)] = -1.0 / tau;
        M[(4, 5)] = 2.0 / tau;
        M[(5, 5)] = -2.0 / d;
    } else {
        for j in 0..NX {
            M[(4, j)] = K[j] / tau;
        }
        M[(4, 4)] = -1.0 / tau;
        M[(5, 5)] = -1.0; // decoupled dummy state
    }
    max_re(M)
}

/// Frozen grid: 7 speeds in [vx_min, vx_max] × {min, mid, max} of each of Cf, Cr, m, Iz (3⁴),
/// with degenerate intervals collapsed.
fn frozen_grid(model: &DesignModel) -> Vec<(f64, FrozenParams)> {
    let three = |lo: f64, hi: f64| {
        if lo == hi {
            vec![lo]
        } else {
            vec![lo, 0.5 * (lo + hi), hi]
        }
    };
    let cf = three(
        model.cf0 * (1.0 - model.c_unc),
        model.cf0 * (1.0 + model.c_unc),
    );
    let cr = three(
        model.cr0 * (1.0 - model.c_unc),
        model.cr0 * (1.0 + model.c_unc),
    );
    let m = three(model.m_min, model.m_max);
    let iz = three(model.iz_min, model.iz_max);
    let nv = if model.vx_min == model.vx_max { 1 } else { 7 };
    let mut out = Vec::new();
    for k in 0..nv {
        let vx = if nv == 1 {
            model.vx_min
        } else {
            model.vx_min + (model.vx_max - model.vx_min) * k as f64 / (nv - 1) as f64
        };
        for &cf in &cf {
            for &cr in &cr {
                for &m in &m {
                    for &iz in &iz {
                        out.push((
                            vx,
                            FrozenParams {
                                cf,
                                cr,
                                a: 1.0 / m,
                                b: 1.0 / iz,
                            },
                        ));
                    }
                }
            }
        }
    }
    out
}

/// Runs all checks; `Err(VerificationFailed)` names the first failing item and its margin.
#[allow(clippy::too_many_arguments)]
pub(crate) fn verify(
    model: &DesignModel,
    points: &[VertexPoint],
    perf: &Performance,
    Q: &SMatrix<f64, NX, NX>,
    H: &[SMatrix<f64, 1, NX>; 4],
    g2: f64,
    gains: &ScheduledGains,
    actuator: Option<&ActuatorModel>,
    tol: f64,
) -> Result<Verification, SynthesisError> {
    let q_min_eig = crate::eigen::symmetric_min(Q);
    if q_min_eig.is_nan() || q_min_eig <= tol {
        return Err(SynthesisError::VerificationFailed {
            which: "Q ≻ 0 (Lyapunov matrix)".into(),
            by: q_min_eig,
        });
    }
    let Qd = dense(Q);
    let mut lmi_max_eig = f64::NEG_INFINITY;
    let mut lmi_worst = String::new();
    let mut lmi_max_eigs = Vec::with_capacity(points.len());
    for v in points {
        let plant = model.matrices(v.vw.0, v.vw.1, &v.p);
        let mut B2 = dense(&plant.B2);
        for (j, wj) in perf.w.iter().enumerate() {
            B2.column_mut(j).scale_mut(*wj);
        }
        let M = brl_matrix(
            &dense(&plant.A),
            &dense(&plant.B1),
            &B2,
            &perf.C,
            &perf.D,
            perf.alpha,
            &Qd,
            &dense(&H[v.i]),
            g2,
        );
        let e = max_eig(&M);
        lmi_max_eigs.push(e);
        if e.is_nan() || e > lmi_max_eig {
            lmi_max_eig = e;
            lmi_worst = point_name(v);
        }
        if e.is_nan() || e >= -tol {
            return Err(SynthesisError::VerificationFailed {
                which: format!("{} (max eigenvalue must be < −{tol:e})", point_name(v)),
                by: e,
            });
        }
    }

    let grid = frozen_grid(model);
    let mut closed_loop_max_re = f64::NEG_INFINITY;
    let mut closed_loop_worst = String::new();
    let mut actuator_max_re: Option<f64> = None;
    let mut actuator_worst = String::new();
    let describe = |vx: f64, p: &FrozenParams| {
        format!(
            "vx = {vx:.2} m/s, Cf = {:.0}, Cr = {:.0}, m = {:.1}, Iz = {:.1}",
            p.cf,
            p.cr,
            1.0 / p.a,
            1.0 / p.b
        )
    };
    for (vx, p) in &grid {
        let plant = model.matrices(*vx, 1.0 / vx, p);
        let k = gains.gain(*vx);
        let Kx = SMatrix::<f64, 1, NX>::from_row_slice(&k);
        let re = max_re(plant.A + plant.B1 * Kx);
        if re.is_nan() || re > closed_loop_max_re {
            closed_loop_max_re = re;
            closed_loop_worst = describe(*vx, p);
        }
        if let Some(act) = actuator {
            let r = actuator_loop_max_re(&plant.A, &plant.B1, &k, act);
            if actuator_max_re.is_none_or(|m| r.is_nan() || r > m) {
                actuator_max_re = Some(r);
                actuator_worst = describe(*vx, p);
            }
        }
    }
    if closed_loop_max_re.is_nan() || closed_loop_max_re >= -tol {
        return Err(SynthesisError::VerificationFailed {
            which: format!(
                "closed-loop stability of the frozen design model at {closed_loop_worst} (max Re λ must be < 0)"
            ),
            by: closed_loop_max_re,
        });
    }
    let unstable = actuator_max_re.filter(|r| r.is_nan() || *r >= -tol);
    if let (Some(act), Some(r)) = (actuator, unstable) {
        return Err(SynthesisError::VerificationFailed {
            which: format!(
                "closed-loop stability with the actuator model (lag {} s, dead time {} s) at {actuator_worst} (max Re λ must be < 0; errata 14: increase gamma_factor)",
                act.lag_s, act.delay_s
            ),
            by: r,
        });
    }
    let gain_max_abs = gains.k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    Ok(Verification {
        lmi_count: points.len(),
        lmi_max_eig,
        lmi_worst,
        lmi_max_eigs,
        q_min_eig,
        grid_points: grid.len(),
        closed_loop_max_re,
        closed_loop_worst,
        actuator_max_re,
        actuator_worst,
        gain_max_abs,
    })
}

/// Largest real part of the frozen closed loop A + B1 K(vx) over the grid, and where.
pub(crate) fn frozen_closed_loop(model: &DesignModel, gains: &ScheduledGains) -> (f64, String) {
    let mut worst = (f64::NEG_INFINITY, String::new());
    for (vx, p) in frozen_grid(model) {
        let plant = model.matrices(vx, 1.0 / vx, &p);
        let K = SMatrix::<f64, 1, NX>::from_row_slice(&gains.gain(vx));
        let re = max_re(plant.A + plant.B1 * K);
        if re.is_nan() || re > worst.0 {
            worst = (
                re,
                format!(
                    "vx = {vx:.2} m/s, Cf = {:.0}, Cr = {:.0}, m = {:.1}, Iz = {:.1}",
                    p.cf,
                    p.cr,
                    1.0 / p.a,
                    1.0 / p.b
                ),
            );
        }
    }
    worst
}

/// Number of points of the frozen verification grid.
pub(crate) fn grid_len(model: &DesignModel) -> usize {
    frozen_grid(model).len()
}

/// Largest closed-loop real part over the frozen grid for given gains and actuator model,
/// for tests and studies (errata 14).
pub fn actuator_margin(
    model: &DesignModel,
    gains: &ScheduledGains,
    actuator: &ActuatorModel,
) -> f64 {
    frozen_grid(model)
        .iter()
        .map(|(vx, p)| {
            let plant = model.matrices(*vx, 1.0 / vx, p);
            actuator_loop_max_re(&plant.A, &plant.B1, &gains.gain(*vx), actuator)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lmi::FMU_DEFAULT;
    use crate::lmi::vertex::vertex_points;
    use crate::lmi::{SynthesisOptions, synthesize};

    /// The verifier must reject a certificate that does not hold: flip the sign of K_1 (positive
    /// feedback at speed vertex 1) and rebuild H_1 = K_1 Q.
    #[test]
    fn tampered_certificate_is_rejected_naming_the_lmi() {
        let model = FMU_DEFAULT;
        let opts = SynthesisOptions::default();
        let r = synthesize(&model, &opts).expect("default synthesis");
        let perf = Performance::new(opts.z_weights, opts.u_weight, opts.w_weights, 0.0);
        let points = vertex_points(&model, false);
        let Q = SMatrix::<f64, NX, NX>::from_fn(|i, j| r.q[i][j]);
        let mut k = r.gains.k;
        let H: [SMatrix<f64, 1, NX>; 4] =
            std::array::from_fn(|i| SMatrix::<f64, 1, NX>::from_row_slice(&k[i]) * Q);
        let g2 = r.gamma * r.gamma;
        // The untampered certificate passes.
        assert!(verify(&model, &points, &perf, &Q, &H, g2, &r.gains, None, 1e-10).is_ok());
        for v in k[0].iter_mut() {
            *v = -*v;
        }
        let bad_gains = ScheduledGains { k, ..r.gains };
        let mut bad_h = H;
        bad_h[0] = SMatrix::<f64, 1, NX>::from_row_slice(&k[0]) * Q;
        match verify(
            &model, &points, &perf, &Q, &bad_h, g2, &bad_gains, None, 1e-10,
        ) {
            Err(SynthesisError::VerificationFailed { which, by }) => {
                assert!(which.contains("speed vertex 1"), "{which}");
                assert!(by > 0.0, "{by}");
            }
            other => panic!("expected VerificationFailed, got {other:?}"),
        }
    }
}
