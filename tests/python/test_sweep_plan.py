"""Expanding a spec into runs against the FMUs' model descriptions (nothing is simulated): the
counts, the same draws for every controller, derived values, run ids, replay commands, the
checks against the FMUs, and the results store."""

from __future__ import annotations

import shlex
import tomllib
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from pathfmu import fmu as pf
from pathfmu.errors import UsageError
from pathfmu.run import apply_sets
from pathfmu.scenario import resolve_scenario
from pathfmu.sweep.plan import build_plan, run_id, toml_literal
from pathfmu.sweep.spec import SpecError, spec_from_dict
from pathfmu.sweep.store import ResultStore, read_results, result_schema

SPEC = """
[sweep]
name = "plan"
scenarios = ["dlc", "ramp"]
controllers = [3, 4]
draws = 4
seed = 11

[fixed]
"scenario.duration" = 2.5

[grid]
"plant.steer_tau" = [0.05, 0.15]

[random]
"plant.m" = { dist = "uniform", low = 1200, high = 1700 }
"road.mu" = { dist = "uniform", low = 0.5, high = 1.0 }

[derived]
"plant.Iz" = "1964 * plant.m / 1410"
"var.ratio" = "plant.m / controller.m_nom"

[[variant]]
name = "tracks"
derived = { "controller.mu_est" = "road.mu" }

[[variant]]
name = "fixed"
fixed = { "controller.mu_est" = 0.75 }
"""


def _plan(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo, text: str = SPEC, **replace: str):
    for old, new in replace.items():
        text = text.replace(old, new)
    return build_plan(spec_from_dict(tomllib.loads(text), text=text), plant_info, controller_info)


def test_counts_and_order(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> None:
    plan = _plan(plant_info, controller_info)
    assert len(plan.runs) == 2 * 2 * 2 * 4 * 2
    assert plan.describe().startswith("64 runs = 2 scenario(s) x 2 variant(s) x 2 grid point(s) x 4 draw(s)")
    assert len({r.run_id for r in plan.runs}) == len(plan.runs)
    first = plan.runs[:2]
    assert [r.controller for r in first] == [3, 4] and first[0].scenario.name == "dlc"
    assert plan.param_types["plant.m"] == "float64" and plan.param_types["scenario.duration"] == "float64"


def test_same_draws_for_every_controller_variant_and_scenario(plant_info: pf.FmuInfo,
                                                              controller_info: pf.FmuInfo) -> None:
    plan = _plan(plant_info, controller_info)
    by_draw: dict[int, set[tuple[float, float]]] = {}
    for r in plan.runs:
        by_draw.setdefault(r.draw, set()).add((r.params["plant.m"], r.params["road.mu"]))
    assert all(len(v) == 1 for v in by_draw.values()) and len(by_draw) == 4
    assert {next(iter(v)) for v in by_draw.values()} == {
        (plan.spec.draw(i)["plant.m"], plan.spec.draw(i)["road.mu"]) for i in range(4)}


def test_values_reach_the_scenario(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> None:
    plan = _plan(plant_info, controller_info)
    for r in plan.runs:
        sc = r.scenario
        m = r.params["plant.m"]
        assert sc.plant["m"] == m and sc.plant["Iz"] == 1964 * m / 1410
        assert sc.plant["steer_tau"] == r.params["plant.steer_tau"]
        assert sc.mu == ((0.0, r.params["road.mu"]),) and sc.duration == 2.5
        assert sc.controller_params["mu_est"] == (r.params["road.mu"] if r.variant == "tracks" else 0.75)
        # var.ratio read controller.m_nom from the base scenario file (1200 kg in dlc.toml and ramp.toml)
        assert r.params["var.ratio"] == m / 1200.0
        assert "ratio" not in sc.plant and "ratio" not in sc.controller_params
        assert sc.controller == r.controller
        assert sc.controller_params["path"] == sc.name  # the rest of the base scenario is kept


def test_start_value_fallback(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> None:
    # dlc.toml does not set steer_delay: the derived value reads the plant's declared start (0.05 s)
    plan = _plan(plant_info, controller_info, **{'"var.ratio" = "plant.m / controller.m_nom"':
                                                  '"plant.steer_max" = "plant.steer_delay * 10"'})
    start = pf.parse_start(plant_info.variables["steer_delay"])
    assert all(r.params["plant.steer_max"] == start * 10 for r in plan.runs)


def test_run_ids_are_content_hashes(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> None:
    a = _plan(plant_info, controller_info)
    b = _plan(plant_info, controller_info)
    assert [r.run_id for r in a.runs] == [r.run_id for r in b.runs]
    # more draws and another grid value: the runs that were there keep their ids
    c = _plan(plant_info, controller_info, **{"draws = 4": "draws = 6", "[0.05, 0.15]": "[0.05, 0.15, 0.2]"})
    assert {r.run_id for r in a.runs} < {r.run_id for r in c.runs}
    # one value changed: other ids
    d = _plan(plant_info, controller_info, **{'"scenario.duration" = 2.5': '"scenario.duration" = 2.6'})
    assert not {r.run_id for r in a.runs} & {r.run_id for r in d.runs}
    r = a.runs[0]
    assert run_id(r.scenario, {k: v for k, v in r.params.items() if k.startswith("var.")}, r.variant,
                  r.draw) == r.run_id


def test_replay_command_rebuilds_the_same_scenario(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> None:
    plan = _plan(plant_info, controller_info)
    for r in plan.runs[::7]:
        words = shlex.split(r.replay_command())
        assert words[:3] == ["pathfmu", "run", r.scenario_ref]
        sets = [words[i + 1] for i, w in enumerate(words) if w == "--set"]
        controller = int(words[words.index("--controller") + 1])
        replayed = apply_sets(resolve_scenario(words[2]), sets).with_overrides(controller=controller)
        assert replayed.to_dict() == r.scenario.to_dict()
        assert run_id(replayed, {k: v for k, v in r.params.items() if k.startswith("var.")}, r.variant,
                      r.draw) == r.run_id


@pytest.mark.parametrize("value", [1, -3, 0.1, 1e-300, 1.0 / 3.0, 2.5e10, True, False, "dlc", "a \"b\"",
                                   [[0.0, 0.5], [2.0, 0.3]]])
def test_toml_literals_round_trip(value: object) -> None:
    assert tomllib.loads(f"v = {toml_literal(value)}")["v"] == value


@pytest.mark.parametrize("change, message", [
    ({'"plant.m" = {': '"plant.mass" = {'}, "'mass' is not a variable of VehiclePlant"),
    ({'"plant.m" = {': '"plant.vx" = {'}, "only parameters can be set"),
    ({"controllers = [3, 4]": "controllers = [3, 9]"}, "9 is not offered by this PathController.fmu"),
    ({'scenarios = ["dlc", "ramp"]': 'scenarios = ["nowhere"]'}, "unknown scenario 'nowhere'"),
    ({"low = 1200, high = 1700": "low = 100, high = 150"}, "outside the range [200, 10000]"),
    ({'"var.ratio" = "plant.m / controller.m_nom"': '"var.ratio" = "plant.m / var.nothing"'},
     "var.nothing is not set by the spec"),
    ({'"var.ratio" = "plant.m / controller.m_nom"': '"var.ratio" = "plant.m / (road.mu - road.mu)"'},
     "derived var.ratio"),
])
def test_plan_errors(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo, change: dict[str, str],
                     message: str) -> None:
    with pytest.raises(SpecError) as exc:
        _plan(plant_info, controller_info, **change)
    assert message in str(exc.value)


def test_the_same_scenario_twice_is_an_error(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo,
                                             tmp_path: Path) -> None:
    dlc = resolve_scenario("dlc").source
    with pytest.raises(SpecError, match="two runs of the spec are the same run"):
        _plan(plant_info, controller_info, **{'scenarios = ["dlc", "ramp"]': f'scenarios = ["dlc", "{dlc}"]'})


def _rows(plan, statuses):
    from pathfmu.sweep.store import planned_row

    return [{**planned_row(plan, i), "status": s} for i, s in statuses]


def test_store_appends_reads_compacts_and_locks(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo,
                                                tmp_path: Path) -> None:
    plan = _plan(plant_info, controller_info)
    schema = result_schema(plan.param_types)
    with ResultStore(tmp_path) as store:
        assert store.read() is None
        with pytest.raises(UsageError, match="another pathfmu sweep is writing"):
            ResultStore(tmp_path)
        store.append(_rows(plan, [(0, "ok"), (1, "lost")]), schema)
        store.append(_rows(plan, [(2, "ok")]), schema)
        (store.parts / "part-x.parquet.tmp").write_bytes(b"half a file")  # what a kill mid-write leaves
        table = store.read()
        assert table.column("run_id").to_pylist() == [plan.runs[i].run_id for i in (0, 1, 2)]
        store.append(_rows(plan, [(1, "ok")]), schema)  # a lost run re-run: the later row wins
        compacted = store.compact()
        assert dict(zip(compacted.column("run_id").to_pylist(), compacted.column("status").to_pylist())) == {
            plan.runs[0].run_id: "ok", plan.runs[1].run_id: "ok", plan.runs[2].run_id: "ok"}
        assert list(store.parts.glob("*.parquet")) == []
    with ResultStore(tmp_path) as store:  # the lock was released; stale temporary files go
        assert not list(store.parts.glob("*.tmp"))
    raw = pq.read_table(tmp_path / "results.parquet")
    assert raw.num_rows == 3 and raw.schema.field("plant.m").type == pa.float64()
    assert read_results(tmp_path).num_rows == 3 and read_results(tmp_path / "results.parquet").num_rows == 3
    with pytest.raises(UsageError, match="holds no sweep results"):
        read_results(tmp_path / "parts")
    with pytest.raises(UsageError, match="does not exist"):
        read_results(tmp_path / "nothing.parquet")


def test_the_example_of_the_docs_expands(plant_info: pf.FmuInfo, controller_info: pf.FmuInfo) -> None:
    from test_sweep_spec import docs_example

    plan = _plan(plant_info, controller_info, docs_example())
    assert len(plan.runs) == 150 * 4 * 2
    assert {r.variant for r in plan.runs} == {"mu_est = mu", "mu_est 0.75"}
    for r in plan.runs[:16]:
        assert r.scenario.plant["Iz"] == 1964 * r.params["plant.m"] / 1410
        mu_est = r.scenario.controller_params["mu_est"]
        assert mu_est == (r.params["road.mu"] if r.variant == "mu_est = mu" else 0.75)
