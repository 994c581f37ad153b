//! PathController's variables declared after the parameter table: the MPC's outputs (controller
//! 5) and what the actuator-aware design (`lateral_design = 2`, docs/controller.md §7) certifies
//! and estimates. They were added after the table, so they take the value references after its
//! last parameter and every earlier value reference stays. [`LateVar`] names the fixed ones;
//! the aware vertex gains follow them ([`aware_gain_vr`]).

use model_description::Variable;

use crate::declaration::PARAMETERS;

model_description::variables! {
    /// Handles of the late variables; the discriminant is the offset after the last parameter.
    pub enum LateVar {
        MpcFallbacks, MpcIterations,
        AwareBackoff, AwareQMinEig, AwareSampledMaxRadius,
        AwareCertTauMin, AwareCertTauMax, AwareCertDelayMin, AwareCertDelayMax, AwareCoverageRadius,
        AwareIntEy, CfHat, CrHat, CfHatYaw, CrHatYaw, KUsHat, StiffnessOutsideBox, SampleTimeMismatch,
        SynthesisReused,
    }
}

/// States of the actuator-aware feedback, in the order of its gains (docs/controller.md §7).
pub const AWARE_STATES: [&str; 7] = ["int_ey", "ey", "epsi", "vy", "r", "p", "delta"];

/// Value reference of a late variable.
pub fn late_vr(v: LateVar) -> u32 {
    PARAMETERS[1].first_vr() + PARAMETERS[1].params().len() as u32 + v.vr()
}

/// Value reference of the actuator-aware gain of `vertex` (0–2, speed-triangle order) on state
/// `state` (index into [`AWARE_STATES`]).
pub fn aware_gain_vr(vertex: usize, state: usize) -> u32 {
    late_vr(LateVar::SynthesisReused) + 1 + (AWARE_STATES.len() * vertex + state) as u32
}

const ONLY_AWARE: &str = "lateral_design = 2, controllers 1 and 2";

fn declare(v: LateVar) -> Variable {
    use LateVar::*;
    let cert = |name: &str, unit: &'static str, what: &str| {
        Variable::calculated(name, unit, &format!("{what} ({ONLY_AWARE}; 0 otherwise)"))
    };
    match v {
        MpcFallbacks => Variable::output(
            "mpc_fallbacks",
            "1",
            "MPC (controller 5): samples so far whose QP failed (status other than Solved/AlmostSolved, budget exhausted, non-finite) and which used the fallback command; 0 for controllers 1-4",
        ),
        MpcIterations => Variable::output(
            "mpc_iterations",
            "1",
            "MPC (controller 5): interior-point iterations of this sample's QP; 0 for controllers 1-4",
        ),
        AwareBackoff => cert(
            "aware_backoff",
            "1",
            "Rung of the back-off ladder the verification accepted: gamma = aware_gamma_factor * aware_backoff * gamma* (1 = the first rung)",
        ),
        AwareQMinEig => cert(
            "aware_q_min_eig",
            "1",
            "Smallest eigenvalue of the common Lyapunov matrix Q in scaled units (a posteriori check, must be > 0)",
        ),
        AwareSampledMaxRadius => cert(
            "aware_sampled_max_radius",
            "1",
            "Largest spectral radius of the exact sampled closed loop with the told actuator over the frozen parameter grid (must be < 1)",
        ),
        AwareCertTauMin => cert(
            "aware_cert_tau_min",
            "s",
            "Smallest steering lag of the actuator box the sampled closed loop was verified for (the told steer_tau lies inside)",
        ),
        AwareCertTauMax => cert(
            "aware_cert_tau_max",
            "s",
            "Largest steering lag of the verified actuator box",
        ),
        AwareCertDelayMin => cert(
            "aware_cert_delay_min",
            "s",
            "Smallest steering dead time of the verified actuator box",
        ),
        AwareCertDelayMax => cert(
            "aware_cert_delay_max",
            "s",
            "Largest steering dead time of the verified actuator box",
        ),
        AwareCoverageRadius => cert(
            "aware_coverage_radius",
            "1",
            "Largest spectral radius of the sampled closed loop inside the verified actuator box (< 1)",
        ),
        AwareIntEy => Variable::output(
            "aware_int_ey",
            "m.s",
            "Integral of e_y of the actuator-aware law (frozen while the command saturates or |e_y| > 2 aware_tol_ey); 0 for the other laws",
        ),
        CfHat => Variable::output(
            "Cf_hat",
            "N/rad",
            "Front axle cornering stiffness the actuator-aware feedforward uses: the online estimate of C_f/m (lateral equation) times m_nom, or Cf0 with adapt_stiffness = false; 0 for the other laws",
        ),
        CrHat => Variable::output(
            "Cr_hat",
            "N/rad",
            "Rear axle cornering stiffness in use, C_r/m (lateral equation) times m_nom; 0 for the other laws",
        ),
        CfHatYaw => Variable::output(
            "Cf_hat_yaw",
            "N/rad",
            "Front axle cornering stiffness in use from the yaw equation, C_f/Iz times Iz_nom; 0 for the other laws",
        ),
        CrHatYaw => Variable::output(
            "Cr_hat_yaw",
            "N/rad",
            "Rear axle cornering stiffness in use from the yaw equation, C_r/Iz times Iz_nom; 0 for the other laws",
        ),
        KUsHat => Variable::output(
            "K_us_hat",
            "rad.s2/m",
            "Understeer gradient of the stiffness in use (errata 1); 0 for the other laws",
        ),
        StiffnessOutsideBox => Variable::output_boolean(
            "stiffness_outside_box",
            "The stiffness estimate lies outside the box the feedback is certified for: the plant looks outside the certificate (a warning is logged the first time)",
        ),
        SynthesisReused => Variable::calculated(
            "synthesis_reused",
            "1",
            "1 when the gains come from an earlier verified synthesis of this process with bit-identical design inputs (reuse_synthesis; synthesis_time is then that synthesis' time), 0 when they were solved here",
        ),
        SampleTimeMismatch => Variable::output_boolean(
            "sample_time_mismatch",
            "The communication step differs from sample_time, the step the actuator-aware design is certified for (a warning is logged the first time)",
        ),
    }
}

/// Every late variable with its value reference, in value-reference order.
pub fn variables() -> impl Iterator<Item = Variable> {
    let fixed = LateVar::ALL.iter().map(|&v| {
        let mut var = declare(v);
        var.value_reference = late_vr(v);
        var
    });
    let gains = (0..3).flat_map(|i| {
        (0..AWARE_STATES.len()).map(move |j| {
            let mut var = Variable::calculated(
                &format!("aware_K{}_{}", i + 1, AWARE_STATES[j]),
                "1",
                &format!(
                    "Actuator-aware vertex gain K{} (speed-triangle vertex {}) on {} (docs/controller.md section 7; {ONLY_AWARE}; 0 otherwise)",
                    i + 1,
                    i + 1,
                    AWARE_STATES[j]
                ),
            );
            var.value_reference = aware_gain_vr(i, j);
            var
        })
    });
    fixed.chain(gains)
}
