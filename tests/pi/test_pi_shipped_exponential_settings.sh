#!/usr/bin/env bash
# Short twin of long:pi.shipped_exponential_stick_mass: the shipped exponential-law config keeps the settings that put
# its PI t13 stick mass on the fine reference (docs/path-integration.md 6.5): substeps = 2 on x' cells >= 240, and
# `check` accepts the substeps-2 kernel on its x grid without a warning (section 8.1). A guard of the config, not a
# physics check: the stick mass itself is the long test's.
# Usage: test_pi_shipped_exponential_settings.sh DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
config="$source/configs/ch4_sdof_stick_slip_exponential.toml"
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-exponential-settings-XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
"$drillsim" check "$config" >"$work/out" 2>"$work/err" || { cat "$work/out" "$work/err" >&2; failures=$((failures + 1)); }
if grep -qi "warning" "$work/out" "$work/err"; then
  echo "FAIL: check of the shipped exponential config warns:" >&2
  cat "$work/out" "$work/err" >&2
  failures=$((failures + 1))
fi
# The PI case's [solver] table (the case starts a fresh one): its substeps and v_cells.
awk '
  /^\[/ { in_pi = ($0 == "[cases.pi_deterministic_mu1.solver]"); next }
  in_pi && $1 == "substeps" { substeps = $3 }
  in_pi && $1 == "v_cells" { v_cells = $3 }
  END {
    bad = 0
    if (substeps != 2) { print "FAIL: PI substeps = " substeps ", expected 2"; bad = 1 } else print "ok: PI substeps = 2"
    if (v_cells < 240) { print "FAIL: PI v_cells = " v_cells ", expected >= 240"; bad = 1 } else print "ok: PI v_cells = " v_cells
    exit bad
  }' "$config" || failures=$((failures + 1))
exit $((failures > 0))
