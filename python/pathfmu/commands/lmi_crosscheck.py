"""Cross-check the LMI synthesis of PathController (control/src/lmi, the reduced 8x8 form, built
as control's lmi_json example with cargo) against an independent cvxpy + Clarabel formulation of
the full 13x13 bounded-real-lemma LMIs (pathfmu.lmi_cvxpy): the same gamma* within a relative
1e-3 and, with --step2, the same vertex gains within 2 % of the largest, for the FMU's default
design or the one given by --params (keys as in control/examples/lmi_json.rs: controller, m_min,
m_max, iz_min, iz_max, lf, lr, cf0, cr0, c_unc, vx_min, vx_max, gamma_factor, w_weights,
z_weights, u_weight, tie_stiffness). --cvxpy-only prints the cvxpy result as JSON; --bench
prints the timing table against the Rust synthesis."""

from __future__ import annotations

import argparse
import json
import os

from pathfmu import lmi_cvxpy
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK, ToolError, UsageError
from pathfmu.progress import add_progress_option, progress_bar

NAME = "lmi-crosscheck"
HELP = "the Rust LMI synthesis vs an independent cvxpy + Clarabel formulation (gamma*, gains, timing)"
EXAMPLES = """
pathfmu lmi-crosscheck
pathfmu lmi-crosscheck --params '{"controller": 2}' --step2
pathfmu lmi-crosscheck --cvxpy-only --params design.json
pathfmu lmi-crosscheck --bench --repeat 5
"""
EXIT_CHECK = "Rust and cvxpy disagree beyond the bounds (or one of them did not solve)"


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu lmi-crosscheck``."""
    parser.add_argument("--params", help="JSON object or path of a JSON file (default: the FMU's design)")
    parser.add_argument("--step2", action="store_true", help="also solve and compare the gain-energy step (the gains)")
    parser.add_argument("--cvxpy-only", action="store_true", help="only the cvxpy side, printed as JSON")
    parser.add_argument("--bench", action="store_true", help="print a timing table against Rust")
    parser.add_argument("--repeat", type=int, default=5, help="cvxpy solves for --bench (default %(default)s)")
    add_progress_option(parser)


def _given(text: str | None) -> dict:
    if not text:
        return {}
    try:
        raw = open(text).read() if os.path.isfile(text) else text
        given = json.loads(raw)
    except (OSError, json.JSONDecodeError) as exc:
        raise UsageError(f"--params is neither a JSON object nor a readable JSON file: {exc}") from exc
    if not isinstance(given, dict):
        raise UsageError(f"--params must be a JSON object, got {type(given).__name__}")
    return given


def execute(args: argparse.Namespace) -> int:
    """Compare (default), print the cvxpy JSON, or print the timing table."""
    try:
        import cvxpy  # noqa: F401
    except ImportError as exc:
        raise ToolError(f"cvxpy is not installed ({exc}); it is in requirements.txt") from exc
    if args.bench:
        lmi_cvxpy.bench(args.repeat, progress=progress_bar("cvxpy solves", args.progress))
        return EXIT_OK
    given = _given(args.params)
    try:
        p = lmi_cvxpy.load_params(json.dumps(given))
    except (ValueError, TypeError) as exc:
        raise UsageError(f"--params: {exc}") from exc
    if args.cvxpy_only:
        print(json.dumps(lmi_cvxpy.solve(p, step2=args.step2)))
        return EXIT_OK
    r = lmi_cvxpy.crosscheck(given, step2=args.step2)
    print(f"design: {json.dumps(given) if given else 'the FMU default (controller 1)'}")
    print(f"  same design on both sides : {'yes' if r['same_design'] else 'NO'}")
    print(f"  Rust synthesis            : {'verified' if r['rust_ok'] else 'FAILED'} "
          f"(max LMI eigenvalue {r['rust_lmi_max_eig']}, closed-loop max Re {r['rust_closed_loop_max_re']})")
    print(f"  cvxpy + Clarabel status   : {r['cvxpy_status']}")
    print(f"  gamma* Rust {r['gamma_star_rust']}  cvxpy {r['gamma_star_cvxpy']:.6f}  relative difference "
          f"{r['gamma_rel_diff']:.2e} (bound {lmi_cvxpy.GAMMA_RTOL:g})" if r["gamma_rel_diff"] is not None
          else f"  gamma* Rust -  cvxpy {r['gamma_star_cvxpy']:.6f}")
    if args.step2 and "gain_rel_diff" in r:
        print(f"  gains: step-2 status {r['step2_status']}, max |K_rust - K_cvxpy| / max |K| "
              f"{r['gain_rel_diff']:.2e} (bound {lmi_cvxpy.GAIN_RTOL:g})")
    print(f"  {'AGREE' if r['ok'] else 'DISAGREE'}")
    return EXIT_OK if r["ok"] else EXIT_CHECK_FAILED
