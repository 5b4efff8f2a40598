"""The cost of Python over the command line on data/airplanes: same options, same work.

    python python/bench/overhead.py [--repeat 7] [--cli target/release/contourmaps]

Each round runs, alternately, in fresh processes:

* ``contourmaps run data/airplanes --out TMP`` (the CLI, pictures included), and
* ``python -c "import contourmaps; Collection.from_folder(...).run().write(TMP)"``,

and prints the median wall time and CPU time (user + system, less sensitive to other load)
of each, the differences, the time ``import contourmaps`` takes in a fresh interpreter (with
``import numpy`` and a bare ``python -c pass`` beside it), and the stage timings both report
in summary.json (prepare, dtw, optimize, evaluate, write), which measure the same library
calls. Run it on an idle machine: the figures are medians over rounds, but a busy machine
widens them.
"""

import argparse
import json
import resource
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
    """(wall seconds, CPU seconds: user + system) of running ``command`` in a new process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    elapsed = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return elapsed, cpu


def stages(out):
    timings = json.loads((Path(out) / "summary.json").read_text())["timings"]
    return sum(timings[k] for k in ("prepare", "dtw", "optimize", "evaluate")), timings["write"]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--cli", default=str(ROOT / "target" / "release" / "contourmaps"))
    args = parser.parse_args()
    rows = {key: [] for key in ("cli", "python", "import", "numpy", "bare", "cli_cpu",
                                "python_cpu", "import_cpu", "numpy_cpu", "bare_cpu",
                                "cli_stages", "python_stages", "cli_write", "python_write")}
    with tempfile.TemporaryDirectory() as tmp:
        for k in range(args.repeat + 1):
            cli_out, py_out = Path(tmp) / f"cli{k}", Path(tmp) / f"py{k}"
            timed = {
                "cli": wall([args.cli, "run", str(DATA), "--out", str(cli_out)]),
                "python": wall([sys.executable, "-c", PYTHON_RUN, str(DATA), str(py_out)]),
                "import": wall([sys.executable, "-c", "import contourmaps"]),
                "numpy": wall([sys.executable, "-c", "import numpy"]),
                "bare": wall([sys.executable, "-c", "pass"]),
            }
            if k == 0:
                continue  # warm the file cache
            for key, (seconds, cpu) in timed.items():
                rows[key].append(seconds)
                rows[f"{key}_cpu"].append(cpu)
            for who, out in (("cli", cli_out), ("python", py_out)):
                work, write = stages(out)
                rows[f"{who}_stages"].append(work)
                rows[f"{who}_write"].append(write)
    m = {key: statistics.median(values) for key, values in rows.items()}
    print(f"data/airplanes, defaults (256 points, features auto, pictures), median of "
          f"{args.repeat} rounds; wall seconds, CPU seconds (user + system):")
    for label, key in [("contourmaps run (CLI process)", "cli"),
                       ("python: import, run(), write()", "python"),
                       ("python -c 'import contourmaps'", "import"),
                       ("python -c 'import numpy'", "numpy"),
                       ("python -c pass", "bare")]:
        print(f"  {label:<34} {m[key]:7.3f}  {m[key + '_cpu']:7.3f}")
    print(f"  {'python less CLI':<34} {m['python'] - m['cli']:+7.3f}  "
          f"{m['python_cpu'] - m['cli_cpu']:+7.3f}")
    print(f"  {'import contourmaps less pass':<34} {m['import'] - m['bare']:+7.3f}  "
          f"{m['import_cpu'] - m['bare_cpu']:+7.3f}")
    print(f"  summary.json prepare+dtw+optimize+evaluate: CLI {m['cli_stages']:.3f}, "
          f"Python {m['python_stages']:.3f}")
    print(f"  summary.json write: CLI {m['cli_write']:.3f}, Python {m['python_write']:.3f}")

if __name__ == "__main__":
    main()
