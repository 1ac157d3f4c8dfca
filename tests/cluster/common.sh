# Shared by tests/cluster/*_test.sh: arguments, temporary folder, the local reference.
# Usage in a test: source common.sh "$@"  (arguments: NOISEVSL_BINARY SOURCE_DIR)
set -euo pipefail
SKIP_CODE=77
NOISEVSL=$(readlink -f "$1")
SRC=$(readlink -f "$2")
CONFIG="$SRC/tests/cluster/cluster.toml"
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
TEST_NAME=$(basename "$0" .sh)
T0=$(date +%s)
say() { echo "$TEST_NAME: $*"; }
fail() { echo "$TEST_NAME: FAIL: $*" >&2; exit 1; }
# NOISEVSL_REQUIRE_CLUSTER=1 (CI): a test that would skip fails instead.
skip() {
  [ "${NOISEVSL_REQUIRE_CLUSTER:-0}" = 1 ] && fail "cannot skip (NOISEVSL_REQUIRE_CLUSTER=1): $*"
  echo "$TEST_NAME: SKIP: $*"
  exit "$SKIP_CODE"
}
elapsed() { echo $(( $(date +%s) - T0 )); }

# The same bytes as a local `noisevsl experiment` (reference $1, folder $2).
same_results() {
  for f in summary.json summary_runs.csv calibration.json; do
    cmp "$1/$f" "$2/$f" || fail "$2/$f differs from the local experiment's $1/$f"
  done
  say "summary.json, summary_runs.csv, calibration.json byte-identical to the local experiment"
}

# The local reference: `noisevsl experiment` of the same configuration, into $1.
local_experiment() {
  "$NOISEVSL" experiment --config "$CONFIG" --out "$1" --jobs 2 --no-report >"$1.log" 2>&1 ||
    { cat "$1.log"; fail "local experiment failed"; }
}
