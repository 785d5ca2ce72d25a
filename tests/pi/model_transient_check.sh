#!/usr/bin/env bash
# `drillsim check` on model_path_integration (docs/path-integration.md section 9): a model of more than one DOF,
# a bit-rock contact, a coloured input, a step whose kernel the grid cannot resolve, an output instant off the step
# grid, a stick point off a cell boundary and a pendulum start other than rest are refused (exit 2, file:line, the
# key, what would serve); the shipped configs pass.
# Usage: model_transient_check.sh DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
config=$source/configs/benchmarks/rigid_rotor_transient_path_integration.toml
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-model-transient-XXXXXX")
trap 'rm -rf "$work"' EXIT
failures=0
# shellcheck source=tests/pi/check_expect.sh
source "$source/tests/pi/check_expect.sh"
expect "shipped config passes" 0 "" "$config"
# The [study] and [solver] tables of the shipped config with another model.
sed '/^\[model\]/,$d' "$config" >"$work/head.toml"
{
  cat "$work/head.toml"
  printf '[model]\nplugin = "two_inertia_pendulum"\ntop_inertia = 1.0\nbha_inertia = 1.0\nstiffness = 4.0\n'
  printf 'damping = 0.2\ntop_drive = "torque"\nmotor_torque = 0.4\nweight_on_bit = 1.0\nbit_radius = 1.0\n\n'
  printf '[friction]\nplugin = "coulomb"\n\n[excitation]\nplugin = "white_noise"\nS0 = 0.008\nunit = "N m"\n'
} >"$work/pendulum.toml"
expect "two free DOFs refused" 2 "pendulum.toml:[0-9]*:[0-9]*: \[model\] plugin: the model has 2 DOFs (2 free of a prescribed speed), a state of dimension 4.*monte_carlo" \
  "$work/pendulum.toml"
{
  cat "$work/head.toml"
  printf '[model]\nplugin = "sdof_torsional"\n\n[friction]\nplugin = "coulomb"\n\n'
  printf '[excitation]\nplugin = "white_noise"\nS0 = 0.008\nunit = "N m"\n'
} >"$work/sdof.toml"
expect "bit-rock contact refused" 2 "sdof.toml:[0-9]*:[0-9]*: \[model\] plugin: .*bit-rock.*\`path_integration\`" "$work/sdof.toml"
sed 's/plugin = "white_noise"/plugin = "ornstein_uhlenbeck"/; s/^S0 = .*/std = 0.1\ncorrelation_time = 0.5/' "$config" \
  >"$work/coloured.toml"
expect "coloured input refused" 2 "coloured.toml:[0-9]*:[0-9]*: \[excitation\] plugin: the input is not white noise.*monte_carlo" \
  "$work/coloured.toml"
expect "narrow kernel refused" 2 "\[solver\] tau: one step's transition kernel is narrower" "$config" \
  --set solver.tau=0.00001 --set 'solver.output_times=[1.0]'
expect "narrow kernel warned" 0 "warning: .*\[solver\] tau: one step's transition kernel" "$config" \
  --set solver.tau=0.00002 --set 'solver.output_times=[1.0]'
expect "output off the step grid refused" 2 "\[solver\] output_times: an output time / tau = 100.5" "$config" \
  --set 'solver.output_times=[1.005]'
expect "stick point off a cell boundary refused" 2 "\[solver\] rate_cells: the friction contact's stick point" "$config" \
  --set solver.rate_cells=401
pendulum=$source/configs/benchmarks/pendulum_stick_slip_transient_path_integration.toml
expect "stick-slip pendulum passes" 0 "" "$pendulum"
expect "stick-slip pendulum starts from rest only" 2 "\[solver\] initial_rate: the pendulum with a prescribed top speed starts from rest" \
  "$pendulum" --set solver.initial_rate=0.5
[ "$failures" -eq 0 ]
