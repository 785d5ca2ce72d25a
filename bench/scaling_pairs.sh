#!/usr/bin/env bash
# Thread and rank scaling of the ch4 Monte Carlo sample rate, measured in adjacent pairs so that the machine's
# drift between runs (up to 40 % on the 2-core VM, docs/performance.md) cancels: each round runs one rank with
# one thread, two ranks with one thread each, and one rank with two threads, back to back, and the ratios of
# that round's rates (run.json monte_carlo.<case>.samples_per_s) are collected. Prints each round's rates and
# the median, minimum and maximum ratio.
#
#   bench/scaling_pairs.sh [BUILD_DIR] [ROUNDS]      (default: build, 6)
set -euo pipefail
build=${1:-build}
rounds=${2:-6}
source=$(cd "$(dirname "$0")/.." && pwd)
drillsim="$build/bin/drillsim"
config="$source/configs/ch4_sdof_stick_slip.toml"
command -v mpirun >/dev/null || { echo "mpirun is not installed (apt-get install openmpi-bin)" >&2; exit 1; }
work=$(mktemp -d)
echo "results in $work" >&2
mpi=(mpirun --allow-run-as-root --oversubscribe)
cases=(--case deterministic_mu1 --case random_mu1 --quiet --force)
rates() {
  python3 -c "import json; j = json.load(open('$1/run.json'))['monte_carlo']; \
print(' '.join(str(j[k]['samples_per_s']) for k in ['deterministic_mu1', 'random_mu1']))"
}
for round in $(seq "$rounds"); do
  "${mpi[@]}" -np 1 "$drillsim" run "$config" "${cases[@]}" --out "$work/one_rank" --threads 1 >/dev/null
  "${mpi[@]}" -np 2 "$drillsim" run "$config" "${cases[@]}" --out "$work/two_ranks" --threads 1 >/dev/null
  "${mpi[@]}" --bind-to none -np 1 "$drillsim" run "$config" "${cases[@]}" --out "$work/two_threads" --threads 2 >/dev/null
  echo "$(rates "$work/one_rank") $(rates "$work/two_ranks") $(rates "$work/two_threads")"
done | python3 -c "
import sys, statistics
rows = [list(map(float, line.split())) for line in sys.stdin if line.strip()]
print('samples/s: 1 rank (det, random) | 2 ranks | 1 rank x 2 threads')
for r in rows: print(' '.join('%7.0f' % x for x in r))
for label, a, b in (('ranks 2/1', 2, 3), ('threads 2/1', 4, 5)):
    q = [r[a] / r[0] for r in rows] + [r[b] / r[1] for r in rows]
    print('%s: median %.2fx, min %.2fx, max %.2fx over %d pairs' % (label, statistics.median(q), min(q), max(q), len(q)))
"
