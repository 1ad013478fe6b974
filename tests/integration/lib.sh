# Shared prologue of the integration test scripts (source it after parsing arguments):
# background processes go into `pids` and are terminated on exit; `fail` reports and exits;
# `wait_for` waits for a line in a file.
pids=()
cleanup() {
  local p
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
# wait_for SECONDS FILE PATTERN: 0 once FILE contains PATTERN (grep), 1 after SECONDS.
wait_for() {
  local t
  for ((t = 0; t < $1 * 10; t++)); do
    grep -q -- "$3" "$2" 2>/dev/null && return 0
    sleep 0.1
  done
  return 1
}
