//! The actuator-aware lateral law of controllers 1 and 2 with `lateral_design = 2` (issue 11),
//! designed by [`crate::aware`]:
//!
//! ```text
//! u_ff  = δ_ref(s + v T) + τ δ̇_ref(s + v T),  T = d + h/2        (inverse-model feedforward)
//! x̃     = [∫e_y, e_y, Δψ − Δψ_ref, v_y − v_y,ref, r − r_ref, p̂, δ̂]
//! δ_fb  = K(v) x̃                                                  (certified vertex gains)
//! δ_cmd = sat(u_ff + δ_fb)                                         (eq. 37–39)
//! ```
//!
//! - The reference (Δψ_ref, v_y,ref = −v Δψ_ref, r_ref = Δψ̇_ref + v ρ) and δ_ref come from the
//!   single-track zero dynamics run along the path ([`super::inverse_feedforward`]): at the
//!   vehicle's own s for the reference states (steady-state-compensated errors, errata 15; a
//!   steady turn leaves no offset), at the preview point s + v T for the feedforward. With
//!   `ff_inverse = false` both are the steady state of the current curvature instead, and
//!   u_ff = (L + K_us v²) ρ(s + v (T + τ)) (issue 11 item 1's formula).
//! - p̂, δ̂: the controller's copy of the told actuator ([`crate::model::actuator`]) driven by
//!   the feedback part of the command actually applied (δ_cmd − u_ff); a second copy driven by
//!   the whole applied command gives the modelled road-wheel angle the stiffness estimator
//!   needs.
//! - The model ratios θ = [C_f/m, C_r/m, C_f/I_z, C_r/I_z] of the feedforward are the online
//!   estimate ([`super::stiffness_estimator`]) or, with `adapt_stiffness = false`, the nominal
//!   ones. The feedback gains never depend on them: the certificate holds whatever the estimate
//!   does. The estimate is projected onto [`adapt_min`, `adapt_max`] × the nominal ratios, which
//!   reaches below the certified box: near the friction limit the plant's *effective* axle
//!   stiffness falls far below any linear model's box (on the ramp at μ 0.35 the front ratio
//!   ran into the certified box's lower end, and the lateral error fell from 0.100 m to 0.041 m
//!   once the estimate could go lower; measured with the `study` example). An estimate outside
//!   the certified box is reported ([`AwareDiagnostics::outside_box`]).
//! - The integral of e_y is frozen while the command saturates (conditional integration) and
//!   while |e_y| exceeds a band (integral separation; the design step sets it to twice the
//!   design's lateral tolerance `aware_tol_ey`). The integrator is there for the small offsets
//!   the model mismatch leaves; a large error is a transient the state feedback handles, and
//!   integrating it (at the friction limit, where the tyres cannot follow anyway) only winds
//!   the integral up and leaves a slow tail afterwards: with the band 4 of 150 Monte Carlo
//!   draws (all at μ ≈ 0.5, tyres saturated) went from unsettled to settled, the DLC and the
//!   ramp unchanged (docs/controller.md §7).
//! - |u_ff| is limited by the steady-state yaw-rate limit of eq. (9) (errata 3), as δ_ffw is.

use crate::aware::design_model::NX;
use crate::aware::synthesis::AwareGains;
use crate::model::actuator::{ActuatorModel, SteeringActuator};
use crate::path::Path;

use super::LateralContext;
use super::inverse_feedforward::{CurvatureProfile, ReferenceModel, ZeroDynamics};
use super::lqr_aware::GainTable;
use super::stiffness_estimator::{ESTIMATOR_STATE_LEN, Stiffness, StiffnessEstimator};

/// Speed below which the law evaluates its models at this floor \[m/s\] (the reference and the
/// gains are clamped there; the certificate covers only [vx_min, vx_max]).
pub const V_FLOOR: f64 = 1.0;

impl CurvatureProfile for Path {
    fn curvature(&self, s: f64) -> (f64, f64) {
        (self.kappa_at(s), self.kappa_slope_at(s))
    }
}

/// Which feedforward the law uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FeedforwardMode {
    /// The inverse of the single-track model along the path (transient + steady state).
    Inverse,
    /// The steady state of the previewed curvature only (issue 11 item 1).
    SteadyState,
}

/// Diagnostics of one sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AwareDiagnostics {
    /// ∫e_y \[m·s\].
    pub int_ey: f64,
    /// The model ratios in use [C_f/m, C_r/m, C_f/I_z, C_r/I_z].
    pub theta: Stiffness,
    /// Their understeer gradient K_us \[rad·s²/m\].
    pub k_us: f64,
    /// The estimate lies outside the box the feedback is certified for (the plant looks
    /// outside it).
    pub outside_box: bool,
    /// Curvature at the preview point \[1/m\].
    pub kappa_preview: f64,
    /// The sample time differs from the one the design was certified for.
    pub dt_mismatch: bool,
}

/// Where the law's gains come from.
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(clippy::large_enum_variant)] // built once per design, never copied in the loop
pub enum LawGains {
    /// The certified vertex gains of the actuator-aware synthesis over the speed triangle.
    Certified(AwareGains),
    /// LQR gains at fixed speeds (controller 3 with `lqr_actuator`, [`super::lqr_aware`]).
    Lqr(GainTable),
}

impl LawGains {
    /// K(v).
    pub fn gain(&self, vx: f64) -> [f64; NX] {
        match self {
            LawGains::Certified(g) => g.gain(vx),
            LawGains::Lqr(t) => t.gain(vx),
        }
    }
}

/// Number of state values besides the estimator's.
const OWN_STATE: usize = 14;

/// The law with its state.
#[derive(Debug, Clone, PartialEq)]
pub struct AwareLaw {
    gains: LawGains,
    lf: f64,
    lr: f64,
    told: SteeringActuator,
    mode: FeedforwardMode,
    theta_nominal: Stiffness,
    certified: (Stiffness, Stiffness),
    estimator: Option<StiffnessEstimator>,
    estimator_initial: Option<StiffnessEstimator>,
    /// Copy driven by the feedback part of the applied command.
    copy: ActuatorModel,
    /// Copy driven by the whole applied command.
    total: ActuatorModel,
    /// Sample time the design is certified for \[s\].
    h: f64,
    /// Sample time the copies are discretised for \[s\].
    copy_h: f64,
    ref_now: ReferenceModel,
    ref_pre: ReferenceModel,
    integral: f64,
    /// |e_y| above which the integral is frozen (integral separation) \[m\].
    int_band: f64,
    saturated: bool,
    started: bool,
    s_last: f64,
    u_ff: f64,
    u_fb: f64,
    diag: AwareDiagnostics,
}

impl AwareLaw {
    /// The law for the designed `gains`, axle distances, the told actuator, the design sample
    /// time `h`, the feedforward mode, the nominal ratios, the certified box of the ratios
    /// (lower, upper corner) and the estimator (`None`: no adaptation).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        gains: LawGains,
        lf: f64,
        lr: f64,
        told: SteeringActuator,
        h: f64,
        mode: FeedforwardMode,
        theta_nominal: Stiffness,
        certified: (Stiffness, Stiffness),
        estimator: Option<StiffnessEstimator>,
    ) -> Self {
        let copy = ActuatorModel::new(&told, h);
        AwareLaw {
            gains,
            lf,
            lr,
            told,
            mode,
            theta_nominal,
            certified,
            estimator_initial: estimator.clone(),
            estimator,
            copy,
            total: copy,
            h,
            copy_h: h,
            ref_now: ReferenceModel { z: [0.0; 2] },
            ref_pre: ReferenceModel { z: [0.0; 2] },
            integral: 0.0,
            int_band: f64::INFINITY,
            saturated: false,
            started: false,
            s_last: 0.0,
            u_ff: 0.0,
            u_fb: 0.0,
            diag: AwareDiagnostics::default(),
        }
    }

    /// Freeze the integral while |e_y| exceeds `band` \[m\] (integral separation; infinite by
    /// default).
    pub fn with_integral_band(mut self, band: f64) -> Self {
        self.int_band = band;
        self
    }

    /// The designed gains.
    pub fn gains(&self) -> &LawGains {
        &self.gains
    }

    /// Diagnostics of the last sample.
    pub fn diagnostics(&self) -> AwareDiagnostics {
        self.diag
    }

    /// The preview time T = d + h/2 \[s\].
    pub fn preview_time(&self) -> f64 {
        self.told.pade_time(self.h)
    }

    fn theta(&self) -> Stiffness {
        self.estimator
            .as_ref()
            .map_or(self.theta_nominal, StiffnessEstimator::theta)
    }

    /// (u_ff, δ_fb) for this sample; advances the law's models.
    pub fn command(&mut self, ctx: &LateralContext<'_>) -> (f64, f64) {
        let meas = ctx.meas;
        let v = meas.vx.max(V_FLOOR);
        let dt_mismatch = (ctx.dt - self.h).abs() > 1e-9 * self.h;
        if dt_mismatch && (ctx.dt - self.copy_h).abs() > 1e-12 * ctx.dt {
            // Keep the copies exact for the step actually taken (the certificate is for h).
            let (zc, zt) = (self.copy.z, self.total.z);
            self.copy = ActuatorModel::new(&self.told, ctx.dt);
            self.total = self.copy;
            self.copy.z = zc;
            self.total.z = zt;
            self.copy_h = ctx.dt;
        }
        let t_pre = self.preview_time();
        let path = ctx.path;
        let s = ctx.s;
        if let Some(e) = self.estimator.as_mut() {
            e.update(meas.vx, meas.vy, meas.r, self.total.z[1]);
        }
        let theta = self.theta();
        let zd = ZeroDynamics::new(theta, self.lf, self.lr, v);
        let (rho, _) = path.curvature(s);
        let s_pre = s + v * t_pre;
        let (rho_p, drho_p) = path.curvature(s_pre);
        let inverse = self.mode == FeedforwardMode::Inverse && zd.is_stable();
        if !self.started {
            self.ref_now = ReferenceModel::steady(&zd, rho);
            self.ref_pre = ReferenceModel::steady(&zd, rho_p);
            self.s_last = s;
            self.started = true;
        } else if inverse {
            let dt_eff = (s - self.s_last).max(0.0) / v;
            if dt_eff > 0.0 {
                self.ref_now.advance(&zd, path, self.s_last, dt_eff);
                self.ref_pre
                    .advance(&zd, path, self.s_last + v * t_pre, dt_eff);
            }
        }
        self.s_last = s;
        let (z_now, u_ff_raw) = if inverse {
            let (d_p, dd_p) = zd.steering(self.ref_pre.z, rho_p, drho_p);
            (self.ref_now.z, d_p + self.told.tau * dd_p)
        } else {
            // Steady state: the reference of ρ(s), the feedforward of ρ(s + v(T + τ)).
            let (rho_ss, _) = path.curvature(s + v * (t_pre + self.told.tau));
            let z = zd.steady(rho);
            let (d_ss, _) = zd.steering(zd.steady(rho_ss), rho_ss, 0.0);
            self.ref_now.z = z;
            (z, d_ss)
        };
        let lim = ctx.feedforward.delta_limit;
        let u_ff = u_ff_raw.clamp(-lim, lim);
        let dpsi_ref = z_now[0];
        let vy_ref = -v * dpsi_ref;
        let r_ref = z_now[1] + v * rho;
        if !self.saturated && ctx.e_y.abs() <= self.int_band {
            self.integral += ctx.dt * ctx.e_y;
        }
        let x = [
            self.integral,
            ctx.e_y,
            ctx.e_psi - dpsi_ref,
            meas.vy - vy_ref,
            meas.r - r_ref,
            self.copy.z[0],
            self.copy.z[1],
        ];
        let k = self.gains.gain(v);
        let u_fb: f64 = k.iter().zip(x).map(|(a, b)| a * b).sum();
        self.u_ff = u_ff;
        self.u_fb = u_fb;
        let (lo, hi) = self.certified;
        let outside_box = (0..4).any(|i| theta[i] < lo[i] || theta[i] > hi[i]);
        let l = self.lf + self.lr;
        self.diag = AwareDiagnostics {
            int_ey: self.integral,
            theta,
            k_us: (self.lr / theta[0] - self.lf / theta[1]) / l,
            outside_box,
            kappa_preview: rho_p,
            dt_mismatch,
        };
        (u_ff, u_fb)
    }

    /// Told the command actually applied after the limits.
    pub fn applied(&mut self, delta_cmd: f64) {
        self.saturated = (delta_cmd - (self.u_ff + self.u_fb)).abs() > 1e-12;
        self.copy.step(delta_cmd - self.u_ff);
        self.total.step(delta_cmd);
    }

    /// Number of values [`AwareLaw::save_state`] writes.
    pub fn state_len(&self) -> usize {
        OWN_STATE
            + if self.estimator.is_some() {
                ESTIMATOR_STATE_LEN
            } else {
                0
            }
    }

    /// Append the state to `out`.
    pub fn save_state(&self, out: &mut Vec<f64>) {
        out.push(self.integral);
        out.push(f64::from(u8::from(self.saturated)));
        out.push(f64::from(u8::from(self.started)));
        out.push(self.s_last);
        out.push(self.u_ff);
        out.push(self.u_fb);
        out.extend_from_slice(self.copy.z.as_slice());
        out.extend_from_slice(self.total.z.as_slice());
        out.extend_from_slice(&self.ref_now.z);
        out.extend_from_slice(&self.ref_pre.z);
        if let Some(e) = &self.estimator {
            e.save(out);
        }
    }

    /// Restore a state written by [`AwareLaw::save_state`] (finite values); `Err(i)` names the
    /// first invalid value and leaves the state unchanged.
    pub fn restore_state(&mut self, d: &[f64]) -> Result<(), usize> {
        if d.len() != self.state_len() {
            return Err(0);
        }
        for i in [1, 2] {
            if d[i] != 0.0 && d[i] != 1.0 {
                return Err(i);
            }
        }
        let mut est = self.estimator.clone();
        if let Some(e) = est.as_mut() {
            e.restore(&d[OWN_STATE..]).map_err(|i| OWN_STATE + i)?;
        }
        self.integral = d[0];
        self.saturated = d[1] == 1.0;
        self.started = d[2] == 1.0;
        self.s_last = d[3];
        self.u_ff = d[4];
        self.u_fb = d[5];
        self.copy.z = nalgebra::Vector2::new(d[6], d[7]);
        self.total.z = nalgebra::Vector2::new(d[8], d[9]);
        self.ref_now.z = [d[10], d[11]];
        self.ref_pre.z = [d[12], d[13]];
        self.estimator = est;
        Ok(())
    }

    /// Back to the state after the design.
    pub fn reset(&mut self) {
        *self = AwareLaw {
            estimator: self.estimator_initial.clone(),
            copy: ActuatorModel::new(&self.told, self.h),
            total: ActuatorModel::new(&self.told, self.h),
            copy_h: self.h,
            ref_now: ReferenceModel { z: [0.0; 2] },
            ref_pre: ReferenceModel { z: [0.0; 2] },
            integral: 0.0,
            saturated: false,
            started: false,
            s_last: 0.0,
            u_ff: 0.0,
            u_fb: 0.0,
            diag: AwareDiagnostics::default(),
            ..self.clone()
        };
    }
}
