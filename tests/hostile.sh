#!/bin/sh
# tests/hostile.sh - the hostile-input corpus: every file of
# tests/hostile/ (presets *.ini given to `absim run`, CSV files *.csv given
# to `absim plot --from`), every line of tests/hostile/args.txt (options
# after `absim run default`), and inputs made here at test time (endless
# devices, a FIFO fed forever, a file that cannot be read, files larger than
# the limits: nothing of megabytes is committed).
#
# Each case runs under `timeout 20` in an empty scratch directory.  It
# passes when it either ran (exit 0; exit 1 with "simulation failed" counts
# as a run that ended) or was refused with exit 2 and a message naming where:
# "absim: FILE:LINE: ...", "absim: --set ...: ..." or "absim: --OPTION
# VALUE: ..." (only a file that cannot be read at all may be "FILE: reason").
# It fails on a timeout (a hang), an exit by a signal or >= 128 (a crash),
# a sanitizer report (under make check-sanitize), control characters in the
# message, or any file left in the scratch directory besides the output
# asked for.  Prints the counts of outcomes and the closing line
# "hostile: N passed, N failed".
set -u

ABSIM=${ABSIM:-./absim}
case $ABSIM in /*) ;; *) ABSIM=$(pwd)/$ABSIM ;; esac
top=$(pwd)
dir=$top/tests/hostile

work=$(mktemp -d "${TMPDIR:-/tmp}/absim-hostile.XXXXXX")
feeder=
cleanup() {
	[ -n "$feeder" ] && kill "$feeder" 2>/dev/null
	rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 1' INT TERM
cwd=$work/cwd
mkdir "$cwd"

pass=0
fail=0
n_ran=0
n_simfail=0
n_refused=0
n_readerr=0
n_noline=0

bad() {
	fail=$((fail + 1))
	echo "FAIL - $1"
	head -c 600 "$work/err" | sed 's/^/  | /'
}

# run_case NAME SUBJECT OUTPUT -- ARGS...: SUBJECT is the path the message
# must name (or "-" for none); OUTPUT the file the command may leave.
run_case() {
	name=$1
	subject=$2
	output=$3
	shift 4
	(cd "$cwd" && exec timeout 20 "$ABSIM" "$@") >"$work/out" 2>"$work/err" </dev/null
	rc=$?
	first=$(head -n 1 "$work/err")
	if [ "$rc" -eq 124 ]; then
		bad "$name: no end within 20 s"
	elif [ "$rc" -ge 125 ]; then
		bad "$name: crashed (status $rc)"
	elif grep -Eq 'AddressSanitizer|LeakSanitizer|runtime error:|UndefinedBehaviorSanitizer' "$work/err"; then
		bad "$name: sanitizer report"
	elif LC_ALL=C grep -q '[[:cntrl:]]' "$work/err" 2>/dev/null &&
	     LC_ALL=C tr -d '\n\t' <"$work/err" | LC_ALL=C grep -q '[[:cntrl:]]'; then
		bad "$name: control characters in the message"
	elif [ "$rc" -eq 0 ]; then
		n_ran=$((n_ran + 1))
		pass=$((pass + 1))
	elif [ "$rc" -eq 1 ] && printf '%s\n' "$first" | grep -q 'simulation failed'; then
		n_simfail=$((n_simfail + 1))
		pass=$((pass + 1))
	elif [ "$rc" -eq 2 ]; then
		case $first in
		"absim: $subject:"[0-9]*": "*|"absim: --set "*": "*|"absim: --dt-out "*": "*)
			n_refused=$((n_refused + 1))
			pass=$((pass + 1)) ;;
		"absim: ${subject##*/}: no column "*|"absim: ${subject##*/}: the run has no rows")
			# plot's checks of the whole table name the file, no line
			n_noline=$((n_noline + 1))
			pass=$((pass + 1)) ;;
		"absim: $subject: No such file or directory"|"absim: $subject: Is a directory"|\
		"absim: $subject: Input/output error"|"absim: $subject: Permission denied")
			n_readerr=$((n_readerr + 1))
			pass=$((pass + 1)) ;;
		*)
			bad "$name: exit 2 without FILE:LINE or the option: $first" ;;
		esac
	else
		bad "$name: exit $rc"
	fi
	[ -n "$output" ] && rm -f "$cwd/$output"
	left=$(ls -A "$cwd")
	if [ -n "$left" ]; then
		bad "$name: left files behind: $left"
		rm -rf "$cwd" && mkdir "$cwd"
	fi
}

# The committed corpus
for f in "$dir"/*.ini; do
	run_case "$(basename "$f")" "$f" run.json -- run "$f" -q --json run.json
done
for f in "$dir"/*.csv; do
	run_case "$(basename "$f")" "$f" plot.txt -- plot --kind time --from "$f" --out plot.txt
done
n=0
while IFS= read -r line; do
	case $line in '#'*|'') continue ;; esac
	n=$((n + 1))
	# shellcheck disable=SC2086
	run_case "args.txt:$n: $line" - "" -- run "$top/presets/default.ini" -q $line
done <"$dir/args.txt"

# Made at test time: endless, unreadable, huge
gen=$work/gen
mkdir "$gen"
for dev in /dev/zero /dev/urandom; do
	run_case "run $dev" "$dev" "" -- run "$dev" -q
	run_case "show $dev" "$dev" "" -- show "$dev"
	run_case "plot --from $dev" "$dev" plot.txt -- plot --kind time --from "$dev" --out plot.txt
done
run_case "run /proc/self/mem (EIO)" /proc/self/mem "" -- run /proc/self/mem -q
run_case "run a directory" "$gen/" "" -- run "$gen/" -q
run_case "run a missing file" "$gen/missing.ini" "" -- run "$gen/missing.ini" -q
mkfifo "$gen/fifo.ini"
(yes '; an endless FIFO of comments' >"$gen/fifo.ini" 2>/dev/null) &
feeder=$!
run_case "run an endless FIFO" "$gen/fifo.ini" "" -- run "$gen/fifo.ini" -q
kill "$feeder" 2>/dev/null
wait "$feeder" 2>/dev/null
feeder=
mkfifo "$gen/fifo.csv"
(yes '1,2,3' >"$gen/fifo.csv" 2>/dev/null) &
feeder=$!
run_case "plot --from an endless FIFO" "$gen/fifo.csv" plot.txt -- plot --kind time --from "$gen/fifo.csv" --out plot.txt
kill "$feeder" 2>/dev/null
wait "$feeder" 2>/dev/null
feeder=
# 2 MiB of comments: past the 1 MiB limit; just under it: runs
awk 'BEGIN { for (i = 0; i < 40000; i++) print "; a comment line to fill the file up to two MiB" }' >"$gen/huge.ini"
run_case "run a 2 MiB preset" "$gen/huge.ini" "" -- run "$gen/huge.ini" -q
awk 'BEGIN { for (i = 0; i < 20000; i++) print "; a comment line to fill the file up to one MiB" }' >"$gen/big.ini"
printf '[road]\nmu = 0.5\n' >>"$gen/big.ini"
run_case "run a 0.96 MiB preset" "$gen/big.ini" "" -- run "$gen/big.ini" -q
awk 'BEGIN { printf "[road]\nmu = 0.3 ; "; for (i = 0; i < 100000; i++) printf "x"; print "" }' >"$gen/longline.ini"
run_case "run a 100000-character line" "$gen/longline.ini" "" -- run "$gen/longline.ini" -q
# a 6 MB valid CSV (a long run's worth of rows)
head -n 1 "$top/tests/fuzz/corpus/csv/run.csv" >"$gen/long.csv"
awk -F, 'NR == 2 { for (i = 0; i < 6000; i++) { $1 = i * 0.01; OFS = ","; print } }' \
	"$top/tests/fuzz/corpus/csv/run.csv" >>"$gen/long.csv"
run_case "plot --from a 6000-row CSV" "$gen/long.csv" plot.txt -- plot --kind time --from "$gen/long.csv" --out plot.txt
# a --set value of 100000 characters
long=$(awk 'BEGIN { for (i = 0; i < 100000; i++) printf "9" }')
run_case "--set with a 100000-character value" - "" -- run "$top/presets/default.ini" -q --set "road.mu=$long"

# One named regression test per hostile-input finding handled here, on the
# real binary (the unit tests test_sim.c / test_preset.c hold the rest).
expect() {  # expect NAME RC MESSAGE-PREFIX -- ARGS...
	name=$1
	want_rc=$2
	want=$3
	shift 4
	(cd "$cwd" && exec timeout 20 "$ABSIM" "$@") >"$work/out" 2>"$work/err" </dev/null
	rc=$?
	if [ "$rc" = "$want_rc" ] && case $(head -n 1 "$work/err") in "$want"*) true ;; *) false ;; esac; then
		pass=$((pass + 1))
		echo "ok - $name"
	else
		bad "$name: status $rc, want $want_rc and '$want'"
	fi
	rm -f "$cwd"/*
}
D=$top/presets/default.ini
expect "finding2: --dt-out 21474836.48 refused, no SIGFPE" 2 "absim: --dt-out 21474836.48: " -- run "$D" -q --dt-out 21474836.48
expect "finding2: stab_dt_s 21474836.48 refused, no SIGFPE" 2 "absim: --set solver.stab_dt_s=21474836.48: " -- run "$D" -q --set solver.stab_dt_s=21474836.48
expect "finding2: period_s 2^-39 refused, no SIGFPE" 2 "absim: --set abs.period_s=2.3283064365386963e-12: " -- run "$D" -q --set abs.period_s=2.3283064365386963e-12
expect "finding2: --dt-out 3600 (longer than the run) runs" 0 "" -- run "$D" -q --dt-out 3600
expect "finding4: run /dev/zero" 2 "absim: /dev/zero:1: NUL character in line" -- run /dev/zero -q
expect "finding4: show /dev/zero" 2 "absim: /dev/zero:1: NUL character in line" -- show /dev/zero
# random bytes may start with a comment or an empty line: the error's line
# is then not 1, but it is always FILE:LINE
expect "finding4: run /dev/urandom" 2 "absim: /dev/urandom:" -- run /dev/urandom -q
if head -n 1 "$work/err" | grep -q '^absim: /dev/urandom:[0-9][0-9]*: '; then
	pass=$((pass + 1)); echo "ok - finding4: run /dev/urandom names the line"
else
	bad "finding4: run /dev/urandom: no FILE:LINE in '$(head -n 1 "$work/err")'"
fi
expect "finding4: plot --from /dev/zero" 2 "absim: /dev/zero:1: " -- plot --kind time --from /dev/zero --out p.txt
expect "finding7: t_end_s 1e9 refused" 2 "absim: --set maneuver.t_end_s=1e9: " -- run "$D" -q --set maneuver.t_end_s=1e9 --set maneuver.pedal_kgf=0
expect "finding7: trim_time_s 1e9 refused" 2 "absim: --set maneuver.trim_time_s=1e9: " -- run "$D" -q --set maneuver.trim_time_s=1e9
expect "finding7: brake_start_s 1e9 refused" 2 "absim: --set maneuver.brake_start_s=1e9: " -- run "$D" -q --set maneuver.brake_start_s=1e9
expect "finding7: abs.period_s 1e-7 refused" 2 "absim: --set abs.period_s=1e-7: " -- run "$D" -q --set abs.period_s=1e-7
expect "finding7: h_analytic_s 1e-9 refused" 2 "absim: --set solver.h_analytic_s=1e-9: " -- run "$D" -q --set solver.wheel=analytic --set solver.h_analytic_s=1e-9
expect "finding7: mass 2.394e-4 refused" 2 "absim: --set vehicle.mass_kg=2.394e-4: " -- run "$D" -q --set vehicle.mass_kg=2.394e-4
expect "finding7: mass 4e-320 (denormal) refused" 2 "absim: --set vehicle.mass_kg=4e-320: '4e-320' is too small" -- run "$D" -q --set vehicle.mass_kg=4e-320
printf '[maneuver]\nspeed_kph = 50\nradius_m = 10\n' >"$gen/turn.ini"
expect "finding11: the turn-radius check names FILE:LINE" 2 "absim: $gen/turn.ini:3: maneuver.radius_m = 10" -- run "$gen/turn.ini" -q
expect "finding11: --dt-out 1e-9 is blamed on --dt-out" 2 "absim: --dt-out 1e-9: " -- run "$D" -q --dt-out 1e-9
printf '[vehicle]\nmass_kg = 0x514\n' >"$gen/hex.ini"
expect "finding11: hex refused" 2 "absim: $gen/hex.ini:2: vehicle.mass_kg: '0x514' is not a decimal number" -- run "$gen/hex.ini" -q
expect "finding11: rtol 1e-12 refused" 2 "absim: --set solver.rtol=1e-12: " -- run "$D" -q --set solver.rtol=1e-12 --set solver.atol=1e-14
# finding 6: the same summary for every output interval
ok6=1
for preset in default fig3-11b; do
	(cd "$cwd" && "$ABSIM" run "$top/presets/$preset.ini" -q --json ref.json) || ok6=0
	for dt in 0.005 0.1 1 20; do
		(cd "$cwd" && "$ABSIM" run "$top/presets/$preset.ini" -q --dt-out "$dt" --json dt.json) || ok6=0
		grep -v '"wall_s"\|"solver"' "$cwd/ref.json" >"$work/a"
		grep -v '"wall_s"\|"solver"' "$cwd/dt.json" >"$work/b"
		cmp -s "$work/a" "$work/b" || { ok6=0; echo "  $preset --dt-out $dt: JSON differs"; }
	done
	rm -f "$cwd"/*
done
if [ "$ok6" = 1 ]; then
	pass=$((pass + 1))
	echo "ok - finding6: the same JSON metrics for --dt-out 0.005, 0.01, 0.1, 1 and 20"
else
	fail=$((fail + 1))
	echo "FAIL - finding6: the JSON depends on --dt-out"
fi

# status 3 for a lost summary wins over
# absim test's failed check (4); r13h fails on default (hand-wheel checks)
(cd "$cwd" && exec timeout 60 "$ABSIM" test r13h "$D" -j 2) >/dev/full 2>"$work/err" </dev/null
rc=$?
if [ "$rc" = 3 ] && grep -q '^absim: standard output: No space left on device' "$work/err"; then
	pass=$((pass + 1)); echo "ok - audit2: absim test r13h > /dev/full is status 3, not 4"
else
	bad "audit2: absim test r13h > /dev/full: status $rc, want 3"
fi

# --yrange: a span past DBL_MAX was passed to gnuplot (warnings, exit 0);
# an end close to the other was rounded by "%.10g" into an empty range
# that gnuplot refused (exit 3)
"$ABSIM" run "$D" -q --csv "$gen/run.csv" || bad "audit2: absim run --csv"
expect "audit2: --yrange -1e308:1e308 refused (span overflows)" 2 "absim: --yrange -1e308:1e308: the span overflows" -- plot --kind slip --from "$gen/run.csv" --term dumb --yrange -1e308:1e308
expect "audit2: --xrange 1:1 refused with its value" 2 "absim: --xrange 1:1: the low end must be below the high end" -- plot --kind time --from "$gen/run.csv" --term dumb --xrange 1:1
expect "audit2: --yrange 1:1.000000000000001 reaches gnuplot unrounded" 0 "" -- plot --kind time --from "$gen/run.csv" --term dumb --yrange 1:1.000000000000001

# r13h: v_max 15 km/h ran the "high-speed" lock checks at 12 km/h, where no
# lock can count (15 km/h), and passed them; mu_low above mu_high ran
expect "audit2: r13h refuses v_max 15 km/h" 2 "absim: test r13h: vehicle.v_max_kph = 15: " -- test r13h "$D" --set vehicle.v_max_kph=15
expect "audit2: r13h refuses v_max 1 km/h (was exit 1 from a derived run)" 2 "absim: test r13h: vehicle.v_max_kph = 1: " -- test r13h "$D" --set vehicle.v_max_kph=1
expect "audit2: r13h refuses test.mu_low >= test.mu_high" 2 "absim: test r13h: test.mu_low = 2 must be below test.mu_high = 0.01" -- test r13h "$D" --set test.mu_low=2 --set test.mu_high=0.01

# "vehicle reversed before stopping" on split-mu (r13h's split run with
# test.mu_low=0.1 and solver.wheel=analytic, or this 0.01 | 2 road) is a
# spin, not a solver fault: the message says so (sideslip past 90 deg);
# a car that rolls to rest before brake onset is not called a spin
expect "audit2: a spin on split-mu is reported as one" 1 "absim: default: simulation failed: vehicle reversed before stopping: " -- run "$D" -q --set road.mu_left=0.01 --set road.mu_right=2
(cd "$cwd" && "$ABSIM" run "$D" -q --set road.mu_left=0.01 --set road.mu_right=2) 2>&1 | grep -q 'sideslip -\{0,1\}[0-9]* deg: the car spun)' &&
	(cd "$cwd" && "$ABSIM" run "$D" -q --set maneuver.radius_m=0 --set vehicle.c_rr=0.5 \
		--set maneuver.brake_start_s=10 --set maneuver.t_end_s=20) 2>&1 | grep -q 'sideslip -\{0,1\}[0-9]* deg)$'
if [ $? = 0 ]; then
	pass=$((pass + 1)); echo "ok - audit2: the reversal message tells a spin from a roll to rest"
else
	bad "audit2: the reversal message does not tell a spin (sideslip, speed)"
fi

# road.transition_m: 1e-7 and 1e-5 m failed in IDA (error test at h ~1e-11
# s), 1e-300 m made a ramp end equal to its start (S + T == S); shorter
# than 1 mm is refused; 1 mm runs with both wheel variants
expect "audit2: road.transition_m 1e-7 refused" 2 "absim: --set road.transition_m=1e-7: road.transition_m = 1e-07: a ramp is at least 0.001 m long" -- run "$D" -q --set "road.segments=0:0.8 5:0.2" --set road.transition_m=1e-7
expect "audit2: road.transition_m 1e-300 refused" 2 "absim: --set road.transition_m=1e-300: " -- run "$D" -q --set "road.segments=0:0.8 5:0.2" --set road.transition_m=1e-300
printf '[road]\nsegments = 0:0.8 5:0.2\ntransition_m = 1e-5\n' >"$gen/ramp.ini"
expect "audit2: road.transition_m 1e-5 refused with FILE:LINE" 2 "absim: $gen/ramp.ini:3: road.transition_m = 1e-05: " -- run "$gen/ramp.ini" -q
for w in ida analytic; do
	expect "audit2: a 1 mm ramp on seven boundaries runs ($w)" 0 "" -- run "$D" -q --set solver.wheel=$w --set maneuver.radius_m=0 --set maneuver.speed_kph=300 --set "road.segments=0:0.8 5:0.2 10:0.8 15:0.2 20:0.8 30:0.1 40:1.2" --set road.transition_m=1e-3
done

# abs.wheel_teeth: 0.5 or 1e-300 teeth ran with a sensor frozen at its
# first reading (no edge in a run): a whole number is required
expect "audit2: abs.wheel_teeth 1e-300 refused" 2 "absim: --set abs.wheel_teeth=1e-300: abs.wheel_teeth = 1e-300: a whole number of teeth" -- run "$D" -q --set abs.wheel_teeth=1e-300
expect "audit2: abs.wheel_teeth 1.5 refused" 2 "absim: --set abs.wheel_teeth=1.5: " -- run "$D" -q --set abs.wheel_teeth=1.5
expect "audit2: abs.wheel_teeth 1 runs" 0 "" -- run "$D" -q --set abs.wheel_teeth=1 --set abs.mode=adaptive

# plot --kind iso7975: a table where no case ran went to gnuplot ("x range
# is invalid", exit 3); the sweep kinds passed --yrange 1:0 and spans past
# DBL_MAX to gnuplot, and rounded the ends to 9 digits
(cd "$cwd" && "$ABSIM" test iso7975 "$D" --set test.stops=1 --out "$gen/iso.csv" >/dev/null) ||
	bad "audit2: absim test iso7975 --out"
awk -F, 'BEGIN { OFS = "," } /^#/ || /^id,/ { print; next } { $6 = "failed"; print }' \
	"$gen/iso.csv" >"$gen/iso-failed.csv"
expect "audit2: plot --kind iso7975 of a table where no case ran" 2 "absim: $gen/iso-failed.csv: no case to plot" -- plot --kind iso7975 --from "$gen/iso-failed.csv" --term dumb
expect "audit2: plot --kind iso7975 --yrange 1:0 refused" 2 "absim: --yrange 1:0: the low end must be below the high end" -- plot --kind iso7975 --from "$gen/iso.csv" --term dumb --yrange 1:0
expect "audit2: plot --kind iso7975 --xrange -1e308:1e308 refused" 2 "absim: --xrange -1e308:1e308: the span overflows" -- plot --kind iso7975 --from "$gen/iso.csv" --term dumb --xrange -1e308:1e308
expect "audit2: plot --kind iso7975 --yrange 1:1.000000000000001 unrounded" 0 "" -- plot --kind iso7975 --from "$gen/iso.csv" --term dumb --yrange 1:1.000000000000001

# r13h with maneuver.v_stop_mps = 10 (36 km/h): every k, z and epsilon was
# nan and the checks FAILed on nan; refused (times are taken to 15 km/h)
expect "audit2: r13h refuses a stop criterion above 15 km/h" 2 "absim: test r13h: maneuver.v_stop_mps = 10: " -- test r13h "$D" --set maneuver.v_stop_mps=10

echo "hostile: outcomes: $n_ran ran, $n_simfail simulation failed (ended), $n_refused refused with FILE:LINE or the option, $n_readerr unreadable, $n_noline CSV tables refused by name (no line)"
echo "hostile: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
