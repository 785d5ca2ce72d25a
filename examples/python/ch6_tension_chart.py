# %% [markdown]
# # Chapter 6: the tension chart of every operation, from a TOML study
# The seed's S-well (configs/ch6_hoisting_drag.toml), deterministic case: the axial force along the string for
# hoisting, lowering, rotating off and on bottom, ream out and ream in (seed Fig 6.7a's red line and its siblings),
# with the sinusoidal and helical buckling limits. Run headless:
#   PYTHONPATH=build/python python3 examples/python/ch6_tension_chart.py
# DRILLSIM_EXAMPLE_FAST=1 runs fewer samples (the chart is deterministic, so it does not change);
# DRILLSIM_EXAMPLE_OUT names the folder the plot goes to (default: drillsim_plots).
import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import drillsim

CONFIGS = Path(__file__).resolve().parents[2] / "configs"
OUT = Path(os.environ.get("DRILLSIM_EXAMPLE_OUT", "drillsim_plots"))
FAST = os.environ.get("DRILLSIM_EXAMPLE_FAST") == "1"

# %% The study: the config's deterministic case alone (its random cases are other examples' business)
study = drillsim.Study.from_toml(CONFIGS / "ch6_hoisting_drag.toml")
study.cases = ["deterministic"]
study.set("solver.samples", 200 if FAST else 2000)
result = study.run(progress=not FAST)
chart = result.tables["deterministic/torque_drag_chart"]
units = chart.attrs["units"]
print(result.summary["deterministic"]["hookload_surface_N"], "N hook load when hoisting")

# %% The chart: tension against measured depth, depth downwards as a well plot reads
fig, ax = plt.subplots(figsize=(6, 7))
for column in [c for c in chart.columns if c.startswith("tension_")]:
    ax.plot(chart[column], chart["measured_depth"], label=column.removeprefix("tension_").replace("_", " "))
for limit, style in (("sinusoidal_limit", ":"), ("helical_limit", "--")):
    if limit in chart.columns:
        ax.plot(chart[limit], chart["measured_depth"], "k" + style, lw=1, label=limit.replace("_", " "))
ax.invert_yaxis()
ax.set_xlabel(f"tension ({units['tension_hoisting']})")
ax.set_ylabel(f"measured depth ({units['measured_depth']})")
ax.set_title("S-well, mu = 0.22: tension by operation")
ax.legend(fontsize=8)
OUT.mkdir(parents=True, exist_ok=True)
fig.savefig(OUT / "ch6_tension_chart.png", dpi=120, bbox_inches="tight")
print("wrote", OUT / "ch6_tension_chart.png")
