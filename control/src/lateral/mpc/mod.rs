//! Baseline `controller = 5`: linear time-varying model predictive control of the steering, in
//! the manner of Autoware's lateral MPC (issue 10 item 4).
//!
//! Each sample:
//! 1. **Dead time** ([`delay`]): the state x = \[e_y, Δψ, v_y, r, δ̂\] (δ̂ the estimated road-wheel
//!    angle) is predicted over the dead time d with the commands already applied (exact ZOH per
//!    held segment at the measured speed, the curvature of the path travelled meanwhile): x_0.
//! 2. **Horizon** ([`horizon`]): N steps of dt_p from s_0 = s + vx·d; the speed of step k is the
//!    safe speed profile's change since s added to the measured speed (LTV: the speed the
//!    longitudinal loop is asked to follow), s_{k+1} = s_k + v_k dt_p, ρ_k the mean curvature over
//!    \[s_k, s_{k+1}\] (curvature preview). Step k uses the exact ZOH discretisation of the
//!    augmented error model at v_k ([`model`], from a table over speed built at design time),
//!    the references of a steady turn on ρ_k: u_ref = δ_ref = (L + K_us v²)ρ,
//!    x_ref = \[0, −β_ss, v_y,ss, r_ss, δ_ref\], and the terminal cost P_f is the DARE solution at
//!    v_N ([`dare`]). All from the nominal design model (m_nom, Iz_nom, Cf0, Cr0, lf, lr,
//!    steer_tau).
//! 3. **QP** ([`qp`]): cost and constraints of [`horizon`], condensed with move blocking
//!    ([`blocking`], the default: 11 decision variables for N = 40, the fastest here, see
//!    docs/controller.md §2.10), fully condensed ([`condensed`]) or sparse ([`sparse`]), solved
//!    on a solver built once: clarabel (the default) or, for the two dense forms, the native
//!    allocation-free solver of [`dense_qp`] (`mpc_qp_solver` = 2). u_0 is applied (projected once more onto the magnitude and first-move rate
//!    bounds, which the interior-point solution satisfies anyway).
//! 4. **Fallback**: if the QP fails ([`QpFailure`]: any status but Solved/AlmostSolved, an
//!    exhausted iteration or time budget, non-finite data or solution), the command is the
//!    previous optimal sequence shifted by the time since it was computed (its element
//!    ⌊age/dt_p⌋), and once that runs out the reference steering u_ref,0, projected onto the same
//!    bounds. The law counts fallbacks and raises a warning at most once per [`WARN_EVERY`]
//!    samples ([`MpcLaw::warning`]), which the FMU logs.
//!
//! The feedback angle handed to the controller is δ_fb = u_0 − δ_ffw, so that the controller's
//! δ_ffw + δ_fb (eq. 37, limited by eq. 39 with the same bound) is the MPC's u_0.
//!
//! After the limits the law is told the command actually applied ([`MpcLaw::applied`]): it goes
//! into the command history and drives δ̂. Its internal state (history, δ̂, the previous command
//! and plan, counters) is saved and restored with the controller's ([`MpcLaw::save_state`]).

pub mod blocking;
pub mod condensed;
pub mod dare;
pub mod delay;
pub mod dense_qp;
pub mod horizon;
pub mod model;
pub mod qp;
mod report;
pub mod sparse;
mod state;

use std::fmt;

use delay::{CommandHistory, lag_step};
use horizon::{Horizon, Weights};
use model::{AugmentedModel, Discrete, SpeedTable, TableEntry, V2, V5};
use qp::Qp;
pub use qp::{Budget, QpFailure, QpForm, QpSolver};
pub use report::{Fallback, MpcStats, MpcWarning};

use super::LateralContext;
use super::limits::SteeringLimits;
use crate::longitudinal::speed_profile::SpeedProfile;
use crate::params::ControllerParams;

/// A fallback warning is raised at most once per this many samples.
pub const WARN_EVERY: u64 = 100;

/// The table's upper speed: max(`vx_max`, this factor × `v_cruise`).
pub const TABLE_TOP_FACTOR: f64 = 1.2;

/// Everything the MPC is designed from (read off [`ControllerParams`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MpcConfig {
    /// The augmented error model at the nominal point (with `steer_tau`).
    pub model: AugmentedModel,
    /// Dead time d \[s\] (`steer_delay`).
    pub delay: f64,
    /// Steering-rate limit \[rad/s\] (`steer_rate_max`).
    pub rate_max: f64,
    /// Horizon N \[steps\] (`mpc_horizon`).
    pub horizon: usize,
    /// Prediction step dt_p \[s\] (`mpc_dt`).
    pub dt: f64,
    /// Cost weights (`mpc_q_ey`, `mpc_q_epsi`, `mpc_r`, `mpc_r_rate`/dt_p²).
    pub weights: Weights,
    /// The controller's steering limits (eq. 37–39).
    pub limits: SteeringLimits,
    /// QP budget (`mpc_max_iter`, `mpc_time_limit`).
    pub budget: Budget,
    /// Speed range of the model table \[m/s\]: \[`vx_min`, max(`vx_max`, 1.2 `v_cruise`)\].
    pub speed_range: (f64, f64),
    /// How the QP is posed.
    pub form: QpForm,
    /// Which solver solves it (`mpc_qp_solver`).
    pub solver: QpSolver,
    /// Time constant T_w of the disturbance estimate \[s\]: [`DISTURBANCE_TIME_FACTOR`] ×
    /// (`steer_delay` + `steer_tau`); 0 switches the estimate off.
    pub t_dist: f64,
}

/// T_w = this factor × (d + τ): the disturbance estimate is a first-order filter of the
/// prediction error whose time constant is half the told actuator chain's mean delay d + τ.
/// Chosen once with the heading weight on the DLC, the ramp and the 150-draw Monte Carlo
/// (docs/controller.md §2.10, where the measurements are listed).
pub const DISTURBANCE_TIME_FACTOR: f64 = 0.5;

impl MpcConfig {
    /// The configuration of `params` (validated by the caller) with the QP posed in `form`.
    pub fn from_params(params: &ControllerParams, form: QpForm) -> Self {
        let p = params;
        let (geometry, nominal) = crate::design::lqr_nominal(p);
        MpcConfig {
            model: AugmentedModel {
                geometry,
                nominal,
                tau: p.steer_tau,
            },
            delay: p.steer_delay,
            rate_max: p.steer_rate_max,
            horizon: p.mpc_horizon as usize,
            dt: p.mpc_dt,
            weights: Weights {
                q_ey: p.mpc_q_ey,
                q_epsi: p.mpc_q_epsi,
                r: p.mpc_r,
                r_delta: p.mpc_r_rate / (p.mpc_dt * p.mpc_dt),
            },
            limits: p.steering_limits(),
            budget: Budget {
                max_iter: p.mpc_max_iter as u32,
                time_limit: p.mpc_time_limit,
            },
            speed_range: (p.vx_min, p.vx_max.max(TABLE_TOP_FACTOR * p.v_cruise)),
            form,
            // Validated by the caller (`ControllerParams::validate`: 1 or 2).
            solver: QpSolver::try_from(p.mpc_qp_solver).unwrap_or_default(),
            t_dist: DISTURBANCE_TIME_FACTOR * (p.steer_delay + p.steer_tau),
        }
    }
}

/// Why the MPC could not be designed.
#[derive(Debug, Clone, PartialEq)]
pub enum MpcError {
    /// The terminal cost (DARE) failed at a speed of the table.
    TerminalCost {
        /// Speed of the failing terminal-cost design \[m/s\].
        vx: f64,
        /// What failed.
        what: String,
    },
    /// The solver cannot solve the QP in this form (the native solver is dense: not the sparse
    /// form).
    SolverForm {
        /// The solver asked for.
        solver: QpSolver,
        /// The form asked for.
        form: QpForm,
    },
}

impl fmt::Display for MpcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MpcError::TerminalCost { vx, what } => {
                write!(f, "MPC terminal cost at vx = {vx} m/s: {what}")
            }
            MpcError::SolverForm { solver, form } => write!(
                f,
                "MPC QP solver {solver:?} (mpc_qp_solver = {}) cannot solve the QP form {form:?}: the native solver solves the dense forms Blocked and Condensed only",
                i32::from(*solver)
            ),
        }
    }
}

impl std::error::Error for MpcError {}

/// The internal state saved with the controller.
#[derive(Debug, Clone, PartialEq)]
struct MpcState {
    history: CommandHistory,
    delta_hat: f64,
    u_prev: f64,
    plan: Vec<f64>,
    plan_valid: bool,
    plan_age: f64,
    solves: u64,
    fallbacks: u64,
    since_warning: u64,
    suppressed: u64,
    /// Disturbance estimate ŵ \[m/s², rad/s²\].
    w_hat: V2,
    /// [v_y, r] predicted for the next sample by the model with ŵ (valid after a first sample).
    pred: V2,
    pred_valid: bool,
    /// The last applied command was at its magnitude or rate bound (the estimate is then held).
    constrained: bool,
}

impl MpcState {
    fn new(cfg: &MpcConfig) -> Self {
        MpcState {
            history: CommandHistory::new(cfg.delay),
            delta_hat: 0.0,
            u_prev: 0.0,
            plan: vec![0.0; cfg.horizon],
            plan_valid: false,
            plan_age: 0.0,
            solves: 0,
            fallbacks: 0,
            since_warning: WARN_EVERY,
            suppressed: 0,
            w_hat: V2::zeros(),
            pred: V2::zeros(),
            pred_valid: false,
            constrained: false,
        }
    }
}

/// Last computed ZOH over a delay piece, keyed by (speed, duration).
type ZohCache = [(f64, f64, Discrete); 2];

/// The lag input that gives the rate-limited lag's response over a piece ([`lag_step`]) through
/// the linear lag of the model: u_eff = (δ⁺ − δ e^{−Δt/τ})/(1 − e^{−Δt/τ}), so that the
/// prediction carries the actuator's rate limit (equal to `u` while the limit is not reached).
fn rate_limited_input(delta: f64, u: f64, dt: f64, tau: f64, rate_max: f64) -> f64 {
    let a = (-dt / tau).exp();
    if 1.0 - a < 1e-12 {
        return u;
    }
    let next = lag_step(delta, u, dt, tau, rate_max);
    (next - delta * a) / (1.0 - a)
}

/// The designed MPC law with its solver and state.
#[derive(Debug, Clone)]
pub struct MpcLaw {
    cfg: MpcConfig,
    table: SpeedTable,
    qp: Qp,
    hz: Horizon,
    solution: Vec<f64>,
    pieces: Vec<(f64, f64)>,
    zoh_cache: ZohCache,
    state: MpcState,
    last: MpcStats,
    warning: Option<MpcWarning>,
}

impl PartialEq for MpcLaw {
    /// Same design and same state (the solver's storage is not compared).
    fn eq(&self, other: &Self) -> bool {
        self.cfg == other.cfg && self.state == other.state
    }
}

impl MpcLaw {
    /// Design for `params` (validated by the caller), QP posed in `form`: the table of
    /// discretisations and terminal costs over speed, the solver.
    pub fn design(params: &ControllerParams, form: QpForm) -> Result<Self, MpcError> {
        Self::new(MpcConfig::from_params(params, form))
    }

    /// Design for `cfg`.
    pub fn new(cfg: MpcConfig) -> Result<Self, MpcError> {
        let w = cfg.weights;
        let stage = w.stage();
        let table = SpeedTable::build(cfg.speed_range.0, cfg.speed_range.1, |v| {
            let step = cfg.model.zoh(v, cfg.dt);
            let terminal = dare::dare(&step.phi, &step.gamma, &stage, w.r)
                .map_err(|what| MpcError::TerminalCost { vx: v, what })?;
            Ok(TableEntry { step, terminal })
        })?;
        let n = cfg.horizon;
        // Representative data for the solver's equilibration: straight ahead at the table's
        // middle speed.
        let mut hz = Horizon::new(n);
        let (lo, hi) = table.range();
        let v = 0.5 * (lo + hi);
        let entry = table.at(v);
        hz.steps.iter_mut().for_each(|s| *s = entry.step);
        hz.speed.iter_mut().for_each(|s| *s = v);
        hz.terminal = entry.terminal;
        hz.bound = cfg.limits.bound(v);
        hz.rate_first = cfg.rate_max * cfg.dt;
        hz.rate = cfg.rate_max * cfg.dt;
        let qp = Qp::with_solver(cfg.form, cfg.solver, &hz, &w, cfg.budget)?;
        let capacity = delay::history_capacity(cfg.delay) + 1;
        let zero = Discrete::zero();
        Ok(MpcLaw {
            state: MpcState::new(&cfg),
            cfg,
            table,
            qp,
            hz,
            solution: vec![0.0; n],
            pieces: Vec::with_capacity(capacity),
            zoh_cache: [(f64::NAN, f64::NAN, zero); 2],
            last: MpcStats::default(),
            warning: None,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &MpcConfig {
        &self.cfg
    }

    /// The table of discretisations and terminal costs.
    pub fn table(&self) -> &SpeedTable {
        &self.table
    }

    /// The last sample's problem data.
    pub fn horizon(&self) -> &Horizon {
        &self.hz
    }

    /// The current optimal sequence u_0 … u_{N−1} (the last successful QP's).
    pub fn plan(&self) -> &[f64] {
        &self.state.plan
    }

    /// The disturbance estimate ŵ = \[w_vy \[m/s²\], w_r \[rad/s²\]\].
    pub fn disturbance(&self) -> V2 {
        self.state.w_hat
    }

    /// The estimated road-wheel angle δ̂ \[rad\].
    pub fn delta_hat(&self) -> f64 {
        self.state.delta_hat
    }

    /// Counters and the last sample's outcome.
    pub fn stats(&self) -> MpcStats {
        MpcStats {
            solves: self.state.solves,
            fallbacks: self.state.fallbacks,
            ..self.last
        }
    }

    /// The warning raised by the last sample, if any.
    pub fn warning(&self) -> Option<&MpcWarning> {
        self.warning.as_ref()
    }

    /// The QP form.
    pub fn form(&self) -> QpForm {
        self.qp.form()
    }

    /// The QP solver.
    pub fn solver(&self) -> QpSolver {
        self.qp.solver()
    }

    fn zoh_piece(&mut self, v: f64, dt: f64) -> Discrete {
        if let Some(c) = self.zoh_cache.iter().find(|c| c.0 == v && c.1 == dt) {
            return c.2;
        }
        let d = self.cfg.model.zoh(v, dt);
        self.zoh_cache[1] = self.zoh_cache[0];
        self.zoh_cache[0] = (v, dt, d);
        d
    }

    /// The measured state with δ̂ predicted over the held pieces in `self.pieces` (exact ZOH per
    /// piece at speed `v` \[m/s\], the actuator's rate limit, the curvature of the path
    /// travelled meanwhile, ŵ): the state at their end and its arc length.
    fn predict_over_pieces(&mut self, ctx: &LateralContext<'_>, v: f64) -> (V5, f64) {
        let vm = self.table.clamp(v);
        let (tau, rate, w_hat) = (self.cfg.model.tau, self.cfg.rate_max, self.state.w_hat);
        let mut x = V5::new(
            ctx.e_y,
            ctx.e_psi,
            ctx.meas.vy,
            ctx.meas.r,
            self.state.delta_hat,
        );
        let mut s = ctx.s;
        for i in 0..self.pieces.len() {
            let (dur, u) = self.pieces[i];
            let z = self.zoh_piece(vm, dur);
            let s1 = s + v * dur;
            let u = rate_limited_input(x[4], u, dur, tau, rate);
            x = z.phi * x + z.gamma * u + z.e * ctx.path.mean_kappa(s, s1) + z.g * w_hat;
            s = s1;
        }
        (x, s)
    }

    /// The MPC's command for this sample, returned as δ_fb = u_0 − δ_ffw \[rad\].
    pub fn feedback(&mut self, ctx: &LateralContext<'_>, profile: &SpeedProfile) -> f64 {
        self.warning = None;
        let (n, dt_p) = (self.cfg.horizon, self.cfg.dt);
        let v = ctx.meas.vx.max(0.0);
        let h = ctx.dt;
        let bound = self.cfg.limits.bound(ctx.meas.vx);
        let u_prev = self.state.u_prev.clamp(-bound, bound);

        // 0. Disturbance estimate from the error of last sample's prediction of [v_y, r]:
        //    ε ≈ G_h (w − ŵ), so ŵ += (h/T_w) G_h⁻¹ ε (a first-order filter of time constant T_w).
        let vm = self.table.clamp(v);
        //    Held after a command at its bounds (conditional integration: the error the
        //    constraint causes is not model mismatch to learn).
        if self.state.pred_valid && !self.state.constrained && self.cfg.t_dist > 0.0 && h > 0.0 {
            let eps = V2::new(ctx.meas.vy, ctx.meas.r) - self.state.pred;
            let g = self
                .zoh_piece(vm, h)
                .g
                .fixed_view::<2, 2>(2, 0)
                .into_owned();
            if let Some(inv) = g.try_inverse() {
                let gain = (h / self.cfg.t_dist).min(1.0);
                let w = self.state.w_hat + inv * eps * gain;
                if w.iter().all(|x| x.is_finite()) {
                    self.state.w_hat = w;
                }
            }
        }
        let w_hat = self.state.w_hat;

        // 1. Over the dead time, with the commands already applied.
        let d = self.cfg.delay;
        self.state.history.window(d, d, &mut self.pieces);
        let (x, s) = self.predict_over_pieces(ctx, v);

        // 2. Horizon: speeds, curvature preview, discretisations, references.
        let model = self.cfg.model;
        let hz = &mut self.hz;
        hz.x0 = x;
        let (v_ref_now, _) = profile.reference(ctx.s);
        hz.s[0] = s;
        for k in 0..=n {
            let vk = (profile.reference(hz.s[k]).0 - v_ref_now + v).max(0.0);
            hz.speed[k] = self.table.clamp(vk);
            hz.s[k + 1] = hz.s[k] + vk * dt_p;
            hz.rho[k] = ctx.path.mean_kappa(hz.s[k], hz.s[k + 1]);
            let (x_ref, u_ref) = model.steady_state_with(hz.speed[k], hz.rho[k], &w_hat);
            hz.x_ref[k] = x_ref;
            if k < n {
                hz.u_ref[k] = u_ref;
                hz.steps[k] = self.table.at(hz.speed[k]).step;
                hz.dist[k] = hz.steps[k].g * w_hat;
            }
        }
        hz.terminal = self.table.at(hz.speed[n]).terminal;
        hz.u_prev = u_prev;
        hz.bound = bound;
        hz.rate_first = self.cfg.rate_max * h;
        hz.rate = self.cfg.rate_max * dt_p;

        // 3. QP, or the fallback.
        let st = &mut self.state;
        st.solves += 1;
        let result = self.qp.solve(hz, &self.cfg.weights, &mut self.solution);
        self.last = MpcStats {
            iterations: self.qp.iterations,
            last_failure: result.err(),
            ..MpcStats::default()
        };
        let target = match result {
            Ok(()) => {
                std::mem::swap(&mut st.plan, &mut self.solution);
                st.plan_valid = true;
                st.plan_age = 0.0;
                st.plan[0]
            }
            Err(failure) => {
                st.fallbacks += 1;
                let k = (st.plan_age / dt_p + 1e-9).floor();
                let (target, source) = if st.plan_valid && k < n as f64 {
                    (st.plan[k as usize], Fallback::Plan(k as usize))
                } else {
                    (hz.u_ref[0], Fallback::Reference)
                };
                if st.since_warning >= WARN_EVERY {
                    self.warning = Some(MpcWarning {
                        failure,
                        iterations: self.qp.iterations,
                        fallbacks: st.fallbacks,
                        suppressed: st.suppressed,
                        source,
                    });
                    st.since_warning = 0;
                    st.suppressed = 0;
                } else {
                    st.suppressed += 1;
                }
                target
            }
        };
        // The rate window is around the command actually applied last (not its value clamped to
        // today's bound): the step exceeds rate_max·h only where a shrinking bound forces it.
        let applied_prev = self.state.u_prev;
        let u = target
            .clamp(applied_prev - hz.rate_first, applied_prev + hz.rate_first)
            .clamp(-bound, bound);
        u - ctx.feedforward.delta_ffw
    }

    /// Told the command applied this sample (after the limits): history, δ̂, previous command.
    pub fn applied(&mut self, ctx: &LateralContext<'_>, delta_cmd: f64) {
        let h = ctx.dt;
        let (tau, rate) = (self.cfg.model.tau, self.cfg.rate_max);
        self.state.history.push(h, delta_cmd);
        // The lag's input over [t, t + h) is the command of [t − d, t + h − d).
        self.state
            .history
            .window(self.cfg.delay + h, h, &mut self.pieces);
        // The model's prediction of [v_y, r] at t + h (for the disturbance estimate).
        let (x, _) = self.predict_over_pieces(ctx, ctx.meas.vx.max(0.0));
        let st = &mut self.state;
        st.pred = V2::new(x[2], x[3]);
        st.pred_valid = x.iter().all(|v| v.is_finite());
        for &(dur, u) in &self.pieces {
            st.delta_hat = lag_step(st.delta_hat, u, dur, tau, rate);
        }
        st.history.trim();
        let bound = self.cfg.limits.bound(ctx.meas.vx);
        st.constrained = (delta_cmd - st.u_prev).abs() >= rate * h * (1.0 - 1e-9)
            || delta_cmd.abs() >= bound * (1.0 - 1e-9);
        st.u_prev = delta_cmd;
        st.plan_age += h;
        st.since_warning = (st.since_warning + 1).min(WARN_EVERY);
    }

    /// Back to the state after the design.
    pub fn reset(&mut self) {
        self.state = MpcState::new(&self.cfg);
        self.last = MpcStats::default();
        self.warning = None;
    }
}
