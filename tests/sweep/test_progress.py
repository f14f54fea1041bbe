"""ebcs_sweep.progress: the counts of done and failed cells (a failure record's cells, a
retried one counting as done), the line's elapsed time and estimate (with a fake clock; the
cells done before the start are not part of the rate), and the plain periodic lines of a
batch log.

Run by CTest (tests/sweep/CMakeLists.txt, sweep.Progress) with PYTHONPATH=pipelines/sweep;
needs nothing but Python's standard library."""
import io
import json
import os
import shutil
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "pipelines", "sweep"))
from ebcs_sweep import progress  # noqa: E402
from ebcs_sweep.progress import SweepProgress  # noqa: E402


class Clock:
    def __init__(self, t=1000.0):
        self.t = t

    def __call__(self):
        return self.t


def cells(n):
    return [f"cells/obj{i % 3}/jaw/down/s2000-seed{i}-t1" for i in range(n)]


class Base(unittest.TestCase):
    def setUp(self):
        self.out = tempfile.mkdtemp(prefix="ebcs-progress-test-")
        self.clock = Clock()
        self.stream = io.StringIO()

    def tearDown(self):
        shutil.rmtree(self.out, ignore_errors=True)

    def finish(self, cell):
        d = os.path.join(self.out, cell)
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "summary.json"), "w") as f:
            f.write("{}")

    def fail(self, name, names, status="failed: exit 3", log="logs/x/run.log"):
        path = os.path.join(self.out, "failures", name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            json.dump({"cells": names, "status": status, "log": log}, f)

    def progress(self, names, **kw):
        kw.setdefault("stream", self.stream)
        kw.setdefault("clock", self.clock)
        kw.setdefault("is_tty", False)
        return SweepProgress(self.out, names, **kw)


class Counts(Base):
    def test_done_and_failed(self):
        names = cells(10)
        p = self.progress(names)
        self.assertEqual(p.poll(), (0, 0, 10))
        for c in names[:4]:
            self.finish(c)
        self.assertEqual(p.poll(), (4, 0, 10))
        self.fail("run-a.json", names[5:7])
        self.fail("sub/dir/run-b.json", [names[8] + "/"])  # nested, and a trailing slash
        self.assertEqual(p.poll(), (4, 3, 10))
        self.fail("run-c.json", [os.path.join(self.out, names[9])])  # a full path
        self.assertEqual(p.poll(), (4, 4, 10))
        self.assertEqual(sorted(p.failed_cells()), sorted(names[5:7] + names[8:10]))
        self.assertEqual(p.failed_cells()[names[5]], ("failed: exit 3", "logs/x/run.log"))

    def test_retried_cell_counts_as_done(self):
        names = cells(4)
        p = self.progress(names)
        self.fail("r.json", [names[0], names[1]])
        self.assertEqual(p.poll(), (0, 2, 4))
        self.finish(names[0])  # the retry succeeded
        self.assertEqual(p.poll(), (1, 1, 4))
        self.assertNotIn(names[0], p.failed_cells())

    def test_other_files_and_unknown_cells_ignored(self):
        names = cells(3)
        p = self.progress(names)
        os.makedirs(os.path.join(self.out, "failures"), exist_ok=True)
        with open(os.path.join(self.out, "failures", "half.json"), "w") as f:
            f.write('{"cells": [')  # being written
        with open(os.path.join(self.out, "failures", "note.txt"), "w") as f:
            f.write("x")
        self.fail("other.json", ["cells/not/in/this/sweep"])
        self.assertEqual(p.poll(), (0, 0, 3))

    def test_done_cells_are_not_rescanned(self):
        names = cells(5)
        for c in names[:2]:
            self.finish(c)
        p = self.progress(names)
        self.assertEqual(p.poll(), (2, 0, 5))
        self.assertEqual(len(p._pending), 3)
        # A done cell stays done (its summary is not looked at again).
        os.remove(os.path.join(self.out, names[0], "summary.json"))
        self.assertEqual(p.poll(), (2, 0, 5))

    def test_duplicates_counted_once(self):
        names = cells(3)
        p = self.progress(names + names[:1])
        self.assertEqual(p.poll()[2], 3)


class Line(Base):
    def test_estimate(self):
        names = cells(10000)
        p = self.progress(names)
        self.assertEqual(p.line(), "ebcs-sweep: 0/10000 cells done, 0 failed, 0s elapsed, "
                                   "estimating")
        self.clock.t += 312  # 5m12s
        for c in names[:1234]:
            self.finish(c)
        self.fail("f.json", names[2000:2003])
        # 8763 cells left at 1234 per 312 s: 2216 s.
        self.assertEqual(p.line(), "ebcs-sweep: 1234/10000 cells done, 3 failed, 5m12s elapsed, "
                                   "about 37m left")

    def test_estimating_until_a_cell_is_done(self):
        names = cells(4)
        p = self.progress(names)
        self.clock.t += 75
        self.assertEqual(p.line(), "ebcs-sweep: 0/4 cells done, 0 failed, 1m15s elapsed, "
                                   "estimating")
        self.finish(names[0])
        self.assertEqual(p.line(), "ebcs-sweep: 1/4 cells done, 0 failed, 1m15s elapsed, "
                                   "about 4m left")  # 3 cells at 75 s each: 225 s

    def test_resumed_sweep(self):
        """Cells done before the start are counted but not part of the rate."""
        names = cells(100)
        for c in names[:90]:
            self.finish(c)
        p = self.progress(names)
        self.clock.t += 3600
        self.assertEqual(p.line(), "ebcs-sweep: 90/100 cells done, 0 failed, 1h00m elapsed, "
                                   "estimating")
        for c in names[90:95]:
            self.finish(c)
        # 5 cells in an hour, 5 left: about an hour more.
        self.assertEqual(p.line(), "ebcs-sweep: 95/100 cells done, 0 failed, 1h00m elapsed, "
                                   "about 1h00m left")

    def test_all_done_or_failed(self):
        names = cells(3)
        p = self.progress(names)
        self.clock.t += 42
        for c in names[:2]:
            self.finish(c)
        self.fail("f.json", names[2:])
        self.assertEqual(p.line(), "ebcs-sweep: 2/3 cells done, 1 failed, 42s elapsed")

    def test_texts(self):
        self.assertEqual(progress.duration_text(0), "0s")
        self.assertEqual(progress.duration_text(59.4), "59s")
        self.assertEqual(progress.duration_text(312), "5m12s")
        self.assertEqual(progress.duration_text(7500), "2h05m")
        self.assertEqual(progress.estimate_text(40), "40s")
        self.assertEqual(progress.estimate_text(2216), "37m")
        self.assertEqual(progress.estimate_text(7500), "2h05m")


class Interval(unittest.TestCase):
    def test_from_env(self):
        old = os.environ.get(progress.INTERVAL_ENV)
        try:
            os.environ[progress.INTERVAL_ENV] = "2.5"
            self.assertEqual(progress.interval_from_env(), 2.5)
            p = SweepProgress(tempfile.gettempdir(), [], stream=io.StringIO())
            self.assertEqual(p.interval_s, 2.5)
            self.assertFalse(p.is_tty)  # a StringIO is no terminal
            self.assertEqual(SweepProgress(tempfile.gettempdir(), [], stream=io.StringIO(),
                                           interval_s=7).interval_s, 7)
            for bad in ("", "x", "0", "-3"):
                os.environ[progress.INTERVAL_ENV] = bad
                self.assertEqual(progress.interval_from_env(), progress.DEFAULT_INTERVAL_S)
        finally:
            if old is None:
                os.environ.pop(progress.INTERVAL_ENV, None)
            else:
                os.environ[progress.INTERVAL_ENV] = old


class Batch(Base):
    def lines(self):
        text = self.stream.getvalue()
        self.assertNotIn("\r", text)
        self.assertTrue(text == "" or text.endswith("\n"), repr(text))
        return text.splitlines()

    def test_ticks(self):
        """A line when the counts change, else at least every HEARTBEAT intervals."""
        names = cells(5)
        p = self.progress(names)
        p._printed, p._since_print = p.counts()[:2], 0  # as start() leaves them
        self.assertFalse(p.tick())  # nothing changed
        self.finish(names[0])
        self.assertTrue(p.tick())
        self.assertEqual(len(self.lines()), 1)
        self.assertIn("1/5 cells done", self.lines()[0])
        written = [p.tick() for _ in range(2 * progress.HEARTBEAT)]
        self.assertEqual(written, ([False] * (progress.HEARTBEAT - 1) + [True]) * 2)
        self.fail("f.json", names[1:2])
        self.assertTrue(p.tick())
        self.assertIn("1/5 cells done, 1 failed", self.lines()[-1])

    def test_thread(self):
        """start() and stop() with a small interval: plain lines, the first at once, one
        when a cell is done, and a final one."""
        names = cells(3)
        p = self.progress(names, interval_s=0.02)
        p.start()
        try:
            self.assertEqual(self.lines()[0], "ebcs-sweep: 0/3 cells done, 0 failed, 0s elapsed, "
                                              "estimating")
            self.clock.t += 10
            self.finish(names[0])
            deadline = time.monotonic() + 30
            while "1/3" not in self.stream.getvalue() and time.monotonic() < deadline:
                time.sleep(0.01)
        finally:
            p.stop()
        lines = self.lines()
        self.assertIn("ebcs-sweep: 1/3 cells done, 0 failed, 10s elapsed, about 20s left", lines)
        self.assertEqual(lines[-1], "ebcs-sweep: 1/3 cells done, 0 failed, 10s elapsed, "
                                    "about 20s left")
        self.assertFalse(p._thread.is_alive())
        p.stop()  # once only
        self.assertEqual(self.lines(), lines)

    def test_stop_without_start(self):
        names = cells(2)
        p = self.progress(names)
        self.finish(names[0])
        self.finish(names[1])
        p.stop()
        self.assertEqual(self.lines(), ["ebcs-sweep: 2/2 cells done, 0 failed, 0s elapsed"])


class Terminal(Base):
    def test_rewrites_one_line(self):
        names = cells(2)
        p = self.progress(names, is_tty=True)
        p.start()
        p.stop()
        text = self.stream.getvalue()
        self.assertTrue(text.startswith("\rebcs-sweep: 0/2"), repr(text))
        self.assertTrue(text.endswith("\n"))
        self.assertEqual(text.count("\n"), 1)

    def test_shorter_line_blanks_the_rest(self):
        p = self.progress(cells(1), is_tty=True)
        p._show("x" * 20)
        p._show("y" * 5, final=True)
        self.assertEqual(self.stream.getvalue(), "\r" + "x" * 20 + "\r" + "y" * 5 + " " * 15 + "\n")


if __name__ == "__main__":
    unittest.main(verbosity=2)
