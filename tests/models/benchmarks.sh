#!/usr/bin/env bash
# Runs one exact benchmark of configs/benchmarks/ as shipped and checks its summary.json: every listed key
# within its bound (a z-score: |z| below the bound; a relative error: |error| below it; KEY~TARGET=BOUND: the
# value within BOUND of TARGET, e.g. a closure's closed form). Bounds and the time-step biases they absorb:
# docs/benchmarks.md.
# Usage: benchmarks.sh DRILLSIM SOURCE_DIR CONFIG KEY[~TARGET]=BOUND...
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
  key=${check%%=*} bound=${check#*=} target=0
  case $key in *~*) target=${key#*~} key=${key%%~*} ;; esac
  value=$(jq -r --arg k "$key" '(.base // .) | getpath($k | split("."))' "$summary")
  if [ "$value" = "null" ] || [ -z "$value" ]; then
    echo "FAIL: $config: summary.json has no $key" >&2
    failures=$((failures + 1))
    continue
  fi
  if awk -v v="$value" -v t="$target" -v b="$bound" 'BEGIN { d = v - t; exit !((d < 0 ? -d : d) < b) }'; then
    echo "ok: $config: $key = $value (bound $target +- $bound)"
  else
    echo "FAIL: $config: $key = $value, outside $target +- $bound" >&2
    failures=$((failures + 1))
  fi
done
[ "$failures" -eq 0 ]
