"""The cost of a Python law (docs/python.md, "Cost"): one run of the chapter 4 single-DOF study, case
deterministic_mu1, N samples x 20 cycles, one thread, with the C++ plugins (`cpp`), a Python Coulomb friction law
(`python`) or a Python copy of the harmonic_cutting bit-rock law (`bit`, the one tests/python checks bit for bit),
which prints its calls and the wall time inside them. Time them as whole processes, in pairs (A B A B ..., the ratio pair by pair):

  PYTHONPATH=build/python /usr/bin/time -f '%U %S' python3 python/bench/law_bench.py cpp 400
  PYTHONPATH=build/python /usr/bin/time -f '%U %S' python3 python/bench/law_bench.py python 400
"""
import sys
from pathlib import Path

import numpy as np

import drillsim

CONFIG = Path(__file__).resolve().parents[2] / "configs" / "ch4_sdof_stick_slip.toml"


def coulomb(speed, static_coefficient, parameters):
    return np.full(speed.shape, parameters["kinetic_coefficient"]), np.zeros(speed.shape)


which, samples = sys.argv[1], int(sys.argv[2])
study = drillsim.Study.from_toml(CONFIG)
study.cases = ["deterministic_mu1"]
study.set("solver.samples", samples)
law = drillsim.FrictionLaw("python_coulomb", coulomb, parameters={"kinetic_coefficient": ("1", 0.21)})
if which == "python":
    study.set_law("friction", law)
if which == "bit":
    sys.path.insert(0, str(CONFIG.parents[1] / "tests" / "python"))
    from test_python_bit_rock_law import python_harmonic_cutting
    law = python_harmonic_cutting()
    study.set_law("bit_rock", law)
study.run(threads=1, progress=False)
if law.calls:
    print(f"calls {law.calls} seconds {law.seconds:.3f} us_per_call {1e6 * law.seconds / law.calls:.2f}")
