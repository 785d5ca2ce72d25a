#!/usr/bin/env bash
# The quickstart study (configs/quickstart.toml) through the command line against the closed form written here
# from its parameters, not from the model's matrices: for m x'' + c x' + k x = w, w white of two-sided density
# S0, c = 2 zeta m omega, k = m omega^2,
#   var x = pi S0 / (c k) = pi S0 / (2 zeta omega^3 m^2),   var v = pi S0 / (c m) = pi S0 / (2 zeta omega m^2).
# 32000 samples: a Gaussian sample variance has SE sqrt(2 / (N - 1)) = 0.79 %, so the k = 4 bound is 3.2 % and
# a 5 % error in either variance (6.3 SE) fails. Run twice: the quickstart's own numbers (m = 1) and m = 2.5,
# S0 = 0.04, zeta = 0.08, where a lost or doubled mass factor shows. 12 s instead of the config's 20 s: the
# transient's share of var x is then exp(-2 zeta omega t) = 5.5e-4 (m = 1) or below, far under the 0.79 %
# standard error, and the run costs ~6 s. Usage: SCRIPT DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-quickstart-XXXXXX")
trap 'rm -rf "$work"' EXIT
samples=32000 k=4

check() {  # check NAME MASS OMEGA ZETA S0 [--set ...]
  local name=$1 m=$2 w=$3 z=$4 s0=$5; shift 5
  "$drillsim" run "$source/configs/quickstart.toml" --out "$work/$name" --quiet --set solver.samples=$samples \
    --set solver.duration=12 --set 'output.writers=["csv"]' "$@" \
    >"$work/out" 2>"$work/err" || { cat "$work/out" "$work/err" >&2; echo "FAIL [$name]: run failed" >&2; exit 1; }
  local summary="$work/$name/summary.json"
  local vx vv
  vx=$(jq -r '.base | to_entries[] | select(.key | startswith("response_variance_mc_") and (contains("stderr") | not)) | .value' "$summary")
  vv=$(jq -r '.base | to_entries[] | select(.key | startswith("velocity_variance_mc_") and (contains("stderr") | not)) | .value' "$summary")
  [ -n "$vx" ] && [ -n "$vv" ] || { echo "FAIL [$name]: summary.json lacks the MC variances" >&2; exit 1; }
  awk -v m="$m" -v w="$w" -v z="$z" -v s0="$s0" -v vx="$vx" -v vv="$vv" -v n="$samples" -v k="$k" -v name="$name" '
    BEGIN {
      pi = 3.14159265358979324
      ex = pi * s0 / (2 * z * w ^ 3 * m ^ 2); ev = pi * s0 / (2 * z * w * m ^ 2)
      se = sqrt(2 / (n - 1))
      zx = (vx / ex - 1) / se; zv = (vv / ev - 1) / se
      printf "%s: var x %.6g (exact %.6g, z = %.2f), var v %.6g (exact %.6g, z = %.2f); bound |z| < %d\n",
             name, vx, ex, zx, vv, ev, zv, k
      if (zx < -k || zx > k || zv < -k || zv > k) { print "FAIL [" name "]: outside " k " standard errors"; exit 1 }
    }' || exit 1
}

check quickstart 1.0 6.283185307179586 0.05 0.01
check heavier 2.5 6.283185307179586 0.08 0.04 --set model.mass=2.5 --set model.damping_ratio=0.08 \
  --set excitation.S0=0.04
echo "PASS [quickstart_closed_form]"
