#!/usr/bin/env bash
# The chapter-4 deterministic reference cycle's keys in the general solvers (engines/model/reference_cycle_keys.hpp)
# against the chapter solvers' at reduced settings. Usage: leave_stick_reference_cycle.sh DRILLSIM SOURCE_DIR PART,
# PART one of
#   monte_carlo      configs/benchmarks/ch4_sdof_stick_slip_composed.toml (monte_carlo, initial_state = "leave_stick")
#                    against configs/ch4_sdof_stick_slip.toml's deterministic_mu1 (stick_slip_monte_carlo): every
#                    deterministic.* key and every top-level chapter key (the groups f0.., the model's J_kg_m2..,
#                    time_step..) and the tables deterministic/bifurcation.csv, deterministic/cycle.csv;
#   path_integration configs/benchmarks/ch4_sdof_stick_slip_general_path_integration.toml's pi_deterministic_mu1
#                    (model_path_integration, initial_state = "leave_stick") against the chapter's
#                    pi_deterministic_mu1 (path_integration) on the same reduced grid: pi.leave_time, pi.leave_x,
#                    pi.marked_interval, pi.slip_duration and the top-level keys, and the stick mass at t0..t13;
#   refusals         check refuses (exit 2, naming the key) the numbers given together with the search, the search's
#                    keys without it, and a model the search cannot serve.
# Both sides run the same search (engines/stick_slip/reference_cycle.hpp) at the same step, 1.5 ms, so the keys are
# expected bit-equal; the bound 1e-9 relative fails on a wrong unit (a factor omega_n = 3.13 or 2 pi), on a cycle found
# at another step (measured: at 1 ms instead of 1.5 ms the slip duration moves by 1.0e-7 relative, strobe_x_00 by
# 6.2e-7) or of another mu1.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
part=$3
chapter="$source/configs/ch4_sdof_stick_slip.toml"
reduced_pi=(--set solver.x_cells=150 --set solver.release_substeps=2 --set solver.release_x_cells=200
  --set solver.release_v_cells=40 --set 'output.writers=["csv"]')
same_keys() {  # same_keys CHAPTER_SUMMARY CHAPTER_CASE GENERAL_SUMMARY GENERAL_CASE KEY_SET
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
chapter = json.load(open(sys.argv[1]))[sys.argv[2]]
general = json.load(open(sys.argv[3]))[sys.argv[4]]
model = ["C_N_m_s_per_rad", "J_from_geometry_kg_m2", "J_kg_m2", "K_N_m_per_rad", "K_from_geometry_N_m_per_rad",
         "collar_weight_N", "pipe_weight_N", "top_speed_rad_s", "top_speed_rpm", "weight_on_bit_N",
         "weight_on_bit_from_hook_load_N"]
groups = ["c", "f0", "f1", "f2", "f_cutting", "f_kinetic", "f_static", "leave_x", "omega_1", "omega_n_rad_s",
          "omega_tilde", "stick_tolerance", "xi"]
keys = model + groups
if sys.argv[5] == "monte_carlo":
    keys += ["time_step", "time_step_s", "time_step_requested_s"]
    keys += ["deterministic." + k for k in chapter["deterministic"]]
    # the full set the chapter writes: a key the chapter has and the general run lacks fails below
    expected = {"cycle_stick_ratio", "entry_x", "entry_x_15", "has_stick", "leave_phase_rad", "leave_x",
                "marked_interval", "multiplicity", "period", "period_s", "simulated_periods", "slip_duration",
                "slip_duration_s", "stick_duration", "stick_duration_s", "stick_ratio", "stick_slip_severity_1",
                "strobe_x_00", "strobe_x_15"}
    missing = expected - set(chapter["deterministic"])
    if missing:
        sys.exit("the chapter run lacks %s" % sorted(missing))
else:
    keys += ["pi." + k for k in ("leave_time", "leave_x", "marked_interval", "slip_duration")]
    keys += ["pi.stick_mass.point_%02d" % k for k in range(14)]
def get(d, key):
    for part in key.split("."):
        d = d[part]
    return d
ok = True
for key in keys:
    c = get(chapter, key)
    try:
        g = get(general, key)
    except KeyError:
        print("missing in the general run: %s (chapter %r)" % (key, c), file=sys.stderr)
        ok = False
        continue
    # the stick masses: the two marches, 1e-7 (pich4b: 3.6e-8 at the shipped grid); the cycle's keys: 1e-9 relative
    bound = 1e-7 if ".stick_mass." in key else 1e-9 * max(abs(c), 1.0)
    if not abs(g - c) <= bound:
        print("%s: general %r, chapter %r (bound %g)" % (key, g, c, bound), file=sys.stderr)
        ok = False
print("ok: %d keys of %s equal the chapter's" % (len(keys), sys.argv[5]) if ok else "FAIL", file=sys.stderr)
sys.exit(0 if ok else 1)
PY
}
same_table() {  # same_table CHAPTER_CSV GENERAL_CSV: every number within 1e-9 relative, the same header
  /usr/bin/python3 - "$1" "$2" <<'PY'
import csv, math, sys
a = list(csv.reader(l for l in open(sys.argv[1]) if not l.startswith("#")))
b = list(csv.reader(l for l in open(sys.argv[2]) if not l.startswith("#")))
if a[0] != b[0] or len(a) != len(b):
    sys.exit("%s: header %s / %d rows, general %s / %d rows" % (sys.argv[1], a[0], len(a), b[0], len(b)))
for ra, rb in zip(a[1:], b[1:]):
    for x, y in zip(ra, rb):
        x, y = float(x), float(y)
        if not (math.isnan(x) and math.isnan(y)) and not abs(x - y) <= 1e-9 * max(abs(x), 1.0):
            sys.exit("%s: %r against the general run's %r" % (sys.argv[1], x, y))
PY
}
case $part in
monte_carlo)
  run "$chapter" chap --case deterministic_mu1 --set solver.samples=20 --set solver.cycles=1 --set 'output.writers=["csv"]'
  run "$source/configs/benchmarks/ch4_sdof_stick_slip_composed.toml" comp --case deterministic_mu1 \
    --set solver.samples=20 --set solver.duration=1.5 --set 'output.writers=["csv"]'
  same_keys chap/summary.json deterministic_mu1 comp/summary.json deterministic_mu1 monte_carlo ||
    fail "monte_carlo's chapter keys"
  for table in bifurcation cycle marked_points; do
    same_table "chap/deterministic_mu1/deterministic/$table.csv" "comp/deterministic_mu1/deterministic/$table.csv" ||
      fail "deterministic/$table.csv"
  done
  ;;
path_integration)
  run "$chapter" chap --case pi_deterministic_mu1 --set solver.v_cells=30 "${reduced_pi[@]}"
  run "$source/configs/benchmarks/ch4_sdof_stick_slip_general_path_integration.toml" general \
    --case pi_deterministic_mu1 --set solver.rate_cells=30 "${reduced_pi[@]}"
  same_keys chap/summary.json pi_deterministic_mu1 general/summary.json pi_deterministic_mu1 path_integration ||
    fail "model_path_integration's chapter keys"
  ;;
refusals)
  config="$source/configs/benchmarks/ch4_sdof_stick_slip_general_path_integration.toml"
  for key in tau initial_displacement; do  # the others (start_time, initial_rate, ..) take the same path
    refused "$config" "$key" --case pi_deterministic_mu1 --set "solver.$key=1.0"
  done
  refused "$config" "output_times" --case pi_deterministic_mu1 --set 'solver.output_times=[0.1]'
  refused "$config" "marked_substeps" --case pi_deterministic_mu1 --set solver.initial_state=given \
    --set solver.marked_substeps=2 --set solver.tau=0.1 --set 'solver.output_times=[0.1]'
  refused "$config" "tau" --case pi_deterministic_mu1 --set solver.initial_state=given --set 'solver.output_times=[0.1]'
  # a model the search cannot serve: the first-order rigid_rotor (no weight on bit, no bit-rock law)
  sed -E '/^(tau|output_times|initial_rate|initial_rate_sd) = /d; s/^plugin = "model_path_integration"$/&\ninitial_state = "leave_stick"/' \
    "$source/configs/benchmarks/rigid_rotor_transient_path_integration.toml" >rotor.toml
  grep -q '^initial_state = "leave_stick"$' rotor.toml || fail "rotor.toml: initial_state was not set"
  refused rotor.toml "initial_state"
  ;;
*) fail "unknown part $part" ;;
esac
echo "ok: $part"
