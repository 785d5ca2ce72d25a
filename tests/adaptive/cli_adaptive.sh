#!/usr/bin/env bash
# Adaptive stopping from the command line on the quickstart: --set overrides turn it on (lists as TOML arrays),
# the summary reports the achieved error and sample count, threads and block size change nothing, adaptive
# off is the plain run bit for bit, and a misspelt quantity fails naming the key.
# Usage: cli_adaptive.sh DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-adaptive-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() { echo "FAIL [adaptive]: $*" >&2; exit 1; }
expect_exit() {  # expect_exit CODE command...
  local want=$1; shift
  "$@" >"$work/out" 2>"$work/err"; local got=$?
  [ "$got" -eq "$want" ] || { cat "$work/out" "$work/err" >&2; fail "'$*' exited $got, expected $want"; }
}
json_number() { grep -m1 "\"$1\":" "$2" | sed -E 's/.*: *([^,]*),?/\1/'; }

config=$source/configs/quickstart.toml
on=(--set 'solver.adaptive_quantities=["response_squared_final_m2"]' --set solver.target_relative_error=0.03
    --set solver.samples=1000 --set solver.batch_samples=250)

expect_exit 0 "$drillsim" run "$config" --out a1 --quiet --threads 1 "${on[@]}"
expect_exit 0 "$drillsim" run "$config" --out a2 --quiet --threads 2 --sample-block 7 "${on[@]}"
cmp a1/summary.json a2/summary.json || fail "adaptive run differs between 1 thread and 2 threads / block 7"
[ "$(json_number converged a1/summary.json)" = 1 ] || fail "adaptive.converged is not 1"
n=$(json_number samples a1/summary.json)
se=$(json_number standard_error a1/summary.json)
target=$(json_number target a1/summary.json)
awk -v n="$n" 'BEGIN { exit !(n > 1000 && (n - 1000) % 250 == 0) }' || fail "adaptive.samples = $n is not a batch boundary above 1000"
awk -v s="$se" -v t="$target" 'BEGIN { exit !(s > 0 && s <= t) }' || fail "standard error $se is not below the target $target"
[ "$(grep -c "\"samples\": $n," a1/summary.json)" -ge 2 ] || fail "the solver's samples differs from adaptive.samples"
grep -q "adaptive_quantities = \[ 'response_squared_final_m2' \]" a1/config.resolved.toml ||
  fail "config.resolved.toml lacks the adaptive override"
expect_exit 0 "$drillsim" run a1/config.resolved.toml --out a3 --quiet
cmp a1/summary.json a3/summary.json || fail "rerunning config.resolved.toml does not reproduce the adaptive run"

# max_samples reached: not an error, reported and warned.
expect_exit 0 "$drillsim" run "$config" --out m --quiet "${on[@]}" --set solver.target_relative_error=0.0001 \
  --set solver.max_samples=1500
[ "$(json_number converged m/summary.json)" = 0 ] || fail "adaptive.converged is not 0 at max_samples"
[ "$(json_number samples m/summary.json)" = 1500 ] || fail "the run did not stop at max_samples"
grep -q "max_samples = 1500 reached" "$work/err" || { cat "$work/err" >&2; fail "no warning at max_samples"; }

# Off (an empty list, the default): bit-identical to the plain run.
expect_exit 0 "$drillsim" run "$config" --out p --quiet --set solver.samples=1000
expect_exit 0 "$drillsim" run "$config" --out o --quiet --set solver.samples=1000 --set 'solver.adaptive_quantities=[]'
cmp p/summary.json o/summary.json || fail "adaptive off is not the plain run"
! grep -q '"adaptive"' p/summary.json || fail "a plain run reports adaptive keys"

# Refused before the run starts (the solver is built at check time), at the --set argument that gave it.
expect_exit 2 "$drillsim" run "$config" --out bad --quiet --set 'solver.adaptive_quantities=["response_sqared_final_m2"]' \
  --set solver.target_relative_error=0.03
grep -qF "[solver] adaptive_quantities: unknown quantity 'response_sqared_final_m2' (did you mean 'response_squared_final_m2'?)" \
  "$work/err" || { cat "$work/err" >&2; fail "a misspelt quantity is not named with the nearest one"; }
echo "PASS [adaptive]"
