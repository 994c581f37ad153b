//! [`ControllerParams::validate`]: the parameters the selected controller reads, each against its
//! rule. The rules are grouped by the [`Part`] of the controller that reads them
//! ([`ControllerParams::rules`]); the selected controller checks the rules of its parts
//! ([`ControllerParams::parts`], `usage.rs`), so a parameter that it does not read is not
//! checked (and the FMU reports it as ignored when it is set away from its default). The same
//! lists say which controller reads which parameter ([`ControllerParams::reads`]).
//!
//! Each rule is what the maths needs (a division, a detectable LQR, a non-empty interval); the
//! FMU's declared ranges lie inside them, so that the FMU accepts exactly its declared ranges,
//! apart from the rules across parameters: `m_min ≤ m_max`, `Iz_min ≤ Iz_max`,
//! `vx_min < vx_max`, and `eta`, `k_s` not both 0. The rule for `gamma_factor` is the synthesis's
//! own ([`crate::lmi::SynthesisOptions::check_gamma_factor`]), so both give the same words.

use super::usage::Part;
use super::{ControllerParams, ParamError};
use crate::lmi::SynthesisOptions;

/// The MPC's parameters (controller 5) with their declared ranges (the FMU declares the same
/// bounds); `mpc_horizon` and `mpc_max_iter` must also be whole numbers.
pub const MPC_RANGES: [(&str, f64, f64); 8] = [
    ("mpc_q_ey", 1e-6, 1e9),
    ("mpc_q_epsi", 0.0, 1e9),
    ("mpc_r", 1e-6, 1e9),
    ("mpc_r_rate", 0.0, 1e9),
    ("mpc_horizon", 1.0, 200.0),
    ("mpc_dt", 0.005, 0.5),
    ("mpc_max_iter", 1.0, 1000.0),
    ("mpc_time_limit", 0.0, 10.0),
];

/// One rule: a parameter, the value seen and whether it satisfies the requirement.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Parameter name (as in the FMU).
    pub name: &'static str,
    /// Value seen (booleans as 0 or 1).
    pub value: f64,
    /// Whether the value satisfies the requirement (a non-finite value never does).
    pub ok: bool,
    /// What is required.
    pub requirement: String,
}

fn rule(name: &'static str, value: f64, ok: bool, requirement: impl Into<String>) -> Rule {
    Rule {
        name,
        value,
        ok: ok && value.is_finite(),
        requirement: requirement.into(),
    }
}

fn positive(name: &'static str, value: f64) -> Rule {
    rule(name, value, value > 0.0, "must be > 0")
}

fn non_negative(name: &'static str, value: f64) -> Rule {
    rule(name, value, value >= 0.0, "must be ≥ 0")
}

fn in_closed(name: &'static str, value: f64, lo: f64, hi: f64) -> Rule {
    rule(
        name,
        value,
        (lo..=hi).contains(&value),
        format!("must be in [{lo}, {hi}]"),
    )
}

impl ControllerParams {
    /// The rules of the parameters that `part` reads, in the order they are checked.
    pub fn rules(&self, part: Part) -> Vec<Rule> {
        let p = self;
        match part {
            Part::Common => {
                let mut r = vec![
                    rule(
                        "controller",
                        f64::from(p.controller),
                        p.kind().is_some(),
                        "must be 1, 2, 3, 4 or 5",
                    ),
                    rule(
                        "v_cruise",
                        p.v_cruise,
                        p.v_cruise > 0.0 && p.v_cruise <= 100.0,
                        "must be in (0, 100] m/s",
                    ),
                    rule(
                        "mu_est",
                        p.mu_est,
                        p.mu_est > 0.0 && p.mu_est <= 2.0,
                        "must be in (0, 2]",
                    ),
                    rule("m_nom", p.m_nom, p.m_nom > 0.0, "must be > 0 kg"),
                ];
                for (n, v) in [
                    ("lf", p.lf),
                    ("lr", p.lr),
                    ("h_g", p.h_g),
                    ("track", p.track),
                ] {
                    r.push(rule(n, v, v > 0.0 && v < 10.0, "must be in (0, 10) m"));
                }
                for (n, v) in [("Cf0", p.cf0), ("Cr0", p.cr0)] {
                    r.push(rule(n, v, v > 0.0, "must be > 0 N/rad"));
                }
                r.push(in_closed("t_preview", p.t_preview, 0.0, 5.0));
                for (n, v) in [
                    ("S_delta", p.s_delta),
                    ("sf_v", p.sf_v),
                    ("sf_ax", p.sf_ax),
                    ("drive_share", p.drive_share),
                ] {
                    r.push(rule(n, v, v > 0.0 && v <= 1.0, "must be in (0, 1]"));
                }
                r.push(rule(
                    "delta_max",
                    p.delta_max,
                    p.delta_max > 0.0 && p.delta_max < 1.5,
                    "must be in (0, 1.5) rad",
                ));
                r.push(rule("ax_max", p.ax_max, p.ax_max > 0.0, "must be > 0 m/s²"));
                r.push(non_negative("profile_smoothing", p.profile_smoothing));
                r.push(rule("Fx_max", p.fx_max, p.fx_max >= 0.0, "must be ≥ 0 N"));
                r.push(rule("Fx_min", p.fx_min, p.fx_min <= 0.0, "must be ≤ 0 N"));
                for (n, v) in [
                    ("xi", p.xi),
                    ("int_max", p.int_max),
                    ("eta", p.eta),
                    ("k_s", p.k_s),
                ] {
                    r.push(non_negative(n, v));
                }
                r.push(rule(
                    "k_s",
                    p.k_s,
                    p.k_s > 0.0 || p.eta > 0.0,
                    "must be > 0 when eta = 0 (eq. 45: no reaching term otherwise)",
                ));
                r.push(positive("phi", p.phi));
                r
            }
            Part::SpeedRange => vec![
                rule(
                    "vx_min",
                    p.vx_min,
                    p.vx_min > 0.0,
                    "must be > 0 m/s (1/vx is a scheduling variable)",
                ),
                rule(
                    "vx_max",
                    p.vx_max,
                    p.vx_max > p.vx_min,
                    format!("must be > vx_min = {}", p.vx_min),
                ),
            ],
            Part::LmiSynthesis => {
                let synthesis = SynthesisOptions {
                    gamma_factor: p.gamma_factor,
                    ..SynthesisOptions::default()
                };
                let gamma = synthesis.check_gamma_factor();
                vec![
                    rule(
                        "C_unc",
                        p.c_unc,
                        (0.0..1.0).contains(&p.c_unc),
                        "must be in [0, 1)",
                    ),
                    rule(
                        "gamma_factor",
                        p.gamma_factor,
                        gamma.is_ok(),
                        gamma.err().unwrap_or_default(),
                    ),
                ]
            }
            Part::RobustBox => {
                let mut r = Vec::new();
                for (n, v) in [("m_min", p.m_min), ("m_max", p.m_max)] {
                    r.push(rule(n, v, v > 0.0, "must be > 0 kg"));
                }
                for (n, v) in [("Iz_min", p.iz_min), ("Iz_max", p.iz_max)] {
                    r.push(rule(n, v, v > 0.0, "must be > 0 kg·m²"));
                }
                r.push(rule(
                    "m_min",
                    p.m_min,
                    p.m_min <= p.m_max,
                    format!("must be ≤ m_max = {}", p.m_max),
                ));
                r.push(rule(
                    "Iz_min",
                    p.iz_min,
                    p.iz_min <= p.iz_max,
                    format!("must be ≤ Iz_max = {}", p.iz_max),
                ));
                r
            }
            Part::NominalInertia => {
                vec![rule(
                    "Iz_nom",
                    p.iz_nom,
                    p.iz_nom > 0.0,
                    "must be > 0 kg·m²",
                )]
            }
            Part::RbfSmc => {
                let mut r = Vec::new();
                for (n, v) in [("m_min", p.m_min), ("m_max", p.m_max)] {
                    r.push(rule(
                        n,
                        v,
                        v > 0.0,
                        "must be > 0 kg (the τ̂ band, errata 19)",
                    ));
                }
                for (n, v) in [("sigma_w", p.sigma_w), ("sigma_m", p.sigma_m)] {
                    r.push(non_negative(n, v));
                }
                for (n, v) in [
                    ("rbf_step_e", p.rbf_step_e),
                    ("rbf_step_i", p.rbf_step_i),
                    ("rbf_width", p.rbf_width),
                ] {
                    r.push(positive(n, v));
                }
                for (n, v) in [
                    ("dead_zone", p.dead_zone),
                    ("leakage", p.leakage),
                    ("w_max", p.w_max),
                ] {
                    r.push(non_negative(n, v));
                }
                r
            }
            Part::ExpReaching => vec![rule(
                "smc2_literal",
                f64::from(u8::from(p.smc2_literal)),
                true,
                "",
            )],
            Part::Lqr => {
                let mut r = Vec::new();
                for (n, v) in [("lqr_q_ey", p.lqr_q_ey), ("lqr_q_epsi", p.lqr_q_epsi)] {
                    r.push(rule(
                        n,
                        v,
                        v > 0.0,
                        "must be > 0 (the LQR needs e_y and Δψ weighted to be detectable)",
                    ));
                }
                r.push(non_negative("lqr_q_vy", p.lqr_q_vy));
                r.push(non_negative("lqr_q_r", p.lqr_q_r));
                r.push(positive("lqr_r", p.lqr_r));
                r
            }
            Part::Stanley => vec![
                rule(
                    "k_stanley",
                    p.k_stanley,
                    p.k_stanley > 0.0,
                    "must be > 0 (the only feedback of e_y)",
                ),
                rule(
                    "k_soft",
                    p.k_soft,
                    p.k_soft > 0.0,
                    "must be > 0 (k_soft + |vx| divides the cross-track term)",
                ),
                non_negative("k_yaw", p.k_yaw),
            ],
            Part::LateralDesign => vec![rule(
                "lateral_design",
                f64::from(p.lateral_design),
                matches!(p.lateral_design, 1 | 2),
                "must be 1 (the paper's LMI design) or 2 (actuator-aware)",
            )],
            // The lane choice is not a field of `ControllerParams` (a String beside `path` in the
            // FMU's setup); the OpenDRIVE reader checks it against the file (`path::xodr`).
            Part::Path => vec![
                rule(
                    "road_id",
                    0.0,
                    true,
                    "a road of the OpenDRIVE file ('' = the first road outside junctions)",
                ),
                rule(
                    "lane_id",
                    0.0,
                    true,
                    "a lane of that road (0 = the outermost driving lane on the traffic side)",
                ),
                // Also beside `path`: what the FMU does past the path's end (its table checks
                // the range [1, 2]).
                rule(
                    "path_end_mode",
                    0.0,
                    true,
                    "1 = brake to a stop on the end tangent, 2 = fmi2Discard",
                ),
            ],
            Part::LqrChoice => vec![rule(
                "lqr_actuator",
                f64::from(u8::from(p.lqr_actuator)),
                true,
                "",
            )],
            Part::ActuatorAware => {
                let mut r = vec![
                    in_closed("aware_vx_min", p.aware_vx_min, 0.5, 79.5),
                    in_closed("aware_vx_max", p.aware_vx_max, 1.0, 80.0),
                    rule(
                        "aware_vx_max",
                        p.aware_vx_max,
                        p.aware_vx_max > p.aware_vx_min,
                        format!("must be > aware_vx_min = {}", p.aware_vx_min),
                    ),
                ];
                for (n, v, lo, hi) in [
                    ("aware_gamma_factor", p.aware_gamma_factor, 1.01, 20.0),
                    ("aware_tol_ey", p.aware_tol_ey, 1e-4, 10.0),
                    ("aware_tol_epsi", p.aware_tol_epsi, 1e-5, 1.0),
                    ("aware_tol_delta", p.aware_tol_delta, 1e-4, 1.0),
                    ("aware_tol_tint", p.aware_tol_tint, 0.01, 100.0),
                    ("adapt_min", p.adapt_min, 0.01, 1.0),
                    ("adapt_max", p.adapt_max, 1.0, 10.0),
                    ("adapt_t_forget", p.adapt_t_forget, 0.1, 1000.0),
                    ("adapt_alpha_min", p.adapt_alpha_min, 0.0, 0.5),
                    ("sample_time", p.sample_time, 1e-4, 1.0),
                ] {
                    r.push(in_closed(n, v, lo, hi));
                }
                for (n, v) in [
                    ("adapt_stiffness", p.adapt_stiffness),
                    ("ff_inverse", p.ff_inverse),
                ] {
                    r.push(rule(n, f64::from(u8::from(v)), true, ""));
                }
                r
            }
            Part::SteeringActuator => vec![
                in_closed("steer_tau", p.steer_tau, 0.001, 2.0),
                in_closed("steer_delay", p.steer_delay, 0.0, 1.0),
                in_closed("steer_rate_max", p.steer_rate_max, 0.01, 10.0),
            ],
            Part::Mpc => {
                let values = [
                    p.mpc_q_ey,
                    p.mpc_q_epsi,
                    p.mpc_r,
                    p.mpc_r_rate,
                    p.mpc_horizon,
                    p.mpc_dt,
                    p.mpc_max_iter,
                    p.mpc_time_limit,
                ];
                let mut r: Vec<Rule> = MPC_RANGES
                    .into_iter()
                    .zip(values)
                    .map(|((n, lo, hi), v)| in_closed(n, v, lo, hi))
                    .collect();
                for (n, v) in [
                    ("mpc_horizon", p.mpc_horizon),
                    ("mpc_max_iter", p.mpc_max_iter),
                ] {
                    r.push(rule(n, v, v.fract() == 0.0, "must be a whole number"));
                }
                r.push(rule(
                    "mpc_qp_solver",
                    f64::from(p.mpc_qp_solver),
                    matches!(p.mpc_qp_solver, 1 | 2),
                    "must be 1 (clarabel) or 2 (the native dense QP solver)",
                ));
                r
            }
        }
    }

    /// Check the parameters the selected controller reads (the rules of its
    /// [`ControllerParams::parts`]); the first violation is returned with the value seen.
    /// Parameters the controller does not read are not checked.
    pub fn validate(&self) -> Result<(), ParamError> {
        if self.kind().is_none() {
            return Err(ParamError {
                name: "controller",
                value: f64::from(self.controller),
                requirement: "must be 1, 2, 3, 4 or 5".into(),
            });
        }
        self.validate_parts(&self.parts())
    }

    /// Check the rules of `parts` (whatever the controller); the first violation is returned.
    pub fn validate_parts(&self, parts: &[Part]) -> Result<(), ParamError> {
        for &part in parts {
            if let Some(r) = self.rules(part).into_iter().find(|r| !r.ok) {
                return Err(ParamError {
                    name: r.name,
                    value: r.value,
                    requirement: r.requirement,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
