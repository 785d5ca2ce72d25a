"""The cost of a Python random input (docs/python.md, "A random input in Python"): one run of the linear-oscillator
Monte Carlo benchmark (configs/benchmarks/linear_oscillator_monte_carlo.toml), N samples x 100 s at dt = 2 ms (50,000
steps, one draw per block of samples per step), one thread, with the C++ white_noise plugin (`cpp`) or the Python
white noise below (`python`, tests/python/test_python_random_input.py's, which gives the same bits; not imported from
there, as that would import pytest into the timing), which prints its calls and the
wall time inside them. Time them as whole processes, in pairs (A B A B ..., the ratio pair by pair):

  PYTHONPATH=build/python /usr/bin/time -f '%U %S' python3 python/bench/random_bench.py cpp 64
  PYTHONPATH=build/python /usr/bin/time -f '%U %S' python3 python/bench/random_bench.py python 64
"""
import math
import sys
from pathlib import Path

import drillsim

ROOT = Path(__file__).resolve().parents[2]
which, samples = sys.argv[1], int(sys.argv[2])
study = drillsim.Study.from_toml(ROOT / "configs" / "benchmarks" / "linear_oscillator_monte_carlo.toml")
study.set("solver.samples", samples).set("output.writers", ["csv"])
if which == "python":
    noise = drillsim.RandomInput(
        "python_white_noise", lambda s, p: p["mean"] + math.sqrt(2 * math.pi * p["S0"] / s["dt"]) * s["normals"][0],
        mean=lambda dt, p: p["mean"], variance=lambda dt, p: 2 * math.pi * p["S0"] / dt,
        parameters={"S0": ("N^2 s", 0.0), "mean": ("N", 0.0), "unit": ("", "1")})
    study.set_law("excitation", noise)
study.run(threads=1, progress=False)
if which == "python":
    print(f"calls {noise.calls} seconds {noise.seconds:.3f} us_per_call {1e6 * noise.seconds / noise.calls:.2f}")
