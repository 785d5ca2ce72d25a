# %% [markdown]
# # Prototype a random input in Python before writing its C++ plugin
# A random input is a vectorised callable over a block of samples at one step. It draws no randomness of its own:
# it transforms the counter-based standard normals and uniforms drillsim hands it (each a function of seed,
# stream, sample and step), so its results are the same bits for any thread count. First a Python Gaussian white
# noise (seed eq 3.17: xi = sqrt(2 pi S0 / dt) U), which gives the C++ white_noise plugin's results bit for bit;
# then a non-Gaussian white noise of the same intensity, sqrt(2 pi S0 / dt) sqrt(12) (V - 1/2) with V uniform, on
# the linear oscillator of configs/benchmarks/linear_oscillator_monte_carlo.toml. Its stationary E[x^2] depends on
# the noise's variance only (the Lyapunov equation), so all three estimates must agree with the exact value.
# Run headless:
#   PYTHONPATH=build/python python3 examples/python/python_random_input.py
# DRILLSIM_EXAMPLE_FAST=1: 40 samples over 20 s; default: 1000 samples over the config's 100 s.
import math
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import drillsim

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "benchmarks" / "linear_oscillator_monte_carlo.toml"
OUT = Path(os.environ.get("DRILLSIM_EXAMPLE_OUT", "drillsim_plots"))
FAST = os.environ.get("DRILLSIM_EXAMPLE_FAST") == "1"
PARAMETERS = {"S0": ("N^2 s", 0.0), "mean": ("N", 0.0), "unit": ("", "1")}


def study():
    s = drillsim.Study.from_toml(CONFIG).set("output.writers", ["csv"])
    if FAST:
        s.set("solver.samples", 40).set("solver.duration", 20.0)
    return s


def gaussian(state, p):  # the white_noise plugin's operations in its order: the same bits
    return p["mean"] + np.sqrt(2 * math.pi * p["S0"] / state["dt"]) * state["normals"][0]


def uniform(state, p):  # zero mean, the same variance 2 pi S0 / dt, but bounded: not Gaussian
    return p["mean"] + np.sqrt(2 * math.pi * p["S0"] / state["dt"]) * math.sqrt(12.0) * (state["uniforms"][0] - 0.5)


def white(name, draw, **variates):
    return drillsim.RandomInput(name, draw, mean=lambda dt, p: p["mean"],
                                variance=lambda dt, p: 2 * math.pi * p["S0"] / dt, parameters=PARAMETERS, **variates)


# %%
runs = {"C++ white_noise": study().run(progress=False),
        "Python Gaussian": study().set_law("excitation", white("python_gaussian", gaussian)).run(progress=False),
        "Python uniform-based": study().set_law("excitation", white("python_uniform_noise", uniform, normals=0,
                                                                    uniforms=1)).run(progress=False)}
moments = {name: r.summary["base"]["displacement"] for name, r in runs.items()}
assert moments["C++ white_noise"] == moments["Python Gaussian"], "the Python Gaussian must give the plugin's bits"
exact = moments["C++ white_noise"]["second_moment_m2_exact"]
for name, m in moments.items():
    print(f"{name:22s} E[x^2] = {m['second_moment_m2']:.4e} +- {m['second_moment_m2_stderr']:.1e} m^2 "
          f"(z = {m['second_moment_m2_z']:+.2f})")

# %%
fig, ax = plt.subplots(figsize=(6, 3.5))
names = list(moments)
ax.errorbar(range(len(names)), [moments[n]["second_moment_m2"] for n in names],
            yerr=[2 * moments[n]["second_moment_m2_stderr"] for n in names], fmt="o", capsize=4,
            label="Monte Carlo, +- 2 standard errors")
ax.axhline(exact, color="k", linestyle="--", label="exact (Lyapunov)")
ax.set_xticks(range(len(names)), names)
ax.set_ylabel("E[x^2] (m^2)")
ax.set_title("linear oscillator under white noise: C++ and Python inputs")
ax.legend(fontsize=8)
fig.tight_layout()
OUT.mkdir(parents=True, exist_ok=True)
fig.savefig(OUT / "python_random_input.png", dpi=120)
print(f"wrote {OUT / 'python_random_input.png'}")
