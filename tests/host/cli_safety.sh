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
