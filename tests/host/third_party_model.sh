#!/usr/bin/env bash
# Installs drillsim to a temporary prefix, builds examples/third_party_model (the element model `cable_mass`) out
# of tree against it with find_package(drillsim), and runs the example's own config with the installed executable,
# the plugin found through DRILLSIM_PLUGIN_PATH. Asserts the Monte Carlo E[x^2] against the closed form
# L^2 K_2(a) / (a K_1(a)) of the exact stationary density (examples/third_party_model/README.md) by its z-score,
# the solver's quadrature of that density against the closed form, and E[v^2] against pi S0 / (c m).
set -u
build=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-model-XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL [third_party_model]: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || { cat "$work/install.log"; fail "install"; }
for f in include/drillsim/element_model.hpp include/drillsim/time_integrator.hpp lib/cmake/drillsim/drillsimConfig.cmake \
         lib/cmake/drillsim/drillsimTargets.cmake; do
  [ -f "$work/prefix/$f" ] || fail "$f not installed"
done
example="$source/examples/third_party_model"
cmake -S "$example" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
      >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configure example"; }
cmake --build "$work/example" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "build example"; }
[ -f "$work/example/plugins/cable_mass.drillsim.so" ] || fail "example plugin not built"

drillsim="$work/prefix/bin/drillsim"
export DRILLSIM_PLUGIN_PATH="$work/example/plugins"
cd "$work" || exit 1
"$drillsim" plugins cable_mass >plugins.txt 2>&1 || { cat plugins.txt; fail "plugins cable_mass"; }
grep -q "half_span" plugins.txt || { cat plugins.txt; fail "cable_mass's schema not listed"; }
"$drillsim" check "$example/cable_mass.toml" >check.txt 2>&1 || { cat check.txt; fail "check the example config"; }
# Without the plugin on the path the config is refused (exit 2), naming the missing plugin.
DRILLSIM_PLUGIN_PATH="" "$drillsim" check "$example/cable_mass.toml" >refused.txt 2>&1
[ $? -eq 2 ] || { cat refused.txt; fail "check without the plugin did not exit 2"; }
grep -q "cable_mass" refused.txt || { cat refused.txt; fail "the refusal does not name cable_mass"; }
# linear_covariance is for linear models: the same model and excitation under it are refused at check.
awk '/^\[cases/ { exit } /^\[solver\]/ { skip = 1; next } /^\[/ { skip = 0 } !skip { print }' \
    "$example/cable_mass.toml" >linear.toml
printf '[solver]\nplugin = "linear_covariance"\ndt = 0.01\n' >>linear.toml
"$drillsim" check linear.toml >linear.txt 2>&1
[ $? -eq 2 ] || { cat linear.txt; fail "linear_covariance accepted the nonlinear model"; }
grep -q "linear model" linear.txt || { cat linear.txt; fail "the refusal does not say the model is not linear"; }
"$drillsim" run "$example/cable_mass.toml" --out out --quiet >run.txt 2>&1 || { cat run.txt; fail "run the example"; }
grep -q "$work/example/plugins/cable_mass.drillsim.so" out/run.json || fail "run.json does not name the example plugin"

python3 - out/summary.json <<'PY' || fail "results against the exact stationary density"
import json, math, sys
case = json.load(open(sys.argv[1]))["monte_carlo"]
s = {f"{group}.{key}": value for group in ("displacement", "rate") for key, value in case[group].items()}
m, T, L, c, S0 = 1.0, 0.5, 1.0, 0.5, 0.05  # examples/third_party_model/cable_mass.toml

def bessel_k(n, a, h=1e-3):
    # K_n(a) = int_0^inf exp(-a cosh t) cosh(n t) dt by the trapezoid rule, exact to round-off for this smooth,
    # doubly exponentially decaying integrand (A&S 9.6.24).
    total, t = 0.5 * math.exp(-a), h
    while t < 40.0:
        total += math.exp(-a * math.cosh(t)) * math.cosh(n * t)
        t += h
    return total * h

a = 2.0 * c * T * L / (math.pi * S0)
x2 = L * L * bessel_k(2, a) / (a * bessel_k(1, a))
v2 = math.pi * S0 / (c * m)
print(f"a = {a:.6f}  exact E[x^2] = {x2:.6f} m^2 (linear spring: {math.pi * S0 / (c * 2 * T / L):.6f})")
est, err = s["displacement.second_moment_m2"], s["displacement.second_moment_m2_stderr"]
quad = s["displacement.second_moment_m2_exact"]
z = (est - x2) / err
print(f"Monte Carlo E[x^2] = {est:.6f} +- {err:.6f} (z = {z:.2f}); solver's quadrature {quad:.8f}")
ok = True
if abs(quad / x2 - 1.0) > 1e-6:
    print(f"quadrature {quad} differs from the closed form {x2}"); ok = False
if not abs(z) < 4.0:
    print(f"|z| = {abs(z):.2f} >= 4"); ok = False
# The bound must be able to fail: the linear spring's value is many standard errors away.
if not abs(math.pi * S0 / (c * 2 * T / L) - x2) > 10.0 * err:
    print("the standard error does not separate the softening spring from the linear one"); ok = False
zv = (s["rate.second_moment_m2_per_s2"] - v2) / s["rate.second_moment_m2_per_s2_stderr"]
print(f"E[v^2] z = {zv:.2f}")
if not abs(zv) < 4.0:
    print(f"E[v^2]: |z| = {abs(zv):.2f} >= 4"); ok = False
if not abs(s["displacement.negative_probability_z"]) < 4.0:
    print("P(x < 0) is not 1/2 within 4 standard errors"); ok = False

# Statistical linearisation: the Gaussian closure's own fixed point (README.md: k_eq = 0.697680 N/m,
# s^2 = pi S0 / (c k_eq) = 0.450291 m^2), solved to 1e-12; 1e-5 relative covers the 6 digits quoted there. It must
# also stay clearly off the exact value, or the closure would not be the method that ran.
closure = json.load(open(sys.argv[1]))["statistical_linearisation"]["displacement"]["second_moment_m2"]
print(f"Gaussian closure E[x^2] = {closure:.6f} (its fixed point 0.450291; exact {x2:.6f})")
if abs(closure / 0.450291 - 1.0) > 1e-5:
    print("the Gaussian closure is not at its fixed point"); ok = False
# Path integration: the exact density's E[x^2]; the one-DOF PI's step error at tau = 0.2 s is 5e-4 relative on the
# Duffing benchmark (docs/benchmarks.md), so 3e-3 relative is its bound here, 15x tighter than the closure's error.
path = json.load(open(sys.argv[1]))["path_integration"]["displacement"]["second_moment_m2"]
print(f"path integration E[x^2] = {path:.6f} (exact {x2:.6f}, relative error {path / x2 - 1.0:+.2e})")
if abs(path / x2 - 1.0) > 3e-3:
    print("path integration is not within 3e-3 of the exact E[x^2]"); ok = False
sys.exit(0 if ok else 1)
PY
echo "PASS [third_party_model]"
