"""Python's Result equals what `contourmaps run` writes on data/airplanes, exactly."""

import csv
import json
import math

import numpy as np

import contourmaps
from conftest import AIRPLANES


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def without_timings(summary):
    return {k: v for k, v in summary.items() if k != "timings"}


def test_names_and_points_equal_the_points_folder(airplanes_cli, airplanes_result):
    files = sorted(p.stem for p in (airplanes_cli / "points").glob("*.csv"))
    assert airplanes_result.names == files
    points = airplanes_result.points
    assert points.shape == (20, 256, 2) and points.dtype == np.float64
    for k, name in enumerate(files):
        header, rows = read_csv(airplanes_cli / "points" / f"{name}.csv")
        assert header == ["x", "y"]
        written = np.array([[float(x), float(y)] for x, y in rows])
        assert np.array_equal(points[k], written), name


def test_maps_equal_the_npy_files(airplanes_cli, airplanes_result):
    for stem, maps in [("initial", airplanes_result.initial), ("final", airplanes_result.final)]:
        written = np.load(airplanes_cli / "maps" / f"{stem}.npy")
        assert maps.dtype == np.int32 and written.dtype == np.int32
        assert maps.shape == (20, 20, 256)
        assert np.array_equal(maps, written), stem
        # The identity on the diagonal, as in the file.
        assert np.array_equal(maps[3, 3], np.arange(256))
    assert not np.array_equal(airplanes_result.initial, airplanes_result.final)


def test_pairs_equal_pairs_csv_column_by_column(airplanes_cli, airplanes_result):
    header, rows = read_csv(airplanes_cli / "pairs.csv")
    pairs = airplanes_result.pairs
    assert list(pairs) == header
    assert len(rows) == 380
    for c, name in enumerate(header):
        cells = [row[c] for row in rows]
        column = pairs[name]
        assert column.shape == (380,)
        if name in ("source", "target", "path"):
            assert column.dtype.kind == "U"
            assert column.tolist() == cells, name
        else:
            assert column.dtype == np.float64
            expected = np.array([float(v) if v else math.nan for v in cells])
            assert np.array_equal(column, expected, equal_nan=True), name


def test_iterations_and_summary_equal_the_files(airplanes_cli, airplanes_result):
    header, rows = read_csv(airplanes_cli / "iterations.csv")
    iterations = airplanes_result.iterations
    assert [list(it) for it in iterations] == [header] * len(rows)
    for it, row in zip(iterations, rows):
        for name, cell in zip(header, row):
            assert it[name] == (int(cell) if name in ("iteration", "lp_constraints",
                                                      "maps_changed") else float(cell))
    written = json.loads((airplanes_cli / "summary.json").read_text())
    assert without_timings(airplanes_result.summary) == without_timings(written)
    assert airplanes_result.front_end == written["front_end"]["features"]


def test_write_writes_what_the_cli_writes(airplanes_cli, airplanes_result, tmp_path):
    out = tmp_path / "python_out"
    airplanes_result.write(out)
    ours = sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file())
    theirs = sorted(p.relative_to(airplanes_cli) for p in airplanes_cli.rglob("*") if p.is_file())
    assert ours == theirs
    assert any(str(p).startswith("transfer/") for p in ours) and "report.html" in map(str, ours)
    for path in ours:
        a, b = (out / path).read_bytes(), (airplanes_cli / path).read_bytes()
        if path.name == "summary.json":
            assert without_timings(json.loads(a)) == without_timings(json.loads(b))
        else:
            assert a == b, path
    # An earlier output is replaced, as by the CLI; the input folder is refused.
    airplanes_result.write(out, render=False)
    assert not (out / "report.html").exists()
    try:
        airplanes_result.write(AIRPLANES)
    except contourmaps.Error as e:
        assert "input folder" in str(e)
    else:
        raise AssertionError("writing into the input folder was accepted")


def test_refine_elastic_equals_the_cli(cli, tmp_path):
    from conftest import run_cli

    out = tmp_path / "refined"
    run_cli(cli, "run", str(AIRPLANES), "--out", str(out), "--no-render", "--points", "64",
            "--features", "curvature", "--refine", "elastic")
    result = contourmaps.Collection.from_folder(AIRPLANES).run(points=64, features="curvature",
                                                               refine="elastic")
    assert np.array_equal(result.final, np.load(out / "maps" / "final.npy"))
    assert np.array_equal(result.initial, np.load(out / "maps" / "initial.npy"))
    header, rows = read_csv(out / "pairs.csv")
    assert list(result.pairs) == header and "refined" in header
    refined = [row[header.index("refined")] for row in rows]
    assert [{True: "true", False: "false", None: ""}[v] for v in result.pairs["refined"]] == \
        refined
    costs = [float(row[header.index("elastic_cost")]) for row in rows]
    assert np.array_equal(result.pairs["elastic_cost"], costs)
    assert result.summary["options"]["refine"] == "elastic"
    i, j = result.names.index("bizjet_02"), result.names.index("prop_02")
    pair = contourmaps.align(contourmaps.read(AIRPLANES / "bizjet_02.svg"),
                             contourmaps.read(AIRPLANES / "prop_02.svg"), points=64,
                             features="curvature", refine="elastic")
    assert np.array_equal(pair.map_ab, result.initial[i, j]) and pair.elastic_cost > 0


def test_anchors_and_morphometrics_options_equal_the_cli(cli, tmp_path):
    from conftest import run_cli

    out = tmp_path / "anchored"
    run_cli(cli, "run", str(AIRPLANES), "--out", str(out), "--no-render", "--points", "64",
            "--features", "curvature", "--anchors", "nose,tail", "--reference", "prop_02",
            "--tps-points", "16")
    result = contourmaps.Collection.from_folder(AIRPLANES).run(
        points=64, features="curvature", anchors=["nose", "tail"], reference="prop_02",
        tps_points=16)
    assert np.array_equal(result.final, np.load(out / "maps" / "final.npy"))
    mine = tmp_path / "mine"
    result.write(mine, render=False)
    for path in sorted(p.relative_to(out) for p in out.rglob("*") if p.is_file()):
        if path.name != "summary.json":
            assert (mine / path).read_bytes() == (out / path).read_bytes(), path
    with np.testing.assert_raises_regex(contourmaps.Error, "reference"):
        contourmaps.Collection.from_folder(AIRPLANES).run(points=16, reference="nobody")
