//! The actuator-aware synthesis (issue 11 item 2): H∞ state feedback from vertex LMIs on the
//! design model of [`super::design_model`], with one Lyapunov matrix over the whole polytope,
//! in two steps (errata 12): min γ² → γ*, then the smallest gain energy at γ = f·γ*.
//!
//! Channels: w = model errors on ṽ_y′ and r̃′ (unit: 1 m/s², 1 rad/s²); z = [∫e_y/(e_tol t_int),
//! e_y/e_tol, Δψ̃/ψ_tol, δ_fb/δ_tol]. The tolerances are Bryson's rule from the accuracy the
//! design is for (e_y 0.05 m, Δψ 0.5°, δ_fb 0.05 rad, t_int 1 s by default): weights chosen once
//! from stated tolerances, not tuned per scenario.
//!
//! In Q ≻ 0, Y_i = K_i Q (the congruence of eq. 25 with diag(Q, I, I)) the bounded-real LMI at
//! speed vertex i and parameter corner c is
//!
//! ```text
//! ⎡ He(A_ic Q + B Y_i)   E      (C Q + D Y_i)ᵀ ⎤
//! ⎢ Eᵀ                   −γ² I  0              ⎥ ≺ 0
//! ⎣ C Q + D Y_i          0      −I             ⎦
//! ```
//!
//! affine in (A, B Y_i), hence exact on the polytope at its vertices. Step 2 minimises t subject
//! to [t, Y_i; Y_iᵀ, Q] ⪰ 0 (K_i Q K_iᵀ ≤ t) at γ = f·γ*, which keeps the gains finite (the
//! step-1 optimum is approached with Q singular, errata 12). The problem is solved in scaled
//! units (states by [`STATE_SCALE`] times the tolerances, the input by δ_tol; errata 13) and the
//! gains are unscaled.

use std::time::Instant;

use nalgebra::DMatrix;
use sdp::{Backend, Lmi, ProblemBuilder, Settings, Status};

pub use super::blocks::{
    GainStructure, brl_physical, disturbance, max_eig, performance, state_scale,
};
use super::blocks::{Layout, VertexData};
use super::design_model::{AwareModel, NX, SpeedTriangle};
use super::vertex_lmi::{FixedData, vertex_lmi};
use crate::model::actuator::SteeringActuator;

/// Performance tolerances (Bryson's rule) of the design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Lateral error \[m\].
    pub e_y: f64,
    /// Heading error \[rad\].
    pub e_psi: f64,
    /// Feedback steering \[rad\].
    pub delta: f64,
    /// Time scale of the integral of e_y \[s\].
    pub t_int: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            e_y: 0.05,
            e_psi: 0.5_f64.to_radians(),
            delta: 0.05,
            t_int: 1.0,
        }
    }
}

/// Scales of [v_y, r] in the scaled problem \[m/s, rad/s\] (the other states use the tolerances).
pub const STATE_SCALE: [f64; 2] = [0.2, 0.05];

/// Settings of the synthesis.
#[derive(Debug, Clone, PartialEq)]
pub struct AwareOptions {
    /// Tolerances of the performance output.
    pub tolerances: Tolerances,
    /// f in γ = f·γ* (> 1).
    pub gamma_factor: f64,
    /// Strictness margin ε of every LMI (scaled units).
    pub margin: f64,
    /// Which states the feedback uses.
    pub structure: GainStructure,
    /// Actuator range [τ_lo, τ_hi], [d_lo, d_hi] the LMIs cover (vertices of (1/τ, 1/T)); `None`:
    /// the told actuator only.
    pub actuator_box: Option<([f64; 2], [f64; 2])>,
    /// Which solver.
    pub backend: Backend,
    /// Solver settings.
    pub settings: Settings,
}

impl Default for AwareOptions {
    fn default() -> Self {
        AwareOptions {
            tolerances: Tolerances::default(),
            gamma_factor: 1.5,
            margin: 1e-6,
            structure: GainStructure::Full,
            actuator_box: None,
            backend: Backend::Native,
            settings: Settings::default(),
        }
    }
}

/// The three vertex gains over the speed triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AwareGains {
    /// The speed polytope.
    pub speeds: SpeedTriangle,
    /// K_i for [∫e_y, e_y, Δψ̃, ṽ_y, r̃, p, δ̃], vertices in [`SpeedTriangle::vertices`] order.
    pub k: [[f64; NX]; 3],
}

impl AwareGains {
    /// The scheduled gain K(v) = Σ λ_i(v) K_i.
    pub fn gain(&self, vx: f64) -> [f64; NX] {
        let l = self.speeds.weights(vx);
        std::array::from_fn(|j| (0..3).map(|i| l[i] * self.k[i][j]).sum())
    }
}

/// A failed synthesis.
#[derive(Debug, Clone, PartialEq)]
pub enum AwareError {
    /// A design parameter out of range.
    Invalid(String),
    /// The solver stopped without a usable solution.
    Solver {
        /// Which step.
        stage: &'static str,
        /// Its status.
        status: String,
    },
    /// The problem is infeasible (no common Lyapunov matrix).
    Infeasible(String),
    /// A check after the solve failed.
    Verification(String),
}

impl std::fmt::Display for AwareError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AwareError::Invalid(s) => write!(f, "invalid design parameters: {s}"),
            AwareError::Solver { stage, status } => {
                write!(f, "LMI solver failed in {stage}: {status}")
            }
            AwareError::Infeasible(s) => write!(f, "the design LMIs are infeasible: {s}"),
            AwareError::Verification(s) => write!(f, "verification failed: {s}"),
        }
    }
}

impl std::error::Error for AwareError {}

/// The solved design before verification.
#[derive(Debug, Clone, PartialEq)]
pub struct AwareSolution {
    /// Vertex gains (physical units).
    pub gains: AwareGains,
    /// γ* of step 1.
    pub gamma_star: f64,
    /// γ = f·γ* certified by step 2.
    pub gamma: f64,
    /// Q (physical units) of step 2.
    pub q: DMatrix<f64>,
    /// Interior-point iterations of both steps.
    pub iterations: u32,
    /// Wall time of both solves \[s\].
    pub solve_time_s: f64,
}

/// Solves the design for the told actuator `act` at sample time `h`.
pub fn synthesize(
    model: &AwareModel,
    act: &SteeringActuator,
    h: f64,
    opts: &AwareOptions,
) -> Result<AwareSolution, AwareError> {
    synthesize_accepted(model, act, h, opts, &[1.0], &mut |_| Ok(())).map(|(s, ())| s)
}

/// The back-off ladder of γ: the factors (× f) step 2 tries in turn until a solution is accepted.
pub const BACKOFF: [f64; 5] = [1.0, 4.0 / 3.0, 2.0, 3.0, 4.5];

/// Step 1 once, then step 2 with γ = f·ladder\[k\]·γ* for k = 0, 1, … until `accept` returns
/// `Ok` (the verification: a softer γ gives smaller gains, which the sampled loop with the real
/// dead time tolerates better than the Padé model predicts); the last rejection if none is
/// accepted.
pub fn synthesize_accepted<T>(
    model: &AwareModel,
    act: &SteeringActuator,
    h: f64,
    opts: &AwareOptions,
    ladder: &[f64],
    accept: &mut dyn FnMut(&AwareSolution) -> Result<T, AwareError>,
) -> Result<(AwareSolution, T), AwareError> {
    validate(model, act, h, opts)?;
    let start = Instant::now();
    let tol = &opts.tolerances;
    let sc = state_scale(tol);
    let su = tol.delta;
    let dsc = DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&sc));
    let dinv = DMatrix::from_diagonal(&nalgebra::DVector::from_iterator(
        NX,
        sc.iter().map(|s| 1.0 / s),
    ));
    let (c_phys, d_phys) = performance(tol);
    let c = &c_phys * &dsc;
    let d = &d_phys * su;
    let e = &dinv * disturbance();
    let t_pade = act.pade_time(h);
    let speeds = model.speeds.vertices();
    let corners = model.corners();
    let mut verts: Vec<(usize, VertexData)> = Vec::new();
    let acts: Vec<(f64, f64)> = match opts.actuator_box {
        None => vec![(act.tau, t_pade)],
        Some((tau, d)) => tau
            .iter()
            .flat_map(|&t| d.iter().map(move |&dd| (t, dd + 0.5 * h)))
            .collect(),
    };
    for (i, &(v, w)) in speeds.iter().enumerate() {
        for c in &corners {
            for &(tau, tp) in &acts {
                let (a, b) = model.matrices(v, w, c, tau, tp);
                let a = DMatrix::from_column_slice(NX, NX, a.as_slice());
                let b = DMatrix::from_column_slice(NX, 1, b.as_slice());
                verts.push((
                    i,
                    VertexData {
                        a: &dinv * a * &dsc,
                        b: &dinv * b * su,
                    },
                ));
            }
        }
    }
    let eps = opts.margin;
    let eet = &e * e.transpose();
    let lay = Layout::new(opts.structure);
    let nvar = lay.n_vars();
    let is = lay.scalar();
    // The vertex data in fixed size, once for both steps (`vertex_lmi.rs`).
    let fixed: Vec<(usize, FixedData)> = verts
        .iter()
        .map(|(i, vd)| (*i, FixedData::new(vd, &eet, &c, &d)))
        .collect();
    let build = |step2: Option<f64>| -> Result<sdp::Problem, AwareError> {
        let mut pb = ProblemBuilder::new();
        let _ = pb.vars(nvar);
        pb.minimise(sdp::Var(is), 1.0);
        for (i, fd) in &fixed {
            // F(x) = −brl_reduced − εI ⪰ 0 (affine: −εI is part of F₀).
            pb.lmi(vertex_lmi(&lay, fd, *i, step2, eps));
        }
        // Q − εI ⪰ 0.
        pb.lmi(Lmi::from_affine(nvar, |x| {
            lay.q_of(x) - DMatrix::identity(NX, NX) * eps
        }));
        if step2.is_some() {
            for i in 0..3 {
                pb.lmi(Lmi::from_affine(nvar, |x| {
                    let mut m = DMatrix::zeros(NX + 1, NX + 1);
                    m[(0, 0)] = x[is];
                    let y = lay.y_of(x, i);
                    m.view_mut((0, 1), (1, NX)).copy_from(&y);
                    m.view_mut((1, 0), (NX, 1)).copy_from(&y.transpose());
                    m.view_mut((1, 1), (NX, NX)).copy_from(&lay.q_of(x));
                    m
                }));
            }
        }
        pb.build()
            .map_err(|err| AwareError::Invalid(format!("LMI assembly: {err}")))
    };
    let solve = |p: &sdp::Problem, stage: &'static str| -> Result<sdp::Solution, AwareError> {
        let sol = opts
            .backend
            .solve(p, &opts.settings)
            .map_err(|err| AwareError::Invalid(format!("{stage}: {err}")))?;
        match sol.status {
            Status::Solved | Status::AlmostSolved => Ok(sol),
            Status::PrimalInfeasible | Status::AlmostPrimalInfeasible => {
                Err(AwareError::Infeasible(format!(
                    "{stage}: no common Lyapunov matrix over the box (reduce the uncertainty or the speed range)"
                )))
            }
            s => Err(AwareError::Solver {
                stage,
                status: format!("{s:?}"),
            }),
        }
    };
    let p1 = build(None)?;
    let s1 = solve(&p1, "step 1: min gamma^2")?;
    let gamma_star = s1.x[is].max(0.0).sqrt();
    let mut last = None;
    let mut iterations = s1.iterations;
    for &rung in ladder {
        let gamma = opts.gamma_factor * rung * gamma_star;
        let p2 = build(Some(gamma * gamma))?;
        let s2 = solve(&p2, "step 2: min gain energy")?;
        iterations += s2.iterations;
        let q_s = lay.q_of(&s2.x);
        let q_inv = q_s
            .clone()
            .try_inverse()
            .ok_or_else(|| AwareError::Verification("Q is singular".into()))?;
        let mut k = [[0.0; NX]; 3];
        for (i, ki) in k.iter_mut().enumerate() {
            let kk = (lay.y_of(&s2.x, i) * &q_inv) * su * &dinv;
            for j in 0..NX {
                ki[j] = kk[(0, j)];
            }
        }
        let q = &dsc * q_s * &dsc;
        let solution = AwareSolution {
            gains: AwareGains {
                speeds: model.speeds,
                k,
            },
            gamma_star,
            gamma,
            q,
            iterations,
            solve_time_s: start.elapsed().as_secs_f64(),
        };
        match accept(&solution) {
            Ok(t) => return Ok((solution, t)),
            Err(e) => last = Some(e),
        }
    }
    Err(last.unwrap_or_else(|| AwareError::Invalid("empty back-off ladder".into())))
}

fn validate(
    m: &AwareModel,
    act: &SteeringActuator,
    h: f64,
    o: &AwareOptions,
) -> Result<(), AwareError> {
    let pos = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(AwareError::Invalid(format!(
                "{name} = {v} must be finite and > 0"
            )))
        }
    };
    pos("lf", m.lf)?;
    pos("lr", m.lr)?;
    for (n, iv) in [
        ("Cf", m.cf),
        ("Cr", m.cr),
        ("1/m", m.inv_m),
        ("1/Iz", m.inv_iz),
    ] {
        pos(n, iv[0])?;
        pos(n, iv[1])?;
        if iv[0] > iv[1] {
            return Err(AwareError::Invalid(format!(
                "{n} interval [{}, {}] is empty",
                iv[0], iv[1]
            )));
        }
    }
    pos("vx_min", m.speeds.vx_min)?;
    if m.speeds.vx_max.is_nan() || m.speeds.vx_min.is_nan() || m.speeds.vx_max <= m.speeds.vx_min {
        return Err(AwareError::Invalid(format!(
            "vx_max = {} must exceed vx_min = {}",
            m.speeds.vx_max, m.speeds.vx_min
        )));
    }
    pos("steer_tau", act.tau)?;
    if !(act.delay.is_finite() && act.delay >= 0.0) {
        return Err(AwareError::Invalid(format!(
            "steer_delay = {} must be ≥ 0",
            act.delay
        )));
    }
    pos("sample time", h)?;
    let t = &o.tolerances;
    pos("tolerance e_y", t.e_y)?;
    pos("tolerance e_psi", t.e_psi)?;
    pos("tolerance delta", t.delta)?;
    pos("tolerance t_int", t.t_int)?;
    if !(o.gamma_factor.is_finite() && o.gamma_factor > 1.0) {
        return Err(AwareError::Invalid(format!(
            "gamma factor {} must be > 1",
            o.gamma_factor
        )));
    }
    Ok(())
}
