"""The README's "From Python" example runs as written and its final maps equal the CLI's."""

import os
import re

from conftest import ROOT, run_cli


def test_readme_example_runs(cli, tmp_path):
    readme = (ROOT / "README.md").read_text()
    section = readme[readme.index("## From Python"):]
    example = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    assert "cm.align(" in example and "from_folder" in example
    # In a folder with the repository's data and `contourmaps run data/airplanes`'s output
    # in `results/`, as after the README's first command.
    (tmp_path / "data").symlink_to(ROOT / "data")
    run_cli(cli, "run", str(ROOT / "data" / "airplanes"), "--out", str(tmp_path / "results"),
            "--no-render")
    here = os.getcwd()
    os.chdir(tmp_path)
    try:
        scope = {}
        exec(compile(example, "README.md", "exec"), scope)
    finally:
        os.chdir(here)
    pair, matched, final = scope["pair"], scope["matched"], scope["final"]
    assert pair.map_ab.shape == (256,) and pair.points_b.shape == (256, 2)
    assert matched.shape == (20, 256, 2)
    points = scope["points"]
    for j in range(20):
        assert (matched[j] == points[j][final[0, j]]).all()
