"""The GIL is released while computing, and Ctrl-C stops a long run with KeyboardInterrupt."""

import signal
import subprocess
import sys
import textwrap
import threading
import time

import numpy as np
import pytest

import contourmaps
from conftest import ROOT, mpeg7_outlines


def test_python_runs_while_another_thread_aligns():
    names, outlines = mpeg7_outlines(2)
    a, b = outlines
    expected = contourmaps.align(a, b, points=64, features="curvature")
    inside = {}
    done = threading.Event()

    def long_alignment():
        inside["start"] = time.perf_counter()
        # Three front ends at 1024 points: far longer than a switch interval.
        inside["pair"] = contourmaps.align(a, b, points=1024, features="auto", threads=1)
        inside["end"] = time.perf_counter()
        done.set()

    worker = threading.Thread(target=long_alignment)
    worker.start()
    ticks = []
    mine = []
    while not done.is_set():
        ticks.append(time.perf_counter())
        if len(mine) < 3:
            # A second alignment at once, on this thread.
            mine.append(contourmaps.align(a, b, points=64, features="curvature", threads=1))
    worker.join()
    start, end = inside["start"], inside["end"]
    assert end - start > 0.1, "the long alignment was too short to tell"
    during = [t for t in ticks if start < t < end]
    gaps = np.diff([start, *during, end])
    # Holding the GIL through the call would leave one gap as long as the call itself.
    assert gaps.max() < 0.5 * (end - start), f"this thread stalled {gaps.max():.3f} s"
    assert all(np.array_equal(m.map_ab, expected.map_ab) for m in mine)
    assert inside["pair"].map_ab.shape == (1024,)


def test_two_threads_get_the_results_of_one():
    names, outlines = mpeg7_outlines(4)
    results = [None, None]

    def work(k):
        results[k] = contourmaps.align(outlines[2 * k], outlines[2 * k + 1], points=128,
                                       features="auto")

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(2):
        alone = contourmaps.align(outlines[2 * k], outlines[2 * k + 1], points=128,
                                  features="auto", threads=1)
        assert np.array_equal(results[k].map_ab, alone.map_ab)
        assert results[k].cost == alone.cost


CHILD = textwrap.dedent("""
    import sys, time
    sys.path.insert(0, {tests!r})
    import contourmaps
    from conftest import mpeg7_outlines
    names, outlines = mpeg7_outlines(120)
    collection = contourmaps.Collection(outlines, names)
    print("ready", flush=True)
    start = time.perf_counter()
    try:
        collection.run(points=256, features="auto")
        print("finished", flush=True)
    except KeyboardInterrupt:
        print("interrupted", round(time.perf_counter() - start, 3), flush=True)
""")


@pytest.mark.skipif(sys.platform == "win32", reason="SIGINT is POSIX")
def test_ctrl_c_stops_a_long_run_promptly():
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD.format(tests=str(ROOT / "python" / "tests"))],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        sent = time.perf_counter()
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=60)
        stopped = time.perf_counter() - sent
    finally:
        child.kill()
    assert "finished" not in out, "the run ended before the signal; make it longer"
    assert out.startswith("interrupted"), (out, err)
    # 120 shapes × 3 front ends is 21,420 alignments, tens of seconds on 2 cores; the signal
    # stops it within the pairs in flight.
    assert stopped < 5.0, f"took {stopped:.1f} s to stop"
