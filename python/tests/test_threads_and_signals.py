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
    started = threading.Event()
    done = threading.Event()

    def long_alignment():
        started.set()
        # Three front ends at 1024 points: hundreds of this thread's small alignments.
        inside["pair"] = contourmaps.align(a, b, points=1024, features="auto", threads=1)
        done.set()

    worker = threading.Thread(target=long_alignment)
    worker.start()
    started.wait()
    # A call that held the GIL would keep this thread from running until it returned, so
    # none of these alignments could finish while the long one is still in flight.
    mine = contourmaps.align(a, b, points=64, features="curvature", threads=1)
    finished_during = not done.is_set()
    worker.join()
    assert finished_during, "this thread could not run while the other aligned"
    assert np.array_equal(mine.map_ab, expected.map_ab)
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
    import signal, sys, time
    # A child of a background job starts with SIGINT ignored; Ctrl-C's handler, as in a terminal.
    signal.signal(signal.SIGINT, signal.default_int_handler)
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
def test_ctrl_c_stops_a_long_run():
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD.format(tests=str(ROOT / "python" / "tests"))],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        child.send_signal(signal.SIGINT)
        # A hang guard, not a measurement: the signal stops the run within the pairs in
        # flight, far sooner.
        out, err = child.communicate(timeout=120)
    finally:
        child.kill()
    assert "finished" not in out, "the run ended before the signal; make it longer"
    assert out.startswith("interrupted"), (out, err)
