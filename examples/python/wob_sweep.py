# %% [markdown]
# # A parameter sweep driven from Python: weight on bit against stick-slip
# A loop over the weight on bit W of the chapter 4 single-DOF model (configs/ch4_sdof_stick_slip.toml, scenario
# mu1 = 0.3), one study.run per value, collecting the Monte Carlo fraction of samples in stick-slip and the mean
# period. The same loop could feed an optimiser; a [sweep] table in the config does it in one run instead.
# Run headless:
#   PYTHONPATH=build/python python3 examples/python/wob_sweep.py
# DRILLSIM_EXAMPLE_FAST=1: 4 values, 40 samples and 2 cycles each; default: 9 values, 1000 samples.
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

# %% The loop
weights = np.linspace(1.5e5, 2.5e5, 4 if FAST else 9)  # N, around the seed's W = 2.0e5 N
rows = []
for weight in weights:
    study = drillsim.Study.from_toml(CONFIGS / "ch4_sdof_stick_slip.toml")
    study.cases = ["deterministic_mu1"]
    study.set("model.weight_on_bit", float(weight))
    study.set("solver.samples", 40 if FAST else 1000)
    if FAST:
        study.set("solver.cycles", 2)
    summary = study.run(threads=2, progress=False).summary["deterministic_mu1"]
    rows.append((weight, summary["mc"]["fraction_with_stick_slip"], summary["deterministic"]["stick_ratio"]))
    print(f"W = {weight:9.0f} N: fraction in stick-slip {rows[-1][1]:.3f}, deterministic stick ratio {rows[-1][2]:.3f}")

# %% The plot
w, fraction, stick_ratio = np.array(rows).T
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(w / 1e3, fraction, "o-", label="MC: fraction of samples with stick-slip")
ax.plot(w / 1e3, stick_ratio, "s--", label="deterministic: stick ratio")
ax.set_xlabel("weight on bit (kN)")
ax.set_ylabel("fraction (1)")
ax.set_title("single-DOF stick-slip against weight on bit")
ax.legend(fontsize=8)
OUT.mkdir(parents=True, exist_ok=True)
fig.savefig(OUT / "wob_sweep.png", dpi=120, bbox_inches="tight")
print("wrote", OUT / "wob_sweep.png")
