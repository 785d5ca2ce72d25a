#!/usr/bin/env bash
# Every study config of the repository (configs/*.toml, configs/benchmarks/*.toml and examples/**/*.toml, found
# when the test runs, so a config added later is covered without editing CMake): `drillsim check`, and a smoke
# run with the reduced settings of tests/configs/reduced_settings.txt whose summary.json must hold only finite
# numbers and the keys that table names. A config without a line in the table fails, so none slips through.
# Usage: check_configs.sh check|smoke DRILLSIM SOURCE_DIR [SHARD SHARDS]
set -u
mode=$1 drillsim=$2 source=$3 shard=${4:-0} shards=${5:-1}
table="$source/tests/configs/reduced_settings.txt"
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-configs-XXXXXX")
trap 'rm -rf "$work"' EXIT

failures=0
fail() { echo "FAIL [$1]: $2" >&2; failures=$((failures + 1)); }

configs=()
while IFS= read -r f; do configs+=("$f"); done < <(
  cd "$source" && { ls configs/*.toml configs/benchmarks/*.toml 2>/dev/null
    # An out-of-tree plugin example's config needs the plugin it builds: its own test (tests/host/cli_install.cmake)
    # builds it against an installed drillsim, then checks and runs the config.
    find examples -name '*.toml' -not -path 'examples/third_party_*' 2>/dev/null; } | sort)
[ ${#configs[@]} -gt 0 ] || { echo "FAIL: no configs found under $source/configs" >&2; exit 1; }

# Table lines: CONFIG | drillsim run arguments | summary keys that must exist (any depth, finite numbers).
# One config may have several lines (cases that need different overrides run separately with --case).
entries() {
  awk -F'|' -v c="$1" '!/^[[:space:]]*#/ && NF >= 2 { n = $1; gsub(/^[[:space:]]+|[[:space:]]+$/, "", n); if (n == c) print }' "$table"
}

index=0
for config in "${configs[@]}"; do
  index=$((index + 1))
  [ $(((index - 1) % shards)) -eq "$shard" ] || continue
  case $mode in
    check)
      if ! "$drillsim" check "$source/$config" >"$work/out" 2>"$work/err"; then
        cat "$work/out" "$work/err" >&2
        fail "$config" "drillsim check refused it"
      fi
      ;;
    smoke)
      lines=$(entries "$config")
      if [ -z "$lines" ]; then
        fail "$config" "no line in tests/configs/reduced_settings.txt: add one with reduced samples and duration \
(a few seconds in Release) and the summary keys it must write"
        continue
      fi
      run=0
      while IFS='|' read -r _ arguments keys; do
        run=$((run + 1))
        out="$work/run_${index}_$run"
        start=$(date +%s.%N)
        # shellcheck disable=SC2086  # the table's arguments are words
        if ! eval "\"$drillsim\" run \"$source/$config\" --out \"$out\" --quiet --threads 1 $arguments" \
            >"$work/out" 2>"$work/err"; then
          cat "$work/out" "$work/err" >&2
          fail "$config" "run $run ($arguments) failed"
          continue
        fi
        seconds=$(awk -v s="$start" -v e="$(date +%s.%N)" 'BEGIN { printf "%.1f", e - s }')
        echo "$config run $run: ${seconds} s"
        summary="$out/summary.json"
        # jq refuses NaN/Infinity literals; null, the writer's spelling of a non-finite value, is refused here.
        if ! jq -e '[.. | select(. == null)] | length == 0' "$summary" >/dev/null 2>"$work/err"; then
          cat "$work/err" >&2
          fail "$config" "run $run: summary.json is not valid JSON or holds a null (non-finite) value"
          continue
        fi
        jq -e '[.. | numbers] | length > 0' "$summary" >/dev/null || fail "$config" "run $run: summary.json has no numbers"
        for key in $keys; do
          if ! jq -e --arg k "$key" '($k | split(".")) as $p | [.. | objects | getpath($p)? | select(. != null)] as $v
                                     | ($v | length > 0) and ($v | all(type == "number"))' "$summary" >/dev/null; then
            fail "$config" "run $run: summary.json lacks '$key' (or it is not a finite number)"
          fi
        done
      done <<<"$lines"
      ;;
    *) echo "unknown mode $mode" >&2; exit 2 ;;
  esac
done
# Lines for configs that no longer exist would silently test nothing.
if [ "$mode" = smoke ] && [ "$shard" -eq 0 ]; then
  while IFS='|' read -r name _; do
    name=$(echo "$name" | xargs)
    [ -z "$name" ] || [ -f "$source/$name" ] || fail "$name" "listed in reduced_settings.txt but not found"
  done < <(grep -v '^[[:space:]]*#' "$table" | grep -F '|')
fi
[ "$failures" -eq 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
echo "PASS [$mode shard $shard/$shards]"
