"""Progress on stderr that reads right in a terminal and in a log file.

In a terminal a progress bar redraws one line with carriage returns (tqdm's way).  Outside
one (a log file, a pipe, CI) carriage returns would pile up into one long line, so
:func:`stream` gives tqdm a file that writes each state as a line of its own, and
:class:`Steps` prints one plain line per step.  Both show the elapsed time and an estimate
of the time left (ETA) where the amount of work is known.
"""

from __future__ import annotations

import sys
import time


def is_terminal(file=None) -> bool:
    file = sys.stderr if file is None else file
    try:
        return bool(file.isatty())
    except (AttributeError, ValueError):
        return False


class LineStream:
    """A file for tqdm outside a terminal: each redraw (``\\r...``) becomes one line; blank redraws are dropped."""

    def __init__(self, file):
        self.file = file

    def write(self, text: str) -> int:
        state = text.replace("\r", "").strip()
        if state:
            self.file.write(state + "\n")
        return len(text)

    def flush(self) -> None:
        self.file.flush()

    def isatty(self) -> bool:
        return False


def stream(file=None):
    """``file`` (default stderr) for a tqdm bar: itself in a terminal, else a :class:`LineStream` over it."""
    file = sys.stderr if file is None else file
    return file if is_terminal(file) else LineStream(file)


def clock(seconds: float) -> str:
    """``12s``, ``3m05s``, ``1h02m``."""
    seconds = max(0, int(round(seconds)))
    if seconds < 60:
        return f"{seconds}s"
    if seconds < 3600:
        return f"{seconds // 60}m{seconds % 60:02d}s"
    return f"{seconds // 3600}h{seconds % 3600 // 60:02d}m"


class Steps:
    """A job of about ``total`` steps, each announced as it begins: ``DESCRIPTION [3/11] NAME (1m05s elapsed, ETA 2m10s)``.

    The ETA is the mean time of the steps so far times the steps left (steps are not all alike:
    it is an estimate, and says so with ``~``).  A line per step, in a terminal or not.
    """

    def __init__(self, description: str, total: int, file=None):
        self.description, self.total, self.file = description, max(1, int(total)), file
        self.done = 0
        self.started = time.monotonic()

    def step(self, name: str) -> None:
        elapsed = time.monotonic() - self.started
        self.total = max(self.total, self.done + 1)
        timing = f"{clock(elapsed)} elapsed"
        if self.done:
            timing += f", ETA ~{clock(elapsed / self.done * (self.total - self.done))}"
        self.done += 1
        print(
            f"{self.description} [{self.done}/{self.total}] {name} ({timing})",
            file=sys.stderr if self.file is None else self.file,
            flush=True,
        )

    def close(self) -> None:
        print(
            f"{self.description}: done in {clock(time.monotonic() - self.started)}",
            file=sys.stderr if self.file is None else self.file,
            flush=True,
        )
