#!/usr/bin/env bash
# The shipped chapter-4 config (configs/ch4_sdof_stick_slip.toml: stick_slip_monte_carlo and path_integration) against
# its general-solver twin (configs/benchmarks/ch4_sdof_stick_slip_general.toml: monte_carlo and model_path_integration),
# all four cases of each in one run, so that both [[compare]] tables run (issue 14 item 2: every shipped config keeps
# its summary keys and its results). Usage: ch4_general_twin.sh DRILLSIM SOURCE_DIR
# Reduced settings: 200 samples over two deterministic periods (the twin: duration 3.3465 s after t0, its own cycle
# search over 40 s), the PI on 150 x 30 main and 200 x 40 window cells with 2 release sub-steps, csv and hdf5 (the
# density maps are arrays in results.h5 only).
# tests/configs/ch4_general_twin.py checks (a) every case and summary key (exceptions listed there with their
# reasons: pi.sigma_x_per_node and pi.sigma_v_per_node), (b) every output file, table column and hdf5 dataset,
# (c) the deterministic keys and tables to 1e-9 relative, the PI stick masses, outside fractions and marked moments
# to 1e-6, and the Monte Carlo's sample-set means, stick masses, outside fractions and marked means of x and x' within
# k = 4 combined standard errors: about 2 x 64 tests, so k = 4 (two-sided 6.3e-5 each) keeps a family-wise false
# alarm below 1 % (Bonferroni) if both estimate one value (measured: largest |z| 3.41, mean x' at t9 of deterministic
# mu1). The severity's known +7.5e-4 relative bias (docs/architecture.md) is about 0.3 combined SE here (measured z
# +1.10 and +0.92); at 10,000 samples and 20 periods it is +9.45 (docs/stick-slip.md 7.1).
# Then the checker is shown to fail: on the twin's summary without the case pi_random_mu1, without one key, and on
# the twin's results without one table.
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
checker="$source/tests/configs/ch4_general_twin.py"
reduced=(--set solver.samples=200 --set solver.x_cells=150 --set solver.release_substeps=2
         --set solver.release_x_cells=200 --set solver.release_v_cells=40 --set 'output.writers=["csv","hdf5"]')
run "$source/configs/ch4_sdof_stick_slip.toml" shipped "${reduced[@]}" --set solver.cycles=2 --set solver.v_cells=30
run "$source/configs/benchmarks/ch4_sdof_stick_slip_general.toml" twin "${reduced[@]}" --set solver.duration=3.3465 \
  --set solver.leave_stick_search_duration=40 --set solver.v_cells=30 --set solver.rate_cells=30
/usr/bin/python3 "$checker" shipped twin 4 || fail "the twin differs from the shipped config"
# The checker must fail on a missing case and on a missing key.
cp -r twin broken
/usr/bin/python3 - broken/summary.json <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
del d["pi_random_mu1"]
json.dump(d, open(sys.argv[1], "w"))
PY
/usr/bin/python3 "$checker" shipped broken 4 >broken.log 2>&1 && fail "the checker passed without the case pi_random_mu1"
grep -q "the twin has no case pi_random_mu1" broken.log || fail "the checker did not name the missing case: $(cat broken.log)"
cp twin/summary.json broken/summary.json
/usr/bin/python3 - broken/summary.json <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
del d["random_mu1"]["mc"]["stick_slip_severity_1"]["mean"]
json.dump(d, open(sys.argv[1], "w"))
PY
/usr/bin/python3 "$checker" shipped broken 4 >broken.log 2>&1 && fail "the checker passed without a key"
grep -q "random_mu1: key mc.stick_slip_severity_1.mean missing" broken.log || fail "the checker did not name the key"
cp twin/summary.json broken/summary.json
rm broken/pi_random_mu1/pi/marginal_v.csv
/usr/bin/python3 "$checker" shipped broken 4 >broken.log 2>&1 && fail "the checker passed without a table"
grep -q "output file pi_random_mu1/pi/marginal_v.csv missing" broken.log || fail "the checker did not name the table"
echo "ok: the checker fails on a missing case, key and table"
