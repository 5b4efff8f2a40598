"""One outline and two: read, resample, curvature, align, against a collection run."""

import numpy as np
import pytest

import contourmaps
from conftest import AIRPLANES, MPEG7


def circle(m=400, r=3.0, start=0.0):
    t = start + np.linspace(0, 2 * np.pi, m, endpoint=False)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


def test_read_gives_the_outline_a_collection_holds():
    collection = contourmaps.Collection.from_folder(AIRPLANES)
    k = collection.names.index("prop_02")
    outline = contourmaps.read(AIRPLANES / "prop_02.svg")
    assert outline.dtype == np.float64 and outline.shape[1] == 2
    assert np.array_equal(outline, collection.outlines[k])
    # A polyline file reads as its rows, less repeated vertices and a closing repeat.
    path = MPEG7 / "Bone" / "Bone-01.csv"
    rows = np.loadtxt(path, delimiter=",", skiprows=1)
    kept = rows[np.r_[True, np.any(rows[1:] != rows[:-1], axis=1)]]
    while len(kept) > 1 and np.array_equal(kept[0], kept[-1]):
        kept = kept[:-1]
    assert np.array_equal(contourmaps.read(path), kept)


def test_read_annotations_gives_what_collection_takes():
    outline = contourmaps.read(AIRPLANES / "prop_02.svg")
    points, labels = contourmaps.read_annotations(AIRPLANES / "prop_02.labels.csv", outline)
    assert points.shape == (len(labels), 2) and "wing" in labels
    landmarks = contourmaps.read_annotations(AIRPLANES / "prop_02.landmarks.csv")
    assert list(landmarks) == ["nose", "wingtip_left", "wingtip_right", "stab_left",
                               "stab_right", "tail"]
    collection = contourmaps.Collection.from_folder(AIRPLANES)
    k = collection.names.index("prop_02")
    assert collection.landmarks[k] == landmarks
    assert np.array_equal(collection.labels[k][0], points) and collection.labels[k][1] == labels


def test_resample_and_curvature_of_a_circle():
    # Clockwise in, counter-clockwise out; point 0 is the first vertex.
    clockwise = circle(640)[::-1]
    points = contourmaps.resample(clockwise, points=64)
    assert points.shape == (64, 2)
    assert np.allclose(points[0], clockwise[0])
    area = 0.5 * np.sum(points[:, 0] * np.roll(points[:, 1], -1)
                        - np.roll(points[:, 0], -1) * points[:, 1])
    assert area > 0
    k = contourmaps.curvature(points)
    assert k.shape == (64,)
    assert np.allclose(k, 1.0, atol=1e-3)
    assert abs(k.mean() - 1.0) < 1e-12


@pytest.mark.parametrize("features", ["curvature", "turning"])
def test_align_equals_the_pair_of_a_collection_run(features):
    collection = contourmaps.Collection.from_folder(AIRPLANES)
    result = collection.run(points=128, features=features, max_iter=1)
    names = result.names
    i, j = names.index("bizjet_02"), names.index("prop_02")
    a = contourmaps.read(AIRPLANES / "bizjet_02.svg")
    b = contourmaps.read(AIRPLANES / "prop_02.svg")
    pair = contourmaps.align(a, b, points=128, features=features)
    assert pair.features == features and not pair.reflected
    assert pair.map_ab.dtype == np.int32 and pair.map_ab.shape == (128,)
    assert np.array_equal(pair.map_ab, result.initial[i, j])
    assert np.array_equal(pair.map_ba, result.initial[j, i])
    assert np.array_equal(pair.points_a, result.points[i])
    assert np.array_equal(pair.points_b, result.points[j])
    rows = (result.pairs["source"] == "bizjet_02") & (result.pairs["target"] == "prop_02")
    assert result.pairs["dtw_cost"][rows] == [pair.cost]


def test_align_finds_a_shifted_start_and_a_mirror_image():
    bumpy = circle(200) * (1 + 0.3 * np.cos(3 * np.linspace(0, 2 * np.pi, 200,
                                                            endpoint=False)))[:, None]
    bumpy[:50] *= 1.2  # break the symmetry
    shifted = np.roll(bumpy, -40, axis=0)
    pair = contourmaps.align(bumpy, shifted, points=200, features="curvature")
    off = (pair.map_ab - (np.arange(200) - 40) + 100) % 200 - 100
    assert np.median(np.abs(off)) <= 1 and np.abs(off).max() <= 4, off
    mirrored = bumpy * [-1, 1]
    plain = contourmaps.align(bumpy, mirrored, points=100, features="curvature")
    both = contourmaps.align(bumpy, mirrored, points=100, features="curvature",
                             reflections=True)
    assert both.reflected and not plain.reflected and both.cost < plain.cost
