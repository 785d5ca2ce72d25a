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
[ "$(value general/summary.json transient.instants)" = "14" ] || fail "model_path_integration: not 14 instants"
# Both march the same grid with one step per marked interval; the grid's own error, measured by refining the chapter's
# grid to 300 x 180 cells, is 5.5e-4 at t12 and 4.0e-3 at t13. Measured difference of the two solvers: <= 1.6e-8
# (they differ in the drift's linearisation only: linear in the chapter, linearised along the mean path here, which
# for Coulomb friction in slip is the same drift). Bound 1e-5: a change of the stick rule (release point, entry at
# g - e, the cutting torque) moves the t12 / t13 masses by far more.
for k in 00 01 02 03 04 05 06 07 08 09 10 11 12 13; do
  c=$(value chapter/summary.json "pi.stick_mass.point_$k")
  g=$(value general/summary.json "transient.$((10#$k)).stick_probability")
  awk -v a="$g" -v b="$c" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-5) }' ||
    fail "stick probability at t$k: model_path_integration $g vs the chapter's $c"
done
c13=$(value chapter/summary.json pi.stick_mass.point_13)
awk -v a="$c13" 'BEGIN { exit !(a > 0.4 && a < 0.6) }' || fail "the chapter's t13 stick mass $c13 is not the re-entry"
echo "ok: stick probability at t0..t13 within 1e-5 of the chapter's (t12 $(value general/summary.json \
transient.12.stick_probability), t13 $(value general/summary.json transient.13.stick_probability))"
