#!/usr/bin/env bash
# A PI speed loop that holds the downhole bit speed (measured_speed = "bit", docs/control.md section 9b) on the
# two-inertia pendulum (tests/control/pendulum_bit_speed.toml: the seed's ch4 BHA, J_t = 500 kg m^2, exponential law):
# (a) delay 0: the linear check's modes against the closed form. With T_m = -(kp s + ki) theta_b (perturbations),
#     J_t s^2 theta_t = T_m - (k + c s)(theta_t - theta_b) and J_b s^2 theta_b = (k + c s)(theta_t - theta_b) - d s theta_b
#     (d = W r mu'(Omega), the friction slope as a damper) give the characteristic polynomial
#       J_b J_t s^4 + (d J_t + (J_b + J_t) c) s^3 + ((J_b + J_t) k + (d + kp) c) s^2 + ((d + kp) k + ki c) s + ki k.
#     The sampled loop (torque held over the step, one step of sampling lag) differs by O(dt): the error must halve
#     with dt (ratio 2 +- 0.2), and the Richardson extrapolation 2 z(dt/2) - z(dt), which removes the O(dt) term,
#     must meet the closed form within a tenth of that O(dt) error at dt/2 (what is left is O(dt^2)).
# (b) the stability boundary in the delay: the linear check's sign change against the Monte Carlo onset (P(stick-slip)
#     crossing 1/2) over a delay grid of step h = 0.05 s, within h + 2 h max(se) / dp (the rule of section 7).
# (c) check refuses a delay that is not a whole number of steps, and a delay with measured_speed = "top".
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
config="$here/pendulum_bit_speed.toml"
# The third argument picks the parts: "short" (a) and (c), the sanitizer stage's; "onset" (b) only, the Monte Carlo
# delay grid (7 runs of 20 samples x 200 s: 17 s under the sanitizers), a long: test; none for all three.
part=${3:-all}
if [ "$part" != onset ]; then
for dt in 0.001 0.0005; do
  "$drillsim" run "$config" --out "a$dt" --quiet --set solver.dt=$dt >/dev/null 2>err || fail "linear check dt = $dt: $(cat err)"
done
/usr/bin/python3 - a0.001/summary.json a0.0005/summary.json <<'PY' || fail "bit-speed loop against the closed form"
import json, sys
import numpy as np
Jt, Jb, k, c = 500.0, 137.689, 1349.2, 148.6889
W, r, gamma, mu_s, mu_c, Omega, kp, ki = 2.0e5, 0.22, 3.0, 0.3, 0.21, 2.0, 300.0, 100.0
d = W * r * (-gamma * (mu_s - mu_c) * np.exp(-gamma * Omega))   # eq 3.8 linearised: F_N r mu'(Omega) < 0
roots = np.roots([Jb * Jt, d * Jt + (Jb + Jt) * c, (Jb + Jt) * k + (d + kp) * c, (d + kp) * k + ki * c, ki * k])
modes = sorted((abs(s), -s.real / abs(s)) for s in roots if s.imag > 0)
runs = [json.load(open(p))["base"]["linear_check"] for p in sys.argv[1:]]
for m, (frequency, zeta) in enumerate(modes, start=1):
    f1, f2 = (run[f"mode_{m}"]["frequency_rad_s"] for run in runs)
    z1, z2 = (run[f"mode_{m}"]["damping_ratio"] for run in runs)
    for name, a, b, exact in (("frequency", f1, f2, frequency), ("damping ratio", z1, z2, zeta)):
        e1, e2 = a - exact, b - exact
        print(f"mode {m} {name}: closed form {exact:.8f}, dt 1 ms {a:.8f}, 0.5 ms {b:.8f}, Richardson {2*b-a:.8f}")
        if not (abs(2 * b - a - exact) <= 0.1 * abs(e2) + 1e-9):
            sys.exit(f"mode {m} {name}: Richardson {2*b-a} vs {exact}")
        if abs(e1) > 1e-7 and not (1.8 <= e1 / e2 <= 2.2): sys.exit(f"mode {m} {name}: error not first order ({e1}, {e2})")
least = min(z for _, z in modes)
extrapolated = 2 * runs[1]["damping_ratio"] - runs[0]["damping_ratio"]
if not abs(extrapolated - least) <= 0.1 * abs(runs[1]["damping_ratio"] - least): sys.exit("least damping ratio")
PY

fi

if [ "$part" != short ]; then
# (b) kp = 300 N m s/rad, ki = 1000 N m/rad at 2 rad/s: stable at delay 0, unstable from ~0.25 s. 200 s per sample
# (window from 100 s) so that a growth rate of a few 0.01 /s reaches stick within the run; S0 = 4.592 N^2 m^2 s.
rows=""
for delay in 0.10 0.15 0.20 0.25 0.30 0.35 0.40; do
  "$drillsim" run "$config" --out "d$delay" --quiet --set controller.integral_gain=1000 \
    --set controller.measurement_delay=$delay --set solver.samples=20 --set solver.duration=200 \
    --set solver.statistics_start=100 >/dev/null 2>err || fail "delay $delay: $(cat err)"
  rows="$rows $delay:$(value "d$delay/summary.json" stick_slip.probability):$(value "d$delay/summary.json" \
    stick_slip.probability_stderr):$(value "d$delay/summary.json" linear_check.damping_ratio)"
done
/usr/bin/python3 - $rows <<'PY' || fail "the linear stability boundary in the delay against the Monte Carlo onset"
import sys
rows = [tuple(float(v) for v in a.split(":")) for a in sys.argv[1:]]
delay, p, se, zeta = zip(*rows)
h = delay[1] - delay[0]
def crossing(values, level):
    for i in range(1, len(values)):
        a, b = values[i - 1] - level, values[i] - level
        if (a < 0) != (b < 0): return i, delay[i - 1] + h * a / (a - b)
    sys.exit(f"no crossing of {level}: {values}")
i, mc = crossing(p, 0.5)
_, linear = crossing(zeta, 0.0)
tolerance = h + 2 * h * max(se[i - 1], se[i]) / abs(p[i] - p[i - 1])
print(f"delay onset: linear {linear:.4f} s, Monte Carlo {mc:.4f} s, tolerance {tolerance:.4f} s;",
      " ".join(f"{d:.2f}:{q:.2f}" for d, q in zip(delay, p)))
if not abs(mc - linear) <= tolerance: sys.exit("outside the tolerance")
if p[0] != 0.0 or p[-1] != 1.0: sys.exit("the grid does not span the boundary")
PY

fi

if [ "$part" != onset ]; then
# (c) refusals.
"$drillsim" check "$config" --set controller.measurement_delay=0.003 >out 2>err
[ $? -eq 2 ] || fail "check accepted a delay of 1.5 steps"
grep -q "measurement_delay" err || fail "the delay refusal does not name the key: $(cat err)"
"$drillsim" check "$config" --set controller.measured_speed=top --set controller.measurement_delay=0.1 >out 2>err
[ $? -eq 2 ] || fail "check accepted measurement_delay with measured_speed = top"
grep -q "measured_speed" err || fail "the refusal does not give the rule: $(cat err)"
fi
echo ok
