#!/usr/bin/env bash
# Mutation check: applies each one-line mutation of tests/mutation/mutations.txt to the physics, rebuilds what it
# touches in a separate build folder (build-mutation/, so build/ is never disturbed), runs the tests that ought to
# catch it, restores the file, and prints which mutations survive. Slow (a rebuild and ~1 minute of tests per
# mutation); not part of .ci/run. docs/testing.md records the last result.
# Usage: tests/mutation/run.sh [ID ...]      (no IDs: every mutation)
# Environment: MUTATION_BUILD (default build-mutation), MUTATION_JOBS (default nproc), MUTATION_TIMEOUT (600 s).
set -u
cd "$(dirname "$0")/../.." || exit 2
root=$(pwd)
build=${MUTATION_BUILD:-build-mutation}
jobs=${MUTATION_JOBS:-$(nproc)}
limit=${MUTATION_TIMEOUT:-600}
list="$root/tests/mutation/mutations.txt"
log_dir="$root/$build/mutation-logs"

# The one file being mutated and its pristine copy: restored on any exit (error, Ctrl-C, kill), so a mutated
# file is never left behind.
current="" backup=""
restore() {
  if [ -n "$current" ] && [ -n "$backup" ] && [ -f "$backup" ]; then
    cp -p "$backup" "$current" && rm -f "$backup"
    touch "$current"  # newer than the mutated build: the next build recompiles the pristine file
  fi
  current="" backup=""
}
trap 'restore' EXIT
trap 'restore; exit 130' INT TERM

if [ ! -f "$build/build.ninja" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
        -DDRILLSIM_BENCH=OFF >/dev/null || { echo "configure failed" >&2; exit 2; }
fi
mkdir -p "$log_dir"
echo "building the unmutated tree in $build ..."
cmake --build "$build" -j"$jobs" >"$log_dir/baseline-build.log" 2>&1 || {
  tail -30 "$log_dir/baseline-build.log" >&2; echo "the unmutated tree does not build" >&2; exit 2; }

# mutations.txt: ID | FILE | ORIGINAL TEXT | MUTATED TEXT | CATCH TEST SPEC | CTEST REGEX
# (text fields are literal; the original must occur exactly once in FILE; either test field may be "-").
trim() { local s=$1; s=${s#"${s%%[![:space:]]*}"}; s=${s%"${s##*[![:space:]]}"}; printf '%s' "$s"; }
selected=("$@")
results=()
survivors=0 total=0 stale=0
while IFS= read -r line; do
  case $line in '#'* | '') continue ;; esac
  IFS='|' read -r id file original mutated spec regex <<<"$line"
  id=$(trim "$id") file=$(trim "$file") original=$(trim "$original") mutated=$(trim "$mutated")
  spec=$(trim "$spec") regex=$(trim "$regex")
  if [ ${#selected[@]} -gt 0 ] && [[ ! " ${selected[*]} " == *" $id "* ]]; then continue; fi
  total=$((total + 1))
  count=$(grep -cF -- "$original" "$file" 2>/dev/null || true)
  if [ "$count" != 1 ]; then
    results+=("$(printf '%-28s STALE     (original text found %s times in %s)' "$id" "${count:-0}" "$file")")
    stale=$((stale + 1))
    continue
  fi
  current="$root/$file" backup="$root/$file.mutation-backup"
  cp -p "$current" "$backup"
  ORIGINAL=$original MUTATED=$mutated perl -0pi -e 's/\Q$ENV{ORIGINAL}\E/$ENV{MUTATED}/' "$current"
  log="$log_dir/$id.log"
  start=$(date +%s)
  if ! cmake --build "$build" -j"$jobs" >"$log" 2>&1; then
    restore
    results+=("$(printf '%-28s BROKEN    (does not compile: %s)' "$id" "$log")")
    stale=$((stale + 1))
    continue
  fi
  killed=""
  if [ "$spec" != "-" ]; then
    (cd "$build" && timeout "$limit" ./bin/drillsim_tests "$spec" --reporter compact --abort) >>"$log" 2>&1 ||
      killed="catch '$spec'"
  fi
  if [ -z "$killed" ] && [ "$regex" != "-" ]; then
    timeout "$limit" ctest --test-dir "$build" -R "$regex" -j"$jobs" --output-on-failure >>"$log" 2>&1 ||
      killed="ctest -R '$regex'"
  fi
  restore
  seconds=$(($(date +%s) - start))
  if [ -n "$killed" ]; then
    results+=("$(printf '%-28s killed    %4d s  by %s' "$id" "$seconds" "$killed")")
  else
    results+=("$(printf '%-28s SURVIVED  %4d s  (%s; %s)' "$id" "$seconds" "$spec" "$regex")")
    survivors=$((survivors + 1))
  fi
  echo "${results[-1]}"
done <"$list"
# Leave the build folder matching the pristine sources.
cmake --build "$build" -j"$jobs" >>"$log_dir/baseline-build.log" 2>&1
echo
echo "mutation check: $total mutations, $survivors survived, $stale stale or broken"
printf '%s\n' "${results[@]}"
[ "$survivors" -eq 0 ] && [ "$stale" -eq 0 ]
