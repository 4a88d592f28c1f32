# check_common.sh - sourced by the shell checks: "check=NAME; . tests/check_common.sh" makes a
# temporary directory $tmp (removed on exit; NAME in its name) and the counters of
# pass NAME / fail NAME WHY, which print one line per check.
tmp=$(mktemp -d "${TMPDIR:-/tmp}/ravac-$check.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
trap 'exit 2' HUP INT PIPE TERM
passed=0
failed=0
pass() { passed=$((passed + 1)); echo "ok $1"; }
fail() { failed=$((failed + 1)); echo "FAIL $1: $2"; }
