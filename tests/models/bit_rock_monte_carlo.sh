#!/usr/bin/env bash
# monte_carlo with a bit-rock contact (engines/model/model_system.hpp: the law split into its cutting torque and a
# friction contact of scale W r_b, eqs 4.7-4.8) on seed chapter 4's own model, sdof_torsional + harmonic_cutting +
# coulomb, against the chapter solver stick_slip_monte_carlo (configs/ch4_sdof_stick_slip.toml's base case,
# deterministic mu1). Usage: bit_rock_monte_carlo.sh DRILLSIM SOURCE_DIR PART, PART one of
#   deterministic  S0 = 0: the stick ratio and severity index of every integrator (Heun, Euler-Maruyama, central
#                  difference, Newmark; dt = 2 ms) against the chapter's deterministic cycle;
#   noise          configs/benchmarks/ch4_base_case_general_solvers.toml (2000 samples) against the chapter solver on
#                  the same case (2000 samples, stick-line crossings on) within 3 combined standard errors;
#   random_mu1     the same with mu1 ~ N(0.3, 0.01) per sample ([static_friction], stochastic Heun);
#   slip_duration  the first complete slip phase in the window (leave stick -> next entry) under the seed's noise
#                  against the chapter's first-passage time mc.slip_duration_s: mean and std within 3 combined SE;
#   slip_phases    S0 = 0: each integrator's slip duration against the chapter's deterministic cycle, the phases cut
#                  by the window's ends counted, and none reported (with a warning) for a window without a complete one;
#   layout         summary.json bit-identical for 1 and 2 threads and sample blocks of 7 (Heun and Newmark);
#   refusals       what still cannot run is refused by check (exit 2, file:line).
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
part=$3
config="$source/configs/benchmarks/ch4_base_case_general_solvers.toml"
# The chapter solver on the base case with the harmonic (b = 2500 N m), S0 = 0 or the seed's 0.0002.
sed 's/^harmonic_amplitude = 0.0$/harmonic_amplitude = 2500.0/' "$here/sdof_deterministic.toml" >chapter.toml
grep -q '^harmonic_amplitude = 2500.0$' chapter.toml || fail "chapter.toml: the harmonic was not set"

# The mean stick ratio under the seed's noise: the chapter solver (2000 samples) against monte_carlo's config, within
# k = 3 combined standard errors, both at dt = 0.5 ms and both without the Brownian-bridge stick-line crossings
# (monte_carlo has none): the same model and the same numerics must give the same answer. What the crossings add is
# measured, not asserted here (session 11, 4000 samples, SE 8e-5): the chapter solver with crossings gives 0.2729-0.2730
# at every step from 2 ms to 0.25 ms; without them 0.27245 / 0.27270 / 0.27266 at 2 / 0.5 / 0.125 ms, and monte_carlo
# 0.27264 at 0.125 ms: a missed-crossing bias of -5e-4 at 2 ms that shrinks like sqrt(dt).
against_chapter() {  # against_chapter CHAPTER_CONFIG GENERAL_CONFIG NAME
  run "$1" chapter --set solver.samples=2000 --set random.kinetic_friction.S0=0.0002 --set solver.stick_line_crossings=false \
    --set solver.time_step=0.0005
  local b bs a as
  b=$(value chapter/summary.json mc.stick_ratio.mean)
  bs=$(value chapter/summary.json mc.stick_ratio.mean_stderr)
  run "$2" general
  a=$(value general/summary.json stick_slip.stick_ratio)
  as=$(value general/summary.json stick_slip.stick_ratio_stderr)
  awk -v a="$a" -v as="$as" -v b="$b" -v bs="$bs" 'BEGIN { d = a - b; if (d < 0) d = -d;
    exit !(as > 0 && bs > 0 && d <= 3 * sqrt(as * as + bs * bs)) }' ||
    fail "$3: mean stick ratio under noise $a +- $as vs the chapter's $b +- $bs"
  echo "ok: $3: mean stick ratio $a +- $as; chapter $b +- $bs"
}

case "$part" in
deterministic)
  run chapter.toml chapter
  c_ratio=$(value chapter/summary.json deterministic.stick_ratio)
  c_ssi=$(value chapter/summary.json deterministic.stick_slip_severity_1)
  period=$(value chapter/summary.json deterministic.period_s)
  for integrator in stochastic_heun euler_maruyama central_difference newmark; do
    run "$config" "$integrator" --set solver.samples=2 --set solver.dt=0.002 --set excitation.S0=0.0 \
      --set integrator.plugin="\"$integrator\""
    ratio=$(value "$integrator/summary.json" stick_slip.stick_ratio)
    ssi=$(value "$integrator/summary.json" stick_slip.severity_index)
    [ "$(value "$integrator/summary.json" stick_slip.probability)" = "1" ] || fail "$integrator: no stick-slip cycle"
    # The general schemes switch stick <-> slip at a step's end: each stick phase is off by O(dt), the stick ratio by
    # O(dt / period) = 1.2e-3 at dt = 2 ms (measured: 1.9e-4 Heun, 4.5e-5 Euler-Maruyama, 6.6e-5 central difference,
    # 7.0e-5 Newmark). The severity index (peak bit speed / top speed) by the same relative amount, 5e-3 allowed.
    bound=$(awk -v p="$period" 'BEGIN { print 0.002 / p }')
    within "$ratio" "$c_ratio" "$bound" || fail "$integrator: stick ratio $ratio vs the chapter's $c_ratio (bound $bound)"
    within "$ssi" "$c_ssi" 5e-3 || fail "$integrator: severity index $ssi vs the chapter's $c_ssi"
    echo "ok: $integrator stick ratio $ratio, severity $ssi; chapter $c_ratio, $c_ssi (bound $bound)"
  done
  ;;
noise)
  # k = 3 combined SE (SE ~ 1.1e-4 each at 2000 samples: a 5e-4 change fails). Measured (session 11, after the
  # chapter's stick entry moved onto the noise path's points): 0.272441 +- 0.000107 against the chapter's
  # crossing-free run at the same step, 0.272717 +- 0.000115: 1.8 combined SE.
  against_chapter chapter.toml "$config" "deterministic mu1"
  ;;
random_mu1)
  # The chapter's second scenario, mu1 ~ N(0.3, 0.01) per sample (eq 4.23): [static_friction] through stochastic Heun
  # (harmonic_cutting's capacity W r_b mu1_i is the friction part's per-sample capacity). Measured: 0.266825 +-
  # 0.000273 against the chapter's 0.267104 +- 0.000284 (crossing-free, 0.5 ms), 0.7 combined SE; k = 3.
  cp chapter.toml chapter_random.toml
  printf '\n[random.static_friction]\nplugin = "gaussian"\nmean = 0.3\nstd = 0.01\n' >>chapter_random.toml
  cp "$config" general_random.toml
  printf '\n[static_friction]\nplugin = "gaussian"\nmean = 0.3\nstd = 0.01\nunit = "1"\n' >>general_random.toml
  against_chapter chapter_random.toml general_random.toml "random mu1"
  ;;
slip_duration)
  # The chapter's first-passage time (Fig 4.13: each sample's first slip, from its leave_stick start to its first
  # entry) against monte_carlo's first complete slip phase in [20, 60] s of each sample (leave -> next entry; a
  # slip starts from the same state, the twist at the capacity and the bit at rest). 1000 samples each; the chapter
  # at time_step = 0.0005 (at its default 0.002 its slip duration is 0.005 s short, 2.6 SE: measured). Mean and std
  # within k = 3 combined SE (the chapter reports no SE of its std: ours stands for both, as under the hypothesis
  # both estimate one distribution's std). Measured: 1.215694 +- 0.001047 s (std 0.03310 +- 0.00094) against the
  # chapter's 1.213877 +- 0.001016 s (std 0.03214), 1.2 combined SE.
  run chapter.toml chapter --set solver.samples=1000 --set random.kinetic_friction.S0=0.0002 \
    --set solver.stick_line_crossings=true --set solver.time_step=0.0005
  b=$(value chapter/summary.json mc.slip_duration_s.mean)
  bs=$(value chapter/summary.json mc.slip_duration_s.mean_stderr)
  bd=$(value chapter/summary.json mc.slip_duration_s.std)
  run "$config" general --set solver.samples=1000
  a=$(value general/summary.json stick_slip.first_slip_duration_s)
  as=$(value general/summary.json stick_slip.first_slip_duration_s_stderr)
  ad=$(value general/summary.json stick_slip.first_slip_duration_s_std)
  ads=$(value general/summary.json stick_slip.first_slip_duration_s_std_stderr)
  awk -v a="$a" -v as="$as" -v b="$b" -v bs="$bs" 'BEGIN { d = a - b; if (d < 0) d = -d;
    exit !(as > 0 && bs > 0 && d <= 3 * sqrt(as * as + bs * bs)) }' ||
    fail "first slip duration under noise $a +- $as s vs the chapter's first-passage time $b +- $bs s"
  awk -v a="$ad" -v as="$ads" -v b="$bd" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(as > 0 && d <= 3 * sqrt(2) * as) }' ||
    fail "first slip duration std $ad +- $ads s vs the chapter's $bd s"
  echo "ok: first slip duration $a +- $as s (std $ad +- $ads s); chapter $b +- $bs s (std $bd s)"
  echo "    mean over all complete slip phases: $(value general/summary.json stick_slip.slip_duration_s) +- $(value general/summary.json stick_slip.slip_duration_s_stderr) s"
  ;;
slip_phases)
  run chapter.toml chapter
  c_slip=$(value chapter/summary.json deterministic.slip_duration_s)
  period=$(value chapter/summary.json deterministic.period_s)
  for integrator in stochastic_heun central_difference; do
    run "$config" "$integrator" --set solver.samples=2 --set solver.dt=0.002 --set solver.duration=30 --set solver.statistics_start=10 \
      --set excitation.S0=0.0 --set integrator.plugin="\"$integrator\""
    slip=$(value "$integrator/summary.json" stick_slip.slip_duration_s)
    complete=$(value "$integrator/summary.json" stick_slip.slip_phases_complete)
    cut=$(value "$integrator/summary.json" stick_slip.slip_phases_cut)
    # A switch at a step's end moves each transition by at most dt: the slip duration by 2 dt = 4 ms.
    within "$slip" "$c_slip" 0.004 || fail "$integrator: slip duration $slip s vs the chapter's cycle $c_slip s"
    # [10, 30] s holds floor(20 / period) or one fewer complete slips per sample; 0 to 2 cut (one at each end).
    awk -v n="$complete" -v c="$cut" -v p="$period" 'BEGIN { m = int(20 / p);
      exit !(n >= 2 * (m - 1) && n <= 2 * m && c >= 0 && c <= 4 && n + c >= 2 * m) }' ||
      fail "$integrator: $complete complete and $cut cut slip phases in [10, 30] s for a period of $period s"
    echo "ok: $integrator slip duration $slip s (chapter $c_slip s), $complete complete, $cut cut"
  done
  # A window shorter than a slip phase: no complete phase, so no duration, a warning, and the phases counted as cut.
  "$drillsim" run "$config" --out short --set solver.samples=2 --set solver.dt=0.002 --set solver.duration=10.3 \
    --set solver.statistics_start=10.0 --set excitation.S0=0.0 >short.log 2>&1 || fail "the short window did not run"
  /usr/bin/python3 - short/summary.json <<'PY' || fail "a window without a complete slip phase reported a duration"
import json, sys
d = json.load(open(sys.argv[1]))["base"]["stick_slip"]
assert "slip_duration_s" not in d and d["slip_duration_s_samples"] == 0 and d["slip_phases_complete"] == 0, d
PY
  grep -q "complete slip phase" short.log || fail "no warning for a window without a complete slip phase"
  echo "ok: a window without a complete slip phase reports none, with a warning"
  # A model without a contact has no slip phase: contact_model = "stick_slip" (which the statistics need) is refused.
  "$drillsim" check "$source/configs/benchmarks/linear_oscillator_monte_carlo.toml" \
    --set solver.contact_model='"stick_slip"' >out 2>err
  [ $? = 2 ] && grep -q "needs a model with a friction contact" err ||
    fail "check did not refuse stick_slip statistics for a model without a contact: $(cat err)"
  echo "ok: check refuses contact_model = stick_slip (the slip statistics) for a model without a contact"
  ;;
layout)
  for integrator in stochastic_heun newmark; do
    args=(--set solver.samples=12 --set solver.dt=0.002 --set solver.duration=8 --set solver.statistics_start=2
      --set integrator.plugin="\"$integrator\"")
    run "$config" one "${args[@]}" --threads 1
    run "$config" two "${args[@]}" --threads 2
    run "$config" seven "${args[@]}" --threads 2 --sample-block 7
    cmp -s one/summary.json two/summary.json || fail "$integrator: summary.json differs between 1 and 2 threads"
    cmp -s one/summary.json seven/summary.json || fail "$integrator: summary.json differs for sample blocks of 7"
    [ "$(value one/summary.json stick_slip.probability)" = "1" ] || fail "$integrator: no stick-slip in the layout run"
    rm -rf one two seven
    echo "ok: $integrator summary.json identical for 1 and 2 threads and blocks of 7"
  done
  ;;
refusals)
  # No [bit_rock] table: named, at the model's plugin key.
  grep -v -e '^\[bit_rock\]' -e '^plugin = "harmonic_cutting"' -e '^mean_torque' -e '^harmonic_amplitude' \
    -e '^cutters' -e '^bit_radius' -e '^harmonic_frequency' "$config" >no_bit.toml
  refused no_bit.toml "no_bit.toml:[0-9]*:[0-9]*: \[model\] plugin: .*no \[bit_rock\] table"
  # A steady-rotation start is not built for the cutting torque.
  refused "$config" "initial_state" --set solver.initial_state='"steady_rotation"'
  # The closure runs a constant-cutting-torque bit-rock contact (tests/models/bit_rock_stationary.sh); without the
  # [bit_rock] table it is refused at the model's plugin key, naming the table and what serves.
  sed -e 's/^plugin = "monte_carlo"$/plugin = "gaussian_closure"/' -e '/^contact_model\|^samples\|^duration\|^statistics_start\|^record_every/d' \
    -e '/^\[integrator\]/,/^$/d' -e '/^\[bit_rock\]/,/^$/d' "$config" >closure.toml
  refused closure.toml "closure.toml:[0-9]*:[0-9]*: \[model\] plugin: this model has a bit-rock contact .*no \[bit_rock\] table"
  "$drillsim" check "$config" >out 2>err || fail "check refused the general-solver config: $(cat err)"
  echo "ok: check refuses a bit-rock contact without [bit_rock], a steady-rotation start, and in the closure"
  ;;
*) fail "unknown part $part" ;;
esac
