#!/usr/bin/env bash
# Installs drillsim to a temporary prefix, builds examples/third_party_friction out of tree against it,
# and runs the chapter-4 stick-slip study with the example's `stribeck` friction law from the installed
# executable: the host is not rebuilt, the plugin is found through [plugins] paths.
set -u
build=$1 source=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/drillsim-install-XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL [third_party_plugin]: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" 2>&1 || { cat "$work/install.log"; fail "install"; }
[ -f "$work/prefix/include/drillsim/sdk.hpp" ] || fail "SDK headers not installed"
[ -f "$work/prefix/lib/cmake/drillsim/drillsimConfig.cmake" ] || fail "CMake package not installed"
cmake -S "$source/examples/third_party_friction" -B "$work/example" -DCMAKE_PREFIX_PATH="$work/prefix" \
      -DCMAKE_BUILD_TYPE=Release >"$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configure example"; }
cmake --build "$work/example" >"$work/build.log" 2>&1 || { cat "$work/build.log"; fail "build example"; }
[ -f "$work/example/plugins/stribeck_friction.drillsim.so" ] || fail "example plugin not built"

# The base chapter-4 study, shortened, with its friction law swapped for the third-party one.
sed -e '/^\[study\]/,$!d' -e 's/^samples = .*/samples = 64/' -e 's/^cycles = .*/cycles = 2/' \
    "$source/configs/ch4_sdof_stick_slip.toml" | awk '
  /^\[cases/ { exit }
  /^\[friction\]/ { print "[friction]\nplugin = \"stribeck\"\nstatic_coefficient = 0.3\ncoulomb_coefficient = 0.21\nstribeck_speed = 0.5\nstick_tolerance = 0.0590051\n"; skip = 1; next }
  /^\[/ { skip = 0 }
  !skip { print }' >"$work/study.toml"
printf '\n[plugins]\npaths = ["example/plugins"]\n' >>"$work/study.toml"

cd "$work" || exit 1
"$work/prefix/bin/drillsim" plugins stribeck --config study.toml >plugins.txt 2>&1 || { cat plugins.txt; fail "plugins"; }
grep -q "example/plugins/stribeck_friction.drillsim.so" plugins.txt || { cat plugins.txt; fail "stribeck not listed from the example folder"; }
"$work/prefix/bin/drillsim" run study.toml --out out --quiet >run.txt 2>&1 || { cat run.txt study.toml; fail "run with the plugin"; }
grep -q '"name": "stribeck"' out/run.json || fail "run.json does not list the stribeck plugin"
grep -q "$work/prefix/lib/drillsim/plugins" out/run.json || fail "the installed host did not use its installed plugins"
echo "PASS [third_party_plugin]"
