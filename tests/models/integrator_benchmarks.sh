#!/usr/bin/env bash
# monte_carlo through each time integrator of its [integrator] slot against an exact stationary moment written in
# the test (tests/models/cli_integrators.cmake), with a bound from the sample size and the scheme's step bias:
#   |estimate - exact| < K * standard_error + BIAS * |exact|
# Usage: integrator_benchmarks.sh DRILLSIM SOURCE_DIR CONFIG "RUN ARGS" KEY~EXACT~BIAS=K...
#        integrator_benchmarks.sh DRILLSIM SOURCE_DIR CONFIG "RUN ARGS" --threads   (summary.json bit-identical
#        for 1 and 2 threads)
#        integrator_benchmarks.sh DRILLSIM SOURCE_DIR CONFIG "RUN ARGS" --against "OTHER ARGS" KEY=K...
#        (two methods without an exact value: |a - b| < K sqrt(SE_a^2 + SE_b^2))
set -u
drillsim=$1 source=$2 config=$3 arguments=$4
shift 4
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-integrator-XXXXXX")
trap 'rm -rf "$work"' EXIT
run() {  # run OUT THREADS [ARGS]
  local words=${3:-$arguments}
  # shellcheck disable=SC2086  # the arguments are words
  if ! eval "\"$drillsim\" run \"$source/configs/benchmarks/$config.toml\" --out \"$1\" --quiet --threads $2 \
      --set 'output.writers=[\"csv\"]' $words" >"$work/out" 2>"$work/err"; then
    cat "$work/out" "$work/err" >&2
    echo "FAIL: $config ($arguments) did not run" >&2
    exit 1
  fi
}
if [ "${1:-}" = "--threads" ]; then
  run "$work/one" 1
  run "$work/two" 2
  # run.json holds timings; summary.json only results.
  if cmp -s "$work/one/summary.json" "$work/two/summary.json"; then
    echo "ok: $config ($arguments): summary.json identical for 1 and 2 threads"
    exit 0
  fi
  diff "$work/one/summary.json" "$work/two/summary.json" | head -20 >&2
  echo "FAIL: $config ($arguments): summary.json differs between 1 and 2 threads" >&2
  exit 1
fi
get() { jq -r --arg k "$2" '(.base // .) | getpath($k | split("."))' "$1"; }
failures=0
judge() {  # judge X Y BOUND MESSAGE: passes when |X - Y| < BOUND
  if [ "$1" != "null" ] && [ "$2" != "null" ] && [ "$3" != "nan" ] &&
      awk -v x="$1" -v y="$2" -v b="$3" 'BEGIN { d = x - y; if (d < 0) d = -d; exit !(d < b) }'; then
    echo "ok: $config: $4"
  else
    echo "FAIL: $config: $4" >&2
    failures=$((failures + 1))
  fi
}
bound() { awk "BEGIN { print $1 }" 2>/dev/null || echo nan; }
if [ "${1:-}" = "--against" ]; then
  other=$2
  shift 2
  run "$work/a" 2
  run "$work/b" 2 "$other"
  for check in "$@"; do
    key=${check%%=*} k=${check#*=}
    a=$(get "$work/a/summary.json" "$key") sa=$(get "$work/a/summary.json" "${key}_stderr")
    b=$(get "$work/b/summary.json" "$key") sb=$(get "$work/b/summary.json" "${key}_stderr")
    judge "$a" "$b" "$(bound "$k * sqrt($sa * $sa + $sb * $sb)")" \
      "$key = $a +- $sa ($arguments) and $b +- $sb ($other): bound $k combined SE"
  done
  [ "$failures" -eq 0 ]
  exit
fi
run "$work/run" 2
summary="$work/run/summary.json"
for check in "$@"; do
  spec=${check%%=*} k=${check#*=}
  key=${spec%%~*} rest=${spec#*~}
  exact=${rest%%~*} bias=${rest#*~}
  value=$(get "$summary" "$key") stderr=$(get "$summary" "${key}_stderr")
  judge "$value" "$exact" "$(bound "$k * $stderr + $bias * ($exact < 0 ? -$exact : $exact)")" \
    "$key = $value ($arguments), exact $exact, stderr $stderr: bound $k SE + $bias relative"
done
[ "$failures" -eq 0 ]
