#!/bin/sh
# tests/plot.sh - `absim plot` through real gnuplot, on real runs.
# Needs $ABSIM (the binary) and gnuplot on PATH.  Exits nonzero on failure.
set -u

: "${ABSIM:?set ABSIM to the absim binary}"
case $ABSIM in
/*) ;;
*) ABSIM=$(pwd)/$ABSIM ;;
esac
if ! command -v gnuplot >/dev/null 2>&1; then
	echo "plot.sh: gnuplot is not installed (Debian: gnuplot-nox)" >&2
	exit 1
fi

T=$(mktemp -d "${TMPDIR:-/tmp}/absim-plot-test.XXXXXX") || exit 1
trap 'rm -rf "$T"' EXIT INT TERM
fails=0
checks=0

pass() { checks=$((checks + 1)); }
fail() {
	checks=$((checks + 1))
	fails=$((fails + 1))
	echo "FAIL: $*" >&2
}

# Two runs of the thesis manoeuvre on mu = 0.3 (MODEL.md S5), without and
# with ABS.  Presets written here so the test does not depend on which
# bundled presets exist.
cat >"$T/s5.ini" <<'EOF'
[preset]
description = plot test: mu 0.3, 100 m, 30 kgf, ABS off
[road]
mu = 0.3
[maneuver]
speed_kph = 50
radius_m = 100
pedal_kgf = 30
[abs]
mode = off
EOF
sed 's/^mode = off/mode = fixed/; s/ABS off/ABS fixed/' "$T/s5.ini" >"$T/s5abs.ini"

# Size of an empty plot (axes only) of the same terminal and size.
W=640
H=480
gnuplot -e "set terminal pngcairo size $W,$H; set output '$T/empty.png'; plot [0:1] [0:1] NaN notitle" \
	|| { echo "plot.sh: gnuplot cannot draw a PNG" >&2; exit 1; }
empty=$(wc -c <"$T/empty.png")

# Big-endian 32-bit integer at byte offset $2 of file $1.
be32() { od -A n -t u1 -j "$2" -N 4 "$1" | awk '{ print (($1 * 256 + $2) * 256 + $3) * 256 + $4 }'; }

check_png() { # FILE WHAT
	sig=$(od -A n -t x1 -N 8 "$1" | tr -d ' \n')
	[ "$sig" = 89504e470d0a1a0a ] || { fail "$2: not a PNG ($sig)"; return; }
	[ "$(od -A n -c -j 12 -N 4 "$1" | tr -d ' ')" = IHDR ] || { fail "$2: no IHDR"; return; }
	w=$(be32 "$1" 16)
	h=$(be32 "$1" 20)
	[ "$w" -eq $W ] && [ "$h" -eq $H ] || { fail "$2: PNG is ${w}x$h, not ${W}x$H"; return; }
	size=$(wc -c <"$1")
	[ "$size" -gt $((3 * empty)) ] || { fail "$2: PNG of $size bytes, an empty plot has $empty"; return; }
	pass
}

check_txt() { # FILE WHAT TEXT...
	f=$1
	what=$2
	shift 2
	for s in "$@"; do
		grep -qF -- "$s" "$f" || { fail "$what: '$s' not in the text plot"; return; }
	done
	pass
}

# Titles and axis labels of each kind, as they appear in a dumb plot.
texts() {
	case $1 in
	phase) echo "Phase plane: yaw acceleration against yaw rate|yaw rate r (rad/s)|yaw acceleration dr/dt (rad/s^2)" ;;
	rootlocus) echo "Root locus of the body Jacobian|Re lambda (1/s)|Im lambda (1/s)" ;;
	time) echo "Time histories|time t (s)|speed (m/s)|slip (-)|yaw rate (rad/s)|accel. (m/s^2)|pressure (MPa)" ;;
	slip) echo "Wheel slips, ABS phases and slip thresholds|time t (s)|slip ratio (-)|ABS phase|FL|RR" ;;
	path) echo "Trajectory and the initial circle at brake onset|X (m), along the initial heading|Y (m), to the right" ;;
	tire) echo "Tire curves, Fz 3825 N, mu_road 0.85|longitudinal slip s (-)|F_B/(mu_0 Fz) (-)|F_L/(mu_0 Fz) (-)" ;;
	brake) echo "Brake characteristic: pedal force to brake torque|pedal force (kgf)|brake torque (N m)|brake torque (kgf m)|rear brake torque (N m)" ;;
	esac
}

run_kinds="phase rootlocus time slip path"
all_kinds="$run_kinds tire brake"

# 1. Every kind to PNG and to text.
for k in $all_kinds; do
	if "$ABSIM" plot "$T/s5abs.ini" --kind $k --out "$T/$k.png" --size ${W}x$H 2>"$T/err"; then
		check_png "$T/$k.png" "--kind $k png"
	else
		fail "--kind $k png: exit $? ($(cat "$T/err"))"
	fi
	if "$ABSIM" plot "$T/s5abs.ini" --kind $k --out "$T/$k.txt" --size 120x45 2>"$T/err"; then
		old_ifs=$IFS
		IFS='|'
		# shellcheck disable=SC2046
		check_txt "$T/$k.txt" "--kind $k txt" $(texts $k) "s5abs"
		IFS=$old_ifs
		lines=$(wc -l <"$T/$k.txt")
		width=$(tr -d '\f' <"$T/$k.txt" | awk '{ if (length($0) > m) m = length($0) } END { print m }')
		if [ "$lines" -eq 45 ] && [ "$width" -eq 120 ]; then pass; else
			fail "--kind $k txt: ${width}x$lines characters, not 120x45"
		fi
	else
		fail "--kind $k txt: exit $? ($(cat "$T/err"))"
	fi
done

# 2. Overlays: every series carries its source's label.
for k in $all_kinds; do
	if "$ABSIM" plot "$T/s5.ini" "$T/s5abs.ini" --label "no ABS" --label "with ABS" --kind $k \
		--out "$T/ov_$k.txt" --script "$T/ov_$k.gp" 2>"$T/err"; then
		# Every plot clause names one of the two sources.  Not series of a
		# source: the damping-ratio line of the root locus, the grey
		# pre-braking part of the phase plane, the onset dots (explained
		# in the title when there are several sources).
		bad=$(grep -E "^(plot |     )\\$" "$T/ov_$k.gp" | grep -v "damping ratio 0.5" |
			grep -v -e "_onset using 1:2 with points .* notitle" |
			grep -v -e "_phase using 1:2 with lines lw 1 lc rgb '#aaaaaa' \(title 'before brake onset'\|notitle\)" |
			grep -v -e "title 'no ABS" -e "title 'with ABS" | head -n 1)
		n1=$(grep -c "title 'no ABS" "$T/ov_$k.gp")
		n2=$(grep -c "title 'with ABS" "$T/ov_$k.gp")
		if [ -z "$bad" ] && [ "$n1" -gt 0 ] && [ "$n2" -gt 0 ]; then pass; else
			fail "--kind $k overlay: series without a label ($bad) or counts $n1/$n2"
		fi
		# The labels are also in the text plot (phase and path keys are short).
		case $k in phase | path | rootlocus)
			check_txt "$T/ov_$k.txt" "--kind $k overlay txt" "no ABS" "with ABS" ;;
		esac
	else
		fail "--kind $k overlay: exit $? ($(cat "$T/err"))"
	fi
done

# 3. --from a CSV written by `absim run` gives the same plot as the preset.
if "$ABSIM" run "$T/s5abs.ini" --quiet --csv "$T/run.csv" 2>"$T/err"; then
	for k in $run_kinds; do
		"$ABSIM" plot "$T/s5abs.ini" --kind $k --label L --out "$T/a_$k.txt" --script "$T/a_$k.gp" 2>"$T/err" ||
			fail "--kind $k preset: exit $?"
		"$ABSIM" plot --from "$T/run.csv" --kind $k --label L --out "$T/b_$k.txt" --script "$T/b_$k.gp" 2>"$T/err" ||
			fail "--kind $k --from: exit $?"
		grep -v "^set output" "$T/a_$k.gp" >"$T/a_$k.body"
		grep -v "^set output" "$T/b_$k.gp" >"$T/b_$k.body"
		if cmp -s "$T/a_$k.body" "$T/b_$k.body" && cmp -s "$T/a_$k.txt" "$T/b_$k.txt"; then pass; else
			fail "--kind $k: --from the CSV of absim run differs from the preset"
		fi
	done
	# Default labels: the preset name and the CSV file name.
	"$ABSIM" plot "$T/s5abs.ini" --from "$T/run.csv" --kind phase --script "$T/lab.gp" --out "$T/lab.txt" 2>"$T/err"
	if grep -q "title 's5abs'" "$T/lab.gp" && grep -q "title 'run.csv'" "$T/lab.gp"; then pass; else
		fail "default labels: not the preset name and the CSV file name"
	fi
else
	fail "absim run --csv: exit $? ($(cat "$T/err"))"
fi

# 4. gnuplot absent from PATH: exit 3 and the message, no output file.
for k in phase tire; do
	PATH=/nonexistent "$ABSIM" plot "$T/s5.ini" --kind $k --out "$T/nogp.png" >"$T/out" 2>"$T/err"
	rc=$?
	if [ $rc -eq 3 ] && grep -qxF "absim: gnuplot not found on PATH; install gnuplot (Debian: gnuplot-nox)" "$T/err" &&
		[ ! -e "$T/nogp.png" ]; then pass; else
		fail "no gnuplot (--kind $k): exit $rc, stderr: $(cat "$T/err")"
	fi
done

# 5. --script alone writes the script and needs no gnuplot; gnuplot can draw it.
if PATH=/nonexistent "$ABSIM" plot "$T/s5.ini" --kind path --script "$T/only.gp" 2>"$T/err" &&
	gnuplot -e "set terminal dumb size 100,35" "$T/only.gp" >"$T/only.txt" 2>"$T/err2"; then
	check_txt "$T/only.txt" "--script alone" "Trajectory and the initial circle at brake onset"
else
	fail "--script alone: $(cat "$T/err" "$T/err2" 2>/dev/null)"
fi

# 6. SVG by extension.
if "$ABSIM" plot "$T/s5.ini" --kind phase --out "$T/p.svg" 2>"$T/err" && grep -q "<svg" "$T/p.svg"; then
	pass
else
	fail "--out .svg: $(cat "$T/err")"
fi

# 7. Errors and their exit codes.
expect() { # RC WHAT ARGS...
	want=$1
	what=$2
	shift 2
	"$ABSIM" "$@" >"$T/out" 2>"$T/err"
	rc=$?
	if [ $rc -eq "$want" ] && grep -q "^absim: " "$T/err"; then pass; else
		fail "$what: exit $rc (want $want), stderr: $(cat "$T/err")"
	fi
}
printf 't_s,r_radps\n0,0.1\n1,abc\n' >"$T/bad.csv"
printf 't_s,r_radps,rdot_radps2\n' >"$T/empty.csv"
expect 2 "no --kind" plot "$T/s5.ini" --out "$T/x.png"
expect 2 "unknown kind" plot "$T/s5.ini" --kind spiral --out "$T/x.png"
expect 2 "no source" plot --kind phase --out "$T/x.png"
expect 2 "unknown extension" plot "$T/s5.ini" --kind brake --out "$T/x.jpg2"
expect 2 "bad --size" plot "$T/s5.ini" --kind brake --out "$T/x.png" --size 100
expect 2 "too many labels" plot "$T/s5.ini" --kind brake --label a --label b --out "$T/x.png"
expect 2 "tire from a CSV" plot --from "$T/run.csv" --kind tire --out "$T/x.png"
expect 2 "unknown preset" plot "$T/nosuch.ini" --kind phase --out "$T/x.png"
expect 2 "bad --set" plot "$T/s5.ini" --kind phase --set road.mu_peek=1 --out "$T/x.png"
expect 2 "malformed CSV" plot --from "$T/bad.csv" --kind phase --out "$T/x.png"
expect 2 "CSV without the columns" plot --from "$T/bad.csv" --kind path --out "$T/x.png"
expect 2 "CSV without rows" plot --from "$T/empty.csv" --kind phase --out "$T/x.png"
expect 3 "unreadable CSV" plot --from "$T/nosuch.csv" --kind phase --out "$T/x.png"
expect 3 "output directory missing" plot "$T/s5.ini" --kind brake --out "$T/nodir/x.png"
expect 3 "gnuplot error (unknown terminal)" plot "$T/s5.ini" --kind brake --term nosuchterminal --out "$T/x.out"
grep -q "gnuplot" "$T/err" && pass || fail "gnuplot's error is not shown: $(cat "$T/err")"
"$ABSIM" plot --from "$T/bad.csv" --kind phase --out "$T/x.png" 2>"$T/err"
grep -qF "bad.csv:3: column r_radps: not a number" "$T/err" && pass ||
	fail "CSV error without FILE:LINE: $(cat "$T/err")"
[ ! -e "$T/x.png" ] && [ ! -e "$T/x.out" ] && pass || fail "a failed plot left an output file"
leftover=$(find "$T" -name '.*.??????' | head -n 1)
[ -z "$leftover" ] && pass || fail "temporary file left behind: $leftover"

# 8. Without --out and without a display: the dumb terminal on stdout.
if DISPLAY= "$ABSIM" plot "$T/s5.ini" --kind phase --size 90x30 >"$T/stdout.txt" 2>"$T/err"; then
	check_txt "$T/stdout.txt" "dumb on stdout" "Phase plane: yaw acceleration against yaw rate" "yaw rate r (rad/s)"
else
	fail "dumb on stdout: exit $?"
fi

echo "plot.sh: $((checks - fails)) passed, $fails failed"
[ $fails -eq 0 ]
