#!/usr/bin/env bash
# The stationary solvers with a bit-rock contact (configs/benchmarks/bit_rock_constant_cutting_path_integration.toml:
# sdof_torsional + harmonic_cutting at b = 0, a constant cutting torque, eqs 4.7-4.8, under white noise; docs/
# benchmarks.md, section 10). Usage: bit_rock_stationary.sh DRILLSIM SOURCE_DIR PART, PART one of
#   refusals          a periodic cutting torque (b > 0, given or by default) is refused by check (exit 2) at
#                     [bit_rock] harmonic_amplitude's file:line in both solvers, naming monte_carlo and
#                     model_path_integration; a config without [bit_rock] is refused at [model];
#   closure           (long) gaussian_closure against monte_carlo (2000 samples): E[v] = 0 is exact in stationarity (x is
#                     stationary), so the closure must give it to round-off and monte_carlo within k = 4 SE; the
#                     closure's error against monte_carlo is its approximation error, asserted at its measured value
#                     within 4 SE;
#   closure_short     its twin for the sanitizer pass: the closure alone against the same relation, the Monte Carlo
#                     side the 4000-sample values of docs/benchmarks.md section 10 (stored below with their SE);
#   path_integration  (long) the config as shipped (tau = 0.15 s) and at tau = 0.3 s (40 x cells): their O(tau) bias
#                     removed by Richardson extrapolation, 2 PI(tau) - PI(2 tau), against monte_carlo within k = 4
#                     SE for E[x], E[x^2], E[v^2], P(v < 0);
#   path_integration_short  its twin: 10 steps of the shipped config, E[v] within 0.01 rad/s of the exact 0.
# The same system written as a friction contact plus an applied torque gives the same numbers to rounding: that is
# tests/models/test_bit_rock_stationary.cpp (the CLI has no one-DOF second-order model with a friction contact).
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
part=$3
config="$source/configs/benchmarks/bit_rock_constant_cutting_path_integration.toml"
# The same model, law, friction and noise under another solver: the shipped tables from [model] on.
with_solver() {  # with_solver OUT SOLVER_TABLE_TEXT
  { printf '[study]\nname = "%s"\nseed = 20261225\n\n[solver]\n%b\n' "$1" "$2"; sed -n '/^\[model\]/,$p' "$config"; } >"$1"
}
with_solver mc.toml 'plugin = "monte_carlo"\nsamples = 2000\ndt = 0.0005\nduration = 60.0\nstatistics_start = 10.0\nrecord_every = 5\n\n[integrator]\nplugin = "euler_maruyama"\n'
with_solver closure.toml 'plugin = "gaussian_closure"\ndt = 0.001\n'
# z of A against B +- SE: prints it; fails unless |A - B| <= K SE.
within_se() {  # within_se NAME A B SE K
  awk -v n="$1" -v a="$2" -v b="$3" -v s="$4" -v k="$5" 'BEGIN { z = (a - b) / s; printf "%s: %.6g vs %.6g +- %.3g (z = %+.2f)\n", n, a, b, s, z;
    exit !(s > 0 && z <= k && z >= -k) }' || fail "$1 not within $5 SE"
}
mc_key() { value mc/summary.json "$1"; }

case "$part" in
refusals)
  sed 's/^harmonic_amplitude = 0.0 .*/harmonic_amplitude = 0.05/' "$config" >periodic.toml
  line=$(grep -n '^harmonic_amplitude' periodic.toml | cut -d: -f1)
  for solver in pi closure; do
    file=periodic.toml
    [ "$solver" = closure ] && { sed 's/^harmonic_amplitude = 0.0 .*/harmonic_amplitude = 0.05/' closure.toml >periodic_closure.toml; file=periodic_closure.toml; line=$(grep -n '^harmonic_amplitude' "$file" | cut -d: -f1); }
    refused "$file" "$file:$line:[0-9]*: \[bit_rock\] harmonic_amplitude: the cutting torque varies in time"
    grep -q "no stationary state" err || fail "$solver: the refusal does not say why: $(cat err)"
    grep -q "monte_carlo" err && grep -q "model_path_integration" err || fail "$solver: no alternative named: $(cat err)"
  done
  # harmonic_cutting's default b is 2500 N m: a table without the key is refused too (at the table).
  sed '/^harmonic_amplitude/d' "$config" >default.toml
  refused default.toml "\[bit_rock\] harmonic_amplitude: .*b = 2500"
  sed '/^\[bit_rock\]/,/^$/d' "$config" >no_law.toml
  refused no_law.toml "\[model\] plugin: this model has a bit-rock contact"
  echo "ok: refusals"
  ;;
closure)
  run closure.toml closure
  run mc.toml mc
  v=$(value closure/summary.json rate.mean_rad_per_s)
  within "$v" 0 1e-12 || fail "closure E[v] = $v, not the exact 0"
  within_se "monte_carlo E[v] against the exact 0" "$(mc_key rate.mean_rad_per_s)" 0 "$(mc_key rate.mean_rad_per_s_stderr)" 4
  # The closure's approximation error against monte_carlo, measured (docs/benchmarks.md, section 10): E[x] -1.9 %,
  # E[x^2] -1.8 %, E[v^2] -0.74 %; asserted as closure = MC (1 + e) within 4 SE (1 + e).
  for entry in displacement.mean_rad:-0.019 displacement.second_moment_rad2:-0.018 rate.second_moment_rad2_per_s2:-0.0074; do
    key=${entry%%:*} e=${entry#*:}
    m=$(mc_key "$key") s=$(mc_key "${key}_stderr") g=$(value closure/summary.json "$key")
    within_se "closure $key / (1 + $e)" "$(awk -v g="$g" -v e="$e" 'BEGIN { print g / (1 + e) }')" "$m" "$s" 4
  done
  echo "ok: closure"
  ;;
closure_short)
  run closure.toml closure
  v=$(value closure/summary.json rate.mean_rad_per_s)
  within "$v" 0 1e-12 || fail "closure E[v] = $v, not the exact 0"
  # monte_carlo, 4000 samples, Euler-Maruyama at 0.5 ms (docs/benchmarks.md, section 10): value, SE, closure error.
  for entry in displacement.mean_rad:0.30316:0.0018:-0.019 displacement.second_moment_rad2:0.63279:0.0025:-0.018 \
    rate.second_moment_rad2_per_s2:0.53671:0.0020:-0.0074; do
    IFS=: read -r key m s e <<<"$entry"
    g=$(value closure/summary.json "$key")
    within_se "closure $key / (1 + $e)" "$(awk -v g="$g" -v e="$e" 'BEGIN { print g / (1 + e) }')" "$m" "$s" 4
  done
  echo "ok: closure_short"
  ;;
path_integration)
  run "$config" coarse --set solver.tau=0.3 --set solver.x_cells=40
  run "$config" fine
  run mc.toml mc --set solver.samples=4000
  for key in displacement.mean_rad displacement.second_moment_rad2 rate.second_moment_rad2_per_s2 rate.negative_probability; do
    a=$(value coarse/summary.json "$key") b=$(value fine/summary.json "$key")
    echo "$key: PI tau = 0.3 s: $a, tau = 0.15 s: $b"
    within_se "PI extrapolated $key" "$(awk -v a="$a" -v b="$b" 'BEGIN { print 2 * b - a }')" "$(mc_key "$key")" "$(mc_key "${key}_stderr")" 4
  done
  echo "ok: path_integration"
  ;;
path_integration_short)
  run "$config" short --set solver.duration=1.5
  v=$(value short/summary.json rate.mean_rad_per_s)
  within "$v" 0 0.01 || fail "PI E[v] = $v, not within 0.01 rad/s of the exact 0"
  echo "ok: path_integration_short: E[v] = $v"
  ;;
*) fail "unknown part $part" ;;
esac
