#!/usr/bin/env bash
# `drillsim check` and the step's kernel resolution (docs/path-integration.md 8.1): the two configurations that gave
# silent wrong answers are refused (exit 2, at the tau key), one between the bounds is warned, the shipped configs
# pass without the warning.
# Usage: kernel_resolution.sh DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
bench=$source/configs/benchmarks
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-kernel-XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
# shellcheck source=tests/pi/check_expect.sh
source "$source/tests/pi/check_expect.sh"
# The Duffing benchmark at tau = 0.1 s on 40 cells: +6.4 % when it ran.
expect "duffing tau 0.1 refused" 2 "\[solver\] tau: one step's transition kernel" "$bench/duffing_path_integration.toml" \
  --set solver.tau=0.1 --set solver.duration=20.0
# The cable mass's step and grid (S0 = 0.05 N^2 s, tau = 0.2 s, x in [-6, 6] m in 0.25 m cells: +6.9 % when it
# ran), on the Duffing model (the rule reads the linear part: k = 1 N/m, c = 0.5 N s/m, the cable's at small x).
expect "cable-mass grid refused" 2 "x_cells of at least" "$bench/duffing_path_integration.toml" \
  --set excitation.S0=0.05 --set solver.x_min=-6.0 --set solver.x_max=6.0 --set solver.x_cells=48
# r = 0.50 on 24 cells: a warning, not an error.
expect "duffing 24 cells warned" 0 "warning: .*\[solver\] tau" "$bench/duffing_path_integration.toml" \
  --set solver.x_cells=24
for config in duffing_path_integration friction_equation_path_integration; do
  "$drillsim" check "$bench/$config.toml" >"$work/out" 2>"$work/err" || { cat "$work/err" >&2; failures=$((failures + 1)); }
  if grep -q "transition kernel is narrower" "$work/out" "$work/err"; then
    echo "FAIL: $config warned" >&2
    failures=$((failures + 1))
  else
    echo "ok: $config passes"
  fi
done
"$drillsim" check "$source/configs/ch4_sdof_stick_slip.toml" >"$work/out" 2>"$work/err" || failures=$((failures + 1))
if grep -q "transition kernel is narrower" "$work/out" "$work/err"; then
  echo "FAIL: ch4_sdof_stick_slip warned" >&2
  failures=$((failures + 1))
else
  echo "ok: ch4_sdof_stick_slip passes"
fi
[ "$failures" -eq 0 ]
