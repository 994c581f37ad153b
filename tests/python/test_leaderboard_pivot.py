"""pathfmu.leaderboard_pivot: the README's scenario × variant table from a small hand-made
leaderboard table (no FMU runs), and its replacement between the README markers: whole, or
refused with the file left as it was; `pathfmu leaderboard --readme` refuses a README without
markers before anything runs."""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest

from pathfmu import cli
from pathfmu import leaderboard_pivot as pv
from pathfmu.errors import UsageError

ROWS = [  # as read back from leaderboard.csv (strings) and as Row.cells() gives them (numbers)
    {"scenario": "dlc", "variant": "paper", "status": "ok", "max_ey": "0.92949", "rms_ey": "0.301149"},
    {"scenario": "dlc", "variant": "aware", "status": "ok", "max_ey": 0.01849, "rms_ey": 0.00724999},
    {"scenario": "dlc", "variant": "my-new", "status": "ok", "max_ey": 0.5, "rms_ey": 0.25},
    {"scenario": "mixed_road", "variant": "aware", "status": "stopped", "max_ey": 0.1804, "rms_ey": 0.02124},
    {"scenario": "mixed_road", "variant": "paper", "status": "corridor", "max_ey": 2.6744, "rms_ey": 0.85074},
    {"scenario": "ramp", "variant": "aware", "status": "error", "max_ey": math.nan, "rms_ey": math.nan},
]


def test_pivot_cells_columns_and_caption() -> None:
    text = pv.pivot_markdown(ROWS, "abc1234")
    assert text.splitlines() == [
        "max |e_y| / RMS e_y [m], written by `pathfmu leaderboard` at commit abc1234 (clean tree):",
        "",
        "| scenario | aware | paper | my-new |",  # PIVOT_ORDER first, an unknown variant after
        "|---|---|---|---|",
        "| dlc | 0.018 / 0.0072 | 0.929 / 0.3011 | 0.500 / 0.2500 |",
        "| mixed_road | 0.180 / 0.0212 (stopped) | 2.674 / 0.8507 (corridor) | — |",
        "| ramp | error | — | — |",
    ]
    assert "commit abc1234 with uncommitted changes:" in pv.caption("abc1234+dirty")
    assert "unknown commit" in pv.caption("unknown")


def test_pivot_order_is_the_readme_order() -> None:
    names = ["paper", "paper-c2", "aware", "aware-c2", "lqr", "lqr-fair", "stanley", "mpc"]
    assert pv.column_order(names) == ["aware", "aware-c2", "lqr-fair", "mpc", "paper", "paper-c2", "lqr", "stanley"]


def test_nan_figures_of_a_made_run_are_dashes() -> None:
    assert pv.cell({"status": "stopped", "max_ey": "", "rms_ey": None}) == "— / — (stopped)"


README = "# Title\n\ntext before\n\n<!-- leaderboard:begin -->\nold caption\n\n| old |\n<!-- leaderboard:end -->\n\n## Next\n"


def test_replace_block_keeps_everything_outside_the_markers() -> None:
    new = pv.replace_block(README, "new caption\n\n| new |")
    assert new == README.replace("old caption\n\n| old |\n", "new caption\n\n| new |\n")
    assert pv.replace_block(new, "old caption\n\n| old |\n") == README  # and back


@pytest.mark.parametrize("text, found", [
    ("# no markers\n", "found 0 begin and 0 end"),
    ("<!-- leaderboard:end -->\nx\n<!-- leaderboard:begin -->\n", "found 1 begin and 1 end"),  # wrong order
    (README + "<!-- leaderboard:begin -->\n", "found 2 begin and 1 end"),
    ("x <!-- leaderboard:begin --> inline\n<!-- leaderboard:end -->\n", "found 0 begin and 1 end"),
])
def test_replace_block_refuses_bad_markers(text: str, found: str) -> None:
    with pytest.raises(UsageError, match=found) as info:
        pv.replace_block(text, "x", "some/README.md")
    assert "some/README.md" in str(info.value) and pv.BEGIN in str(info.value) and pv.END in str(info.value)


def test_write_readme_renames_a_whole_file_and_keeps_its_mode(tmp_path: Path) -> None:
    path = tmp_path / "README.md"
    path.write_text(README)
    os.chmod(path, 0o640)
    pv.write_readme(path, pv.pivot_markdown(ROWS[:2], "abc1234"))
    text = path.read_text()
    assert text.startswith("# Title\n\ntext before\n\n<!-- leaderboard:begin -->\nmax |e_y|")
    assert "| dlc | 0.018 / 0.0072 | 0.929 / 0.3011 |\n<!-- leaderboard:end -->\n\n## Next\n" in text
    assert path.stat().st_mode & 0o777 == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["README.md"]  # no temporary file left


def test_write_readme_without_markers_leaves_the_file_untouched(tmp_path: Path) -> None:
    path = tmp_path / "README.md"
    path.write_text("# nothing to replace\n")
    with pytest.raises(UsageError, match="leaderboard:begin"):
        pv.write_readme(path, "table\n")
    assert path.read_text() == "# nothing to replace\n"
    with pytest.raises(UsageError, match="cannot read"):
        pv.write_readme(tmp_path / "missing.md", "table\n")


def test_command_refuses_a_readme_without_markers_before_running(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    readme = tmp_path / "README.md"
    readme.write_text("# no markers\n")
    out = tmp_path / "lb"
    code = cli.main(["leaderboard", "--scenarios", "dlc", "--variants", "aware", "--readme", str(readme),
                     "--out", str(out), "--progress", "off"])
    err = capsys.readouterr().err
    assert code == 2
    assert str(readme) in err and pv.BEGIN in err and pv.END in err
    assert readme.read_text() == "# no markers\n"
    assert not out.exists()  # nothing ran


def test_readme_and_no_readme_exclude_each_other(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        cli.main(["leaderboard", "--readme", "x.md", "--no-readme"])
    assert exc.value.code == 2
    assert "not allowed with" in capsys.readouterr().err
