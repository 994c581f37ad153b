//! The lateral loop (paper Sect. 3.1–3.2, Fig. 3): curvature feedforward δ_ffw (eq. 7–9,
//! [`feedforward`]) plus a feedback angle δ_fb from a [`LateralLaw`], limited to δ_cmd
//! (eq. 37–39, [`limits`]).
//!
//! The feedback laws:
//! - [`LateralLaw::LmiScheduled`] (controllers 1 and 2): the speed-scheduled state feedback
//!   δ_fb = Σ h_i(vx) K_i x (eq. 18–19, 22, 36, [`scheduling`]) with vertex gains from the robust
//!   LMI synthesis ([`crate::lmi`]);
//! - [`LateralLaw::Lqr`] (controller 3): LQR on the same error model ([`lqr`]);
//! - [`LateralLaw::Stanley`] (controller 4): the Stanley steering law ([`stanley`]);
//! - [`LateralLaw::Mpc`] (controller 5): linear time-varying MPC with the steering actuator
//!   ([`mpc`]), which has internal state (saved after the common part);
//! - [`LateralLaw::Aware`] (controllers 1 and 2 with `lateral_design = 2`): the actuator-aware
//!   robust law with its own feedforward ([`aware`]).
//!
//! A law is designed before the controller is built ([`crate::design`]). At each sample the
//! controller hands it a [`LateralContext`] (errors, measurement, path and s for a preview, the
//! feedforward, the sample time) and asks for δ_fb ([`LateralLaw::feedback`], which may advance
//! the law's own state); after the limits it tells the law the command actually applied
//! ([`LateralLaw::applied`]). A law's internal state is saved and restored with the controller's
//! ([`LateralLaw::save_state`], [`LateralLaw::restore_state`]): it is appended after the
//! [`crate::controller::STATE_LEN`] values every controller writes. The paper's law, LQR and
//! Stanley are stateless (empty state); the MPC's state is its command history, actuator
//! estimate and previous plan ([`mpc`]); the actuator-aware law's is described in [`aware`].

pub mod aware;
pub mod feedforward;
pub mod inverse_feedforward;
pub mod limits;
pub mod lqr;
pub mod lqr_aware;
pub mod mpc;
pub mod scheduling;
pub mod stanley;
pub mod stiffness_estimator;

use aware::AwareLaw;
use feedforward::FeedforwardOutput;
use lqr::LqrSchedule;
use mpc::MpcLaw;
use scheduling::ScheduledGains;
use stanley::Stanley;

use crate::longitudinal::speed_profile::SpeedProfile;
use crate::model::error_model::NX;
use crate::path::Path;
use crate::signals::Measurement;

/// What a lateral law may read at one sample.
#[derive(Debug, Clone, Copy)]
pub struct LateralContext<'a> {
    /// The measured vehicle state.
    pub meas: &'a Measurement,
    /// Lateral error e_y (+ left of the path) \[m\].
    pub e_y: f64,
    /// Heading error Δψ = ψ − ψ_d in (−π, π] \[rad\].
    pub e_psi: f64,
    /// The reference path (for a preview ahead of `s`).
    pub path: &'a Path,
    /// Arc length of the closest path point \[m\].
    pub s: f64,
    /// Path curvature ρ at `s` \[1/m\].
    pub kappa: f64,
    /// The feedforward of this sample.
    pub feedforward: &'a FeedforwardOutput,
    /// Sample time \[s\].
    pub dt: f64,
    /// The safe speed profile (the speeds along a prediction horizon).
    pub profile: &'a SpeedProfile,
}

impl LateralContext<'_> {
    /// The error-model state x = \[e_y, Δψ, v_y, r\] (eq. 13).
    pub fn error_state(&self) -> [f64; NX] {
        [self.e_y, self.e_psi, self.meas.vy, self.meas.r]
    }
}

/// A designed lateral feedback law.
// The LQR table is stored inline (no indirection in the step); one per controller.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum LateralLaw {
    /// Speed-scheduled state feedback with LMI-synthesised vertex gains (eq. 36; controllers 1, 2).
    LmiScheduled(ScheduledGains),
    /// LQR gains interpolated over speed (controller 3).
    Lqr(LqrSchedule),
    /// Stanley steering law (controller 4).
    Stanley(Stanley),
    /// Linear time-varying MPC (controller 5).
    Mpc(Box<MpcLaw>),
    /// The actuator-aware robust law with its own feedforward (controllers 1 and 2 with
    /// `lateral_design = 2`, [`aware`]).
    Aware(Box<AwareLaw>),
}

/// The steering angles of one sample before the limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LateralOutput {
    /// Feedforward angle \[rad\] (the common δ_ffw of eq. 7–9, or the law's own).
    pub delta_ffw: f64,
    /// Feedback angle δ_fb \[rad\].
    pub delta_fb: f64,
    /// The curvature the feedforward previewed \[1/m\].
    pub kappa_preview: f64,
}

impl LateralLaw {
    /// Feedforward and feedback of this sample (advances the law's own state). Every law but
    /// [`LateralLaw::Aware`] uses the common feedforward of the context.
    pub fn command(&mut self, ctx: &LateralContext<'_>) -> LateralOutput {
        if let LateralLaw::Aware(a) = self {
            let (delta_ffw, delta_fb) = a.command(ctx);
            return LateralOutput {
                delta_ffw,
                delta_fb,
                kappa_preview: a.diagnostics().kappa_preview,
            };
        }
        LateralOutput {
            delta_ffw: ctx.feedforward.delta_ffw,
            delta_fb: self.feedback(ctx),
            kappa_preview: ctx.feedforward.kappa_preview,
        }
    }

    /// δ_fb \[rad\] for this sample.
    pub fn feedback(&mut self, ctx: &LateralContext<'_>) -> f64 {
        match self {
            LateralLaw::Aware(a) => a.command(ctx).1,
            LateralLaw::LmiScheduled(g) => g.feedback(ctx.meas.vx, &ctx.error_state()),
            LateralLaw::Lqr(l) => l.feedback(ctx.meas.vx, &ctx.error_state()),
            LateralLaw::Stanley(s) => {
                s.feedback(ctx.e_y, ctx.e_psi, ctx.meas.vx, ctx.meas.r, ctx.kappa)
            }
            LateralLaw::Mpc(m) => m.feedback(ctx, ctx.profile),
        }
    }

    /// Told the steering command actually applied this sample, δ_cmd after the limits \[rad\].
    pub fn applied(&mut self, ctx: &LateralContext<'_>, delta_cmd: f64) {
        match self {
            LateralLaw::LmiScheduled(_) | LateralLaw::Lqr(_) | LateralLaw::Stanley(_) => {}
            LateralLaw::Mpc(m) => m.applied(ctx, delta_cmd),
            LateralLaw::Aware(a) => a.applied(delta_cmd),
        }
    }

    /// Number of values [`LateralLaw::save_state`] writes.
    pub fn state_len(&self) -> usize {
        match self {
            LateralLaw::LmiScheduled(_) | LateralLaw::Lqr(_) | LateralLaw::Stanley(_) => 0,
            LateralLaw::Mpc(m) => m.state_len(),
            LateralLaw::Aware(a) => a.state_len(),
        }
    }

    /// Append the internal state ([`LateralLaw::state_len`] values) to `out`.
    pub fn save_state(&self, out: &mut Vec<f64>) {
        match self {
            LateralLaw::LmiScheduled(_) | LateralLaw::Lqr(_) | LateralLaw::Stanley(_) => {}
            LateralLaw::Mpc(m) => m.save_state(out),
            LateralLaw::Aware(a) => a.save_state(out),
        }
    }

    /// Restore a state written by [`LateralLaw::save_state`] (`data` has
    /// [`LateralLaw::state_len`] finite values). `Err(i)`: value `i` is invalid; the state is
    /// then unchanged.
    pub fn restore_state(&mut self, data: &[f64]) -> Result<(), usize> {
        debug_assert_eq!(data.len(), self.state_len());
        match self {
            LateralLaw::LmiScheduled(_) | LateralLaw::Lqr(_) | LateralLaw::Stanley(_) => Ok(()),
            LateralLaw::Mpc(m) => m.restore_state(data),
            LateralLaw::Aware(a) => a.restore_state(data),
        }
    }

    /// Back to the state after the design.
    pub fn reset(&mut self) {
        match self {
            LateralLaw::LmiScheduled(_) | LateralLaw::Lqr(_) | LateralLaw::Stanley(_) => {}
            LateralLaw::Mpc(m) => m.reset(),
            LateralLaw::Aware(a) => a.reset(),
        }
    }

    /// The actuator-aware law's diagnostics, if this is one.
    pub fn aware_diagnostics(&self) -> Option<aware::AwareDiagnostics> {
        match self {
            LateralLaw::Aware(a) => Some(a.diagnostics()),
            _ => None,
        }
    }
}
