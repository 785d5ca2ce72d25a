#!/usr/bin/env bash
# `check` is `run` without the computing (issue: no silent wrong answers). Each scenario is a mistake a user makes
# with a shipped config; `check` must refuse it with exit 2 and a file:line:column (or the --set argument) naming
# the key, and `run` must refuse it the same way before computing anything. Usage:
#   cli_check_rules.sh SCENARIO DRILLSIM SOURCE_DIR
set -u
scenario=$1 drillsim=$2 source=$3
configs="$source/configs"
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-check-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() { echo "FAIL [$scenario]: $*" >&2; exit 1; }
run_cmd() {  # run_cmd command...: output in out/err, status in $got
  "$@" >"$work/out" 2>"$work/err"
  got=$?
}
expect_exit() {  # expect_exit CODE command...
  local want=$1
  shift
  run_cmd "$@"
  [ "$got" -eq "$want" ] || { cat "$work/out" "$work/err" >&2; fail "'$*' exited $got, expected $want"; }
}
expect_err() { grep -qF -- "$1" "$work/err" || { cat "$work/err" >&2; fail "stderr lacks: $1"; }; }
expect_err_re() { grep -qE -- "$1" "$work/err" || { cat "$work/err" >&2; fail "stderr lacks /$1/"; }; }
# refused CONFIG ARGS... : check and run both exit 2 (run creates no results folder); the error names a location.
refused() {
  expect_exit 2 "$drillsim" check "$@"
  cp "$work/err" "$work/check_err"
  expect_exit 2 "$drillsim" run "$@" --out "$work/never" --quiet
  [ ! -e "$work/never" ] || fail "run created a results folder for a refused config"
  cp "$work/check_err" "$work/err"
}
located() { expect_err_re '(\.toml:[0-9]+:[0-9]+|--set [^:]+): \['; }

case $scenario in
  quickstart_dt_coarse)  # 20 steps: 200 output points cannot divide them
    refused "$configs/quickstart.toml" --set solver.dt=1.0
    located
    expect_err "[solver] output_points"
    ;;
  quickstart_dt_typo)  # 2e-40 for 2e-4: 1e41 steps is a typo, not a run (today every variance came out 0)
    refused "$configs/quickstart.toml" --set solver.dt=2e-40
    expect_err "--set solver.dt=2e-40: [solver] dt"
    ;;
  quickstart_dt_above_duration)
    refused "$configs/quickstart.toml" --set solver.dt=30
    expect_err "--set solver.dt=30: [solver] dt"
    expect_err "below 1"
    ;;
  quickstart_output_points)
    refused "$configs/quickstart.toml" --set solver.output_points=7
    expect_err "--set solver.output_points=7: [solver] output_points"
    ;;
  sweep_points_typo)  # steps = 2^63 - 1 once made check allocate for a minute; two ranges of 2000 are 4e6 points
    sed 's/steps = 22 }/steps = 9223372036854775807 }/' "$configs/ch5_sweep_weight_on_bit.toml" >"$work/huge.toml"
    refused "$work/huge.toml"
    located
    expect_err "[sweep] model.weight_on_bit: steps = 9223372036854775807 is above the limit of 1000000"
    sed 's/steps = 22 }/steps = 2000 }\n"excitation.S0" = { from = 1e5, to = 4e5, steps = 2000 }/' \
      "$configs/ch5_sweep_weight_on_bit.toml" >"$work/product.toml"
    refused "$work/product.toml"
    expect_err "the ranges together give more than 1000000 sweep points"
    ;;
  ch5_output_instants)  # duration = 1e12 once made check fill the memory with output instants for a minute
    refused "$configs/ch5_axial_torsional.toml" --set solver.duration=1e12
    located
    expect_err "output instants, above the limit of 10000000"
    ;;
  quickstart_memory)  # today std::bad_alloc after the run started
    refused "$configs/quickstart.toml" --set solver.samples=1000000000000
    expect_err "[solver] samples: needs"
    expect_err "GiB available"
    ;;
  quickstart_intensity_overflow)
    refused "$configs/quickstart.toml" --set excitation.S0=1e308
    expect_err "[excitation]"
    expect_err "not a finite number"
    ;;
  ch3_unstable_dt)  # every rule at once: stability, whole steps
    refused "$configs/ch3_torsional_fem.toml" --set solver.dt=0.037
    expect_err "stability limit"
    expect_err "[solver] duration"
    expect_err "[solver] output_interval"
    ;;
  ch3_output_interval)  # each of these died of SIGFPE (a modulo by zero)
    for value in 1e-10 1e300 1e-300 5e-324; do
      refused "$configs/ch3_torsional_fem.toml" --set solver.output_interval=$value
      expect_err "[solver] output_interval"
    done
    refused "$configs/ch3_torsional_fem.toml" --set solver.dt=1e-300
    expect_err "[solver] duration"
    ;;
  ch3_not_an_integrator)
    sed 's/^plugin = "central_difference".*/plugin = "linear_monte_carlo"/' "$configs/ch3_torsional_fem.toml" >ch3.toml
    refused ch3.toml
    expect_err "[integrator]"
    ;;
  ch4_kinetic_above_static)
    refused "$configs/ch4_sdof_stick_slip.toml" --set friction.kinetic_coefficient=0.5
    expect_err "--set friction.kinetic_coefficient=0.5: [friction] kinetic_coefficient"
    ;;
  ch4_cycles_overflow)
    refused "$configs/ch4_sdof_stick_slip.toml" --case deterministic_mu1 --set solver.cycles=9223372036854775807
    expect_err "[solver] cycles"
    ;;
  ch4_misspelt_role)
    sed 's/\[random.kinetic_friction\]/[random.kinetic_fricton]/' "$configs/ch4_sdof_stick_slip.toml" >ch4.toml
    refused ch4.toml
    expect_err_re "ch4.toml:[0-9]+:[0-9]+: \[random.kinetic_fricton\]: unknown random role 'kinetic_fricton' \(did you mean 'kinetic_friction'\?\)"
    ;;
  random_input_unread)  # a random input no code of the study reads: refused, not run without it
    # The deterministic case gets a random friction its strategy never draws; the random-contact case a friction
    # besides the contact it does draw (the error then names the input it reads).
    sed -e '/^solver.strategy = "deterministic"/a random.friction = { plugin = "gaussian", mean = 0.22, std = 0.02 }' \
        -e '/^solver.strategy = "random_contact"/a random.friction = { plugin = "gaussian", mean = 0.22, std = 0.02 }' \
        "$configs/ch6_hoisting_drag.toml" >ch6.toml
    [ "$(grep -c '^random.friction = ' ch6.toml)" -eq 3 ] || fail "the sed did not add two random.friction lines"
    line=$(grep -n '^random.friction = ' ch6.toml | head -1 | cut -d: -f1)
    refused ch6.toml
    expect_err_re "ch6.toml:$line:[0-9]+: \[random.friction\] plugin: random input \[random.friction\] \(plugin 'gaussian'\) is read by nothing in this study: solver 'torque_drag'"
    expect_err "; the solver reads no random input here"
    expect_err "; the random inputs it reads here: random.contact"
    # The shipped config, whose cases each declare only what their strategy reads, passes.
    expect_exit 0 "$drillsim" check "$configs/ch6_hoisting_drag.toml"
    ;;
  ch4_kinetic_as_variable)  # a Gaussian redrawn every step is white noise of a dt-dependent intensity
    sed '/^\[random.kinetic_friction\]/,/^S0/{s/plugin = "white_noise"/plugin = "gaussian"\nmean = 0.0\nstd = 0.01/;/^S0/d}' \
      "$configs/ch4_sdof_stick_slip.toml" >ch4.toml
    refused ch4.toml
    expect_err "[random.kinetic_friction] plugin: 'gaussian' is a random variable"
    expect_err "white_noise"
    ;;
  ch6_survey_problems)
    sed -e 's/^trajectory = "s_well"/trajectory = "survey"\nsurvey = "well.csv"/' -e '/^s_well_/d' \
      "$configs/ch6_hoisting_drag.toml" >ch6.toml
    refused ch6.toml  # missing file
    expect_err_re "ch6.toml:[0-9]+:[0-9]+: \[solver\] survey: .*cannot open"
    printf 'this is, not a survey\n\x01\x02\x03\n' >well.csv
    refused ch6.toml
    expect_err "[solver] survey"
    rm well.csv && mkdir well.csv
    refused ch6.toml
    expect_err "is a folder"
    rmdir well.csv && printf 'md,inc,azi\n0,0,0\n1000,200,0\n1700,0,0\n' >well.csv
    refused ch6.toml
    expect_err "inclination 200 deg"
    ;;
  ch6_string_longer_than_well)
    refused "$configs/ch6_hoisting_drag.toml" --set solver.bit_depth=2000
    expect_err "longer than the well"
    ;;
  ch6_element_length_typo)  # today 3 elements and a 668 kN hook load, exit 0
    refused "$configs/ch6_hoisting_drag.toml" --case random_friction --set solver.element_length=1e-300
    expect_err "--set solver.element_length=1e-300: [solver] element_length"
    ;;
  study_name)
    sed 's/^name = "quickstart"/name = "..\/..\/x"/' "$configs/quickstart.toml" >q.toml
    refused q.toml
    expect_err "[study] name"
    expect_err "path separator"
    ;;
  set_paths)
    refused "$configs/quickstart.toml" --set solver.samples.x=5
    expect_err "not a table"
    refused "$configs/quickstart.toml" --set "solver.samples=5 # five"
    expect_err "trailing text"
    refused "$configs/ch4_sdof_stick_slip.toml" --set cases.nonexistent.solver.samples=300
    expect_err "did you mean"
    expect_exit 2 "$drillsim" check "$configs/ch4_sdof_stick_slip.toml" --case zzz
    expect_err "did you mean"
    expect_exit 2 "$drillsim" run "$configs/quickstart.toml" --threads 0
    expect_err "from 1 to"
    # [sweep] and [compare] are read from the file before overrides: a --set there would be silently ignored.
    refused "$configs/ch4_damping.toml" --set 'sweep."model.damping_ratio".steps=4'
    expect_err "cannot change [sweep]"
    expect_exit 2 "$drillsim" run "$configs/ch4_damping.toml" --set sweep.nonsense=4
    expect_err "cannot change [sweep]"
    refused "$configs/ch4_sdof_stick_slip.toml" --set compare.anything=1
    expect_err "cannot change [compare]"
    ;;
  set_per_case)  # cases.<name>.<path> reaches that case only; a key some cases' solvers lack is skipped there
    expect_exit 0 "$drillsim" run "$configs/ch4_sdof_stick_slip.toml" --case deterministic_mu1 --case random_mu1 \
      --set cases.random_mu1.solver.samples=300 --set solver.samples=200 --set solver.cycles=2 \
      --out per_case --quiet
    grep -A3 '^\[cases.random_mu1.solver\]' per_case/config.resolved.toml | grep -q 'samples = 300' ||
      fail "config.resolved.toml does not hold the per-case override"
    grep -q '"samples": 300' per_case/summary.json || grep -q '"samples":300' per_case/summary.json ||
      fail "the random_mu1 case did not run 300 samples"
    expect_exit 0 "$drillsim" check "$configs/ch4_sdof_stick_slip.toml" --set solver.samples=200
    expect_err "note: --set solver.samples was not applied to cases pi_deterministic_mu1, pi_random_mu1"
    ;;
  strict)
    expect_exit 0 "$drillsim" check "$configs/quickstart.toml" --set solver.dt=0.2 --set solver.output_points=100
    expect_err "warning:"
    expect_exit 3 "$drillsim" check "$configs/quickstart.toml" --set solver.dt=0.2 --set solver.output_points=100 --strict
    expect_exit 3 "$drillsim" run "$configs/quickstart.toml" --set solver.dt=0.2 --set solver.output_points=100 \
      --set solver.samples=50 --strict --out strict --quiet
    [ ! -e strict ] || fail "a strict run with a warning published its results"
    expect_err "--strict"
    ;;
  resolved_reruns_anywhere)  # a survey named in a case is stored as the absolute path the run read
    cp "$configs/ch6_hoisting_drag.toml" base.toml
    printf '\n[cases.surveyed.solver]\ntrajectory = "survey"\nsurvey = "well.csv"\n' >>base.toml
    printf 'md,inc,azi\n0,0,0\n300,0,0\n1000,40,10\n1700,40,10\n' >well.csv
    expect_exit 0 "$drillsim" run base.toml --case surveyed --out first --quiet
    mkdir elsewhere && cd elsewhere || fail "cannot enter a folder"
    expect_exit 0 "$drillsim" run ../first/config.resolved.toml --out ../second --quiet
    cd .. || fail "cannot leave a folder"
    cmp first/summary.json second/summary.json || fail "the rerun of config.resolved.toml gave other results"
    ;;
  sl_outside_validity)  # ch5 at 2 rad/s: velocity weakening makes the steady rotation unstable; SL must say so
    args=(--case Fh0.807 --set solver.duration=0.5 --set solver.report_time=0.5 --set 'solver.probe_times=[0.5]'
      --set solver.monte_carlo_samples=0 --quiet)
    expect_exit 0 "$drillsim" run "$configs/ch5_axial_torsional.toml" "${args[@]}" --set model.rotary_speed=2.0 --out slow
    expect_err "the operating point is unstable"
    grep -q "the operating point is unstable" slow/run.json || fail "run.json does not keep the warning"
    expect_exit 3 "$drillsim" run "$configs/ch5_axial_torsional.toml" "${args[@]}" --set model.rotary_speed=2.0 \
      --out strict --strict
    expect_exit 0 "$drillsim" run "$configs/ch5_axial_torsional.toml" "${args[@]}" --out fast  # 10 rad/s
    ! grep -q "operating point is unstable" "$work/err" || fail "a stable operating point was reported unstable"
    ;;
  *)
    fail "unknown scenario"
    ;;
esac
echo "ok [$scenario]"
