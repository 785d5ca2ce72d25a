#!/usr/bin/env bash
# 1. A two-inertia pendulum with a prescribed top speed IS the chapter-4 single-DOF model: monte_carlo with
#    contact_model = stick_slip must give the single-DOF engine's deterministic cycle (stick ratio, severity index)
#    within a step-size bound, and under white noise in slip the same mean stick ratio within the standard errors.
# 2. Every controller runs on the pendulum with top_drive = "controller"; check refuses a controller on a model that
#    drives its top itself, and stick events on a model without friction contact.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
within() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }

# omega~ = 0.1 (18.78 rev/min): the base case without the harmonic sticks and slips (at 75 rev/min it does not).
speed=(--set model.top_speed=1.96684)
rpm=(--set model.top_speed_rpm=18.78191)
"$drillsim" run "$here/pendulum_speed.toml" --out p --quiet "${speed[@]}" >/dev/null || fail "pendulum run"
"$drillsim" run "$here/sdof_deterministic.toml" --out s --quiet "${rpm[@]}" >/dev/null || fail "single-DOF run"
p_ratio=$(value p/summary.json stick_slip.stick_ratio)
s_ratio=$(value s/summary.json deterministic.stick_ratio)
p_ssi=$(value p/summary.json stick_slip.severity_index)
s_ssi=$(value s/summary.json deterministic.stick_slip_severity_1)
# dt = 2 ms against a 3.35 s period: the switches at step ends move the stick ratio by O(dt / period) = 6e-4.
within "$p_ratio" "$s_ratio" 1e-3 || fail "stick ratio $p_ratio (monte_carlo) vs $s_ratio (single-DOF engine)"
within "$p_ssi" "$s_ssi" 5e-3 || fail "severity index $p_ssi (monte_carlo) vs $s_ssi (single-DOF engine)"
[ "$(value p/summary.json stick_slip.probability)" = "1" ] || fail "the deterministic cycle is no stick-slip"
# Halving the step halves the difference (first order in the switching instant) or better.
"$drillsim" run "$here/pendulum_speed.toml" --out p4 --quiet "${speed[@]}" --set solver.dt=0.004 >/dev/null ||
  fail "pendulum run dt = 4 ms"
p4_ratio=$(value p4/summary.json stick_slip.stick_ratio)
awk -v a="$p_ratio" -v b="$p4_ratio" -v s="$s_ratio" 'BEGIN { e2 = a - s; e4 = b - s; if (e2 < 0) e2 = -e2;
  if (e4 < 0) e4 = -e4; exit !(e2 <= 0.75 * e4 + 1e-6) }' ||
  fail "the stick ratio's error does not shrink with dt: $p4_ratio (4 ms), $p_ratio (2 ms), exact $s_ratio"

# White noise in slip (S0 = 4592 N^2 m^2 s: the seed's dimensionless 0.0002 times (2 pi K)^2 / omega_n), 200 samples.
sed 's/^S0 = 0.0$/S0 = 4592.0\nunit = "N m"/' "$here/sdof_deterministic.toml" >sdof_noise.toml
"$drillsim" run "$here/pendulum_speed.toml" --out pr --quiet "${speed[@]}" --set solver.samples=200 \
  --set excitation.S0=4592 >/dev/null || fail "pendulum noise run"
"$drillsim" run sdof_noise.toml --out sr --quiet "${rpm[@]}" --set solver.samples=200 >/dev/null ||
  fail "single-DOF noise run"
a=$(value pr/summary.json stick_slip.stick_ratio)
as=$(value pr/summary.json stick_slip.stick_ratio_stderr)
b=$(value sr/summary.json mc.stick_ratio.mean)
bs=$(value sr/summary.json mc.stick_ratio.mean_stderr)
awk -v a="$a" -v as="$as" -v b="$b" -v bs="$bs" 'BEGIN { d = a - b; if (d < 0) d = -d;
  exit !(as > 0 && bs > 0 && d <= 4 * sqrt(as * as + bs * bs) + 1e-3) }' ||
  fail "mean stick ratio under noise: $a +- $as (monte_carlo) vs $b +- $bs (single-DOF engine)"

# Controllers: each one runs, reports its gains, and the stiff loop keeps the pendulum's stick-slip.
for c in pi_speed soft_torque tuned_speed impedance_matching; do
  "$drillsim" run "$here/pendulum_controller.toml" --out "c_$c" --quiet --set controller.plugin="$c" >/dev/null ||
    fail "controller $c"
  value "c_$c/summary.json" controller.speed_gain_N_m_s_per_rad >/dev/null || fail "$c reports no gain"
done
[ "$(value c_pi_speed/summary.json stick_slip.probability)" = "1" ] || fail "pi_speed lost the stick-slip cycle"

# check refuses a controller on a top the model drives itself, and stick events without a contact.
"$drillsim" check "$here/pendulum_controller.toml" --set model.top_drive=speed >out 2>err && fail "check accepted two drives"
grep -q "drives its top DOF itself" err || fail "no message for two drives: $(cat err)"
"$drillsim" check "$here/pendulum_controller.toml" --set solver.contact_model=slip_only >out 2>err &&
  fail "check accepted a controller that would not act"
grep -q "contact_model" err || fail "no message for a controller with slip_only: $(cat err)"
# A top drive declared as the controller's, in a config without [controller], would run as a free top: refused.
sed '/^\[controller\]/,$d' "$here/pendulum_controller.toml" >no_controller.toml
"$drillsim" check no_controller.toml >out 2>err
[ $? -eq 2 ] || fail "check accepted top_drive = controller without a [controller] (exit 2 expected)"
grep -q "no \[controller\] table" err || fail "no message for a missing controller: $(cat err)"
exit 0
