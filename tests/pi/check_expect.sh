# Sourced by the path-integration `check` scenarios (kernel_resolution.sh, model_transient_check.sh), which set
# $drillsim, $work and failures=0 first.
# expect NAME EXIT PATTERN ARGS...: `drillsim check ARGS` exits EXIT and its output matches PATTERN.
expect() {
  local name=$1 code=$2 pattern=$3
  shift 3
  "$drillsim" check "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$code" ] || ! grep -q -- "$pattern" "$work/out" "$work/err"; then
    echo "FAIL: $name: exit $got (expected $code), output:" >&2
    cat "$work/out" "$work/err" >&2
    failures=$((failures + 1))
  else
    echo "ok: $name"
  fi
}
