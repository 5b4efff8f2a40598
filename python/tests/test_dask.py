"""examples/dask_pairs.py on a LocalCluster of 2 worker processes equals a local run."""

import importlib.util

import pytest

from conftest import AIRPLANES, ROOT

pytest.importorskip("distributed")


def example():
    path = ROOT / "python" / "examples" / "dask_pairs.py"
    spec = importlib.util.spec_from_file_location("dask_pairs", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.dask
def test_dask_example_equals_a_local_run():
    # Small: 64 points, a 5-neighbour graph, auto (three front ends on the cluster), batches
    # of 16 pairs spread over both workers.
    report = example().compare(str(AIRPLANES), points=64, features="auto", neighbors=5,
                               batch=16)
    assert report["shapes"] == 20 and report["pairs"] > 16
    assert report["front_end"] == report["local_front_end"]
    assert report["initial_equal"]
    assert report["final_equal"]
