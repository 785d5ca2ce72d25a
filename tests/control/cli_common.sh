# Shared by the control CLI tests (sourced after `set -u`, with DRILLSIM and SOURCE as $1 and $2): a scratch folder
# removed at exit, `fail`, `value FILE KEY [CASE]` (a summary.json value, dots nest; case `base` by default),
# `within A B TOLERANCE` (|A - B| <= TOLERANCE), `run CONFIG OUT ARGS...` (a quiet run whose log is shown on failure)
# and `refused CONFIG EXPECTED ARGS...` (check exits 2 and its message contains EXPECTED).
# A script may define its own `run` or `within` after sourcing this file.
drillsim=$1
source=$2
here="$source/tests/control"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail() { echo "FAIL: $*" >&2; exit 1; }
value() { /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1]))[sys.argv[3] if len(sys.argv) > 3 else 'base']
for k in sys.argv[2].split('.'): d=d[k]
print(repr(d) if isinstance(d, float) else d)" "$@"; }
within() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }
run() {  # run CONFIG OUT ARGS...
  local config=$1 out=$2
  shift 2
  "$drillsim" run "$config" --out "$out" --quiet "$@" >"$out.log" 2>&1 || { cat "$out.log" >&2; fail "$out did not run"; }
}
refused() {  # refused CONFIG EXPECTED ARGS...
  local config=$1 expected=$2
  shift 2
  "$drillsim" check "$config" "$@" >out 2>err
  local status=$?
  [ "$status" = 2 ] || fail "check exited $status (expected 2) for $config $*: $(cat err)"
  grep -q -- "$expected" err || fail "check's message for $config $* lacks '$expected': $(cat err)"
}
