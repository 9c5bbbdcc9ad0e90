#!/bin/sh
# No-number-change test: every bundled preset's JSON summary and thinned CSV
# time history (the commands of scripts/golden-update) against the reference
# outputs in tests/golden/, number by number at the printed precision:
# equal when |a - b| <= 1e-8 * max(|a|, |b|) (one unit of the 9th significant
# digit at most), empty fields equal only to empty fields, every other token
# (keys, strings, booleans, null, the CSV header) exactly equal.  Timing
# fields (solver.wall_s) are skipped.  An intended change of numbers
# regenerates tests/golden/ with scripts/golden-update.  Needs $ABSIM.
set -u
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
cd "$(dirname "$0")/.."
G=tests/golden
dt=0.25
. tests/lib/common.sh

# compare KIND REF NEW: prints the differences, exit 1 on any.
compare() {
	awk -v kind="$1" -v ref="$2" -v new="$3" '
	function abs(x) { return x < 0 ? -x : x }
	function isnum(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
	function same(a, b,   x, y, m) {
		if (a == b) return 1
		if (!isnum(a) || !isnum(b)) return 0
		x = a + 0; y = b + 0
		m = abs(x) > abs(y) ? abs(x) : abs(y)
		return abs(x - y) <= 1e-8 * m
	}
	# JSON tokens of file f into tok[], count returned; the value after
	# a timing key becomes "(timing)".
	function jsontok(f, tok,   line, n, t, skip, skiptruth) {
		n = 0; skip = 0
		while ((getline line < f) > 0) {
			while (line != "") {
				if (match(line, /^[ \t\r]+/)) { line = substr(line, RLENGTH + 1); continue }
				if (match(line, /^"([^"\\]|\\.)*"/) || match(line, /^[-+0-9.eE]+/) ||
				    match(line, /^(true|false|null)/) || match(line, /^./)) {
					t = substr(line, 1, RLENGTH); line = substr(line, RLENGTH + 1)
				}
				if (t == ":" || t == ",") continue
				# "truth" (on|off) came after the references were
				# made: its key and value are not compared
				if (t == "\"truth\"") { skiptruth = 1; continue }
				# "absim_version" changes with every commit
				if (t == "\"absim_version\"") { skiptruth = 1; continue }
				# so did "abs_plugin" (null unless abs.mode = plugin)
				if (t == "\"abs_plugin\"") { skiptruth = 1; continue }
				if (skiptruth) { skiptruth = 0; continue }
				if (skip && t != "") { t = "(timing)"; skip = 0 }
				if (t == "\"wall_s\"") skip = 1
				tok[++n] = t
			}
		}
		close(f)
		return n
	}
	function csvrows(f, row,   line, n) {
		n = 0
		while ((getline line < f) > 0) { sub(/\r$/, "", line); row[++n] = line }
		close(f)
		return n
	}
	BEGIN {
		bad = 0
		if (kind == "json") {
			na = jsontok(ref, A); nb = jsontok(new, B)
			if (na != nb) { print "  " new ": " nb " tokens, reference " na; exit 1 }
			for (i = 1; i <= na; i++)
				if (!same(A[i], B[i])) {
					if (bad++ < 5) print "  token " i " (after " A[i - 1] "): " B[i] ", reference " A[i]
				}
		} else {
			na = csvrows(ref, A); nb = csvrows(new, B)
			if (na != nb) { print "  " nb " rows, reference " na; bad++ }
			if (A[1] != B[1]) { print "  header differs"; exit 1 }
			split(A[1], H, ",")
			for (i = 2; i <= na && i <= nb; i++) {
				fa = split(A[i], a, ","); fb = split(B[i], b, ",")
				if (fa != fb) { print "  row " i ": " fb " fields, reference " fa; bad++; continue }
				for (j = 1; j <= fa; j++)
					if (!same(a[j], b[j])) {
						if (bad++ < 5) print "  row " i " (t_s " a[1] ") " H[j] ": " b[j] ", reference " a[j]
					}
			}
		}
		if (bad) { print "  " bad " differences"; exit 1 }
	}'
}

n=0
for ref in "$G"/*.json; do
	name=$(basename "$ref" .json)
	n=$((n + 1))
	if [ ! -f "presets/$name.ini" ]; then bad "$name: reference without a bundled preset"; continue; fi
	"$ABSIM" run "presets/$name.ini" --quiet --json "$T/$name.json" 2> "$T/err" || { bad "$name: run failed: $(cat "$T/err")"; continue; }
	if compare json "$ref" "$T/$name.json"; then ok; else bad "$name: JSON differs from $ref"; fi
	"$ABSIM" run "presets/$name.ini" --quiet --dt-out $dt --csv "$T/$name.csv" 2> "$T/err" || { bad "$name: CSV run failed: $(cat "$T/err")"; continue; }
	if compare csv "$G/$name.csv" "$T/$name.csv"; then ok; else bad "$name: CSV differs from $G/$name.csv"; fi
done
for p in presets/*.ini; do
	[ -f "$G/$(basename "$p" .ini).json" ] || bad "$p: no reference in $G (scripts/golden-update)"
done
[ "$n" -gt 0 ] || bad "no reference outputs in $G"

# The comparison itself must see a change in the 8th digit and must not see
# a -0, a CRLF ending or the last digit of the 9.
printf 't_s,x\n1,2.00000001\n' > "$T/r.csv"
printf 't_s,x\r\n1,2.000000011\r\n' > "$T/s.csv"
if compare csv "$T/r.csv" "$T/s.csv" > /dev/null; then ok; else bad "compare: 9th-digit change counted"; fi
printf 't_s,x\n1,2.0000001\n' > "$T/s.csv"
if compare csv "$T/r.csv" "$T/s.csv" > /dev/null; then bad "compare: 8th-digit change missed"; else ok; fi
printf 't_s,x\n1,\n' > "$T/s.csv"
if compare csv "$T/r.csv" "$T/s.csv" > /dev/null; then bad "compare: empty field equal to a number"; else ok; fi
printf '{"a": -0, "solver": {"wall_s": 0.1}}\n' > "$T/r.json"
printf '{"a": 0, "solver": {"wall_s": 7}}\n' > "$T/s.json"
if compare json "$T/r.json" "$T/s.json" > /dev/null; then ok; else bad "compare: -0 or wall_s counted"; fi
printf '{"a": 0, "solver": {"wall_s": 7}, "b": null}\n' > "$T/s.json"
if compare json "$T/r.json" "$T/s.json" > /dev/null; then bad "compare: extra key missed"; else ok; fi

echo "golden: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
