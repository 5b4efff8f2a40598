"""Reads a run's semilandmarks.tps with ktch's TPS reader (pip install ktch), an independent
implementation, and checks it against the run's corresponded/corresponded.csv: one specimen
per shape in name order, ID= its name, LM= the anchors plus the semilandmarks, and, for a run
without anchors, semilandmark k the corresponded point floor((k + 1/2) N / K) with y negated
(tpsDig's y points up).

    python docs/scripts/check_tps.py RESULTS [ANCHORS]   # RESULTS: the --out folder of a run
"""
import csv
import math
import sys
from pathlib import Path

from ktch.io import read_tps

out = Path(sys.argv[1])
anchors = int(sys.argv[2]) if len(sys.argv) > 2 else 0
points = {}
with open(out / "corresponded" / "corresponded.csv", newline="") as f:
    for row in csv.DictReader(f):
        points.setdefault(row["shape"], []).append((float(row["x"]), float(row["y"])))
names = sorted(points)
specimens = read_tps(out / "semilandmarks.tps")
assert [s.specimen_name for s in specimens] == names, "IDs are the shapes in name order"
n = len(points[names[0]])
count = specimens[0].to_numpy().shape[0] - anchors
worst = 0.0
for spec in specimens:
    coords = spec.to_numpy()
    assert coords.shape == (anchors + count, 2), coords.shape
    if anchors == 0:
        for k in range(count):
            x, y = points[spec.specimen_name][math.floor((k + 0.5) * n / count)]
            worst = max(worst, abs(coords[k][0] - x), abs(coords[k][1] + y))
print(f"{len(specimens)} specimens read by ktch {__import__('ktch').__version__}, "
      f"LM={anchors + count} each ({anchors} anchors), IDs the shape names in order")
if anchors == 0:
    print(f"largest difference from corresponded.csv: {worst:g}")
