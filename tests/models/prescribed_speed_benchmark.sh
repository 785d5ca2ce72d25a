#!/usr/bin/env bash
# The stationary closure of a driven model, in coordinates relative to the drift (docs/benchmarks.md, section 9):
# configs/benchmarks/pendulum_friction_prescribed_speed_statistical_linearisation.toml (the driven friction pendulum,
# Omega = 0.5 rad/s) against monte_carlo (stochastic Heun) on the same pendulum (pendulum_friction_central_difference
# .toml with top_drive = "speed", 1000 samples averaged over 10-60 s).
# The closure is approximate: its error was measured once against 16 000 samples (the same run with
# --set solver.samples=16000): the bit speed's variance -3.50 % (+- 0.19 %), P(w < 0) +0.003238 (+- 0.00011). The
# checks: each difference is that error within 4 standard errors of this run plus 2 of the measurement (a band of
# about +- 3.4 % on the variance, so a 5 % change of the closure's variance fails), and the Monte Carlo's mean
# speed is Omega within 4 SE (exact: the twist stays bounded). Variance SE: SE(E[w^2]) + 2 |E[w]| SE(E[w]).
# Usage: prescribed_speed_benchmark.sh DRILLSIM SOURCE_DIR
set -u
drillsim=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-prescribed-XXXXXX")
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/summary_runs.sh"  # run NAME ARGS..., value NAME KEY
run closure "$source/configs/benchmarks/pendulum_friction_prescribed_speed_statistical_linearisation.toml"
run mc "$source/configs/benchmarks/pendulum_friction_central_difference.toml" --set model.top_drive=speed \
  --set model.top_speed=0.5 --set 'integrator.plugin="stochastic_heun"'
awk -v cm="$(value closure rate.mean_rad_per_s)" \
  -v c2="$(value closure rate.second_moment_rad2_per_s2)" \
  -v cp="$(value closure rate.negative_probability)" \
  -v mm="$(value mc rate.mean_rad_per_s)" -v ms="$(value mc rate.mean_rad_per_s_stderr)" \
  -v m2="$(value mc rate.second_moment_rad2_per_s2)" -v m2s="$(value mc rate.second_moment_rad2_per_s2_stderr)" \
  -v mp="$(value mc rate.negative_probability)" -v mps="$(value mc rate.negative_probability_stderr)" 'BEGIN {
  omega = 0.5; failures = 0
  abs_cm = cm - omega; if (abs_cm < 0) abs_cm = -abs_cm
  if (abs_cm > 1e-9) { print "FAIL: the closure mean speed " cm " is not Omega"; failures++ }
  d = mm - omega; if (d < 0) d = -d
  printf "%s: Monte Carlo mean speed %.6f +- %.6f, Omega %.1f\n", (d <= 4 * ms ? "ok" : "FAIL"), mm, ms, omega
  if (d > 4 * ms) failures++
  vc = c2 - cm * cm; vm = m2 - mm * mm; se = m2s + 2 * (mm < 0 ? -mm : mm) * ms
  rel = vc / vm - 1; off = rel + 0.0350; if (off < 0) off = -off; bound = 4 * se / vm + 2 * 0.0019
  printf "%s: variance: closure %.6f, Monte Carlo %.6f +- %.6f: %+.4f (measured -0.0350), band %.4f\n", \
    (off <= bound ? "ok" : "FAIL"), vc, vm, se, rel, bound
  if (off > bound) failures++
  off = cp - mp - 0.003238; if (off < 0) off = -off; bound = 4 * mps + 2 * 0.00011
  printf "%s: P(w < 0): closure %.6f, Monte Carlo %.6f +- %.6f (measured difference +0.003238), band %.6f\n", \
    (off <= bound ? "ok" : "FAIL"), cp, mp, mps, bound
  if (off > bound) failures++
  exit failures > 0 }'
