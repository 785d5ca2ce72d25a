"""A bit-rock law written in Python: a Python copy of the C++ harmonic_cutting plugin (seed eqs 3.5, 4.7, 4.8)
gives the plugin's results bit for bit in the SDOF stick-slip study (ch 4) and the torsional FEM study (ch 3),
and a law that leaves out an output the solver asks for stops the run."""
import math

import numpy as np
import pytest

import drillsim
from conftest import CONFIGS, assert_same_bits


def frequency(top_speed, p):
    """Omega of sin(Omega t): N omega (eq 3.5), or N omega / 2 pi (chapter 4's omega_1)."""
    n = float(p["cutters"])
    return n * top_speed / math.tau if p["harmonic_frequency"] == "revolution_rate" else n * top_speed


def harmonic(top_speed, p):
    return p["mean_torque"], p["harmonic_amplitude"], frequency(top_speed, p)


def harmonic_cutting(state, p):
    """T = a + b sin(Omega t) + W r_b mu(|u|) sgn(u) in slip, a alone in stick (eqs 4.7, 4.8). math.sin, not
    np.sin, for the scalar: the same libm sin the C++ plugin calls, so the bits agree."""
    cutting_slip = p["mean_torque"] + p["harmonic_amplitude"] * math.sin(frequency(state["top_speed"], p) * state["time"])
    weight = state["applied_weight_on_bit"]
    arm = weight * p["bit_radius"]  # W r_b
    stuck = state["sticking"] != 0 if "sticking" in state else np.zeros(weight.shape, bool)
    speed = state.get("angular_velocity", np.zeros(weight.shape))
    slip_torque = cutting_slip + np.copysign(arm * state["friction_coefficient"], speed)
    zeros = np.zeros(weight.shape)
    return {"torque_on_bit": np.where(stuck, p["mean_torque"], slip_torque),
            "torque_on_bit_speed_slope": np.where(stuck, 0.0, arm * state["friction_slope"]),
            "static_torque_capacity": arm * state["static_coefficient"],
            "weight_on_bit": weight, "weight_on_bit_slope": zeros, "torque_on_bit_slope": zeros}


PARAMETERS = {"mean_torque": ("N m", 1.0e4), "harmonic_amplitude": ("N m", 2500.0), "cutters": ("1", 3),
              "bit_radius": ("m", 0.22), "harmonic_frequency": ("", "rotary_speed")}


def python_harmonic_cutting(evaluate=harmonic_cutting):
    return drillsim.BitRockLaw("python_harmonic_cutting", evaluate, harmonic=harmonic, parameters=PARAMETERS,
                               doc="harmonic_cutting in Python (eqs 4.7, 4.8)")


def sdof():
    study = drillsim.Study.from_toml(CONFIGS / "ch4_sdof_stick_slip.toml")
    study.cases = ["deterministic_mu1", "random_mu1"]
    return study.set("solver.samples", 24).set("solver.cycles", 2)


def torsional_fem():
    """tests/configs/reduced_settings.txt's reduction of ch3_torsional_fem, its stick-slip cases at 10 rad/s."""
    study = drillsim.Study.from_toml(CONFIGS / "ch3_torsional_fem.toml")
    study.cases = ["w10_rad_s", "w10_rad_s_random"]
    for key, value in [("solver.samples", 4), ("solver.duration", 2.0), ("solver.analysis_start", 1.0),
                       ("solver.leave_reference_time", 1.5), ("solver.density_start", 1.0),
                       ("solver.density_end", 2.0), ("output.writers", ["csv"])]:
        study.set(key, value)
    return study


@pytest.mark.parametrize("make", [sdof, torsional_fem], ids=["ch4_sdof", "ch3_torsional_fem"])
def test_python_harmonic_cutting_reproduces_the_plugin_bit_for_bit(make):
    cpp = make().run(threads=2, progress=False)
    law = python_harmonic_cutting()
    python = make().set_law("bit_rock", law).run(threads=2, progress=False)
    assert law.calls > 0 and law.seconds > 0
    assert_same_bits(cpp, python)


def test_a_different_law_changes_the_answer():
    cpp = sdof().run(progress=False)

    def stronger(state, p):
        out = harmonic_cutting(state, p)
        out["torque_on_bit"] = out["torque_on_bit"] * 1.1
        return out

    assert sdof().set_law("bit_rock", python_harmonic_cutting(stronger)).run(progress=False).summary != cpp.summary


def no_capacity(state, p):
    out = harmonic_cutting(state, p)
    del out["static_torque_capacity"]
    return out


def test_a_missing_requested_output_is_refused_by_check():
    """The plan's check evaluates the law once: a missing output is a ConfigError there, before any run."""
    with pytest.raises(drillsim.ConfigError, match="asks for 'static_torque_capacity'"):
        sdof().set_law("bit_rock", python_harmonic_cutting(no_capacity)).check()


def test_a_law_failing_during_the_run_stops_it_with_its_exception(tmp_path):
    def fails_later(state, p):
        if state["time"] > 1.0:  # past the check's evaluation (at t = 0), inside the run
            raise ZeroDivisionError("bit law failed on purpose")
        return harmonic_cutting(state, p)

    def missing_later(state, p):
        return harmonic_cutting(state, p) if state["time"] <= 1.0 else no_capacity(state, p)

    with pytest.raises(ZeroDivisionError, match="on purpose"):
        torsional_fem().set_law("bit_rock", python_harmonic_cutting(fails_later)).run(out=tmp_path / "a", progress=False)
    with pytest.raises(ValueError, match="asks for 'static_torque_capacity'"):
        torsional_fem().set_law("bit_rock", python_harmonic_cutting(missing_later)).run(out=tmp_path / "b", progress=False)
    assert list(tmp_path.iterdir()) == []


def test_harmonic_is_required_by_a_harmonic_stick_torque():
    law = drillsim.BitRockLaw("python_harmonic_cutting", harmonic_cutting, parameters=PARAMETERS)
    with pytest.raises(Exception, match="has no harmonic="):
        torsional_fem().set_law("bit_rock", law).run(progress=False)


def test_set_law_checks_the_law_kind():
    with pytest.raises(TypeError, match="BitRockLaw"):
        sdof().set_law("bit_rock", drillsim.FrictionLaw("x", lambda s, m, p: s))
    with pytest.raises(TypeError):
        drillsim.BitRockLaw("x", harmonic_cutting, parameters={"flag": ("1", True)})
