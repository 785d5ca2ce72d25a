#!/usr/bin/env bash
# Every sweep config of configs/ (a [sweep] table; found when the test runs, so a sweep added later is covered),
# run with its reduced settings of tests/configs/reduced_settings.txt (issue 17, items 4 and 6):
#   units: csv only; every column of every sweep.csv names its unit (no `name []` header cell).
#   plots: csv and gnuplot; no gnuplot warning reaches stderr or run.json, and every sweep plot has both axis
#          labels with a unit in parentheses. One sweep config per family (the name's first word: ch3, ch4, ch5,
#          ch6, control): a family's sweeps share their solver and summary keys, so their plots are drawn by the
#          same code from the same units, and the units mode checks every config's columns (the swept
#          parameter's among them). The seven ch4 sweeps drew about 200 plots each, ~1,200 gnuplot runs that
#          repeated the first sweep's checks.
# Usage: sweep_outputs.sh units|plots DRILLSIM SOURCE_DIR
set -u
mode=$1 drillsim=$2 source=$3
table="$source/tests/configs/reduced_settings.txt"
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-sweeps-XXXXXX")
trap 'rm -rf "$work"' EXIT
case $mode in
  units) writers='["csv"]' ;;
  plots)
    command -v gnuplot >/dev/null || { echo "SKIP: gnuplot is not installed"; exit 77; }
    writers='["csv","gnuplot"]'
    ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac

failures=0
fail() { echo "FAIL [$1]: $2" >&2; failures=$((failures + 1)); }

configs=$(cd "$source" && grep -l '^\[sweep\]' configs/*.toml | sort)
[ -n "$configs" ] || { echo "FAIL: no sweep config found under $source/configs" >&2; exit 1; }
index=0
families=" "
for config in $configs; do
  if [ "$mode" = plots ]; then
    family=$(basename "$config" | cut -d_ -f1)
    case $families in *" $family "*) echo "$config: plots checked with the $family family's first sweep"; continue ;; esac
    families="$families$family "
  fi
  lines=$(awk -F'|' -v c="$config" '!/^[[:space:]]*#/ && NF >= 2 { n = $1; gsub(/^[[:space:]]+|[[:space:]]+$/, "", n); if (n == c) print $2 }' "$table")
  [ -n "$lines" ] || { fail "$config" "no line in tests/configs/reduced_settings.txt"; continue; }
  while IFS= read -r arguments; do
    index=$((index + 1))
    out="$work/run_$index"
    # The table's runs write csv only; here the writers of this mode.
    arguments=$(printf '%s' "$arguments" | sed "s/--set 'output.writers=\[[^]]*\]'//")
    # shellcheck disable=SC2086  # the table's arguments are words
    if ! eval "\"$drillsim\" run \"$source/$config\" --out \"$out\" --quiet --threads 2 $arguments --set 'output.writers=$writers'" \
        >"$work/out" 2>"$work/err"; then
      cat "$work/out" "$work/err" >&2
      fail "$config" "the run failed ($arguments)"
      continue
    fi
    sweeps=$(find "$out" -name sweep.csv | sort)
    [ -n "$sweeps" ] || fail "$config" "no sweep.csv written"
    for csv in $sweeps; do
      columns=$(head -1 "$csv" | tr ',' '\n' | wc -l)
      empty=$(head -1 "$csv" | tr ',' '\n' | grep -c '\[\]$')
      without=$(head -1 "$csv" | tr ',' '\n' | grep -vc '\[[^]]*\]$')
      echo "$config: ${csv#"$out"/}: $columns columns, $empty without a unit"
      [ "$empty" -eq 0 ] && [ "$without" -eq 0 ] ||
        fail "$config" "${csv#"$out"/}: columns without a unit: $(head -1 "$csv" | tr ',' '\n' | grep -v '\[[^]][^]]*\]$' | head -5 | tr '\n' ' ')"
    done
    if [ "$mode" = plots ]; then
      # The writer reports gnuplot's complaints as warnings "gnuplot: ..." (stderr and run.json's warnings).
      jq -r '.warnings[]?' "$out/run.json" >"$work/warnings" || fail "$config" "run.json is not valid JSON"
      if grep -qi 'gnuplot' "$work/err" "$work/warnings"; then
        grep -hi 'gnuplot' "$work/err" "$work/warnings" | head -5 >&2
        fail "$config" "gnuplot warned"
      fi
      plots=$(find "$out/plots" -name 'sweep_*.svg' 2>/dev/null | wc -l)
      echo "$config: $plots sweep plots"
      [ "$plots" -gt 0 ] || [ "$config" = configs/ch3_sweep_gamma.toml ] || fail "$config" "no sweep plot drawn"
      # gnuplot writes each axis label as one <text> element: x and y labels both end in "(<unit>)".
      for svg in $(find "$out/plots" -name 'sweep_*.svg' -not -name 'sweep_map_*' 2>/dev/null); do
        labelled=$(grep -o '<text>[^<]*([^)<]*)</text>' "$svg" | wc -l)
        [ "$labelled" -ge 2 ] || fail "$config" "${svg#"$out"/}: fewer than two axis labels with a unit"
      done
    fi
  done <<<"$lines"
done
[ "$failures" -eq 0 ] || { echo "$failures failure(s)" >&2; exit 1; }
echo "PASS: every sweep config ($mode)"
