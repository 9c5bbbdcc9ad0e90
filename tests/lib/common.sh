# tests/lib/common.sh - the common start of the shell tests, sourced after set -u:
# $ABSIM made absolute, a private temporary directory $T removed at exit,
# and the counters with ok / bad / check (check NAME 'SHELL CONDITION').
# A test that needs more at exit sets its own trap and removes $T there.
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { if eval "$2"; then ok; else bad "$1"; fi; }
