//! The paper's design (`lateral_design = 1`) with both SDP solvers (`lmi_solver`): the native
//! dense interior-point solver of the `sdp` crate certifies the same design as clarabel.

use control::design::{self, DesignOptions};
use control::lmi::{LmiSolver, SynthesisResult};
use control::{ControllerKind, ControllerParams};

fn paper_synthesis(kind: ControllerKind, solver: LmiSolver) -> SynthesisResult {
    let p = ControllerParams {
        controller: kind.index(),
        lateral_design: 1,
        ..ControllerParams::default()
    };
    let opts = DesignOptions {
        lmi_solver: solver,
        reuse_synthesis: false,
        ..DesignOptions::default()
    };
    design::synthesis(&p, &opts)
        .expect("the paper's design is feasible")
        .expect("controllers 1 and 2 have LMI gains")
}

#[test]
fn native_and_clarabel_certify_the_same_paper_design() {
    for kind in [ControllerKind::Integrated, ControllerKind::Comparison] {
        let c = paper_synthesis(kind, LmiSolver::Clarabel);
        let n = paper_synthesis(kind, LmiSolver::Native);
        for (name, r) in [("clarabel", &c), ("native", &n)] {
            // the a-posteriori verification is the judge, whichever solver found the point
            assert!(
                r.verification.lmi_max_eig < 0.0,
                "{kind:?} {name}: {:?}",
                r.verification
            );
            assert!(r.verification.closed_loop_max_re < 0.0, "{kind:?} {name}");
            assert!(
                r.status == "Solved" || r.status == "AlmostSolved",
                "{}",
                r.status
            );
        }
        // γ*: both optima of the same problem within the solvers' accuracy (clarabel stops early
        // on controller 2's problem, 1.6e-4 above the native optimum: sdp/README.md)
        let rel = (n.gamma_star - c.gamma_star).abs() / c.gamma_star;
        assert!(
            rel < 5e-4,
            "{kind:?}: γ* native {} clarabel {}",
            n.gamma_star,
            c.gamma_star
        );
        assert!(
            n.gamma_star <= c.gamma_star * (1.0 + 1e-6),
            "{kind:?}: native above clarabel"
        );
        // the step-2 gains (minimum gain energy at γ = f·γ*) to the accuracy of that flat solve
        let scale = c
            .gains
            .k
            .iter()
            .flatten()
            .fold(0.0_f64, |m, k| m.max(k.abs()));
        let diff = c
            .gains
            .k
            .iter()
            .flatten()
            .zip(n.gains.k.iter().flatten())
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(
            diff <= 2e-2 * scale,
            "{kind:?}: max |ΔK| {diff} of max |K| {scale}"
        );
    }
}

#[test]
fn the_solver_code_round_trips_and_bad_codes_are_named() {
    for s in [LmiSolver::Clarabel, LmiSolver::Native] {
        assert_eq!(LmiSolver::try_from(i32::from(s)), Ok(s));
    }
    let e = LmiSolver::try_from(3).unwrap_err();
    assert!(
        e.contains("lmi_solver = 3") && e.contains("clarabel"),
        "{e}"
    );
}
