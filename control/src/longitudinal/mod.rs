//! The longitudinal loop (paper Sect. 3.3–3.4): the safe speed profile that gives the reference
//! (eq. 51–57, [`speed_profile`]) and the two speed laws on the sliding surface of eq. 44
//! ([`surface`]): the RBF-NN adaptive sliding mode of controllers 1, 3, 4 (eq. 40–50,
//! [`rbf_smc`]) and controller 2's exponential reaching law (eq. 58, [`exp_reaching`]).

pub mod exp_reaching;
pub mod rbf_smc;
pub mod speed_profile;
pub mod surface;

use exp_reaching::ExpReachingSmc;
use rbf_smc::{RbfSmcParams, RbfSmcState};

/// Inputs of a longitudinal law at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalInput {
    /// Reference speed v_xd \[m/s\].
    pub vx_ref: f64,
    /// Reference acceleration v̇_xd \[m/s²\].
    pub ax_ref: f64,
    /// Measured v_x \[m/s\].
    pub vx: f64,
    /// Measured v_y \[m/s\].
    pub vy: f64,
    /// Measured yaw rate r \[rad/s\].
    pub r: f64,
}

/// Output of a longitudinal law at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LongitudinalOutput {
    /// Force command after saturation \[N\].
    pub fx: f64,
    /// Force before saturation \[N\].
    pub fx_unsat: f64,
    /// Speed error e_x = v_xd − v_x \[m/s\].
    pub e_x: f64,
    /// Sliding variable S \[m/s\].
    pub sliding: f64,
    /// Mass estimate 1/τ̂ \[kg\] (controller 2: m_nom).
    pub m_hat: f64,
    /// Disturbance estimate ŵ5 \[m/s²\] (controller 2: 0).
    pub w5_hat: f64,
}

/// The speed law of a controller. Both laws keep their state in one [`RbfSmcState`] (controller 2
/// uses only its sliding surface), so the saved controller state has one layout for all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LongitudinalLaw {
    /// RBF-NN adaptive sliding mode (eq. 40–50; controllers 1, 3, 4).
    RbfSmc(RbfSmcParams),
    /// Sliding mode with exponential reaching (eq. 58; controller 2).
    ExpReaching(ExpReachingSmc),
}

impl LongitudinalLaw {
    /// One control sample of `dt` \[s\].
    pub fn step(
        &self,
        state: &mut RbfSmcState,
        inp: &LongitudinalInput,
        dt: f64,
    ) -> LongitudinalOutput {
        match self {
            LongitudinalLaw::RbfSmc(p) => p.step(state, inp, dt),
            LongitudinalLaw::ExpReaching(p) => p.step(&mut state.surface, inp, dt),
        }
    }
}
