#!/usr/bin/env bash
# The top drive on the ch5 axial-torsional string (axial_torsional_bar top_drive = "controller"): check refuses it
# without a [controller] (exit 2, the file and line of the [model] table's key), a [controller] on a prescribed top,
# a controlled top under statistical_linearisation, and drive_inertia on a prescribed top;
# configs/control_ch5_base_case.toml passes check.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
config="$source/configs/control_ch5_base_case.toml"

"$drillsim" check "$config" >out 2>err || fail "check refused $config: $(cat err)"
# The case pi_speed without its [controller] table: the top would run free.
grep -v '^controller\.' "$config" > no_controller.toml
"$drillsim" check no_controller.toml --case pi_speed >out 2>err
[ $? -eq 2 ] || fail "check accepted top_drive = controller without a [controller] (exit 2 expected)"
grep -q "no_controller.toml:[0-9]*:[0-9]*: \[model\] top_drive" err ||
  fail "the refusal does not name the file, line, table and key: $(cat err)"
grep -q "no \[controller\] table" err || fail "the refusal does not say what is missing: $(cat err)"
# A [controller] on the prescribed top of case none: two drives.
"$drillsim" check "$config" --case none --set controller.plugin=pi_speed --set controller.max_torque=1e5 \
  --set controller.max_power=1e6 >out 2>err
[ $? -eq 2 ] || fail "check accepted a [controller] on a prescribed top"
grep -q "one drive" err || fail "the two-drive refusal does not give its rule: $(cat err)"
# statistical_linearisation has no [controller]: a controlled top is refused there.
sed -e 's/^plugin = "axial_torsional_monte_carlo"/plugin = "statistical_linearisation"/' -e '/^samples = /d' \
  -e '/^analysis_start = /d' no_controller.toml > linearised.toml
"$drillsim" check linearised.toml --case pi_speed >out 2>err
[ $? -eq 2 ] || fail "check accepted a controlled top under statistical_linearisation"
grep -q "statistical_linearisation cannot run a controlled top" err || fail "the SL refusal does not say why: $(cat err)"
# drive_inertia on a prescribed top is refused, never ignored.
"$drillsim" check "$config" --case none --set model.drive_inertia=500 >out 2>err
[ $? -eq 2 ] || fail "check accepted drive_inertia with top_drive = speed"
grep -q "drive_inertia" err || fail "the refusal does not name drive_inertia: $(cat err)"
echo ok
