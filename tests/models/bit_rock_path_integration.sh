#!/usr/bin/env bash
# model_path_integration with a one-DOF second-order model's stick line (engines/model/model_path_integration.hpp,
# one_dof_line) on seed chapter 4's model with its bit-rock contact, against the chapter solver path_integration on
# the same grid, step and start: the stick probability at each of the 14 instants t0..t13, on the base case without
# the harmonic at omega~ = 0.1 (tests/models/sdof_stick_line_pi.toml and its twin sdof_stick_line_chapter_pi.toml) and
# on the base case itself (configs/benchmarks/ch4_base_case_general_path_integration.toml, started at the chapter's t0
# in the harmonic's phase; twin tests/models/ch4_base_case_chapter_pi.toml), with the release window, and the chapter tables phase_maps = true writes. Usage: bit_rock_path_integration.sh DRILLSIM SOURCE_DIR
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
models="$source/tests/models"
compare() {  # compare CHAPTER_CONFIG GENERAL_CONFIG NAME [--set ... for both solvers]
  "$drillsim" run "$1" --out "chapter_$3" --quiet "${@:4}" >chapter.log 2>&1 ||
    { cat chapter.log >&2; fail "$3: the chapter solver did not run"; }
  "$drillsim" run "$2" --out "general_$3" --quiet "${@:4}" >general.log 2>&1 ||
    { cat general.log >&2; fail "$3: model_path_integration did not run"; }
  # Both march the same grid with one step per marked interval, so they differ only in the drift's linearisation
  # (linear in the chapter, linearised along the mean path here: the same drift for Coulomb friction in slip).
  # Measured: <= 1.6e-8 apart at every instant, in both cases. The grid's own error (200 x 120 against 300 x 180
  # cells of the chapter solver) at t12 / t13 is 5.5e-4 / 4.0e-3 (b = 0) and 1.8e-7 / 0.011 (base case). Bound 1e-5:
  # a change of the stick rule (release point, entry at g - e, the cutting torque or its phase) moves t13 far more.
  # The chapter's t13 mass must be the re-entry (0.4 .. 0.6).
  /usr/bin/python3 - "chapter_$3/summary.json" "general_$3/summary.json" "$3" <<'PY' || fail "$3: model_path_integration against the chapter"
import json, sys
chapter = json.load(open(sys.argv[1]))["base"]["pi"]["stick_mass"]
general = json.load(open(sys.argv[2]))["base"]["transient"]
ok = general["instants"] == 14 and 0.4 < chapter["point_13"] < 0.6
for k in range(14):
    c, g = chapter["point_%02d" % k], general[str(k)]["stick_probability"]
    if not abs(g - c) <= 1e-5:
        print("stick probability at t%d: model_path_integration %r vs the chapter's %r" % (k, g, c), file=sys.stderr)
        ok = False
print("ok: %s: stick probability at t0..t13 within 1e-5 of the chapter's (t12 %r, t13 %r)"
      % (sys.argv[3], general["12"]["stick_probability"], general["13"]["stick_probability"]))
sys.exit(0 if ok else 1)
PY
}
compare "$models/sdof_stick_line_chapter_pi.toml" "$models/sdof_stick_line_pi.toml" "b=0, omega~=0.1"
compare "$models/ch4_base_case_chapter_pi.toml" "$source/configs/benchmarks/ch4_base_case_general_path_integration.toml" \
  "base case"
# With the stick-line crossings inside a step and the drift-aware reflection with the reversed friction's pause
# (both keys of both solvers; the chapter's pause is its default): measured 1.4e-8 apart at every instant, t13 0.51757
# against 0.49646 without them, so a pause or bridge share computed differently from the chapter's fails the bound.
compare "$models/ch4_base_case_chapter_pi.toml" "$source/configs/benchmarks/ch4_base_case_general_path_integration.toml" \
  "base case with crossings and the drift-aware reflection" --set solver.stick_line_crossings=true \
  --set solver.reflection_drift=true
# With the shipped chapter-4 PI settings: crossings, the drift-aware reflection and the step from the leave in 8 release
# sub-steps on the window grid (release_substeps, engines/path_integration/release_window.hpp, one function for both
# solvers), on a coarse grid (130 x 40 main, 170 x 40 window cells; about 0.9 s a run). Every marked instant's stick
# mass and the mean and std of x and x' (the chapter's units: x = q / 2 pi, x' = q' / (2 pi omega_n)) are compared.
# Measured: stick mass 2.8e-8 apart (t13), moments 4.6e-9; with release_substeps left out of the general run only
# (the sub-steps ignored) 1.6e-3 (t13 stick mass) and 3.4e-4 (t5 mean x), so the bounds 1e-6 and 1e-7 fail then.
window=(--set solver.stick_line_crossings=true --set solver.reflection_drift=true --set solver.release_substeps=8
  --set solver.x_cells=130 --set solver.release_x_cells=170 --set solver.release_v_cells=40)
"$drillsim" run "$models/ch4_base_case_chapter_pi.toml" --out chapter_window --quiet "${window[@]}" \
  --set solver.v_cells=40 >chapter.log 2>&1 || { cat chapter.log >&2; fail "release window: the chapter solver did not run"; }
"$drillsim" run "$source/configs/benchmarks/ch4_base_case_general_path_integration.toml" --out general_window --quiet \
  "${window[@]}" --set solver.rate_cells=40 --set solver.phase_maps=true --set 'output.writers=["csv"]' >general.log 2>&1 ||
  { cat general.log >&2; fail "release window: model_path_integration did not run"; }
/usr/bin/python3 - chapter_window general_window <<'PY' || fail "release window: model_path_integration against the chapter"
import csv, json, math, sys
rows = [{k.split(" [")[0]: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1] + "/pi/marked_points.csv"))]
omega_n = json.load(open(sys.argv[1] + "/summary.json"))["base"]["omega_n_rad_s"]
summary = json.load(open(sys.argv[2] + "/summary.json"))["base"]
general = summary["transient"]
ok = general["instants"] == 14 and len(rows) == 14 and summary["pi"]["release_substeps"] == 8
worst = {}
for k in range(14):
    t = general[str(k)]
    values = {"stick_mass": t["stick_probability"],
              "mean_x": t["displacement"]["mean_rad"] / (2 * math.pi),
              "std_x": math.sqrt(t["displacement"]["variance_rad2"]) / (2 * math.pi),
              "mean_v": t["rate"]["mean_rad_per_s"] / (2 * math.pi * omega_n),
              "std_v": math.sqrt(max(t["rate"]["variance_rad2_per_s2"], 0.0)) / (2 * math.pi * omega_n)}
    for name, value in values.items():
        bound = 1e-6 if name == "stick_mass" else 1e-7
        difference = abs(value - rows[k][name])
        worst[name] = max(worst.get(name, 0.0), difference)
        if not difference <= bound:
            print("%s at t%d: model_path_integration %r vs the chapter's %r (bound %g)" % (name, k, value, rows[k][name], bound),
                  file=sys.stderr)
            ok = False
print("ok: release window: t0..t13 stick mass and moments as the chapter's (largest differences %s)"
      % ", ".join("%s %.1e" % item for item in worst.items()))
sys.exit(0 if ok else 1)
PY
# The same general run with phase_maps = true writes the chapter's own tables (plugins/solvers/model_path_integration/
# phase_maps.hpp): pi/marked_points, pi/marginal_x and pi/marginal_v with the chapter's names, columns and units
# (x = q / 2 pi, x' = q' / (2 pi omega_n), t = omega_n t_s), read as a [[compare]] reads them. Measured on this grid:
# marked points within 2.8e-8 (stick mass) and 4.6e-9 (moments), t within 3e-14, the marginals' L1 difference
# within 1e-6 per instant. Bounds: 1e-6 / 1e-7 as above, t and t_s 1e-9, marginals' L1 1e-5; a column or a density
# scaled by 2 pi or omega_n = 3.13 too much or too little (or a marginal per unit q) is off by O(1) and fails.
/usr/bin/python3 - chapter_window general_window "$models" <<'PY' || fail "phase maps: model_path_integration's pi/ tables against the chapter's"
import sys
sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, sys.argv[3])
from pi_tables import chapter_tables
worst = {}
tables, ok = chapter_tables(sys.argv[1], sys.argv[2])
for name, axis, chapter, general in tables:
    for column, values in chapter.items():
        if axis is None:
            bound = {"stick_mass": 1e-6, "t": 1e-9 * max(map(abs, values)), "t_s": 1e-9 * max(map(abs, values))}.get(column, 1e-7)
            difference = max(abs(a - b) for a, b in zip(values, general[column]))
        elif column == axis:
            bound, difference = 1e-9, max(abs(a - b) for a, b in zip(values, general[column]))
        else:  # the L1 distance of the two densities over the cells
            width = chapter[axis][1] - chapter[axis][0]
            bound, difference = 1e-5, sum(abs(a - b) for a, b in zip(values, general[column])) * width
            column = name + "." + column
        worst[column] = difference
        if not difference <= bound:
            print("%s: model_path_integration differs from the chapter's by %g (bound %g)" % (column, difference, bound),
                  file=sys.stderr)
            ok = False
ok = ok and len(worst) == 9 + 2 * 15
print("ok: phase maps: pi/marked_points and the marginals as the chapter's (largest: stick_mass %.1e, mean_x %.1e, "
      "marginal_x L1 %.1e, marginal_v L1 %.1e)" % (worst.get("stick_mass", -1), worst.get("mean_x", -1),
      max(v for k, v in worst.items() if k.startswith("marginal_x.")), max(v for k, v in worst.items() if k.startswith("marginal_v."))))
sys.exit(0 if ok else 1)
PY
# The release window resolves the leave of a start stuck on the line at a step instant; `check` refuses a start that
# is not stuck, a leave between the steps and a window too coarse for its sub-step's kernel (section 8.1).
general_config="$source/configs/benchmarks/ch4_base_case_general_path_integration.toml"
refused "$general_config" "this start is not stuck" --set solver.release_substeps=8 --set solver.initial_rate=7.0
refused "$general_config" "is not a step instant" --set solver.release_substeps=8 --set solver.initial_displacement=15.6
refused "$general_config" "release_x_cells of at least" --set solver.release_substeps=8 --set solver.release_x_cells=60 \
  --set solver.x_cells=130 --set solver.rate_cells=40
refused "$source/configs/benchmarks/rigid_rotor_transient_path_integration.toml" "no leave from stick" \
  --set solver.release_substeps=4
# The keys act on a 2-D stick line only: a model without one refuses them.
refused "$source/configs/benchmarks/rigid_rotor_transient_path_integration.toml" "stick point holds what reaches it" \
  --set solver.stick_line_crossings=true
# The chapter's tables are of a one-DOF rotation model with a stick line only: any other kind refuses phase_maps.
refused "$source/configs/benchmarks/rigid_rotor_transient_path_integration.toml" \
  "the chapter-4 phase maps are of a one-DOF second-order model with a stick line" --set solver.phase_maps=true
refused "$source/configs/benchmarks/pendulum_stick_slip_transient_path_integration.toml" \
  "the chapter-4 phase maps are of a one-DOF second-order model with a stick line" --set solver.phase_maps=true
# release_steps (the window over several main steps, the chapter's substeps) needs the window and no output inside it.
refused "$general_config" "it needs release_substeps > 0" --set solver.release_steps=2
refused "$general_config" "falls inside the release window" --set solver.release_substeps=8 --set solver.release_steps=2
# A random static friction mu1 ~ N(0.3, 0.01) (the chapter's pi_random_mu1, seed eq 4.23, Fig 4.4): the chapter solver
# with [random.static_friction], model_path_integration with monte_carlo's form, [static_friction]; both start stuck
# on the line and leave at t1 along the Gaussian of twists at capacity (engines/path_integration/stuck_start.hpp), with
# crossings, the drift-aware reflection and 2 release sub-steps on a coarse grid (150 x 30 main, 200 x 40 window
# cells; about 0.2 s CPU a run). Measured: stick mass 1.9e-8 apart (t13 0.49307), moments 2.7e-9, marginals' L1
# 1.5e-7; with the general run's std 10 % too large (0.011) std x at t0 is 5.2e-3 off and the t13 stick mass 1.1e-4,
# with mu1 deterministic there (std 0) std x 5.2e-2: the bounds 1e-6 (stick mass), 1e-7 (moments) and 1e-5 (L1)
# fail both. pi.leave_x_std (the chapter's 0.05190 in x = q / 2 pi) must agree to 1e-12 relative.
cp "$models/ch4_base_case_chapter_pi.toml" chapter_random.toml
printf '\n[random.static_friction]\nplugin = "gaussian"\nmean = 0.3\nstd = 0.01\n' >>chapter_random.toml
cp "$general_config" general_random.toml
printf '\n[static_friction]\nplugin = "gaussian"\nmean = 0.3\nstd = 0.01\nunit = "1"\n' >>general_random.toml
random_window=(--set solver.stick_line_crossings=true --set solver.reflection_drift=true --set solver.release_substeps=2
  --set solver.x_cells=150 --set solver.release_x_cells=200 --set solver.release_v_cells=40)
"$drillsim" run chapter_random.toml --out chapter_random --quiet "${random_window[@]}" --set solver.v_cells=30 \
  >chapter.log 2>&1 || { cat chapter.log >&2; fail "random mu1: the chapter solver did not run"; }
"$drillsim" run general_random.toml --out general_random --quiet "${random_window[@]}" --set solver.rate_cells=30 \
  --set solver.phase_maps=true --set 'output.writers=["csv"]' >general.log 2>&1 ||
  { cat general.log >&2; fail "random mu1: model_path_integration did not run"; }
/usr/bin/python3 - chapter_random general_random "$models" <<'PY' || fail "random mu1: model_path_integration against the chapter"
import json, sys
sys.dont_write_bytecode = True  # nothing written into the source tree
sys.path.insert(0, sys.argv[3])
from pi_tables import chapter_tables, pair, table
chapter_pi = json.load(open(sys.argv[1] + "/summary.json"))["base"]["pi"]
general_pi = json.load(open(sys.argv[2] + "/summary.json"))["base"]["pi"]
ok = chapter_pi["leave_x_std"] > 0.05 and abs(general_pi["leave_x_std"] / chapter_pi["leave_x_std"] - 1) <= 1e-12
if not ok:
    print("pi.leave_x_std: %r vs the chapter's %r" % (general_pi["leave_x_std"], chapter_pi["leave_x_std"]), file=sys.stderr)
worst = {}
tables, complete = chapter_tables(sys.argv[1], sys.argv[2])
ok = ok and complete
for name, axis, chapter, general in tables:
    for column, values in chapter.items():
        if column in ("index", "t", "t_s", "x", "v"):
            continue
        if axis is None:
            bound = 1e-6 if column == "stick_mass" else 1e-7
            difference = max(abs(a - b) for a, b in zip(values, general[column]))
        else:  # the L1 distance of the two densities over the cells
            bound = 1e-5
            difference = sum(abs(a - b) for a, b in zip(values, general[column])) * (chapter[axis][1] - chapter[axis][0])
            column = name + "." + column
        worst[column] = difference
        if not difference <= bound:
            print("random mu1: %s differs from the chapter's by %g (bound %g)" % (column, difference, bound), file=sys.stderr)
            ok = False
# The chapter's diagnostics under its names and units (plugins/solvers/model_path_integration/diagnostics.hpp), and
# pi/balance row by row, relative 1e-6 (the window's bounds, from the trial step's moments: 1e-6 absolute, its cells
# are about 4e-3 wide). Measured: 2e-8 relative, 1.3e-8 absolute for the window's v_min; a value in SI (x 2 pi times
# the chapter's, G 1211 times) or a step counted twice fails.
for key in ("S0", "noise_intensity", "steps", "max_step_outflow", "outside_total", "outflow_v_min", "x_kernel_sd_over_node_gap",
            "reflection_pause", "reflection_pause_kappa_at_leave", "release_window_x_min", "release_window_x_max",
            "release_window_v_min", "unresolved"):
    a, b = chapter_pi[key], general_pi.get(key, float("nan"))
    if not abs(a - b) <= (1e-6 if key.startswith("release_window") else 1e-6 * abs(a) + 1e-15):
        print("pi.%s: model_path_integration %r vs the chapter's %r" % (key, b, a), file=sys.stderr)
        ok = False
balance = pair(sys.argv[1], sys.argv[2], "balance")
if balance is None or len(balance[0]["step"]) != 12:
    ok = False
else:
    for column, values in balance[0].items():
        if max(abs(a - b) for a, b in zip(values, balance[1][column])) > 1e-6 * max(1.0, max(map(abs, values))):
            print("pi/balance %s differs from the chapter's" % column, file=sys.stderr)
            ok = False
ok = ok and len(worst) == 6 + 2 * 14 and table(sys.argv[1], "marked_points")["std_x"][0] > 0.05
print("%s: random mu1: pi/marked_points and the marginals against the chapter's (largest: stick_mass %.1e, std_x %.1e, "
      "marginal_x L1 %.1e)" % ("ok" if ok else "failed", worst.get("stick_mass", -1), worst.get("std_x", -1),
      max([v for k, v in worst.items() if k.startswith("marginal_x.")] or [-1])))
sys.exit(0 if ok else 1)
PY
# [static_friction] is served where mu1 acts through the starting field only: `check` refuses (exit 2, at the table)
# another law than an untruncated Gaussian, a unit, a friction law whose kinetic branch moves with mu1, a start not
# stuck on the line and a model without a 2-D stick line.
refused general_random.toml "is not an untruncated Gaussian" --set static_friction.lower=0.25
sed 's/^plugin = "gaussian"$/plugin = "uniform"/; s/^mean = 0.3$/lower = 0.28/; s/^std = 0.01$/upper = 0.32/' \
  general_random.toml >general_uniform.toml
refused general_uniform.toml "is not an untruncated Gaussian"
refused general_random.toml "a friction coefficient is dimensionless" --set static_friction.unit=N
refused general_random.toml "needs a point start stuck on the stick line" --set solver.initial_rate=7.0
sed 's/^plugin = "coulomb"$/plugin = "exponential"/; s/^kinetic_coefficient = 0.21$/coulomb_coefficient = 0.21\ndecay = 1.0/' \
  general_random.toml >general_exponential.toml
refused general_exponential.toml "kinetic coefficient depends on mu_s"
cp "$source/configs/benchmarks/rigid_rotor_transient_path_integration.toml" rotor_random.toml
printf '\n[static_friction]\nplugin = "gaussian"\nmean = 0.3\nstd = 0.01\nunit = "1"\n' >>rotor_random.toml
refused rotor_random.toml "only as the starting field along a one-DOF second-order model's stick line"
