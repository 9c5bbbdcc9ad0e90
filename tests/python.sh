#!/bin/sh
# The Python binding (python/absim) under pytest: python/tests/*.py against
# $ABSIM and the library beside it ($ABSIM's directory, else build/).  The
# sanitizer build's library is not loaded into python3 (it would need the
# sanitizer runtime preloaded): there the normal build's library is used.
# Uses Debian's python3 (/usr/bin/python3, where python3-cffi,
# python3-numpy and python3-pytest install) unless $PYTHON names another.
# Prints pytest's summary line, then its own.  Needs $ABSIM.
set -u
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
cd "$(dirname "$0")/.."
ROOT=$(pwd)
. tests/lib/common.sh

PY=${PYTHON:-}
if [ -z "$PY" ]; then
	if [ -x /usr/bin/python3 ]; then PY=/usr/bin/python3; else PY=python3; fi
fi
lib=$(dirname "$ABSIM")/libabsim.so.1
case "$lib" in */build-san/*|*/build-fuzz/*) lib=$ROOT/build/libabsim.so.1 ;; esac
[ -f "$lib" ] || lib=$ROOT/build/libabsim.so.1
if ! [ -f "$lib" ]; then
	bad "no libabsim.so.1 beside $ABSIM or in build/ (make builds it)"
elif ! "$PY" -c 'import cffi, numpy, pytest' 2> "$T/imp"; then
	bad "$PY lacks cffi, numpy or pytest (scripts/install-deps installs python3-cffi python3-numpy python3-pytest): $(tail -1 "$T/imp")"
else
	# run from a scratch directory (pytest's temporary directories in $T too,
	# not in a /tmp/pytest-of-USER that every run shares): the presets are
	# found beside the library
	mkdir -p "$T/home" "$T/run"
	(cd "$T/run" && HOME=$T/home XDG_DATA_HOME= ABSIM="$ABSIM" ABSIM_LIBRARY="$lib" \
	   PYTHONPATH="$ROOT/python" PYTHONDONTWRITEBYTECODE=1 \
	   "$PY" -m pytest -q -p no:cacheprovider --basetemp="$T/pytest" "$ROOT/python/tests" > "$T/out" 2>&1)
	rc=$?
	tail -1 "$T/out"
	if [ "$rc" -eq 0 ]; then ok; else cat "$T/out"; bad "pytest python/tests"; fi
	# the one-liner of the issue: the binding's number is the CLI's
	got=$(cd "$T/run" && HOME=$T/home ABSIM_LIBRARY="$lib" PYTHONPATH="$ROOT/python" \
	      PYTHONDONTWRITEBYTECODE=1 "$PY" -c "import absim; print(repr(absim.run('fig3-7-abs').summary['stopping_distance_m']))")
	want=$(cd "$T/run" && HOME=$T/home "$ABSIM" run fig3-7-abs --json - --quiet |
	       sed -n 's/^  "stopping_distance_m": \([^,]*\),*$/\1/p')
	check "python3 -c 'absim.run(fig3-7-abs)' prints absim run --json's $want" '[ -n "$want" ] && [ "$got" = "$want" ]'
fi
echo "python: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
