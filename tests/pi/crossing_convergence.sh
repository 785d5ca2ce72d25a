#!/usr/bin/env bash
# The step-convergence study of the stick mass and the slip-duration quantiles behind docs/path-integration.md
# section 6.1 (not part of the suite: about 20 minutes on an idle core; each fine-grid PI run is 1-2 minutes). It runs configs/ch4_sdof_stick_slip.toml
# through the CLI: Monte Carlo at several time steps with and without stick-line crossings (40,000 samples), and
# path integration at substeps 1, 2, 4 on a grid that resolves the shortest sub-step, for the Coulomb law and the
# exponential law (friction.decay = 0.3 s/rad), and prints one line per run:
#   law method step crossings stick_mass(t1..t13) slip_duration_s(p10 p50 p90)
# Usage: tests/pi/crossing_convergence.sh [build/bin/drillsim] [samples]   (MC_ONLY=1: the Monte Carlo rows alone,
# about 5 minutes)
set -euo pipefail
drillsim=${1:-build/bin/drillsim}
samples=${2:-40000}
source_dir=$(cd "$(dirname "$0")/../.." && pwd)
config="$source_dir/configs/ch4_sdof_stick_slip.toml"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# The exponential law (gamma = 0.3 s/rad) replaces the [friction] table of a copy of the config.
python3 - "$config" "$work/exponential.toml" <<'EOF_PY'
import sys
text = open(sys.argv[1]).read()
start = text.index("[friction]")
end = text.index("[random.kinetic_friction]")
text = text[:start] + """[friction]
plugin = "exponential"
static_coefficient = 0.3
coulomb_coefficient = 0.21
decay = 0.3
stick_tolerance = 0.0590051

""" + text[end:]
open(sys.argv[2], "w").write(text)
EOF_PY
quantiles=(--set post.q.plugin=percentiles --set 'post.q.levels=[0.1,0.5,0.9]'
           --set 'post.q.quantities=["slip_duration_s"]')

# The grid that resolves a quarter of the marked interval (sigma_x = 4.5e-4 of a 0.079 step): x nodes at most
# 5.4e-4 apart over the slip stage's x range, v nodes at most 2.7e-3 apart.
fine_grid=(--set solver.x_min=1.7 --set solver.x_max=2.8 --set solver.x_cells=700
           --set solver.v_min=-0.8 --set solver.v_max=0.45 --set solver.v_cells=160)

report() {  # law method step crossings results-folder case
  python3 - "$@" <<'EOF'
import json, sys
law, method, step, crossings, folder, case = sys.argv[1:7]
summary = json.load(open(folder + "/summary.json"))[case]
prefix = "pi" if method == "pi" else "mc"
mass = [summary[prefix]["stick_mass"]["point_%02d" % k] for k in range(1, 14)]
quantiles = ""
if method == "mc":
    q = summary.get("slip_duration_s", {})
    if isinstance(q, dict):
        quantiles = " ".join("%.5f" % q.get(k, float("nan")) for k in ("p10", "p50", "p90"))
print(law, method, step, crossings, " ".join("%.4f" % m for m in mass), quantiles)
EOF
}

for law in coulomb exponential; do
  law_config=$config
  [[ $law == exponential ]] && law_config=$work/exponential.toml
  for crossings in false true; do
    for step in 0.006 0.003 0.0015 0.0003; do
      out="$work/mc-$law-$crossings-$step"
      "$drillsim" run "$law_config" --case deterministic_mu1 --set solver.samples="$samples" \
        --set solver.duration=1.6 --set solver.time_step="$step" --set solver.stick_line_crossings="$crossings" \
        "${quantiles[@]}" \
        --out "$out" >/dev/null 2>&1 || { echo "$law mc $step $crossings FAILED"; continue; }
      report "$law" mc "$step" "$crossings" "$out" deterministic_mu1
    done
    [[ ${MC_ONLY:-0} == 1 ]] && continue
    for substeps in 1 2 4; do
      out="$work/pi-$law-$crossings-$substeps"
      "$drillsim" run "$law_config" --case pi_deterministic_mu1 --set solver.substeps="$substeps" \
        --set solver.stick_line_crossings="$crossings" "${fine_grid[@]}" \
        --out "$out" >/dev/null 2>&1 || { echo "$law pi $substeps $crossings FAILED"; continue; }
      report "$law" pi "substeps=$substeps" "$crossings" "$out" pi_deterministic_mu1
    done
  done
done
