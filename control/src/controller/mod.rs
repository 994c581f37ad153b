//! The assembled path-following controller (paper Fig. 3): projection → errors, safe speed
//! profile → (vx_ref, ax_ref), feedforward δ_ffw (eq. 5–9) + feedback δ_fb from the lateral law
//! ([`crate::lateral`]) → steering limits (eq. 37–39) → δ_cmd, and the longitudinal law
//! ([`crate::longitudinal`]: RBF-SMC eq. 40–50 for controllers 1, 3, 4; eq. 58 for controller 2)
//! → F_x.
//!
//! A controller is built from an already designed lateral law; [`crate::design`] designs it from
//! the parameters (LMI synthesis, LQR) and builds the controller.
//!
//! One call of [`PathController::step`] is one sample (the FMU's doStep, sample-and-hold with the
//! communication step as sample time). The step allocates nothing. The first step projects
//! globally and starts the speed profile's forward pass at the vehicle's speed there (entry
//! speed); later steps warm-start the projection from the previous s, searching 1 m back and
//! 5 m + 2·|vx|·dt ahead, so the projection never jumps back along a self-approaching path.
//!
//! Controllers 3 and 4 use the RBF-SMC speed loop of controller 1, so that only the lateral law
//! differs from controller 1 (issue 5 item 5).

use std::fmt;

use crate::design::DesignError;
use crate::lateral::feedforward::Feedforward;
use crate::lateral::limits::SteeringLimits;
use crate::lateral::{LateralContext, LateralLaw};
use crate::longitudinal::rbf_smc::{NODES, RbfSmcState};
use crate::longitudinal::speed_profile::SpeedProfile;
use crate::longitudinal::surface::Surface;
use crate::longitudinal::{LongitudinalInput, LongitudinalLaw};
use crate::params::{ControllerKind, ControllerParams};
use crate::path::{Path, Projection, wrap_angle};
pub use crate::signals::{Command, Measurement};

/// Version tag stored as the first value of [`PathController::save`].
pub const STATE_VERSION: f64 = 1.0;
/// Number of values every controller writes in [`PathController::save`] (version, projection,
/// speed profile entry, sliding surface, RBF weights). A lateral law with internal state appends
/// its [`LateralLaw::state_len`] values; today's laws have none, so this is the whole state of
/// controllers 1–4 ([`PathController::state_len`]).
pub const STATE_LEN: usize = 7 + 2 * NODES;

/// Search window of the warm-started projection behind the previous s \[m\].
pub const PROJECTION_BACK: f64 = 1.0;
/// Fixed part of the search window ahead of the previous s \[m\] (plus 2·|vx|·dt).
pub const PROJECTION_AHEAD: f64 = 5.0;

/// Errors of stepping and state restore.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlError {
    /// A measurement is NaN or infinite.
    NonFiniteMeasurement {
        /// Input name.
        name: &'static str,
        /// Value seen.
        value: f64,
    },
    /// The sample time is not finite and positive.
    InvalidStep {
        /// dt seen \[s\].
        dt: f64,
    },
    /// A saved state has the wrong length.
    StateLength {
        /// Expected length.
        expected: usize,
        /// Length seen.
        found: usize,
    },
    /// A saved state has an invalid value.
    StateValue {
        /// Index in the state vector.
        index: usize,
        /// Value seen.
        value: f64,
    },
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::NonFiniteMeasurement { name, value } => {
                write!(f, "measurement {name} = {value} is not finite")
            }
            ControlError::InvalidStep { dt } => {
                write!(f, "sample time dt = {dt} s must be finite and > 0")
            }
            ControlError::StateLength { expected, found } => {
                write!(
                    f,
                    "controller state has {found} values, expected {expected}"
                )
            }
            ControlError::StateValue { index, value } => {
                write!(f, "controller state value {index} = {value} is invalid")
            }
        }
    }
}

impl std::error::Error for ControlError {}

/// Internal state of the projection, the speed profile's entry and the longitudinal law (the
/// first [`STATE_LEN`] values of [`PathController::save`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct State {
    started: bool,
    s: f64,
    s_entry: f64,
    v_entry: f64,
    rbf: RbfSmcState,
}

/// The stop reference past the end of `path` (see [`PathController::set_stop_past_end`]).
fn stop_reference(
    path: &Path,
    profile: &SpeedProfile,
    meas: &Measurement,
    proj: &Projection,
) -> (f64, f64) {
    let (tx, ty) = (proj.psi_d.cos(), proj.psi_d.sin());
    let d = ((meas.x - proj.x) * tx + (meas.y - proj.y) * ty).max(0.0);
    let (v_end, _) = profile.reference(path.length());
    let a = profile.params().a_limit(0.0, 0.0, 1.0);
    let v2 = v_end * v_end - 2.0 * a * d;
    if v2 > 0.0 {
        (v2.sqrt(), -a)
    } else {
        (0.0, 0.0)
    }
}

/// The path-following controller.
#[derive(Debug, Clone)]
pub struct PathController {
    params: ControllerParams,
    kind: ControllerKind,
    path: Path,
    feedforward: Feedforward,
    limits: SteeringLimits,
    profile: SpeedProfile,
    lateral: LateralLaw,
    longitudinal: LongitudinalLaw,
    initial: State,
    state: State,
    /// Past the path's end, brake to a stop on the end tangent ([`PathController::set_stop_past_end`]).
    stop_past_end: bool,
}

impl PathController {
    /// Build the controller around a designed lateral law (see [`crate::design`], which designs
    /// the law for the parameters' `controller` and builds the controller). The feedforward,
    /// limits, speed profile and longitudinal law come from `params`: the RBF-SMC (eq. 40–50),
    /// or eq. (58) for controller 2.
    pub fn new(
        params: ControllerParams,
        path: Path,
        lateral: LateralLaw,
    ) -> Result<Self, DesignError> {
        params.validate().map_err(DesignError::Param)?;
        let kind = params.kind().expect("validated");
        let longitudinal = match kind {
            ControllerKind::Comparison => LongitudinalLaw::ExpReaching(params.exp_reaching_smc()),
            _ => LongitudinalLaw::RbfSmc(params.rbf_smc()),
        };
        let rbf = params.rbf_smc().initial_state();
        let initial = State {
            started: false,
            s: 0.0,
            s_entry: 0.0,
            v_entry: params.v_cruise,
            rbf,
        };
        Ok(PathController {
            feedforward: params.feedforward(),
            limits: params.steering_limits(),
            profile: SpeedProfile::new(&path, params.speed_profile()).map_err(DesignError::Path)?,
            params,
            kind,
            path,
            lateral,
            longitudinal,
            initial,
            state: initial,
            stop_past_end: false,
        })
    }

    /// Past the end of the path (`path_end_reached`), replace the speed profile's reference by a
    /// stop on the end tangent: vx_ref = √(max(0, v_L² − 2 a d)), ax_ref = −a while vx_ref > 0
    /// (then 0), with v_L the profile's speed at the end, d the distance travelled past the end
    /// along its tangent and a the profile's admissible straight-line deceleration
    /// (`SpeedProfileParams::a_limit(0, 0, 1)`, eq. 55). The lateral law keeps following the end
    /// tangent (the projection past the end measures e_y and e_psi against it). Off by default:
    /// the references are then the profile's, clamped to the end.
    pub fn set_stop_past_end(&mut self, on: bool) {
        self.stop_past_end = on;
    }

    /// The parameters.
    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// The controller kind.
    pub fn kind(&self) -> ControllerKind {
        self.kind
    }

    /// The reference path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The lateral feedback law.
    pub fn lateral(&self) -> &LateralLaw {
        &self.lateral
    }

    /// The feedforward (eq. 5–9).
    pub fn feedforward(&self) -> &Feedforward {
        &self.feedforward
    }

    /// The safe speed profile (after the first step: with the vehicle's entry speed).
    pub fn speed_profile(&self) -> &SpeedProfile {
        &self.profile
    }

    /// Back to the state after construction.
    pub fn reset(&mut self) {
        self.state = self.initial;
        self.lateral.reset();
        self.profile.set_entry(0.0, self.params.v_cruise);
    }

    /// One control sample of length `dt` \[s\]. A non-finite measurement or dt returns an error
    /// and leaves the state unchanged.
    pub fn step(&mut self, meas: &Measurement, dt: f64) -> Result<Command, ControlError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ControlError::InvalidStep { dt });
        }
        for (name, value) in [
            ("X", meas.x),
            ("Y", meas.y),
            ("psi", meas.psi),
            ("vx", meas.vx),
            ("vy", meas.vy),
            ("r", meas.r),
        ] {
            if !value.is_finite() {
                return Err(ControlError::NonFiniteMeasurement { name, value });
            }
        }
        let st = &mut self.state;
        let proj = if st.started {
            self.path.project_near(
                meas.x,
                meas.y,
                st.s,
                PROJECTION_BACK,
                PROJECTION_AHEAD + 2.0 * meas.vx.abs() * dt,
            )
        } else {
            let p = self.path.project(meas.x, meas.y);
            st.started = true;
            st.s_entry = p.s;
            st.v_entry = meas.vx.max(0.0);
            self.profile.set_entry(st.s_entry, st.v_entry);
            p
        };
        st.s = proj.s;
        let e_psi = wrap_angle(meas.psi - proj.psi_d);
        let path_end_reached = proj.beyond_end || proj.s >= self.path.length() - 1e-6;
        let (vx_ref, ax_ref) = if self.stop_past_end && path_end_reached {
            stop_reference(&self.path, &self.profile, meas, &proj)
        } else {
            self.profile.reference(proj.s)
        };

        let ff = self
            .feedforward
            .evaluate(&self.path, proj.s, meas.vx, self.params.mu_est);
        let ctx = LateralContext {
            meas,
            e_y: proj.e_y,
            e_psi,
            path: &self.path,
            s: proj.s,
            kappa: proj.kappa,
            feedforward: &ff,
            dt,
            profile: &self.profile,
        };
        let lat = self.lateral.command(&ctx);
        let delta_fb = lat.delta_fb;
        let steer = self.limits.command(lat.delta_ffw, delta_fb, meas.vx);
        self.lateral.applied(&ctx, steer.delta_cmd);

        let inp = LongitudinalInput {
            vx_ref,
            ax_ref,
            vx: meas.vx,
            vy: meas.vy,
            r: meas.r,
        };
        let lo = self.longitudinal.step(&mut st.rbf, &inp, dt);
        Ok(Command {
            delta_cmd: steer.delta_cmd,
            fx_cmd: lo.fx,
            e_y: proj.e_y,
            e_psi,
            s: proj.s,
            kappa: proj.kappa,
            kappa_preview: lat.kappa_preview,
            vx_ref,
            ax_ref,
            e_x: lo.e_x,
            delta_ffw: lat.delta_ffw,
            delta_fb,
            delta_limit: steer.delta_limit,
            m_hat: lo.m_hat,
            w5_hat: lo.w5_hat,
            sliding: lo.sliding,
            int_ex: st.rbf.surface.int_ex,
            path_end_reached,
            aware: self.lateral.aware_diagnostics(),
        })
    }

    /// Number of values [`PathController::save`] writes: [`STATE_LEN`] plus the lateral law's
    /// state (none for controllers 1–4).
    pub fn state_len(&self) -> usize {
        STATE_LEN + self.lateral.state_len()
    }

    /// Append the internal state ([`PathController::state_len`] values: version, started, s,
    /// s_entry, v_entry, ∫e_x, saturation side, W\[5\], V\[5\], then the lateral law's state) to
    /// `out`.
    pub fn save(&self, out: &mut Vec<f64>) {
        let st = &self.state;
        out.push(STATE_VERSION);
        out.push(if st.started { 1.0 } else { 0.0 });
        out.push(st.s);
        out.push(st.s_entry);
        out.push(st.v_entry);
        out.push(st.rbf.surface.int_ex);
        out.push(st.rbf.surface.sat_sign);
        out.extend_from_slice(&st.rbf.w);
        out.extend_from_slice(&st.rbf.v);
        self.lateral.save_state(out);
    }

    /// Restore a state written by [`PathController::save`] (same parameters and path). On error
    /// the state is unchanged.
    pub fn restore(&mut self, data: &[f64]) -> Result<(), ControlError> {
        let expected = self.state_len();
        if data.len() != expected {
            return Err(ControlError::StateLength {
                expected,
                found: data.len(),
            });
        }
        let bad = |index: usize| ControlError::StateValue {
            index,
            value: data[index],
        };
        if let Some(i) = data.iter().position(|v| !v.is_finite()) {
            return Err(bad(i));
        }
        if data[0] != STATE_VERSION {
            return Err(bad(0));
        }
        if data[1] != 0.0 && data[1] != 1.0 {
            return Err(bad(1));
        }
        let len = self.path.length();
        for i in [2, 3] {
            if !(0.0..=len).contains(&data[i]) {
                return Err(bad(i));
            }
        }
        if data[4] < 0.0 {
            return Err(bad(4));
        }
        if ![-1.0, 0.0, 1.0].contains(&data[6]) {
            return Err(bad(6));
        }
        let rp = self.params.rbf_smc();
        let v0 = 7 + NODES;
        if let Some(k) = data[v0..v0 + NODES]
            .iter()
            .position(|v| !(rp.tau_min..=rp.tau_max).contains(v))
        {
            return Err(bad(v0 + k));
        }
        // The lateral law's part last: on error it changes nothing.
        self.lateral
            .restore_state(&data[STATE_LEN..])
            .map_err(|i| bad(STATE_LEN + i))?;
        let mut w = [0.0; NODES];
        let mut v = [0.0; NODES];
        w.copy_from_slice(&data[7..7 + NODES]);
        v.copy_from_slice(&data[v0..v0 + NODES]);
        self.state = State {
            started: data[1] == 1.0,
            s: data[2],
            s_entry: data[3],
            v_entry: data[4],
            rbf: RbfSmcState {
                surface: Surface {
                    int_ex: data[5],
                    sat_sign: data[6],
                },
                w,
                v,
            },
        };
        if self.state.started {
            self.profile
                .set_entry(self.state.s_entry, self.state.v_entry);
        } else {
            self.profile.set_entry(0.0, self.params.v_cruise);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
