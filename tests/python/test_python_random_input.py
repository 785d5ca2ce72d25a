"""A random input written in Python: a Python white noise built from drillsim's counter-based normals gives the C++
white_noise plugin's results bit for bit, for any thread count and block size, a Python uniform gives the C++
uniform plugin's values, and a wrong shape or dtype, a raising callable or a missing moment stops the run with a
clear error and publishes nothing."""
import math

import numpy as np
import pytest

import drillsim
from conftest import CONFIGS


def assert_same_bits(expected, actual):
    """The same summary, every value compared as its bits (monte_carlo writes its moments, their standard errors and
    z-scores: each a function of every draw of every sample), and the same bits in any array and table."""
    def bits(tree, prefix=""):
        out = {}
        for key, value in tree.items():
            if isinstance(value, dict):
                out.update(bits(value, prefix + key + "."))
            else:
                out[prefix + key] = np.float64(value).view(np.uint64)
        return out

    assert len(bits(expected.summary)) > 10
    assert bits(actual.summary) == bits(expected.summary)
    assert set(actual.arrays) == set(expected.arrays)
    for name, array in expected.arrays.items():
        assert np.array_equal(array.view(np.uint64), actual.arrays[name].view(np.uint64)), name
    for name, table in expected.tables.items():
        assert table.equals(actual.tables[name]), name

TWO_PI = 2.0 * math.pi  # the white_noise plugin's two_pi, the same double


def white_noise(state, parameters):
    """xi = mean + sqrt(2 pi S0 / dt) U (seed eq 3.17), U the block's row-0 normals: white_noise's operations in
    white_noise's order, so the same bits."""
    scale = np.sqrt(TWO_PI * parameters["S0"] / state["dt"])
    return parameters["mean"] + scale * state["normals"][0]


def python_white_noise(name="python_white_noise", draw=white_noise, **extra):
    return drillsim.RandomInput(name, draw, mean=lambda dt, p: p["mean"],
                                variance=lambda dt, p: TWO_PI * p["S0"] / dt,
                                parameters={"S0": ("N^2 s", 0.0), "mean": ("N", 0.0), "unit": ("", "1")},
                                doc="white noise of two-sided density S0, in Python", **extra)


def oscillator(samples=40):
    """The linear-oscillator Monte Carlo benchmark, shortened: white noise drawn at every step of every sample."""
    study = drillsim.Study.from_toml(CONFIGS / "benchmarks" / "linear_oscillator_monte_carlo.toml")
    return study.set("solver.samples", samples).set("solver.duration", 20.0).set("output.writers", ["csv"])


def test_python_white_noise_reproduces_the_plugin_bit_for_bit():
    cpp = oscillator().run(threads=2, progress=False)
    noise = python_white_noise()
    python = oscillator().set_law("excitation", noise).run(threads=2, progress=False)
    assert noise.calls > 0 and noise.seconds > 0
    assert_same_bits(cpp, python)
    assert python.summary["base"]["displacement"]["second_moment_m2_exact"] > 0  # recognised as white noise


@pytest.mark.parametrize("threads,block", [(1, 64), (2, 7), (2, 40)])
def test_the_bits_do_not_depend_on_threads_or_blocks(threads, block):
    reference = oscillator().set_law("excitation", python_white_noise()).run(threads=2, progress=False)
    other = oscillator().set_law("excitation", python_white_noise()).run(threads=threads, sample_block=block,
                                                                          progress=False)
    assert_same_bits(reference, other)


def test_a_different_transform_changes_the_answer():
    cpp = oscillator().run(progress=False)
    doubled = python_white_noise(draw=lambda s, p: 2.0 * white_noise(s, p))
    other = oscillator().set_law("excitation", doubled).run(progress=False)
    assert other.summary != cpp.summary


def test_the_variates_are_the_documented_ones():
    """state carries normals (rows: draws) and uniforms on (0, 1), time = step dt, and the block's samples."""
    seen = []

    def record(state, parameters):
        seen.append({k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in state.items()})
        return white_noise(state, parameters)

    noise = python_white_noise(draw=record, normals=2, uniforms=1)
    oscillator(samples=8).set("solver.duration", 0.01).set("solver.statistics_start", 0.0).set(
        "solver.record_every", 1).set_law("excitation", noise).run(threads=1, progress=False)
    first = seen[0]
    assert first["normals"].shape == (2, first["count"]) and first["normals"].dtype == np.float64
    assert first["uniforms"].shape == (1, first["count"])
    assert np.all((first["uniforms"] > 0) & (first["uniforms"] < 1))
    assert not np.array_equal(first["normals"][0], first["normals"][1])  # draws 0 and 1 differ
    assert all(s["time"] == s["step"] * s["dt"] for s in seen)
    assert sorted({s["step"] for s in seen}) == list(range(len({s["step"] for s in seen})))


def test_a_random_variable_gives_the_uniform_plugins_values():
    """process=False: one value per sample, from the uniforms the C++ uniform plugin transforms (its first word at
    draw 0), so a Python uniform holds the same constant force as the plugin: the same bits."""
    def constant_force(uniform_input):
        text = (CONFIGS / "benchmarks" / "linear_oscillator_monte_carlo.toml").read_text()
        text = text.replace('plugin = "white_noise"\nS0 = 0.01               # N^2 s\nunit = "N"',
                            'plugin = "uniform"\nlower = -0.5\nupper = 1.5').replace('"lyapunov"', '"none"')
        assert 'plugin = "uniform"' in text
        study = drillsim.Study.from_toml(text).set("solver.samples", 16).set("solver.duration", 20.0)
        if uniform_input is not None:
            study.set_law("excitation", uniform_input)
        return study.set("output.writers", ["csv"]).run(threads=2, progress=False)

    python = drillsim.RandomInput(
        "python_uniform", lambda s, p: p["lower"] + (p["upper"] - p["lower"]) * s["uniforms"][0], process=False,
        normals=0, uniforms=1, mean=lambda dt, p: 0.5 * (p["lower"] + p["upper"]),
        variance=lambda dt, p: (p["upper"] - p["lower"]) ** 2 / 12.0,
        parameters={"lower": ("N", 0.0), "upper": ("N", 1.0)})
    assert_same_bits(constant_force(None), constant_force(python))


@pytest.mark.parametrize("bad,match", [
    (lambda s, p: np.zeros(s["count"] + 1), "1-D array of"),
    (lambda s, p: np.zeros((s["count"], 2)), "1-D array of"),
    (lambda s, p: np.zeros(s["count"], dtype=complex), "real numbers"),
    (lambda s, p: "noise", "real numbers"),
])
def test_a_wrong_shape_or_dtype_stops_the_run(bad, match, tmp_path):
    with pytest.raises(ValueError, match=match):
        oscillator().set_law("excitation", python_white_noise(draw=bad)).run(out=tmp_path / "r", progress=False)
    assert list(tmp_path.iterdir()) == []


def test_a_raising_callable_stops_the_run_with_its_exception(tmp_path):
    def broken(state, parameters):
        raise ZeroDivisionError("input failed on purpose")

    with pytest.raises(ZeroDivisionError, match="on purpose"):
        oscillator().set_law("excitation", python_white_noise(draw=broken)).run(out=tmp_path / "r", progress=False)
    assert list(tmp_path.iterdir()) == []


def test_a_moment_that_raises_is_refused():
    def no_variance(dt, parameters):
        raise RuntimeError("no variance")

    noise = drillsim.RandomInput("python_no_variance", white_noise, mean=0.0, variance=no_variance,
                                 parameters={"S0": ("N^2 s", 0.0), "mean": ("N", 0.0), "unit": ("", "1")})
    with pytest.raises((drillsim.ConfigError, RuntimeError)):
        oscillator().set_law("excitation", noise).run(progress=False)


def test_the_constructor_refuses_bad_arguments():
    with pytest.raises(TypeError, match="draw must be callable"):
        drillsim.RandomInput("x", 3.0, mean=0.0, variance=1.0)
    with pytest.raises(TypeError, match="mean must be"):
        drillsim.RandomInput("x", white_noise, mean="zero", variance=1.0)
    with pytest.raises(TypeError, match="normals must be"):
        drillsim.RandomInput("x", white_noise, mean=0.0, variance=1.0, normals=-1)
    with pytest.raises(ValueError, match="carries no state"):
        drillsim.RandomInput("x", white_noise, mean=0.0, variance=1.0, process=False, state_size=1)


def test_the_config_is_checked_against_the_input_schema():
    bare = drillsim.RandomInput("python_bare", white_noise, mean=0.0, variance=1.0)  # declares no S0
    with pytest.raises(drillsim.ConfigError) as caught:
        oscillator().set_law("excitation", bare).check()
    assert caught.value.key == "S0" and caught.value.line > 0


def test_set_law_checks_the_kind_against_the_table():
    with pytest.raises(TypeError, match="FrictionLaw"):
        oscillator().set_law("friction", python_white_noise())
    with pytest.raises(TypeError, match="RandomInput"):
        oscillator().set_law("excitation", white_noise)
    law = drillsim.FrictionLaw("python_friction_as_noise", lambda s, m, p: s)  # a friction law in a random slot
    with pytest.raises((drillsim.ConfigError, drillsim.PluginError), match="python_friction_as_noise"):
        oscillator().set_law("excitation", law).check()
