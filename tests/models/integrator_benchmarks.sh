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
if [ "${1:-}" = "--against" ]; then
  other=$2
  shift 2
  run "$work/a" 2
  run "$work/b" 2 "$other"
  failures=0
  for check in "$@"; do
    key=${check%%=*} k=${check#*=}
    a=$(get "$work/a/summary.json" "$key") sa=$(get "$work/a/summary.json" "${key}_stderr")
    b=$(get "$work/b/summary.json" "$key") sb=$(get "$work/b/summary.json" "${key}_stderr")
    if awk -v a="$a" -v b="$b" -v sa="$sa" -v sb="$sb" -v k="$k" \
        'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < k * sqrt(sa * sa + sb * sb)) }'; then
      echo "ok: $config: $key = $a +- $sa ($arguments) and $b +- $sb ($other) within $k combined SE"
    else
      echo "FAIL: $config: $key = $a +- $sa ($arguments) and $b +- $sb ($other): beyond $k combined SE" >&2
      failures=$((failures + 1))
    fi
  done
  [ "$failures" -eq 0 ]
  exit
fi
run "$work/run" 2
summary="$work/run/summary.json"
failures=0
for check in "$@"; do
  spec=${check%%=*} k=${check#*=}
  key=${spec%%~*} rest=${spec#*~}
  exact=${rest%%~*} bias=${rest#*~}
  value=$(jq -r --arg k "$key" '(.base // .) | getpath($k | split("."))' "$summary")
  stderr=$(jq -r --arg k "${key}_stderr" '(.base // .) | getpath($k | split("."))' "$summary")
  if [ "$value" = "null" ] || [ "$stderr" = "null" ]; then
    echo "FAIL: $config: summary.json has no $key or ${key}_stderr" >&2
    failures=$((failures + 1))
    continue
  fi
  if awk -v v="$value" -v e="$exact" -v s="$stderr" -v b="$bias" -v k="$k" \
      'BEGIN { d = v - e; if (d < 0) d = -d; a = e < 0 ? -e : e; exit !(d < k * s + b * a) }'; then
    echo "ok: $config ($arguments): $key = $value, exact $exact, stderr $stderr (bound $k SE + $bias relative)"
  else
    echo "FAIL: $config ($arguments): $key = $value, exact $exact, stderr $stderr: outside $k SE + $bias relative" >&2
    failures=$((failures + 1))
  fi
done
[ "$failures" -eq 0 ]
