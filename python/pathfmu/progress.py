"""Progress bars for long work, drawn on stderr only when it is a terminal (unless forced).

Every long-running subcommand takes ``--progress {auto,on,off}`` (:func:`add_progress_option`)
and draws its bars through :func:`progress_bar`; ``auto`` (the default) keeps redirected or
captured output free of carriage-return updates.
"""

from __future__ import annotations

import argparse
import sys
from typing import TextIO

PROGRESS_MODES = ("auto", "on", "off")


class ProgressBar:
    """A one-line text progress indicator on a stream (updates at most once per percent)."""

    def __init__(self, label: str, stream: TextIO = sys.stderr, width: int = 30) -> None:
        self.label = label
        self.stream = stream
        self.width = width
        self._last = -1

    def __call__(self, k: int, n: int) -> None:
        pct = int(100 * k / n) if n else 100
        if pct == self._last:
            return
        self._last = pct
        filled = self.width * pct // 100
        self.stream.write(f"\r{self.label} [{'#' * filled}{'.' * (self.width - filled)}] {pct:3d}%")
        if k >= n:
            self.stream.write("\n")
        self.stream.flush()


def progress_bar(label: str, mode: str = "auto", stream: TextIO | None = None) -> ProgressBar | None:
    """The progress bar of one run, or None for no bar.

    ``mode`` is "on" (always, e.g. to force it into a log), "off" (never) or "auto": only when
    the stream it is drawn on (default stderr) is a terminal, so redirected or captured output
    gets no carriage-return updates."""
    stream = sys.stderr if stream is None else stream
    if mode not in PROGRESS_MODES:
        raise ValueError(f"progress mode {mode!r} must be auto, on or off")
    isatty = getattr(stream, "isatty", None)
    show = mode == "on" or (mode == "auto" and callable(isatty) and isatty())
    return ProgressBar(label, stream=stream) if show else None


def add_progress_option(parser: argparse.ArgumentParser) -> None:
    """``--progress {auto,on,off}`` (default auto: bars only when stderr is a terminal)."""
    parser.add_argument("--progress", choices=PROGRESS_MODES, default="auto",
                        help="progress bars on stderr (auto: only when stderr is a terminal)")
