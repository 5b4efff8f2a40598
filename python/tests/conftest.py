"""Fixtures: the repository's data, and the command line built from the same library.

The CLI is ``$CONTOURMAPS_CLI`` when set (``.ci/run`` points it at the binary ``cargo test``
built), else ``target/release/contourmaps``, rebuilt by ``cargo build --release`` first so it
matches the library the extension was built from.
"""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
AIRPLANES = ROOT / "data" / "airplanes"
MPEG7 = ROOT / "data" / "mpeg7"


def pytest_configure(config):
    config.addinivalue_line("markers", "dask: needs dask.distributed (pip install ./python[dask])")


@pytest.fixture(scope="session")
def cli() -> Path:
    given = os.environ.get("CONTOURMAPS_CLI")
    if given:
        return Path(given)
    cargo = shutil.which("cargo")
    if cargo is None:
        pytest.skip("no cargo to build the command line with")
    subprocess.run([cargo, "build", "--release", "--quiet", "--bin", "contourmaps"], cwd=ROOT,
                   check=True)
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    return target / "release" / "contourmaps"


def run_cli(cli: Path, *args: str) -> None:
    """Runs ``contourmaps ARGS`` and fails with its stderr when it fails."""
    done = subprocess.run([str(cli), *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


@pytest.fixture(scope="session")
def airplanes_cli(cli, tmp_path_factory) -> Path:
    """``contourmaps run data/airplanes`` with the default options, pictures included."""
    out = tmp_path_factory.mktemp("cli") / "airplanes"
    run_cli(cli, "run", str(AIRPLANES), "--out", str(out))
    return out


@pytest.fixture(scope="session")
def airplanes_result():
    """``Collection.from_folder(data/airplanes).run()`` with the default options."""
    import contourmaps

    return contourmaps.Collection.from_folder(AIRPLANES).run()


def mpeg7_outlines(count: int):
    """``count`` real MPEG-7 outlines, the first of each class in name order, then the
    second, …, as (names, arrays)."""
    import contourmaps

    classes = sorted(p for p in MPEG7.iterdir() if p.is_dir())
    files = []
    for k in range(1, 21):
        for c in classes:
            path = c / f"{c.name}-{k:02d}.csv"
            if path.is_file():
                files.append(path)
    files = files[:count]
    return [p.stem for p in files], [contourmaps.read(p) for p in files]
