#!/usr/bin/env bash
# Results folders, checkpoints and plugin folders never lose data or mix runs (issue 13, items 3, 4, 10).
# Usage: cli_safety.sh SCENARIO DRILLSIM SOURCE_DIR FIXTURE_DIR
set -u
scenario=$1 drillsim=$2 source=$3 fixtures=$4
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-safety-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() { echo "FAIL [$scenario]: $*" >&2; exit 1; }
expect_exit() {  # expect_exit CODE command...
  local want=$1; shift
  "$@" >"$work/out" 2>"$work/err"; local got=$?
  [ "$got" -eq "$want" ] || { cat "$work/out" "$work/err" >&2; fail "'$*' exited $got, expected $want"; }
}
expect_err() { grep -qF -- "$1" "$work/err" || { cat "$work/err" >&2; fail "stderr lacks: $1"; }; }
# Every file of two results folders equal, except run.json (times, command line).
same_results() {
  diff -rq -x run.json -x report.html "$1" "$2" >"$work/diff" || { cat "$work/diff" >&2; fail "$1 and $2 differ"; }
}
no_partials() { ! ls -a | grep -q '\.partial' || { ls -a >&2; fail "a temporary .partial folder was left: $*"; }; }

cat >small.toml <<'TOML'
[study]
name = "small"
seed = 7

[solver]
plugin = "linear_monte_carlo"
samples = 200
dt = 0.01
duration = 2.0
output_points = 20

[model]
plugin = "linear_oscillator"
natural_frequency = 6.283185307179586
damping_ratio = 0.05

[excitation]
plugin = "white_noise"
S0 = 0.01
TOML
# The same study with a writer that, as DRILLSIM_FIXTURE_WRITER says, signals the run or fails while it writes:
# every sample is computed (and checkpointed) by then, so the interruption is exact.
signalling() {
  cat small.toml
  printf '\n[plugins]\npaths = ["%s"]\n\n[output]\nwriters = ["csv", "signalling_writer"]\n' \
    "$fixtures/signalling_writer"
}
# A checkpointed run of signalling.toml failed while writing: its .NAME.partial folder holds every block.
interrupted_checkpoint() {  # interrupted_checkpoint NAME [extra run arguments...]
  local name=$1; shift
  DRILLSIM_FIXTURE_WRITER=FAIL "$drillsim" run signalling.toml --out "$name" --quiet --sample-block 20 \
    --checkpoint-every 20 "$@" >"$work/out" 2>"$work/err"
  local code=$?
  [ "$code" -eq 3 ] || { cat "$work/err" >&2; fail "the failed checkpointed run exited $code, expected 3"; }
  grep -qF -- "--resume" "$work/err" || { cat "$work/err" >&2; fail "the failed run does not offer --resume"; }
  [ -s ".$name.partial/checkpoint/case0-point0-call0-rank0.blocks" ] || fail "no checkpoint in .$name.partial"
}

case $scenario in
  force_refuses_what_drillsim_did_not_write)
    mkdir -p sub/conf mine && cp small.toml sub/conf/
    echo "my notes" >mine/notes.txt
    expect_exit 2 "$drillsim" run small.toml --out . --force --quiet
    expect_err "is the working folder"
    [ -f small.toml ] || fail "--out . --force removed the config"
    cd sub || exit 1
    expect_exit 2 "$drillsim" run conf/small.toml --out .. --force --quiet
    expect_err "holds the working folder"
    expect_exit 2 "$drillsim" run conf/small.toml --out conf --force --quiet
    expect_err "holds the study config"
    [ -f conf/small.toml ] || fail "--out CONFIG_DIR --force removed the config"
    cd .. || exit 1
    expect_exit 2 "$drillsim" run small.toml --out mine --force --quiet
    expect_err "holds no run.json written by drillsim"
    [ -f mine/notes.txt ] || fail "--force removed a folder drillsim did not write"
    echo '{"drillsim_version": "0.1.0"}' >mine/run.json
    expect_exit 2 "$drillsim" run small.toml --out mine/.. --force --quiet
    expect_exit 0 "$drillsim" run small.toml --out r --quiet
    expect_exit 0 "$drillsim" run small.toml --out r --quiet --force --set solver.samples=100
    grep -q "samples = 100" r/config.resolved.toml || fail "--force did not replace drillsim's own results folder"
    no_partials "after --force"
    ;;
  unique_default_names)  # two runs started together without --out: two folders, each one run's
    for round in 1 2 3; do
      "$drillsim" run small.toml --quiet --seed 1 >"$work/out1" 2>&1 & a=$!
      "$drillsim" run small.toml --quiet --seed 2 >"$work/out2" 2>&1 & b=$!
      wait $a || { cat "$work/out1" >&2; fail "round $round: the first run failed"; }
      wait $b || { cat "$work/out2" >&2; fail "round $round: the second run failed"; }
    done
    [ "$(ls results | wc -l)" -eq 6 ] || { ls results >&2; fail "six runs did not publish six folders"; }
    for d in results/*; do
      [[ $(basename "$d") =~ ^small-[0-9]{8}T[0-9]{6}\.[0-9]{6}Z-[0-9a-f]{6}$ ]] || fail "unexpected folder name $d"
    done
    expect_exit 0 "$drillsim" run small.toml --quiet --seed 1 --out ref1
    expect_exit 0 "$drillsim" run small.toml --quiet --seed 2 --out ref2
    for d in results/*; do
      seed=$(sed -n 's/^seed = //p' "$d/config.resolved.toml")
      same_results "ref$seed" "$d"
    done
    ;;
  same_out_never_mixed)  # two runs with one --out: one publishes, the other is refused; never a mixed folder
    expect_exit 0 "$drillsim" run small.toml --quiet --seed 1 --out ref1
    expect_exit 0 "$drillsim" run small.toml --quiet --seed 2 --out ref2
    for round in 1 2 3 4 5 6; do
      force=()
      [ "$round" -gt 4 ] && force=(--force)  # with --force both may succeed, one replacing the other whole
      "$drillsim" run small.toml --quiet --seed 1 --out "r$round" "${force[@]}" >"$work/out1" 2>&1 & a=$!
      "$drillsim" run small.toml --quiet --seed 2 --out "r$round" "${force[@]}" >"$work/out2" 2>&1 & b=$!
      wait $a; ca=$?
      wait $b; cb=$?
      ok=0
      [ "$ca" -eq 0 ] && ok=$((ok + 1))
      [ "$cb" -eq 0 ] && ok=$((ok + 1))
      for c in $ca $cb; do [ "$c" -eq 0 ] || [ "$c" -eq 2 ] || [ "$c" -eq 3 ] || fail "round $round: exit code $c"; done
      [ "$ok" -ge 1 ] || { cat "$work/out1" "$work/out2" >&2; fail "round $round: neither run published"; }
      [ "${#force[@]}" -gt 0 ] || [ "$ok" -eq 1 ] || fail "round $round: both runs published into one folder"
      if [ "$ok" -eq 1 ]; then
        grep -qE "already exists|another drillsim run is writing|appeared while this run was writing" \
          "$work/out1" "$work/out2" || { cat "$work/out1" "$work/out2" >&2; fail "round $round: no reason given"; }
      fi
      seed=$(sed -n 's/^seed = //p' "r$round/config.resolved.toml")
      same_results "ref$seed" "r$round"
      no_partials "round $round"
    done
    ;;
  failed_run_removes_partial)
    # A solver that fails while running (tests/check/fixtures/failing_solver.cpp): config errors no longer reach
    # the run, they are refused before it starts.
    printf '[study]\nname = "fails"\n[plugins]\npaths = ["%s"]\n[solver]\nplugin = "fixture_failing_solver"\n' \
      "$(dirname "$(dirname "$drillsim")")/tests/fixtures/failing_solver" >fails.toml
    expect_exit 3 "$drillsim" run fails.toml --out failed --quiet
    [ ! -e failed ] || fail "a failed run left a results folder"
    no_partials "after a failed run"
    ;;
  sigterm_like_sigint)
    for sig in TERM INT; do
      "$drillsim" run small.toml --out stopped --quiet --set solver.samples=2000000 >"$work/out" 2>"$work/err" &
      pid=$!
      sleep 1.5
      kill -$sig "$pid"
      wait "$pid"; code=$?
      [ "$code" -eq 3 ] || { cat "$work/err" >&2; fail "a run stopped by SIG$sig exited $code, expected 3"; }
      expect_err "interrupted (SIG$sig"  # names the signal: a batch system's SIGTERM is not a Ctrl-C
      [ ! -e stopped ] || fail "a run stopped by SIG$sig left a results folder"
      no_partials "after SIG$sig"
    done
    ;;
  signal_while_writing)
    signalling >signalling.toml
    for sig in INT TERM; do
      DRILLSIM_FIXTURE_WRITER=$sig "$drillsim" run signalling.toml --out w --quiet >"$work/out" 2>"$work/err"
      code=$?
      [ "$code" -eq 3 ] || { cat "$work/err" >&2; fail "SIG$sig while writing: exit $code, expected 3"; }
      expect_err "while writing the results; nothing was published"
      [ ! -e w ] || fail "SIG$sig while writing left a results folder"
      no_partials "after SIG$sig while writing"
    done
    expect_exit 0 "$drillsim" run signalling.toml --out w --quiet  # the fixture alone changes nothing
    ;;
  checkpoint_bit_flips)  # a flipped bit anywhere in a checkpoint is recomputed, never merged
    signalling >signalling.toml
    expect_exit 0 "$drillsim" run signalling.toml --out whole --quiet --sample-block 20
    interrupted_checkpoint base
    file=case0-point0-call0-rank0.blocks
    size=$(stat -c %s ".base.partial/checkpoint/$file")
    # Ten positions, each named by what it hits in the record layout (docs/scale-out.md; ten records of 20
    # samples): the leading magic, the fingerprint, the block index, the count, the values per sample, the last
    # record's checksum and trailing magic, and three values (a high byte: exponent and leading mantissa bits).
    mid() { echo $(( size * $1 / 20 / 8 * 8 + 6 )); }  # the middle of record $1/2: a value
    positions=(0 9 42 56 67 $(( size - 11 )) $(( size - 1 )) "$(mid 7)" "$(mid 11)" "$(mid 15)")
    for k in 0 1 2 3 4 5 6 7 8 9; do
      cp -a .base.partial ".flip$k.partial"
      offset=${positions[k]}
      byte=$(od -An -t u1 -j "$offset" -N 1 ".flip$k.partial/checkpoint/$file" | tr -d ' ')
      printf "$(printf '\\%03o' $(( byte ^ (1 << (k % 8)) )))" |
        dd of=".flip$k.partial/checkpoint/$file" bs=1 seek="$offset" conv=notrunc status=none
      cmp -s ".base.partial/checkpoint/$file" ".flip$k.partial/checkpoint/$file" && fail "flip $k changed nothing"
      "$drillsim" run --resume "flip$k" --quiet >"$work/out" 2>"$work/err"
      code=$?
      if [ "$code" -eq 0 ]; then
        same_results whole "flip$k"
        expect_err "checkpoint"  # the damage is reported, not passed over
      else
        [ "$code" -eq 2 ] || [ "$code" -eq 3 ] || fail "flip $k at byte $offset: exit $code"
        [ ! -e "flip$k" ] || fail "flip $k at byte $offset: refused, yet a results folder appeared"
      fi
    done
    ;;
  checkpoint_foreign_blocks)  # another run's blocks file planted in a checkpoint is recomputed, never merged
    signalling >signalling.toml
    expect_exit 0 "$drillsim" run signalling.toml --out whole --quiet --sample-block 20
    interrupted_checkpoint mine
    interrupted_checkpoint other --seed 99
    cp .other.partial/checkpoint/*.blocks .mine.partial/checkpoint/
    "$drillsim" run --resume mine --quiet >"$work/out" 2>"$work/err"
    code=$?
    if [ "$code" -eq 0 ]; then
      same_results whole mine
      expect_err "belong to another run"
    else
      [ "$code" -eq 2 ] || [ "$code" -eq 3 ] || fail "exit $code"
      [ ! -e mine ] || fail "refused, yet a results folder appeared"
    fi
    ;;
  resume_case_refused)
    signalling >signalling.toml
    interrupted_checkpoint c
    expect_exit 2 "$drillsim" run --resume c --case a --quiet
    expect_err "--case"
    [ ! -e c ] || fail "--resume --case ran"
    expect_exit 0 "$drillsim" run --resume c --quiet
    ;;
  stray_libraries_ignored)  # an ordinary .so and a text file named x.so in a plugin folder stop nothing
    [ -f "$fixtures/stray/stray.so" ] && [ -f "$fixtures/stray/x.so" ] || fail "fixtures missing"
    DRILLSIM_PLUGIN_PATH="$fixtures/stray" expect_exit 0 "$drillsim" check small.toml
    printf '\n[plugins]\npaths = ["%s"]\n' "$fixtures/stray" >>small.toml
    expect_exit 0 "$drillsim" run small.toml --out s --quiet
    expect_exit 0 "$drillsim" plugins white_noise --config small.toml
    sed -i 's/plugin = "white_noise"/plugin = "stray"/' small.toml
    expect_exit 2 "$drillsim" check small.toml
    expect_err "were not opened, as a plugin's file is named <name>.drillsim.so"
    ;;
  set_plugins_paths_refused)
    mkdir elsewhere
    for command in check run; do
      expect_exit 2 "$drillsim" $command small.toml --set 'plugins.paths=["elsewhere"]'
      expect_err "[plugins] paths cannot be overridden"
    done
    [ ! -e results ] || fail "a refused run wrote results"
    ;;
  *) fail "unknown scenario" ;;
esac
echo "PASS [$scenario]"
