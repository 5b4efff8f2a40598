"""Bad input raises contourmaps.Error (a ValueError) with the library's message, never a crash."""

import numpy as np
import pytest

import contourmaps
from contourmaps import Error

SQUARE = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 3.0], [0.0, 3.0]])


def star(k, m=60):
    t = np.linspace(0, 2 * np.pi, m, endpoint=False)
    r = 3 + np.cos(3 * t + k) + 0.3 * np.sin(5 * t)
    return np.column_stack([r * np.cos(t), r * np.sin(t)])


@pytest.fixture(scope="module")
def small():
    """A run on three stars at 16 points: its points and maps."""
    result = contourmaps.Collection([star(k) for k in range(3)]).run(points=16,
                                                                    features="curvature")
    return result.points, result.initial


def test_error_is_a_value_error():
    assert issubclass(Error, ValueError)


@pytest.mark.parametrize("bad, message", [
    (SQUARE.ravel(), "expected an (m, 2) array"),
    (np.zeros((4, 3)), "expected an (m, 2) array"),
    (SQUARE.astype(complex), "expected a numeric array, got dtype complex128"),
    (np.array([["a", "b"], ["c", "d"], ["e", "f"]]), "expected a numeric array"),
    (SQUARE > 1, "got dtype bool"),
])
def test_wrong_shape_or_dtype(bad, message):
    with pytest.raises(Error, match=message.replace("(", r"\(").replace(")", r"\)")):
        contourmaps.resample(bad)
    with pytest.raises(Error):
        contourmaps.align(bad, SQUARE)


def test_nan_and_too_few_points_name_the_point_and_the_outline():
    nan = SQUARE.copy()
    nan[2, 1] = np.nan
    with pytest.raises(Error, match=r"^b:3: point \(4, NaN\) is not finite$"):
        contourmaps.align(SQUARE, nan)
    with pytest.raises(Error, match=r"^a: outline has 2 distinct point\(s\), need at least 3$"):
        contourmaps.align(SQUARE[:2], SQUARE)
    with pytest.raises(Error, match="zero area"):
        contourmaps.resample([[0, 0], [1, 1], [2, 2]])
    with pytest.raises(Error, match="crosses itself"):
        contourmaps.resample([[0, 0], [2, 2], [2, 0], [0, 2]])
    with pytest.raises(Error, match=r"outline 'shape_1'.*expected an \(m, 2\)"):
        contourmaps.Collection([SQUARE, SQUARE[0], SQUARE])
    with pytest.raises(Error, match=r"^shape_2:1: point \(NaN, 0\) is not finite$"):
        contourmaps.Collection([SQUARE, SQUARE, [[np.nan, 0], [1, 0], [0, 1]]])
    with pytest.raises(Error, match="curvature needs at least 3 points"):
        contourmaps.curvature(SQUARE[:2])


def test_options_out_of_range_are_named_by_keyword():
    with pytest.raises(Error, match=r"^invalid points: 4 is outside 8\.\.=8192$"):
        contourmaps.align(SQUARE, SQUARE, points=4)
    with pytest.raises(Error, match="invalid points: -1 is not a count"):
        contourmaps.resample(SQUARE, points=-1)
    with pytest.raises(Error, match='invalid features: "fourier" is not one of'):
        contourmaps.align(SQUARE, SQUARE, features="fourier")
    with pytest.raises(Error, match='invalid refine: "sharp" is not one of none, elastic'):
        contourmaps.align(SQUARE, SQUARE, refine="sharp")
    with pytest.raises(Error, match="invalid step_penalty"):
        contourmaps.align(SQUARE, SQUARE, step_penalty=-1.0)
    collection = contourmaps.Collection([star(k) for k in range(3)])
    with pytest.raises(Error, match="invalid neighbors: 1 is below 2"):
        collection.run(neighbors=1)
    with pytest.raises(Error, match='invalid method: "best" is not one of direct'):
        collection.run(method="best")
    with pytest.raises(Error, match="invalid threshold"):
        collection.run(threshold=float("nan"))
    with pytest.raises(Error, match="invalid threads: 0"):
        collection.run(threads=0)


def test_collections_refuse_duplicates_and_mismatches():
    with pytest.raises(Error, match='two shapes named "a"'):
        contourmaps.Collection([SQUARE, SQUARE, SQUARE], names=["a", "b", "a"])
    with pytest.raises(Error, match="2 names for 3 shapes"):
        contourmaps.Collection([SQUARE, SQUARE, SQUARE], names=["a", "b"])
    with pytest.raises(Error, match="cannot name a file"):
        contourmaps.Collection([SQUARE, SQUARE, SQUARE], names=["a", "b", "../c"])
    with pytest.raises(Error, match="labels: 2 entries for 3 shapes"):
        contourmaps.Collection([SQUARE] * 3, labels=[None, None])
    with pytest.raises(Error, match="2 labelled points but 1 label names"):
        contourmaps.Collection([SQUARE] * 3, labels=[(SQUARE[:2], ["x"]), None, None])


def test_maps_out_of_range_and_mismatched_sizes(small):
    points, maps = small
    bad = maps.copy()
    bad[0, 1, 5] = 16
    with pytest.raises(Error, match=r"^inconsistent maps: map 0→1 sends a point to 16, "
                                    r"shape 1 has 16 points$"):
        contourmaps.improve(points, bad)
    bad[0, 1, 5] = -3
    with pytest.raises(Error, match=r"maps\[0, 1, 5\] = -3 is not a point index"):
        contourmaps.improve(points, bad)
    with pytest.raises(Error, match=r"maps has shape \(3, 3, 8\); the points give 3 shapes of "
                                    r"16 points, so \(3, 3, 16\)"):
        contourmaps.improve(points, maps[:, :, :8])
    with pytest.raises(Error, match="expected an integer array, got dtype float64"):
        contourmaps.improve(points, maps.astype(float))
    diagonal = maps.copy()
    diagonal[1, 1] = np.roll(diagonal[1, 1], 1)
    with pytest.raises(Error, match=r"maps\[1, 1\] is not the identity"):
        contourmaps.evaluate(points, diagonal)
    one_way = maps.copy()
    one_way[2, 0] = -1
    with pytest.raises(Error, match="inconsistent maps"):
        contourmaps.improve(points, one_way)
    nan = points.copy()
    nan[1, 3, 0] = np.inf
    with pytest.raises(Error, match=r"points\[1, 3\] = \(inf, .*\) is not finite"):
        contourmaps.improve(nan, maps)
    with pytest.raises(Error, match=r"expected an \(n, N, 2\) array"):
        contourmaps.improve(points[:2], maps)
    with pytest.raises(Error, match=r"costs has shape \(2, 2\), expected \(3, 3\)"):
        contourmaps.improve(points, maps, costs=np.zeros((2, 2)))
    with pytest.raises(Error, match=r"pair \(1, 0\) is not two shapes i < j among 3"):
        contourmaps.align_pairs(points, [[1, 0]], features="curvature")
    with pytest.raises(Error, match=r"pair \(0, 3\) is not two shapes"):
        contourmaps.align_pairs(points, [[0, 3]], features="curvature")
    with pytest.raises(Error, match="align_pairs aligns under one front end"):
        contourmaps.align_pairs(points, [[0, 1]], features="auto")


def test_files_that_cannot_be_read(tmp_path):
    with pytest.raises(OSError, match="cannot access"):
        contourmaps.read(tmp_path / "missing.svg")
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n0,0\n1,abc\n0,1\n")
    with pytest.raises(Error, match=r'bad\.csv:3: coordinate "abc" is not a number'):
        contourmaps.read(bad)
    with pytest.raises(Error, match="not an outline file"):
        contourmaps.read(tmp_path / "notes.md")
    with pytest.raises(Error, match="not an annotation file"):
        contourmaps.read_annotations(bad)
    for k in range(2):
        np.savetxt(tmp_path / f"s{k}.csv", star(k), delimiter=",", header="x,y", comments="")
    bad.rename(tmp_path / "bad.txt.keep")
    with pytest.raises(Error, match="found 2 shapes, need at least 3"):
        contourmaps.Collection.from_folder(tmp_path)
    (tmp_path / "bad.txt.keep").rename(bad)
    np.savetxt(tmp_path / "s2.csv", star(2), delimiter=",", header="x,y", comments="")
    with pytest.raises(Error, match=r"bad\.csv:3"):
        contourmaps.Collection.from_folder(tmp_path)
    kept = contourmaps.Collection.from_folder(tmp_path, skip_bad=True)
    assert kept.names == ["s0", "s1", "s2"]
    assert [(f.endswith("bad.csv"), "abc" in e) for f, e in kept.skipped] == [(True, True)]
    assert kept.run(points=16, features="curvature").summary["skipped"][0]["file"].endswith(
        "bad.csv")


def copy_planes(folder, count, start=0):
    """``count`` airplane SVGs from data/airplanes into ``folder``; their names."""
    from conftest import AIRPLANES

    folder.mkdir(parents=True, exist_ok=True)
    files = sorted(AIRPLANES.glob("*.svg"))[start:start + count]
    for f in files:
        (folder / f.name).write_bytes(f.read_bytes())
    return [f.stem for f in files]


def test_bad_folders_name_the_problem(tmp_path):
    with pytest.raises(OSError, match=r"cannot access .*missing: No such file"):
        contourmaps.Collection.from_folder(tmp_path / "missing")
    (tmp_path / "notes.txt.md").write_text("not a folder")
    with pytest.raises(OSError, match="Not a directory"):
        contourmaps.Collection.from_folder(tmp_path / "notes.txt.md")
    # Class subfolders without recursive=True: refused, saying how to read them.
    classes = tmp_path / "classes"
    copy_planes(classes / "a", 2)
    copy_planes(classes / "b", 2, start=2)
    with pytest.raises(Error, match=r"classes: found 0 shapes, need at least 3 .*2 subfolders "
                                    r"not read: add recursive=True to read them$"):
        contourmaps.Collection.from_folder(classes)
    assert contourmaps.Collection.from_folder(classes, recursive=True).classes == [
        "a", "a", "b", "b"]
    # Two files with one stem.
    twice = tmp_path / "twice"
    names = copy_planes(twice, 3)
    (twice / f"{names[0]}.csv").write_text("0,0\n1,0\n1,1\n0,1\n")
    with pytest.raises(Error, match=f'two shape files named "{names[0]}": .*; rename one'):
        contourmaps.Collection.from_folder(twice)
    # An annotation far from its outline: the file, the line and the distance.
    far = tmp_path / "far"
    names = copy_planes(far, 3)
    (far / f"{names[1]}.labels.csv").write_text("x,y,label\n1e5,1e5,wing\n")
    with pytest.raises(Error, match=rf"{names[1]}\.labels\.csv:2: point \(100000, 100000\) "
                                    r"lies .* from the outline"):
        contourmaps.Collection.from_folder(far)
    # A broken SVG among good ones, and skip_bad=True keeping the rest.
    broken = tmp_path / "broken"
    copy_planes(broken, 3)
    (broken / "torn.svg").write_text("<svg xmlns='http://www.w3.org/2000/svg'><path d='M 0 0")
    with pytest.raises(Error, match=r"torn\.svg"):
        contourmaps.Collection.from_folder(broken)
    assert len(contourmaps.Collection.from_folder(broken, skip_bad=True)) == 3


def test_bad_outputs_name_the_problem(tmp_path):
    collection = contourmaps.Collection([star(k) for k in range(3)])
    result = collection.run(points=16, features="curvature")
    with pytest.raises(Error, match=r'^invalid pairs: no shape named "x"$'):
        result.write(tmp_path / "out", pairs=[("x", "shape_1")])
    with pytest.raises(Error, match="is both source and target"):
        result.write(tmp_path / "out", pairs=[("shape_1", "shape_1")])
    direct = collection.run(points=16, features="curvature", method="direct")
    with pytest.raises(Error, match="^invalid method: direct solves no LP to export"):
        direct.write(tmp_path / "out", export_lp=True)
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "thesis.tex").write_text("keep me")
    with pytest.raises(Error, match="mine"):
        result.write(tmp_path / "mine")
    assert (tmp_path / "mine" / "thesis.tex").read_text() == "keep me"
    with pytest.raises(OSError):
        result.write("/proc/no/such/place")
