#!/bin/sh
# abs_ecu.sh - the adaptive controller's interface (man absim(1) ADAPTIVE
# ABS): src/abs_adaptive.c includes nothing of absim but include/abs_ecu.h,
# and builds and runs with that header alone on the include path (no
# vehicle, road, tire or sim header reachable), driven by
# tests/abs_ecu_drive.c, a quarter-car plant of its own.
set -u
cd "$(dirname "$0")/.."
. tests/lib/common.sh
CC=${CC:-cc}

# only <math.h> and "abs_ecu.h"
incs=$(grep -E '^[[:space:]]*#[[:space:]]*include' src/abs_adaptive.c | tr -s ' \t' ' ' | sort | tr '\n' '|')
check "abs_adaptive.c includes only math.h and abs_ecu.h ($incs)" \
	'[ "$incs" = "#include \"abs_ecu.h\"|#include <math.h>|" ]'
check "abs_ecu.h includes nothing" '! grep -Eq "^[[:space:]]*#[[:space:]]*include" include/abs_ecu.h'

mkdir -p "$T/inc"
cp include/abs_ecu.h "$T/inc/"
if $CC -std=c11 -Wall -Wextra -Werror -I"$T/inc" -o "$T/drive" src/abs_adaptive.c \
    tests/abs_ecu_drive.c -lm 2>"$T/cc.err"; then
	ok
	if "$T/drive" >"$T/out"; then ok; else bad "the driven stop: $(cat "$T/out")"; fi
else
	bad "compile against abs_ecu.h alone: $(head -3 "$T/cc.err")"
fi
echo "abs_ecu: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
