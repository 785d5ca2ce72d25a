#!/usr/bin/env bash
# What gaussian_closure still cannot run for a model with a prescribed speed is refused by `check` and `run`
# (exit 2, the file:line or --set argument of the key, and what would serve): a stationary reference, a top under a
# [controller], the driven DOF as the response, the exact transient of a model with friction.
# Usage: prescribed_speed_check.sh SCENARIO DRILLSIM SOURCE_DIR
set -u
scenario=$1 drillsim=$2 source=$3
configs="$source/configs/benchmarks"
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-prescribed-check-XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL [$scenario]: $*" >&2; exit 1; }
refused() {  # refused EXPECTED-TEXT CONFIG ARGS...: check and run exit 2, run writes nothing, stderr names it
  local text=$1
  shift
  "$drillsim" check "$@" >"$work/out" 2>"$work/err"
  [ $? -eq 2 ] || { cat "$work/out" "$work/err" >&2; fail "check did not exit 2"; }
  grep -qE '(\.toml:[0-9]+:[0-9]+|--set [^:]+): \[' "$work/err" || { cat "$work/err" >&2; fail "no location"; }
  grep -qF -- "$text" "$work/err" || { cat "$work/err" >&2; fail "stderr lacks: $text"; }
  "$drillsim" run "$@" --out "$work/never" --quiet >"$work/out" 2>"$work/err"
  [ $? -eq 2 ] || { cat "$work/out" "$work/err" >&2; fail "run did not exit 2"; }
  [ ! -e "$work/never" ] || fail "run created a results folder for a refused config"
  echo "ok [$scenario]: refused: $text"
}
stationary="$configs/pendulum_friction_prescribed_speed_statistical_linearisation.toml"
transient="$configs/pendulum_friction_prescribed_speed_transient.toml"
short=(--set "solver.output_times=[0.5]")  # the refusals come after a march: keep it short
case $scenario in
  stationary_reference)
    refused 'use mode = "transient" with reference = "lyapunov"' "$stationary" --set solver.reference=lyapunov ;;
  controller)
    refused 'use monte_carlo with a [controller]' "$transient" "${short[@]}" --set model.top_drive=controller ;;
  driven_response)
    refused "'top' is driven at a prescribed speed" "$transient" "${short[@]}" --set solver.response_dof=top ;;
  exact_with_friction)
    refused 'the exact transient is for a linear model only' "$transient" "${short[@]}" --set solver.reference=lyapunov ;;
  *) fail "unknown scenario" ;;
esac
