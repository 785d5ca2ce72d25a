#!/usr/bin/env bash
# `drillsim run` validates every case first and then runs the solver objects it validated (host/src/study_check.hpp):
# monte_carlo's leave_stick cycle, searched by validate(), is not searched again by run(), which summary.json says as
# leave_stick.run_searches = 0 in each case of the composed ch4 config. Usage: validated_solvers.sh DRILLSIM SOURCE_DIR
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
config="$source/configs/benchmarks/ch4_sdof_stick_slip_composed.toml"
args=(--set solver.samples=20 --set solver.duration=1.5 --set solver.leave_stick_search_duration=40)
"$drillsim" check "$config" "${args[@]}" >check.log 2>&1 || fail "check refused the composed config: $(cat check.log)"
run "$config" composed "${args[@]}" --set 'output.writers=["csv"]'
for c in deterministic_mu1 random_mu1; do
  [ "$(value composed/summary.json leave_stick.run_searches $c)" = "0" ] ||
    fail "$c: run() searched the leave_stick cycle again (run_searches $(value composed/summary.json leave_stick.run_searches $c))"
done
echo "ok: each case's leave_stick cycle searched once, by validate(); run() took it"
