# %% [markdown]
# # Prototype a friction law in Python before writing its C++ plugin
# A friction law is a vectorised callable over a block of contact points: numpy arrays in, numpy arrays out.
# First a Python Coulomb law (seed eq 4.8: constant kinetic mu2), which gives the C++ coulomb plugin's results bit
# for bit; then a Stribeck-like law whose kinetic coefficient falls from mu1 to mu2 with the sliding speed,
# mu(u) = mu2 + (mu1 - mu2) exp(-u / u_s) (the exponential decay of seed eq 3.8's form), tried on the chapter 4
# model without compiling anything. Run headless:
#   PYTHONPATH=build/python python3 examples/python/python_friction_law.py
# DRILLSIM_EXAMPLE_FAST=1: 40 samples and 2 cycles; default: 1000 samples.
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import drillsim

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
OUT = Path(os.environ.get("DRILLSIM_EXAMPLE_OUT", "drillsim_plots"))
FAST = os.environ.get("DRILLSIM_EXAMPLE_FAST") == "1"


def study():
    s = drillsim.Study.from_toml(CONFIGS / "ch4_sdof_stick_slip.toml")
    s.cases = ["deterministic_mu1"]
    s.set("solver.samples", 40 if FAST else 1000)
    if FAST:
        s.set("solver.cycles", 2)
    return s


# %% Coulomb in Python: the same bits as the C++ plugin
def coulomb(speed, static_coefficient, parameters):
    """Kinetic coefficient mu2 in slip, slope 0 (seed eq 4.8)."""
    return np.full(speed.shape, parameters["kinetic_coefficient"]), np.zeros(speed.shape)


python_coulomb = drillsim.FrictionLaw("python_coulomb", coulomb, parameters={"kinetic_coefficient": ("1", 0.21)})
cpp = study().run(progress=False)
python = study().set_law("friction", python_coulomb).run(progress=False)
same = python.summary == cpp.summary and all(np.array_equal(a, python.arrays[n]) for n, a in cpp.arrays.items())
print("Python Coulomb == C++ coulomb, bit for bit:", same)
print(f"{python_coulomb.calls} calls, {1e6 * python_coulomb.seconds / python_coulomb.calls:.1f} us per call")
assert same


# %% A Stribeck-like law: mu falls from mu1 to mu2 over the speed scale u_s
def stribeck(speed, static_coefficient, parameters):
    mu1 = static_coefficient if static_coefficient is not None else parameters["static_coefficient"]
    mu2, scale = parameters["kinetic_coefficient"], parameters["stribeck_speed"]
    decay = np.exp(-speed / scale)
    return mu2 + (mu1 - mu2) * decay, -(mu1 - mu2) * decay / scale


law = drillsim.FrictionLaw("python_stribeck", stribeck,
                           parameters={"kinetic_coefficient": ("1", 0.21), "stribeck_speed": ("rad/s", 0.5)})
trial = study().set_law("friction", law).set("friction.stribeck_speed", 0.5).run(progress=False)
for name, r in (("coulomb", cpp), ("stribeck", trial)):
    print(f"{name:9s}: fraction with stick-slip {r.summary['deterministic_mu1']['mc']['fraction_with_stick_slip']:.3f}")

# %% The two laws' mu(u), and the period densities they give
u = np.linspace(0, 3, 200)
fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
left.plot(u, coulomb(u, None, {"kinetic_coefficient": 0.21})[0], label="Coulomb (eq 4.8)")
left.plot(u, stribeck(u, None, {"static_coefficient": 0.3, "kinetic_coefficient": 0.21, "stribeck_speed": 0.5})[0],
          label="Stribeck-like, u_s = 0.5 rad/s")
left.set_xlabel("sliding speed (rad/s)")
left.set_ylabel("kinetic coefficient (1)")
left.legend(fontsize=8)
for name, r in (("coulomb", cpp), ("stribeck", trial)):
    t = r.tables["deterministic_mu1/mc/period_density"]
    right.step(t["period_s"], t["density"], where="mid", label=name)
right.set_xlabel("stick-slip period (s)")
right.set_ylabel("density (1/s)")
right.legend(fontsize=8)
OUT.mkdir(parents=True, exist_ok=True)
fig.savefig(OUT / "python_friction_law.png", dpi=120, bbox_inches="tight")
print("wrote", OUT / "python_friction_law.png")
