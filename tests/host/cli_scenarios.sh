#!/usr/bin/env bash
# End-to-end checks of the drillsim command line. Usage: cli_scenarios.sh SCENARIO DRILLSIM SOURCE_DIR
set -u
scenario=$1 drillsim=$2 source=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-cli-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() { echo "FAIL [$scenario]: $*" >&2; exit 1; }
expect_exit() {  # expect_exit CODE command...
  local want=$1; shift
  "$@" >"$work/out" 2>"$work/err"; local got=$?
  [ "$got" -eq "$want" ] || { cat "$work/out" "$work/err" >&2; fail "'$*' exited $got, expected $want"; }
}
expect_err() { grep -qF -- "$1" "$work/err" || { cat "$work/err" >&2; fail "stderr lacks: $1"; }; }
json_number() { grep -m1 "\"$1\":" "$2" | sed -E 's/.*: *([^,]*),?/\1/'; }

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

case $scenario in
  misspelled_key)
    sed 's/damping_ratio/dampng_ratio/' small.toml >typo.toml
    expect_exit 2 "$drillsim" check typo.toml
    expect_err "typo.toml:15:1: [model] dampng_ratio: unknown key (did you mean 'damping_ratio'?)"
    ;;
  exit_codes)
    expect_exit 0 "$drillsim" check small.toml
    grep -q "OK" "$work/out" || fail "check did not say OK"
    expect_exit 2 "$drillsim"
    expect_exit 2 "$drillsim" run does-not-exist.toml
    expect_exit 2 "$drillsim" run small.toml --threads 0
    # A rule only the solver knows is found before the run starts (validate): exit 2, at the key's line.
    sed 's/samples = 200/samples = 200\nresponse_dof = "nowhere"/' small.toml >fails.toml
    expect_exit 2 "$drillsim" run fails.toml --out failed --quiet
    expect_err "fails.toml:8:16: [solver] response_dof: the model has no DOF named 'nowhere'"
    [ ! -e failed ] || fail "a refused run created its results folder"
    expect_exit 0 "$drillsim" version
    grep -q "MPI:" "$work/out" || fail "version does not say whether MPI is built in"
    ;;
  threads_identical)
    expect_exit 0 "$drillsim" run small.toml --out t1 --threads 1 --quiet
    expect_exit 0 "$drillsim" run small.toml --out t2 --threads 2 --quiet
    expect_exit 0 "$drillsim" run small.toml --out t3 --threads 2 --sample-block 7 --quiet
    cmp t1/summary.json t2/summary.json || fail "--threads 1 and 2 differ"
    cmp t1/summary.json t3/summary.json || fail "block size 64 and 7 differ"
    cmp t1/response_statistics.csv t3/response_statistics.csv || fail "tables differ"
    expect_exit 0 "$drillsim" run t1/config.resolved.toml --out t4 --quiet
    cmp t1/summary.json t4/summary.json || fail "rerunning config.resolved.toml does not reproduce the run"
    ;;
  existing_dir_refused)
    expect_exit 0 "$drillsim" run small.toml --out r --quiet
    expect_exit 2 "$drillsim" run small.toml --out r --quiet
    expect_err "already exists (use --force"
    expect_exit 0 "$drillsim" run small.toml --out r --quiet --force
    ;;
  failed_run_leaves_nothing)
    # A solver that fails while running (tests/check/fixtures/failing_solver.cpp, built beside the binary).
    printf '[study]\nname = "fails"\n[plugins]\npaths = ["%s"]\n[solver]\nplugin = "fixture_failing_solver"\n' \
      "$(dirname "$(dirname "$drillsim")")/tests/fixtures/failing_solver" >fails.toml
    expect_exit 3 "$drillsim" run fails.toml --out failed --quiet
    expect_err "response not finite"
    [ ! -e failed ] || fail "a failed run left a results folder under its final name"
    [ ! -e failed/summary.json ] || fail "a failed run left summary.json"
    ;;
  set_override)
    expect_exit 0 "$drillsim" run small.toml --out s --quiet --set solver.samples=16 --set study.seed=9
    [ "$(json_number samples s/summary.json)" = 16 ] || fail "--set solver.samples=16 not applied"
    grep -q "seed = 9" s/config.resolved.toml || fail "--set study.seed not in config.resolved.toml"
    expect_exit 2 "$drillsim" check small.toml --set solver.samples=abc
    expect_err "--set solver.samples=abc: [solver] samples: expected an integer, found a string"
    ;;
  quickstart_exact)
    expect_exit 0 "$drillsim" run "$source/configs/quickstart.toml" --out q --quiet
    z=$(json_number response_variance_z q/summary.json)
    awk -v z="$z" 'BEGIN { exit !(z > -4 && z < 4) }' || fail "MC variance is $z standard errors from exact"
    grep -q "results: q/" "$work/out" || fail "run did not print where the results went"
    ;;
  plugins_json)
    expect_exit 0 "$drillsim" plugins --json
    for kind in element_model bit_rock_law friction_law random_input solver post_processor drag_model; do
      grep -q "\"kind\": \"$kind\"" "$work/out" || fail "plugins --json shows no $kind plugin"
    done
    expect_exit 2 "$drillsim" plugins white_nose
    expect_err "did you mean 'white_noise'?"
    ;;
  interrupt_leaves_nothing)
    "$drillsim" run small.toml --out stopped --quiet --set solver.samples=2000000 >"$work/out" 2>"$work/err" &
    pid=$!
    sleep 1.5
    kill -INT "$pid"
    wait "$pid"; code=$?
    [ "$code" -eq 3 ] || { cat "$work/err" >&2; fail "an interrupted run exited $code, expected 3"; }
    expect_err "interrupted"
    [ ! -e stopped ] || fail "an interrupted run left a results folder under its final name"
    ;;
  *) fail "unknown scenario" ;;
esac
echo "PASS [$scenario]"
