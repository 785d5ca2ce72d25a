#!/usr/bin/env bash
# monte_carlo's contact_model = "stick_slip" through the structural integrators (central difference, Newmark:
# engines/model/structural_stepping.hpp, the held stick as a constraint on the contact DOF) against the stochastic
# Heun path and the chapter-4 single-DOF engine (stick_slip_monte_carlo) on the seed's chapter-4 model: the
# two-inertia pendulum with a prescribed top speed IS that model (tests/control/cli_control.sh).
# Usage: structural_stick_slip.sh DRILLSIM SOURCE_DIR PART, PART one of
#   deterministic  S0 = 0: each integrator's stick ratio and severity index against the single-DOF engine's cycle
#                  within the switching bound O(dt / period), and the error shrinking with dt;
#   noise          white noise in slip: the mean stick ratio of each integrator against Heun and the single-DOF
#                  engine within 4 combined standard errors;
#   random_friction per-sample friction coefficients: drawn equal to the law's, the law's run bit for bit (central
#                  difference, Newmark);
#   random_friction_statistics  a random mu1 (central difference), random mu1 and mu2 (Newmark) against Heun within
#                  3 combined SE;
#   layout         summary.json bit-identical for 1 and 2 threads and sample blocks of 64 and 7;
#   controller     a [controller] (pi_speed) through each integrator against Heun within the step bound, and a
#                  torque-limited controller (held at max_torque every step) against the same constant torque as
#                  the model's own drive (top_drive = "torque").
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
part=$3
control="$source/tests/control"
# omega~ = 0.1 (18.78 rev/min): the base case without the harmonic sticks and slips.
speed=(--set model.top_speed=1.96684)
rpm=(--set model.top_speed_rpm=18.78191)

case "$part" in
deterministic)
  run "$control/sdof_deterministic.toml" s "${rpm[@]}"
  s_ratio=$(value s/summary.json deterministic.stick_ratio)
  s_ssi=$(value s/summary.json deterministic.stick_slip_severity_1)
  for integrator in central_difference newmark; do
    run "$control/pendulum_speed.toml" "$integrator" "${speed[@]}" --set integrator.plugin="\"$integrator\""
    run "$control/pendulum_speed.toml" "${integrator}4" "${speed[@]}" --set integrator.plugin="\"$integrator\"" \
      --set solver.dt=0.004
    ratio=$(value "$integrator/summary.json" stick_slip.stick_ratio)
    ratio4=$(value "${integrator}4/summary.json" stick_slip.stick_ratio)
    ssi=$(value "$integrator/summary.json" stick_slip.severity_index)
    [ "$(value "$integrator/summary.json" stick_slip.probability)" = "1" ] || fail "$integrator: no stick-slip cycle"
    # dt = 2 ms against a 3.35 s period: a switch at a step's end moves the stick ratio by O(dt / period) = 6e-4
    # (measured: 3.6e-5 central difference, 3.0e-5 Newmark).
    within "$ratio" "$s_ratio" 6e-4 || fail "$integrator: stick ratio $ratio vs $s_ratio (single-DOF engine)"
    within "$ssi" "$s_ssi" 5e-3 || fail "$integrator: severity index $ssi vs $s_ssi (single-DOF engine)"
    # First order in the switching instant: halving dt at least about halves the error.
    awk -v a="$ratio" -v b="$ratio4" -v s="$s_ratio" 'BEGIN { e2 = a - s; e4 = b - s; if (e2 < 0) e2 = -e2;
      if (e4 < 0) e4 = -e4; exit !(e2 <= 0.75 * e4 + 1e-5) }' ||
      fail "$integrator: the stick ratio's error does not shrink with dt: $ratio4 (4 ms), $ratio (2 ms), exact $s_ratio"
    echo "ok: $integrator stick ratio $ratio (dt 4 ms: $ratio4), severity $ssi; single-DOF engine $s_ratio, $s_ssi"
  done
  ;;
noise)
  # S0 = 4592 N^2 m^2 s: the seed's dimensionless 0.0002 times (2 pi K)^2 / omega_n; 200 samples.
  sed 's/^S0 = 0.0$/S0 = 4592.0\nunit = "N m"/' "$control/sdof_deterministic.toml" >sdof_noise.toml
  run sdof_noise.toml sr "${rpm[@]}" --set solver.samples=200
  b=$(value sr/summary.json mc.stick_ratio.mean)
  bs=$(value sr/summary.json mc.stick_ratio.mean_stderr)
  noise=(--set solver.samples=200 --set excitation.S0=4592)
  run "$control/pendulum_speed.toml" heun "${speed[@]}" "${noise[@]}"
  h=$(value heun/summary.json stick_slip.stick_ratio)
  hs=$(value heun/summary.json stick_slip.stick_ratio_stderr)
  for integrator in central_difference newmark; do
    run "$control/pendulum_speed.toml" "$integrator" "${speed[@]}" "${noise[@]}" \
      --set integrator.plugin="\"$integrator\""
    a=$(value "$integrator/summary.json" stick_slip.stick_ratio)
    as=$(value "$integrator/summary.json" stick_slip.stick_ratio_stderr)
    for other in "$b $bs single-DOF engine" "$h $hs stochastic Heun"; do
      read -r o os name <<<"$other"
      # 4 SE combined (a 1-in-16 000 miss for a correct scheme; SE ~ 4.5e-4 at 200 samples) plus 1e-4, the step
      # bias at dt = 2 ms: the deterministic cycle's stick ratio is off the single-DOF engine's by 3.6e-5 (central
      # difference), 3.0e-5 (Newmark), 8.7e-5 (Heun), each well below the SE (the `deterministic` part).
      awk -v a="$a" -v as="$as" -v b="$o" -v bs="$os" 'BEGIN { d = a - b; if (d < 0) d = -d;
        exit !(as > 0 && bs > 0 && d <= 4 * sqrt(as * as + bs * bs) + 1e-4) }' ||
        fail "$integrator: mean stick ratio under noise $a +- $as vs $o +- $os ($name)"
    done
    echo "ok: $integrator mean stick ratio $a +- $as; Heun $h +- $hs; single-DOF engine $b +- $bs"
  done
  ;;
layout)
  for integrator in central_difference newmark; do
    args=("${speed[@]}" --set solver.samples=12 --set solver.duration=12 --set solver.statistics_start=4 --set excitation.S0=4592
      --set integrator.plugin="\"$integrator\"")
    run "$control/pendulum_speed.toml" one "${args[@]}" --threads 1
    run "$control/pendulum_speed.toml" two "${args[@]}" --threads 2
    run "$control/pendulum_speed.toml" seven "${args[@]}" --threads 2 --sample-block 7
    cmp -s one/summary.json two/summary.json || fail "$integrator: summary.json differs between 1 and 2 threads"
    cmp -s one/summary.json seven/summary.json || fail "$integrator: summary.json differs for sample blocks of 7"
    rm -rf one two seven
    echo "ok: $integrator summary.json identical for 1 and 2 threads and blocks of 7"
  done
  # With a controller (its state per sample in the block's arrays) and the steady-rotation start.
  args=(--set solver.samples=12 --set solver.duration=12 --set solver.statistics_start=4 --set excitation.S0=4592
    --set solver.initial_state=steady_rotation --set integrator.plugin='"central_difference"')
  run "$control/pendulum_controller.toml" one "${args[@]}" --threads 1
  run "$control/pendulum_controller.toml" seven "${args[@]}" --threads 2 --sample-block 7
  cmp -s one/summary.json seven/summary.json || fail "controller: summary.json differs for 1 thread and blocks of 7"
  echo "ok: central_difference with a controller: summary.json identical for 1 thread and 2 threads, blocks of 7"
  ;;
refusals)
  # What the structural path still cannot run: check exits 2 naming the file, line, table and what would serve.
  refused "$source/configs/benchmarks/friction_equation_monte_carlo.toml" "this model is first order" \
    --set integrator.plugin='"central_difference"'
  refused "$control/pendulum_controller.toml" "runs a \[controller\] drive with contact_model = \"stick_slip\" only" \
    --set integrator.plugin='"newmark"' --set solver.contact_model=slip_only
  # And what it now runs passes check.
  "$drillsim" check "$control/pendulum_controller.toml" --set integrator.plugin='"central_difference"' >out 2>err ||
    fail "check refused a controller through central_difference: $(cat err)"
  "$drillsim" check "$source/configs/control_regime_map_sdof.toml" --set integrator.plugin='"newmark"' >out 2>err ||
    fail "check refused random friction coefficients through newmark: $(cat err)"
  echo "ok: check refuses first-order models and a controller without stick events; random friction passes"
  ;;
random_friction)
  # Per-sample friction coefficients through the structural integrators (StickBlock's per-sample capacity and law,
  # as on the stochastic path). (1) Coefficients drawn equal to the law's own (gaussian, std = 0: the constant mean)
  # give the deterministic run's summary bit for bit, random_friction.* aside.
  short=(--set solver.duration=20 --set solver.statistics_start=4 --set excitation.S0=4592)
  constant=$'\n[static_friction]\nplugin = "gaussian"\nmean = 0.3\nstd = 0.0\nunit = "1"\n'
  constant+=$'\n[kinetic_friction]\nplugin = "gaussian"\nmean = 0.21\nstd = 0.0\nunit = "1"\n'
  cp "$control/pendulum_speed.toml" constant.toml
  printf '%s' "$constant" >>constant.toml
  for integrator in central_difference newmark; do
    args=("${speed[@]}" "${short[@]}" --set solver.samples=8 --set integrator.plugin="\"$integrator\"")
    run "$control/pendulum_speed.toml" law "${args[@]}"
    run constant.toml drawn "${args[@]}"
    /usr/bin/python3 - law/summary.json drawn/summary.json <<'PY' || fail "$integrator: drawn = law's coefficients changed the run"
import json, sys
a, b = (json.load(open(f))["base"] for f in sys.argv[1:3])
for d in (a, b): d.pop("random_friction", None)
assert a == b, sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
assert a["stick_slip"]["probability"] >= 0.5 and a["stick_slip"]["slip_phases_complete"] > 0, a["stick_slip"]
PY
    rm -rf law drawn
    echo "ok: $integrator: per-sample coefficients equal to the law's give the law's run bit for bit"
  done
  ;;
random_friction_statistics)
  short=(--set solver.duration=20 --set solver.statistics_start=4 --set excitation.S0=4592)
  # (2) A random mu1 ~ N(0.32, 0.01) (eq 4.23, off the law's 0.3) under white noise: the mean stick ratio of the
  # central difference against stochastic Heun within k = 3 combined standard errors plus 1e-4 (the step bias at
  # dt = 2 ms, noise part). Measured (100 samples): 0.695710 +- 0.002515 against 0.695084 +- 0.002521; the law's
  # own mu1 gives 0.633078 +- 0.001251 (22 SE away), so an integrator that dropped the sample's coefficient fails.
  cp "$control/pendulum_speed.toml" random.toml
  printf '\n[static_friction]\nplugin = "gaussian"\nmean = 0.32\nstd = 0.01\nunit = "1"\n' >>random.toml
  args=("${speed[@]}" "${short[@]}" --set solver.samples=100)
  # against_heun NAME INTEGRATOR: the mean stick ratios within 3 combined SE plus the 1e-4 step bias.
  against_heun() {
    rm -rf heun "$2"
    run random.toml heun "${args[@]}"
    run random.toml "$2" "${args[@]}" --set integrator.plugin="\"$2\""
    local h hs a as
    h=$(value heun/summary.json stick_slip.stick_ratio)
    hs=$(value heun/summary.json stick_slip.stick_ratio_stderr)
    a=$(value "$2/summary.json" stick_slip.stick_ratio)
    as=$(value "$2/summary.json" stick_slip.stick_ratio_stderr)
    [ "$(value "$2/summary.json" random_friction.static_coefficient)" = "$(value heun/summary.json random_friction.static_coefficient)" ] ||
      fail "$1: $2 and Heun drew different mu1"
    awk -v a="$a" -v as="$as" -v b="$h" -v bs="$hs" 'BEGIN { d = a - b; if (d < 0) d = -d;
      exit !(as > 0 && bs > 0 && d <= 3 * sqrt(as * as + bs * bs) + 1e-4) }' ||
      fail "$1: $2 stick ratio $a +- $as vs Heun's $h +- $hs"
    echo "ok: $1: $2 stick ratio $a +- $as; Heun $h +- $hs"
  }
  against_heun "random mu1" central_difference
  # (3) Random mu1 and mu2 (mu2 ~ U(0.20, 0.24), eq 4.8's kinetic coefficient per sample, off the law's 0.21): Newmark
  # against Heun, the same bound. Measured: 0.663074 +- 0.004736 against 0.662766 +- 0.004710 (mu1 alone: 0.696).
  printf '\n[kinetic_friction]\nplugin = "uniform"\nlower = 0.2\nupper = 0.24\nunit = "1"\n' >>random.toml
  against_heun "random mu1 and mu2" newmark
  ;;
controller)
  run "$control/pendulum_controller.toml" heun
  h=$(value heun/summary.json stick_slip.stick_ratio)
  for integrator in central_difference newmark; do
    run "$control/pendulum_controller.toml" "$integrator" --set integrator.plugin="\"$integrator\""
    a=$(value "$integrator/summary.json" stick_slip.stick_ratio)
    [ "$(value "$integrator/summary.json" stick_slip.probability)" = "1" ] || fail "$integrator: no stick-slip cycle"
    # The switching bound of the prescribed speed, 6e-4 (measured: 1.3e-5 central difference, 1.7e-5 Newmark).
    within "$a" "$h" 6e-4 || fail "$integrator: controlled stick ratio $a vs $h (stochastic Heun)"
    # A set speed the drive cannot reach in the run: pi_speed sits at max_torque every step, so the run must be the
    # model with that constant torque as its own drive (the motor torque held over each step on the top DOF).
    limited=(--set model.top_speed=100.0 --set solver.duration=30.0 --set solver.statistics_start=10.0
      --set integrator.plugin="\"$integrator\"")
    run "$control/pendulum_controller.toml" limited "${limited[@]}" --set controller.max_torque=21000.0 \
      --set controller.max_power=1.0e12
    # The same config without its [controller] table (the drive is then the model's own constant torque).
    awk '/^\[controller\]/ { skip = 1; next } /^\[/ { skip = 0 } !skip' "$control/pendulum_controller.toml" \
      >constant.toml
    run constant.toml constant "${limited[@]}" --set model.top_drive=torque --set model.motor_torque=21000.0
    within "$(value limited/summary.json controller.saturated_step_fraction)" 1 0 ||
      fail "$integrator: the limited drive left its limit ($(value limited/summary.json controller.saturated_step_fraction))"
    for key in rate.mean_rad_per_s stick_slip.stick_ratio; do
      x=$(value limited/summary.json "$key")
      y=$(value constant/summary.json "$key")
      awk -v a="$x" -v b="$y" 'BEGIN { d = a - b; if (d < 0) d = -d; s = b < 0 ? -b : b; exit !(d <= 1e-9 * s + 1e-12) }' ||
        fail "$integrator: $key $x (controller at its limit) vs $y (constant torque)"
    done
    # Under white noise in slip, 200 samples: the mean stick ratio against Heun's within 4 combined SE + 1e-4.
    noise=(--set solver.samples=200 --set excitation.S0=4592)
    [ -d heun_noise ] || run "$control/pendulum_controller.toml" heun_noise "${noise[@]}"
    run "$control/pendulum_controller.toml" noise "${noise[@]}" --set integrator.plugin="\"$integrator\""
    n=$(value noise/summary.json stick_slip.stick_ratio)
    ns=$(value noise/summary.json stick_slip.stick_ratio_stderr)
    hn=$(value heun_noise/summary.json stick_slip.stick_ratio)
    hns=$(value heun_noise/summary.json stick_slip.stick_ratio_stderr)
    awk -v a="$n" -v as="$ns" -v b="$hn" -v bs="$hns" 'BEGIN { d = a - b; if (d < 0) d = -d;
      exit !(as > 0 && bs > 0 && d <= 4 * sqrt(as * as + bs * bs) + 1e-4) }' ||
      fail "$integrator: controlled mean stick ratio under noise $n +- $ns vs $hn +- $hns (stochastic Heun)"
    rm -rf noise
    echo "ok: $integrator controlled stick ratio $a (Heun $h), under noise $n +- $ns (Heun $hn +- $hns); at the" \
      "limit = constant torque"
    rm -rf limited constant
  done
  ;;
*) fail "unknown part $part" ;;
esac
