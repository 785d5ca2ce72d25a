#!/usr/bin/env bash
# The shipped exponential-law config's PI case (substeps = 2, 240 x' cells: docs/path-integration.md 6.5) puts the
# t13 stick mass within k = 3 standard errors of the independent fine reference of tests/pi/fine_reference.csv
# (exponential,13,stick_mass_mc19: 0.54536 +- 0.00111, exact transitions at interval / 1024, 200,000 paths). The
# x grid is narrowed to [1.7, 3.0] at the shipped node gap (the stick mass moves by 1e-6 with it: 6.5), which cuts
# the run time a little (15.4 -> 13 s of CPU). Without the fix the PI is off by -5.05 se (substeps 1, 120 x' cells)
# and -4.35 (substeps 1), both measured on this grid, and -3.06 (120 x' cells, the shipped grid); with it -2.26.
# Usage: test_pi_shipped_exponential_stick_mass.sh DRILLSIM SOURCE_DIR [extra --set arguments]
set -u
drillsim=$1 source=$2
shift 2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-exponential-stick-XXXXXX")
trap 'rm -rf "$work"' EXIT
"$drillsim" run "$source/configs/ch4_sdof_stick_slip_exponential.toml" --case pi_deterministic_mu1 --out "$work/run" \
  --quiet --threads 1 --set solver.x_min=1.7 --set solver.x_max=3.0 --set solver.x_cells=220 \
  --set 'output.writers=["csv"]' "$@" >"$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
awk -F, -v k=3 '
  FNR == NR { if ($0 !~ /^#/ && $1 == "exponential" && $2 == "13" && $3 == "stick_mass_mc19") { ref = $4; se = $5 }; next }
  FNR == 1 { for (i = 1; i <= NF; ++i) { name = $i; sub(/ \[.*/, "", name); col[name] = i }; next }
  $1 == "13" {
    if (se == "" || !("stick_mass" in col)) { print "FAIL: no reference or no stick_mass column"; exit 1 }
    z = ($(col["stick_mass"]) - ref) / se
    seen = 1
    status = (z <= k && z >= -k) ? "ok" : "FAIL"
    printf "%s: exponential t13 stick mass = %.6f, reference %.5f (se %.5f): z = %+.2f (bound %d)\n", status, $(col["stick_mass"]), ref, se, z, k
    bad = status == "FAIL"
  }
  END { if (!seen) { print "FAIL: t13 row missing"; exit 1 }; exit bad }
' "$source/tests/pi/fine_reference.csv" "$work/run/pi_deterministic_mu1/pi/marked_points.csv"
