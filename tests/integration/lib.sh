# Shared prologue of the integration test scripts (source it after parsing arguments):
# background processes go into `pids` and are terminated on exit; `fail` reports and exits.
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
