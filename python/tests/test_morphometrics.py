"""The morphometric results and TPS files from Python: Result.corresponded, Result.reference
and Result.procrustes() equal the files `contourmaps run` writes; read_tps / write_tps
round-trip the repository's TPS files number for number."""

import csv
import json

import numpy as np
import pytest

import contourmaps
from conftest import ROOT

TPS = sorted((ROOT / "data" / "tps").glob("*.tps"))


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def test_corresponded_equals_corresponded_npy(airplanes_cli, airplanes_result):
    written = np.load(airplanes_cli / "corresponded" / "corresponded.npy")
    corresponded = airplanes_result.corresponded
    assert corresponded.dtype == np.float64 and corresponded.shape == written.shape
    assert corresponded.shape[0] == 20 and corresponded.shape[2] == 2
    assert np.array_equal(corresponded, written)
    summary = json.loads((airplanes_cli / "corresponded" / "summary.json").read_text())
    assert airplanes_result.reference == summary["reference"]
    # The reference keeps its own points, in its own order.
    r = airplanes_result.names.index(airplanes_result.reference)
    assert np.array_equal(corresponded[r], airplanes_result.points[r])


def test_procrustes_equals_the_corresponded_folder(airplanes_cli, airplanes_result):
    fit = airplanes_result.procrustes()
    folder = airplanes_cli / "corresponded"
    aligned = np.load(folder / "aligned.npy")
    assert fit["aligned"].dtype == np.float64 and fit["aligned"].shape == aligned.shape
    assert np.array_equal(fit["aligned"], aligned)
    header, rows = read_csv(folder / "mean.csv")
    assert header == ["point", "x", "y"]
    assert np.array_equal(fit["mean"], np.array([[float(x), float(y)] for _, x, y in rows]))
    header, rows = read_csv(folder / "procrustes.csv")
    assert [row[0] for row in rows] == airplanes_result.names
    assert fit["centroid_sizes"].shape == (20,) and fit["distances"].shape == (20,)
    assert np.array_equal(fit["centroid_sizes"], [float(row[1]) for row in rows])
    assert np.array_equal(fit["distances"], [float(row[2]) for row in rows])
    assert fit["mirrored"] == [row[3] == "true" for row in rows]
    # Procrustes coordinates: centred, unit centroid size.
    assert np.allclose(fit["aligned"].mean(axis=1), 0, atol=1e-12)
    assert np.allclose(np.sqrt((fit["aligned"] ** 2).sum(axis=(1, 2))), 1)
    pca = fit["pca"]
    k = pca["variance"].shape[0]
    assert k >= 1 and pca["scores"].shape == (20, k)
    assert pca["loadings"].shape == (k, 2 * fit["mean"].shape[0])
    assert np.all(np.diff(pca["variance"]) <= 0)
    assert pca["variance"].sum() <= pca["total_variance"] * (1 + 1e-12)
    header, rows = read_csv(folder / "pca.csv")
    assert header[:2] == ["kind", "shape"] and len(header) == 2 + k
    table = {(row[0], row[1]): [float(v) for v in row[2:]] for row in rows}
    assert np.array_equal(pca["variance"], table[("variance", "")])
    for j, name in enumerate(airplanes_result.names):
        assert np.array_equal(pca["scores"][j], table[("score", name)]), name


def test_reference_follows_the_keyword():
    t = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    stars = [np.column_stack([(3 + np.cos(3 * t + k)) * np.cos(t),
                              (3 + np.cos(3 * t + k)) * np.sin(t)]) for k in range(4)]
    result = contourmaps.Collection(stars, names=list("abcd")).run(points=16, reference="c")
    assert result.reference == "c"
    assert np.array_equal(result.corresponded[2], result.points[2])
    assert result.procrustes()["aligned"].shape == (4, 16, 2)


@pytest.mark.parametrize("name, count", [("momocs_outlines.tps", 2),
                                         ("trilomorph_cephala.tps", 3)])
def test_read_tps_counts_specimens(name, count):
    path = ROOT / "data" / "tps" / name
    specimens = contourmaps.read_tps(path)
    assert len(specimens) == count
    blocks = path.read_text().upper().count("LM=")
    assert len(specimens) == blocks
    for s in specimens:
        assert set(s) == {"id", "image", "scale", "comment", "landmarks", "curves"}
        assert s["landmarks"].dtype == np.float64 and s["landmarks"].shape[1:] == (2,)
        for curve in s["curves"]:
            assert curve.dtype == np.float64 and curve.ndim == 2 and curve.shape[1] == 2


def test_read_tps_reads_the_fields():
    trilobites = contourmaps.read_tps(ROOT / "data" / "tps" / "trilomorph_cephala.tps")
    first = trilobites[0]
    assert first["id"] == "1020_Liu_1977" and first["scale"] == 0.0014
    assert first["landmarks"].shape == (16, 2)
    outlines = contourmaps.read_tps(ROOT / "data" / "tps" / "momocs_outlines.tps")
    assert outlines[0]["landmarks"].shape == (0, 2)
    assert [c.shape for c in outlines[0]["curves"]] == [(200, 2)]
    assert outlines[0]["curves"][0][0].tolist() == [592.0, 1494.0]
    assert outlines[1]["image"].endswith("DSC_1665_877017785_oSILOorito.jpg")


@pytest.mark.parametrize("path", TPS, ids=[p.name for p in TPS])
def test_write_tps_round_trips(path, tmp_path):
    specimens = contourmaps.read_tps(path)
    out = tmp_path / "again.tps"
    contourmaps.write_tps(specimens, out)
    again = contourmaps.read_tps(out)
    assert len(again) == len(specimens)
    for a, b in zip(specimens, again):
        for key in ("id", "image", "scale", "comment"):
            assert a[key] == b[key], key
        assert np.array_equal(a["landmarks"], b["landmarks"])
        assert len(a["curves"]) == len(b["curves"])
        for ca, cb in zip(a["curves"], b["curves"]):
            assert np.array_equal(ca, cb)
    # Written twice, the same bytes.
    contourmaps.write_tps(again, tmp_path / "twice.tps")
    assert (tmp_path / "twice.tps").read_bytes() == out.read_bytes()


def test_write_tps_keeps_awkward_floats(tmp_path):
    points = np.array([[0.1 + 0.2, -1e-300], [123456789.123456789, 2.0 / 3.0]])
    specimens = [{"landmarks": points, "id": "x", "scale": 0.1 + 0.2},
                 {"curves": [points[::-1].copy()]}]
    contourmaps.write_tps(specimens, tmp_path / "a.tps")
    again = contourmaps.read_tps(tmp_path / "a.tps")
    assert np.array_equal(again[0]["landmarks"], points) and again[0]["scale"] == 0.1 + 0.2
    assert again[1]["landmarks"].shape == (0, 2) and again[1]["id"] is None
    assert np.array_equal(again[1]["curves"][0], points[::-1])


def test_semilandmarks_tps_reads_back(airplanes_cli, airplanes_result):
    specimens = contourmaps.read_tps(airplanes_cli / "semilandmarks.tps")
    assert [s["id"] for s in specimens] == airplanes_result.names


def test_a_bad_tps_file_raises_error_naming_it(tmp_path):
    bad = tmp_path / "broken.tps"
    bad.write_text("LM=3\n1 2\n3 4\n")
    with pytest.raises(contourmaps.Error, match="broken.tps"):
        contourmaps.read_tps(bad)
    bad.write_text("LM=1\n1 two\n")
    with pytest.raises(contourmaps.Error, match="broken.tps"):
        contourmaps.read_tps(bad)
    with pytest.raises(OSError):
        contourmaps.read_tps(tmp_path / "missing.tps")


def test_write_tps_rejects_bad_specimens(tmp_path):
    with pytest.raises(contourmaps.Error, match=r"specimens\[0\]\['landmarks'\]"):
        contourmaps.write_tps([{"landmarks": np.zeros((3, 3))}], tmp_path / "a.tps")
    with pytest.raises(contourmaps.Error, match="scale"):
        contourmaps.write_tps([{"scale": -1.0}], tmp_path / "a.tps")
    with pytest.raises(contourmaps.Error, match="expected a dict"):
        contourmaps.write_tps([[1, 2]], tmp_path / "a.tps")
    assert not (tmp_path / "a.tps").exists()
