//! The design step: parameters + path → a ready [`PathController`] (and the LMI synthesis result
//! when there is one). This is the one place that knows which controller needs which design, and
//! the library's only caller of the LMI synthesis ([`crate::lmi::synthesize`]) and of the LQR
//! design ([`LqrSchedule::design`]):
//!
//! | `controller` | lateral law | designed from |
//! |---|---|---|
//! | 1 | LMI-scheduled state feedback (eq. 36) | [`design_model`]: Cf, Cr ± `C_unc`, m ∈ \[`m_min`, `m_max`\], Iz ∈ \[`Iz_min`, `Iz_max`\] |
//! | 2 | LMI-scheduled state feedback (eq. 36) | [`design_model`]: Cf, Cr ± `C_unc`, m = `m_nom`, Iz = `Iz_nom` fixed |
//! | 3 | LQR, scheduled over speed | the nominal point (`m_nom`, `Iz_nom`, `Cf0`, `Cr0`) and the `lqr_*` weights |
//! | 4 | Stanley | `k_stanley`, `k_soft`, `k_yaw`, `lf` |
//! | 5 | LTV MPC (QP per sample) | the nominal point, `steer_tau`, `steer_delay`, `steer_rate_max`, the limits and the `mpc_*` parameters ([`MpcLaw::design`]: model and terminal-cost table, solver) |
//!
//! The longitudinal law, the feedforward, the limits and the speed profile need no design; the
//! controller reads them off the parameters ([`PathController::new`]).
//!
//! Parameters flow one way: [`ControllerParams`] is plain data; here it is mapped to the design
//! models ([`design_model`], [`synthesis_options`], [`lqr_nominal`]), which are solved, and the
//! designed law goes into the controller. [`from_gains`] rebuilds a controller from its
//! parameters and already calculated LMI gains without a new synthesis (the FMU's state
//! restore).
//!
//! Which parameters a controller reads is [`uses`] (from the parts of each controller,
//! [`crate::params::Part`]); only those are validated, so e.g. `lqr_q_ey` = 0 is refused with
//! `controller = 3` and ignored with `controller = 1`.

use std::fmt;

use crate::aware::design_model::Corner;
use crate::aware::synthesis::{AwareError, AwareGains};
use crate::controller::PathController;
use crate::lateral::LateralLaw;
use crate::lateral::aware::LawGains;
use crate::lateral::lqr::{LqrError, LqrSchedule};
use crate::lateral::mpc::{MpcError, MpcLaw, QpForm};
use crate::lateral::scheduling::ScheduledGains;
use crate::lateral::stanley::Stanley;
use crate::lmi::{
    DesignModel, Formulation, LmiSolver, SynthesisError, SynthesisOptions, SynthesisResult,
};
use crate::model::error_model::{ErrorModel, NominalParams};
use crate::params::{ControllerKind, ControllerParams, ParamError};
use crate::path::{Path, PathError};

/// Design choices that are not controller parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DesignOptions {
    /// The LMI formulation of controllers 1 and 2 (the FMU's `formulation`).
    pub formulation: Formulation,
    /// Reuse a verified synthesis of this process with bit-identical design inputs
    /// ([`reuse`]; the FMU's `reuse_synthesis`). Default true: the result is the same, only
    /// faster.
    pub reuse_synthesis: bool,
    /// The SDP solver of the paper's design (the FMU's `lmi_solver`). Default
    /// [`LmiSolver::Native`]: the same γ* to 2e-4 relative and the same closed loop to the printed
    /// digits as clarabel, about ten times faster (docs/performance.md, "Synthesis").
    /// ([`crate::lmi::SynthesisOptions`] itself keeps clarabel as its default.)
    pub lmi_solver: LmiSolver,
}

impl Default for DesignOptions {
    fn default() -> Self {
        DesignOptions {
            formulation: Formulation::default(),
            reuse_synthesis: true,
            lmi_solver: LmiSolver::Native,
        }
    }
}

/// A designed controller.
#[derive(Debug, Clone)]
pub struct Design {
    /// The controller, ready to step.
    pub controller: PathController,
    /// The verified LMI synthesis behind its gains (controllers 1 and 2 with
    /// `lateral_design = 1`), `None` otherwise.
    pub synthesis: Option<SynthesisResult>,
    /// The verified actuator-aware synthesis (controllers 1 and 2 with `lateral_design = 2`).
    pub aware: Option<AwareReport>,
    /// The synthesis was not solved again: an earlier one of this process with bit-identical
    /// design inputs was reused ([`reuse`]).
    pub reused: bool,
}

/// Why no controller could be designed.
#[derive(Debug, Clone, PartialEq)]
pub enum DesignError {
    /// An invalid parameter.
    Param(ParamError),
    /// The LMI synthesis produced no gains.
    Synthesis {
        /// The `controller` parameter.
        controller: i32,
        /// What failed.
        error: SynthesisError,
    },
    /// The actuator-aware synthesis or its verification failed.
    Aware {
        /// The `controller` parameter.
        controller: i32,
        /// What failed.
        error: AwareError,
    },
    /// The LQR design failed.
    Lqr(LqrError),
    /// The MPC design failed (controller 5).
    Mpc(MpcError),
    /// The path's speed profile could not be built (its memory refused).
    Path(PathError),
    /// Given gains are not finite or not scheduled over the parameters' speed range.
    BadGains {
        /// What is wrong.
        what: String,
    },
}

impl fmt::Display for DesignError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DesignError::Param(e) => write!(f, "{e}"),
            DesignError::Synthesis { controller, error } => {
                write!(f, "LMI synthesis for controller {controller}: {error}")
            }
            DesignError::Aware { controller, error } => {
                write!(
                    f,
                    "actuator-aware synthesis for controller {controller}: {error}"
                )
            }
            DesignError::Lqr(e) => write!(f, "{e}"),
            DesignError::Mpc(e) => write!(f, "{e}"),
            DesignError::Path(e) => write!(f, "speed profile: {e}"),
            DesignError::BadGains { what } => write!(f, "feedback gains: {what}"),
        }
    }
}

impl std::error::Error for DesignError {}

impl From<ParamError> for DesignError {
    fn from(e: ParamError) -> Self {
        DesignError::Param(e)
    }
}

/// Whether designing and running the controller `params` select reads the parameter `name`
/// (FMU names): `path` always, `formulation` ([`DesignOptions::formulation`]) and `lmi_solver` for the LMI
/// controllers 1 and 2 with the paper's design (`lateral_design = 1`), `reuse_synthesis` for
/// controllers 1 and 2, a field of [`ControllerParams`] as [`ControllerParams::reads`] says.
/// Only what is read is validated ([`ControllerParams::validate`]).
pub fn uses(params: &ControllerParams, name: &str) -> bool {
    match name {
        "path" => true,
        "reuse_synthesis" => params.kind().is_some_and(ControllerKind::needs_lmi_gains),
        "formulation" | "lmi_solver" => {
            params.kind().is_some_and(ControllerKind::needs_lmi_gains) && params.lateral_design == 1
        }
        _ => params.reads(name),
    }
}

/// Every parameter of the design step: `path`, `formulation`, `reuse_synthesis`, `lmi_solver` and the fields of
/// [`ControllerParams`] ([`ControllerParams::parameter_names`]).
pub fn parameter_names() -> Vec<&'static str> {
    let mut names = vec!["path", "formulation", "reuse_synthesis", "lmi_solver"];
    names.extend(ControllerParams::parameter_names());
    names
}

/// The controllers that read the parameter `name` ([`uses`]) with the other selection
/// parameters at their defaults or with the paper's design (`lateral_design = 1`,
/// `lqr_actuator = false`), in `controller` order.
pub fn users(name: &str) -> Vec<ControllerKind> {
    ControllerKind::ALL
        .into_iter()
        .filter(|&k| {
            let default = ControllerParams {
                controller: k.index(),
                ..ControllerParams::default()
            };
            let paper = ControllerParams {
                lateral_design: 1,
                lqr_actuator: false,
                ..default
            };
            uses(&default, name) || uses(&paper, name)
        })
        .collect()
}

/// Design the controller for `params` on `path` with the default [`DesignOptions`].
pub fn build(params: ControllerParams, path: Path) -> Result<Design, DesignError> {
    build_with(params, path, &DesignOptions::default())
}

/// Design the controller for `params` on `path`: validation, the lateral law's design (LMI
/// synthesis, verified a posteriori, for controllers 1 and 2; LQR for 3), the controller.
pub fn build_with(
    params: ControllerParams,
    path: Path,
    opts: &DesignOptions,
) -> Result<Design, DesignError> {
    assemble(params, path, Gains::Synthesize(opts))
}

/// Rebuild the controller for `params` on `path` with already calculated LMI vertex gains (no new
/// synthesis: the FMU's state restore). Controllers 3 and 4 are designed as by [`build`] (the
/// LQR's Riccati solutions are deterministic) and do not use `gains`.
pub fn from_gains(
    params: ControllerParams,
    path: Path,
    gains: ScheduledGains,
) -> Result<PathController, DesignError> {
    assemble(params, path, Gains::Given(gains)).map(|d| d.controller)
}

/// The LMI synthesis of `params`' controller alone: `None` for the controllers without LMI gains
/// (3 and 4). The result is verified by [`crate::lmi::synthesize`].
pub fn synthesis(
    params: &ControllerParams,
    opts: &DesignOptions,
) -> Result<Option<SynthesisResult>, DesignError> {
    params.validate()?;
    let kind = params.kind().expect("validated");
    if kind.needs_lmi_gains() {
        synthesize(params, kind, opts).map(Some)
    } else {
        Ok(None)
    }
}

/// The LMI design model for controller `kind` (Sect. 3.2): controller 1 (and any other kind)
/// uses the full box m ∈ \[m_min, m_max\], Iz ∈ \[Iz_min, Iz_max\]; controller 2 (the paper's
/// comparison, Sect. 4) only the cornering-stiffness uncertainty, with m = m_nom and
/// Iz = Iz_nom fixed.
pub fn design_model(params: &ControllerParams, kind: ControllerKind) -> DesignModel {
    let p = params;
    let (m_min, m_max, iz_min, iz_max) = match kind {
        ControllerKind::Comparison => (p.m_nom, p.m_nom, p.iz_nom, p.iz_nom),
        _ => (p.m_min, p.m_max, p.iz_min, p.iz_max),
    };
    DesignModel {
        m_min,
        m_max,
        iz_min,
        iz_max,
        lf: p.lf,
        lr: p.lr,
        cf0: p.cf0,
        cr0: p.cr0,
        c_unc: p.c_unc,
        vx_min: p.vx_min,
        vx_max: p.vx_max,
    }
}

/// Synthesis options: the defaults of [`SynthesisOptions`] with `gamma_factor` from the
/// parameters and the formulation from `opts`.
pub fn synthesis_options(params: &ControllerParams, opts: &DesignOptions) -> SynthesisOptions {
    SynthesisOptions {
        formulation: opts.formulation,
        solver: opts.lmi_solver,
        gamma_factor: params.gamma_factor,
        ..SynthesisOptions::default()
    }
}

/// The LQR's error model and its nominal point (m_nom, Iz_nom, Cf0, Cr0).
pub fn lqr_nominal(params: &ControllerParams) -> (ErrorModel, NominalParams) {
    (
        ErrorModel {
            lf: params.lf,
            lr: params.lr,
        },
        NominalParams {
            m: params.m_nom,
            iz: params.iz_nom,
            cf: params.cf0,
            cr: params.cr0,
        },
    )
}

/// Rebuild the controller for `params` (`lateral_design = 2`) on `path` with already calculated
/// actuator-aware vertex gains (no new synthesis: the FMU's state restore).
pub fn from_aware_gains(
    params: ControllerParams,
    path: Path,
    gains: AwareGains,
) -> Result<PathController, DesignError> {
    assemble(params, path, Gains::GivenAware(gains)).map(|d| d.controller)
}

/// Where the LMI gains of controllers 1 and 2 come from.
enum Gains<'a> {
    Synthesize(&'a DesignOptions),
    Given(ScheduledGains),
    GivenAware(AwareGains),
}

fn assemble(params: ControllerParams, path: Path, gains: Gains<'_>) -> Result<Design, DesignError> {
    params.validate()?;
    let kind = params.kind().expect("validated");
    let mut aware = None;
    let mut reused = false;
    let (lateral, synthesis) = match kind {
        ControllerKind::Integrated | ControllerKind::Comparison if params.lateral_design == 2 => {
            let g = match gains {
                Gains::GivenAware(g) => {
                    check_aware_gains(&g, &params)?;
                    g
                }
                Gains::Given(_) => {
                    return Err(DesignError::BadGains {
                        what: "the paper design's gains given for lateral_design = 2".into(),
                    });
                }
                Gains::Synthesize(opts) => {
                    let (r, hit) = aware_synthesis_reused(&params, kind, opts.reuse_synthesis)?;
                    reused = hit;
                    let g = r.solution.gains;
                    aware = Some(r);
                    g
                }
            };
            (
                LateralLaw::Aware(Box::new(aware_law(&params, kind, LawGains::Certified(g)))),
                None,
            )
        }
        ControllerKind::Integrated | ControllerKind::Comparison => match gains {
            Gains::Synthesize(opts) => {
                let model = design_model(&params, kind);
                let options = synthesis_options(&params, opts);
                let (r, hit) = reuse::PAPER.get_or_compute(
                    format!("{model:?}|{options:?}"),
                    opts.reuse_synthesis,
                    || synthesize(&params, kind, opts),
                )?;
                reused = hit;
                (LateralLaw::LmiScheduled(r.gains), Some(r))
            }
            Gains::Given(g) => {
                check_gains(&g, &params)?;
                (LateralLaw::LmiScheduled(g), None)
            }
            Gains::GivenAware(_) => {
                return Err(DesignError::BadGains {
                    what: "actuator-aware gains given for lateral_design = 1".into(),
                });
            }
        },
        ControllerKind::Lqr if params.lqr_actuator => {
            let model = aware_model(&params, kind);
            let nominal = Corner {
                cf: params.cf0,
                cr: params.cr0,
                a: 1.0 / params.m_nom,
                b: 1.0 / params.iz_nom,
            };
            let table = crate::lateral::lqr_aware::design(
                &model,
                &nominal,
                &told_actuator(&params),
                params.sample_time,
                &aware_options(&params).tolerances,
            )
            .map_err(DesignError::Lqr)?;
            (
                LateralLaw::Aware(Box::new(aware_law(&params, kind, LawGains::Lqr(table)))),
                None,
            )
        }
        ControllerKind::Lqr => (LateralLaw::Lqr(lqr_schedule(&params)?), None),
        ControllerKind::Stanley => (
            LateralLaw::Stanley(Stanley {
                k: params.k_stanley,
                k_soft: params.k_soft,
                k_yaw: params.k_yaw,
                lf: params.lf,
            }),
            None,
        ),
        ControllerKind::Mpc => (
            LateralLaw::Mpc(Box::new(
                MpcLaw::design(&params, QpForm::default()).map_err(DesignError::Mpc)?,
            )),
            None,
        ),
    };
    let controller = PathController::new(params, path, lateral)?;
    Ok(Design {
        controller,
        synthesis,
        aware,
        reused,
    })
}

fn synthesize(
    params: &ControllerParams,
    kind: ControllerKind,
    opts: &DesignOptions,
) -> Result<SynthesisResult, DesignError> {
    crate::lmi::synthesize(
        &design_model(params, kind),
        &synthesis_options(params, opts),
    )
    .map_err(|error| DesignError::Synthesis {
        controller: params.controller,
        error,
    })
}

fn lqr_schedule(params: &ControllerParams) -> Result<LqrSchedule, DesignError> {
    let (model, nominal) = lqr_nominal(params);
    let q = [
        params.lqr_q_ey,
        params.lqr_q_epsi,
        params.lqr_q_vy,
        params.lqr_q_r,
    ];
    LqrSchedule::design(
        &model,
        &nominal,
        q,
        params.lqr_r,
        params.vx_min,
        params.vx_max,
    )
    .map_err(DesignError::Lqr)
}

fn check_gains(g: &ScheduledGains, p: &ControllerParams) -> Result<(), DesignError> {
    if g.k.iter().flatten().any(|v| !v.is_finite()) {
        return Err(DesignError::BadGains {
            what: format!("non-finite vertex gain in {:?}", g.k),
        });
    }
    let (vx_min, vx_max) = (g.polytope.vx_min, g.polytope.vx_max);
    let tol = 1e-9 * p.vx_max;
    if (vx_min - p.vx_min).abs() > tol || (vx_max - p.vx_max).abs() > tol {
        return Err(DesignError::BadGains {
            what: format!(
                "scheduled over [{vx_min}, {vx_max}] m/s but the parameters give vx_min = {}, vx_max = {}",
                p.vx_min, p.vx_max
            ),
        });
    }
    Ok(())
}

mod aware;
pub mod reuse;
pub use aware::*;

#[cfg(test)]
mod tests;
