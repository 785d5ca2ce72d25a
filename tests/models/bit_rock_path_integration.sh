#!/usr/bin/env bash
# model_path_integration with a one-DOF second-order model's stick line (engines/model/model_path_integration.hpp,
# one_dof_line) on seed chapter 4's model with its bit-rock contact, against the chapter solver path_integration on
# the same grid, step and start (tests/models/sdof_stick_line_pi.toml and its twin sdof_stick_line_chapter_pi.toml):
# the stick probability at each of the 14 instants t0..t13. Usage: bit_rock_path_integration.sh DRILLSIM SOURCE_DIR
set -u
# shellcheck source=tests/control/cli_common.sh
source "$2/tests/control/cli_common.sh"
models="$source/tests/models"
"$drillsim" run "$models/sdof_stick_line_chapter_pi.toml" --out chapter --quiet >chapter.log 2>&1 ||
  { cat chapter.log >&2; fail "the chapter solver did not run"; }
"$drillsim" run "$models/sdof_stick_line_pi.toml" --out general --quiet >general.log 2>&1 ||
  { cat general.log >&2; fail "model_path_integration did not run"; }
# Both march the same grid with one step per marked interval; the grid's own error, measured by refining the chapter's
# grid to 300 x 180 cells, is 5.5e-4 at t12 and 4.0e-3 at t13. Measured difference of the two solvers: <= 1.6e-8
# (they differ in the drift's linearisation only: linear in the chapter, linearised along the mean path here, which
# for Coulomb friction in slip is the same drift). Bound 1e-5: a change of the stick rule (release point, entry at
# g - e, the cutting torque) moves the t12 / t13 masses by far more. The chapter's t13 mass must be the re-entry.
/usr/bin/python3 - chapter/summary.json general/summary.json <<'PY' || fail "model_path_integration against the chapter"
import json, sys
chapter = json.load(open(sys.argv[1]))["base"]["pi"]["stick_mass"]
general = json.load(open(sys.argv[2]))["base"]["transient"]
ok = general["instants"] == 14 and 0.4 < chapter["point_13"] < 0.6
for k in range(14):
    c, g = chapter["point_%02d" % k], general[str(k)]["stick_probability"]
    if not abs(g - c) <= 1e-5:
        print("stick probability at t%d: model_path_integration %r vs the chapter's %r" % (k, g, c), file=sys.stderr)
        ok = False
print("t12 %r, t13 %r" % (general["12"]["stick_probability"], general["13"]["stick_probability"]))
sys.exit(0 if ok else 1)
PY
echo "ok: stick probability at t0..t13 within 1e-5 of the chapter's"
