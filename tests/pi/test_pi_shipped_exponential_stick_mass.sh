#!/usr/bin/env bash
# The shipped exponential-law config's PI case (substeps = 2, 240 x' cells: docs/path-integration.md 6.5) puts the
# t13 stick mass within k = 2 uncertainties of the converged fine reference of tests/pi/fine_reference.csv
# (exponential,13,stick_mass_converged: 0.54446 +- 0.00123, stick_mass_reference.py extrapolated in its step,
# docs/path-integration.md 6.1). The unit is the reference's own uncertainty, not a 40,000-sample se (0.00249): the PI
# is deterministic, so the reference's uncertainty is all the noise there is, and the 40,000-sample se is too wide to
# catch the missing fix (one sub-step is -1.83 of it). The x grid is narrowed to [1.7, 3.0] at the shipped node gap
# (the stick mass moves by 1e-5 with it: 0.542856 here, 0.542843 on the shipped grid), which cuts the run time a
# little (15.4 -> 13 s of CPU). Measured (session 15, after the release window's margins became shares of the grid's
# extent, docs/path-integration.md 6.1): z = -1.30 (before that fix -1.83); it fails with one sub-step or no crossings:
# substeps 1 -3.71, stick_line_crossings off -3.55 (measured before the margin fix).
# Usage: test_pi_shipped_exponential_stick_mass.sh DRILLSIM SOURCE_DIR [extra --set arguments]
set -u
drillsim=$1 source=$2
shift 2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-exponential-stick-XXXXXX")
trap 'rm -rf "$work"' EXIT
"$drillsim" run "$source/configs/ch4_sdof_stick_slip_exponential.toml" --case pi_deterministic_mu1 --out "$work/run" \
  --quiet --threads 1 --set solver.x_min=1.7 --set solver.x_max=3.0 --set solver.x_cells=220 \
  --set 'output.writers=["csv"]' "$@" >"$work/log" 2>&1 || { cat "$work/log" >&2; exit 1; }
awk -F, -v k=2 '
  FNR == NR { if ($0 !~ /^#/ && $1 == "exponential" && $2 == "13" && $3 == "stick_mass_converged") { ref = $4; se = $5 }; next }
  FNR == 1 { for (i = 1; i <= NF; ++i) { name = $i; sub(/ \[.*/, "", name); col[name] = i }; next }
  $1 == "13" {
    if (se == "" || !("stick_mass" in col)) { print "FAIL: no reference or no stick_mass column"; exit 1 }
    z = ($(col["stick_mass"]) - ref) / se
    seen = 1
    status = (z <= k && z >= -k) ? "ok" : "FAIL"
    printf "%s: exponential t13 stick mass = %.6f, reference %.5f (uncertainty %.5f): z = %+.2f (bound %d)\n", status, $(col["stick_mass"]), ref, se, z, k
    bad = status == "FAIL"
  }
  END { if (!seen) { print "FAIL: t13 row missing"; exit 1 }; exit bad }
' "$source/tests/pi/fine_reference.csv" "$work/run/pi_deterministic_mu1/pi/marked_points.csv"
