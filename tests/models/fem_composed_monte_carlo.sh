#!/usr/bin/env bash
# Seed chapter 3's torsional FEM study composed in monte_carlo (configs/benchmarks/ch3_torsional_fem_composed.toml:
# torsional_bar with its bit-rock contact, central difference, stick_cutting_torque = "harmonic", initial_state =
# "string_at_rest") against the chapter solver torsional_monte_carlo on the same case (lumped mass, dt = 2e-4 s).
# Usage: fem_composed_monte_carlo.sh DRILLSIM SOURCE_DIR PART, PART one of
#   deterministic  S0 = 0, 20 s, window [10, 20] s: the stick fraction and the stick ratio R against the chapter's
#                  deterministic case to 1e-5 (measured: 4.4e-7 and 5.0e-7; a start not stuck, or the law's a alone
#                  in stick, moves them by 0.04 and more, a consistent-mass hold by 0.044);
#   random         S0 = 15 (N m)^2 s, 20 samples, window [20, 40] s: the stick fraction and the severity index
#                  within 3 combined standard errors of the chapter's (random_short: its twin, 4 samples, [7, 14] s);
#   refusals       check refuses the consistent mass (a mass-coupled contact DOF), stick_cutting_torque without
#                  stick-slip and the real frame (its prescribed top is no drive of the contract), exit 2, naming
#                  what serves.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
part=$3
composed="$source/configs/benchmarks/ch3_torsional_fem_composed.toml"
chapter="$source/configs/ch3_torsional_fem.toml"
csv='output.writers=["csv"]'
chapter_window() {  # chapter_window DURATION START: the chapter's windows inside a short run
  echo --set "solver.duration=$1" --set "solver.analysis_start=$2" --set "solver.leave_reference_time=$2" \
    --set "solver.density_start=$2" --set "solver.density_end=$1" --set model.mass=lumped --set "$csv"
}

case "$part" in
deterministic)
  # shellcheck disable=SC2046
  run "$chapter" chapter --case w10_rad_s $(chapter_window 20 10)
  run "$composed" general --case w10_rad_s --set solver.duration=20 --set solver.statistics_start=10
  for pair in "stick_fraction stick_slip.stick_fraction" "stick_ratio stick_slip.stick_ratio"; do
    set -- $pair
    a=$(value chapter/summary.json "$1" w10_rad_s)
    b=$(value general/summary.json "$2" w10_rad_s)
    within "$a" "$b" 1e-5 || fail "$1: chapter $a, composed $b (tolerance 1e-5)"
    echo "ok: $1 chapter $a composed $b"
  done
  ;;
random | random_short)
  # The white-noise bit torque S0 = 15 (N m)^2 s (the chapter's random cases): the stick fraction and the severity
  # index within 3 combined standard errors of the chapter's, equal samples, seed and step (the noise streams differ:
  # the roles "random.bit_torque" and "excitation"). random: 20 samples, window [20, 40] s, measured z = -1.1 and -0.3;
  # the set-valued slip friction of before (its static branch holding a slipping bit against r + xi) gave z = -3.2
  # and +3.5, with a spread 17 times the chapter's. random_short (the sanitizers' twin): 4 samples, [7, 14] s.
  if [ "$part" = random ]; then samples=20 duration=40 start=20; else samples=4 duration=14 start=7; fi
  # shellcheck disable=SC2046
  run "$chapter" chapter --case w10_rad_s_random --set "solver.samples=$samples" $(chapter_window "$duration" "$start")
  run "$composed" general --case w10_rad_s --set "solver.samples=$samples" --set excitation.S0=15 \
    --set "solver.duration=$duration" --set "solver.statistics_start=$start"
  /usr/bin/python3 - chapter/summary.json general/summary.json <<'PY' || fail "the random case disagrees"
import json, math, sys
a = json.load(open(sys.argv[1]))["w10_rad_s_random"]
b = json.load(open(sys.argv[2]))["w10_rad_s"]["stick_slip"]
pairs = {"stick fraction": (a["stick_fraction"], a["stick_fraction_stderr"], b["stick_fraction"],
                            b["stick_fraction_stderr"]),
         "severity index": (a["stick_slip_severity_1"]["mean"], a["stick_slip_severity_1"]["mean_stderr"],
                            b["severity_index"], b["severity_index_stderr"])}
bad = 0
for name, (x, sx, y, sy) in pairs.items():
    z = (y - x) / math.hypot(sx, sy)
    print(f"{name}: chapter {x:.6f} +- {sx:.6f}, composed {y:.6f} +- {sy:.6f}, z = {z:+.2f} (|z| <= 3)")
    bad += not abs(z) <= 3.0
sys.exit(bad)
PY
  echo "ok: $part"
  ;;
refusals)
  refused "$composed" 'mass = "lumped"' --set model.mass=consistent
  refused "$composed" 'needs contact_model = \"stick_slip\"' --set solver.contact_model=slip_only \
    --set solver.initial_state=rest
  refused "$composed" 'declares no boundary drive' --set model.frame=real
  echo "ok: refusals"
  ;;
*) fail "unknown part $part" ;;
esac
