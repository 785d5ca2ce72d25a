"""A friction law written in Python: a Python Coulomb law gives the C++ coulomb plugin's results bit for bit, and
a law that fails stops the run with its own exception and publishes nothing."""
import numpy as np
import pytest

import drillsim
from conftest import CONFIGS, assert_same_bits

CASES = ["deterministic_mu1", "random_mu1"]  # mu1 fixed, and mu1 ~ N(0.3, 0.01) per sample (the static array)


def coulomb(speed, static_coefficient, parameters):
    """Seed eq 4.8 in slip: a constant kinetic coefficient mu2, slope 0."""
    return np.full(speed.shape, parameters["kinetic_coefficient"]), np.zeros(speed.shape)


def python_coulomb():
    return drillsim.FrictionLaw("python_coulomb", coulomb, parameters={"kinetic_coefficient": ("1", 0.21)},
                                doc="Coulomb friction in Python (seed eq 4.8)")


def stick_slip(samples=24):
    study = drillsim.Study.from_toml(CONFIGS / "ch4_sdof_stick_slip.toml")
    study.cases = CASES
    return study.set("solver.samples", samples).set("solver.cycles", 2)


def test_python_coulomb_reproduces_the_plugin_bit_for_bit():
    cpp = stick_slip().run(threads=2, progress=False)
    law = python_coulomb()
    python = stick_slip().set_law("friction", law).run(threads=2, progress=False)
    assert law.calls > 0 and law.seconds > 0
    assert_same_bits(cpp, python)


def test_a_different_law_changes_the_answer():
    cpp = stick_slip().run(progress=False)
    law = drillsim.FrictionLaw("python_coulomb", lambda s, m, p: (np.full(s.shape, 0.15), np.zeros(s.shape)),
                               parameters={"kinetic_coefficient": ("1", 0.21)})
    other = stick_slip().set_law("friction", law).run(progress=False)
    assert other.summary != cpp.summary


def test_the_config_is_checked_against_the_law_schema():
    law = drillsim.FrictionLaw("python_coulomb_bare", coulomb)  # declares no kinetic_coefficient
    with pytest.raises(drillsim.ConfigError) as caught:
        stick_slip().set_law("friction", law).check()
    assert caught.value.key == "kinetic_coefficient" and caught.value.line > 0


def test_a_law_cannot_shadow_a_plugin():
    law = drillsim.FrictionLaw("coulomb", coulomb, parameters={"kinetic_coefficient": ("1", 0.21)})
    with pytest.raises(drillsim.PluginError, match="already named 'coulomb'"):
        stick_slip().set_law("friction", law).check()


def test_set_law_takes_a_law():
    with pytest.raises(TypeError):
        stick_slip().set_law("friction", coulomb)
    with pytest.raises(TypeError):
        drillsim.FrictionLaw("x", 3.0)


def test_a_raising_law_stops_the_run_with_its_exception(tmp_path):
    def broken(speed, static_coefficient, parameters):
        raise ZeroDivisionError("law failed on purpose")

    law = drillsim.FrictionLaw("python_broken", broken, parameters={"kinetic_coefficient": ("1", 0.21)})
    with pytest.raises(ZeroDivisionError, match="on purpose"):
        stick_slip().set_law("friction", law).run(out=tmp_path / "r", progress=False)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("bad,match", [
    (lambda s, m, p: np.zeros(len(s) + 1), "1-D array of"),
    (lambda s, m, p: (np.zeros(len(s)), np.zeros(len(s)), 1), "tuple of 3"),
    (lambda s, m, p: np.zeros(len(s)), "derivative"),
])
def test_a_wrong_shape_is_refused(bad, match):
    law = drillsim.FrictionLaw("python_bad", bad, parameters={"kinetic_coefficient": ("1", 0.21)})
    with pytest.raises(ValueError, match=match):
        stick_slip().set_law("friction", law).run(progress=False)
