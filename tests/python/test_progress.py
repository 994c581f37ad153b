"""The runner's progress bar is drawn only on a terminal unless forced (no FMUs needed)."""

from __future__ import annotations

import io

import pytest

from pathfmu.progress import ProgressBar, progress_bar


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_auto_draws_only_on_a_terminal() -> None:
    assert progress_bar("run", "auto", stream=io.StringIO()) is None
    assert isinstance(progress_bar("run", "auto", stream=_Tty()), ProgressBar)


def test_on_forces_and_off_suppresses() -> None:
    log = io.StringIO()
    bar = progress_bar("run", "on", stream=log)
    assert bar is not None
    bar(1, 2)
    bar(2, 2)
    assert log.getvalue().endswith("100%\n")
    assert progress_bar("run", "off", stream=_Tty()) is None


def test_unknown_mode_is_rejected() -> None:
    with pytest.raises(ValueError, match="auto, on or off"):
        progress_bar("run", "sometimes")
