"""Every examples/python/*.py runs headless (matplotlib Agg) at reduced size and writes its plot."""
import subprocess
import sys

import pytest

from conftest import REPO, python_env

EXAMPLES = sorted((REPO / "examples" / "python").glob("*.py"))


def test_the_four_examples_are_there():
    names = {e.stem for e in EXAMPLES}
    assert {"ch6_tension_chart", "ch4_pi_vs_mc_density", "wob_sweep", "python_friction_law"} <= names


@pytest.mark.parametrize("example", EXAMPLES, ids=[e.stem for e in EXAMPLES])
def test_example_runs_and_writes_its_plot(tmp_path, example):
    env = python_env()
    env["DRILLSIM_EXAMPLE_FAST"] = "1"
    env["DRILLSIM_EXAMPLE_OUT"] = str(tmp_path / "plots")
    text = example.read_text()
    assert "# %%" in text and 'matplotlib.use("Agg")' in text
    done = subprocess.run([sys.executable, str(example)], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    plot = tmp_path / "plots" / f"{example.stem}.png"
    assert plot.is_file() and plot.stat().st_size > 10_000, done.stdout
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
