//! Which controller reads which parameters: the [`Part`]s of a controller, each with its own
//! parameters (their rules are in `validate.rs`), the parts of each controller
//! ([`ControllerKind::parts`]) and the parts of a selection ([`ControllerParams::parts`]: the
//! controller's, and whatever other selection parameters add).
//!
//! A new parameter is read by a part: an existing one, or a new [`Part`] (listed in
//! [`Part::ALL`], its rules in [`ControllerParams::rules`]) that a controller includes
//! ([`ControllerKind::parts`]) or that a selection parameter adds ([`ControllerParams::parts`]).
//! It is then validated exactly when the selection reads it, and reported as ignored otherwise.

use super::{ControllerKind, ControllerParams};

/// A part of a controller and the parameters it reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Part {
    /// Every controller: `controller`; the speed profile (eq. 51–57: `v_cruise`, `mu_est`,
    /// `sf_v`, `sf_ax`, `drive_share`, `ax_max`, `profile_smoothing`); the feedforward and the
    /// steering limits (eq. 5–9, 37–39: `m_nom`, `lf`, `lr`, `Cf0`, `Cr0`, `t_preview`,
    /// `S_delta`, `delta_max`, `h_g`, `track`); the sliding surface, reaching law and force
    /// bounds both longitudinal laws share (eq. 44–45, 58: `xi`, `int_max`, `eta`, `k_s`, `phi`,
    /// `Fx_max`, `Fx_min`).
    Common,
    /// The speed range of the scheduled designs (eq. 18; LMI and LQR): `vx_min`, `vx_max`.
    SpeedRange,
    /// The LMI synthesis (controllers 1, 2): `C_unc`, `gamma_factor`.
    LmiSynthesis,
    /// The robust mass and inertia box of controller 1's synthesis (eq. 15–16): `m_min`,
    /// `m_max`, `Iz_min`, `Iz_max`.
    RobustBox,
    /// The nominal yaw inertia of controller 2's synthesis and of the LQR: `Iz_nom`.
    NominalInertia,
    /// The RBF-NN adaptive SMC (eq. 40–50; controllers 1, 3, 4): `sigma_w`, `sigma_m`,
    /// `rbf_step_e`, `rbf_step_i`, `rbf_width`, `dead_zone`, `leakage`, `w_max`, and `m_min`,
    /// `m_max` for the projection band of τ̂ (errata 19).
    RbfSmc,
    /// Controller 2's exponential-reaching SMC (eq. 58): `smc2_literal`.
    ExpReaching,
    /// The LQR (controller 3): `lqr_q_ey`, `lqr_q_epsi`, `lqr_q_vy`, `lqr_q_r`, `lqr_r`.
    Lqr,
    /// The Stanley law (controller 4): `k_stanley`, `k_soft`, `k_yaw`.
    Stanley,
    /// The steering actuator the controller is told about (`steer_tau`, `steer_delay`,
    /// `steer_rate_max`): for designs that model the actuator (the MPC, controller 5; the
    /// actuator-aware designs when selected; the paper's LMI check uses its own actuator model,
    /// [`crate::lmi::ActuatorModel`]).
    SteeringActuator,
    /// The choice of lateral design of controllers 1 and 2: `lateral_design`.
    LateralDesign,
    /// The choice of LQR (controller 3): `lqr_actuator`.
    LqrChoice,
    /// The lane followed when `path` is an OpenDRIVE file (every controller): `road_id`,
    /// `lane_id`; and what the FMU does past the path's end, `path_end_mode`. Their values are the FMU's (beside `path`, not fields of
    /// [`ControllerParams`]); the reader checks them against the file.
    Path,
    /// The actuator-aware design ([`crate::aware`], [`crate::lateral::aware`]; controllers 1 and
    /// 2 with `lateral_design = 2`, and its tolerances, speed range and sample time for
    /// controller 3 with `lqr_actuator`): `aware_*`, `adapt_*`, `ff_inverse`, `sample_time`.
    ActuatorAware,
    /// The MPC (controller 5, [`crate::lateral::mpc`]): `mpc_q_ey`, `mpc_q_epsi`, `mpc_r`,
    /// `mpc_r_rate`, `mpc_horizon`, `mpc_dt`, `mpc_max_iter`, `mpc_time_limit`, `mpc_qp_solver`.
    Mpc,
}

impl Part {
    /// Every part.
    pub const ALL: [Part; 15] = [
        Part::Common,
        Part::SpeedRange,
        Part::LmiSynthesis,
        Part::RobustBox,
        Part::NominalInertia,
        Part::RbfSmc,
        Part::ExpReaching,
        Part::Lqr,
        Part::Stanley,
        Part::SteeringActuator,
        Part::LateralDesign,
        Part::LqrChoice,
        Part::ActuatorAware,
        Part::Mpc,
        Part::Path,
    ];
}

impl ControllerKind {
    /// Every controller, in the order of the `controller` parameter.
    pub const ALL: [ControllerKind; 5] = [
        ControllerKind::Integrated,
        ControllerKind::Comparison,
        ControllerKind::Lqr,
        ControllerKind::Stanley,
        ControllerKind::Mpc,
    ];

    /// The `controller` parameter of this kind.
    pub fn index(self) -> i32 {
        self as i32
    }

    /// The parts this controller consists of, in the order their parameters are checked.
    pub fn parts(self) -> &'static [Part] {
        use Part::*;
        match self {
            ControllerKind::Integrated => &[
                Common,
                Path,
                SpeedRange,
                LmiSynthesis,
                RobustBox,
                RbfSmc,
                LateralDesign,
            ],
            ControllerKind::Comparison => &[
                Common,
                Path,
                SpeedRange,
                LmiSynthesis,
                NominalInertia,
                ExpReaching,
                LateralDesign,
            ],
            ControllerKind::Lqr => &[
                Common,
                Path,
                SpeedRange,
                NominalInertia,
                Lqr,
                RbfSmc,
                LqrChoice,
            ],
            ControllerKind::Stanley => &[Common, Path, Stanley, RbfSmc],
            ControllerKind::Mpc => &[
                Common,
                Path,
                SpeedRange,
                NominalInertia,
                SteeringActuator,
                Mpc,
                RbfSmc,
            ],
        }
    }
}

impl ControllerKind {
    /// Whether this controller, with the other selection parameters at their defaults, reads
    /// the `ControllerParams` field named `name` (FMU name) ([`ControllerParams::reads`]).
    pub fn uses(self, name: &str) -> bool {
        ControllerParams {
            controller: self.index(),
            ..ControllerParams::default()
        }
        .reads(name)
    }
}

impl ControllerParams {
    /// The parts of the selected controller, in the order their parameters are checked: those
    /// of `controller` ([`ControllerKind::parts`]); none for an invalid `controller`. A
    /// selection parameter that adds a part (e.g. a choice of lateral design) adds it here, so
    /// that the part's parameters are checked only when it is selected.
    pub fn parts(&self) -> Vec<Part> {
        let Some(kind) = self.kind() else {
            return Vec::new();
        };
        let mut parts = kind.parts().to_vec();
        let aware = match kind {
            ControllerKind::Integrated | ControllerKind::Comparison => self.lateral_design == 2,
            ControllerKind::Lqr => self.lqr_actuator,
            ControllerKind::Stanley | ControllerKind::Mpc => false,
        };
        if aware {
            parts.extend([Part::ActuatorAware, Part::SteeringActuator]);
        }
        parts
    }

    /// Whether the selected controller reads the field named `name` (FMU name): whether one of
    /// its [`ControllerParams::parts`] has a rule for it.
    pub fn reads(&self, name: &str) -> bool {
        self.parts()
            .into_iter()
            .any(|part| self.rules(part).iter().any(|r| r.name == name))
    }

    /// The FMU names of every field, in the order of [`Part::ALL`] and of their rules, each
    /// once.
    pub fn parameter_names() -> Vec<&'static str> {
        let d = ControllerParams::default();
        let mut names: Vec<&'static str> = Vec::new();
        for part in Part::ALL {
            for r in d.rules(part) {
                if !names.contains(&r.name) {
                    names.push(r.name);
                }
            }
        }
        names
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_is_read_by_some_part() {
        // `{:#?}` lists one field per line: each must have a rule under its FMU name. The path
        // part's parameters are not fields (they sit beside `path` in the FMU's setup).
        let beside: Vec<&str> = ControllerParams::default()
            .rules(Part::Path)
            .iter()
            .map(|r| r.name)
            .collect();
        assert_eq!(beside, ["road_id", "lane_id", "path_end_mode"]);
        let names: Vec<&str> = ControllerParams::parameter_names()
            .into_iter()
            .filter(|n| !beside.contains(n))
            .collect();
        let fields: Vec<String> = format!("{:#?}", ControllerParams::default())
            .lines()
            .filter_map(|l| l.trim().split_once(": ").map(|(f, _)| f.to_string()))
            .collect();
        let norm = |s: &str| s.replace('_', "").to_lowercase();
        assert_eq!(names.len(), fields.len(), "{names:?} vs {fields:?}");
        for f in &fields {
            assert!(
                names.iter().any(|n| norm(n) == norm(f)),
                "field {f} has no rule"
            );
        }
    }

    #[test]
    fn who_reads_what() {
        use ControllerKind::*;
        let users = |name: &str| -> Vec<i32> {
            ControllerKind::ALL
                .into_iter()
                .filter(|k| k.uses(name))
                .map(ControllerKind::index)
                .collect()
        };
        assert_eq!(users("v_cruise"), [1, 2, 3, 4, 5]);
        assert_eq!(users("m_min"), [1, 3, 4, 5], "the τ̂ band of the RBF-SMC");
        assert_eq!(users("Iz_min"), [1]);
        assert_eq!(users("Iz_nom"), [2, 3, 5]);
        assert_eq!(users("vx_max"), [1, 2, 3, 5]);
        assert_eq!(users("gamma_factor"), [1, 2]);
        assert_eq!(users("smc2_literal"), [2]);
        assert_eq!(users("sigma_w"), [1, 3, 4, 5]);
        assert_eq!(users("lqr_r"), [3]);
        assert_eq!(users("k_soft"), [4]);
        // The default design of 1, 2 (lateral_design = 2) and 3 (lqr_actuator) models the
        // actuator, as the MPC does.
        assert_eq!(users("steer_tau"), [1, 2, 3, 5]);
        assert_eq!(users("aware_tol_ey"), [1, 2, 3]);
        assert_eq!(users("mpc_horizon"), [5]);
        assert_eq!(users("mpc_qp_solver"), [5]);
        assert_eq!(users("road_id"), [1, 2, 3, 4, 5]);
        assert_eq!(users("lane_id"), [1, 2, 3, 4, 5]);
        assert!(!Integrated.uses("no_such_parameter"));
        for k in ControllerKind::ALL {
            assert_eq!(ControllerKind::from_index(k.index()), Some(k));
        }
    }

    #[test]
    fn a_selection_reads_the_parts_of_its_controller() {
        for k in ControllerKind::ALL {
            let paper = ControllerParams {
                controller: k.index(),
                lateral_design: 1,
                lqr_actuator: false,
                ..ControllerParams::default()
            };
            assert_eq!(paper.parts(), k.parts(), "{k:?}");
            // The defaults select the actuator-aware designs of 1, 2 and 3.
            let default = ControllerParams {
                controller: k.index(),
                ..ControllerParams::default()
            };
            let mut expected = k.parts().to_vec();
            if k.index() <= 3 {
                expected.extend([Part::ActuatorAware, Part::SteeringActuator]);
            }
            assert_eq!(default.parts(), expected, "{k:?}");
        }
        let invalid = ControllerParams {
            controller: 9,
            ..ControllerParams::default()
        };
        assert!(invalid.parts().is_empty() && !invalid.reads("v_cruise"));
    }
}
