#!/usr/bin/env bash
# monte_carlo's random friction coefficients, adaptive stopping and linear check (docs/control.md sections 5-7):
# 1. [static_friction] / [kinetic_friction] with zero spread give the fixed law's results bit for bit (coulomb),
#    or to rounding (exponential, whose mu_c is replaced through the law's affine form); with a spread the drawn
#    coefficients have the distribution's mean and variance within 4 standard errors; check refuses a random
#    coefficient the law has not (exponential without decay) and one that is not dimensionless.
# 2. Adaptive stopping: bit-identical for 1 and 2 threads; a target it cannot meet stops at max_samples with
#    adaptive.converged = 0 and a warning.
# 3. Linear check: the single-DOF damping ratio against the closed form (c + W r mu'(Omega)) / (2 sqrt(K J)) and its
#    sign change against Omega* = ln(gamma (mu_s - mu_c) W r / c) / gamma; then the Monte Carlo onset of stick-slip
#    over a speed sweep against the linear onset, on the single-DOF model and on the two-inertia pendulum with a
#    controller.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
# Every key of the first summary's case `base` except random_friction.* and adaptive.*: equal in the second (bits).
same() { /usr/bin/python3 - "$1" "$2" "${3:-0}" <<'EOF'
import json, sys
def flat(d, p=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict): out.update(flat(v, p + k + "."))
        else: out[p + k] = v
    return out
a = flat(json.load(open(sys.argv[1]))["base"]); b = flat(json.load(open(sys.argv[2]))["base"])
tol = float(sys.argv[3]); bad = []
for k, v in a.items():
    if k.startswith("random_friction.") or k.startswith("adaptive."): continue
    if k not in b: bad.append(k + " missing"); continue
    w = b[k]
    if isinstance(v, float) and isinstance(w, float) and tol > 0:
        if abs(v - w) > tol * max(1.0, abs(v)): bad.append("%s %r %r" % (k, v, w))
    elif v != w: bad.append("%s %r %r" % (k, v, w))
if bad: print("\n".join(bad[:10])); sys.exit(1)
EOF
}
equals() { /usr/bin/python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) == float(sys.argv[2]) else 1)" "$1" "$2"; }
random_table() {  # role plugin key=value ...
  echo "[$1]"
  echo "plugin = \"$2\""
  shift 2
  for kv in "$@"; do echo "${kv%%=*} = ${kv#*=}"; done
  echo 'unit = "1"'
}

# 1. Degenerate and spread random friction on the pendulum at omega~ = 0.1 with white noise in slip.
short=(--set model.top_speed=1.96684 --set excitation.S0=4592 --set solver.samples=8 --set solver.duration=20
  --set solver.statistics_start=5)
cp "$here/pendulum_speed.toml" fixed.toml
{ cat "$here/pendulum_speed.toml"; random_table static_friction gaussian mean=0.3 std=0.0
  random_table kinetic_friction gaussian mean=0.21 std=0.0; } >degenerate.toml
"$drillsim" run fixed.toml --out f --quiet "${short[@]}" >/dev/null || fail "fixed-friction run"
"$drillsim" run degenerate.toml --out d --quiet "${short[@]}" >/dev/null || fail "zero-spread run"
same f/summary.json d/summary.json || fail "zero-spread random friction differs from the fixed law (coulomb)"
# A kinetic coefficient other than the law's (the shift path): the law written with it, to rounding (1e-9 relative).
sed 's/^kinetic_coefficient = 0.21$/kinetic_coefficient = 0.18/' fixed.toml >fixed18.toml
{ cat fixed.toml; random_table kinetic_friction gaussian mean=0.18 std=0.0; } >shift18.toml
"$drillsim" run fixed18.toml --out f18 --quiet "${short[@]}" >/dev/null || fail "mu2 = 0.18 run"
"$drillsim" run shift18.toml --out s18 --quiet "${short[@]}" >/dev/null || fail "random mu2 = 0.18 run"
same f18/summary.json s18/summary.json 1e-9 || fail "a kinetic coefficient drawn as 0.18 differs from the law's 0.18"
# The exponential law's mu_c through its affine form: the same to rounding (1e-9 relative).
exp_law='s/^plugin = "coulomb"$/plugin = "exponential"/; s/^kinetic_coefficient = 0.21$/coulomb_coefficient = 0.21\ndecay = 3.0/'
sed "$exp_law" fixed.toml | sed 's/^coulomb_coefficient = 0.21$/coulomb_coefficient = 0.18/' >exp18.toml
{ sed "$exp_law" fixed.toml; random_table kinetic_friction gaussian mean=0.18 std=0.0
  random_table static_friction gaussian mean=0.3 std=0.0; } >exp_shift18.toml
"$drillsim" run exp18.toml --out e18 --quiet "${short[@]}" >/dev/null || fail "exponential mu_c = 0.18 run"
"$drillsim" run exp_shift18.toml --out es18 --quiet "${short[@]}" >/dev/null || fail "exponential random mu_c run"
same e18/summary.json es18/summary.json 1e-9 || fail "exponential law: random mu_c = 0.18 differs from mu_c = 0.18"
# A spread: uniform mu_s on [0.25, 0.35] and mu_k on [0.15, 0.20], 4000 samples (0.2 s each: the draws only).
{ cat fixed.toml; random_table static_friction uniform lower=0.25 upper=0.35
  random_table kinetic_friction uniform lower=0.15 upper=0.20; } >spread.toml
"$drillsim" run spread.toml --out sp --quiet --set solver.samples=4000 --set solver.duration=0.2 \
  --set solver.statistics_start=0.1 --set solver.record_every=1 >/dev/null || fail "spread run"
for spec in "static_coefficient 0.25 0.35" "kinetic_coefficient 0.15 0.20"; do
  set -- $spec
  m=$(value sp/summary.json "random_friction.$1")
  ms=$(value sp/summary.json "random_friction.$1_stderr")
  v=$(value sp/summary.json "random_friction.$1_variance")
  vs=$(value sp/summary.json "random_friction.$1_variance_stderr")
  /usr/bin/python3 -c "import sys; lo,hi,m,ms,v,vs=map(float,sys.argv[1:]); mean=(lo+hi)/2; var=(hi-lo)**2/12
sys.exit(0 if abs(m-mean) <= 4*ms and abs(v-var) <= 4*vs and ms > 0 and vs > 0 else 1)" "$2" "$3" "$m" "$ms" "$v" "$vs" ||
    fail "$1: mean $m +- $ms, variance $v +- $vs against the uniform law on [$2, $3]"
done
# check refuses a kinetic coefficient the law has not, and a coefficient with a unit.
{ sed "$exp_law" fixed.toml | sed 's/^decay = 3.0$/decay = 0.0/'; random_table kinetic_friction gaussian mean=0.2 std=0.01; } >nodecay.toml
"$drillsim" check nodecay.toml >out 2>err
[ $? -eq 2 ] || fail "check accepted a random kinetic coefficient on a law without one (exit 2 expected)"
grep -q "no kinetic coefficient" err || fail "no message for a law without a kinetic coefficient: $(cat err)"
# Its static coefficient stays random-able: the law follows the request's mu_s everywhere (phi = 1).
{ sed "$exp_law" fixed.toml | sed 's/^decay = 3.0$/decay = 0.0/'; random_table static_friction gaussian mean=0.3 std=0.01; } >nodecay_static.toml
"$drillsim" run nodecay_static.toml --out nd --quiet "${short[@]}" >/dev/null 2>err ||
  fail "a random static coefficient on a law without decay did not run: $(cat err)"
{ cat fixed.toml; echo '[static_friction]'; echo 'plugin = "gaussian"'; echo 'mean = 0.3'; echo 'std = 0.01'
  echo 'unit = "N m"'; } >unit.toml
"$drillsim" check unit.toml >out 2>err
[ $? -eq 2 ] || fail "check accepted a friction coefficient with a unit"
grep -q "dimensionless" err || fail "no message for a unit on a coefficient: $(cat err)"

# 2. Adaptive stopping: the stick ratio's standard error, batches of 10 up to 60 samples.
adaptive=(--set 'solver.adaptive_quantities=["stick_ratio"]' --set solver.samples=10 --set solver.batch_samples=10
  --set solver.max_samples=60)
"$drillsim" run spread.toml --out a1 --quiet --threads 1 "${short[@]:0:4}" --set solver.duration=20 \
  --set solver.statistics_start=5 "${adaptive[@]}" --set 'solver.target_standard_error=[0.02]' >/dev/null ||
  fail "adaptive run, 1 thread"
"$drillsim" run spread.toml --out a2 --quiet --threads 2 "${short[@]:0:4}" --set solver.duration=20 \
  --set solver.statistics_start=5 "${adaptive[@]}" --set 'solver.target_standard_error=[0.02]' >/dev/null ||
  fail "adaptive run, 2 threads"
same a1/summary.json a2/summary.json || fail "adaptive stopping differs between 1 and 2 threads"
equals "$(value a1/summary.json adaptive.converged)" 1 || fail "adaptive target 0.02 not met in 60 samples"
n=$(value a1/summary.json samples)
equals "$n" "$(value a1/summary.json adaptive.samples)" || fail "samples $n is not adaptive.samples"
"$drillsim" run spread.toml --out a3 "${short[@]:0:4}" --set solver.duration=20 --set solver.statistics_start=5 \
  "${adaptive[@]}" --set 'solver.target_standard_error=[1e-9]' >out 2>&1 || fail "adaptive run, target not met"
equals "$(value a3/summary.json adaptive.converged)" 0 || fail "an unmet target is not flagged"
equals "$(value a3/summary.json samples)" 60 || fail "an unmet target did not run max_samples"
grep -q "max_samples" out || fail "no warning when max_samples stopped the run: $(cat out)"

# 3. Linear check, single DOF, exponential law (gamma = 3 s/rad): closed form at two speeds, and the onset.
for speed in 1.0 2.5; do
  "$drillsim" run "$here/onset_sdof.toml" --out "l$speed" --quiet --set solver.samples=2 --set solver.duration=1 \
    --set solver.statistics_start=0.5 --set model.top_speed="$speed" >/dev/null || fail "linear check at $speed"
  zeta=$(value "l$speed/summary.json" linear_check.damping_ratio)
  /usr/bin/python3 -c "import math,sys; O=float(sys.argv[1]); z=float(sys.argv[2])
J=137.689; K=1349.2; c=148.6889; Wr=2.0e5*0.22; g=3.0; dmu=0.3-0.21
slope=-g*dmu*math.exp(-g*O)              # d mu / du of eq 3.8 at u = Omega
exact=(c+Wr*slope)/(2*math.sqrt(K*J))    # J x'' + (c + W r mu') x' + K x = 0
sys.exit(0 if abs(z-exact) <= 1e-9*abs(exact) else 1)" "$speed" "$zeta" || fail "damping ratio $zeta at $speed rad/s"
done
onset=$(value l1.0/summary.json linear_check.onset_speed_rad_s)
within() { /usr/bin/python3 -c "import sys; a,b,t=map(float,sys.argv[1:]); sys.exit(0 if abs(a-b) <= t else 1)" "$@"; }
# The scan's step is 0.005 rad/s; linear interpolation of the smooth zeta(Omega) errs by far less than 1e-4.
within "$onset" 1.4602518 1e-4 || fail "linear onset $onset rad/s, closed form 1.46025"

# The Monte Carlo onset: P(stick-slip) over top speeds 1.0 .. 2.0 rad/s (step h = 0.1), 20 samples each, the noise
# S0 = 4.592 N^2 m^2 s (1/1000 of the seed's). Tolerance: the crossing of 1/2 is located between two grid speeds
# (error up to h), and the standard errors of the two bracketing probabilities move the interpolated crossing by
# h se / |p_i - p_i+1|; the bound is h + 2 h max(se) / |p_i - p_i+1|. Smaller noise moves the Monte Carlo onset
# toward the linear one (S0 = 45.92: 1.58 rad/s, S0 = 4.592: 1.47 rad/s on a 0.05 grid, linear 1.460; docs/control.md section 7).
mc_onset() {  # config out extra-args...: prints the Monte Carlo onset, the linear onset, the tolerance, the table
  local config=$1 out=$2
  shift 2
  { cat "$config"; echo '[sweep]'; echo '"model.top_speed" = { from = 1.0, to = 2.0, steps = 11 }'; } >"$out.toml"
  "$drillsim" run "$out.toml" --out "$out" --quiet --set excitation.S0=4.592 "$@" >/dev/null || fail "onset sweep $out"
  /usr/bin/python3 - "$out/summary.json" <<'EOF'
import json, sys
rows = json.load(open(sys.argv[1]))["base"]["sweep"]
speeds = [r["model.top_speed"] for r in rows]
p = [r["results"]["stick_slip"]["probability"] for r in rows]
se = [r["results"]["stick_slip"]["probability_stderr"] for r in rows]
onsets = [r["results"]["linear_check"]["onset_speed_rad_s"] for r in rows]
crossing, tolerance = None, None
for i in range(1, len(p)):  # the last crossing of 1/2 (from stick-slip below to none above)
    if (p[i - 1] - 0.5) * (p[i] - 0.5) <= 0 and p[i - 1] != p[i]:
        h = speeds[i] - speeds[i - 1]
        crossing = speeds[i - 1] + h * (p[i - 1] - 0.5) / (p[i - 1] - p[i])
        tolerance = h + 2 * h * max(se[i - 1], se[i]) / abs(p[i - 1] - p[i])
print(crossing, onsets[0], tolerance, " ".join("%.2f:%.2f+-%.2f" % t for t in zip(speeds, p, se)))
EOF
}
controller() { printf '[controller]\nplugin = "%s"\nmax_torque = 60000.0\nmax_power = 1.0e6\n' "$1"; }
{ cat "$here/onset_sdof.toml"; controller impedance_matching; } >onset_pendulum.toml
for model in sdof pendulum; do
  if [ $model = sdof ]; then
    read -r mc lin tol table < <(mc_onset "$here/onset_sdof.toml" o_$model)
  else
    read -r mc lin tol table < <(mc_onset onset_pendulum.toml o_$model --set model.top_drive=controller)
  fi
  echo "$model: Monte Carlo onset $mc rad/s, linear $lin rad/s, tolerance $tol; $table"
  [ "$mc" != "None" ] || fail "$model: P(stick-slip) never crosses 1/2 over 1.0 .. 2.0 rad/s: $table"
  within "$mc" "$lin" "$tol" || fail "$model: Monte Carlo onset $mc rad/s against the linear $lin rad/s (+- $tol): $table"
  eval "linear_$model=$lin"
done
# The controller moves the linear onset by more than the tolerance, so the check tells the two loops apart.
within "$linear_sdof" "$linear_pendulum" 0.12 && fail "impedance_matching's linear onset $linear_pendulum is the single DOF's"
exit 0
