#!/usr/bin/env bash
# The shipped chapter-4 configs' PI case (deterministic mu1), run as shipped except for a coarse main grid (the t2
# state comes from the release window, docs/path-integration.md 6.5): its t2 moments must lie within 2 standard
# errors (40,000 samples) of tests/pi/fine_reference.csv. Without release_substeps in the config the one-step t2
# mean x is +8.3 se off (Coulomb) and +48 se (exponential), so the test fails if the shipped sub-steps are removed.
# Usage: test_pi_shipped_release.sh DRILLSIM SOURCE_DIR CONFIG LAW [extra --set arguments]
set -u
drillsim=$1 source=$2 config=$3 law=$4
shift 4
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-shipped-release-XXXXXX")
trap 'rm -rf "$work"' EXIT
"$drillsim" run "$source/$config" --case pi_deterministic_mu1 --out "$work/run" --quiet --threads 1 \
  --set solver.x_cells=150 --set solver.v_cells=30 --set 'output.writers=["csv"]' "$@" >"$work/log" 2>&1 ||
  { cat "$work/log" >&2; exit 1; }
# Row of marked point 2 (t2) against the reference's rows law,2,{mean_x,std_x,mean_v,std_v}; k = 2.
awk -F, -v law="$law" -v k=2 '
  FNR == NR { if ($0 !~ /^#/ && $1 == law && $2 == "2") { ref[$3] = $4; se[$3] = $5 }; next }
  FNR == 1 { for (i = 1; i <= NF; ++i) { name = $i; sub(/ \[.*/, "", name); col[name] = i }; next }
  $1 == "2" {
    split("mean_x std_x mean_v std_v", qs, " ")
    for (j = 1; j <= 4; ++j) {
      q = qs[j]; if (!(q in ref) || !(q in col)) { print "FAIL: no " q " for " law; bad = 1; continue }
      z = ($(col[q]) - ref[q]) / se[q]
      status = (z <= k && z >= -k) ? "ok" : "FAIL"
      if (status == "FAIL") bad = 1
      printf "%s: %s t2 %s = %.6f, reference %.6f (se %.1e): z = %+.2f (bound %d)\n", status, law, q, $(col[q]), ref[q], se[q], z, k
      seen++
    }
  }
  END { if (seen != 4) { print "FAIL: t2 row missing"; exit 1 }; exit bad }
' "$source/tests/pi/fine_reference.csv" "$work/run/pi_deterministic_mu1/pi/marked_points.csv"
