#!/usr/bin/env bash
# `drillsim check` and the kernel-resolution rule (docs/path-integration.md 8.1) where full steps are not the whole
# story: (1) chapter 4's path integration reaches an output_times instant between two step instants by a partial
# step, whose x-kernel is narrower (~ tau_p^1.5); (2) the 1-D first-order path integration (rigid_rotor's friction
# equation), whose kernel sd is sqrt(G (1 - e^{-2 a tau}) / (2 a)). Each just below refuse_ratio is refused (exit 2,
# file:line, key), just above it warned, just below warn_ratio warned, just above it clean.
# Usage: kernel_resolution_partial.sh DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-kernel-partial-XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
fail() {
  echo "FAIL: $*" >&2
  cat "$work/out" "$work/err" >&2
  failures=$((failures + 1))
}
# expect NAME CONFIG EXIT PATTERN [ABSENT]: check CONFIG, want EXIT, PATTERN in the output and ABSENT not.
expect() {
  local name=$1 config=$2 code=$3 pattern=$4 absent=${5:-}
  "$drillsim" check "$config" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$code" ] || ! grep -q -- "$pattern" "$work/out" "$work/err"; then
    fail "$name: exit $got (expected $code, pattern '$pattern')"
  elif [ -n "$absent" ] && grep -q -- "$absent" "$work/out" "$work/err"; then
    fail "$name: '$absent' reported"
  else
    echo "ok: $name"
  fi
}

# (1) chapter 4: the path-integration case of the shipped config with one output time inserted in its [solver].
ch4=$work/ch4.toml
with_output() {  # with_output SECONDS: the config with output_times = [SECONDS] in the pi_deterministic_mu1 case
  # (without the shipped release sub-steps, which refuse an output inside the first marked interval)
  sed -e "/^\[cases.pi_deterministic_mu1.solver\]/a output_times = [$1]" -e '/^release_substeps/d' \
    "$source/configs/ch4_sdof_stick_slip.toml" >"$ch4"
}
line=$(($(grep -n '^\[cases.pi_deterministic_mu1.solver\]' "$source/configs/ch4_sdof_stick_slip.toml" | cut -d: -f1) + 1))
# 1 us after the leave t1 (a step instant): refused, at the inserted line, with the partial step that would do.
with_output 0.000001
expect "ch4: output 1 us after a step instant refused" "$ch4" 2 "ch4.toml:$line:.*\[solver\] output_times: output_times\[0\]"
needed=$(sed -n 's/.*partial step (s after the step instant before it) of at least \([0-9.e+-]*\) .*/\1/p' "$work/out" "$work/err" | head -1)
if [ -z "$needed" ]; then
  fail "ch4: the refusal names no partial step that would satisfy the rule"
else
  # The leading order sigma_x ~ tau_p^1.5: the refusal threshold is (0.45 / 0.6)^(2/3) of the warning one; 5 % either
  # side covers the drift's correction (c tau_p ~ 1e-2) and the message's 3 digits.
  read -r refuse_low refuse_high warn_low warn_high < <(awk -v t="$needed" \
    'BEGIN { r = t * (0.45 / 0.6) ^ (2.0 / 3.0); printf "%.6g %.6g %.6g %.6g\n", 0.95 * r, 1.05 * r, 0.95 * t, 1.05 * t }')
  with_output "$refuse_low"
  expect "ch4: partial step just below refuse_ratio refused" "$ch4" 2 "ch4.toml:$line:.*output_times"
  with_output "$refuse_high"
  expect "ch4: partial step just above refuse_ratio warned" "$ch4" 0 "warning: .*output_times"
  with_output "$warn_low"
  expect "ch4: partial step just below warn_ratio warned" "$ch4" 0 "warning: .*output_times"
  with_output "$warn_high"
  expect "ch4: partial step just above warn_ratio clean" "$ch4" 0 "OK" "transition kernel is narrower"
fi

# (2) the first-order friction equation (1600 cells on [-1.6, 2.4]: widest node gap h = 8.4995e-4 rad/s,
# G = 2 pi S0 / J^2 = 0.0628, a = c / J = 0.5): ratio 0.45 at tau = 2.3283e-6 s, 0.6 at 4.1392e-6 s.
fe=$work/friction.toml
with_tau() { sed "s/^tau = 0.001 /tau = $1 /" "$source/configs/benchmarks/friction_equation_path_integration.toml" >"$fe"; }
line=$(grep -n '^tau = 0.001 ' "$source/configs/benchmarks/friction_equation_path_integration.toml" | cut -d: -f1)
with_tau 2.25e-6
expect "friction equation: tau at ratio 0.442 refused" "$fe" 2 "friction.toml:$line:.*\[solver\] tau: .*narrower in rate"
with_tau 2.4e-6
expect "friction equation: tau at ratio 0.457 warned" "$fe" 0 "warning: .*\[solver\] tau"
with_tau 4.05e-6
expect "friction equation: tau at ratio 0.594 warned" "$fe" 0 "warning: .*\[solver\] tau"
with_tau 4.25e-6
expect "friction equation: tau at ratio 0.608 clean" "$fe" 0 "OK" "transition kernel is narrower"
[ "$failures" -eq 0 ]
