#!/usr/bin/env bash
# The top drive on the ch3 FEM string (torsional_bar top_drive = "controller"): check refuses it without a
# [controller] (exit 2, the file and line of the [model] table's key), a [controller] on a prescribed top, and the
# controller top in the seed's frame; configs/control_ch3_fem_base_case.toml passes check.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
config="$source/configs/control_ch3_fem_base_case.toml"

"$drillsim" check "$config" >out 2>err || fail "check refused $config: $(cat err)"
# The case pi_speed without its [controller] table: the top would run free.
grep -v '^controller\.' "$config" > no_controller.toml
"$drillsim" check no_controller.toml --case pi_speed >out 2>err
[ $? -eq 2 ] || fail "check accepted top_drive = controller without a [controller] (exit 2 expected)"
grep -q "no_controller.toml:[0-9]*:[0-9]*: \[model\]" err || fail "the refusal does not name the file, line and table: $(cat err)"
grep -q "no \[controller\] table" err || fail "the refusal does not say what is missing: $(cat err)"
# A [controller] on the prescribed top of case none: two drives.
"$drillsim" check "$config" --case none --set controller.plugin=pi_speed --set controller.max_torque=1e5 \
  --set controller.max_power=1e6 >out 2>err
[ $? -eq 2 ] || fail "check accepted a [controller] on a prescribed top"
grep -q "one drive" err || fail "the two-drive refusal does not give its rule: $(cat err)"
# The controller's top in the seed's frame (the frame turning with a prescribed top).
"$drillsim" check "$config" --case pi_speed --set model.frame=seed >out 2>err
[ $? -eq 2 ] || fail "check accepted top_drive = controller with frame = seed"
grep -q "frame" err || fail "the frame refusal does not name the frame: $(cat err)"
echo ok
