#!/bin/sh
# The option layer (opts.h) as every command sees it: "--opt=value" and
# "--opt value" give the same result for every option of every command,
# -h/--help print the command's usage on stdout and exit 0, "--" ends the
# options, a missing value (or one that is another option) is an error
# naming the option, unknown options and abbreviations are refused, and the
# top-level help lists every option of every command.  Needs $ABSIM.
set -u
TESTS=$(cd "$(dirname "$0")" && pwd)
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
cd "$(dirname "$0")/.."
. "$TESTS/lib/common.sh"

COMMANDS="run tui plot show presets sweep test"

# ---- --help and -h -----------------------------------------------------
for c in $COMMANDS; do
	for h in --help -h; do
		"$ABSIM" $c $h > "$T/h.out" 2> "$T/h.err"
		rc=$?
		check "$c $h: exit 0" '[ $rc -eq 0 ]'
		check "$c $h: usage on stdout" 'grep -q "^usage: absim $c" "$T/h.out" && grep -q -- "--help" "$T/h.out"'
		check "$c $h: nothing on stderr" '[ ! -s "$T/h.err" ]'
	done
	"$ABSIM" help $c > "$T/h2.out"; check "help $c" '[ $? -eq 0 ] && cmp -s "$T/h.out" "$T/h2.out"'
	# --help wins wherever it stands, even after a preset
	"$ABSIM" $c default --help > "$T/h.out" 2>&1; check "$c PRESET --help: exit 0" '[ $? -eq 0 ]'
done
"$ABSIM" --help > "$T/top"; check "absim --help exit 0" '[ $? -eq 0 ]'
"$ABSIM" help nosuch 2> "$T/err"; check "help of an unknown command: exit 2" '[ $? -eq 2 ]'
"$ABSIM" 2> "$T/err"; check "no command: exit 2, usage on stderr" '[ $? -eq 2 ] && grep -q "^usage:" "$T/err"'
"$ABSIM" --frob 2> "$T/err"; check "unknown top-level option: exit 2, named" '[ $? -eq 2 ] && grep -q -- "--frob" "$T/err"'

# every option of every command is in the top-level help, and each has a
# case below (a new option without one fails here)
CASES="run:--set run:--csv run:--json run:--dt-out run:--quiet show:--set presets:--keys
tui:--set tui:--compare tui:--compare-abs tui:--set-a tui:--set-b tui:--lesson tui:--plots plot:--from plot:--kind plot:--label plot:--out plot:--size plot:--term
plot:--script plot:--set plot:--xrange plot:--yrange
plot:--x plot:--y plot:--z plot:--by plot:--diff
sweep:--vary sweep:--cases sweep:--design sweep:--samples sweep:--seed sweep:--jobs
sweep:--shard sweep:--resume sweep:--keep-runs sweep:--case-timeout sweep:--force
sweep:--out sweep:--json-lines sweep:--dry-run sweep:--quiet sweep:--set sweep:--merge
test:--set test:--json test:--verbose test:--jobs test:--out test:--junit test:--case-timeout"
for c in $COMMANDS; do
	"$ABSIM" $c --help | sed -n 's/^  \(-[a-z], \)\{0,1\}\(--[a-z][a-z-]*\).*/\2/p' > "$T/opts.$c"
	check "$c: options listed" '[ -s "$T/opts.$c" ]'
	while read -r o; do
		[ "$o" = "--help" ] && continue
		check "$c $o in absim --help" 'grep -q -- "$o\b" "$T/top"'
		case " $(echo $CASES) " in *" $c:$o "*) ok ;; *) bad "$c $o: no --opt=value case in tests/options.sh" ;; esac
	done < "$T/opts.$c"
done

# ---- --opt=value against --opt value ------------------------------------
# form NAME OPT VALUE OUT -- ARGS...: run ARGS with "OPT=VALUE" appended,
# then with "OPT VALUE"; exit status, stdout, stderr and file OUT (if not
# "-") must agree, timing lines (wall_s, " ms") left out.
filter() { sed -e '/wall_s/d' -e '/ ms$/d' -e "s|$T/[^ ]*||g" "$1"; }
form() {
	name=$1 opt=$2 val=$3 out=$4
	shift 5
	rm -f "$out"
	"$ABSIM" "$@" "$opt=$val" > "$T/a.out" 2> "$T/a.err"
	echo $? > "$T/a.rc"
	[ "$out" != - ] && { cat "$out" >> "$T/a.out" 2>/dev/null || echo "(no $out)" >> "$T/a.out"; rm -f "$out"; }
	"$ABSIM" "$@" "$opt" "$val" > "$T/b.out" 2> "$T/b.err"
	echo $? > "$T/b.rc"
	[ "$out" != - ] && { cat "$out" >> "$T/b.out" 2>/dev/null || echo "(no $out)" >> "$T/b.out"; }
	if cmp -s "$T/a.rc" "$T/b.rc" && [ "$(filter "$T/a.out")" = "$(filter "$T/b.out")" ] &&
	   [ "$(filter "$T/a.err")" = "$(filter "$T/b.err")" ]; then ok; else
		bad "$name: $opt=$val and $opt $val differ (exit $(cat "$T/a.rc") / $(cat "$T/b.rc"))"
		head -3 "$T/a.err" "$T/b.err"
	fi
	[ "${expect_rc:-0}" = "$(cat "$T/a.rc")" ] && ok || bad "$name: $opt=$val: exit $(cat "$T/a.rc"), expected ${expect_rc:-0}"
}
Q="--dt-out 0.5 --quiet"
form "run --set" --set road.mu=0.5 - -- run default $Q --csv -
form "run --csv" --csv "$T/r.csv" "$T/r.csv" -- run default $Q
form "run --json" --json "$T/r.json" "$T/r.json" -- run default $Q
form "run --dt-out" --dt-out 0.25 - -- run default --quiet --csv -
form "show --set" --set maneuver.pedal_kgf=40 - -- show default
expect_rc=2 form "tui --set (no terminal: parsed, then refused)" --set road.mu=0.5 - -- tui default
"$ABSIM" tui default --set=road.mu=0.5 < /dev/null 2> "$T/err"
check "tui --set=VALUE parses (the error is the terminal)" 'grep -q "needs a terminal" "$T/err"'
expect_rc=2 form "tui --compare (no terminal: parsed, then refused)" --compare fig3-7 - -- tui fig3-7-abs
expect_rc=2 form "tui --plots (no terminal: parsed, then refused)" --plots text - -- tui fig3-7-abs
"$ABSIM" tui fig3-7-abs --plots gif < /dev/null 2> "$T/err"
check "tui --plots gif: exit 2, the values named" '[ $? -eq 2 ] && grep -q -- "--plots gif: expected sixel, text, png or window" "$T/err"'
"$ABSIM" tui fig3-7-abs --compare-abs < /dev/null 2> "$T/err"
check "tui --compare-abs parses (the error is the terminal)" 'grep -q "needs a terminal" "$T/err"'
"$ABSIM" tui fig3-7-abs --compare-abs=1 2> "$T/err"
check "tui --compare-abs=1: exit 2" '[ $? -eq 2 ] && grep -q -- "--compare-abs takes no value" "$T/err"'
"$ABSIM" tui fig3-7-abs --compare-abs --compare fig3-7 < /dev/null 2> "$T/err"
check "tui --compare with --compare-abs: exit 2" '[ $? -eq 2 ] && grep -q "exclude each other" "$T/err"'
expect_rc=2 form "tui --set-a (no terminal: parsed, then refused)" --set-a abs.mode=adaptive - -- tui fig3-7-abs --compare-abs
expect_rc=2 form "tui --set-b (no terminal: parsed, then refused)" --set-b abs.mode=adaptive - -- tui fig3-7-abs --compare-abs
expect_rc=2 form "tui --lesson (no terminal: parsed, then refused)" --lesson why-abs - -- tui
"$ABSIM" tui fig3-7-abs --lesson why-abs < /dev/null 2> "$T/err"
check "tui --lesson with a PRESET: exit 2, named" '[ $? -eq 2 ] && grep -q -- "--lesson why-abs sets up its own runs" "$T/err"'
"$ABSIM" tui fig3-7-abs --set-b abs.mode=adaptive < /dev/null 2> "$T/err"
check "tui --set-b without compare mode: exit 2, named" '[ $? -eq 2 ] && grep -q -- "--set-b abs.mode=adaptive: only in compare mode" "$T/err"'
"$ABSIM" tui fig3-7-abs --plots=text < /dev/null 2> "$T/err"
check "tui --plots=text parses (the error is the terminal)" 'grep -q "needs a terminal" "$T/err"'
"$ABSIM" tui fig3-7-abs --plots=jpeg < /dev/null 2> "$T/err"
check "tui --plots=jpeg: exit 2, named" '[ $? -eq 2 ] && grep -q -- "--plots" "$T/err"'
"$ABSIM" run default --csv "$T/from.csv" --dt-out 0.1 --quiet
P="--script $T/p.gp"
form "plot --kind" --kind slip "$T/p.gp" -- plot default $P
form "plot --from" --from "$T/from.csv" "$T/p.gp" -- plot --kind time $P
form "plot --label" --label "S5 run" "$T/p.gp" -- plot default --kind tire $P
form "plot --size" --size 640x480 "$T/p.gp" -- plot default --kind tire $P
form "plot --term" --term svg "$T/p.gp" -- plot default --kind tire $P
form "plot --script" --script "$T/p.gp" "$T/p.gp" -- plot default --kind tire
form "plot --set" --set road.mu=0.5 "$T/p.gp" -- plot default --kind tire $P
form "plot --xrange" --xrange -0.5:0.5 "$T/p.gp" -- plot --from "$T/from.csv" --kind phase $P
form "plot --yrange" --yrange :3 "$T/p.gp" -- plot --from "$T/from.csv" --kind phase $P
# plot of sweep results (sweepplot.h), sweep itself (through --dry-run)
printf '%s\n' "id,road.mu,abs.mode,status,message,stopping_distance_m,wall_s" \
	"0,0.3,off,ok,\"\",30,0.1" "1,0.3,fixed,ok,\"\",25,0.1" "2,0.6,off,ok,\"\",20,0.1" \
	"3,0.6,fixed,ok,\"\",18,0.1" > "$T/res.csv"
S="--from $T/res.csv --script $T/p.gp"
form "plot --x" --x road.mu "$T/p.gp" -- plot $S --kind sweep --y stopping_distance_m --by abs.mode
form "plot --y" --y stopping_distance_m "$T/p.gp" -- plot $S --kind sweep --x road.mu --by abs.mode
form "plot --by" --by abs.mode "$T/p.gp" -- plot $S --kind sweep --x road.mu --y stopping_distance_m
printf '%s\n' "id,road.mu,maneuver.pedal_kgf,abs.mode,status,message,stopping_distance_m,wall_s" \
	"0,0.3,20,off,ok,\"\",30,0.1" "1,0.3,20,fixed,ok,\"\",25,0.1" "2,0.6,20,off,ok,\"\",20,0.1" \
	"3,0.6,20,fixed,ok,\"\",18,0.1" > "$T/res2.csv"
H="--from $T/res2.csv --script $T/p.gp --kind heatmap --x road.mu --y maneuver.pedal_kgf"
form "plot --z" --z stopping_distance_m "$T/p.gp" -- plot $H --by abs.mode
form "plot --diff" --diff off,fixed "$T/p.gp" -- plot $H --z stopping_distance_m --by abs.mode
printf 'road.mu\n0.3\n' > "$T/cases.csv"
D="default --dry-run"
form "sweep --vary" --vary road.mu=0.3,0.5 - -- sweep $D
form "sweep --cases" --cases "$T/cases.csv" - -- sweep $D
form "sweep --design" --design lhs - -- sweep $D --vary road.mu=0.2:1:3 --samples 4
form "sweep --samples" --samples 4 - -- sweep $D --vary road.mu=0.2:1:3 --design lhs
form "sweep --seed" --seed 9 - -- sweep $D --vary road.mu=0.2:1:3 --design lhs --samples 4
form "sweep --jobs" --jobs 2 - -- sweep $D --vary road.mu=0.3
form "sweep --shard" --shard 1/2 - -- sweep $D --vary road.mu=0.3,0.5,0.7
form "sweep --keep-runs" --keep-runs "$T" - -- sweep $D --vary road.mu=0.3
form "sweep --case-timeout" --case-timeout 30 - -- sweep $D --vary road.mu=0.3
form "sweep --out" --out "$T/sw.csv" - -- sweep $D --vary road.mu=0.3
form "sweep --set" --set maneuver.pedal_kgf=40 - -- sweep $D --vary road.mu=0.3
# test: one stop of iso7975 per ABS mode (deterministic output, no timing)
I="iso7975 default --set test.stops=1"
form "test --set" --set test.stops=1 - -- test iso7975 default -j 2
form "test --json" --json "$T/t.json" "$T/t.json" -- test $I -j 2
form "test --jobs" --jobs 2 - -- test $I
form "test --out" --out "$T/t.csv" - -- test $I -j 2
form "test --junit" --junit "$T/t.xml" - -- test $I -j 2
form "test --case-timeout" --case-timeout 600 - -- test $I -j 2
expect_rc=2 form "sweep --merge (no shard files: refused alike)" --merge "$T/m.csv" - -- sweep
if command -v gnuplot > /dev/null 2>&1; then
	form "plot --out" --out "$T/o.txt" "$T/o.txt" -- plot default --kind brake --size 60x20
else
	echo "skip: plot --out (no gnuplot)"
fi
# sweep: parsed and checked, the cases listed, nothing run (--dry-run)
D="--dry-run --quiet"
V="--vary road.mu=0.3,0.5"
printf 'road.mu\n0.3\n0.4\n' > "$T/cases.csv"
form "sweep --vary" --vary road.mu=0.2:0.4:3 - -- sweep default $D
form "sweep --cases" --cases "$T/cases.csv" - -- sweep default $D
form "sweep --design" --design lhs - -- sweep default --vary road.mu=0.2:0.5:4 --samples 3 $D
form "sweep --samples" --samples 2 - -- sweep default --vary road.mu=0.2:0.5:4 --design lhs $D
form "sweep --seed" --seed 7 - -- sweep default --vary road.mu=0.2:0.5:4 --design lhs --samples 3 $D
form "sweep --jobs" --jobs 2 - -- sweep default $V $D
form "sweep --shard" --shard 1/2 - -- sweep default $V $D
form "sweep --keep-runs" --keep-runs "$T" - -- sweep default $V $D
form "sweep --case-timeout" --case-timeout 5 - -- sweep default $V $D
form "sweep --out" --out "$T/sw.csv" - -- sweep default $V $D
form "sweep --set" --set maneuver.pedal_kgf=40 - -- sweep default $V $D
expect_rc=2 form "sweep --merge (no shards)" --merge "$T/m.csv" - -- sweep
"$ABSIM" sweep default --vary=road.mu=0.3,0.5,0.7 --dry-run > "$T/sw.out" 2>&1
check "sweep --vary=VALUE applied (3 cases)" 'grep -q "^3 cases" "$T/sw.out"'
"$ABSIM" sweep default $V -j2 --dry-run > "$T/sw.out" 2>&1
check "sweep -j2 (a short option with its value attached)" '[ $? -eq 0 ] && grep -q "^2 cases" "$T/sw.out"'

# and the values really arrive
"$ABSIM" show default --set=road.mu=0.5 | grep -q "^mu = 0.5 "; check "--set=VALUE applied" '[ $? -eq 0 ]'
"$ABSIM" run default --quiet --dt-out=0.5 --csv=- | awk -F, 'NR == 3 { exit !($1 == 0.5) }'
check "--dt-out=0.5 and --csv=- applied" '[ $? -eq 0 ]'
"$ABSIM" plot default --kind=tire --label=MYLABEL --script="$T/l.gp"
check "--label=TEXT applied" 'grep -q MYLABEL "$T/l.gp"'
"$ABSIM" run default -q --set=preset.description=--odd --csv=- > /dev/null
check "--set=--VALUE (a value that looks like an option, given with =)" '[ $? -eq 0 ]'
# presets --keys
"$ABSIM" presets --keys > "$T/keys"; check "presets --keys exit 0" '[ $? -eq 0 ]'
check "presets --keys lists abs.mode with its names" 'grep -qx "abs.mode off fixed variable adaptive plugin" "$T/keys"'
check "presets --keys lists road.mu" 'grep -qx "road.mu" "$T/keys"'
"$ABSIM" presets --keys=1 2> "$T/err"; check "presets --keys=1: exit 2" '[ $? -eq 2 ] && grep -q -- "--keys takes no value" "$T/err"'

# ---- missing values, options as values ----------------------------------
for c in "run default --set" "run default --csv" "run default --json" "run default --dt-out" \
         "show default --set" "tui --set" "plot default --kind" "plot --from" "plot default --out" \
         "plot default --kind tire --label" "plot default --kind tire --size" "plot default --kind tire --term" \
         "plot default --kind tire --script" "plot default --kind tire --set" \
         "plot default --kind tire --xrange" "plot default --kind tire --yrange" \
         "sweep default --vary" "sweep default --out" "sweep default -j" "sweep --merge"; do
	opt=${c##* }
	"$ABSIM" $c > "$T/out" 2> "$T/err"
	rc=$?
	check "$c (at the end): exit 2, names $opt" '[ $rc -eq 2 ] && grep -q -- "$opt needs a value" "$T/err"'
	"$ABSIM" $c --quiet > "$T/out" 2> "$T/err"
	rc=$?
	check "$c --quiet: exit 2, names $opt not --quiet" '[ $rc -eq 2 ] && grep -q -- "$opt needs a value" "$T/err"'
done
"$ABSIM" run default --set --csv "$T/x.csv" 2> "$T/err"
check "--set --csv FILE names --set" '[ $? -eq 2 ] && grep -q "^absim: run: --set needs a value" "$T/err" && [ ! -e "$T/x.csv" ]'
"$ABSIM" plot --from "$T/from.csv" --kind phase --xrange -1:1 --script "$T/neg.gp"
check "a value starting with one - is a value (--xrange -1:1)" '[ $? -eq 0 ] && [ -s "$T/neg.gp" ]'

# ---- unknown options, abbreviations, flags with values ------------------
for c in run show tui plot presets sweep; do
	"$ABSIM" $c default --frobnicate 2> "$T/err"
	check "$c --frobnicate: exit 2, named" '[ $? -eq 2 ] && grep -q "unknown option .--frobnicate" "$T/err"'
	"$ABSIM" $c default -Z 2> "$T/err"
	check "$c -Z: exit 2, named" '[ $? -eq 2 ] && grep -q "unknown option .-Z" "$T/err"'
done
"$ABSIM" run default --cs "$T/x.csv" 2> "$T/err"
check "abbreviation --cs refused" '[ $? -eq 2 ] && grep -q "unknown option .--cs." "$T/err" && [ ! -e "$T/x.csv" ]'
"$ABSIM" run default --quiet=yes 2> "$T/err"
check "--quiet=yes refused" '[ $? -eq 2 ] && grep -q -- "--quiet takes no value" "$T/err"'
"$ABSIM" run default -qx 2> "$T/err"
check "bundled -qx: unknown -x" '[ $? -eq 2 ] && grep -q "unknown option .-x" "$T/err"'

# ---- "--" ends the options; order of positionals ------------------------
cp presets/default.ini "$T/--quiet.ini"
cp presets/default.ini "$T/-q.ini"
(cd "$T" && "$ABSIM" show -- --quiet.ini > "$T/dd.out" 2> "$T/dd.err")
check "show -- --quiet.ini: a preset named like an option" '[ $? -eq 0 ] && grep -q "^mu = " "$T/dd.out"'
(cd "$T" && "$ABSIM" run --quiet --csv - -- -q.ini > "$T/dd.csv" 2> "$T/dd.err")
check "run --quiet --csv - -- -q.ini: options before --, preset -q.ini after" '[ $? -eq 0 ] && [ "$(head -c 4 "$T/dd.csv")" = "t_s," ]'
"$ABSIM" run -- default --quiet 2> "$T/err"
check "run -- PRESET --quiet: --quiet is a second preset" '[ $? -eq 2 ] && grep -q "more than one preset" "$T/err"'
"$ABSIM" run -- 2> "$T/err"
check "run --: no preset" '[ $? -eq 2 ] && grep -q "no preset given" "$T/err"'
# plot: sources keep their order, labels pair with them in order
"$ABSIM" plot --from "$T/from.csv" default --kind time --label first --label=second --script "$T/ord.gp"
check "plot: sources and labels in order" '[ $? -eq 0 ] && awk "/first/ { f = NR } /second/ { s = NR } END { exit !(f && s && f < s) }" "$T/ord.gp"'

echo "options: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
