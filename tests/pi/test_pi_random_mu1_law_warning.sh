#!/usr/bin/env bash
# `drillsim check` warns where the PI cannot carry a random mu1 (docs/path-integration.md 6.5): the exponential law's
# kinetic coefficient depends on mu1 (eq 3.8), the Coulomb law's does not (the shipped random-mu1 case stays quiet).
# Usage: test_pi_random_mu1_law_warning.sh DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-mu1-warning-XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
# shellcheck source=tests/pi/check_expect.sh
source "$source/tests/pi/check_expect.sh"
pattern="warning: .*\[random.static_friction\] plugin: .*kinetic coefficient depends on mu1"
expect "exponential law with a random mu1 warned" 0 "$pattern" \
  "$source/configs/ch4_sdof_stick_slip_exponential.toml" --set random.static_friction.plugin=gaussian \
  --set random.static_friction.mean=0.3 --set random.static_friction.std=0.01
"$drillsim" check "$source/configs/ch4_sdof_stick_slip.toml" >"$work/out" 2>"$work/err" ||
  { cat "$work/err" >&2; failures=$((failures + 1)); }
if grep -q "kinetic coefficient depends on mu1" "$work/out" "$work/err"; then
  echo "FAIL: the Coulomb law's random mu1 warned" >&2
  failures=$((failures + 1))
else
  echo "ok: the Coulomb law's random mu1 passes"
fi
exit $((failures > 0))
