#!/usr/bin/env bash
# monte_carlo's event_statistics (engines/model/event_statistics.hpp) on seed chapter 4's base case,
# configs/benchmarks/ch4_sdof_stick_slip_composed.toml, against the chapter solver stick_slip_monte_carlo on
# configs/ch4_sdof_stick_slip.toml: the same case (deterministic mu1), both over two deterministic stick-slip periods
# at the shipped 1.5 ms step with their stick-line crossings. Usage: event_statistics_monte_carlo.sh DRILLSIM SOURCE_DIR
#   1. the key set: every summary key of the chapter's event statistics (period_s.*, mean_period_s.*,
#      slip_duration_s.*, stick_duration_s.*, stick_entry_x.*, stick_ratio.*, stick_slip_severity_1.* from
#      [post.moments]; mc.samples, mc.fraction_*, mc.event_limit_hits, mc.log_overflow_samples, mc.<quantity>.*,
#      mc.outside.point_KK) and every mc/<quantity>_density.csv of the chapter's run is in the composed run's, and no
#      other key of those families;
#   2. the means of stick_duration_s and stick_entry_x agree within k = 3.5 combined standard errors at 200 samples
#      each (two tests: a family-wise false alarm below 2 x 4.7e-4 = 0.1 % if both estimate the same value). The
#      combined SE there is about 0.0041 s and 0.0051 on means of 0.46 s and 2.02 (measured: z +1.86 and -1.86, one
#      deviation seen twice: with mu1 fixed the stick lasts while x climbs to its leave point): a
#      stick duration counted in steps (x 667) or an x in rad (x 2 pi) is off by thousands of SE, a stick duration that
#      starts at the leave (the slip phase's 1.2 s added) by hundreds;
#   3. event_statistics without contact_model = "stick_slip" is refused (check exits 2 naming the key).
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
samples=200
run "$source/configs/ch4_sdof_stick_slip.toml" chapter --case deterministic_mu1 --set solver.samples=$samples \
  --set solver.cycles=2 --set 'output.writers=["csv"]'
# Two periods of the deterministic cycle (1.673 s each) after t0, 2231 steps, as the chapter's cycles = 2.
run "$source/configs/benchmarks/ch4_sdof_stick_slip_composed.toml" general --case deterministic_mu1 \
  --set solver.samples=$samples --set solver.duration=3.3465 --set solver.leave_stick_search_duration=40 \
  --set 'output.writers=["csv"]'
/usr/bin/python3 - chapter general deterministic_mu1 3.5 "$source/tests/support" <<'PY' || fail "the event statistics differ from the chapter's"
import json, math, os, re, sys
chapter, general, case, k = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
sys.path.insert(0, sys.argv[5])
from summary_json import flat
def load(folder):
    for root, _, files in os.walk(folder):
        if "summary.json" in files:
            return flat(json.load(open(os.path.join(root, "summary.json")))[case]), root
    sys.exit(f"no summary.json under {folder}")
quantities = ["period_s", "mean_period_s", "slip_duration_s", "stick_duration_s", "stick_entry_x", "stick_ratio",
              "stick_slip_severity_1"]
family = re.compile(r"^(mc\.)?(" + "|".join(quantities) + r")\.|^mc\.(samples|fraction_with_stick_slip|"
                    r"fraction_never_stuck|event_limit_hits|log_overflow_samples)$|^mc\.outside\.point_\d\d$")
a, a_root = load(chapter)
b, b_root = load(general)
ka = {key for key in a if family.search(key)}
kb = {key for key in b if family.search(key)}
ok = True
if len(ka) < 7 * 8 + 7 * 4 + 5 + 14:
    print(f"FAIL: the chapter's run has only {len(ka)} keys of these families"); ok = False
if ka != kb:
    print("FAIL: key sets differ; chapter only:", sorted(ka - kb)[:20], "general only:", sorted(kb - ka)[:20]); ok = False
def densities(root):
    out = set()
    for folder, _, files in os.walk(root):
        out |= {os.path.relpath(os.path.join(folder, f), root) for f in files if re.search(r"mc/\w+_density\.csv$", os.path.join(folder, f))}
    return out
da, db = densities(a_root), densities(b_root)
if len(da) != 7 or da != db:
    print("FAIL: density files differ:", sorted(da), sorted(db)); ok = False
for q in ["stick_duration_s", "stick_entry_x"]:
    ma, mb = a[f"mc.{q}.mean"], b[f"mc.{q}.mean"]
    se = math.hypot(a[f"mc.{q}.mean_stderr"], b[f"mc.{q}.mean_stderr"])
    z = (mb - ma) / se
    print(f"{q}: chapter {ma:.6g} general {mb:.6g} combined SE {se:.3g} z {z:+.2f}")
    if not abs(z) <= k:
        print(f"FAIL: {q} differs by {z:+.2f} combined SE (k = {k})"); ok = False
sys.exit(0 if ok else 1)
PY
echo "ok: event statistics"
refused "$source/configs/benchmarks/ch4_sdof_stick_slip_composed.toml" "event_statistics" \
  --set solver.contact_model=slip_only --set solver.initial_state=rest --set solver.stick_line_crossings=false
echo "ok: refused without stick_slip"
