//! Placeholder, filled below.
use super::{DesignModel, SynthesisError, SynthesisOptions, SynthesisResult};

pub(crate) fn solve_theorem1(
    _model: &DesignModel,
    _opts: &SynthesisOptions,
) -> Result<SynthesisResult, SynthesisError> {
    Err(SynthesisError::Infeasible { formulation: "PaperTheorem1".into(), detail: "todo".into() })
}
