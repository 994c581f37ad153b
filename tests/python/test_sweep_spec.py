"""The sweep spec and its expression language, without FMUs or dask: parsing, checks, the
seeded draws, and the complete example of docs/sweeps.md."""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

from pathfmu.sweep.expr import MAX_DEPTH, ExpressionError, parse
from pathfmu.sweep.spec import SpecError, load_spec, spec_from_dict

DOCS = Path(__file__).resolve().parents[2] / "docs" / "sweeps.md"


@pytest.mark.parametrize("text, value", [
    ("2 + 3 * 4", 14.0),
    ("(2 + 3) * 4", 20.0),
    ("-2 ** 2", -4.0),
    ("2 ** -1", 0.5),
    ("2 ** 3 ** 2", 512.0),
    ("7 % 4 - 10 / 4", 0.5),
    ("1e-3 * 2.5E+2", 0.25),
    (".5 + 1.", 1.5),
    ("--3", 3.0),
    ("min(3, 1, 2) + max(4, 5) + abs(-2)", 8.0),
    ("clip(7, 0, 5) + clip(-1, 0, 5)", 5.0),
    ("sqrt(16) + exp(0) + log(e) + log10(1000)", 9.0),
    ("atan2(1, 1) * 4 / pi", 1.0),
    ("hypot(3, 4) + floor(2.7) + ceil(2.1)", 10.0),
])
def test_expression_values(text: str, value: float) -> None:
    assert parse(text).evaluate({}) == pytest.approx(value, rel=1e-15, abs=1e-15)


def test_expression_reads_names_of_the_spec() -> None:
    ex = parse("1964 * plant.m / 1410 + 0 * var.k")
    assert ex.names == {"plant.m", "var.k"}
    assert ex.evaluate({"plant.m": 1410.0, "var.k": 3}) == 1964.0
    assert parse("road.mu").evaluate({"road.mu": 0.6}) == 0.6


@pytest.mark.parametrize("text, message", [
    ("plant.m +", "expected a number"),
    ("(1 + 2", "expected ')'"),
    ("1 + 2)", "expected an operator or the end"),
    ("1 $ 2", "unexpected character '$'"),
    ("m * 2", "unknown name 'm'"),
    ("__import__(1)", "unknown function '__import__'"),
    ("__import__('os')", "unexpected character"),
    ("plant.m.__class__", "unexpected character '.'"),
    ("eval(1)", "unknown function 'eval'"),
    ("sqrt(1, 2)", "sqrt() takes 1 argument(s), got 2"),
    ("clip(1)", "clip() takes 3 argument(s)"),
    ("'text'", "unexpected character"),
    ("", "expected a number"),
])
def test_expression_errors_name_the_problem(text: str, message: str) -> None:
    with pytest.raises(ExpressionError) as exc:
        parse(text)
    assert message in str(exc.value)


@pytest.mark.parametrize("text, values, message", [
    ("1 / plant.m", {"plant.m": 0.0}, "float division by zero"),
    ("sqrt(plant.m)", {"plant.m": -1.0}, "math domain error"),
    ("10 ** plant.m", {"plant.m": 400.0}, "cannot be evaluated"),
    ("plant.m ** 0.5", {"plant.m": -8.0}, "complex"),
    ("plant.m * 2", {}, "plant.m is not defined"),
    ("plant.m * 2", {"plant.m": "heavy"}, "is not a number"),
    ("plant.m * 2", {"plant.m": True}, "is not a number"),
    ("exp(plant.m)", {"plant.m": 1000.0}, "cannot be evaluated"),
    ("clip(1, 5, 0)", {}, "clip bounds"),
])
def test_expression_evaluation_errors(text: str, values: dict, message: str) -> None:
    with pytest.raises(ExpressionError) as exc:
        parse(text).evaluate(values)
    assert message in str(exc.value)


def test_expression_limits() -> None:
    deep = "(" * (MAX_DEPTH + 1) + "1" + ")" * (MAX_DEPTH + 1)
    with pytest.raises(ExpressionError, match="nested deeper"):
        parse(deep)
    assert parse("(" * 10 + "1" + ")" * 10).evaluate({}) == 1.0
    with pytest.raises(ExpressionError, match="longer than"):
        parse("1 + " * 400 + "1")
    with pytest.raises(ExpressionError, match="nested deeper"):
        parse("-" * (MAX_DEPTH + 1) + "1")


BASE = """
[sweep]
name = "t"
scenarios = ["dlc"]
controllers = [1, 2]
draws = 20
seed = 5

[fixed]
"scenario.duration" = 3.0

[grid]
"plant.steer_tau" = [0.05, 0.1]
"plant.steer_delay" = { start = 0.0, stop = 0.1, num = 3 }

[random]
"plant.m" = { dist = "uniform", low = 1200, high = 1700 }
"road.mu" = { dist = "normal", mean = 0.75, std = 0.2, low = 0.5, high = 1.0 }
"plant.tyre_lky" = { dist = "loguniform", low = 0.7, high = 1.3 }
"plant.model" = { dist = "choice", values = [1, 2], weights = [1, 3] }

[derived]
"plant.Iz" = "1964 * plant.m / 1410"
"controller.mu_est" = "road.mu"
"""


def _spec(text: str = BASE, **replace: str):
    for old, new in replace.items():
        text = text.replace(old, new)
    return spec_from_dict(tomllib.loads(text), text=text)


def test_spec_fields() -> None:
    spec = _spec()
    assert spec.name == "t" and spec.scenarios == ("dlc",) and spec.controllers == (1, 2)
    assert spec.grid["plant.steer_delay"] == (0.0, 0.05, 0.1)
    assert list(spec.names()) == ["scenario.duration", "plant.steer_tau", "plant.steer_delay", "plant.m", "road.mu",
                                  "plant.tyre_lky", "plant.model", "plant.Iz", "controller.mu_est"]
    assert spec.variants[0].name == ""


def test_sub_table_form_equals_quoted_keys() -> None:
    nested = """
[sweep]
name = "t"
scenarios = ["dlc"]
draws = 3
seed = 1
[grid.plant]
steer_tau = [0.05, 0.1]
[random.plant]
m = { dist = "uniform", low = 1200, high = 1700 }
[derived]
plant.Iz = "1964 * plant.m / 1410"
"""
    quoted = nested.replace("[grid.plant]\nsteer_tau", "[grid]\n\"plant.steer_tau\"").replace(
        "[random.plant]\nm", "[random]\n\"plant.m\"").replace("plant.Iz =", "\"plant.Iz\" =")
    a, b = _spec(nested), _spec(quoted)
    assert a.grid == b.grid and a.names() == b.names() and a.draw(2) == b.draw(2)


def test_draws_are_seeded_per_index_and_name() -> None:
    spec = _spec()
    assert spec.draw(3) == _spec().draw(3)
    assert spec.draw(3) != spec.draw(4)
    more = _spec(**{"draws = 20": "draws = 40"})
    assert [more.draw(i) for i in range(20)] == [spec.draw(i) for i in range(20)]
    extra = _spec(**{"[derived]": '"plant.steer_max" = { dist = "uniform", low = 0.4, high = 0.6 }\n[derived]'})
    for i in range(5):
        d = extra.draw(i)
        assert "plant.steer_max" in d
        assert {k: v for k, v in d.items() if k != "plant.steer_max"} == spec.draw(i)
    reseeded = _spec(**{"seed = 5": "seed = 6"})
    assert reseeded.draw(0)["plant.m"] != spec.draw(0)["plant.m"]


def test_draws_follow_their_distributions() -> None:
    spec = _spec(**{"draws = 20": "draws = 2000"})
    draws = [spec.draw(i) for i in range(spec.draws)]
    m = np.array([d["plant.m"] for d in draws])
    mu = np.array([d["road.mu"] for d in draws])
    lky = np.array([d["plant.tyre_lky"] for d in draws])
    model = np.array([d["plant.model"] for d in draws])
    assert m.min() >= 1200 and m.max() <= 1700 and abs(m.mean() - 1450) < 15  # sd of the mean 3.2 kg
    assert mu.min() >= 0.5 and mu.max() <= 1.0
    assert np.all(np.log(lky) >= math.log(0.7)) and np.all(np.log(lky) <= math.log(1.3))
    assert set(model.tolist()) == {1, 2} and abs(np.mean(model == 2) - 0.75) < 0.04  # sd 0.0097
    assert all(isinstance(v, int) for v in model.tolist())


@pytest.mark.parametrize("change, message", [
    ({"[fixed]": "[fixes]"}, "unknown section(s) ['fixes']"),
    ({'"scenario.duration"': '"scenario.name"'}, "a sweep may set scenario."),
    ({'"scenario.duration"': '"scenario.controller"'}, "the controller comes from [sweep] controllers"),
    ({'"scenario.duration"': '"controller.controller"'}, "the controller option comes from [sweep] controllers"),
    ({'"scenario.duration"': '"road.friction"'}, "road.mu and road.grade"),
    ({'"scenario.duration"': '"m"'}, "written section.key"),
    ({'"scenario.duration"': '"vehicle.m"'}, "written section.key"),
    ({'"scenario.duration" = 3.0': '"plant.m" = 1300.0'}, "plant.m is set in both [fixed] and [random]"),
    ({"draws = 20\n": ""}, "draws must be an integer >= 1"),
    ({"seed = 5\n": ""}, "seed must be an integer >= 0"),
    ({"seed = 5": "seed = -1"}, "seed must be an integer >= 0"),
    ({"controllers = [1, 2]": "controllers = [1, 1]"}, "lists a value twice"),
    ({"controllers = [1, 2]": "controllers = [1.5]"}, "list of integers"),
    ({'"plant.steer_tau" = [0.05, 0.1]': '"plant.steer_tau" = [0.05, 0.05]'}, "a value is listed twice"),
    ({'"plant.steer_tau" = [0.05, 0.1]': '"plant.steer_tau" = []'}, "empty"),
    ({"num = 3": "num = 0"}, "num must be an integer >= 1"),
    ({'dist = "uniform", low = 1200, high = 1700': 'dist = "uniform", low = 1700, high = 1200'}, "low must be < high"),
    ({'dist = "uniform", low = 1200, high = 1700': 'dist = "gauss", low = 1, high = 2'}, "dist must be one of"),
    ({'dist = "uniform", low = 1200, high = 1700': 'dist = "uniform", low = 1200'}, "uniform takes ['high', 'low']"),
    ({"std = 0.2": "std = 0"}, "std must be > 0"),
    ({"low = 0.7, high = 1.3": "low = 0, high = 1.3"}, "loguniform needs low > 0"),
    ({"weights = [1, 3]": "weights = [1]"}, "weights must be 2 numbers"),
    ({'"road.mu" = {': '"x.mu" = {'}, "written section.key"),
    ({'"plant.Iz" = "1964 * plant.m / 1410"': '"plant.Iz" = "1964 * plant.m /"'}, "[derived] plant.Iz"),
    ({'"plant.Iz" = "1964 * plant.m / 1410"': '"plant.Iz" = "controller.mu_est * 2"'}, "derived at or after it"),
    ({'"plant.Iz" = "1964 * plant.m / 1410"': '"plant.Iz" = "plant.Iz * 2"'}, "derived at or after it"),
    ({'name = "t"': 'name = "a/b"'}, "usable as a directory name"),
    ({'scenarios = ["dlc"]': "scenarios = []"}, "scenarios must be a non-empty list"),
    ({'scenarios = ["dlc"]': 'scenarios = ["dlc", "dlc"]'}, "lists one twice"),
    ({"[sweep]": "[sweep]\nworkers = 3"}, "unknown [sweep] key(s) ['workers']"),
])
def test_spec_errors_name_the_entry(change: dict[str, str], message: str) -> None:
    with pytest.raises(SpecError) as exc:
        _spec(**change)
    assert message in str(exc.value)


def test_monte_carlo_keys_without_random_are_an_error() -> None:
    text = '[sweep]\nname = "t"\nscenarios = ["dlc"]\ndraws = 3\nseed = 1\n[grid]\n"plant.m" = [1300, 1400]\n'
    with pytest.raises(SpecError, match="belong to a Monte Carlo"):
        _spec(text)


def test_variants() -> None:
    text = BASE + """
[[variant]]
name = "tracks"
derived = { "controller.m_nom" = "plant.m" }

[[variant]]
name = "fixed"
fixed = { "controller.m_nom" = 1200.0 }
"""
    spec = _spec(text)
    assert [v.name for v in spec.variants] == ["tracks", "fixed"]
    assert spec.names()[-1] == "controller.m_nom"
    with pytest.raises(SpecError, match="already sets for every run"):
        _spec(text.replace('"controller.m_nom" = 1200.0', '"plant.Iz" = 1200.0'))
    with pytest.raises(SpecError, match="names must differ"):
        _spec(text.replace('name = "fixed"', 'name = "tracks"'))
    with pytest.raises(SpecError, match="needs a non-empty name"):
        _spec(text.replace('name = "fixed"', 'label = "fixed"'))


def test_scenario_files_resolve_relative_to_the_spec(tmp_path: Path) -> None:
    spec_file = tmp_path / "sub" / "s.toml"
    spec_file.parent.mkdir()
    spec_file.write_text('[sweep]\nname = "t"\nscenarios = ["dlc", "../my.toml"]\n', encoding="utf-8")
    spec = load_spec(spec_file)
    assert spec.scenarios == ("dlc", str((tmp_path / "my.toml").resolve()))
    assert spec.text == spec_file.read_text(encoding="utf-8") and len(spec.sha256) == 64
    with pytest.raises(SpecError, match="does not exist"):
        load_spec(tmp_path / "missing.toml")
    (tmp_path / "bad.toml").write_text("[sweep\n", encoding="utf-8")
    with pytest.raises(SpecError, match="cannot parse"):
        load_spec(tmp_path / "bad.toml")


def docs_example() -> str:
    """The complete example spec of docs/sweeps.md (the first ```toml block after its heading)."""
    text = DOCS.read_text(encoding="utf-8")
    section = text.split("## A complete example", 1)[1]
    return re.search(r"```toml\n(.*?)```", section, re.S).group(1)


def test_the_complete_example_of_the_docs_parses() -> None:
    spec = _spec(docs_example())
    assert spec.random and spec.derived and spec.fixed and len(spec.variants) == 2
    assert spec.draws >= 150 and spec.controllers
