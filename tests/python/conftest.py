"""Shared setup of the pytest suite: finds the build tree (DRILLSIM_BUILD, default <repo>/build) and puts its
Python package (build/python) first on sys.path, so the tests exercise the module that build made."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("DRILLSIM_BUILD", REPO / "build")).resolve()
PACKAGE_DIR = BUILD / "python"
CLI = BUILD / "bin" / "drillsim"
CONFIGS = REPO / "configs"

sys.path.insert(0, str(PACKAGE_DIR))


def python_env():
    """The environment a child python3 needs to import this build's drillsim."""
    env = dict(os.environ)
    env["PYTHONPATH"] = str(PACKAGE_DIR) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env["MPLBACKEND"] = "Agg"
    return env


def run_cli(*args, cwd=None):
    """Runs build/bin/drillsim and returns the completed process (stdout and stderr as text)."""
    return subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=300)


@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    """Runs the test in an empty working folder, so anything a run writes there is seen."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def assert_same_bits(expected, actual):
    """Two results hold the same summary, and the same bits in every array and table column."""
    assert actual.summary == expected.summary
    assert set(actual.arrays) == set(expected.arrays) and expected.arrays
    for name, array in expected.arrays.items():
        assert np.array_equal(array.view(np.uint64), actual.arrays[name].view(np.uint64)), name
    for name, table in expected.tables.items():
        assert table.equals(actual.tables[name]), name
