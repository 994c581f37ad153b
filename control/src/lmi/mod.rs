//! Robust LMI synthesis of the speed-scheduled feedback gains K_1..K_4 (paper Sect. 3.2,
//! eq. 10–36), in the corrected and feasible form of errata items 4–14, solved with clarabel.
//!
//! * [`DesignModel`]: the error model x = [e_y, Δψ, v_y, r], u = δ_fb, w = [w1, ρ, w2, w3, δ_ffw]
//!   (eq. 13, errata 4–7, [`crate::model::error_model`]) with uncertainty in Cf, Cr, 1/m and 1/Iz
//!   separately (errata 5–6) and the (vx, 1/vx) polytope (eq. 18–19, errata 8,
//!   [`crate::lateral::scheduling`]). The design step ([`crate::design`]) builds it from the
//!   controller's parameters and is the synthesis's caller in the library.
//! * [`Formulation::VertexExact`] (default, errata 11): bounded-real-lemma LMIs at all corners.
//!   Step 1 minimises γ² → γ*; step 2 fixes γ = f·γ* and minimises the gain energy (errata 12).
//! * [`Formulation::PaperTheorem1`]: eq. (28) as printed (vertex indices on H, errata 9), which
//!   is infeasible for the paper's uncertainty set (errata 10): returns
//!   [`SynthesisError::Infeasible`].
//! * Every result is verified a posteriori ([`Verification`]).
//!
//! Files: `design_model.rs` (the uncertainty box, eq. 14–17), `vertex.rs` (the vertex LMIs),
//! `verify.rs` (the a-posteriori checks), `theorem1.rs` (eq. 28 as printed), `options.rs` and
//! `outcome.rs` (options, result, errors), `solve.rs` and `svec.rs` (the SDP layer over
//! clarabel), `blas.rs` (BLAS/LAPACK: one caller at a time, LAPACK's error handler). Designs on other models (e.g. the
//! error model augmented with the steering actuator) belong here as further formulations.
//!
//! ## Weighting choice (errata 12), defaults of [`SynthesisOptions`]
//! With the paper's w and z = [e_y, Δψ, v_y], γ* is O(10²) (the ρ → Δψ, v_y DC gain is the
//! kinematic side slip, independent of K) and clarabel fails numerically on it (measured: also via
//! cvxpy). The defaults therefore
//! * keep all five disturbance columns in the model but weight ρ and δ_ffw by 0
//!   (`w_weights = [1, 0, 1, 1, 0]`): ρ is measured and δ_ffw is computed from it by the
//!   feedforward (Sect. 3.1), and together they largely cancel; treating them as independent
//!   unknown disturbances only makes γ* large and the gains large;
//! * weight v_y lightly (`z_weights = [1, 1, 0.1]`) and add a control-effort output 1·δ_fb
//!   (`u_weight = 1`). γ* ≈ 2.46 for the FMU's defaults. Like any H∞ state-feedback optimum it
//!   is approached with Q tending to singular, so the step-1 gains are huge (10³–10⁴) and unused;
//! * step 2 (γ = f·γ*, minimum gain energy) with `gamma_factor = 2.5`. With f = 1.3 the gains
//!   have |K_Δψ| ≈ 3.5 rad/rad and the loop with the plant's 0.1 s steering lag + 0.05 s dead time
//!   is unstable (errata 14; test `lmi_synthesis`); with 2.5 the default design is stable with the
//!   actuator over the whole frozen grid. For other designs (e.g. controller 2, whose γ* is
//!   smaller) `relax_for_actuator` raises f by ×1.25 steps until the actuator check passes
//!   (controller 2 ends at f ≈ 4.9), and the result reports the γ actually certified.
//!
//! ## Numerics (errata 13)
//! * Step 1 is solved in the equivalent form with γ² on the output block and step 2 with the
//!   disturbance block eliminated (Schur complements, see `vertex.rs`): 8×8 LMIs instead of
//!   13×13; zero-weight disturbance columns are dropped. The verification rebuilds the full
//!   13×13 matrices of eq. (25) in physical units.
//! * Only the input is scaled (ũ = δ·max|B1|); a state scaling was measured to be harmful here.
//! * Clarabel settings: tolerance 1e-7, chordal decomposition off (it slowed the solve), one
//!   thread, one BLAS/LAPACK caller at a time (`blas.rs`; OpenBLAS, if linked, pinned to one thread).
//! * Cost (measured on the shared 2-core development machine): the default design takes two
//!   solves of ~34 iterations, 64 PSD cones of size 8, ≈ 0.3 s CPU per synthesis (≈ 0.3 s wall
//!   at load 4, up to ≈ 1 s wall at load 12); cvxpy + Clarabel on the same LMIs took 2.5–4 s
//!   wall. The target of ≤ 20 ms is **not** met: the time is clarabel's direct KKT
//!   factorisation and its per-cone eigen-decompositions (profiled), not problem assembly or
//!   verification. See `benches/synthesis.rs` and `scripts/lmi_cvxpy.py --bench`.
//! * Speed-ups measured and **not** adopted (FMU defaults, release build, CPU time of the
//!   `lmi_json` example with `"repeat": 10`, two runs each: controller 1 0.30–0.42 s,
//!   controller 2 0.18–0.21 s per synthesis today; `perf`: QDLDL solves 19 %, factorisation
//!   18 %, KKT mat-vec of the iterative refinement 13 %, `dsterf` 4 %). The criterion was the
//!   same solution: γ* and K within 1e-4 relative of today's values.
//!   - Step 1 with the output block Ẑ_i = CQ̂ + DĤ_i, which is the same for all corners of a
//!     speed vertex, lifted into one slack X_i ⪰ Ẑ_iᵀẐ_i/(γ² − ε) per speed vertex (an exact
//!     reformulation: 4×4 corner cones instead of 8×8): controller 1 0.22–0.24 s instead of
//!     0.30–0.32 s CPU, γ* within 1.2e-7; but step 2 then ends `Solved` where today it stalls
//!     at `AlmostSolved` one iteration earlier (gap 7e-7), which moves the smallest gain
//!     entries by up to 3e-3 (controller 2: γ* 1.5e-4, K up to 3e-2). Today's gains are not
//!     converged to 1e-4 themselves: `tol` 1e-8 alone moves controller 2's γ* by 5e-5 and its
//!     K by up to 3e-2, static regularisation off moves its γ* by 3.8e-3.
//!   - The same lifting in step 2: with clarabel's static regularisation the primal residual
//!     stalls at ≈ 1e-7 and the rebuilt LMIs fail (+4e-7); without it controller 1 converges
//!     but controller 2 ends in `NumericalError`.
//!   - Two of controller 1's 16 corners are redundant: the LMI is affine in
//!     (Cf/m, Cr/m, Cf/Iz, Cr/Iz), and (Cf−, Cr−, m_min, Iz_min) and (Cf+, Cr+, m_max, Iz_max)
//!     lie in the convex hull of the other 14 corners' images (checked with an LP), because
//!     Cf± and Cr± share the relative spread C_unc. Not used: at most 12 % fewer cones, and
//!     dropping constraints changes the central path, hence the last digits of K, like the
//!     lifting.

mod blas;
mod design_model;
mod options;
mod outcome;
mod solve;
mod svec;
mod theorem1;
mod verify;
mod vertex;

use std::time::Instant;

use sdp::Status;

pub use design_model::DesignModel;
#[cfg(test)]
pub(crate) use design_model::tests::FMU_DEFAULT;
pub use options::{ActuatorModel, Formulation, LmiSolver, SynthesisOptions};
pub use outcome::{SynthesisError, SynthesisResult};
pub use svec::{smat, svec, svec_index, svec_len};
pub use verify::{Verification, actuator_margin};

use crate::lateral::scheduling::ScheduledGains;
use crate::model::error_model::NX;
use solve::Sdp;
use vertex::{Performance, S0, Scaling, Stage};

pub(crate) fn status_name(s: Status) -> String {
    format!("{s:?}")
}

pub(crate) fn usable(s: Status) -> bool {
    s.is_usable()
}

pub(crate) fn infeasible(s: Status) -> bool {
    matches!(s, Status::PrimalInfeasible | Status::AlmostPrimalInfeasible)
}

/// Synthesises and verifies the scheduled gains for `model` (see the module docs).
pub fn synthesize(
    model: &DesignModel,
    opts: &SynthesisOptions,
) -> Result<SynthesisResult, SynthesisError> {
    let t0 = Instant::now();
    model.validate()?;
    opts.validate()?;
    match opts.formulation {
        Formulation::VertexExact => synthesize_vertex(model, opts, t0),
        Formulation::PaperTheorem1 => theorem1::solve_theorem1(model, opts),
    }
}

fn synthesize_vertex(
    model: &DesignModel,
    opts: &SynthesisOptions,
    t0: Instant,
) -> Result<SynthesisResult, SynthesisError> {
    let perf = Performance::new(
        opts.z_weights,
        opts.u_weight,
        opts.w_weights,
        opts.decay_rate,
    );
    let points = vertex::vertex_points(model, opts.tie_stiffness);
    let sc = Scaling::for_model(model);
    let settings = opts.settings();

    // Step 1: min γ².
    let (n_var, c, lmis) =
        vertex::build_lmis(model, &points, &perf, &sc, Stage::MinGamma, opts.lmi_margin);
    let s1 = Sdp { n_var, c, lmis }
        .solve(&settings)
        .map_err(|e| SynthesisError::SolverFailed {
            stage: "step 1: min γ²".into(),
            status: e,
        })?;
    if infeasible(s1.status) {
        return Err(SynthesisError::Infeasible {
            formulation: "VertexExact".into(),
            detail: format!(
                "clarabel reports {} for min γ² over {} vertex LMIs: no common Lyapunov matrix \
                 stabilises all corners (reduce the uncertainty or the speed range)",
                status_name(s1.status),
                points.len()
            ),
        });
    }
    if !usable(s1.status) {
        return Err(SynthesisError::SolverFailed {
            stage: "step 1: min γ²".into(),
            status: status_name(s1.status),
        });
    }
    let g2_star = s1.x[S0];
    if !(g2_star.is_finite() && g2_star > 0.0) {
        return Err(SynthesisError::SolverFailed {
            stage: "step 1: min γ²".into(),
            status: format!("γ*² = {g2_star}"),
        });
    }
    let gamma_star = g2_star.sqrt();
    let mut factor = opts.gamma_factor;
    let mut iterations = s1.iterations;
    loop {
        let gamma = factor * gamma_star;
        let (gains, q, status, it, verified) = gain_step(model, opts, &points, &perf, &sc, gamma)?;
        iterations += it;
        let actuator_failed = matches!(
            &verified,
            Err(SynthesisError::VerificationFailed { which, .. }) if which.contains("actuator")
        );
        if actuator_failed && opts.relax_for_actuator && factor * 1.25 <= opts.max_gamma_factor {
            factor *= 1.25;
            continue;
        }
        let verification = verified?;
        return Ok(SynthesisResult {
            gains,
            gamma_star,
            gamma,
            status,
            iterations,
            solve_time_s: t0.elapsed().as_secs_f64(),
            q,
            verification,
        });
    }
}

/// Step 2 at fixed γ (min gain energy), unscaling, K_i = H_i Q⁻¹ and verification.
#[allow(clippy::type_complexity, non_snake_case)]
fn gain_step(
    model: &DesignModel,
    opts: &SynthesisOptions,
    points: &[vertex::VertexPoint],
    perf: &Performance,
    sc: &Scaling,
    gamma: f64,
) -> Result<
    (
        ScheduledGains,
        [[f64; NX]; NX],
        String,
        u32,
        Result<Verification, SynthesisError>,
    ),
    SynthesisError,
> {
    let (n_var, c, lmis) = vertex::build_lmis(
        model,
        points,
        perf,
        sc,
        Stage::MinGain { g2: gamma * gamma },
        opts.lmi_margin,
    );
    let s2 = Sdp { n_var, c, lmis }
        .solve(&opts.settings())
        .map_err(|e| SynthesisError::SolverFailed {
            stage: "step 2: min gain energy".into(),
            status: e,
        })?;
    if !usable(s2.status) {
        return Err(SynthesisError::SolverFailed {
            stage: format!("step 2: min gain energy at γ = {gamma:.4}"),
            status: status_name(s2.status),
        });
    }
    let Q = sc.unscale_q(&vertex::q_of(&s2.x));
    let H: [_; 4] = std::array::from_fn(|i| sc.unscale_h(&vertex::h_of(&s2.x, i)));
    let Qinv = Q
        .try_inverse()
        .ok_or_else(|| SynthesisError::VerificationFailed {
            which: "Q ≻ 0 (Lyapunov matrix is singular)".into(),
            by: 0.0,
        })?;
    let mut k = [[0.0; NX]; 4];
    for (ki, hi) in k.iter_mut().zip(H.iter()) {
        let kr = hi * Qinv;
        for j in 0..NX {
            ki[j] = kr[(0, j)];
        }
    }
    if k.iter().flatten().any(|v| !v.is_finite()) {
        return Err(SynthesisError::VerificationFailed {
            which: "gains K_i = H_i Q⁻¹ are not finite".into(),
            by: f64::NAN,
        });
    }
    let gains = ScheduledGains {
        polytope: model.polytope(),
        k,
    };
    let verified = verify::verify(
        model,
        points,
        perf,
        &Q,
        &H,
        gamma * gamma,
        &gains,
        opts.actuator.as_ref(),
        opts.verify_tol,
    );
    let q = std::array::from_fn(|i| std::array::from_fn(|j| Q[(i, j)]));
    Ok((gains, q, status_name(s2.status), s2.iterations, verified))
}
