//! A-posteriori verification of the actuator-aware design (issue 11 item 2): a `Solved` status
//! is never trusted alone.
//!
//! 1. **Rebuilt LMIs**: Q and every vertex bounded-real LMI rebuilt in physical units from the
//!    returned Q, K_i and γ, then brought to the solver's scaled units by the fixed congruence
//!    diag(S, I, I) (S the state scales; congruence preserves definiteness), where each must hold
//!    with at least half the imposed margin ε (max eigenvalue < −ε/2; Q's min > ε/2). In physical
//!    units the same margin would be up to 10⁴ times smaller (the scales reach 0.01), which no
//!    fixed threshold could judge.
//! 2. **The implemented loop, certified over the actuator box**: the controller does not measure
//!    the actuator, it runs its own copy with the *told* τ, d. The closed loop of plant (with a
//!    true actuator τ_t ∈ [τ_lo, τ_hi], d_t ∈ [d_lo, d_hi], Padé of d_t + h/2), integral, and the
//!    controller's copy is, for the scheduled K(v), multi-affine in (v, 1/v), (C_f, C_r, 1/m,
//!    1/I_z) and (1/τ_t, 1/T_t); a common P ≻ 0 with He(P A_cl) ≺ 0 at all vertices (one SDP)
//!    proves quadratic stability of the loop as implemented, over the whole box and for any
//!    variation of the parameters in it.
//! 3. **Sampled loop on a grid**: the same loop in discrete time with the exact dead time and
//!    zero-order hold ([`super::sampled`]) must have spectral radius < 1 at every point of a
//!    grid over speed, the parameter box (ends and middle) and the actuator box.

use nalgebra::DMatrix;
use sdp::{Lmi, ProblemBuilder, Status};

use super::actuator::SteeringActuator;
use super::design_model::{AwareModel, Corner, NX};
use super::sampled::{FrozenPlant, closed_loop, spectral_radius};
use super::synthesis::{
    AwareError, AwareOptions, AwareSolution, brl_physical, max_eig, state_scale,
};

/// The actuator range the implemented loop is certified for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorBox {
    /// Lag range [τ_lo, τ_hi] \[s\].
    pub tau: [f64; 2],
    /// Dead-time range [d_lo, d_hi] \[s\].
    pub delay: [f64; 2],
}

/// What the verification measured.
#[derive(Debug, Clone, PartialEq)]
pub struct AwareVerification {
    /// Number of rebuilt vertex LMIs.
    pub lmi_count: usize,
    /// Largest eigenvalue over them, scaled units (< −ε/2).
    pub lmi_max_eig: f64,
    /// Smallest eigenvalue of Q, scaled units (> ε/2).
    pub q_min_eig: f64,
    /// Largest eigenvalue of He(P A_cl) over the implemented-loop vertices (< 0), normalised by
    /// λ_max(P) (a decay-rate bound in 1/s).
    pub implemented_max_eig: f64,
    /// Vertices of the implemented-loop certificate.
    pub implemented_count: usize,
    /// Largest spectral radius of the sampled loop over the grid (< 1).
    pub sampled_max_radius: f64,
    /// The grid point attaining it.
    pub sampled_worst: String,
    /// Grid points.
    pub grid_points: usize,
}

/// Runs the three checks; `Err` names the first that fails.
pub fn verify(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    opts: &AwareOptions,
    sol: &AwareSolution,
    abox: &ActuatorBox,
) -> Result<AwareVerification, AwareError> {
    let tol_eig = 0.5 * opts.margin;
    // 1. Rebuilt LMIs, judged in scaled units.
    let sc = state_scale(&opts.tolerances);
    let sinv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        NX,
        sc.iter().map(|s| 1.0 / s),
    ));
    let q_scaled = &sinv * &sol.q * &sinv;
    let q_min_eig = -max_eig(&(-&q_scaled));
    if !(q_min_eig > tol_eig) {
        return Err(AwareError::Verification(format!(
            "Q is not positive definite (min eigenvalue {q_min_eig:e})"
        )));
    }
    let mut lmi_max_eig = f64::NEG_INFINITY;
    let mut lmi_count = 0;
    for (i, &(v, w)) in model.speeds.vertices().iter().enumerate() {
        for c in model.corners() {
            let m = brl_physical(
                model,
                told,
                h,
                &opts.tolerances,
                &sol.q,
                &sol.gains.k[i],
                sol.gamma,
                v,
                w,
                &c,
            );
            // diag(S⁻¹, I, I) M diag(S⁻¹, I, I).
            let n = m.nrows();
            let mut t = DMatrix::identity(n, n);
            t.view_mut((0, 0), (NX, NX)).copy_from(&sinv);
            let e = max_eig(&(&t * m * &t));
            lmi_count += 1;
            if !(e < -tol_eig) {
                return Err(AwareError::Verification(format!(
                    "bounded-real LMI at speed vertex {} (v = {v:.3} m/s, 1/v = {w:.4}), corner {c:?}: max eigenvalue {e:e} (must be < 0)",
                    i + 1
                )));
            }
            lmi_max_eig = lmi_max_eig.max(e);
        }
    }
    // 2. Implemented loop over the actuator box.
    let (implemented_max_eig, implemented_count) =
        implemented_certificate(model, told, h, sol, abox)?;
    // 3. Sampled grid.
    let (sampled_max_radius, sampled_worst, grid_points) = sampled_grid(model, told, h, sol, abox)?;
    Ok(AwareVerification {
        lmi_count,
        lmi_max_eig,
        q_min_eig,
        implemented_max_eig,
        implemented_count,
        sampled_max_radius,
        sampled_worst,
        grid_points,
    })
}

/// State of the implemented loop: [∫e_y, e_y, Δψ, v_y, r, p_t, δ_t, p̂, δ̂].
const NI: usize = 9;

/// A_cl of the implemented loop (continuous time) at one vertex.
pub fn implemented_matrix(
    model: &AwareModel,
    v: f64,
    w: f64,
    c: &Corner,
    k: &[f64; NX],
    true_act: (f64, f64),
    told: (f64, f64),
) -> DMatrix<f64> {
    let (tau_t, t_t) = true_act;
    // The design model with the true actuator gives rows of [∫, e_y, Δψ, v_y, r, p_t, δ_t].
    let (a_t, b_t) = model.matrices(v, w, c, tau_t, t_t);
    let (a_c, b_c) = model.matrices(v, w, c, told.0, told.1);
    let mut a = DMatrix::zeros(NI, NI);
    for i in 0..NX {
        for j in 0..NX {
            a[(i, j)] = a_t[(i, j)];
        }
    }
    // u = K_x [∫, e_y, Δψ, v_y, r] + K_p p̂ + K_δ δ̂ enters the true actuator (rows 5, 6) and the
    // copy (rows 7, 8).
    let u_row = |j: usize| -> f64 {
        match j {
            0..=4 => k[j],
            7 => k[5],
            8 => k[6],
            _ => 0.0,
        }
    };
    for (row, bi) in [(5, b_t[5]), (6, b_t[6])] {
        for j in 0..NI {
            a[(row, j)] += bi * u_row(j);
        }
    }
    // The copy: its own 2×2 dynamics (told τ, T) plus its input.
    for r in 0..2 {
        for s in 0..2 {
            a[(7 + r, 7 + s)] = a_c[(5 + r, 5 + s)];
        }
        for j in 0..NI {
            a[(7 + r, j)] += b_c[5 + r] * u_row(j);
        }
    }
    a
}

fn implemented_certificate(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    sol: &AwareSolution,
    abox: &ActuatorBox,
) -> Result<(f64, usize), AwareError> {
    let told_pt = (told.tau, told.pade_time(h));
    let mut mats = Vec::new();
    for (i, &(v, w)) in model.speeds.vertices().iter().enumerate() {
        for c in model.corners() {
            for &tau in &abox.tau {
                for &d in &abox.delay {
                    mats.push(implemented_matrix(
                        model,
                        v,
                        w,
                        &c,
                        &sol.gains.k[i],
                        (tau, d + 0.5 * h),
                        told_pt,
                    ));
                }
            }
        }
    }
    // Find P ⪰ I, He(P A) ⪯ −2αP... here: He(P A_j) ⪯ −ε I, minimise t with P ⪯ t I.
    let np = NI * (NI + 1) / 2;
    let nv = np + 1;
    let p_of = |x: &[f64]| {
        DMatrix::from_fn(NI, NI, |i, j| {
            let (i, j) = if i <= j { (i, j) } else { (j, i) };
            x[j * (j + 1) / 2 + i]
        })
    };
    let mut pb = ProblemBuilder::new();
    let _ = pb.vars(nv);
    pb.minimise(sdp::Var(np), 1.0);
    let eps = 1e-6;
    for a in &mats {
        pb.lmi(Lmi::from_affine(nv, |x| {
            let p = p_of(x);
            let he = &p * a + a.transpose() * &p;
            -he - DMatrix::identity(NI, NI) * eps
        }));
    }
    pb.lmi(Lmi::from_affine(nv, |x| {
        p_of(x) - DMatrix::identity(NI, NI)
    }));
    pb.lmi(Lmi::from_affine(nv, |x| {
        DMatrix::identity(NI, NI) * x[np] - p_of(x)
    }));
    let prob = pb
        .build()
        .map_err(|e| AwareError::Invalid(format!("implemented-loop certificate: {e}")))?;
    let s = sdp::Backend::Native
        .solve(&prob, &sdp::Settings::default())
        .map_err(|e| AwareError::Invalid(format!("implemented-loop certificate: {e}")))?;
    match s.status {
        Status::Solved | Status::AlmostSolved => {}
        st => {
            return Err(AwareError::Verification(format!(
                "no common Lyapunov matrix proves the implemented loop stable over the actuator box τ ∈ [{}, {}] s, d ∈ [{}, {}] s (solver status {st:?})",
                abox.tau[0], abox.tau[1], abox.delay[0], abox.delay[1]
            )));
        }
    }
    let p = p_of(&s.x);
    let pmax = max_eig(&p);
    let mut worst = f64::NEG_INFINITY;
    for a in &mats {
        let he = &p * a + a.transpose() * &p;
        worst = worst.max(max_eig(&he) / pmax);
    }
    if !(worst < 0.0) {
        return Err(AwareError::Verification(format!(
            "implemented-loop certificate rebuilt: max eigenvalue of He(P A) {worst:e} (must be < 0)"
        )));
    }
    Ok((worst, mats.len()))
}

fn sampled_grid(
    model: &AwareModel,
    told: &SteeringActuator,
    h: f64,
    sol: &AwareSolution,
    abox: &ActuatorBox,
) -> Result<(f64, String, usize), AwareError> {
    let three = |iv: [f64; 2]| [iv[0], 0.5 * (iv[0] + iv[1]), iv[1]];
    let tri = model.speeds;
    let speeds: Vec<f64> = (0..5)
        .map(|i| tri.vx_min + (tri.vx_max - tri.vx_min) * i as f64 / 4.0)
        .collect();
    let mut worst = 0.0f64;
    let mut worst_pt = String::new();
    let mut n = 0;
    for &v in &speeds {
        let k = sol.gains.gain(v);
        for cf in three(model.cf) {
            for cr in three(model.cr) {
                for a in three(model.inv_m) {
                    for b in three(model.inv_iz) {
                        for tau in three(abox.tau) {
                            for d in three(abox.delay) {
                                let p = FrozenPlant {
                                    vx: v,
                                    m: 1.0 / a,
                                    iz: 1.0 / b,
                                    cf,
                                    cr,
                                    lf: model.lf,
                                    lr: model.lr,
                                    actuator: SteeringActuator { tau, delay: d },
                                };
                                let r = spectral_radius(&closed_loop(&p, &k, told, h));
                                n += 1;
                                if r > worst {
                                    worst = r;
                                    worst_pt = format!(
                                        "v = {v:.2} m/s, Cf = {cf:.0}, Cr = {cr:.0}, m = {:.0}, Iz = {:.0}, tau = {tau:.3} s, delay = {d:.3} s",
                                        1.0 / a,
                                        1.0 / b
                                    );
                                }
                            }
                        }
                    }
                }
            }
        }
    }
    if !(worst < 1.0) {
        return Err(AwareError::Verification(format!(
            "sampled loop unstable at {worst_pt}: spectral radius {worst:.6} (must be < 1)"
        )));
    }
    Ok((worst, worst_pt, n))
}
