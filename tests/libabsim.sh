#!/bin/sh
# libabsim: make install PREFIX=... into a temporary tree rebuilds nothing
# (no directory is compiled in); a 20-line C program built with
# `pkg-config --cflags --libs absim` runs a preset from another directory
# and prints what `absim run --json` says; the shared library exports the
# public API only and carries its SONAME; the static twin links too.
# Works in a copy of the build directory.  Needs $ABSIM.
set -u
TESTS=$(cd "$(dirname "$0")" && pwd)
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
cd "$(dirname "$0")/.."
ROOT=$(pwd)
. "$TESTS/lib/common.sh"

B=${BUILD:-build}
[ -f "$B/libabsim.so.1" ] || make -s -C "$ROOT" BUILD="$B" "$B/libabsim.so" > /dev/null
cp -pR "$B" "$T/build"
MK="make -s --no-print-directory -C $ROOT BUILD=$T/build"
$MK "$T/build/absim" "$T/build/libabsim.so" "$T/build/libabsim-pub.a" > "$T/mk.log" 2>&1
touch -r "$T/build/libabsim.so.1" "$T/so.ref"
touch -r "$T/build/absim" "$T/exe.ref"
S=$T/stage
$MK install PREFIX="$S" > "$T/inst.log" 2>&1
check "make install PREFIX=...: exit 0" '[ $? -eq 0 ] || { cat "$T/inst.log"; false; }'
check "install PREFIX=... rebuilt nothing" '! [ "$T/build/absim" -nt "$T/exe.ref" ] && ! [ "$T/build/libabsim.so.1" -nt "$T/so.ref" ]'
for f in lib/libabsim.so.1 lib/libabsim.so lib/libabsim.a include/absim/absim.h \
         include/absim/controller.h lib/pkgconfig/absim.pc lib/pkgconfig/absim-controller.pc; do
	check "installed $f" '[ -e "$S/$f" ]'
done
check "SONAME libabsim.so.1" 'readelf -d "$S/lib/libabsim.so.1" | grep -q "SONAME.*\[libabsim.so.1\]"'
nm -D --defined-only "$S/lib/libabsim.so.1" | awk '$2 ~ /^[TDBRVW]$/ { print $3 }' > "$T/syms"
check "exports absim_run_new" 'grep -q "^absim_run_new@" "$T/syms"'
check "exports only absim_* (the public API)" '! grep -v "^absim_" "$T/syms"'
check "no internal name exported (sim_new, run_new)" '! grep -Eq "^(sim_new|run_new|summary_new)" "$T/syms"'

cat > "$T/runpreset.c" <<'C'
#include <stdio.h>
#include <absim/absim.h>
int main(int argc, char **argv)
{
	char err[1024];
	absim_config *c = absim_config_load(argv[1], (const char *const *)argv + 2, argc - 2,
	                                    err, sizeof err);
	absim_run *r = c ? absim_run_new(c, err, sizeof err) : NULL;
	int rc = 1;
	if (!r)
		fprintf(stderr, "%s\n", err);
	else if (absim_run_to_end(r) != 0)
		fprintf(stderr, "%s\n", absim_run_error(r));
	else
		rc = printf("%.17g\n", absim_run_metric(r, "stopping_distance_m")) < 0;
	absim_run_free(r);
	absim_config_free(c);
	return rc;
}
C
export PKG_CONFIG_PATH="$S/lib/pkgconfig"
cc -std=c11 -Wall -Werror -o "$T/runpreset" "$T/runpreset.c" $(pkg-config --cflags --libs absim) 2> "$T/cc.log"
check "a C program builds with pkg-config --cflags --libs absim" '[ $? -eq 0 ] || { cat "$T/cc.log"; false; }'
mkdir -p "$T/elsewhere" "$T/home"
cd "$T/elsewhere"
got=$(HOME=$T/home LD_LIBRARY_PATH="$S/lib" "$T/runpreset" fig3-7-abs road.mu=0.5 2> "$T/err")
want=$(HOME=$T/home "$ABSIM" run "$ROOT/presets/fig3-7-abs.ini" --set road.mu=0.5 --quiet --json - |
       sed -n 's/^  "stopping_distance_m": \([^,]*\),*$/\1/p')
check "the program runs a preset found beside the library (from elsewhere)" '[ -n "$got" ] || cat "$T/err"'
check "its stopping distance is absim run --json's ($want)" 'awk -v a="$got" -v b="$want" "BEGIN { d = a - b; exit !(b != \"\" && d * d <= 1e-20 * b * b) }"'
HOME=$T/home LD_LIBRARY_PATH="$S/lib" "$T/runpreset" fig3-7-abs road.mu=7 2> "$T/err"
check "a bad assignment: the CLI's message, exit 1" '[ $? -eq 1 ] && grep -q "road.mu=7: 7 is out of range" "$T/err"'
# a checkout's binary run from another directory finds the checkout's presets
HOME=$T/home XDG_DATA_HOME= "$ABSIM" run fig3-2 --quiet --json "$T/c.json" 2> "$T/err"
check "checkout binary from elsewhere runs a bundled preset" '[ $? -eq 0 ] && grep -q "\"preset\": \"fig3-2\"" "$T/c.json" || cat "$T/err"'
HOME=$T/home XDG_DATA_HOME= "$ABSIM" presets > "$T/list"
check "checkout binary from elsewhere: presets listed [bundled]" 'grep -q "^default .*\[bundled\]$" "$T/list"'
cd "$ROOT"
cc -std=c11 -o "$T/runstatic" "$T/runpreset.c" -I"$S/include" "$S/lib/libabsim.a" \
   $(pkg-config --static --libs-only-other --libs-only-l absim | sed 's/-labsim//') 2> "$T/ccs.log"
check "the static twin links (pkg-config --static)" '[ $? -eq 0 ] || { cat "$T/ccs.log"; false; }'
check "the static program runs a preset" '[ -n "$("$T/runstatic" fig3-7-abs 2>/dev/null)" ]'
$MK uninstall PREFIX="$S" > /dev/null 2>&1
check "uninstall leaves no file" '[ -z "$(find "$S" -type f -o -type l)" ]'

echo "libabsim: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
