#!/usr/bin/env bash
# The Duffing transient benchmark (docs/benchmarks.md, section 7): the transient Gaussian closure of
# configs/benchmarks/duffing_transient.toml against Monte Carlo at the same instants (duffing_monte_carlo.toml run to
# duration = t, its window the last step only: E[x^2](t) over the samples with its standard error), and its long-time
# value against the stationary closure.
# Bounds: at each instant |closure - MC| <= 4 SE + bias(t), with bias(t) = |closure(t) / stationary closure| x the
# stationary closure's own error against the exact Fokker-Planck value (0.015412 m^2, -5.3 %): the closure's error
# grows with the response's reach into the cubic, which grows from rest to the stationary state. At the early
# instants (t <= 1 s), where E[x^2] is small and the cubic weak, the bound is 4 SE alone (measured with 20 000
# samples: 0.5 SE at 0.5 s, 0.3 SE at 1 s; later the closure's own bias shows, -2.7 % at 2 s, -4.8 % at 8 s).
# At t = 80 s the transient equals the stationary closure to 1e-7 relative.
# Usage: transient_benchmark.sh DRILLSIM SOURCE_DIR [SAMPLES]
set -u
drillsim=$1 source=$2 samples=${3:-20000}
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-transient-XXXXXX")
trap 'rm -rf "$work"' EXIT
. "$(dirname "$0")/summary_runs.sh"  # run NAME ARGS..., value NAME KEY
run closure "$source/configs/benchmarks/duffing_transient.toml"
failures=0
instants=$(value closure transient.instants)
stationary=$(value closure stationary.displacement.second_moment_m2)
bias_stationary=0.015412  # |0.275294 - 0.290706| m^2 (docs/benchmarks.md, section 1)
for ((k = 0; k < instants; k++)); do
  t=$(value closure "transient.$k.time_s")
  closure=$(value closure "transient.$k.displacement.second_moment_m2")
  if awk -v t="$t" 'BEGIN { exit !(t > 20) }'; then
    if awk -v c="$closure" -v s="$stationary" 'BEGIN { d = c / s - 1; exit !((d < 0 ? -d : d) < 1e-7) }'; then
      echo "ok: t = $t s: closure E[x^2] = $closure, stationary closure $stationary"
    else
      echo "FAIL: t = $t s: closure E[x^2] = $closure is not the stationary closure $stationary" >&2
      failures=$((failures + 1))
    fi
    continue
  fi
  start=$(awk -v t="$t" 'BEGIN { printf "%.6f", t - 0.005 }')
  run "mc$k" "$source/configs/benchmarks/duffing_monte_carlo.toml" --set "solver.samples=$samples" \
    --set "solver.duration=$t" --set "solver.statistics_start=$start" --set solver.record_every=1 \
    --set solver.reference=none
  mc=$(value "mc$k" displacement.second_moment_m2)
  se=$(value "mc$k" displacement.second_moment_m2_stderr)
  if awk -v c="$closure" -v m="$mc" -v e="$se" -v s="$stationary" -v b="$bias_stationary" \
    -v t="$t" 'BEGIN { d = c - m; bound = 4 * e + (t > 1 ? c / s * b : 0); printf "  |diff| = %.3g, 4 SE = %.3g, bias bound %.3g\n", (d < 0 ? -d : d), 4 * e, (t > 1 ? c / s * b : 0); exit !((d < 0 ? -d : d) <= bound) }'; then
    echo "ok: t = $t s: closure E[x^2] = $closure, Monte Carlo $mc +- $se"
  else
    echo "FAIL: t = $t s: closure E[x^2] = $closure, Monte Carlo $mc +- $se" >&2
    failures=$((failures + 1))
  fi
done
[ "$failures" -eq 0 ]
