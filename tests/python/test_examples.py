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


def test_the_notebook_session_in_docs_runs(tmp_path):
    """docs/python.md's five-line session, as written, from the repository's root."""
    text = (REPO / "docs" / "python.md").read_text()
    block = text.split("## A notebook session in five lines")[1].split("```python\n")[1].split("```")[0]
    assert len(block.strip().splitlines()) == 5
    code = "import matplotlib\nmatplotlib.use('Agg')\n" + block + (
        "assert abs(result.summary['base']['response_variance_z']) < 5\n"
        f"import matplotlib.pyplot as plt; plt.savefig(r'{tmp_path / 'session.png'}')\n")
    done = subprocess.run([sys.executable, "-c", code], cwd=REPO, env=python_env(), capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "session.png").stat().st_size > 10_000
