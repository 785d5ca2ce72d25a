"""Every function of the drillsim package, and its error paths."""
import math
import os
from pathlib import Path

import numpy as np
import pytest

import drillsim
from conftest import CONFIGS

QUICK = ["solver.samples=200", "solver.duration=2"]


def quickstart():
    study = drillsim.Study.from_toml(CONFIGS / "quickstart.toml")
    study.set("solver.samples", 200).set("solver.duration", 2.0)
    return study


def test_version_and_help():
    assert drillsim.version
    text = drillsim.Study.__doc__ + drillsim.Study.run.__doc__
    assert "KeyboardInterrupt" in text
    for name in ("Study", "Result", "FrictionLaw", "plugins", "plugin", "ConfigError"):
        assert getattr(drillsim, name).__doc__, name
    for name in ("from_toml", "from_dict", "set", "set_law", "check", "run"):
        assert getattr(drillsim.Study, name).__doc__, name


def test_plugins_catalogue():
    everything = drillsim.plugins()
    names = {(p["kind"], p["name"]) for p in everything}
    assert ("friction_law", "coulomb") in names and ("solver", "linear_monte_carlo") in names
    friction = drillsim.plugins(kind="friction_law")
    assert friction and all(p["kind"] == "friction_law" for p in friction)
    coulomb = drillsim.plugin("coulomb")
    parameters = {p["name"]: p for p in coulomb["parameters"]}
    assert parameters["static_coefficient"]["unit"] == "1"
    assert parameters["static_coefficient"]["default"] == 0.3
    assert parameters["stick_tolerance"]["unit"] == "rad/s"
    assert parameters["stick_tolerance"]["minimum"] == 0 and parameters["stick_tolerance"]["minimum_exclusive"]


def test_unknown_plugin_names_the_nearest():
    with pytest.raises(drillsim.PluginError, match="coulomb"):
        drillsim.plugin("colomb")


def test_check_reports_the_plan():
    report = drillsim.Study.from_toml(CONFIGS / "ch4_sdof_stick_slip.toml").check()
    assert report["study"] == "ch4_sdof_stick_slip"
    assert report["cases"] == ["deterministic_mu1", "random_mu1", "pi_deterministic_mu1", "pi_random_mu1"]
    assert report["runs"] == 4 and report["seed"] == 20180127
    assert "[solver]" in report["resolved_toml"]


def test_config_error_has_every_issue_located():
    text = (CONFIGS / "quickstart.toml").read_text()
    text = text.replace("samples = 4000", "sampels = 4000").replace("damping_ratio = 0.05", "damping_ratio = -1.0")
    with pytest.raises(drillsim.ConfigError) as caught:
        drillsim.Study.from_toml(text).check()
    error = caught.value
    assert len(error.issues) == 2
    first = error.issues[0]
    line = next(i for i, l in enumerate(text.splitlines(), 1) if l.startswith("sampels"))
    assert (error.file, error.line, error.column, error.key) == (first["file"], line, 1, "sampels")
    assert error.file.endswith("<string>.toml")
    assert "samples" in error.message  # the nearest valid name
    assert {i["key"] for i in error.issues} == {"sampels", "damping_ratio"}
    assert f"{error.file}:{line}:1" in str(error)  # the CLI's file:line:column format


def test_set_uses_the_cli_rules():
    study = quickstart()
    assert study.overrides == ["solver.samples=200", "solver.duration=2.0"]
    study.set("solver.samples", -5)
    with pytest.raises(drillsim.ConfigError) as caught:
        study.check()
    assert caught.value.key == "samples" and caught.value.line == 0
    assert caught.value.file == "--set solver.samples=-5"
    with pytest.raises(drillsim.ConfigError, match="--set"):
        quickstart().set("solver.samples", "many").check()
    with pytest.raises(ValueError, match=r"\[plugins\] paths cannot be overridden"):
        quickstart().set("plugins.paths", ["x"]).check()


def test_toml_syntax_error_is_a_config_error():
    with pytest.raises(drillsim.ConfigError) as caught:
        drillsim.Study.from_toml("[study\nname = 1\n").check()
    assert caught.value.line == 1 and "TOML syntax error" in caught.value.message


def test_from_toml_path_and_missing_file():
    study = drillsim.Study.from_toml(str(CONFIGS / "quickstart.toml"))
    assert "[solver]" in study.toml_text
    with pytest.raises(FileNotFoundError):
        drillsim.Study.from_toml("no_such_config.toml")


def test_from_dict_runs_like_the_file():
    tree = {
        "study": {"name": "dict_oscillator", "seed": 20261214},
        "solver": {"plugin": "linear_monte_carlo", "samples": 200, "dt": 0.002, "duration": 2.0,
                   "output_points": 200},
        "model": {"plugin": "linear_oscillator", "mass": 1.0, "natural_frequency": 6.283185307179586,
                  "damping_ratio": 0.05},
        "excitation": {"plugin": "white_noise", "S0": 0.01},
        "post": {"moments": {"plugin": "moments"}, "histogram": {"plugin": "histogram"}},
    }
    from_dict = drillsim.Study.from_dict(tree).run(progress=False)
    from_file = quickstart().run(progress=False)
    assert from_dict.summary["base"] == from_file.summary["base"]
    with pytest.raises(TypeError):
        drillsim.Study.from_dict({"study": {"name": object()}})


def test_run_in_memory_writes_nothing(in_tmp):
    result = quickstart().run(threads=2, progress=False)
    assert list(in_tmp.iterdir()) == []
    assert result.folder is None
    summary = result.summary["base"]
    assert math.isfinite(summary["response_variance_mc_m2"])
    assert abs(summary["response_variance_z"]) < 5  # 200 samples: z is a standard normal draw
    assert result.seed == 20261214


def test_tables_and_arrays_carry_units():
    result = quickstart().run(progress=False)
    assert result.tables, "quickstart publishes tables"
    name, table = next(iter(result.tables.items()))
    units = table.attrs["units"]
    assert set(units) == set(table.columns) and all(isinstance(u, str) for u in units.values())
    for column in table.columns:
        assert table[column].dtype == np.float64
    for name, array in result.arrays.items():
        assert isinstance(array, np.ndarray) and name in result.arrays.units
    if result.arrays:
        name = next(iter(result.arrays))
        assert len(result.arrays.dimensions[name]) in (0, result.arrays[name].ndim)


def test_tables_without_pandas(monkeypatch):
    import builtins
    real_import = builtins.__import__

    def no_pandas(name, *args, **kwargs):
        if name == "pandas":
            raise ImportError("pandas hidden by the test")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", no_pandas)
    result = quickstart().run(progress=False)
    table = next(iter(result.tables.values()))
    assert isinstance(table, dict) and set(table.units) == set(table)
    assert all(isinstance(v, np.ndarray) for v in table.values())


def test_run_with_out_publishes_the_folder(in_tmp):
    result = quickstart().run(out=in_tmp / "r", progress=False)
    assert result.folder == in_tmp / "r"
    assert (result.folder / "summary.json").is_file() and (result.folder / "run.json").is_file()
    assert "summary.json" in result.files
    with pytest.raises(ValueError, match="already exists"):
        quickstart().run(out=in_tmp / "r", progress=False)
    quickstart().run(out=in_tmp / "r", progress=False, force=True)


def test_threads_do_not_change_a_bit():
    one = quickstart().run(threads=1, progress=False)
    two = quickstart().run(threads=2, sample_block=7, progress=False)
    assert one.summary == two.summary
    for name, array in one.arrays.items():
        assert np.array_equal(array, two.arrays[name], equal_nan=True), name


def test_seed_and_cases():
    study = drillsim.Study.from_toml(CONFIGS / "ch4_sdof_stick_slip.toml")
    study.cases = ["deterministic_mu1"]
    study.seed = 7
    study.set("solver.samples", 20).set("solver.cycles", 2)
    report = study.check()
    assert report["cases"] == ["deterministic_mu1"] and report["seed"] == 7
    assert study.run(progress=False).seed == 7


def test_progress_callable_and_bars(capsys):
    seen = []
    quickstart().run(progress=lambda label, fraction: seen.append((label, fraction)))
    assert seen and seen[-1] == ("done", 1.0)
    assert all(0.0 <= f <= 1.0 for _, f in seen)
    quickstart().run(progress=True)  # tqdm (or the plain line) must not fail
    bar = drillsim._TextProgress()
    bar("base", 0.5)
    bar.close()
    assert "50.0 %" in capsys.readouterr().err


def test_progress_callback_that_raises_stops_the_run(in_tmp):
    def broken(label, fraction):
        raise RuntimeError("progress callback failed")

    study = quickstart().set("solver.samples", 4000).set("solver.duration", 20.0)
    with pytest.raises(RuntimeError, match="progress callback failed"):
        study.run(out=in_tmp / "r", progress=broken)
    assert not (in_tmp / "r").exists()


def test_sweep_comes_back_as_one_table_per_quantity():
    study = drillsim.Study.from_toml(CONFIGS / "quickstart.toml")
    study.set("solver.samples", 100).set("solver.duration", 2.0)
    text = study.toml_text + '\n[sweep]\n"model.damping_ratio" = [0.05, 0.1, 0.2]\n'
    swept = drillsim.Study.from_toml(text, base_dir=CONFIGS)
    for s in study.overrides:
        swept.set(*s.split("=", 1))
    result = swept.run(progress=False)
    rows = result.summary["base"]["sweep"]
    assert [r["model.damping_ratio"] for r in rows] == [0.05, 0.1, 0.2]
    with_sweep = [t for t in result.tables.values() if "model.damping_ratio" in t.columns]
    assert with_sweep, list(result.tables)
    assert sorted(set(with_sweep[0]["model.damping_ratio"])) == [0.05, 0.1, 0.2]


def test_from_dict_sweep_and_cases_as_documented():
    tree = {
        "study": {"name": "dict_sweep", "seed": 3},
        "solver": {"plugin": "linear_monte_carlo", "samples": 50, "dt": 0.002, "duration": 2.0, "output_points": 200},
        "model": {"plugin": "linear_oscillator", "mass": 1.0, "natural_frequency": 6.283185307179586,
                  "damping_ratio": 0.05},
        "excitation": {"plugin": "white_noise", "S0": 0.01},
        "sweep": {"model.damping_ratio": [0.05, 0.1]},
        "cases": {"light": {"solver": {"samples": 10}}, "heavy": {"model": {"mass": 2.0}}},
    }
    study = drillsim.Study.from_dict(tree)
    report = study.check()
    assert report["cases"] == ["light", "heavy"] and report["runs"] == 4
    result = study.run(progress=False)
    assert [r["results"]["samples"] for r in result.summary["light"]["sweep"]] == [10, 10]
    assert [r["model.damping_ratio"] for r in result.summary["heavy"]["sweep"]] == [0.05, 0.1]
