#!/usr/bin/env bash
# Runs one exact benchmark of configs/benchmarks/ as shipped and checks its summary.json: every listed key
# within its bound (a z-score: |z| below the bound; a relative error: |error| below it). Bounds and the time-step
# biases they absorb: docs/benchmarks.md.
# Usage: benchmarks.sh DRILLSIM SOURCE_DIR CONFIG KEY=BOUND...
set -u
drillsim=$1 source=$2 config=$3
shift 3
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-benchmark-XXXXXX")
trap 'rm -rf "$work"' EXIT
if ! "$drillsim" run "$source/configs/benchmarks/$config.toml" --out "$work/run" --quiet \
    --set 'output.writers=["csv"]' >"$work/out" 2>"$work/err"; then
  cat "$work/out" "$work/err" >&2
  echo "FAIL: $config did not run" >&2
  exit 1
fi
summary="$work/run/summary.json"
failures=0
for check in "$@"; do
  key=${check%%=*} bound=${check#*=}
  value=$(jq -r --arg k "$key" '(.base // .) | getpath($k | split("."))' "$summary")
  if [ "$value" = "null" ] || [ -z "$value" ]; then
    echo "FAIL: $config: summary.json has no $key" >&2
    failures=$((failures + 1))
    continue
  fi
  if awk -v v="$value" -v b="$bound" 'BEGIN { exit !((v < 0 ? -v : v) < b) }'; then
    echo "ok: $config: $key = $value (bound $bound)"
  else
    echo "FAIL: $config: $key = $value, outside +-$bound" >&2
    failures=$((failures + 1))
  fi
done
[ "$failures" -eq 0 ]
