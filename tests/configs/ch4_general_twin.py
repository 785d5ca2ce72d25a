#!/usr/bin/python3
"""The shipped chapter-4 config (configs/ch4_sdof_stick_slip.toml, chapter solvers) against its general-solver twin
(configs/benchmarks/ch4_sdof_stick_slip_general.toml, monte_carlo and model_path_integration), from two result folders
of `drillsim run` over all four cases. Usage: ch4_general_twin.py SHIPPED_DIR TWIN_DIR K

Checks (exit 1 on any failure, every failure printed):
  (a) every case and every summary key of the shipped run exists in the twin's, but for KEY_EXCEPTIONS;
  (b) every output file of the shipped run exists in the twin's, each csv table has the shipped table's columns, and
      every dataset of results.h5 (the hdf5 writer: the density maps and the tables) exists, the arrays with their
      shapes;
  (c) the numbers:
      - deterministic: every key that does not depend on the samples (the model's derived quantities, the
        chapter's deterministic cycle deterministic.*, the top-level f0..xi, the steps, pi.leave_*, ...) and the
        tables deterministic/* equal to 1e-9 relative (+1e-12 absolute for a zero);
      - path integration: pi.stick_mass.point_KK, pi.outside.point_KK and the pi/marked_points moments within 1e-6;
      - Monte Carlo: the mean of every sample set (<q>.mean, mc.<q>.mean), the stick mass and the outside fraction per
        marked instant (two-proportion z, pooled) and the marked means of x and x' within K combined standard errors.
        The two solvers draw different random numbers, so these are independent estimates of one value.
Prints per group the largest difference (or |z|) and where, and the [[compare]] results of both, so the same script
gives the full-settings table of docs/stick-slip.md 7.1.
"""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from summary_json import flat  # noqa: E402

CASES = ["deterministic_mu1", "random_mu1", "pi_deterministic_mu1", "pi_random_mu1"]
COMPARES = ["pi_vs_mc_deterministic_mu1", "pi_vs_mc_random_mu1"]
# Shipped keys the twin does not write, each with its reason (docs/path-integration.md 9).
KEY_EXCEPTIONS = {
    "pi.sigma_x_per_node": "the chapter PI writes it for the exact linear kernel only; model_path_integration "
                           "linearises along each mean path (pi.linear = 0), pi.x_kernel_sd_over_node_gap is the "
                           "resolution measure that applies (equal to the chapter's sigma_x_per_node)",
    "pi.sigma_v_per_node": "as pi.sigma_x_per_node",
}
# Shipped keys whose values differ by construction (not compared as numbers), with the reason.
VALUE_EXCEPTIONS = {
    "pi.linear": "1 in the chapter PI (exact linear kernel for Coulomb friction), 0 in the general one (linearised)",
    "mc.bridge_entries": "a count of the Monte Carlo's Brownian-bridge stick entries: a random count without a "
                         "standard error in the summary (reported, not tested)",
    "pi.max_step_error": "round-off (1e-15) in both",
    "pi.max_total_error": "round-off (1e-15) in both",
    "pi.release_window_outflow": "about 5e-44 in both",
}
# The [[compare]] tables' t and t_s differences: monte_carlo's mc/marked_points counts time from t0 (the start on
# the stick line), the chapter's from its cycle search's origin, so the twin's differences are t0 itself (checked:
# the twin's MC t column plus the chapter's t0 equals the shipped one).
SAMPLE_SETS = ["period_s", "mean_period_s", "slip_duration_s", "stick_duration_s", "stick_entry_x", "stick_ratio",
               "stick_slip_severity_1", "static_coefficient"]
DETERMINISTIC_RELATIVE = 1e-9
PI_ABSOLUTE = 1e-6

failures = []


def fail(message):
    failures.append(message)
    print("FAIL:", message)


def number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def read_table(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header = [re.sub(r" \[.*\]$", "", h) for h in rows[0]]
    return header, rows[1:]


def column(path, name):
    header, rows = read_table(path)
    i = header.index(name)
    return [float(r[i]) if r[i] not in ("", "nan") else math.nan for r in rows]


def files(root):
    out = set()
    for folder, _, names in os.walk(root):
        for n in names:
            rel = os.path.relpath(os.path.join(folder, n), root)
            if rel not in ("run.json", "config.resolved.toml", "report.html", "summary.json"):
                out.add(rel)
    return out


def main():
    shipped_dir, twin_dir, k = sys.argv[1], sys.argv[2], float(sys.argv[3])
    shipped = json.load(open(os.path.join(shipped_dir, "summary.json")))
    twin = json.load(open(os.path.join(twin_dir, "summary.json")))
    # (a) cases and keys
    for case in CASES + ["comparisons"]:
        if case not in shipped:
            fail(f"the shipped run has no case {case} (run all four cases)")
        if case not in twin:
            fail(f"the twin has no case {case}")
    if failures:
        return
    a = {case: flat(shipped[case]) for case in CASES + ["comparisons"]}
    b = {case: flat(twin[case]) for case in CASES + ["comparisons"]}
    seen_exceptions = set()
    for case in a:
        if len(a[case]) < 50:
            fail(f"the shipped {case} has only {len(a[case])} keys")
        for key in sorted(set(a[case]) - set(b[case])):
            if key in KEY_EXCEPTIONS:
                seen_exceptions.add(key)
            else:
                fail(f"{case}: key {key} missing in the twin")
    for key in sorted(KEY_EXCEPTIONS):
        print(f"exception (key not in the twin): {key}: {KEY_EXCEPTIONS[key]}"
              + ("" if key in seen_exceptions else " [not missing in this run]"))
    # (b) files and their columns
    fa, fb = files(shipped_dir), files(twin_dir)
    if len(fa) < 30:
        fail(f"the shipped run wrote only {len(fa)} files")
    for rel in sorted(fa - fb):
        fail(f"output file {rel} missing in the twin")
    for rel in sorted(fa & fb):
        if rel.endswith(".csv"):
            ha, hb = read_table(os.path.join(shipped_dir, rel))[0], read_table(os.path.join(twin_dir, rel))[0]
            for name in ha:
                if name not in hb:
                    fail(f"{rel}: column {name} missing in the twin")
    print(f"files: {len(fa)} shipped, {len(fb)} in the twin, {len(fa - fb)} missing")
    # the hdf5 writer's arrays (mc/density/*, mc/stick_line/*, pi/density/*, ...: the maps the compares set on one
    # colour scale) with their shapes, and every table column; the tables' lengths are not compared (the sample sets'
    # automatic histogram bins follow the samples)
    if "results.h5" in fa:
        if shutil.which("h5ls") is None:
            fail("results.h5 written but h5ls (hdf5-tools) is not installed, so its datasets cannot be checked")
        else:
            def datasets(root):
                listing = subprocess.run(["h5ls", "-r", os.path.join(root, "results.h5")], capture_output=True,
                                         text=True, check=True).stdout.splitlines()
                return dict(line.split(None, 1) for line in listing if " Dataset " in line)
            da, db = datasets(shipped_dir), datasets(twin_dir)
            if len(da) < 100:
                fail(f"the shipped results.h5 has only {len(da)} datasets")
            for path in sorted(da):
                if path not in db:
                    fail(f"results.h5: dataset {path} missing in the twin")
                elif not path.startswith("/tables/") and da[path] != db[path]:
                    fail(f"results.h5: dataset {path} is {db[path]} in the twin, {da[path]} shipped")
            print(f"results.h5: {len(da)} datasets shipped, {len(db)} in the twin")
    # (c) numbers
    groups = {}  # group -> (largest value, where)

    def note(group, value, where):
        best = groups.get(group)
        if best is None or (value > best[0]) or math.isnan(value):
            groups[group] = (value, where)

    sample_set = re.compile(r"^(mc\.)?(" + "|".join(SAMPLE_SETS) + r")\.")
    for case in CASES:
        for key, va in a[case].items():
            vb = b[case].get(key)
            if key in VALUE_EXCEPTIONS or vb is None or not number(va):
                continue
            if not number(vb):
                fail(f"{case}: {key} is {vb!r} in the twin, {va!r} shipped")
                continue
            if key.startswith("mc.") or sample_set.search(key) or re.match(r"pi\.(stick_mass|outside)\.", key):
                continue
            if key.startswith("pi.") and key not in ("pi.leave_time", "pi.leave_x", "pi.leave_x_std",
                                                     "pi.marked_interval", "pi.slip_duration", "pi.steps"):
                # the PI's diagnostics: reported as relative differences, not tested but for the noise
                if max(abs(va), abs(vb)) < 1e-9:  # outflows and round-off: relative differences mean nothing
                    note("pi diagnostics below 1e-9 (absolute, reported)", abs(vb - va), f"{case} {key}")
                    continue
                rel = abs(vb - va) / max(abs(va), abs(vb))
                note("pi diagnostics (relative, reported)", rel, f"{case} {key}")
                if key in ("pi.S0", "pi.noise_intensity", "pi.stick_line_crossings", "pi.reflection_drift") and \
                        not rel <= DETERMINISTIC_RELATIVE:
                    fail(f"{case}: {key} {vb!r} against {va!r}")
                continue
            diff = abs(vb - va)
            rel = diff / max(abs(va), abs(vb)) if diff > 0 else 0.0
            note("deterministic keys (relative)", rel, f"{case} {key}")
            if not (rel <= DETERMINISTIC_RELATIVE or diff <= 1e-12):
                fail(f"{case}: {key} {vb!r} against {va!r} (relative {rel:.2e})")
        for table in ["deterministic/cycle.csv", "deterministic/marked_points.csv", "deterministic/bifurcation.csv"]:
            pa, pb = os.path.join(shipped_dir, case, table), os.path.join(twin_dir, case, table)
            if not os.path.exists(pa):
                continue
            ha, ra = read_table(pa)
            hb, rb = read_table(pb)
            if len(ra) != len(rb):
                fail(f"{case}/{table}: {len(rb)} rows, shipped {len(ra)}")
                continue
            for i, name in enumerate(ha):
                j = hb.index(name)
                for x, y in zip(ra, rb):
                    u, w = float(x[i]), float(y[j])
                    rel = abs(u - w) / max(abs(u), abs(w)) if u != w else 0.0
                    note("deterministic tables (relative)", rel, f"{case} {table} {name}")
                    if not (rel <= DETERMINISTIC_RELATIVE or abs(u - w) <= 1e-12):
                        fail(f"{case}/{table} {name}: {w!r} against {u!r}")
        if case.startswith("pi_"):
            for key in sorted(a[case]):
                if re.match(r"pi\.(stick_mass|outside)\.point_\d\d$", key) and key in b[case]:
                    d = abs(b[case][key] - a[case][key])
                    note("pi stick mass and outside (absolute)", d, f"{case} {key}")
                    if not d <= PI_ABSOLUTE:
                        fail(f"{case}: {key} {b[case][key]!r} against {a[case][key]!r} (|d| {d:.2e} > {PI_ABSOLUTE})")
            pa, pb = (os.path.join(d, case, "pi/marked_points.csv") for d in (shipped_dir, twin_dir))
            for name in ["stick_mass", "outside", "mean_x", "std_x", "mean_v", "std_v"]:
                for m, (u, w) in enumerate(zip(column(pa, name), column(pb, name))):
                    d = abs(u - w)
                    note("pi/marked_points (absolute)", d, f"{case} t{m} {name}")
                    if not d <= PI_ABSOLUTE:
                        fail(f"{case} pi/marked_points t{m} {name}: {w!r} against {u!r}")
            continue
        # Monte Carlo: sample-set means and their spreads
        for key in sorted(a[case]):
            m = re.match(r"^(mc\.)?(\w+)\.(mean|std|skewness|kurtosis)$", key)
            if not m or m.group(2) not in SAMPLE_SETS or key + "_stderr" not in a[case]:
                continue
            va, vb = a[case][key], b[case][key]
            se = math.hypot(a[case][key + "_stderr"], b[case][key + "_stderr"])
            z = (vb - va) / se if se > 0 else (0.0 if va == vb else math.inf)
            group = "mc sample-set means (|z|)" if m.group(3) == "mean" else f"mc sample-set {m.group(3)} (|z|, reported)"
            note(group, abs(z), f"{case} {key} {vb:.6g} against {va:.6g} (z {z:+.2f})")
            if m.group(3) == "mean" and not abs(z) <= k:
                fail(f"{case}: {key} {vb:.6g} against {va:.6g}: z {z:+.2f} (k = {k})")
        na, nb = a[case]["mc.samples"], b[case]["mc.samples"]
        for key in sorted(a[case]):
            if not re.match(r"mc\.(stick_mass|outside)\.point_\d\d$", key):
                continue
            pa_, pb_ = a[case][key], b[case][key]
            pooled = (pa_ * na + pb_ * nb) / (na + nb)
            se = math.sqrt(pooled * (1 - pooled) * (1 / na + 1 / nb))
            z = (pb_ - pa_) / se if se > 0 else 0.0
            note("mc stick mass and outside (|z|)", abs(z), f"{case} {key} {pb_:.6g} against {pa_:.6g} (z {z:+.2f})")
            if not abs(z) <= k:
                fail(f"{case}: {key} {pb_:.6g} against {pa_:.6g}: z {z:+.2f} (k = {k})")
        pa, pb = (os.path.join(d, case, "mc/marked_points.csv") for d in (shipped_dir, twin_dir))
        t0 = column(pa, "t")[0]
        for m, (u, w) in enumerate(zip(column(pa, "t"), column(pb, "t"))):
            # monte_carlo marks t0 + m delta with its own cycle search's delta (from rest, its stepper), which is
            # the chapter's to about 4.5e-6 relative: 1.8e-5 at t13 in t = omega_n t_s
            note("mc marked instants, twin t + t0 - shipped t (absolute)", abs(w + t0 - u), f"{case} t{m}")
            if not abs(w + t0 - u) <= 1e-4:
                fail(f"{case} mc/marked_points t{m}: {w!r} + t0 {t0!r} against {u!r}")
        for name in ["mean_x", "mean_v", "std_x", "std_v"]:
            ua, ub = column(pa, name), column(pb, name)
            sa, sb = column(pa, name + "_stderr"), column(pb, name + "_stderr")
            for m in range(len(ua)):
                se = math.hypot(sa[m], sb[m])
                if se < 1e-9 * max(abs(ua[m]), 1e-300):  # no spread (t0 and t1 of mu1 fixed): equal to 1e-6
                    d = abs(ub[m] - ua[m])
                    note("mc marked, no spread (absolute)", d, f"{case} t{m} {name}")
                    if not d <= PI_ABSOLUTE:
                        fail(f"{case} mc/marked_points t{m} {name}: {ub[m]!r} against {ua[m]!r} without spread")
                    continue
                z = (ub[m] - ua[m]) / se
                tested = name.startswith("mean")
                group = "mc marked means x, x' (|z|)" if tested else "mc marked stds x, x' (|z|, reported)"
                note(group, abs(z), f"{case} t{m} {name} (z {z:+.2f})")
                if tested and not abs(z) <= k:
                    fail(f"{case} mc/marked_points t{m} {name}: {ub[m]:.6g} against {ua[m]:.6g}: z {z:+.2f}")
    for key in ["mc.bridge_entries"]:
        for case in ["deterministic_mu1", "random_mu1"]:
            print(f"reported: {case} {key} shipped {a[case].get(key)} twin {b[case].get(key)}")
    for group in sorted(groups):
        value, where = groups[group]
        print(f"largest {group}: {value:.3g} at {where}")
    # the compare tables: both runs' results side by side (reported)
    for name in COMPARES:
        for key in sorted(k_ for k_ in a["comparisons"] if k_.startswith(name + ".")):
            va, vb = a["comparisons"][key], b["comparisons"].get(key)
            if re.search(r"\.(max|max_abs_z_marked_points\.\w+|max_abs_difference_marked_points\.\w+)$", key):
                print(f"compare {key}: shipped {va:.4g} twin {vb:.4g}" if number(va) and number(vb) else
                      f"compare {key}: shipped {va} twin {vb}")


main()
if failures:
    print(f"{len(failures)} failures")
    sys.exit(1)
print("ok: the twin has every case, key and file of the shipped config, and its numbers agree")
