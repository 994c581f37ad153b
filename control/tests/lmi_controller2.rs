//! Controller 2 of the paper: the same synthesis with m and Iz fixed at nominal values (only
//! cornering-stiffness uncertainty): degenerate intervals must work. The design is the FMU's
//! (`ControllerParams::default()` with `controller = 2`, through `design::synthesis`), solved by
//! clarabel (`lmi_solver` = 1), the solver of the paper-reproduction figures of
//! docs/controller.md §3.8 (the native solver is compared with it in `lmi_solvers.rs`).

use control::ControllerParams;
use control::design::{self, DesignOptions};
use control::lmi::{LmiSolver, SynthesisResult};

/// The FMU's synthesis for `controller` with the parameters `p` otherwise, solved by clarabel.
fn synthesis(controller: i32, p: ControllerParams) -> SynthesisResult {
    design::synthesis(
        &ControllerParams { controller, ..p },
        &DesignOptions {
            lmi_solver: LmiSolver::Clarabel,
            ..DesignOptions::default()
        },
    )
    .unwrap_or_else(|e| panic!("controller {controller}: {e}"))
    .expect("LMI gains")
}

#[test]
fn degenerate_mass_and_inertia_intervals_synthesise() {
    let r = synthesis(2, ControllerParams::default());
    // docs/controller.md §3.8: γ* and the γ certified after relaxing f to 2.5·1.25³ for the
    // actuator; |x − reference| ≤ 1e-4·reference (references given to 5 digits).
    for (what, x, reference) in [("γ*", r.gamma_star, 1.2884), ("γ", r.gamma, 6.2911)] {
        assert!(
            (x - reference).abs() <= 1e-4 * reference,
            "{what} = {x}, expected {reference}"
        );
    }
    assert!(
        (r.gamma / r.gamma_star - 2.5 * 1.25f64.powi(3)).abs() < 1e-9,
        "f = {}",
        r.gamma / r.gamma_star
    );
    assert_eq!(
        r.verification.lmi_count, 16,
        "4 speed vertices × 4 stiffness corners"
    );
    assert!(r.verification.lmi_max_eig < 0.0);
    assert!(r.verification.closed_loop_max_re < 0.0);
    assert!(
        r.gains
            .k
            .iter()
            .flatten()
            .all(|k| k.is_finite() && k.abs() < 3.0)
    );
}

#[test]
fn less_uncertainty_never_needs_a_larger_gamma() {
    // The controller-2 box is inside the default one, so its γ* cannot be larger.
    let full = synthesis(1, ControllerParams::default());
    let c2 = synthesis(2, ControllerParams::default());
    assert!(
        c2.gamma_star <= full.gamma_star * (1.0 + 1e-4),
        "{} vs {}",
        c2.gamma_star,
        full.gamma_star
    );
}

#[test]
fn fully_certain_model_synthesises() {
    let r = synthesis(
        2,
        ControllerParams {
            c_unc: 0.0,
            ..ControllerParams::default()
        },
    );
    assert_eq!(r.verification.lmi_count, 4);
}
