"""The pairwise stage in pieces (neighbor_pairs, align_pairs in batches, choose_front_end,
assemble_maps, improve) gives a local run's maps exactly; and improve/evaluate on arrays."""

import numpy as np
import pytest

import contourmaps
from conftest import AIRPLANES


@pytest.fixture(scope="module")
def airplanes():
    return contourmaps.Collection.from_folder(AIRPLANES)


def in_pieces(collection, points, neighbors, features, batch):
    """The run's pairwise stage by hand, batch by batch, then improve."""
    resampled = collection.resampled(points)
    pairs = collection.neighbor_pairs(neighbors, points)
    n = len(collection)
    fronts = contourmaps.FRONT_ENDS if features == "auto" else (features,)
    assembled = {}
    for front in fronts:
        parts = [contourmaps.align_pairs(resampled, pairs[s:s + batch], features=front)
                 for s in range(0, len(pairs), batch)]
        assembled[front] = contourmaps.assemble_maps(n, pairs,
                                                     contourmaps.PairMaps.concatenate(parts))
    chosen = features
    if features == "auto":
        chosen, scores = contourmaps.choose_front_end(
            resampled, {f: maps for f, (maps, _) in assembled.items()}, pairs)
        assert list(scores) == [*contourmaps.FRONT_ENDS, "self_ambiguous"]
        assert 0 <= scores["self_ambiguous"] <= 1
    maps, costs = assembled[chosen]
    result = contourmaps.improve(resampled, maps, costs=costs, names=collection.names,
                                 labels=collection.labels, landmarks=collection.landmarks)
    return chosen, result


@pytest.mark.parametrize("points, neighbors, features, batch", [
    (64, None, "auto", 7),
    (48, 4, "auto", 5),
    (64, 6, "turning", 64),
])
def test_pieces_equal_a_local_run(airplanes, points, neighbors, features, batch):
    local = airplanes.run(points=points, neighbors=neighbors, features=features)
    chosen, pieces = in_pieces(airplanes, points, neighbors, features, batch)
    assert chosen == local.front_end
    assert np.array_equal(pieces.points, local.points)
    assert pieces.initial.tobytes() == local.initial.tobytes()
    assert pieces.final.tobytes() == local.final.tobytes()
    if neighbors is not None:
        assert (local.initial[:, :, 0] == -1).any(), "a sparse graph leaves pairs out"
    for name, column in local.pairs.items():
        assert np.array_equal(pieces.pairs[name], column,
                              equal_nan=column.dtype.kind == "f"), name
    assert pieces.iterations == local.iterations


def test_neighbor_pairs(airplanes):
    every = airplanes.neighbor_pairs(None, points=64)
    assert every.shape == (190, 2) and every.dtype == np.int64
    assert (every[:, 0] < every[:, 1]).all()
    sparse = airplanes.neighbor_pairs(3, points=64)
    assert 20 <= len(sparse) < 190
    assert {tuple(p) for p in sparse} <= {tuple(p) for p in every}


def test_improve_on_a_runs_own_maps_gives_its_final_maps(airplanes_result):
    r = airplanes_result
    again = contourmaps.improve(r.points, r.initial, names=r.names)
    assert again.final.tobytes() == r.final.tobytes()
    assert again.front_end is None and again.summary["front_end"] is None
    # Without truth, pairs.csv has no error columns.
    assert list(again.pairs) == ["source", "target", "dtw_cost", "lp_cost", "path"]
    assert np.isnan(again.pairs["dtw_cost"]).all()


def test_evaluate_equals_the_runs_accuracy(airplanes, airplanes_result):
    r = airplanes_result
    accuracy = contourmaps.evaluate(r.points, r.final, labels=airplanes.labels,
                                    landmarks=airplanes.landmarks)
    names = r.names
    rows = [(names.index(s), names.index(t)) for s, t in zip(r.pairs["source"],
                                                            r.pairs["target"])]
    i, j = np.array(rows).T
    assert np.array_equal(accuracy["landmark_error"][i, j], r.pairs["landmark_error_final"])
    assert np.array_equal(accuracy["label_error"][i, j], r.pairs["label_error_final"])
    assert np.isnan(np.diag(accuracy["label_error"])).all()
