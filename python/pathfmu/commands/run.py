"""Run one closed-loop scenario: PathController.fmu <-> VehiclePlant.fmu (FMI 2.0 co-simulation
through fmpy's FMU2Slave). Writes <out>/<scenario>_ctrl<N>.csv (time + every Real output of both
FMUs) and a .json summary with the metrics and the parameter values the FMUs used, and prints the
metrics. Every e_y figure (max/RMS e_y, corridor, settled, max_ey_tail) is measured from the
plant's X, Y against the path the controller followed (pathfmu.geometry), as `pathfmu
leaderboard` does; the summary also has max_ey_ctrl (from the controller's own e_y output),
max_ey_diff (largest difference of the two) and ey_source (geometry, or controller when the path
geometry cannot be made: ey_note says why)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from pathfmu import fmu as pf
from pathfmu.errors import EXIT_CHECK_FAILED, EXIT_OK
from pathfmu.progress import add_progress_option, progress_bar
from pathfmu.run import DEFAULT_OUT, apply_sets, run_scenario, write_outputs
from pathfmu.scenario import COUPLINGS, named_scenarios, resolve_scenario

NAME = "run"
HELP = "run one scenario (named or a .toml/.json file) and write its CSV and JSON"
EXAMPLES = """
pathfmu run dlc --controller 2
pathfmu run ramp --duration 10 --set controller.mu_est=0.3
pathfmu run my_scenario.toml --out /tmp/runs
pathfmu run --list
"""
EXIT_CHECK = "the run left its corridor or stopped early (non-finite outputs, a failed FMI call while stepping)"
EPILOG = """\
coupling schemes (--coupling):
  gauss-seidel (default): at each communication point t_k the controller reads the plant's
      outputs y(t_k), steps t_k -> t_k+h and outputs the commands u_k; then the plant steps
      t_k -> t_k+h with u_k held. No delay beyond the controller's sample-and-hold (the plant's
      actuator dead times and lags come on top).
  jacobi: both FMUs exchange the values they hold at t_k and step in parallel; the plant gets
      the command computed from y(t_{k-1}): one communication step of extra delay.
  Row k of the CSV holds the plant outputs at t_k and the controller outputs applied on
  [t_k, t_k+h) (k = 0 .. N-1, N = duration/step)."""


def configure(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``pathfmu run``."""
    parser.add_argument("scenario", nargs="?", default="dlc",
                        help="named scenario (%(default)s; see --list) or a .toml/.json scenario file")
    parser.add_argument("--controller", type=int,
                        help="PathController `controller` option (1 paper, 2 paper's controller 2, 3 LQR+FF, 4 Stanley+FF)")
    parser.add_argument("--step", type=float, help="communication step [s] (scenario default, usually 0.01)")
    parser.add_argument("--duration", type=float,
                        help="simulated time [s]; an upper bound when the scenario stops at the path end (default)")
    parser.add_argument("--coupling", choices=COUPLINGS, help="coupling scheme (see below)")
    parser.add_argument("--corridor", type=float, help="pass/fail corridor half-width [m] (default 1)")
    parser.add_argument("--set", dest="sets", action="append", default=[], metavar="SECTION.KEY=VALUE",
                        help="override a scenario value, e.g. plant.m=1500, controller.mu_est=0.5, road.mu=0.5 (repeatable)")
    parser.add_argument("--fmu-dir", type=Path, help=f"directory with the .fmu files (default {pf.fmu_dir()})")
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT, help="output directory (default %(default)s)")
    add_progress_option(parser)
    parser.add_argument("--list", action="store_true", help="list the named scenarios and exit")


def execute(args: argparse.Namespace) -> int:
    """Run the scenario; 0 when it completed inside its corridor, 1 otherwise."""
    if args.list:
        for name in named_scenarios():
            print(f"{name:10s} {resolve_scenario(name).description}")
        return EXIT_OK
    scenario = apply_sets(resolve_scenario(args.scenario), args.sets)
    scenario = scenario.with_overrides(controller=args.controller, step=args.step, duration=args.duration,
                                       coupling=args.coupling, corridor=args.corridor)
    bar = progress_bar(f"{scenario.name} ctrl{scenario.controller}", args.progress)
    record = run_scenario(scenario, fmu_dir=args.fmu_dir, progress=bar, echo_fmu_errors=False, geometric_ey=True)
    csv_path, json_path = write_outputs(record, args.out)
    m = record.metrics
    if record.result.error:
        reasons = f" ({'; '.join(record.fmu_errors)})" if record.fmu_errors else ""
        print(f"run stopped early: {record.result.error}{reasons}", file=sys.stderr)
    print(f"{scenario.name} controller {scenario.controller} ({scenario.coupling}, h = {scenario.step} s, "
          f"{record.result.completed_steps} steps, {record.wall_time:.1f} s wall)")
    print(f"  RMS  e_v {m.rms_ev:.4f} m/s   e_y {m.rms_ey:.4f} m   e_psi {m.rms_epsi:.5f} rad")
    print(f"  max |e_y| {m.max_ey:.3f} m  |beta| {math.degrees(m.max_beta):.2f} deg  util {m.max_util:.3f}  "
          f"|delta| {math.degrees(m.max_delta):.2f} deg")
    if m.ey_source == "geometry":
        print(f"  e_y from X, Y and the path; the controller's own: max |e_y| {m.max_ey_ctrl:.3f} m, "
              f"largest difference {m.max_ey_diff:.1e} m")
    else:
        print(f"  {record.ey_note}")
    print(f"  corridor +-{m.corridor:g} m: {'PASS' if m.corridor_pass else 'FAIL'}")
    print(f"  wrote {csv_path}\n        {json_path}")
    return EXIT_OK if (m.corridor_pass and not record.result.error) else EXIT_CHECK_FAILED
