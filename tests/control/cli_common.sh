# Shared by the control CLI tests (sourced after `set -u`, with DRILLSIM and SOURCE as $1 and $2): a scratch folder
# removed at exit, `fail`, and `value FILE KEY [CASE]` (a summary.json value, dots nest; case `base` by default).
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
