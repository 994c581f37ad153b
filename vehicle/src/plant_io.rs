//! The plant's interface types: its inputs, its outputs, and the errors of a step and of a state
//! restore.

use std::fmt;

/// Inputs, held constant over one [`Plant::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantInputs {
    /// Commanded front road-wheel angle \[rad\], + left (ISO 8855).
    pub delta_cmd: f64,
    /// Commanded total longitudinal force \[N\], + drive, − brake.
    pub fx_cmd: f64,
    /// Road friction coefficient \[-\], > 0 (scales LMUX/LMUY; may change during a run).
    pub mu: f64,
    /// Road grade \[rad\], + uphill, |grade| < 1.
    pub grade: f64,
}

impl Default for PlantInputs {
    fn default() -> Self {
        PlantInputs {
            delta_cmd: 0.0,
            fx_cmd: 0.0,
            mu: 1.0,
            grade: 0.0,
        }
    }
}

/// Outputs at the current time. Wheel arrays are ordered fl, fr, rl, rr.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantOutputs {
    /// Ground x position of the CG \[m\].
    pub x: f64,
    /// Ground y position of the CG \[m\].
    pub y: f64,
    /// Yaw angle \[rad\].
    pub psi: f64,
    /// Longitudinal velocity, body axes \[m/s\].
    pub vx: f64,
    /// Lateral velocity, body axes \[m/s\].
    pub vy: f64,
    /// Yaw rate \[rad/s\].
    pub r: f64,
    /// Longitudinal acceleration, body axes, v̇x − r vy \[m/s²\] (kinematic, no gravity).
    pub ax: f64,
    /// Lateral acceleration, body axes, v̇y + r vx \[m/s²\] (kinematic, no gravity).
    pub ay: f64,
    /// Actual front road-wheel angle after the actuator \[rad\].
    pub delta: f64,
    /// Body side-slip angle atan2(vy, vx) \[rad\] (0 at standstill).
    pub beta: f64,
    /// Wheel loads \[N\].
    pub fz: [f64; 4],
    /// Longitudinal slip \[-\] (two-track: relaxed κ'; single-track: 0).
    pub kappa: [f64; 4],
    /// Slip angle \[rad\], paper eq. (4) sign: + gives a leftward force (two-track: relaxed).
    pub alpha: [f64; 4],
    /// Tyre utilisation √(Fx² + Fy²)/(μ Fz) \[-\] (0 for an unloaded wheel).
    pub util: [f64; 4],
    /// Largest of `util`.
    pub util_max: f64,
    /// Wheel spin speeds \[rad/s\] (single-track: vx/R).
    pub omega: [f64; 4],
    /// Total longitudinal tyre force \[N\]: two-track Σ of the wheel-axis Fx of the four tyres;
    /// single-track the applied Fx after actuator and friction clamp.
    pub fx_actual: f64,
    /// Plant time \[s\].
    pub time: f64,
}

/// Why a step was refused. The plant keeps its state from before the call.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError {
    /// An input is NaN or infinite.
    NonFiniteInput {
        /// Input name.
        name: &'static str,
        /// Value seen.
        value: f64,
    },
    /// An input is finite but outside its range.
    InputOutOfRange {
        /// Input name.
        name: &'static str,
        /// Value seen.
        value: f64,
        /// Allowed range, in words.
        allowed: &'static str,
    },
    /// The step size is not finite and > 0.
    BadStepSize(f64),
    /// The state became non-finite during the step.
    NonFiniteState {
        /// Time of the failing substep \[s\].
        time: f64,
        /// Index of the first non-finite state.
        index: usize,
    },
    /// [`Plant::preset_inputs`] after the first step.
    AlreadyStarted {
        /// Plant time \[s\].
        time: f64,
    },
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::NonFiniteInput { name, value } => {
                write!(f, "input `{name}` = {value} is not finite; step refused")
            }
            StepError::InputOutOfRange {
                name,
                value,
                allowed,
            } => write!(
                f,
                "input `{name}` = {value} is out of range: must be {allowed}"
            ),
            StepError::BadStepSize(h) => write!(f, "step size h = {h} must be finite and > 0"),
            StepError::NonFiniteState { time, index } => write!(
                f,
                "state {index} became non-finite at t = {time} s; step rolled back"
            ),
            StepError::AlreadyStarted { time } => write!(
                f,
                "actuator presets apply only before the first step (plant time {time} s)"
            ),
        }
    }
}

impl std::error::Error for StepError {}

/// Why a saved state could not be restored. The plant keeps its state.
#[derive(Debug, Clone, PartialEq)]
pub enum StateError {
    /// The data has the wrong length for these parameters.
    WrongLength {
        /// Expected number of values.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// The data contains a NaN or infinity.
    NonFinite {
        /// Index of the first non-finite value.
        index: usize,
    },
    /// The data was saved by the other model.
    WrongModel {
        /// Model id stored in the data.
        found: f64,
    },
}

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StateError::WrongLength { expected, got } => write!(
                f,
                "saved plant state has {got} values, expected {expected} for these parameters"
            ),
            StateError::NonFinite { index } => {
                write!(f, "saved plant state value {index} is not finite")
            }
            StateError::WrongModel { found } => write!(
                f,
                "saved plant state is for model {found}, not for this plant's model"
            ),
        }
    }
}

impl std::error::Error for StateError {}
