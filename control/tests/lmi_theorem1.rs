//! The paper's Theorem 1 (eq. 28) as printed is infeasible for its own uncertainty set
//! (errata 10): the synthesis reports `Infeasible` with a message, never gains or a panic.

use control::design::{self, DesignOptions};
use control::lmi::{Formulation, SynthesisError};
use control::{ControllerParams, DesignError};

#[test]
fn printed_theorem1_reports_infeasible() {
    // The FMU's `formulation = 2` on its default design of controller 1.
    let opts = DesignOptions {
        formulation: Formulation::PaperTheorem1,
        ..DesignOptions::default()
    };
    match design::synthesis(&ControllerParams::default(), &opts) {
        Err(
            e @ DesignError::Synthesis {
                controller: 1,
                error: SynthesisError::Infeasible { .. },
            },
        ) => {
            let msg = e.to_string();
            assert!(msg.starts_with("LMI synthesis for controller 1: "), "{msg}");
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
    let r = design::synthesis(&ControllerParams::default(), &DesignOptions::default());
    assert!(matches!(r, Ok(Some(_))), "{:?}", r.err());
}
