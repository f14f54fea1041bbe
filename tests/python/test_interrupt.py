"""Ctrl-C (KeyboardInterrupt) ends a long synthesis soon and leaves no output folder; a
progress callback that raises ends it with its exception."""
import _thread
import glob
import os
import tempfile
import threading
import time

import pytest

import ebcs
from conftest import GRIPPER, PART


def interrupted_after(delay, **kw):
    fired = {}

    def fire():
        fired["t"] = time.perf_counter()
        _thread.interrupt_main()
    timer = threading.Timer(delay, fire)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            ebcs.synthesize(PART, GRIPPER, samples=200000, seed=1, **kw)
        return time.perf_counter() - fired["t"]
    finally:
        timer.cancel()


@pytest.mark.parametrize("delay", [0.3, 1.0, 1.8])
def test_ctrl_c_stops_a_200k_run_and_leaves_no_folder(tmp_path, delay):
    out = tmp_path / "new" / "run"
    latency = interrupted_after(delay, out=out)
    print(f"interrupted {delay} s in: stopped {latency:.3f} s later")
    assert latency < 2.0
    assert not (tmp_path / "new").exists()


def test_ctrl_c_without_a_folder_leaves_no_temporary_one(tmp_path, monkeypatch):
    # A private temporary folder: the other Python tests, run beside this one by ctest -j,
    # make ebcs-run-* folders of their own in the shared one.
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    pattern = os.path.join(tempfile.gettempdir(), "ebcs-run-*")
    assert glob.glob(pattern) == []
    kept = ebcs.synthesize(PART, GRIPPER, samples=2000, seed=1, threads=1)
    assert len(glob.glob(pattern)) == 1  # the pattern sees a run's folder while it lives
    del kept
    assert glob.glob(pattern) == []
    latency = interrupted_after(0.8)
    assert latency < 2.0
    assert glob.glob(pattern) == []


def test_an_existing_folder_keeps_what_it_had(tmp_path):
    out = tmp_path / "run"
    first = ebcs.synthesize(PART, GRIPPER, samples=3000, seed=1, out=out, threads=1)
    files = sorted(os.listdir(out))
    # A larger run into it, stopped in its sampling (before any stage file would change):
    # the earlier files stay whole.
    def ctrl_c_while_sampling(step, done, total):
        if step == "sampling" and done > 0:
            raise KeyboardInterrupt
    with pytest.raises(KeyboardInterrupt):
        ebcs.synthesize(PART, GRIPPER, samples=200000, seed=1, out=out,
                        progress=ctrl_c_while_sampling)
    assert sorted(os.listdir(out)) == files
    again = ebcs.synthesize(PART, GRIPPER, samples=3000, seed=1, out=out, threads=1)
    assert again.csv == first.csv and all(again.summary["reused"].values())


class Stop(Exception):
    pass


def test_a_raising_progress_callback_stops_the_run(tmp_path):
    def progress(step, done, total):
        if step == "triangulation":
            raise Stop(step)
    with pytest.raises(Stop):
        ebcs.synthesize(PART, GRIPPER, samples=20000, out=tmp_path / "run", progress=progress)
    assert not (tmp_path / "run").exists()


def test_ctrl_c_stops_verify_and_writes_nothing(tmp_path):
    out = tmp_path / "run"
    r = ebcs.synthesize(PART, GRIPPER, samples=4000, seed=3, out=out, threads=1)
    assert r.best is not None
    fired = {}

    def fire():
        fired["t"] = time.perf_counter()
        _thread.interrupt_main()
    timer = threading.Timer(1.0, fire)
    timer.start()
    try:
        # RRT* optimises until its time limit: without the stop it would take 30 s per cage.
        with pytest.raises(KeyboardInterrupt):
            ebcs.verify(r, planner="rrtstar", time_limit=30, cages=1)
        latency = time.perf_counter() - fired["t"]
    finally:
        timer.cancel()
    print(f"verify stopped {latency:.3f} s after the interrupt")
    assert latency < 2.0
    assert not (out / "verify.h5").exists() and not (out / "verify.json").exists()
    assert "verify" not in ebcs.synthesize(PART, GRIPPER, samples=4000, seed=3, out=out,
                                           threads=1).summary
