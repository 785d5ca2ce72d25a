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
    for a in drillsim_version study config start_time_utc; do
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
    run r "$source/configs/ch3_sweep_gamma.toml" --set solver.samples=4 --set solver.duration=2 \
      --set solver.analysis_start=1 --set solver.leave_reference_time=1.5 --set solver.density_start=1 \
      --set solver.density_end=2 --set 'output.writers=["csv","hdf5"]'
    head -1 r/sweep.csv | grep -q '^point \[1\],friction.decay \[' || fail "sweep.csv does not start with point [1], friction.decay: $(head -1 r/sweep.csv)"
    if head -1 r/sweep.csv | grep -q '\[\]'; then fail "sweep.csv has columns without a unit: $(head -1 r/sweep.csv)"; fi
    [ "$(sed -n 2p r/sweep.csv | cut -d, -f1)" = 0 ] || fail "sweep.csv's first point is not 0"
    h5dump -a /point_00/sweep_point r/results.h5 | grep -qE '\(0\): 0' || fail "group point_00 has no sweep_point 0"
    h5dump -a /point_07/friction.decay r/results.h5 | grep -qE '\(0\): 5' || fail "point_07 is not friction.decay = 5"
    h5dump -a /point_07/friction.decay_unit r/results.h5 >/dev/null || fail "point_07 has no friction.decay_unit"
    if h5dump -n r/results.h5 | grep -q 'point_08'; then fail "a ninth point group exists for eight points"; fi
    h5dump -a /point_03/density/time/CLASS r/results.h5 | grep -qF '"DIMENSION_SCALE"' ||
      fail "density/time is not a dimension scale"
    ;;
  *) fail "unknown scenario" ;;
esac
echo "PASS [$scenario]"
