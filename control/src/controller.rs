//! The assembled path-following controller (paper Fig. 3): projection → errors, safe speed
//! profile → (vx_ref, ax_ref), feedforward δ_ffw (eq. 5–9) + feedback δ_fb (eq. 36, or the LQR /
//! Stanley baselines) → steering limits (eq. 37–39) → δ_cmd, and the longitudinal law (RBF-SMC
//! eq. 40–50 for controllers 1, 3, 4; eq. 58 for controller 2) → F_x.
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

use crate::feedforward::Feedforward;
use crate::gains::ScheduledGains;
use crate::limits::SteeringLimits;
use crate::lqr::{ErrorModel, LqrError, LqrSchedule};
use crate::params::{ControllerKind, ControllerParams, ParamError};
use crate::path::{Path, wrap_angle};
use crate::rbf_smc::{NODES, RbfSmcParams, RbfSmcState};
use crate::smc::{ExpReachingSmc, LongitudinalInput, Surface};
use crate::speed_profile::SpeedProfile;
use crate::stanley::Stanley;

/// Version tag stored as the first value of [`PathController::save`].
pub const STATE_VERSION: f64 = 1.0;
/// Number of values written by [`PathController::save`].
pub const STATE_LEN: usize = 7 + 2 * NODES;

/// Search window of the warm-started projection behind the previous s \[m\].
pub const PROJECTION_BACK: f64 = 1.0;
/// Fixed part of the search window ahead of the previous s \[m\] (plus 2·|vx|·dt).
pub const PROJECTION_AHEAD: f64 = 5.0;

/// Measured vehicle state (the plant's outputs `X`, `Y`, `psi`, `vx`, `vy`, `r`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Measurement {
    /// Global x of the CG \[m\].
    pub x: f64,
    /// Global y of the CG \[m\].
    pub y: f64,
    /// Yaw angle ψ \[rad\].
    pub psi: f64,
    /// Longitudinal speed v_x (body frame) \[m/s\].
    pub vx: f64,
    /// Lateral speed v_y (body frame, + left) \[m/s\].
    pub vy: f64,
    /// Yaw rate r \[rad/s\].
    pub r: f64,
}

/// Controller outputs of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Command {
    /// Front wheel steering command δ_f after the limits (eq. 39) \[rad\].
    pub delta_cmd: f64,
    /// Longitudinal force command F_x (eq. 45 / 58) \[N\].
    pub fx_cmd: f64,
    /// Lateral error e_y (+ left of the path) \[m\].
    pub e_y: f64,
    /// Heading error Δψ = ψ − ψ_d in (−π, π] \[rad\].
    pub e_psi: f64,
    /// Arc length of the closest path point \[m\].
    pub s: f64,
    /// Path curvature ρ at s \[1/m\].
    pub kappa: f64,
    /// Mean preview curvature used by the feedforward \[1/m\].
    pub kappa_preview: f64,
    /// Reference speed v_xd from the safe speed profile \[m/s\].
    pub vx_ref: f64,
    /// Reference acceleration v̇_xd \[m/s²\].
    pub ax_ref: f64,
    /// Speed error e_x = v_xd − v_x \[m/s\].
    pub e_x: f64,
    /// Feedforward angle δ_ffw (eq. 9) \[rad\].
    pub delta_ffw: f64,
    /// Feedback angle δ_fb \[rad\].
    pub delta_fb: f64,
    /// Magnitude bound applied to δ_ffw + δ_fb (eq. 39) \[rad\].
    pub delta_limit: f64,
    /// Mass estimate 1/τ̂ \[kg\] (controller 2: m_nom).
    pub m_hat: f64,
    /// Disturbance estimate ŵ5 \[m/s²\] (controller 2: 0).
    pub w5_hat: f64,
    /// Sliding variable S (eq. 44) \[m/s\].
    pub sliding: f64,
    /// ∫e_x \[m\].
    pub int_ex: f64,
    /// The vehicle has reached (or passed) the end of the path.
    pub path_end_reached: bool,
}

/// Errors of construction, stepping and state restore.
#[derive(Debug, Clone, PartialEq)]
pub enum ControlError {
    /// An invalid parameter.
    Param(ParamError),
    /// Controllers 1 and 2 need LMI gains and none were given.
    MissingGains {
        /// The `controller` parameter.
        controller: i32,
    },
    /// The gains are not finite or not scheduled over the parameters' speed range.
    BadGains {
        /// What is wrong.
        what: String,
    },
    /// The LQR design failed.
    Lqr(LqrError),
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
            ControlError::Param(e) => write!(f, "{e}"),
            ControlError::MissingGains { controller } => {
                write!(
                    f,
                    "controller {controller} needs LMI-synthesised gains, none were given"
                )
            }
            ControlError::BadGains { what } => write!(f, "feedback gains: {what}"),
            ControlError::Lqr(e) => write!(f, "{e}"),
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

impl From<ParamError> for ControlError {
    fn from(e: ParamError) -> Self {
        ControlError::Param(e)
    }
}

// The LQR table is stored inline (no indirection in the step); one per controller.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum Lateral {
    Lmi(ScheduledGains),
    Lqr(LqrSchedule),
    Stanley(Stanley),
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Longitudinal {
    Rbf(RbfSmcParams),
    Exp(ExpReachingSmc),
}

/// Internal state (all of it is in [`PathController::save`]).
#[derive(Debug, Clone, Copy, PartialEq)]
struct State {
    started: bool,
    s: f64,
    s_entry: f64,
    v_entry: f64,
    rbf: RbfSmcState,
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
    lateral: Lateral,
    longitudinal: Longitudinal,
    initial: State,
    state: State,
}

fn check_gains(g: &ScheduledGains, p: &ControllerParams) -> Result<(), ControlError> {
    if g.k.iter().flatten().any(|v| !v.is_finite()) {
        return Err(ControlError::BadGains {
            what: format!("non-finite vertex gain in {:?}", g.k),
        });
    }
    let tol = 1e-9 * p.vx_max;
    if (g.vx_min - p.vx_min).abs() > tol || (g.vx_max - p.vx_max).abs() > tol {
        return Err(ControlError::BadGains {
            what: format!(
                "scheduled over [{}, {}] m/s but the parameters give vx_min = {}, vx_max = {}",
                g.vx_min, g.vx_max, p.vx_min, p.vx_max
            ),
        });
    }
    Ok(())
}

impl PathController {
    /// Build the controller. `gains` are the LMI vertex gains for this controller (controller 1:
    /// designed with Cf, Cr, m, Iz uncertainty; controller 2: with m, Iz fixed at m_nom, Iz_nom);
    /// they are required for controllers 1 and 2 and ignored by 3 (LQR, designed here) and 4.
    pub fn new(
        params: ControllerParams,
        path: Path,
        gains: Option<ScheduledGains>,
    ) -> Result<Self, ControlError> {
        params.validate()?;
        let kind = params.kind().expect("validated");
        let lateral = match kind {
            ControllerKind::Integrated | ControllerKind::Comparison => {
                let g = gains.ok_or(ControlError::MissingGains {
                    controller: params.controller,
                })?;
                check_gains(&g, &params)?;
                Lateral::Lmi(g)
            }
            ControllerKind::Lqr => {
                let model = ErrorModel {
                    m: params.m_nom,
                    iz: params.iz_nom,
                    lf: params.lf,
                    lr: params.lr,
                    cf: params.cf0,
                    cr: params.cr0,
                };
                let q = [
                    params.lqr_q_ey,
                    params.lqr_q_epsi,
                    params.lqr_q_vy,
                    params.lqr_q_r,
                ];
                Lateral::Lqr(
                    LqrSchedule::design(&model, q, params.lqr_r, params.vx_min, params.vx_max)
                        .map_err(ControlError::Lqr)?,
                )
            }
            ControllerKind::Stanley => Lateral::Stanley(Stanley {
                k: params.k_stanley,
                k_soft: params.k_soft,
                k_yaw: params.k_yaw,
                lf: params.lf,
            }),
        };
        let longitudinal = match kind {
            ControllerKind::Comparison => Longitudinal::Exp(params.exp_reaching_smc()),
            _ => Longitudinal::Rbf(params.rbf_smc()),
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
            profile: SpeedProfile::new(&path, params.speed_profile()),
            params,
            kind,
            path,
            lateral,
            longitudinal,
            initial,
            state: initial,
        })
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

    /// The safe speed profile (after the first step: with the vehicle's entry speed).
    pub fn speed_profile(&self) -> &SpeedProfile {
        &self.profile
    }

    /// Back to the state after construction.
    pub fn reset(&mut self) {
        self.state = self.initial;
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
        let (vx_ref, ax_ref) = self.profile.reference(proj.s);

        let ff = self
            .feedforward
            .evaluate(&self.path, proj.s, meas.vx, self.params.mu_est);
        let x = [proj.e_y, e_psi, meas.vy, meas.r];
        let delta_fb = match &self.lateral {
            Lateral::Lmi(g) => g.feedback(meas.vx, &x),
            Lateral::Lqr(l) => l.feedback(meas.vx, &x),
            Lateral::Stanley(s) => s.feedback(proj.e_y, e_psi, meas.vx, meas.r, proj.kappa),
        };
        let factor = self.feedforward.steer_factor(meas.vx);
        let delta_limit = self.limits.bound(meas.vx, factor);
        let delta_cmd = (ff.delta_ffw + delta_fb).clamp(-delta_limit, delta_limit);

        let inp = LongitudinalInput {
            vx_ref,
            ax_ref,
            vx: meas.vx,
            vy: meas.vy,
            r: meas.r,
        };
        let lo = match &self.longitudinal {
            Longitudinal::Rbf(p) => p.step(&mut st.rbf, &inp, dt),
            Longitudinal::Exp(p) => p.step(&mut st.rbf.surface, &inp, dt),
        };
        Ok(Command {
            delta_cmd,
            fx_cmd: lo.fx,
            e_y: proj.e_y,
            e_psi,
            s: proj.s,
            kappa: proj.kappa,
            kappa_preview: ff.kappa_preview,
            vx_ref,
            ax_ref,
            e_x: lo.e_x,
            delta_ffw: ff.delta_ffw,
            delta_fb,
            delta_limit,
            m_hat: lo.m_hat,
            w5_hat: lo.w5_hat,
            sliding: lo.sliding,
            int_ex: st.rbf.surface.int_ex,
            path_end_reached: proj.beyond_end || proj.s >= self.path.length() - 1e-6,
        })
    }

    /// Append the internal state ([`STATE_LEN`] values: version, started, s, s_entry, v_entry,
    /// ∫e_x, saturation side, W\[5\], V\[5\]) to `out`.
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
    }

    /// Restore a state written by [`PathController::save`] (same parameters and path). On error
    /// the state is unchanged.
    pub fn restore(&mut self, data: &[f64]) -> Result<(), ControlError> {
        if data.len() != STATE_LEN {
            return Err(ControlError::StateLength {
                expected: STATE_LEN,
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
