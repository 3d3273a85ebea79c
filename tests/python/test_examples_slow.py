"""The examples of examples/python run as documented (MPLBACKEND=Agg) and write their figures."""

import os
import pathlib
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

EXAMPLES = {
    "reduction_study.py": "reduction_rope_force.png",
    "mass_sweep.py": "mass_sweep.png",
    "map_h5py.py": "map_omega.png",
}


@pytest.mark.parametrize("script, figure", EXAMPLES.items())
def test_example_writes_its_figure(tmp_path, script, figure):
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "examples" / "python" / script), str(tmp_path)],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    png = pathlib.Path(tmp_path / figure)
    assert png.exists() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10000  # a drawn figure, not an empty canvas
    assert f"wrote {png}" in r.stdout


def test_every_example_is_tested():
    scripts = {p.name for p in (SOURCE_DIR / "examples" / "python").glob("*.py")}
    assert scripts == set(EXAMPLES)
