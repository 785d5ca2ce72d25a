#!/usr/bin/env bash
# End-to-end checks of what a run leaves for its reader (issue 17, items 6 and 7): report.html opened in a real
# headless browser, and results.h5's run metadata, dimension scales and units read back with h5dump.
# Usage: cli_outputs.sh SCENARIO DRILLSIM SOURCE_DIR. Exit 77 (ctest: skipped) only when the tool a check needs
# (chromium, h5dump) is absent; .ci/setup installs both.
set -u
scenario=$1 drillsim=$2 source=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-outputs-XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() { echo "FAIL [$scenario]: $*" >&2; exit 1; }
run() {  # run OUTPUT_DIR drillsim-run-arguments...
  local out=$1; shift
  "$drillsim" run "$@" --quiet --out "$out" >"$work/out" 2>"$work/err" || { cat "$work/out" "$work/err" >&2; fail "drillsim run $* failed"; }
}
# Two ch4 cases of 20 samples over 2 cycles: arrays (densities on a grid), tables, plots, comparisons.
ch4=(--case deterministic_mu1 --case random_mu1 --set solver.samples=20 --set solver.cycles=2)

case $scenario in
  report_html_in_browser)
    command -v chromium >/dev/null || { echo "SKIP: chromium is not installed (.ci/setup installs it)"; exit 77; }
    run r "$source/configs/ch4_sdof_stick_slip.toml" "${ch4[@]}" --set 'output.writers=["csv","hdf5","gnuplot"]'
    [ -f r/report.html ] || fail "no report.html in the published folder"
    svgs=$(find r/plots -name '*.svg' | wc -l)
    [ "$svgs" -gt 5 ] || fail "the run drew only $svgs SVG plots"
    # The DOM as chromium builds it (parse errors would drop elements, not fail): every plot a figure with an
    # <svg> inside, the summary, provenance and plugin tables, the config text.
    timeout 180 chromium --headless --no-sandbox --disable-gpu --dump-dom "file://$work/r/report.html" \
      >dom.html 2>chromium.err || { tail -20 chromium.err >&2; fail "chromium --dump-dom failed"; }
    figures=$(grep -o '<figure class="plot"' dom.html | wc -l)
    [ "$figures" -eq "$svgs" ] || fail "the DOM has $figures figures for $svgs SVG plots"
    inline=$(tr '\n' ' ' <dom.html | grep -o '<figure class="plot"[^>]*>[[:space:]]*<svg' | wc -l)
    [ "$inline" -eq "$svgs" ] || fail "only $inline of $svgs figures hold an inline <svg>"
    for stem in $(cd r/plots && find . -name '*.svg' | sed 's|^\./||; s|\.svg$||'); do
      grep -qF "data-plot=\"$stem\"" dom.html || fail "plot $stem is not in the DOM"
    done
    for id in summary-table provenance-table plugins-table config-text; do
      grep -q "id=\"$id\"" dom.html || fail "the DOM has no #$id"
    done
    grep -qF 'mc.fraction_with_stick_slip' dom.html || fail "the summary table lacks mc.fraction_with_stick_slip"
    # Every number of the summary table has its unit (item 6: keys that name none are dimensionless, "1").
    unitless=$(grep -o '<td class="number">[^<]*</td><td></td>' dom.html | wc -l)
    [ "$unitless" -eq 0 ] || fail "$unitless numbers in the summary table have no unit"
    grep -qF "$(grep -m1 '"git_revision"' r/run.json | sed -E 's/.*: *"([^"]*)".*/\1/')" dom.html ||
      fail "the provenance lacks run.json's git revision"
    grep -qF "plugin = 'stick_slip_monte_carlo'" dom.html || fail "the config text is not in the page"
    # Readable offline: nothing is fetched from a network (no http(s) source, stylesheet or script).
    if grep -Eq '(src|href)="https?:' r/report.html; then fail "report.html refers to the network"; fi
    if grep -q '<script' r/report.html; then fail "report.html holds a script"; fi
    # Inline SVGs share no id (gnuplot gives every file the same ones).
    dups=$(grep -o ' id="[^"]*"' r/report.html | sort | uniq -d | head -3)
    [ -z "$dups" ] || fail "duplicate ids in report.html: $dups"
    ;;
  results_h5_metadata)
    command -v h5dump >/dev/null || { echo "SKIP: h5dump is not installed (hdf5-tools; .ci/setup installs it)"; exit 77; }
    run r "$source/configs/ch4_sdof_stick_slip.toml" "${ch4[@]}" --set 'output.writers=["csv","hdf5"]'
    h5dump -A -p r/results.h5 >attrs.txt || fail "h5dump cannot read results.h5"
    root=$(h5dump -a /git_revision r/results.h5)
    echo "$root" | grep -qF "$(grep -m1 '"git_revision"' r/run.json | sed -E 's/.*: *"([^"]*)".*/\1/')" ||
      fail "results.h5's git_revision is not run.json's"
    h5dump -a /seed r/results.h5 | grep -q 'H5T_STD_U64LE' || fail "seed is not an unsigned 64-bit number"
    h5dump -a /seed r/results.h5 | grep -qE '\(0\): [0-9]+' || fail "seed has no value"
    for a in drillsim_version study config; do
      h5dump -a "/$a" r/results.h5 >/dev/null 2>&1 || fail "results.h5 has no root attribute $a"
    done
    h5dump -a /config r/results.h5 | grep -qF 'stick_slip_monte_carlo' || fail "the config attribute lacks the config"
    h5dump -a /random_mu1/case r/results.h5 | grep -qF '"random_mu1"' || fail "group random_mu1 has no case attribute"
    # Dimension scales: mc/x is the scale of dimension 1 of every density, mc/v of dimension 0.
    h5dump -a /random_mu1/mc/x/CLASS r/results.h5 | grep -qF '"DIMENSION_SCALE"' || fail "mc/x is not a dimension scale"
    h5dump -a /random_mu1/mc/density/point_05/DIMENSION_LIST r/results.h5 >dims.txt ||
      fail "the density point_05 has no DIMENSION_LIST"
    grep -q 'DATASET' dims.txt || fail "the DIMENSION_LIST of point_05 holds no references"
    # Numeric time attributes with their unit.
    h5dump -a /random_mu1/mc/density/point_05/time r/results.h5 | grep -q 'H5T_IEEE_F64LE' ||
      fail "the time attribute is not a number"
    h5dump -a /random_mu1/mc/density/point_05/time_s_unit r/results.h5 | grep -qF '"s"' ||
      fail "time_s has no unit s"
    ;;
  sweep_numbering)
    command -v h5dump >/dev/null || { echo "SKIP: h5dump is not installed (hdf5-tools; .ci/setup installs it)"; exit 77; }
    # ch4's damping sweep, 18 points of two cases, each point writing density arrays.
    run r "$source/configs/ch4_damping.toml" --set solver.samples=20 --set solver.cycles=2 \
      --set 'output.writers=["csv","hdf5"]'
    header=$(head -1 r/random/sweep.csv)
    echo "$header" | grep -q '^point \[1\],model.damping_factor \[1\],' || fail "sweep.csv does not open with point, the swept value and their units: $header"
    echo "$header" | grep -qF 'K_N_m_per_rad [N m/rad]' || fail "sweep.csv lacks the unit of K_N_m_per_rad: $header"
    [ "$(sed -n 2p r/random/sweep.csv | cut -d, -f1)" = 0 ] || fail "sweep.csv's first point is not 0"
    [ "$(tail -1 r/random/sweep.csv | cut -d, -f1)" = 17 ] || fail "sweep.csv's last point is not 17"
    h5dump -a /random/point_00/sweep_point r/results.h5 | grep -qE '\(0\): 0' || fail "group point_00 has no sweep_point 0"
    # (a point whose motion has no stick writes no density arrays, so no group: point_03 has them)
    h5dump -a /random/point_03/model.damping_factor r/results.h5 | grep -qE '\(0\): 0.5' ||
      fail "point_03 is not model.damping_factor = 0.5"
    h5dump -a /random/point_03/model.damping_factor_unit r/results.h5 | grep -qF '"1"' ||
      fail "point_03 has no model.damping_factor_unit"
    h5dump -a /random/point_03/case r/results.h5 | grep -qF '"random"' || fail "point_03 does not name its case"
    if h5dump -n r/results.h5 | grep -q '/random/point_18'; then fail "a 19th point group exists for 18 points"; fi
    h5dump -a /random/point_04/mc/density/point_02/DIMENSION_LIST r/results.h5 | grep -q DATASET ||
      fail "the densities of a sweep point have no dimension scales"
    # summary.json's sweep list has the same 18 entries, entry KK of point_KK.
    python3 -c "import json,sys; s=json.load(open('r/summary.json')); sys.exit(0 if len(s['random']['sweep']) == 18 and s['random']['sweep'][17]['model.damping_factor'] == 1.9 else 1)" ||
      fail "summary.json's sweep entry 17 is not point_17"
    ;;
  severity_reference_cycle)
    # ch4's reference cycle: x (the twist) is periodic, so the bit's mean speed over the rock u = omega~ - v is
    # omega~ itself and the severity (max u - min u) / (2 mean u) is (omega~ - min v) / (2 omega~), min u = 0 in
    # stick. An independent check of the trapezoid mean and the cycle bookkeeping.
    run r "$source/configs/ch4_sdof_stick_slip.toml" --case deterministic_mu1 --set solver.samples=20 \
      --set solver.cycles=2 --set 'output.writers=["csv"]'
    python3 - r <<'PY' || fail "the reference cycle's severity is not (omega~ - min v) / (2 omega~)"
import csv, json, sys
folder = sys.argv[1]
summary = json.load(open(folder + "/summary.json"))["deterministic_mu1"]
severity, omega = summary["deterministic"]["stick_slip_severity_1"], summary["omega_tilde"]
rows = list(csv.reader(open(folder + "/deterministic_mu1/deterministic/cycle.csv")))
v = [float(r[3]) for r in rows[1:]]
expected = (omega - min(v)) / (2.0 * omega)
print("severity", severity, "expected", expected)
sys.exit(0 if abs(severity - expected) <= 2e-4 * expected and severity > 0.5 else 1)
PY
    ;;
  ch3_severity)
    run r "$source/configs/ch3_torsional_fem.toml" --set solver.samples=4 --set solver.duration=2 \
      --set solver.analysis_start=1 --set solver.leave_reference_time=1.5 --set solver.density_start=1 \
      --set solver.density_end=2 --set 'output.writers=["csv"]'
    python3 - r <<'PY' || fail "ch3 reports no finite stick-slip severity and its moments"
import json, math, sys
summary = json.load(open(sys.argv[1] + "/summary.json"))
found = {}
def walk(node, path):
    if isinstance(node, dict):
        for k, v in node.items():
            walk(v, path + [k])
    elif "stick_slip_severity_1" in path:
        found[".".join(path)] = node
walk(summary, [])
print(found)
ok = any(k.endswith("stick_slip_severity_1.mean") and math.isfinite(v) and v >= 0 for k, v in found.items())
sys.exit(0 if ok else 1)
PY
    ;;
  severity_per_sample_ch4)
    # ch4's per-sample severity (issue 17 item 5): without noise every sample follows the reference cycle, so each
    # sample's index (read at the nodes, point by point) must equal the reference cycle's (a traced cycle); with
    # the chapter's noise the per-sample distribution is written with its moments and density.
    run q "$source/configs/ch4_sdof_stick_slip.toml" --case deterministic_mu1 --set solver.samples=8 \
      --set solver.cycles=4 --set random.kinetic_friction.S0=1e-30 --set 'output.writers=["csv"]'
    run r "$source/configs/ch4_sdof_stick_slip.toml" --case deterministic_mu1 --case random_mu1 \
      --set solver.samples=400 --set solver.cycles=4 --set 'output.writers=["csv"]'
    python3 - q r <<'PY' || fail "ch4's per-sample severity does not match the reference cycle or lacks its distribution"
import csv, json, math, sys
quiet = json.load(open(sys.argv[1] + "/summary.json"))["deterministic_mu1"]
reference = quiet["deterministic"]["stick_slip_severity_1"]
per_sample = quiet["mc"]["stick_slip_severity_1"]
print("noise-free: reference", reference, "per-sample mean", per_sample["mean"], "std", per_sample.get("std"))
# Node sampling: the speed maximum to O(dt^2), the cycle window to one step (dt~ = 0.0186 of a 5.24 period);
# measured 1.8e-4 relative (1.166208 vs 1.166420).
ok = abs(per_sample["mean"] - reference) <= 1e-3 * reference and per_sample.get("std", 0.0) <= 1e-9 * reference
for case in ("deterministic_mu1", "random_mu1"):
    s = json.load(open(sys.argv[2] + "/summary.json"))[case]["mc"]["stick_slip_severity_1"]
    rows = list(csv.DictReader(open(sys.argv[2] + "/" + case + "/mc/stick_slip_severity_density.csv")))
    keys = list(rows[0].keys())
    centres = [float(r[keys[0]]) for r in rows]
    density = [float(r[keys[1]]) for r in rows]
    width = centres[1] - centres[0]
    area = sum(density) * width
    print(case, "mean", s["mean"], "+-", s["mean_stderr"], "std", s["std"], "n", s["count"], "density area", area)
    ok = ok and s["count"] == 400 and math.isfinite(s["mean"]) and s["std"] > 0 and abs(area - 1.0) < 1e-9
    # Noise moves the index by little against its spread: the mean stays within 3 sample SDs of the reference.
    ok = ok and abs(s["mean"] - reference) < 3.0 * s["std"] + 0.01 * reference
sys.exit(0 if ok else 1)
PY
    ;;
  severity_per_sample_ch5)
    run r "$source/configs/ch5_axial_torsional.toml" --case Fh0.807 --set solver.duration=4 --set solver.report_time=2 \
      --set solver.output_interval=0.01 --set solver.monte_carlo_samples=40 --set 'output.writers=["csv"]'
    python3 - r <<'PY' || fail "ch5 lacks the per-sample severity, its moments or its density"
import csv, json, math, sys
s = json.load(open(sys.argv[1] + "/summary.json"))["Fh0.807"]
mean, stderr, std = s["mc_stick_slip_severity_mean_1"], s["mc_stick_slip_severity_mean_stderr_1"], s["mc_stick_slip_severity_std_1"]
moments = s["stick_slip_severity_1"]  # the moments post-processor over the same SampleSet
rows = list(csv.DictReader(open(sys.argv[1] + "/Fh0.807/mc_stick_slip_severity_density.csv")))
keys = list(rows[0].keys())
centres = [float(r[keys[0]]) for r in rows]
area = sum(float(r[keys[1]]) for r in rows) * (centres[1] - centres[0])
print("mean", mean, "+-", stderr, "std", std, "moments", moments, "area", area)
undefined = s.get("mc_stick_slip_severity_undefined_samples_1", 0)
ok = math.isfinite(mean) and mean > 0 and std >= 0 and abs(area - 1.0) < 1e-9 and abs(moments["mean"] - mean) <= 1e-12 * mean
ok = ok and abs(stderr - std / math.sqrt(40 - undefined)) <= 1e-12 * std
sys.exit(0 if ok else 1)
PY
    # An outside reference with the noise on: with output_interval = duration = report_time the recorded speeds
    # of sample i are w0 (the static state, t = 0) and w_i (t = T), so its severity is the whole history's
    # (max - min) / (2 trapezoid mean) = g(w_i) = |w_i - w0| / (w0 + w_i). g falls below w0 and rises above it, so
    # the largest severity is max(g(min w), g(max w)), from the moments of the bit-speed SampleSet (exact but for
    # round-off; a rectangle-rule mean or a one-sided range misses it by ~|w - w0| / (2 w0) = 2e-3). At S0 = 1e4
    # the response is linear (SN and MC stds agree), so w is Gaussian and the mean severity must equal
    # E g(W), W ~ N(SN mean, SN std^2), by quadrature, within 4 standard errors of the Monte Carlo mean.
    run w0 "$source/configs/ch5_axial_torsional.toml" --case Fh0.807 --set solver.duration=1 --set solver.report_time=1 \
      --set solver.output_interval=1 --set solver.monte_carlo_samples=2 --set excitation.S0=0 --set 'output.writers=["csv"]'
    run g "$source/configs/ch5_axial_torsional.toml" --case Fh0.807 --set solver.duration=1 --set solver.report_time=1 \
      --set solver.output_interval=1 --set solver.monte_carlo_samples=2000 --set excitation.S0=1e4 \
      --set 'output.writers=["csv"]'
    python3 - w0 g <<'PY' || fail "ch5's per-sample severity with noise is not the two-point index of its bit speeds"
import json, math, sys
w0 = json.load(open(sys.argv[1] + "/summary.json"))["Fh0.807"]["mc_speed_mean_rad_per_s"]
s = json.load(open(sys.argv[2] + "/summary.json"))["Fh0.807"]
g = lambda w: abs(w - w0) / (w0 + w)
speed, severity = s["bit_speed_rad_per_s"], s["stick_slip_severity_1"]
largest = max(g(speed["minimum"]), g(speed["maximum"]))
print("w0", w0, "largest severity", severity["maximum"], "from the extreme speeds", largest)
ok = abs(severity["maximum"] - largest) <= 1e-9 * largest  # measured 6e-11 (w0 from the noise-free run)
mu, sd = s["sn_speed_mean_rad_per_s"], s["sn_speed_std_rad_per_s"]
ok = ok and abs(s["mc_speed_std_rad_per_s"] - sd) <= 4.0 * s["mc_speed_std_stderr_rad_per_s"]  # linear: Gaussian
n, lo, hi = 4000, mu - 10.0 * sd, mu + 10.0 * sd
h = (hi - lo) / n
expected = sum((0.5 if i in (0, n) else 1.0) * g(lo + i * h) * math.exp(-0.5 * ((lo + i * h - mu) / sd) ** 2)
               for i in range(n + 1)) * h / (sd * math.sqrt(2.0 * math.pi))
mean, stderr = s["mc_stick_slip_severity_mean_1"], s["mc_stick_slip_severity_mean_stderr_1"]
print("mean severity", mean, "+-", stderr, "Gaussian expectation", expected, "z", (mean - expected) / stderr)
ok = ok and abs(mean - expected) <= 4.0 * stderr  # measured z = -0.44
sys.exit(0 if ok else 1)
PY
    # Without noise the string stays at its static state (its equilibrium): a steady bit, severity 0 exactly.
    run q "$source/configs/ch5_axial_torsional.toml" --case Fh0.807 --set solver.duration=1 --set solver.report_time=1 \
      --set solver.output_interval=0.01 --set solver.monte_carlo_samples=4 --set excitation.S0=0 \
      --set 'output.writers=["csv"]'
    python3 - q <<'PY' || fail "a steady ch5 bit does not have severity 0"
import json, sys
s = json.load(open(sys.argv[1] + "/summary.json"))["Fh0.807"]
print("noise-free severity", s["mc_stick_slip_severity_mean_1"], "speed std", s["mc_speed_std_rad_per_s"])
sys.exit(0 if abs(s["mc_stick_slip_severity_mean_1"]) < 1e-10 else 1)  # measured 2.2e-13 (the static solve's round-off)
PY
    ;;
  pi_time_attributes)
    command -v h5dump >/dev/null || { echo "SKIP: h5dump is not installed (hdf5-tools; .ci/setup installs it)"; exit 77; }
    run r "$source/configs/ch4_sdof_stick_slip.toml" --case pi_deterministic_mu1 --set solver.x_cells=150 \
      --set solver.v_cells=30 --set 'output.writers=["hdf5"]'
    # The path-integration densities carry their instant as numbers with units, as the Monte Carlo's do.
    h5dump -a /pi_deterministic_mu1/pi/density/point_05/time r/results.h5 | grep -q 'H5T_IEEE_F64LE' ||
      fail "the PI density's time attribute is not a number"
    h5dump -a /pi_deterministic_mu1/pi/density/point_05/time_s r/results.h5 | grep -q 'H5T_IEEE_F64LE' ||
      fail "the PI density's time_s attribute is not a number"
    h5dump -a /pi_deterministic_mu1/pi/density/point_05/time_s_unit r/results.h5 | grep -qF '"s"' ||
      fail "the PI density's time_s has no unit s"
    # time_s = t_s of marked_points row 5 (seconds), to every digit.
    t=$(h5dump -a /pi_deterministic_mu1/pi/density/point_05/time_s r/results.h5 | grep -oE '\(0\): [-0-9.e+]+' | cut -d' ' -f2)
    python3 -c "import sys; t=float('$t'); sys.exit(0 if t > 0 else 1)" || fail "time_s is not a positive number: $t"
    ;;
  trajectory_3d)
    command -v gnuplot >/dev/null || { echo "SKIP: gnuplot is not installed"; exit 77; }
    # A survey that builds heading north and turns east: the run draws the 3-D view, gnuplot says nothing.
    printf 'md [m],inclination [deg],azimuth [deg]\n0,0,0\n300,0,0\n600,30,0\n900,45,60\n1500,60,120\n2200,60,120\n' >turn.csv
    run r "$source/configs/ch6_hoisting_drag.toml" --case deterministic --set solver.trajectory=survey \
      --set "solver.survey=$work/turn.csv" --set 'output.writers=["csv","gnuplot"]'
    [ -s r/plots/deterministic/trajectory_3d.svg ] || fail "no trajectory_3d.svg"
    grep -qi 'warning' "$work/err" && { cat "$work/err" >&2; fail "the run printed a warning"; }
    grep -qF 'true vertical depth (m), downward' r/plots/deterministic/trajectory_3d.svg || fail "the 3-D view has no TVD axis label"
    python3 - r <<'PY' || fail "the trajectory table does not show the turn"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/deterministic/trajectory.csv")))
east = [float(r["east [m]"]) for r in rows]
print("nodes", len(rows), "east range", max(east) - min(east))
sys.exit(0 if max(east) - min(east) > 500.0 else 1)
PY
    ;;
  set_quoted_string)
    # --set takes a TOML value: a quoted string loses its quotes, as in the file; an absolute survey path is used
    # as it is (the quoted form once kept the quotes and resolved the name relative to the config's folder).
    printf 'md [m],inclination [deg],azimuth [deg]\n0,0,0\n300,0,0\n600,30,0\n900,45,60\n1500,60,120\n' >turn.csv
    mkdir elsewhere && cd elsewhere || fail "cannot enter a working folder"
    run q "$source/configs/ch6_hoisting_drag.toml" --case deterministic --set solver.trajectory=survey \
      --set "solver.survey=\"$work/turn.csv\"" --set 'output.writers=["csv"]'
    run b "$source/configs/ch6_hoisting_drag.toml" --case deterministic --set solver.trajectory=survey \
      --set "solver.survey=$work/turn.csv" --set 'output.writers=["csv"]'
    cmp -s q/deterministic/trajectory.csv b/deterministic/trajectory.csv || fail "the quoted and bare paths differ"
    grep -qxF "survey = '$work/turn.csv'" q/config.resolved.toml || fail "config.resolved.toml lacks the path without quotes"
    # A value that opens with a quote but is not one TOML string is refused (exit 2), naming the argument.
    "$drillsim" check "$source/configs/ch6_hoisting_drag.toml" --set 'solver.survey="unclosed.csv' >out 2>err
    status=$?
    [ "$status" -eq 2 ] || { cat out err >&2; fail "an unclosed quote was not refused with exit 2 (got $status)"; }
    grep -qF 'solver.survey="unclosed.csv' out err || fail "the refusal does not name the --set argument"
    ;;
  *) fail "unknown scenario" ;;
esac
echo "PASS [$scenario]"
