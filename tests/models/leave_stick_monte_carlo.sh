#!/usr/bin/env bash
# monte_carlo's initial_state = "leave_stick" and its marked instants t0..t13 (plugins/solvers/monte_carlo/
# leave_stick.hpp) on seed chapter 4's base case, configs/benchmarks/ch4_sdof_stick_slip_composed.toml, against the
# chapter solver stick_slip_monte_carlo. Usage: leave_stick_monte_carlo.sh DRILLSIM SOURCE_DIR PART, PART one of
#   start          50 samples: the start state exactly (every sample stuck at t0 and t1, at the twist where its own
#                  capacity is reached, eq 4.23: x(t1) = (a + W r_b mu1 - C Omega) / K for mu1 = 0.3, and with mu1
#                  random the spread of x(t1) is W r_b std(mu1) / K of the drawn mu1), the marked spacing against the
#                  chapter's deterministic cycle, and summary.json bit-identical for 1 and 2 threads and blocks of 7
#                  (with the config's stick-line crossings: their draws are keyed by sample and step);
#   refusals       where it does not apply, check refuses it (exit 2, naming the key);
#   deterministic  2000 samples, every marked statistic (stick mass, mean and std of x and x') within k combined SE
#                  of the chapter solver's on the same case at the same step, both with stick-line crossings;
#   random_mu1     the same with mu1 ~ N(0.3, 0.01) per sample;
#   located        the deterministic cycle at the seed's 6 ms step against the chapter's converged one (located
#                  transitions, contact_events.hpp);
#   steady         initial_state = "steady_rotation" with the bit-rock contact (b = 0) against its closed form.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
part=$3
config="$source/configs/benchmarks/ch4_sdof_stick_slip_composed.toml"
chapter_base_case() {  # chapter_base_case OUT [EXTRA_TOML]: the chapter solver on the base case, b = 2500 N m
  sed 's/^harmonic_amplitude = 0.0$/harmonic_amplitude = 2500.0/' "$here/sdof_deterministic.toml" >"$1"
  grep -q '^harmonic_amplitude = 2500.0$' "$1" || fail "$1: the harmonic was not set"
  printf '%s' "${2:-}" >>"$1"
}
chapter_base_case chapter.toml
chapter_base_case chapter_random.toml $'\n[random.static_friction]\nplugin = "gaussian"\nmean = 0.3\nstd = 0.01\n'

# Like for like: both at the config's dt = 1.5 ms (the shipped chapter config's step), both with their
# Brownian-bridge stick-line crossings (docs/plugins.md, "monte_carlo"; the config turns monte_carlo's on). k = 3.5 combined SE for each of the 14 x 5 statistics: 70 of
# them, so a family-wise false alarm below 70 x 4.7e-4 = 3 % (Bonferroni) if both estimate the same values; a shift of the marks
# by one 0.5 ms step moves mean x' at t4..t8 by about 2 SE and is not what this catches, a wrong start state or
# spacing (tens of SE at t2..t13) is. Both crossings include the reflection at u = 0 where the contact cannot hold
# (docs/path-integration.md 2.2). Measured at 1.5 ms with monte_carlo's located transitions (contact_events.hpp):
# largest z 3.09 (deterministic mu1) and 2.84 (random mu1); at 10,000 samples 2.13 and 1.98 (docs/plugins.md). At
# 0.5 ms, before the located transitions: 2.19 and 1.84; at 1.5 ms before them 9.5 (10,000 samples, t2 mean x).
against_chapter() {  # against_chapter CHAPTER_CONFIG CASE NAME
  run "$1" chapter --set solver.samples=2000 --set random.kinetic_friction.S0=0.0002 --set solver.stick_line_crossings=true \
    --set solver.time_step=0.0015 --set solver.cycles=1 --set 'output.writers=["csv"]'
  run "$config" general --case "$2" --set solver.samples=2000 --set solver.duration=1.5 --set 'output.writers=["csv"]'
  /usr/bin/python3 "$source/tests/models/leave_stick_compare.py" chapter general/summary.json "$2" 3.5 ||
    fail "$3: marked statistics differ from the chapter solver's"
  echo "ok: $3"
}

case "$part" in
start)
  args=(--set solver.samples=50 --set solver.duration=1.5 --set solver.leave_stick_search_duration=40)
  run "$config" one --case deterministic_mu1 "${args[@]}" --threads 1
  run "$config" two --case deterministic_mu1 "${args[@]}" --threads 2
  run "$config" seven --case deterministic_mu1 "${args[@]}" --threads 2 --sample-block 7
  cmp -s one/summary.json two/summary.json || fail "summary.json differs between 1 and 2 threads"
  cmp -s one/summary.json seven/summary.json || fail "summary.json differs for sample blocks of 7"
  echo "ok: summary.json identical for 1 and 2 threads and blocks of 7"
  s=one/summary.json
  c=deterministic_mu1
  for k in 00 01; do
    [ "$(value $s mc.stick_mass.point_$k $c)" = "1" ] || fail "not every sample is stuck at point_$k"
  done
  [ "$(value $s mc.stick_mass.point_02 $c)" = "0" ] || fail "a sample is still stuck at point_02"
  # Eq 4.23 with the config's numbers: C = alpha J + beta K, Omega = 2 pi RPM / 60; the start is Omega (Delta + 1e-6 dt)
  # before it (leave_stick.hpp), so x(t1) is 1e-6 dt Omega = 4e-9 rad short.
  q1=$(value $s marked.point_01.bit_rotation.mean_rad $c)
  q0=$(value $s marked.point_00.bit_rotation.mean_rad $c)
  delta=$(value $s leave_stick.marked_interval_s $c)
  awk -v q1="$q1" -v q0="$q0" -v d="$delta" 'BEGIN { J = 137.689; K = 1349.2; C = 0.1 * J + 0.1 * K
    W = 2.0e5; rb = 0.22; a = 1.0e4; om = 2 * 3.141592653589793 * 75.127647 / 60
    qL = (a + W * rb * 0.3 - C * om) / K; e1 = q1 - (qL - om * 1e-6 * 0.0015); e0 = q0 - (qL - om * (d + 1e-6 * 0.0015))
    if (e1 < 0) e1 = -e1; if (e0 < 0) e0 = -e0; exit !(e1 < 1e-9 && e0 < 1e-9) }' ||
    fail "x(t1) = $q1 rad, x(t0) = $q0 rad: not the twist at capacity (eq 4.23)"
  within "$(value $s marked.point_01.bit_rotation.std_rad $c)" 0 0 || fail "deterministic mu1: the start state has a spread"
  echo "ok: every sample stuck at t0, t1 at the twist at capacity, $q1 rad (eq 4.23)"
  # The marked spacing: the slip duration of monte_carlo's own deterministic cycle against the chapter's, within 4 dt
  # (each finds it with its own numerics: here the switch at a step's end, O(dt) per transition; measured 1.5e-5 s).
  run chapter.toml chapter --set solver.time_step=0.0005 --set solver.cycles=1 --set solver.settle_periods=150
  cs=$(value chapter/summary.json deterministic.slip_duration_s)
  cp=$(value chapter/summary.json deterministic.period_s)
  gs=$(value $s leave_stick.slip_duration_s $c)
  gp=$(value $s leave_stick.period_s $c)
  within "$gs" "$cs" 0.002 && within "$gp" "$cp" 0.002 ||
    fail "deterministic cycle: slip $gs s, period $gp s; the chapter's $cs s, $cp s"
  within "$delta" "$(awk -v s="$gs" 'BEGIN { printf "%.17g", s / 12 }')" 1e-12 || fail "Delta = $delta s is not T_slip / 12"
  echo "ok: slip duration $gs s and period $gp s of the deterministic cycle; the chapter's $cs s, $cp s"
  # Random mu1: the spread of the twist at t1 is W r_b std(mu1) / K of the drawn coefficients exactly.
  c=random_mu1
  run "$config" random --case $c "${args[@]}"
  sd=$(value random/summary.json marked.point_01.bit_rotation.std_rad $c)
  var=$(value random/summary.json random_friction.static_coefficient_variance $c)
  awk -v sd="$sd" -v var="$var" 'BEGIN { e = sd - 2.0e5 * 0.22 * sqrt(var) / 1349.2; if (e < 0) e = -e;
    exit !(sd > 0 && e <= 1e-9 * sd) }' || fail "random mu1: std x(t1) = $sd rad for Var mu1 = $var"
  echo "ok: random mu1: std of the twist at t1 = $sd rad = W r_b std(mu1) / K"
  ;;
refusals)
  refused "$config" "initial_state.*needs contact_model" --set solver.contact_model='"slip_only"'
  refused "$config" "initial_state.*stochastic schemes" --set integrator.plugin='"central_difference"'
  refused "$config" "duration.*before the last marked instant" --set solver.duration=1.2
  refused "$config" "initial_state.*left stick [0-2] times" --set solver.leave_stick_search_duration=2.0
  # A model with more DOFs than the contact's: the two-inertia pendulum (top drive + BHA) at a prescribed speed.
  pendulum="$source/configs/benchmarks/pendulum_friction_central_difference.toml"
  refused "$pendulum" "initial_state.*one-DOF model" --set solver.initial_state='"leave_stick"' \
    --set solver.contact_model='"stick_slip"' \
    --set integrator.plugin='"stochastic_heun"'
  echo "ok: check refuses leave_stick without stick_slip, with a structural integrator, a short duration or search, a multi-DOF model"
  # stick_line_crossings: the Brownian bridge needs a white noise (a Markov speed) and a stochastic scheme.
  sed -e 's/^plugin = "white_noise"/plugin = "ornstein_uhlenbeck"\nstd = 50.0\ncorrelation_time = 0.1/' -e '/^S0 = /d' \
    "$config" >coloured.toml
  grep -q '^plugin = "ornstein_uhlenbeck"$' coloured.toml || fail "coloured.toml: the excitation was not replaced"
  refused coloured.toml "stick_line_crossings.*white noise"
  refused "$config" "stick_line_crossings.*stochastic schemes" --set integrator.plugin='"central_difference"'
  echo "ok: check refuses stick_line_crossings with a coloured excitation and with a structural integrator"
  ;;
steady)
  # initial_state = "steady_rotation" with the bit-rock contact (b = 0: a constant cutting torque a in slip, eq 4.7).
  # sdof_torsional is in the rotating-ground frame: the bit turns with the fixed top, q' = 0, slipping at -Omega, the
  # twist carrying a + W r_b mu2: q = (a + W r_b mu2) / K = 14.260302 rad; without noise the run stays there (the
  # rates vanish), so the window's mean twist is that and the bit never sticks. With mu2 drawn per sample
  # ([kinetic_friction]) each sample is wound to its own mu2_i: the mean twist is (a + W r_b mean(mu2_i)) / K.
  general="$source/configs/benchmarks/ch4_base_case_general_solvers.toml"
  cp "$general" kinetic.toml
  printf '\n[kinetic_friction]\nplugin = "uniform"\nlower = 0.20\nupper = 0.24\nunit = "1"\n' >>kinetic.toml
  for input in law drawn; do
    file=$general
    [ $input = drawn ] && file=kinetic.toml
    run "$file" $input --set solver.samples=20 --set solver.duration=10 --set solver.statistics_start=0 \
      --set excitation.S0=0.0 --set bit_rock.harmonic_amplitude=0.0 --set solver.initial_state='"steady_rotation"'
    mu=0.21
    [ $input = drawn ] && mu=$(value $input/summary.json random_friction.kinetic_coefficient)
    q=$(value $input/summary.json displacement.mean_rad)
    within "$q" "$(awk -v mu="$mu" 'BEGIN { printf "%.17g", (1.0e4 + 2.0e5 * 0.22 * mu) / 1349.2 }')" 1e-9 ||
      fail "$input mu2: steady twist $q rad, not (a + W r_b mu2) / K for mu2 = $mu"
    within "$(value $input/summary.json rate.mean_rad_per_s)" 0 1e-9 || fail "$input mu2: the steady bit moved"
    within "$(value $input/summary.json stick_slip.stick_ratio)" 0 0 || fail "$input mu2: the steady bit stuck"
    echo "ok: steady rotation with the bit-rock contact ($input mu2 = $mu): twist $q rad held, no stick"
  done
  # The harmonic (b != 0) leaves no steady state: refused, naming it.
  refused "$general" "initial_state.*varies in time" --set solver.initial_state='"steady_rotation"'
  echo "ok: check refuses steady_rotation with the harmonic b sin(omega_1 t)"
  ;;
located)
  # Located transitions (contact_events.hpp): at the seed's 6 ms step the deterministic cycle monte_carlo finds itself
  # (leave -> entry -> leave, no noise) against the chapter solver's at 0.5 ms (its located transitions and cubic
  # refinement: 1.2126729 s, converged to 4e-6 s there). Before the located transitions the slip duration was 2.8e-3 s
  # off and the period 6.5e-4 s (a leave lagging by up to dt, and Heun's predictor bouncing a slip step from just
  # outside the band back off the line: an entry missed, 3 steps late); now 4.5e-5 s and 5e-5 s (measured). The bound
  # 3e-4 s sits between: it fails with neither fix (2.8e-3 s) and with the leave alone (1.7e-2 s at 6 ms).
  run chapter.toml chapter --set solver.time_step=0.0005 --set solver.cycles=1 --set solver.settle_periods=150
  cs=$(value chapter/summary.json deterministic.slip_duration_s)
  cp=$(value chapter/summary.json deterministic.period_s)
  run "$config" six --case deterministic_mu1 --set solver.samples=2 --set cases.deterministic_mu1.solver.samples=2 \
    --set solver.dt=0.006 --set solver.duration=1.5 --set solver.stick_line_crossings=false
  gs=$(value six/summary.json leave_stick.slip_duration_s deterministic_mu1)
  gp=$(value six/summary.json leave_stick.period_s deterministic_mu1)
  within "$gs" "$cs" 3e-4 && within "$gp" "$cp" 3e-4 ||
    fail "dt = 6 ms: slip $gs s, period $gp s; the chapter's at 0.5 ms $cs s, $cp s (bound 3e-4 s)"
  echo "ok: dt = 6 ms: slip duration $gs s and period $gp s within 3e-4 s of the chapter's $cs s, $cp s"
  ;;
deterministic) against_chapter chapter.toml deterministic_mu1 "deterministic mu1" ;;
random_mu1) against_chapter chapter_random.toml random_mu1 "random mu1" ;;
*) fail "unknown part $part" ;;
esac
