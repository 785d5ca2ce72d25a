#!/usr/bin/env bash
# Runs isa_level_probe (argument 1) with DRILLSIM_ISA forced to each level: every level this CPU has must report
# itself and print the same hashes as the baseline; a level the CPU lacks must be refused (exit 2, "lacks") and
# is reported as not compared. Unknown values and the old variable DRILLSIM_SIMD must be refused with exit 2.
set -u
probe="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

compared=()
for level in baseline avx2 avx512; do
  DRILLSIM_ISA="$level" "$probe" >"$work/$level.out" 2>"$work/$level.err"
  status=$?
  if [ "$status" -eq 2 ] && grep -q "lacks" "$work/$level.err"; then
    echo "NOT COMPARED: this CPU lacks $level ($(cat "$work/$level.err"))"
    continue
  fi
  if [ "$status" -ne 0 ]; then
    fail "DRILLSIM_ISA=$level: exit $status: $(cat "$work/$level.err")"
    continue
  fi
  expected_name="$level"
  [ "$level" = baseline ] && expected_name=sse2
  if [ "$(head -n 1 "$work/$level.out")" != "level $expected_name" ]; then
    fail "DRILLSIM_ISA=$level ran at '$(head -n 1 "$work/$level.out")'"
    continue
  fi
  tail -n +2 "$work/$level.out" >"$work/$level.hashes"
  compared+=("$level")
done

if [ "${#compared[@]}" -ge 1 ]; then
  reference="${compared[0]}"
  lines=$(wc -l <"$work/$reference.hashes")
  [ "$lines" -eq 42 ] || fail "$reference printed $lines hashes, expected 42"
  for level in "${compared[@]:1}"; do
    if diff "$work/$reference.hashes" "$work/$level.hashes" >"$work/diff"; then
      echo "bit-identical: $level and $reference ($lines kernel outputs)"
    else
      fail "$level differs from $reference:"
      cat "$work/diff"
    fi
  done
fi

# Unset: the CPU's best level, the same bits.
"$probe" >"$work/default.out" 2>"$work/default.err" || fail "unset DRILLSIM_ISA: exit $?: $(cat "$work/default.err")"
if [ "${#compared[@]}" -ge 1 ]; then
  tail -n +2 "$work/default.out" | diff -q - "$work/${compared[0]}.hashes" >/dev/null ||
    fail "unset DRILLSIM_ISA ($(head -n 1 "$work/default.out")) differs from ${compared[0]}"
fi

# Refusals: exit 2 and a message naming the problem, never a silent fallback.
for bad in avx1024 AVX2 "" sse4; do
  DRILLSIM_ISA="$bad" "$probe" >"$work/bad.out" 2>"$work/bad.err"
  status=$?
  if [ "$status" -ne 2 ] || ! grep -q "must be one of baseline, avx2, avx512" "$work/bad.err" || [ -s "$work/bad.out" ]; then
    fail "DRILLSIM_ISA='$bad' was not refused (exit $status, stderr '$(cat "$work/bad.err")', stdout '$(cat "$work/bad.out")')"
  fi
done
DRILLSIM_SIMD=avx2 "$probe" >"$work/old.out" 2>"$work/old.err"
status=$?
if [ "$status" -ne 2 ] || ! grep -q "renamed DRILLSIM_ISA" "$work/old.err"; then
  fail "DRILLSIM_SIMD=avx2 was not refused (exit $status, stderr '$(cat "$work/old.err")')"
fi

[ "$failures" -eq 0 ] || exit 1
if [ "${#compared[@]}" -lt 2 ]; then
  echo "SKIPPED: only ${compared[*]:-no level} runs on this CPU; nothing to compare"
  exit 77
fi
echo "PASS: ${compared[*]} bit-identical; refusals checked"
