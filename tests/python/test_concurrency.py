"""The GIL is released while a synthesis computes: other Python threads run, and two
syntheses on two threads run at the same time. (Times are printed, not asserted: the machine
is shared; the interleaving of the two runs' progress is what is asserted.)"""
import threading
import time

import ebcs
from conftest import GRIPPER, PART

N = 30000


def timed_run(events, name, **kw):
    t0 = time.perf_counter()
    r = ebcs.synthesize(PART, GRIPPER, samples=N, seed=4, threads=1,
                        progress=lambda s, d, t: events.append((time.perf_counter(), name, s)),
                        **kw)
    return r, time.perf_counter() - t0


def test_other_python_threads_run_meanwhile():
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)
    t = threading.Thread(target=count)
    t.start()
    events = []
    try:
        _, seconds = timed_run(events, "a")
    finally:
        stop.set()
        t.join()
    start, end = events[0][0], events[-1][0]
    during = [x for x in ticks if start < x < end]
    # With the GIL held for the whole call, no tick could land inside it. (How many land is
    # the machine's business; test_two_syntheses_at_once is the stricter test.)
    assert len(during) >= 10, (len(during), end - start)
    print(f"one run {seconds:.2f} s, {len(during)} ticks of another thread during it")


def test_two_syntheses_at_once():
    events = []
    _, one = timed_run(events, "alone")
    events.clear()
    results, threads = {}, []
    for name in ("a", "b"):
        th = threading.Thread(target=lambda n=name: results.__setitem__(n, timed_run(events, n)))
        threads.append(th)
    t0 = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    both = time.perf_counter() - t0
    assert results["a"][0].csv == results["b"][0].csv  # the same inputs, the same cages
    a = [t for t, n, _ in events if n == "a"]
    b = [t for t, n, _ in events if n == "b"]
    # Each run reports while the other is between its first and last report: they overlap.
    assert min(a) < max(b) and min(b) < max(a)
    assert any(min(a) < t < max(a) for t in b) or any(min(b) < t < max(b) for t in a)
    print(f"one synthesis {one:.2f} s; two at once {both:.2f} s ({both / one:.2f}x one; "
          "the issue's target is under 1.6x on 2 cores)")
