#!/usr/bin/env bash
# The benchmark suite of issue 7: every bench_* executable of a build (Google Benchmark, JSON output) and
# end-to-end thread and rank scaling of `drillsim run` on the chapter-4 and chapter-6 configs. Prints a
# markdown table (kernel, command, rate, speed-up, issue 15's per-core target met or missed by how much) on stdout.
#
#   bench/run_suite.sh [--quick] [BUILD_DIR]     BUILD_DIR defaults to build (relative to the current folder)
#
# It builds nothing: build first (cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2).
# --quick runs every benchmark for 0.01 s and the configs with fewer samples (where every case takes
# solver.samples), to smoke-test the script in about two minutes; its figures mean nothing. Run the full suite
# on an idle machine: the speed-ups compare wall times (of the benchmarks, and of the runs' cases).
# A command that fails (or exceeds its time limit) is reported as "failed" in the table; the suite goes on.
# Raw outputs (benchmark JSON, logs, results folders) stay in the temporary folder printed on stderr.
set -uo pipefail

quick=0
build=build
for argument in "$@"; do
  case "$argument" in
    --quick) quick=1 ;;
    -h | --help)
      sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    -*)
      echo "run_suite.sh: unknown option $argument (use --quick, --help)" >&2
      exit 2
      ;;
    *) build=$argument ;;
  esac
done

shown_build=$build
build=$(cd "$build" 2>/dev/null && pwd) || {
  echo "run_suite.sh: build folder '$build' not found" >&2
  exit 2
}
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
drillsim="$build/bin/drillsim"
if [[ ! -x "$drillsim" ]]; then
  echo "run_suite.sh: $drillsim not found: build the project first" >&2
  exit 2
fi
if ! command -v python3 >/dev/null; then
  echo "run_suite.sh: python3 is needed to read the benchmark JSON" >&2
  exit 2
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-suite.XXXXXX")
echo "run_suite.sh: raw outputs in $work" >&2
rows="$work/rows.tsv"  # kernel, command, rate, speed-up: one row per line, tab-separated
: >"$rows"

# Reads one executable's JSON and prints its table rows (tab-separated) on stdout.
cat >"$work/bench_rows.py" <<'PY'
import json, os, re, sys

path, exe, min_time = sys.argv[1:4]
short = os.path.basename(exe)
try:
    runs = json.load(open(path))["benchmarks"]
except (OSError, ValueError, KeyError) as error:
    print(f"{short}\t(unreadable JSON: {error})\tfailed\t-")
    sys.exit(0)
# Rates the benchmarks export, in order of preference for the table (the first one present is the rate).
preferred = ["samples_per_s", "steps_per_s", "sample_steps_per_s", "profiles_per_s", "node_steps_per_s",
             "values_per_s", "element_samples_per_s", "items_per_second"]
units = {"samples_per_s": "samples/s", "steps_per_s": "steps/s", "sample_steps_per_s": "sample-steps/s",
         "profiles_per_s": "profiles/s", "node_steps_per_s": "node-steps/s", "values_per_s": "values/s",
         "element_samples_per_s": "element-samples/s", "items_per_second": "items/s"}


# Issue 15's per-core targets: (benchmark name pattern, counter or "seconds" for the real time per iteration,
# ">=" or "<=", value, the target as the issue states it). A benchmark not listed has none ("-").
targets = [
    (r"^BM_Normals/level:", "values_per_s", ">=", 5e8, "<= 2 ns per normal"),
    (r"^BM_SolverBaseCase/", "seconds", "<=", 0.15, "<= 0.15 s (2 threads)"),
    # The same target at the step configs/ch4_sdof_stick_slip.toml ships (0.0015 s, #19): 4x the steps of the
    # 0.006 s the issue's 0.15 s was set on, so 4 x 0.15 s (the solver shortens both steps slightly to divide the
    # marked spacing, so the step ratio is 4 within 0.1 %).
    (r"^BM_SolverShippedStep/", "seconds", "<=", 0.6, "<= 0.6 s (2 threads; 0.15 s x 4 steps)"),
    (r"^BM_block_run/100/", "sample_steps_per_s", ">=", 5e7, ">= 5e7 sample-steps/s"),
    (r"^BM_MonteCarloSampleStep/64", "sample_steps_per_s", ">=", 1e7, ">= 1e7 sample-steps/s"),
    # 0.5 of the stochastic Newmark step's L2 bound, 59 k steps/s (docs/performance.md, roofline).
    (r"^BM_StochasticNewmarkStep(/|$)", "steps_per_s", ">=", 2.95e4, ">= 0.5 of its L2 bound: 2.95e4 steps/s"),
    (r"^BM_monte_carlo_20000_seed_elements/1/", "samples_per_s", ">=", 3e6, ">= 3e6 samples/s"),
    (r"^BM_BaseCase/random_mu1:0/threads:1", "seconds", "<=", 0.05, "<= 0.05 s"),
]
seconds_per_unit = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}


def target_of(name, run):
    """'met' or 'missed by Nx' against issue 15's target, or '-' when the benchmark has none."""
    for pattern, key, sense, value, text in targets:
        if not re.search(pattern, name):
            continue
        got = run["real_time"] * seconds_per_unit[run["time_unit"]] if key == "seconds" else run.get(key)
        if got is None or not got > 0:
            return f"{text}: not measured"
        factor = value / got if sense == ">=" else got / value
        return f"{text}: **met**" if factor <= 1.0 else f"{text}: **missed by {factor:.2g}x**"
    return "-"


def rate_of(run):
    return next(((key, run[key]) for key in preferred if key in run), (None, None))


def one_thread_twin(name):
    """The 1-thread run a 2-thread run compares with: a threads:2 (or /2) argument, or BM_two_threads."""
    if "threads:2" in name:
        return name.replace("threads:2", "threads:1")
    if name.startswith("BM_monte_carlo_20000_seed_elements/2/"):
        return name.replace("/2/", "/1/", 1)
    if name.startswith("BM_two_threads"):
        return "BM_block_run/100/iterations:2/real_time"
    return None


by_name = {run["name"]: run for run in runs if run.get("run_type", "iteration") == "iteration"}
for name, run in by_name.items():
    command = f"`{exe} --benchmark_filter='^{re.escape(name)}$' --benchmark_min_time={min_time}`"
    if run.get("error_occurred"):
        print(f"{short} {name}\t{command}\tfailed: {run.get('error_message', '')}\t-\t{target_of(name, {})}")
        continue
    key, value = rate_of(run)
    if key is None:
        rate = f"{run['real_time']:.4g} {run['time_unit']} per iteration"
    else:
        extras = [f"{run[k]:.3g} {units[k]}" for k in preferred if k in run and k != key and k != "items_per_second"]
        rate = f"{value:.3g} {units[key]}" + (f" ({', '.join(extras)})" if extras else "")
    speedup = "-"
    twin = one_thread_twin(name)
    if twin is not None and twin in by_name and key is not None:
        _, base = rate_of(by_name[twin])
        if base:
            speedup = f"{value / base:.2f}x vs 1 thread"
    label = f" ({run['label']})" if run.get("label") else ""
    print(f"{short} {name}{label}\t{command}\t{rate}\t{speedup}\t{target_of(name, run)}")
PY

# Prints "CASE_SECONDS MC_SAMPLES MC_SECONDS" of a finished run: the seconds spent in its cases (run.json's stage
# times less the writers'), and the Monte Carlo cases' sample count and seconds. A case is Monte Carlo when its
# solver (config.resolved.toml: the base [solver], or the case's own table when it names another plugin) has
# `samples` and no deterministic `strategy` (ch6's deterministic and static cases compute one profile each).
# Without stage times it prints the wall time given and no samples (a config without cases has one, `base`).
cat >"$work/run_stats.py" <<'PY'
import json, sys, tomllib

run_json, resolved_toml, wall = sys.argv[1:4]
try:
    stages = json.load(open(run_json))["stage_wall_time_s"]["cases_s"]
    times = {k: v for k, v in stages.items() if k != "write" and isinstance(v, (int, float))}
except (OSError, ValueError, KeyError, TypeError, AttributeError):
    print(wall, 0, wall)
    sys.exit(0)
samples, mc_seconds = 0, 0.0
try:
    config = tomllib.load(open(resolved_toml, "rb"))
    base = config.get("solver", {})
    for name, seconds in times.items():
        own = config.get("cases", {}).get(name, {}).get("solver", {})
        solver = own if own.get("plugin", base.get("plugin")) != base.get("plugin") else {**base, **own}
        if isinstance(solver.get("samples"), int) and solver.get("strategy", "") != "deterministic":
            samples += solver["samples"]
            mc_seconds += seconds
except (OSError, ValueError):
    pass
print(f"{sum(times.values()):.6f}", samples, f"{mc_seconds:.6f}")
PY

if ((quick)); then
  min_time=0.01
  limit=300  # s per command
else
  # Per-benchmark MinTime would override this flag; the benchmarks set none (a few set Iterations instead).
  min_time=2
  limit=1800
fi

# ---- Google Benchmark executables ----------------------------------------------------------------------------
shopt -s nullglob
benches=("$build"/bin/bench_*)
shopt -u nullglob
if ((${#benches[@]} == 0)); then
  printf '%s\t%s\t%s\t%s\n' "bench_* executables" "(none in $build/bin: Google Benchmark missing?)" failed - >>"$rows"
fi
for exe in "${benches[@]}"; do
  [[ -x "$exe" ]] || continue
  name=$(basename "$exe")
  echo "run_suite.sh: $name" >&2
  if timeout --kill-after=10 "$limit" "$exe" --benchmark_format=json --benchmark_min_time="$min_time" \
    >"$work/$name.json" 2>"$work/$name.log"; then
    python3 "$work/bench_rows.py" "$work/$name.json" "$shown_build/bin/$name" "$min_time" >>"$rows" ||
      printf '%s\t%s\t%s\t%s\n' "$name" "(reading $work/$name.json)" failed - >>"$rows"
  else
    printf '%s\t%s\t%s\t%s\n' "$name" "\`$shown_build/bin/$name --benchmark_min_time=$min_time\`" "failed (see $work/$name.log)" - >>"$rows"
  fi
done

# ---- End-to-end scaling of drillsim run -------------------------------------------------------------------------
# A config's cases cannot be selected on the command line (--set changes the base and every case), so each run is
# the whole config. --quick lowers solver.samples where every case's solver takes it (`drillsim check` says so);
# otherwise, and always in a full run, the config runs as it is.
configs=(
  # config | solver.samples with --quick
  "configs/ch4_sdof_stick_slip.toml|1000"
  "configs/ch6_hoisting_drag.toml|2000"
)
have_mpi=0
command -v mpirun >/dev/null && have_mpi=1

wall=""
# run_timed OUT_FOLDER COMMAND...: runs COMMAND --out OUT_FOLDER --force, sets `wall` to its wall time in
# seconds and returns its status.
run_timed() {
  local out=$1
  shift
  local start end status
  start=$(date +%s.%N)
  timeout --kill-after=10 "$limit" "$@" --out "$out" --force </dev/null >"$out.log" 2>&1
  status=$?
  end=$(date +%s.%N)
  wall=$(python3 -c "print(f'{$end - $start:.3f}')")
  return $status
}

for entry in "${configs[@]}"; do
  IFS='|' read -r config quick_samples <<<"$entry"
  study=$(basename "$config" .toml)
  overrides=()
  if ((quick)) && "$drillsim" check "$repo/$config" --set "solver.samples=$quick_samples" >/dev/null 2>&1; then
    overrides=(--set "solver.samples=$quick_samples")
  fi
  declare -A seconds=() walls=() summaries=()
  # tag | mode | threads or ranks; each 2-way run is compared with the 1-way run of its mode.
  variants=("thread1|thread|1" "thread2|thread|2")
  ((have_mpi)) && variants+=("rank1|rank|1" "rank2|rank|2")
  for variant in "${variants[@]}"; do
    IFS='|' read -r tag mode count <<<"$variant"
    out="$work/$study-$tag"
    args=(run "$repo/$config" --quiet "${overrides[@]}")
    if [[ $mode == rank ]]; then
      command=(mpirun --allow-run-as-root --oversubscribe -np "$count" "$drillsim" "${args[@]}" --threads 1)
      shown="mpirun --allow-run-as-root --oversubscribe -np $count $shown_build/bin/drillsim run $config --quiet --threads 1"
      kernel="$study, $count rank(s) x 1 thread"
    else
      command=("$drillsim" "${args[@]}" --threads "$count")
      shown="$shown_build/bin/drillsim run $config --quiet --threads $count"
      kernel="$study, $count thread(s)"
    fi
    shown+="${overrides[*]:+ ${overrides[*]}} --out DIR --force"
    echo "run_suite.sh: $shown" >&2
    if run_timed "$out" "${command[@]}" && [[ -f "$out/summary.json" ]]; then
      # The writers (CSV, HDF5, gnuplot) run once, serially, and can take most of a run, so the scaling is
      # judged on the time spent in the cases (run.json) and the wall time is shown beside it.
      read -r cases mc_samples mc_seconds < <(python3 "$work/run_stats.py" "$out/run.json" "$out/config.resolved.toml" "$wall")
      seconds[$tag]=$cases
      walls[$tag]=$wall
      summaries[$tag]="$out/summary.json"
      rate=$(python3 -c "
cases, wall, samples, mc = $cases, $wall, $mc_samples, $mc_seconds
rate = f'{samples / mc:.4g} MC samples/s ({samples} samples in {mc:.3g} s); ' if samples and mc > 0 else ''
print(f'{rate}cases {cases:.3g} s of {wall:.3g} s wall')")
      speedup="-"
      if [[ $count == 2 && -n ${seconds[${mode}1]:-} ]]; then
        speedup=$(python3 -c "print(f'{${seconds[${mode}1]} / $cases:.2f}x vs 1 $mode (wall: {${walls[${mode}1]} / $wall:.2f}x)')")
        cmp -s "${summaries[${mode}1]}" "$out/summary.json" || speedup+="; summary.json DIFFERS"
      fi
      # One rank must reproduce the single-process run (README: bit-identical for any layout).
      if [[ $tag == rank1 && -n ${summaries[thread1]:-} ]] && ! cmp -s "${summaries[thread1]}" "$out/summary.json"; then
        speedup="summary.json DIFFERS from 1 thread"
      fi
    else
      rate="failed (see $out.log)"
      speedup="-"
    fi
    printf '%s\t%s\t%s\t%s\n' "$kernel" "\`$shown\`" "$rate" "$speedup" >>"$rows"
  done
  unset seconds walls summaries
done
if ((!have_mpi)); then
  printf '%s\t%s\t%s\t%s\n' "rank scaling" "mpirun -np 1 vs -np 2" "not run: mpirun not found" - >>"$rows"
fi

# ---- ch4 Monte Carlo against the numpy peer (bench/peers/ch4_numpy.py) ---------------------------------------
# The same sample-steps (10,000 samples x 20 cycles at dt = 3.1946e-4 s, 1e-3 in the seed's dimensionless time)
# in drillsim on 1 thread and in the straightforward numpy script; the rates are compared only once both give
# the same mean stick ratio (eq 4.40) within 4 combined standard errors. Debian's python3 (python3-numpy), not
# whichever python3 comes first on PATH. Both run the same method: the stick band tested at the step ends only
# (drillsim's solver.stick_line_crossings = false, the peer's --stick-line-crossings off). The shipped config's
# crossings (a Brownian bridge on the noise path's points and the reflection at u = 0, docs/stick-slip.md) are
# not what the peer does (its bridge is on the node values and it has no reflection), and with them on the two
# stick ratios differ by 4.6 standard errors (docs/performance.md, "Issue 15: where each target stands").
peer_python=${DRILLSIM_PEER_PYTHON:-/usr/bin/python3}
if ((quick)); then peer_samples=1000; peer_cycles=4; else peer_samples=10000; peer_cycles=20; fi
peer_step=3.1946e-4
if ! "$peer_python" -c 'import numpy' 2>/dev/null; then
  printf '%s\t%s\t%s\t%s\n' "ch4 MC vs numpy" "$peer_python bench/peers/ch4_numpy.py" "not run: numpy missing (apt-get install python3-numpy)" - >>"$rows"
else
  out="$work/ch4-peer-drillsim"
  peer_args=(--set "solver.samples=$peer_samples" --set "solver.cycles=$peer_cycles" --set "solver.time_step=$peer_step"
    --set solver.stick_line_crossings=false)
  echo "run_suite.sh: ch4 MC at dt = $peer_step s, drillsim 1 thread vs numpy" >&2
  if run_timed "$out" "$drillsim" run "$repo/configs/ch4_sdof_stick_slip.toml" --quiet --case deterministic_mu1 \
    "${peer_args[@]}" --set 'output.writers=["csv"]' --threads 1 &&
    timeout --kill-after=10 "$limit" "$peer_python" "$repo/bench/peers/ch4_numpy.py" --samples "$peer_samples" \
      --cycles "$peer_cycles" --time-step "$peer_step" --stick-line-crossings off >"$work/ch4-peer-numpy.json" 2>"$work/ch4-peer-numpy.log"; then
    python3 - "$out/summary.json" "$out/run.json" "$work/ch4-peer-numpy.json" >>"$rows" <<'PY'
import json, math, sys
summary, run, peer = (json.load(open(p)) for p in sys.argv[1:4])
r = summary["deterministic_mu1"]["mc"]["stick_ratio"]
mc = run["monte_carlo"]["deterministic_mu1"]
numpy_line = peer
steps, samples = numpy_line["steps"], numpy_line["samples"]
ds_ns = 1e9 * mc["wall_time_s"] / (steps * samples)
np_ns = numpy_line["ns_per_sample_step"]
z = (r["mean"] - numpy_line["stick_ratio_mean"]) / math.hypot(r["mean_stderr"], numpy_line["stick_ratio_mean_stderr"])
agree = abs(z) <= 4.0
# Wall-time ratio; on a loaded machine the CPU-time one (numpy's process time, drillsim's 1-thread wall) is fairer.
ratio = f"{np_ns / ds_ns:.2f}x numpy (CPU: {numpy_line['cpu_ns_per_sample_step'] / ds_ns:.2f}x)"
verdict = ratio if agree else f"the stick ratios DIFFER (|z| > 4), so not validated: {ratio}"
print(f"ch4 MC vs numpy, {samples} samples x {steps} steps, 1 thread\t`drillsim run configs/ch4_sdof_stick_slip.toml "
      f"--case deterministic_mu1 --set solver.time_step=3.1946e-4 --set solver.stick_line_crossings=false --threads 1` "
      f"vs `bench/peers/ch4_numpy.py --stick-line-crossings off` (both: the stick band tested at the step ends)\t"
      f"drillsim {ds_ns:.3g} ns/sample-step (Monte Carlo {mc['wall_time_s']:.3g} s), numpy {np_ns:.3g} "
      f"(CPU {numpy_line['cpu_ns_per_sample_step']:.3g}); R = {r['mean']:.5f} +- {r['mean_stderr']:.5f} vs "
      f"{numpy_line['stick_ratio_mean']:.5f} +- {numpy_line['stick_ratio_mean_stderr']:.5f} (z = {z:.2f})\t{verdict}\t"
      f"<= 3 ns: {'**met**' if ds_ns <= 3.0 else f'**missed by {ds_ns / 3.0:.2g}x**'}; >= 8x numpy (CPU): "
      f"{'**met**' if numpy_line['cpu_ns_per_sample_step'] / ds_ns >= 8.0 else '**missed**'}")
PY
  else
    printf '%s\t%s\t%s\t%s\n' "ch4 MC vs numpy" "drillsim run / bench/peers/ch4_numpy.py" "failed (see $out.log, $work/ch4-peer-numpy.log)" - >>"$rows"
  fi
fi

# ---- The table ------------------------------------------------------------------------------------------------
load=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo unknown)
echo "Benchmark suite, $(date -u +%Y-%m-%dT%H:%M:%SZ), $(nproc) cores, load average at the end $load$( ((quick)) && echo ', --quick (figures not meaningful)')"
echo "Build: $build ($(git -C "$repo" rev-parse --short=12 HEAD 2>/dev/null || echo 'no git'))"
echo
echo "| kernel | command | rate | speed-up | target (#15), per core |"
echo "|---|---|---|---|---|"
while IFS=$'\t' read -r kernel command rate speedup target; do
  echo "| $kernel | $command | $rate | $speedup | ${target:--} |"
done <"$rows"
