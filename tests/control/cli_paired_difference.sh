#!/usr/bin/env bash
# Paired standard errors of difference maps (host/src/sweep_outputs.cpp, docs/control.md section 8): with
# sample_table = true every cell's `..._stderr` is the standard error of the per-sample differences, computed here
# by hand from the two cases' samples.csv; without it, the independent bound sqrt(se_a^2 + se_b^2) from sweep.csv,
# and `..._stderr_paired` says which (1 / 0).
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
config="$here/paired_difference.toml"
"$drillsim" run "$config" --out p --quiet >/dev/null 2>err || fail "paired run: $(cat err)"
"$drillsim" run "$config" --out b --quiet --set solver.sample_table=false >/dev/null 2>err || fail "bound run: $(cat err)"
/usr/bin/python3 - <<'PY' || fail "paired standard errors"
import csv, sys
import h5py, numpy as np
def rows(path):
    with open(path) as f:
        r = csv.reader(f)
        head = [h.split(" [")[0] for h in next(r)]
        return [dict(zip(head, map(float, line))) for line in r]
group = "differences/high_minus_low/sweep_map/"
for run, paired in (("p", True), ("b", False)):
    h5 = h5py.File(f"{run}/results.h5")
    xs, ys = np.array(h5[group + "model.top_speed"]), np.array(h5[group + "model.weight_on_bit"])
    for q in ("stick_slip.probability", "stick_slip.stick_ratio"):
        se, flag = np.array(h5[group + q + "_stderr"]), np.array(h5[group + q + "_stderr_paired"])
        if not (flag == (1.0 if paired else 0.0)).all(): sys.exit(f"{run} {q}: flags {flag}")
        for iy, y in enumerate(ys):
            for ix, x in enumerate(xs):
                if paired:
                    cell = lambda case: [r[q] for r in rows(f"{run}/{case}/samples.csv")
                                         if r["model.top_speed"] == x and r["model.weight_on_bit"] == y]
                    a, b = np.array(cell("high")), np.array(cell("low"))
                    assert np.isfinite(a).all() and np.isfinite(b).all() and len(a) == len(b) == 30
                    expected = np.std(a - b, ddof=1) / np.sqrt(len(a))
                else:
                    def se_of(case):
                        return [r[q + "_stderr"] for r in rows(f"{run}/{case}/sweep.csv")
                                if r["model.top_speed"] == x and r["model.weight_on_bit"] == y][0]
                    expected = np.hypot(se_of("high"), se_of("low"))
                if not abs(se[iy, ix] - expected) <= 1e-12 * max(1.0, expected):
                    sys.exit(f"{run} {q} at ({x}, {y}): {se[iy, ix]} against {expected}")
    print(run, "ok")
PY
echo ok
