# Sourced by the benchmark scripts of tests/models: `run NAME ARGS...` runs `drillsim run ARGS` into $work/NAME
# (csv only, quiet; on failure prints its log and exits 1), `value NAME KEY` reads a dotted key of its summary.json.
# Needs $drillsim and $work.
run() {
  local out=$1
  shift
  if ! "$drillsim" run "$@" --out "$work/$out" --quiet --set 'output.writers=["csv"]' >"$work/$out.log" 2>&1; then
    cat "$work/$out.log" >&2
    echo "FAIL: $out did not run" >&2
    exit 1
  fi
}
value() { jq -r --arg k "$2" '(.base // .) | getpath($k | split("."))' "$work/$1/summary.json"; }
