//! The paper's Theorem 1 (eq. 28) as printed is infeasible for its own uncertainty set
//! (errata 10): the synthesis reports `Infeasible` with a message, never gains or a panic.

use control::lmi::{DesignModel, Formulation, SynthesisError, SynthesisOptions, synthesize};

#[test]
fn printed_theorem1_reports_infeasible() {
    let opts = SynthesisOptions {
        formulation: Formulation::PaperTheorem1,
        ..Default::default()
    };
    match synthesize(&DesignModel::default(), &opts) {
        Err(e @ SynthesisError::Infeasible { .. }) => {
            let msg = e.to_string();
            assert!(msg.contains("eq. (28)"), "{msg}");
            assert!(msg.contains("any γ"), "{msg}");
            assert!(msg.contains("VertexExact"), "{msg}");
        }
        other => panic!("expected Infeasible, got {other:?}"),
    }
}

#[test]
fn vertex_exact_is_feasible_on_the_same_uncertainty_set() {
    // The contrast that makes the point: same model, the exact formulation solves.
    let r = synthesize(&DesignModel::default(), &SynthesisOptions::default());
    assert!(r.is_ok(), "{:?}", r.err());
}
