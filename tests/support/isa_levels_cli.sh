#!/usr/bin/env bash
# One config run under each DRILLSIM_ISA level this CPU has: summary.json and every CSV must be the same bytes as
# at the baseline level. A level the CPU lacks is refused (exit 2, "lacks") and reported as not compared; fewer
# than two levels compared is a skip (77), never a pass.
#   isa_levels_cli.sh DRILLSIM_EXECUTABLE CONFIG [drillsim run options...]
set -u
drillsim="$1"
config="$2"
shift 2
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
compared=()
for level in baseline avx2 avx512; do
  DRILLSIM_ISA="$level" "$drillsim" run "$config" "$@" --quiet --force --out "$work/$level" >"$work/$level.log" 2>&1
  status=$?
  if [ "$status" -eq 2 ] && grep -q "lacks" "$work/$level.log"; then
    echo "NOT COMPARED: this CPU lacks $level"
    continue
  fi
  if [ "$status" -ne 0 ]; then
    echo "FAIL: DRILLSIM_ISA=$level: exit $status: $(tail -n 3 "$work/$level.log")"
    failures=$((failures + 1))
    continue
  fi
  compared+=("$level")
done
[ "$failures" -eq 0 ] || exit 1
if [ "${#compared[@]}" -lt 2 ]; then
  echo "SKIPPED: fewer than two levels ran (${compared[*]:-none})"
  exit 77
fi
files=$(cd "$work/${compared[0]}" && find . \( -name summary.json -o -name '*.csv' \) | sort)
[ -n "$files" ] || { echo "FAIL: no summary.json or CSV in the results"; exit 1; }
count=0
for level in "${compared[@]:1}"; do
  for f in $files; do
    count=$((count + 1))
    if ! cmp -s "$work/${compared[0]}/$f" "$work/$level/$f"; then
      echo "FAIL: $f differs between ${compared[0]} and $level"
      failures=$((failures + 1))
    fi
  done
done
[ "$failures" -eq 0 ] || exit 1
echo "ok: ${compared[*]} give the same bits in $count file comparisons"
