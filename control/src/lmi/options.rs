//! The synthesis options ([`SynthesisOptions`], with the weighting defaults discussed in the
//! module doc of [`crate::lmi`]), the LMI formulations and the actuator model of the check.

use super::SynthesisError;
use super::solve::SolveSettings;
use crate::model::error_model::NW;

/// Which LMI formulation to solve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Formulation {
    /// Exact vertex LMIs of errata 11 (4 speed vertices × up to 2⁴ parameter corners).
    #[default]
    VertexExact,
    /// The paper's Theorem 1, eq. (28) as printed with the minimal fixes of errata 9 (vertex
    /// index on H). Expected infeasible (errata 10).
    PaperTheorem1,
}

/// The FMU's `formulation` code: 1 = [`Formulation::VertexExact`], 2 =
/// [`Formulation::PaperTheorem1`].
impl From<Formulation> for i32 {
    fn from(f: Formulation) -> i32 {
        match f {
            Formulation::VertexExact => 1,
            Formulation::PaperTheorem1 => 2,
        }
    }
}

/// From the FMU's `formulation` code; the error names the codes.
impl TryFrom<i32> for Formulation {
    type Error = String;

    fn try_from(code: i32) -> Result<Self, String> {
        match code {
            1 => Ok(Formulation::VertexExact),
            2 => Ok(Formulation::PaperTheorem1),
            _ => Err(format!(
                "formulation = {code}: must be 1 (exact vertex LMIs) or 2 (Theorem 1 as printed)"
            )),
        }
    }
}

/// Which SDP solver the paper's design uses (the FMU's `lmi_solver`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LmiSolver {
    /// clarabel's interior-point method on PSD triangle cones (the design as first measured).
    #[default]
    Clarabel,
    /// The `sdp` crate's dense interior-point solver (the actuator-aware design's solver): the
    /// same LMIs, several times faster; γ* and gains agree with clarabel's to its tolerance.
    Native,
}

/// The FMU's `lmi_solver` code: 1 = [`LmiSolver::Clarabel`], 2 = [`LmiSolver::Native`].
impl From<LmiSolver> for i32 {
    fn from(s: LmiSolver) -> i32 {
        match s {
            LmiSolver::Clarabel => 1,
            LmiSolver::Native => 2,
        }
    }
}

/// From the FMU's `lmi_solver` code; the error names the codes.
impl TryFrom<i32> for LmiSolver {
    type Error = String;

    fn try_from(code: i32) -> Result<Self, String> {
        match code {
            1 => Ok(LmiSolver::Clarabel),
            2 => Ok(LmiSolver::Native),
            _ => Err(format!(
                "lmi_solver = {code}: must be 1 (clarabel) or 2 (the native dense SDP solver)"
            )),
        }
    }
}

/// Actuator model used by the verification (errata 14): first-order steering lag and dead time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorModel {
    /// Time constant of the first-order steering lag [s].
    pub lag_s: f64,
    /// Steering dead time [s] (first-order Padé in the check).
    pub delay_s: f64,
}

impl Default for ActuatorModel {
    /// The plant's steering actuator: 0.1 s lag, 0.05 s dead time.
    fn default() -> Self {
        Self {
            lag_s: 0.1,
            delay_s: 0.05,
        }
    }
}

/// Options of [`synthesize`].
#[derive(Debug, Clone, PartialEq)]
pub struct SynthesisOptions {
    /// LMI formulation.
    pub formulation: Formulation,
    /// f in γ = f·γ* for the gain-energy step (errata 12) [-]; the rule is
    /// [`SynthesisOptions::check_gamma_factor`].
    pub gamma_factor: f64,
    /// Maximum interior-point iterations per solve.
    pub max_iter: u32,
    /// Clarabel feasibility and gap tolerance.
    pub tol: f64,
    /// Strictness margin ε: the LMIs are solved as M ≼ −εI and Q ⪰ εI (scaled units).
    pub lmi_margin: f64,
    /// Verification tolerance: rebuilt LMIs must have max eigenvalue < −verify_tol.
    pub verify_tol: f64,
    /// Weights of e_y, Δψ, v_y in the performance output z (eq. 20, errata 12).
    pub z_weights: [f64; 3],
    /// Weight of δ_fb in z (control-effort output, errata 12); 0 drops it.
    pub u_weight: f64,
    /// Weights of the disturbance columns [w1, ρ, w2, w3, δ_ffw] (errata 12).
    pub w_weights: [f64; NW],
    /// Decay rate α ≥ 0: adds 2αQ to the Lyapunov block (all closed-loop poles Re λ < −α) [1/s].
    pub decay_rate: f64,
    /// The paper's assumption Nf = Nr (eq. 14): only corners with equal relative stiffness
    /// deviation (halves the LMIs). Off by default: front and rear vary independently.
    pub tie_stiffness: bool,
    /// Actuator model the verified closed loop must be stable with (errata 14); `None` skips it.
    pub actuator: Option<ActuatorModel>,
    /// Errata 14: if the step-2 gains are not stable with `actuator`, relax γ (f ← 1.25·f) and
    /// re-solve step 2, up to `max_gamma_factor`. Off: the first failure is an error.
    pub relax_for_actuator: bool,
    /// Upper limit of f for `relax_for_actuator` [-].
    pub max_gamma_factor: f64,
    /// Print clarabel's iteration log (keep off inside an FMU).
    pub verbose: bool,
    /// The SDP solver.
    pub solver: LmiSolver,
}

impl Default for SynthesisOptions {
    fn default() -> Self {
        Self {
            formulation: Formulation::VertexExact,
            gamma_factor: 2.5,
            max_iter: 200,
            tol: 1e-7,
            lmi_margin: 1e-7,
            verify_tol: 1e-10,
            z_weights: [1.0, 1.0, 0.1],
            u_weight: 1.0,
            w_weights: [1.0, 0.0, 1.0, 1.0, 0.0],
            decay_rate: 0.0,
            tie_stiffness: false,
            actuator: Some(ActuatorModel::default()),
            relax_for_actuator: true,
            max_gamma_factor: 20.0,
            verbose: false,
            solver: LmiSolver::Clarabel,
        }
    }
}

impl SynthesisOptions {
    pub(crate) fn validate(&self) -> Result<(), SynthesisError> {
        let bad = |m: String| Err(SynthesisError::InvalidParameters(m));
        if let Err(requirement) = self.check_gamma_factor() {
            return bad(format!(
                "gamma_factor = {} {requirement}",
                self.gamma_factor
            ));
        }
        if !(self.tol.is_finite() && self.tol > 0.0 && self.tol < 1e-2) {
            return bad(format!("tol = {} must be in (0, 1e-2)", self.tol));
        }
        if !(self.lmi_margin.is_finite() && self.lmi_margin > 0.0) {
            return bad(format!("lmi_margin = {} must be > 0", self.lmi_margin));
        }
        if !(self.verify_tol.is_finite() && self.verify_tol >= 0.0) {
            return bad(format!("verify_tol = {} must be ≥ 0", self.verify_tol));
        }
        if self.max_iter == 0 {
            return bad("max_iter = 0".into());
        }
        let ws = self
            .z_weights
            .iter()
            .chain(self.w_weights.iter())
            .chain([&self.u_weight]);
        if ws.clone().any(|w| !w.is_finite() || *w < 0.0) {
            return bad(format!(
                "weights must be finite and ≥ 0: z {:?}, u {}, w {:?}",
                self.z_weights, self.u_weight, self.w_weights
            ));
        }
        if !(self.decay_rate.is_finite() && self.decay_rate >= 0.0) {
            return bad(format!("decay_rate = {} must be ≥ 0", self.decay_rate));
        }
        let nonneg = |x: f64| x.is_finite() && x >= 0.0;
        if let Some(a) = self
            .actuator
            .filter(|a| !(nonneg(a.lag_s) && nonneg(a.delay_s)))
        {
            return bad(format!(
                "actuator lag {} s / dead time {} s must be ≥ 0",
                a.lag_s, a.delay_s
            ));
        }
        Ok(())
    }

    /// The one check of `gamma_factor` (used by the synthesis and by
    /// the controller's parameter check): f must be finite and > 1 (γ = f·γ* strictly above
    /// the optimum, where step 2 is strictly feasible), and with `relax_for_actuator` at most
    /// `max_gamma_factor`, the largest f the relaxation may reach. `Err` holds the requirement
    /// ("must be …") for the caller's message.
    pub fn check_gamma_factor(&self) -> Result<(), String> {
        let f = self.gamma_factor;
        let ok =
            f.is_finite() && f > 1.0 && (!self.relax_for_actuator || f <= self.max_gamma_factor);
        match (ok, self.relax_for_actuator) {
            (true, _) => Ok(()),
            (false, true) => Err(format!(
                "must be > 1 and ≤ max_gamma_factor = {} (γ = gamma_factor·γ*, errata 12)",
                self.max_gamma_factor
            )),
            (false, false) => Err("must be > 1 (γ = gamma_factor·γ*, errata 12)".into()),
        }
    }

    pub(crate) fn settings(&self) -> SolveSettings {
        SolveSettings {
            max_iter: self.max_iter,
            tol: self.tol,
            verbose: self.verbose,
            solver: self.solver,
        }
    }
}
