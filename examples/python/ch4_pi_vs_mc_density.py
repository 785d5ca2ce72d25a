# %% [markdown]
# # Chapter 4: path integration against Monte Carlo, the marginal density of x
# configs/ch4_sdof_stick_slip.toml runs the single-DOF stick-slip model by Monte Carlo and by path integration
# (PI) on the same grid and instants; here both marginal densities of the twist x at a few marked instants are
# overlaid (seed Figs 4.7-4.9), and the L1 distances the config's [[compare]] computes are printed beside the L1
# that the Monte Carlo sample size alone gives. Run headless:
#   PYTHONPATH=build/python python3 examples/python/ch4_pi_vs_mc_density.py
# DRILLSIM_EXAMPLE_FAST=1: 400 samples, 2 cycles and a 50 x 30 grid (seconds); default: 4000 samples, 20 cycles.
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import drillsim

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
OUT = Path(os.environ.get("DRILLSIM_EXAMPLE_OUT", "drillsim_plots"))
FAST = os.environ.get("DRILLSIM_EXAMPLE_FAST") == "1"

# %% Both methods, deterministic mu1
study = drillsim.Study.from_toml(CONFIGS / "ch4_sdof_stick_slip.toml")
study.cases = ["deterministic_mu1", "pi_deterministic_mu1"]
if FAST:
    study.set("solver.samples", 400).set("solver.cycles", 2).set("solver.x_cells", 150).set("solver.v_cells", 30)
else:
    study.set("solver.samples", 4000)
result = study.run(progress=not FAST)
mc = result.tables["deterministic_mu1/mc/marginal_x"]
pi = result.tables["pi_deterministic_mu1/pi/marginal_x"]
l1 = result.tables["comparisons/pi_vs_mc_deterministic_mu1/l1_marginal_x"]
print(l1.to_string(index=False))

# %% The overlay: MC as steps, PI as lines, a few marked instants
points = [c for c in mc.columns if c.startswith("point_")][1::3]
fig, ax = plt.subplots(figsize=(7, 4))
for i, point in enumerate(points):
    colour = f"C{i}"
    ax.step(mc["x"], mc[point], where="mid", color=colour, alpha=0.6, label=f"MC {point}")
    ax.plot(pi["x"], pi[point], color=colour, lw=1.5, label=f"PI {point}")
ax.set_xlabel(f"x ({mc.attrs['units']['x']})")
ax.set_ylabel(f"density ({mc.attrs['units'][points[0]]})")
ax.set_title("single-DOF stick-slip: PI vs MC marginal density of x")
ax.legend(fontsize=7, ncol=2)
OUT.mkdir(parents=True, exist_ok=True)
fig.savefig(OUT / "ch4_pi_vs_mc_density.png", dpi=120, bbox_inches="tight")
print("wrote", OUT / "ch4_pi_vs_mc_density.png")
