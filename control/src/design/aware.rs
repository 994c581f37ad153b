//! The actuator-aware design's part of the design step (`lateral_design = 2`, and the LQR of
//! controller 3 with `lqr_actuator`): its design model, options and told actuator from the
//! parameters, the verified synthesis with the γ back-off, the law, and the check of given gains.

use crate::aware::certificate::{AwareVerification, verify as verify_aware};
use crate::aware::design_model::{AwareModel, SpeedTriangle};
use crate::aware::synthesis::{AwareGains, AwareOptions, AwareSolution, BACKOFF, Tolerances};
use crate::lateral::aware::{AwareLaw, FeedforwardMode, LawGains};
use crate::lateral::stiffness_estimator::{EstimatorSettings, Stiffness, StiffnessEstimator};
use crate::model::actuator::SteeringActuator;
use crate::params::{ControllerKind, ControllerParams};

use super::{DesignError, design_model};

/// The integral of e_y is frozen while |e_y| exceeds this factor times `aware_tol_ey` (integral
/// separation, [`AwareLaw::with_integral_band`]): the integrator removes offsets of the size the
/// design tolerates, larger errors are transients. Any factor from 2 to 4 settled all 150 draws
/// of the Monte Carlo (seed 1) and left the DLC and the ramp unchanged; 2 is the smallest.
pub const INTEGRAL_BAND_FACTOR: f64 = 2.0;

/// The actuator-aware synthesis behind a controller and its verification.
#[derive(Debug, Clone, PartialEq)]
pub struct AwareReport {
    /// The solved design.
    pub solution: AwareSolution,
    /// What the verification measured.
    pub verification: AwareVerification,
    /// Wall time of the whole synthesis: both steps, every back-off rung and the verification
    /// of each \[s\] (`solution.solve_time_s` stops before the accepted rung's verification).
    pub synthesis_time_s: f64,
}

/// The actuator-aware design model of controller `kind`: the uncertainty box of
/// [`design_model`] (controller 2: m, Iz fixed) and the speed triangle [aware_vx_min,
/// aware_vx_max].
pub fn aware_model(params: &ControllerParams, kind: ControllerKind) -> AwareModel {
    let dm = design_model(params, kind);
    AwareModel {
        lf: dm.lf,
        lr: dm.lr,
        cf: [dm.cf0 * (1.0 - dm.c_unc), dm.cf0 * (1.0 + dm.c_unc)],
        cr: [dm.cr0 * (1.0 - dm.c_unc), dm.cr0 * (1.0 + dm.c_unc)],
        inv_m: [1.0 / dm.m_max, 1.0 / dm.m_min],
        inv_iz: [1.0 / dm.iz_max, 1.0 / dm.iz_min],
        speeds: SpeedTriangle {
            vx_min: params.aware_vx_min,
            vx_max: params.aware_vx_max,
        },
    }
}

/// The actuator the controller is told about.
pub fn told_actuator(params: &ControllerParams) -> SteeringActuator {
    SteeringActuator {
        tau: params.steer_tau,
        delay: params.steer_delay,
    }
}

/// The actuator-aware synthesis options from the parameters.
pub fn aware_options(params: &ControllerParams) -> AwareOptions {
    AwareOptions {
        tolerances: Tolerances {
            e_y: params.aware_tol_ey,
            e_psi: params.aware_tol_epsi,
            delta: params.aware_tol_delta,
            t_int: params.aware_tol_tint,
        },
        gamma_factor: params.aware_gamma_factor,
        ..AwareOptions::default()
    }
}

/// The actuator-aware synthesis of `params`' controller, verified.
pub fn aware_synthesis(
    params: &ControllerParams,
    kind: ControllerKind,
) -> Result<AwareReport, DesignError> {
    let model = aware_model(params, kind);
    let told = told_actuator(params);
    let opts = aware_options(params);
    let err = |error| DesignError::Aware {
        controller: params.controller,
        error,
    };
    let start = std::time::Instant::now();
    let (solution, verification) = crate::aware::synthesis::synthesize_accepted(
        &model,
        &told,
        params.sample_time,
        &opts,
        &BACKOFF,
        &mut |s| verify_aware(&model, &told, params.sample_time, &opts, s),
    )
    .map_err(err)?;
    Ok(AwareReport {
        solution,
        verification,
        synthesis_time_s: start.elapsed().as_secs_f64(),
    })
}

/// [`aware_synthesis`], or an earlier verified one of this process with bit-identical inputs
/// (the design model, the told actuator, the sample time, the options and the back-off ladder)
/// when `reuse` is set; `true` when it was reused ([`super::reuse`]).
pub fn aware_synthesis_reused(
    params: &ControllerParams,
    kind: ControllerKind,
    reuse: bool,
) -> Result<(AwareReport, bool), DesignError> {
    let key = format!(
        "{:?}|{:?}|{:?}|{:?}|{:?}",
        aware_model(params, kind),
        told_actuator(params),
        params.sample_time,
        aware_options(params),
        BACKOFF
    );
    super::reuse::AWARE.get_or_compute(key, reuse, || aware_synthesis(params, kind))
}

/// The nominal model ratios [C_f0/m_nom, C_r0/m_nom, C_f0/Iz_nom, C_r0/Iz_nom] and the
/// certified box of `model` in the same ratios (lower and upper corners).
pub fn stiffness_box(
    params: &ControllerParams,
    model: &AwareModel,
) -> (Stiffness, Stiffness, Stiffness) {
    let nominal = [
        params.cf0 / params.m_nom,
        params.cr0 / params.m_nom,
        params.cf0 / params.iz_nom,
        params.cr0 / params.iz_nom,
    ];
    let lo = [
        model.cf[0] * model.inv_m[0],
        model.cr[0] * model.inv_m[0],
        model.cf[0] * model.inv_iz[0],
        model.cr[0] * model.inv_iz[0],
    ];
    let hi = [
        model.cf[1] * model.inv_m[1],
        model.cr[1] * model.inv_m[1],
        model.cf[1] * model.inv_iz[1],
        model.cr[1] * model.inv_iz[1],
    ];
    (nominal, lo, hi)
}

/// The actuator-aware law for designed `gains` (controllers 1 and 2) or the LQR's gain table
/// (controller 3 with `lqr_actuator`; no adaptation, steady-state feedforward).
pub fn aware_law(params: &ControllerParams, kind: ControllerKind, gains: LawGains) -> AwareLaw {
    let lqr = matches!(gains, LawGains::Lqr(_));
    let model = aware_model(params, kind);
    let (nominal, lo, hi) = stiffness_box(params, &model);
    let estimator = (params.adapt_stiffness && !lqr).then(|| {
        StiffnessEstimator::new(
            nominal,
            nominal.map(|x| x * params.adapt_min),
            nominal.map(|x| x * params.adapt_max),
            params.lf,
            params.lr,
            params.sample_time,
            EstimatorSettings {
                t_forget: params.adapt_t_forget,
                alpha_min: params.adapt_alpha_min,
                ..EstimatorSettings::default()
            },
        )
    });
    let mode = if params.ff_inverse && !lqr {
        FeedforwardMode::Inverse
    } else {
        FeedforwardMode::SteadyState
    };
    AwareLaw::new(
        gains,
        params.lf,
        params.lr,
        told_actuator(params),
        params.sample_time,
        mode,
        nominal,
        (lo, hi),
        estimator,
    )
    .with_integral_band(INTEGRAL_BAND_FACTOR * params.aware_tol_ey)
}

pub(super) fn check_aware_gains(g: &AwareGains, p: &ControllerParams) -> Result<(), DesignError> {
    if g.k.iter().flatten().any(|v| !v.is_finite()) {
        return Err(DesignError::BadGains {
            what: format!("non-finite actuator-aware vertex gain in {:?}", g.k),
        });
    }
    let tol = 1e-9 * p.aware_vx_max;
    if (g.speeds.vx_min - p.aware_vx_min).abs() > tol
        || (g.speeds.vx_max - p.aware_vx_max).abs() > tol
    {
        return Err(DesignError::BadGains {
            what: format!(
                "scheduled over [{}, {}] m/s but the parameters give aware_vx_min = {}, aware_vx_max = {}",
                g.speeds.vx_min, g.speeds.vx_max, p.aware_vx_min, p.aware_vx_max
            ),
        });
    }
    Ok(())
}
