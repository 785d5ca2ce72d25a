#!/usr/bin/env bash
# Scale-out checks of the drillsim command line (issue 7): MPI ranks and checkpoint/resume give the
# single, uninterrupted process's results bit for bit. Usage: cli_scale_out.sh SCENARIO DRILLSIM SOURCE_DIR
set -u
scenario=$1 drillsim=$2 source=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-scale-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() { echo "FAIL [$scenario]: $*" >&2; exit 1; }
run_ok() {  # run_ok command...: must exit 0
  "$@" >"$work/out" 2>"$work/err"
  local code=$?
  [ "$code" -eq 0 ] || { cat "$work/out" "$work/err" >&2; fail "'$*' exited $code"; }
}
# Every file of two results folders equal, except run.json (times, command line, rank count) and report.html
# (which shows run.json).
same_results() {
  local a=$1 b=$2
  diff -rq -x run.json -x report.html "$a" "$b" >"$work/diff" || { cat "$work/diff" >&2; fail "$a and $b differ"; }
  cmp -s "$a/summary.json" "$b/summary.json" || fail "summary.json differs"
}
need_mpi() {
  "$drillsim" version >/dev/null || fail "cannot run $drillsim"
  "$drillsim" version | grep -q "^MPI: yes" || { echo "SKIP: drillsim was built without MPI"; exit 77; }
  command -v mpirun >/dev/null || { echo "SKIP: mpirun is not installed (apt-get install openmpi-bin)"; exit 77; }
}
mpi2() { mpirun --allow-run-as-root --oversubscribe -np 2 "$@"; }

# The chapter configs, with fewer samples so the check costs seconds (the structure, cases and sweeps stay).
ch4=("$source/configs/ch4_sdof_stick_slip.toml" --case deterministic_mu1 --case random_mu1 --set solver.samples=1200)
ch6=("$source/configs/ch6_hoisting_drag.toml" --set solver.samples=4000)
ch6_sweep=("$source/configs/ch6_sweep_friction_sigma.toml")

case $scenario in
  mpi_ch4_identical)
    need_mpi
    run_ok "$drillsim" run "${ch4[@]}" --out one --quiet --threads 2
    run_ok mpi2 "$drillsim" run "${ch4[@]}" --out two --quiet --threads 1
    same_results one two
    grep -q '"mpi_ranks": 2' two/run.json || fail "run.json does not record 2 ranks"
    ;;
  mpi_ch6_identical)
    need_mpi
    run_ok "$drillsim" run "${ch6[@]}" --out one --quiet --threads 1
    run_ok mpi2 "$drillsim" run "${ch6[@]}" --out two --quiet --threads 2 --sample-block 17
    same_results one two
    ;;
  mpi_sweep_points_identical)  # sweep points dealt to ranks, gathered by rank 0 in point order
    need_mpi
    run_ok "$drillsim" run "${ch6_sweep[@]}" --out one --quiet
    run_ok mpi2 "$drillsim" run "${ch6_sweep[@]}" --out two --quiet --threads 1
    same_results one two
    ;;
  mpi_failure_stops_all_ranks)  # a failing run must not leave a rank waiting in a collective
    need_mpi
    cp "$source/configs/quickstart.toml" q.toml
    timeout 60 mpirun --allow-run-as-root --oversubscribe -np 2 "$drillsim" run q.toml --out bad --quiet \
      --set solver.response_dof=nowhere >"$work/out" 2>"$work/err"
    code=$?
    [ "$code" -ne 124 ] || fail "the ranks hung after a failure"
    [ "$code" -ne 0 ] || fail "a failing MPI run exited 0"
    [ ! -e bad ] || fail "a failed MPI run left a results folder"
    ;;
  resume_after_kill)
    run_ok "$drillsim" run "${ch4[@]}" --out whole --quiet --threads 2
    "$drillsim" run "${ch4[@]}" --out resumed --quiet --threads 2 --sample-block 40 --checkpoint-every 80 \
      >"$work/out" 2>"$work/err" &
    pid=$!
    # Kill (SIGKILL: no chance to tidy up) once half of the first case's 1200 samples are checkpointed.
    file=.resumed.partial/checkpoint/case0-point0-call0-rank0.blocks
    for _ in $(seq 1 600); do
      if [ -s "$file" ]; then
        per=$(od -An -t u8 -j 64 -N 8 "$file" | tr -d ' ')  # values per sample, from the first record
        [ "$(stat -c %s "$file")" -ge $(( 15 * (88 + 40 * per * 8) )) ] && break
      fi
      kill -0 $pid 2>/dev/null || break
      sleep 0.05
    done
    kill -9 $pid 2>/dev/null || fail "the run finished before half its samples were checkpointed"
    wait $pid 2>/dev/null
    [ ! -e resumed ] || fail "a killed run left a results folder under its final name"
    run_ok "$drillsim" run --resume resumed --quiet --threads 1
    same_results whole resumed
    [ ! -e resumed/checkpoint ] && [ ! -e .resumed.partial ] || fail "checkpoints left behind after resuming"
    ;;
  resume_refusals)
    cp "$source/configs/quickstart.toml" q.toml
    "$drillsim" run --resume nothing-here --quiet >"$work/out" 2>"$work/err" && fail "resumed a run that never was"
    grep -qF "nothing to resume" "$work/err" || { cat "$work/err" >&2; fail "no 'nothing to resume' message"; }
    "$drillsim" run q.toml --out r --quiet --checkpoint-every 100 --set solver.samples=400 >/dev/null 2>&1 &
    pid=$!
    for _ in $(seq 1 400); do [ -s .r.partial/checkpoint/resume.toml ] && break; sleep 0.02; done
    kill -9 $pid 2>/dev/null || fail "the run ended before it could be killed"
    wait $pid 2>/dev/null
    [ -s .r.partial/checkpoint/resume.toml ] || fail "a checkpointed run wrote no resume manifest"
    "$drillsim" run q.toml --out r --quiet >"$work/out" 2>"$work/err" && fail "a fresh run overwrote a checkpoint"
    grep -qF -- "--resume" "$work/err" || { cat "$work/err" >&2; fail "the refusal does not suggest --resume"; }
    sed -i 's/^seed = .*/seed = 99/' q.toml
    "$drillsim" run --resume r --quiet >"$work/out" 2>"$work/err" && fail "resumed with a changed config"
    grep -qF "changed since the run was interrupted" "$work/err" || { cat "$work/err" >&2; fail "no change message"; }
    ;;
  *) fail "unknown scenario" ;;
esac
exit 0
