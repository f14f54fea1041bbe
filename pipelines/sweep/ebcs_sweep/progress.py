"""A sweep's progress while Snakemake runs: how many cells are done, how many failed, and
about how long the rest will take, as one line on the driver's stderr.

A cell is done when <out>/<cell>/summary.json exists; it failed when a failure record names
it (every *.json under <out>/failures/, recursively, holds {"cells": [...], "status": ...,
"log": ...}) and it is not done (a retry that succeeded wins). On a terminal the line is
rewritten in place about every second; in a batch log a plain line is printed every
interval (30 s, or EBCS_SWEEP_PROGRESS_INTERVAL seconds) when something changed, and at
least every HEARTBEAT intervals. Python's standard library only.

    progress = SweepProgress(out, [Plan.cell_dir(*c) for c in plan.cells()])
    progress.start()
    try:
        run snakemake
    finally:
        progress.stop()
"""
from __future__ import annotations

import os
import sys
import threading
import time

from .failures import records

INTERVAL_ENV = "EBCS_SWEEP_PROGRESS_INTERVAL"
DEFAULT_INTERVAL_S = 30.0
TTY_INTERVAL_S = 1.0
HEARTBEAT = 5  # batch mode: a line at least every HEARTBEAT intervals, changed or not
PREFIX = "ebcs-sweep"


def duration_text(s: float) -> str:
    """'12s', '5m12s', '2h05m'."""
    s = max(0, int(round(s)))
    if s < 60:
        return f"{s}s"
    if s < 3600:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s // 3600}h{s % 3600 // 60:02d}m"


def estimate_text(s: float) -> str:
    """A time left, as coarse as it is uncertain: '40s', '36m', '2h05m'."""
    s = max(0, int(round(s)))
    if s < 60:
        return f"{s}s"
    if s < 3600:
        return f"{int(round(s / 60))}m"
    return f"{s // 3600}h{s % 3600 // 60:02d}m"


def interval_from_env(default: float = DEFAULT_INTERVAL_S) -> float:
    text = os.environ.get(INTERVAL_ENV, "").strip()
    if not text:
        return default
    try:
        v = float(text)
    except ValueError:
        return default
    return v if v > 0 else default


def _norm(cell: str) -> str:
    return os.path.normpath(str(cell)).replace(os.sep, "/")


class SweepProgress:
    """Counts a sweep's done and failed cells and reports them (see the module's text).

    out_dir: the sweep's output folder; cell_dirs: the cells' folders relative to it;
    stream: where lines go (sys.stderr by default); interval_s: batch-mode interval (None:
    EBCS_SWEEP_PROGRESS_INTERVAL or 30 s); is_tty: rewrite one line in place (None:
    stream.isatty()); clock: seconds, monotonic (time.monotonic), for elapsed time and the
    estimate. The rate behind the estimate counts only cells done after construction (a
    resumed sweep's finished cells are not part of it)."""

    def __init__(self, out_dir, cell_dirs, stream=None, interval_s=None, is_tty=None,
                 clock=time.monotonic):
        self.out_dir = os.fspath(out_dir)
        self.cells = list(dict.fromkeys(_norm(c) for c in cell_dirs))
        self.total = len(self.cells)
        self.stream = sys.stderr if stream is None else stream
        self.interval_s = float(interval_s) if interval_s is not None else interval_from_env()
        if is_tty is None:
            try:
                is_tty = bool(self.stream.isatty())
            except (AttributeError, ValueError, OSError):
                is_tty = False
        self.is_tty = is_tty
        self.clock = clock
        self._lock = threading.Lock()
        self._pending = list(self.cells)  # not yet seen done, in order
        self._done: set[str] = set()
        self._failures: dict[str, tuple[str, str]] = {}  # cell -> (status, log), not done
        self._thread = None
        self._wake = threading.Event()
        self._stopped = False
        self._printed = None  # (done, failed) of the last plain line
        self._since_print = 0
        self._width = 0  # the last in-place line's length
        self.start_time = clock()
        self.poll()
        self.done_at_start = len(self._done)

    # -- counting --------------------------------------------------------------------------

    def poll(self):
        """Rescans the cells not yet done and the failure records: (done, failed, total)."""
        with self._lock:
            still = []
            for c in self._pending:
                if os.path.exists(os.path.join(self.out_dir, c, "summary.json")):
                    self._done.add(c)
                else:
                    still.append(c)
            self._pending = still
            named = self._scan_failures()
            self._failures = {c: v for c, v in named.items() if c not in self._done}
            return len(self._done), len(self._failures), self.total

    def _scan_failures(self):
        known = set(self.cells)
        named = {}
        for rec in records(self.out_dir):
            status, log = str(rec.get("status", "failed")), str(rec.get("log", ""))
            for c in rec["cells"]:
                c = str(c)
                if os.path.isabs(c):  # a cell named by its full path
                    c = os.path.relpath(c, self.out_dir)
                c = _norm(c)
                if c in known:
                    named[c] = (status, log)
        return named

    def counts(self):
        """(done, failed, total) as of the last poll."""
        with self._lock:
            return len(self._done), len(self._failures), self.total

    def failed_cells(self):
        """{cell: (status, log)} of the cells failed and not done, as of the last poll."""
        with self._lock:
            return dict(self._failures)

    # -- text ------------------------------------------------------------------------------

    def line(self, refresh=True):
        """'ebcs-sweep: 1234/10000 cells done, 3 failed, 5m12s elapsed, about 36m left'
        (polls first unless refresh is False)."""
        done, failed, total = self.poll() if refresh else self.counts()
        elapsed = max(0.0, self.clock() - self.start_time)
        text = (f"{PREFIX}: {done}/{total} cells done, {failed} failed, "
                f"{duration_text(elapsed)} elapsed")
        left = total - done - failed
        if left <= 0:
            return text
        since = done - self.done_at_start
        if since <= 0 or elapsed <= 0:
            return text + ", estimating"
        return text + f", about {estimate_text(left * elapsed / since)} left"

    # -- reporting -------------------------------------------------------------------------

    def _write(self, text):
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):
            pass  # a closed or broken stream must not stop the sweep

    def _show(self, text, final=False):
        if self.is_tty:
            pad = " " * max(0, self._width - len(text))
            self._width = len(text)
            self._write("\r" + text + pad + ("\n" if final else ""))
        else:
            self._write(text + "\n")

    def tick(self):
        """One interval of the reporting thread: polls, and shows the line (on a terminal
        always; in a batch log when the counts changed or HEARTBEAT intervals went by
        without a line). Returns whether a line was written."""
        done, failed, _ = self.poll()
        text = self.line(refresh=False)
        if self.is_tty:
            self._show(text)
            return True
        self._since_print += 1
        if (done, failed) != self._printed or self._since_print >= HEARTBEAT:
            self._printed = (done, failed)
            self._since_print = 0
            self._show(text)
            return True
        return False

    def _run(self):
        wait = TTY_INTERVAL_S if self.is_tty else self.interval_s
        while not self._wake.wait(wait):
            self.tick()

    def start(self):
        """Shows the first line and starts the daemon thread that reports."""
        if self._thread is not None or self._stopped:
            return self
        text = self.line()
        self._printed = self.counts()[:2]
        self._since_print = 0
        self._show(text)
        self._thread = threading.Thread(target=self._run, name="ebcs-sweep-progress", daemon=True)
        self._thread.start()
        return self

    def stop(self):
        """Stops the thread and shows the final line (ended by a newline), once."""
        if self._stopped:
            return
        self._stopped = True
        self._wake.set()
        if self._thread is not None:
            self._thread.join()
        self._show(self.line(), final=True)

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()
        return False
