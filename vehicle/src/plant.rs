//! The plant: either model, actuators, fixed substeps (RK4 or explicit midpoint, `integrator`),
//! outputs, state save/restore.

use crate::actuators::{DelayLine, Lag};
use crate::integrator::{step as integrate, substeps};
use crate::params::{ModelKind, ParamError, PlantParams};
use crate::{single_track, two_track};

pub use crate::plant_io::{PlantInputs, PlantOutputs, StateError, StepError};

#[derive(Debug, Clone, PartialEq)]
enum Core {
    Single(single_track::State),
    Two(two_track::State),
}

impl Core {
    fn as_slice(&self) -> &[f64] {
        match self {
            Core::Single(x) => x.as_slice(),
            Core::Two(x) => x.as_slice(),
        }
    }

    fn as_mut_slice(&mut self) -> &mut [f64] {
        match self {
            Core::Single(x) => x.as_mut_slice(),
            Core::Two(x) => x.as_mut_slice(),
        }
    }
}

/// Actuator states: dead-time buffers and lags.
#[derive(Debug, Clone, PartialEq)]
struct Actuators {
    steer_delay: DelayLine,
    fx_delay: DelayLine,
    steer: Lag,
    fx: Lag,
}

impl Actuators {
    /// Allocation-free copy (the buffers have the same capacity).
    fn copy_from(&mut self, other: &Actuators) {
        self.steer_delay.copy_from(&other.steer_delay);
        self.fx_delay.copy_from(&other.fx_delay);
        self.steer = other.steer;
        self.fx = other.fx;
    }

    fn new(p: &PlantParams) -> Actuators {
        Actuators {
            steer_delay: DelayLine::new(p.steer_delay, p.dt_max, 0.0),
            fx_delay: DelayLine::new(p.fx_delay, p.dt_max, 0.0),
            steer: Lag {
                tau: p.steer_tau,
                rate_max: p.steer_rate_max,
                y: 0.0,
            },
            fx: Lag {
                tau: p.fx_tau,
                rate_max: f64::INFINITY,
                y: 0.0,
            },
        }
    }
}

/// The vehicle plant (either model), stepped with fixed substeps (explicit midpoint by
/// default, RK4 with `integrator` = 1).
///
/// Equality compares parameters and the complete state (not the internal rollback scratch).
#[derive(Debug, Clone)]
pub struct Plant {
    p: PlantParams,
    core: Core,
    act: Actuators,
    /// Pre-allocated copy used to roll back a failed step without allocating.
    act_backup: Actuators,
    time: f64,
    last: PlantInputs,
}

impl PartialEq for Plant {
    fn eq(&self, other: &Plant) -> bool {
        self.p == other.p
            && self.core == other.core
            && self.act == other.act
            && self.time.to_bits() == other.time.to_bits()
            && self.last == other.last
    }
}

/// Number of f64 values before the model state in [`Plant::save`]: model id, time, 4 inputs,
/// steer lag, force lag.
const HEADER: usize = 8;

impl Plant {
    /// Validates `p` and builds the plant at (X0, Y0, ψ0), straight at vx0, wheels rolling
    /// freely, actuators at rest (zero command history).
    pub fn new(p: &PlantParams) -> Result<Plant, ParamError> {
        p.validate()?;
        let core = match p.model {
            ModelKind::SingleTrack => Core::Single(single_track::initial_state(p)),
            ModelKind::TwoTrack => Core::Two(two_track::initial_state(p)),
        };
        let act = Actuators::new(p);
        Ok(Plant {
            p: *p,
            core,
            act_backup: act.clone(),
            act,
            time: 0.0,
            last: PlantInputs::default(),
        })
    }

    /// Sets the actuators to their steady state under the inputs `u`, as if `u` had been
    /// applied for all time before the current time: both dead-time histories hold the command
    /// and both lags sit at it (the steering command clamped to ±`steer_max` first, as in
    /// [`Plant::step`]). This is what inputs given during an FMU's initialization mean; without
    /// it a plant started on a grade with the holding force would roll back while the actuator
    /// builds the force up. Only before the first step (else `Err(StepError::AlreadyStarted)`);
    /// rebuilds the delay buffers, so it allocates.
    pub fn preset_inputs(&mut self, u: &PlantInputs) -> Result<(), StepError> {
        Self::check_inputs(u, self.p.dt_max)?;
        if self.time != 0.0 {
            return Err(StepError::AlreadyStarted { time: self.time });
        }
        let steer_cmd = u.delta_cmd.clamp(-self.p.steer_max, self.p.steer_max);
        self.act.steer_delay = DelayLine::new(self.p.steer_delay, self.p.dt_max, steer_cmd);
        self.act.fx_delay = DelayLine::new(self.p.fx_delay, self.p.dt_max, u.fx_cmd);
        self.act.steer.y = steer_cmd;
        self.act.fx.y = u.fx_cmd;
        self.act_backup = self.act.clone();
        self.last = *u;
        Ok(())
    }

    /// The parameters the plant was built with.
    pub fn params(&self) -> &PlantParams {
        &self.p
    }

    /// Plant time \[s\].
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Raw model state (see [`single_track`] / [`two_track`] for the layout).
    pub fn state(&self) -> &[f64] {
        self.core.as_slice()
    }

    fn check_inputs(u: &PlantInputs, h: f64) -> Result<(), StepError> {
        for (name, value) in [
            ("delta_cmd", u.delta_cmd),
            ("Fx_cmd", u.fx_cmd),
            ("mu", u.mu),
            ("grade", u.grade),
        ] {
            if !value.is_finite() {
                return Err(StepError::NonFiniteInput { name, value });
            }
        }
        if !(u.mu > 0.0 && u.mu <= 3.0) {
            return Err(StepError::InputOutOfRange {
                name: "mu",
                value: u.mu,
                allowed: "in (0, 3]",
            });
        }
        if u.grade.abs() >= 1.0 {
            return Err(StepError::InputOutOfRange {
                name: "grade",
                value: u.grade,
                allowed: "in (-1, 1) rad",
            });
        }
        if !(h.is_finite() && h > 0.0) {
            return Err(StepError::BadStepSize(h));
        }
        Ok(())
    }

    /// Advances the plant by `h` \[s\] with the inputs `u` held: n = ceil(h/dt_max) equal
    /// substeps of the `integrator` method. Allocation-free. On error the plant keeps its state from before the call.
    pub fn step(&mut self, u: &PlantInputs, h: f64) -> Result<(), StepError> {
        Self::check_inputs(u, h)?;
        let n = substeps(h, self.p.dt_max);
        let hs = h / n as f64;
        let t0 = self.time;
        let core_backup = self.core.clone();
        self.act_backup.copy_from(&self.act);
        let steer_cmd = u.delta_cmd.clamp(-self.p.steer_max, self.p.steer_max);
        // Terms that are the same for all substeps of this step.
        let steer_decay = self.act.steer.decay(hs);
        let fx_decay = self.act.fx.decay(hs);
        let p = &self.p;
        let single_road = single_track::Held::new(p, 0.0, 0.0, u.mu, u.grade);
        let two_road = two_track::Held::new(p, 0.0, 0.0, u.mu, u.grade);
        for i in 0..n {
            let t = t0 + i as f64 * hs;
            let a = &mut self.act;
            a.steer_delay.record_through(t, steer_cmd);
            a.fx_delay.record_through(t, u.fx_cmd);
            let delta =
                a.steer
                    .advance_with_decay(a.steer_delay.output(t, steer_cmd), hs, steer_decay);
            let fx =
                a.fx.advance_with_decay(a.fx_delay.output(t, u.fx_cmd), hs, fx_decay);
            match &mut self.core {
                Core::Single(x) => {
                    let held = single_road.with_actuators(delta, fx);
                    *x = integrate(p.integrator, x, hs, |s| single_track::eval(p, s, &held).dx);
                }
                Core::Two(x) => {
                    let held = two_road.with_actuators(delta, fx);
                    *x = integrate(p.integrator, x, hs, |s| two_track::eval(p, s, &held).dx);
                }
            }
            if let Some(index) = self.core.as_slice().iter().position(|v| !v.is_finite()) {
                self.core = core_backup;
                self.act.copy_from(&self.act_backup);
                return Err(StepError::NonFiniteState { time: t, index });
            }
        }
        self.time = t0 + h;
        self.act.steer_delay.record_before(self.time, steer_cmd);
        self.act.fx_delay.record_before(self.time, u.fx_cmd);
        self.last = *u;
        Ok(())
    }

    /// Outputs at the current time (inputs of the last step, actuators at their current value).
    pub fn outputs(&self) -> PlantOutputs {
        let p = &self.p;
        let delta = self.act.steer.y;
        let fx_act = self.act.fx.y;
        let (mu, grade) = (self.last.mu, self.last.grade);
        let s = self.core.as_slice();
        let (vx, vy) = (s[3], s[4]);
        let mut o = PlantOutputs {
            x: s[0],
            y: s[1],
            psi: s[2],
            vx,
            vy,
            r: s[5],
            delta,
            beta: if vx == 0.0 && vy == 0.0 {
                0.0
            } else {
                vy.atan2(vx)
            },
            fx_actual: 0.0,
            time: self.time,
            ..PlantOutputs::default()
        };
        let util = |fx: f64, fy: f64, fz: f64| {
            if fz > 0.0 {
                fx.hypot(fy) / (mu * fz)
            } else {
                0.0
            }
        };
        match &self.core {
            Core::Single(x) => {
                let e =
                    single_track::eval(p, x, &single_track::Held::new(p, delta, fx_act, mu, grade));
                o.ax = e.dx[3] - o.r * vy;
                o.ay = e.dx[4] + o.r * vx;
                let [fzf, fzr] = e.fz_axle;
                let total = fzf + fzr;
                let (fxf, fxr) = (e.fx * fzf / total, e.fx * fzr / total);
                o.fz = [0.5 * fzf, 0.5 * fzf, 0.5 * fzr, 0.5 * fzr];
                o.alpha = [e.alpha[0], e.alpha[0], e.alpha[1], e.alpha[1]];
                let uf = util(fxf, e.fy[0], fzf);
                let ur = util(fxr, e.fy[1], fzr);
                o.util = [uf, uf, ur, ur];
                o.omega = [vx / p.r_wheel; 4];
                o.fx_actual = e.fx;
            }
            Core::Two(x) => {
                let e = two_track::eval(p, x, &two_track::Held::new(p, delta, fx_act, mu, grade));
                o.ax = e.dx[3] - o.r * vy;
                o.ay = e.dx[4] + o.r * vx;
                o.fz = e.fz;
                for i in 0..4 {
                    o.kappa[i] = x[two_track::I_KAPPA + i];
                    o.alpha[i] = x[two_track::I_ALPHA + i].atan();
                    o.omega[i] = x[two_track::I_OMEGA + i];
                    o.util[i] = util(e.fx[i], e.fy[i], e.fz[i]);
                }
                o.fx_actual = (e.fx[0] + e.fx[1]) + (e.fx[2] + e.fx[3]);
            }
        }
        o.util_max = o.util.iter().fold(0.0, |a: f64, &b| a.max(b));
        o
    }

    fn model_id(&self) -> f64 {
        match self.core {
            Core::Single(_) => 1.0,
            Core::Two(_) => 2.0,
        }
    }

    /// Number of values [`Plant::save`] writes for these parameters.
    pub fn saved_len(&self) -> usize {
        HEADER
            + self.core.as_slice().len()
            + self.act.steer_delay.saved_len()
            + self.act.fx_delay.saved_len()
    }

    /// Appends the complete internal state: model id, time, last inputs, actuator lags, model
    /// states, dead-time buffers.
    pub fn save(&self, out: &mut Vec<f64>) {
        out.extend_from_slice(&[
            self.model_id(),
            self.time,
            self.last.delta_cmd,
            self.last.fx_cmd,
            self.last.mu,
            self.last.grade,
            self.act.steer.y,
            self.act.fx.y,
        ]);
        out.extend_from_slice(self.core.as_slice());
        self.act.steer_delay.save(out);
        self.act.fx_delay.save(out);
    }

    /// Inverse of [`Plant::save`] for a plant with the same parameters. Wrong length, another
    /// model or a non-finite value → error, state unchanged.
    pub fn restore(&mut self, data: &[f64]) -> Result<(), StateError> {
        let expected = self.saved_len();
        if data.len() != expected {
            return Err(StateError::WrongLength {
                expected,
                got: data.len(),
            });
        }
        if let Some(index) = data.iter().position(|v| !v.is_finite()) {
            return Err(StateError::NonFinite { index });
        }
        if data[0] != self.model_id() {
            return Err(StateError::WrongModel { found: data[0] });
        }
        self.time = data[1];
        self.last = PlantInputs {
            delta_cmd: data[2],
            fx_cmd: data[3],
            mu: data[4],
            grade: data[5],
        };
        self.act.steer.y = data[6];
        self.act.fx.y = data[7];
        let nx = self.core.as_slice().len();
        self.core
            .as_mut_slice()
            .copy_from_slice(&data[HEADER..HEADER + nx]);
        let mut k = HEADER + nx;
        let ns = self.act.steer_delay.saved_len();
        self.act.steer_delay.restore(&data[k..k + ns]);
        k += ns;
        self.act.fx_delay.restore(&data[k..]);
        Ok(())
    }
}
