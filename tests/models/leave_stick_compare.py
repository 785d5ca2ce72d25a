#!/usr/bin/env python3
# leave_stick_compare.py CHAPTER_DIR GENERAL_SUMMARY CASE K [verbose]: the marked-instant statistics of monte_carlo
# (initial_state = leave_stick; case CASE of GENERAL_SUMMARY) against stick_slip_monte_carlo's mc/marked_points (its
# csv in CHAPTER_DIR), in the chapter's dimensionless units x = phi / 2 pi, x' = phi' / (2 pi omega_n), within K
# combined standard errors at every instant. Statistics without spread in both (all samples stuck at t0, t1 with a
# deterministic mu1) must agree to 1e-6 instead.
import csv
import json
import math
import sys

chapter, general, case, k = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4])
c = json.load(open(chapter + "/summary.json"))["base"]
g = json.load(open(general))[case]
wn = c["omega_n_rad_s"]
rows = list(csv.reader(open(chapter + "/mc/marked_points.csv")))
head = [h.split(" ")[0] for h in rows[0]]
worst, bad = 0.0, []
for r in rows[1:15]:
    row = dict(zip(head, map(float, r)))
    i = int(row["index"])
    m = g["marked"]["point_%02d" % i]
    b = m["bit_rotation"]
    pairs = {
        "stick_mass": (g["mc"]["stick_mass"]["point_%02d" % i], m["stick_mass_stderr"], 1.0),
        "mean_x": (b["mean_rad"], b["mean_rad_stderr"], 2 * math.pi),
        "std_x": (b["std_rad"], b["std_rad_stderr"], 2 * math.pi),
        "mean_v": (b["rate_mean_rad_per_s"], b["rate_mean_rad_per_s_stderr"], 2 * math.pi * wn),
        "std_v": (b["rate_std_rad_per_s"], b["rate_std_rad_per_s_stderr"], 2 * math.pi * wn),
    }
    for name, (value, se, scale) in pairs.items():
        a, sa = value / scale, se / scale
        ref, sr = row[name], row[name + "_stderr"]
        combined = math.hypot(sa, sr)
        d = abs(a - ref)
        # Both exact (every sample in stick at t0, t1: zero spread): equal to round-off of the start.
        z = d / combined if combined > 1e-9 * max(1.0, abs(ref)) else (0.0 if d <= 1e-6 * max(1.0, abs(ref)) else float("inf"))
        worst = max(worst, z)
        if z > k:
            bad.append("point_%02d %s: %.6g +- %.2g vs the chapter's %.6g +- %.2g (z = %.2f)" % (i, name, a, sa, ref, sr, z))
        if len(sys.argv) > 5: print("point_%02d %-10s %.6g +- %.2g  chapter %.6g +- %.2g  z=%.2f" % (i, name, a, sa, ref, sr, z))
print("largest z over 14 instants x 5 statistics: %.2f (k = %g)" % (worst, k))
if bad:
    print("\n".join(bad))
    sys.exit(1)
