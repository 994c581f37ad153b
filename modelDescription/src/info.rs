//! The whole static interface of one FMU: identity, capabilities, experiment, variables.

use crate::units;
use crate::variable::{Causality, Initial, Start, Variability, Variable};
use std::fmt;

/// `DefaultExperiment` element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time [s].
    pub start_time: f64,
    /// Stop time [s].
    pub stop_time: f64,
    /// Relative tolerance (for masters that use it).
    pub tolerance: f64,
    /// Suggested communication step size [s].
    pub step_size: f64,
}

/// A log category declared in `LogCategories` and accepted by `fmi2SetDebugLogging`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogCategory {
    /// Category name.
    pub name: &'static str,
    /// What is logged under it.
    pub description: &'static str,
}

/// The static interface of one FMU.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    /// `modelName`.
    pub model_name: &'static str,
    /// `modelIdentifier` (= binary and `.fmu` file stem).
    pub model_identifier: &'static str,
    /// One-sentence description.
    pub description: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// Log categories.
    pub log_categories: Vec<LogCategory>,
    /// Default experiment.
    pub default_experiment: DefaultExperiment,
    /// Variables in value-reference order (`variables[i].value_reference == i`).
    pub variables: Vec<Variable>,
}

/// Why a declaration is not a valid FMI 2.0 interface.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfoError(pub String);

impl fmt::Display for ModelInfoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid FMU declaration: {}", self.0)
    }
}

impl std::error::Error for ModelInfoError {}

impl ModelInfo {
    /// Builds the interface from handles: `declare(handle)` gives each handle's variable, and
    /// the value reference is set to the handle's index.
    // The identity fields are plain data of the `fmiModelDescription` element; a builder would
    // only rename them.
    #[allow(clippy::too_many_arguments)]
    pub fn from_handles<H: Copy>(
        model_name: &'static str,
        model_identifier: &'static str,
        description: &'static str,
        version: &'static str,
        log_categories: Vec<LogCategory>,
        default_experiment: DefaultExperiment,
        handles: &[H],
        declare: impl Fn(H) -> Variable,
    ) -> Result<Self, ModelInfoError> {
        let variables = handles
            .iter()
            .enumerate()
            .map(|(i, &h)| {
                let mut v = declare(h);
                v.value_reference = i as u32;
                v
            })
            .collect();
        Self::new(
            model_name,
            model_identifier,
            description,
            version,
            log_categories,
            default_experiment,
            variables,
        )
    }

    /// Builds the interface from variables whose value references are already set (e.g. from
    /// [`ParamTable::variables`](crate::param_table::ParamTable::variables)); they must equal
    /// each variable's index, as [`ModelInfo::validate`] checks.
    // As `from_handles`: the identity fields are plain data.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        model_name: &'static str,
        model_identifier: &'static str,
        description: &'static str,
        version: &'static str,
        log_categories: Vec<LogCategory>,
        default_experiment: DefaultExperiment,
        variables: Vec<Variable>,
    ) -> Result<Self, ModelInfoError> {
        let info = ModelInfo {
            model_name,
            model_identifier,
            description,
            version,
            log_categories,
            default_experiment,
            variables,
        };
        info.validate()?;
        Ok(info)
    }

    /// Checks the FMI 2.0 rules pathfmu relies on (section 2.2.7): unique names, value
    /// reference = index, start values where required and of the declared type, no `initial`
    /// on inputs, known units, consistent ranges.
    pub fn validate(&self) -> Result<(), ModelInfoError> {
        let err = |v: &Variable, what: &str| {
            Err(ModelInfoError(format!("variable '{}': {what}", v.name)))
        };
        let mut names = std::collections::HashSet::new();
        for (i, v) in self.variables.iter().enumerate() {
            if !names.insert(v.name.as_str()) {
                return err(v, "duplicate name");
            }
            if v.value_reference != i as u32 {
                return err(v, "value reference must equal the declaration index");
            }
            if v.description.trim().is_empty() {
                return err(v, "missing description");
            }
            if let Some(s) = &v.start {
                if s.scalar_type() != v.scalar_type {
                    return err(v, "start value of the wrong type");
                }
                if let Start::Real(x) = s {
                    if !x.is_finite() {
                        return err(v, "start value not finite");
                    }
                    if !v.in_range(*x) {
                        return err(v, "start value outside [min, max]");
                    }
                }
                if let Start::Integer(x) = s
                    && !v.in_range(f64::from(*x))
                {
                    return err(v, "start value outside [min, max]");
                }
            }
            let needs_start = matches!(v.causality, Causality::Input | Causality::Parameter)
                || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
            if needs_start && v.start.is_none() {
                return err(
                    v,
                    "inputs, parameters and exact/approx variables need a start value",
                );
            }
            if v.initial == Some(Initial::Calculated) && v.start.is_some() {
                return err(v, "initial=calculated must not have a start value");
            }
            if v.causality == Causality::Input && v.initial.is_some() {
                return err(v, "inputs must not declare 'initial'");
            }
            if v.variability == Variability::Continuous && v.scalar_type != crate::ScalarType::Real
            {
                return err(v, "only Real variables can be continuous");
            }
            if let Some(u) = v.unit
                && units::lookup(u).is_none()
            {
                return err(v, &format!("unit '{u}' missing from the unit table"));
            }
            if let (Some(lo), Some(hi)) = (v.min, v.max)
                && !matches!(
                    lo.partial_cmp(&hi),
                    Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
                )
            {
                return err(v, "min > max");
            }
        }
        for c in &self.log_categories {
            if c.name.is_empty() {
                return Err(ModelInfoError("empty log category name".into()));
            }
        }
        Ok(())
    }

    /// The variable with this value reference, if any.
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }

    /// The variable with this name, if any.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// 1-based indices (positions in `ModelVariables`) of the outputs.
    pub fn output_indices(&self) -> Vec<usize> {
        self.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| i + 1)
            .collect()
    }

    /// 1-based indices of the initial unknowns for Co-Simulation (FMI 2.0 section 2.2.8):
    /// outputs with initial approx/calculated and calculated parameters.
    pub fn initial_unknown_indices(&self) -> Vec<usize> {
        self.variables
            .iter()
            .enumerate()
            .filter(|(_, v)| {
                (v.causality == Causality::Output
                    && matches!(
                        v.initial,
                        Some(Initial::Approx | Initial::Calculated) | None
                    ))
                    || v.causality == Causality::CalculatedParameter
            })
            .map(|(i, _)| i + 1)
            .collect()
    }
}
