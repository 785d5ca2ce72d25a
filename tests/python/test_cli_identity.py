"""The module and `drillsim run` give the same bits for the same config and seed: summary.json values and every
array and table column (read back from the CLI's results.h5) compared exactly, not within a tolerance."""
import json

import h5py
import numpy as np
import pytest

import drillsim
from conftest import CONFIGS, run_cli

CASES = [
    ("quickstart.toml", ["solver.samples=300", "solver.duration=2"], [], 11),
    ("ch4_sdof_stick_slip.toml", ["solver.samples=24", "solver.cycles=2"], ["deterministic_mu1", "random_mu1"], None),
    ("ch6_hoisting_drag.toml", ["solver.samples=200"], [], 5),
]


class H5:
    """Reads datasets of a results.h5 by name (h5py's visititems trips on some of the writer's names)."""

    def __init__(self, path):
        self.path = path

    def __getitem__(self, name):
        with h5py.File(self.path, "r") as f:
            return f[name][()]


def assert_same_bits(a, b, what):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    assert a.shape == b.shape, what
    assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), what


@pytest.mark.parametrize("config,sets,cases,seed", CASES, ids=[c[0] for c in CASES])
def test_module_matches_the_cli_bit_for_bit(tmp_path, config, sets, cases, seed):
    sets = sets + ['output.writers=["hdf5"]']
    args = ["run", CONFIGS / config, "--out", tmp_path / "cli", "--quiet", "--threads", "2"]
    for s in sets:
        args += ["--set", s]
    for c in cases:
        args += ["--case", c]
    if seed is not None:
        args += ["--seed", seed]
    done = run_cli(*args)
    assert done.returncode == 0, done.stderr

    study = drillsim.Study.from_toml(CONFIGS / config)
    for s in sets:
        study.set(*s.split("=", 1))
    study.cases = cases
    study.seed = seed
    result = study.run(threads=1, progress=False)  # another thread count, on purpose

    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert result.summary == cli_summary
    datasets = H5(tmp_path / "cli" / "results.h5")
    assert result.arrays or result.tables
    for name, array in result.arrays.items():
        assert_same_bits(array, datasets[name], name)
    for table_name, table in result.tables.items():
        for column in table.columns:
            assert_same_bits(table[column].to_numpy(), datasets[f"tables/{table_name}/{column.replace('/', '_')}"],
                             f"{table_name}:{column}")

    # And the folder the module writes holds the CLI's summary.json, byte for byte.
    written = study.run(out=tmp_path / "py", progress=False)
    assert (written.folder / "summary.json").read_bytes() == (tmp_path / "cli" / "summary.json").read_bytes()
