"""The cost of Python over the command line on data/airplanes: same options, same work.

    python python/bench/overhead.py [--repeat 7] [--cli target/release/contourmaps]

Each round runs, alternately, in fresh processes:

* ``contourmaps run data/airplanes --out TMP`` (the CLI, pictures included), and
* ``python -c "import contourmaps; Collection.from_folder(...).run().write(TMP)"``,

and prints the median wall time of each, the difference, the time ``import contourmaps``
takes in a fresh interpreter (and a bare ``python -c pass``), and the stage timings both
report in summary.json (prepare, dtw, optimize, evaluate, write), which measure the same
library calls. Run it on an idle machine: the figures are medians over rounds, but a busy
machine widens them.
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "data" / "airplanes"

PYTHON_RUN = """
import sys, contourmaps
contourmaps.Collection.from_folder(sys.argv[1]).run().write(sys.argv[2])
"""


def wall(command):
    started = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    return time.perf_counter() - started


def stages(out):
    timings = json.loads((Path(out) / "summary.json").read_text())["timings"]
    return sum(timings[k] for k in ("prepare", "dtw", "optimize", "evaluate")), timings["write"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--cli", default=str(ROOT / "target" / "release" / "contourmaps"))
    args = parser.parse_args()
    rows = {"cli": [], "python": [], "import": [], "bare": [], "cli_stages": [],
            "python_stages": [], "cli_write": [], "python_write": []}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeat + 1):
            cli_out, py_out = Path(tmp) / f"cli{k}", Path(tmp) / f"py{k}"
            cli = wall([args.cli, "run", str(DATA), "--out", str(cli_out)])
            python = wall([sys.executable, "-c", PYTHON_RUN, str(DATA), str(py_out)])
            imported = wall([sys.executable, "-c", "import contourmaps"])
            bare = wall([sys.executable, "-c", "pass"])
            if k == 0:
                continue  # warm the file cache
            rows["cli"].append(cli)
            rows["python"].append(python)
            rows["import"].append(imported)
            rows["bare"].append(bare)
            for who, out in (("cli", cli_out), ("python", py_out)):
                work, write = stages(out)
                rows[f"{who}_stages"].append(work)
                rows[f"{who}_write"].append(write)
    m = {key: statistics.median(values) for key, values in rows.items()}
    print(f"data/airplanes, defaults (256 points, features auto, pictures), median of "
          f"{args.repeat} rounds, wall seconds:")
    print(f"  contourmaps run (CLI process)        {m['cli']:.3f}")
    print(f"  python: import, run(), write()       {m['python']:.3f}")
    print(f"  difference                           {m['python'] - m['cli']:+.3f}")
    print(f"  python -c 'import contourmaps'       {m['import']:.3f}  "
          f"(python -c pass: {m['bare']:.3f}; import alone {m['import'] - m['bare']:.3f})")
    print(f"  summary.json prepare+dtw+optimize+evaluate: CLI {m['cli_stages']:.3f}, "
          f"Python {m['python_stages']:.3f}")
    print(f"  summary.json write: CLI {m['cli_write']:.3f}, Python {m['python_write']:.3f}")


if __name__ == "__main__":
    main()
