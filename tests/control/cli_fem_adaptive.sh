#!/usr/bin/env bash
# Adaptive stopping in torsional_monte_carlo (docs/control.md section 6), on one cell of the FEM regime map
# (tests/control/fem_adaptive.toml: random mu1, the seed's white-noise bit torque):
# 1. a run that stops adaptively at n samples equals the fixed run of n samples bit for bit (every summary value
#    but the adaptive.* ones), for 1 thread and for 2 threads with another block size;
# 2. at the stop the watched standard error is at or below its target, and one batch earlier it was not (the
#    run stopped at the first batch that met it, no later);
# 3. a target that max_samples cannot reach gives adaptive.converged = 0 and a warning, never silence;
# 4. check refuses an unknown quantity, naming the valid ones.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
config="$here/fem_adaptive.toml"
target=0.004
adaptive=(--set solver.samples=10 --set solver.batch_samples=5 --set solver.max_samples=200
  --set 'solver.adaptive_quantities=["stick_fraction"]' --set "solver.target_standard_error=[$target]")
"$drillsim" run "$config" --out a1 --quiet --threads 1 "${adaptive[@]}" >/dev/null 2>a1.err || fail "adaptive run: $(cat a1.err)"
"$drillsim" run "$config" --out a2 --quiet --threads 2 --sample-block 3 "${adaptive[@]}" >/dev/null 2>a2.err ||
  fail "adaptive run, 2 threads: $(cat a2.err)"
n=$(value a1/summary.json adaptive.samples)
[ "$(value a1/summary.json adaptive.converged)" = "1.0" ] || [ "$(value a1/summary.json adaptive.converged)" = "1" ] ||
  fail "the adaptive run did not converge"
/usr/bin/python3 - "$n" <<'PY' || fail "the adaptive run stopped at the first batch (n = $n): the test would not see batching"
import sys; n = int(float(sys.argv[1])); sys.exit(0 if 10 < n < 200 else 1)
PY
"$drillsim" run "$config" --out f --quiet --threads 2 --set solver.samples="${n%.*}" >/dev/null 2>f.err ||
  fail "fixed run: $(cat f.err)"
/usr/bin/python3 - a1/summary.json a2/summary.json f/summary.json "$target" <<'PY' || fail "adaptive and fixed runs differ"
import json, sys, math
def flat(d, p=""):
    out = {}
    for k, v in d.items():
        key = p + k
        if isinstance(v, dict): out.update(flat(v, key + "."))
        else: out[key] = v
    return out
def load(path):
    s = flat(json.load(open(path))["base"])
    return {k: v for k, v in s.items() if not k.startswith("adaptive.")}, s
a1, full = load(sys.argv[1]); a2, _ = load(sys.argv[2]); f, _ = load(sys.argv[3])
target = float(sys.argv[4])
bad = [k for k in set(a1) | set(f) if a1.get(k) != f.get(k) and not k.startswith("timing")]
bad += [k for k in set(a1) | set(a2) if a1.get(k) != a2.get(k) and not k.startswith("timing")]
if bad: sys.exit("differ: " + ", ".join(sorted(set(bad))[:10]))
se = full["adaptive.stick_fraction.standard_error"]
if not se <= target: sys.exit(f"stopping SE {se} above the target {target}")
if f["stick_fraction_stderr"] != se: sys.exit(f"adaptive SE {se} is not the summary's {f['stick_fraction_stderr']}")
print("n =", full["adaptive.samples"], "SE =", se)
PY
# One batch earlier the target was not met (the stop is the first batch that meets it).
prev=$(( ${n%.*} - 5 ))
"$drillsim" run "$config" --out p --quiet --set solver.samples=$prev >/dev/null 2>p.err || fail "run of $prev: $(cat p.err)"
awk -v s="$(value p/summary.json stick_fraction_stderr)" -v t=$target 'BEGIN { exit !(s > t) }' ||
  fail "at $prev samples the SE $(value p/summary.json stick_fraction_stderr) already met $target: the run stopped late"
# An unreachable target: max_samples stops the run, converged = 0, and it warns.
"$drillsim" run "$config" --out u --quiet --set solver.samples=10 --set solver.batch_samples=10 \
  --set solver.max_samples=20 --set 'solver.adaptive_quantities=["stick_fraction"]' \
  --set "solver.target_standard_error=[1e-9]" >/dev/null 2>u.err || fail "unreachable-target run: $(cat u.err)"
c=$(value u/summary.json adaptive.converged)
[ "$c" = "0.0" ] || [ "$c" = "0" ] || fail "adaptive.converged = $c at max_samples"
[ "$(value u/summary.json samples)" = "20.0" ] || [ "$(value u/summary.json samples)" = "20" ] || fail "max_samples not run"
grep -qi "max_samples" u.err u/summary.json || fail "no warning when max_samples stopped the run"
# An unknown quantity is refused with the valid names.
"$drillsim" check "$config" --set 'solver.adaptive_quantities=["stick_fractoin"]' --set "solver.target_standard_error=[0.01]" \
  >out 2>err
[ $? -eq 2 ] || fail "check accepted an unknown adaptive quantity"
grep -q "stick_fraction" err || fail "the refusal does not name the valid quantity: $(cat err)"
echo ok
