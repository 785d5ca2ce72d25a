#!/usr/bin/env bash
# monte_carlo's phase maps at the marked instants t0..t13 (plugins/solvers/monte_carlo/phase_maps.hpp): the chapter
# solver's mc/marginal_x, mc/marginal_v, mc/marked_points and mc/density/* from the general solver. Usage:
# phase_maps_monte_carlo.sh DRILLSIM SOURCE_DIR PART, PART one of
#   chapter    seed chapter 4's base case without noise (tests/models/phase_maps_chapter_vs_general.toml), where every
#              sample of both solvers follows the deterministic cycle: a [[compare]] of monte_carlo's maps with
#              stick_slip_monte_carlo's, each marginal equal to the chapter's exactly (L1 = 0: the same cell, the same
#              1 / dx), the stick mass equal, mean x and x' within one step of the motion (below);
#   outside    a grid that leaves the sample off it: counted in mc.outside / mc.stick_outside, never dropped;
#   refusals   check refuses a partial grid, an empty range, a grid without leave_stick (exit 2, naming the key);
#   compare    the [[compare]] tables of configs/benchmarks/ch4_sdof_stick_slip_composed_maps.toml (general Monte
#              Carlo against the shipped path-integration cases) run and write their L1 and z-scores.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
part=$3
pair="$source/tests/models/phase_maps_chapter_vs_general.toml"
maps="$source/configs/benchmarks/ch4_sdof_stick_slip_composed_maps.toml"

case "$part" in
chapter)
  run "$pair" pair
  # One python for every check (a process per value would take seconds).
  /usr/bin/python3 - pair <<'PY' || fail "monte_carlo's phase maps differ from the chapter solver's"
import csv, json, sys
summary = json.load(open(sys.argv[1] + "/summary.json"))
c = summary["comparisons"]["general_vs_chapter"]
bad = []
# t0..t12: both solvers' one sample in the same cell of x (stick line included) and of x' (slipping part), the same
# density 1 / dx; the same stick mass.
for k in range(13):
    p = "point_%02d" % k
    for name in ("l1_marginal_x", "l1_marginal_v"):
        if c[name][p] != 0: bad.append("%s %s = %r" % (p, name, c[name][p]))
    g, h = summary["general"]["mc"]["stick_mass"][p], summary["chapter"]["mc"]["stick_mass"][p]
    if g != h: bad.append("%s stick mass %r, the chapter's %r" % (p, g, h))
# t13 is the deterministic entry into stick: each solver's own switch (O(dt) apart) decides whether the sample is
# already stuck there (measured: the general stuck, the chapter one step short of it). Its x is in the same cell
# either way; its x' is within the stick band of the stick speed in both (the bound on mean x' below).
if c["l1_marginal_x"]["point_13"] != 0: bad.append("point_13 l1_marginal_x = %r" % c["l1_marginal_x"]["point_13"])
# Mean x and x' at every instant: the two schemes (central difference, stochastic Heun; both at dt = 0.5 ms, the
# transitions located to a step) may lag each other by up to one step dt~ = omega_n dt = 1.565e-3: |dx| <= 0.8 dt~
# = 1.25e-3 (|x'| <= 0.8 on the grid) and |dx'| <= 2 dt~ = 3.1e-3 (|x''| <= 2 in slip); measured 5.2e-4 and 2.6e-3
# (the latter at t13, inside the stick band e~ = 0.003). A mark moved by one Delta would be off by 0.05 and more.
d = c["max_abs_difference_marked_points"]
if not d["mean_x"] <= 1.25e-3: bad.append("mean x differs by %r" % d["mean_x"])
if not d["mean_v"] <= 3.1e-3: bad.append("mean x' differs by %r" % d["mean_v"])
# The instants: Delta from each solver's own cycle, t13 - t0 the same within 4 dt (t_s counts from t0 in the general
# solver, from the cycle search's origin in the chapter's).
rows = list(csv.reader(open(sys.argv[1] + "/chapter/mc/marked_points.csv")))
head = [h.split(" ")[0] for h in rows[0]]
span = float(rows[14][head.index("t_s")]) - float(rows[1][head.index("t_s")])
general = summary["general"]["marked"]["point_13"]["time_s"]
if not abs(general - span) <= 0.002: bad.append("t13 - t0 = %r s, the chapter's %r s" % (general, span))
if bad:
    sys.exit("\n".join(bad))
PY
  echo "ok: monte_carlo's marginals of x and x' are the chapter solver's at t0..t13 (t13's x' within the band)"
  ;;
outside)
  # x_max = 2.0: the stuck sample at t0 (x = 2.47) and the slipping one at t5 (x = 2.57) are off the grid.
  run "$pair" narrow --case general --set solver.x_max=2.0
  /usr/bin/python3 - narrow <<'PY' || fail "samples off the grid are not counted"
import csv, json, sys
mc = json.load(open(sys.argv[1] + "/summary.json"))["general"]["mc"]
bad = []
# t0: the stuck sample off the grid counted in stick_outside, and still in the stick mass; t5: the slipping one in
# outside; t11: the sample at x = 1.87 on the grid.
for group, point, expected in (("stick_outside", "point_00", 1), ("stick_mass", "point_00", 1),
                               ("outside", "point_05", 1), ("outside", "point_11", 0), ("stick_outside", "point_11", 0)):
    if mc[group][point] != expected: bad.append("%s.%s = %r, expected %r" % (group, point, mc[group][point], expected))
# The marginal of x integrates to 1 - outside - stick_outside: 0 at t5, 1 at t11.
rows = list(csv.reader(open(sys.argv[1] + "/general/mc/marginal_x.csv")))
head = [h.split(" ")[0] for h in rows[0]]
dx = float(rows[2][0]) - float(rows[1][0])
for name, expected in (("point_00", 0.0), ("point_05", 0.0), ("point_11", 1.0)):
    total = sum(float(r[head.index(name)]) for r in rows[1:]) * dx
    if abs(total - expected) > 1e-12: bad.append("marginal_x %s integrates to %r, expected %r" % (name, total, expected))
if bad:
    sys.exit("\n".join(bad))
PY
  echo "ok: samples off the grid are counted in mc.outside and mc.stick_outside, the marginals integrate to the rest"
  ;;
refusals)
  refused "$pair" "x_max.*not above" --case general --set solver.x_max=0.5
  refused "$pair" "x_min.*leave_stick" --case general --set solver.initial_state='"rest"'
  sed '/^v_cells = 120$/d' "$pair" >partial.toml
  refused partial.toml "v_cells.*missing" --case general
  echo "ok: check refuses a partial grid, x_max <= x_min and a grid without leave_stick"
  ;;
compare)
  # The release window of the PI cases reduced as in the chapter config's smoke run (tests/configs/reduced_settings.txt).
  run "$maps" maps --set solver.samples=20 --set solver.leave_stick_search_duration=40 --set solver.x_cells=150 \
    --set solver.v_cells=30 --set solver.release_substeps=2 --set solver.release_x_cells=200 \
    --set solver.release_v_cells=40 --set 'output.writers=["csv"]'
  /usr/bin/python3 - maps/summary.json <<'PY' || fail "the comparisons of the maps config are incomplete"
import json, math, sys
comparisons = json.load(open(sys.argv[1]))["comparisons"]
bad = []
for name in ("pi_vs_mc_deterministic_mu1", "pi_vs_mc_random_mu1"):
    c = comparisons[name]
    for group, key in (("l1_marginal_x", "max"), ("l1_marginal_v", "max"), ("l1_noise_floor_marginal_x", "point_07"),
                       ("max_abs_z_marked_points", "mean_x"), ("max_abs_z_marked_points", "stick_mass"),
                       ("max_abs_difference_marked_points", "std_v")):
        v = c.get(group, {}).get(key)
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0): bad.append("%s: %s.%s = %r" % (name, group, key, v))
    # The L1 of two densities is at most 2 (above 0: 20 samples do not match a PI density); t2..t13's 12 map pairs
    # share colour scales (t0, t1: every sample stuck, no slipping density to draw).
    for group in ("l1_marginal_x", "l1_marginal_v"):
        if not 0 < c[group]["max"] <= 2: bad.append("%s: %s.max = %r" % (name, group, c[group]["max"]))
    if c.get("shared_colour_scales") != 12: bad.append("%s: %r map pairs" % (name, c.get("shared_colour_scales")))
if bad:
    sys.exit("\n".join(bad))
PY
  echo "ok: the [[compare]] tables of ch4_sdof_stick_slip_composed_maps.toml run (general Monte Carlo vs PI)"
  ;;
*) fail "unknown part $part" ;;
esac
