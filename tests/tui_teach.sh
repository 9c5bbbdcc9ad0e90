#!/bin/sh
# tests/tui_teach.sh - the dashboard as a teacher uses it, in a detached
# tmux session (tests/tui/harness.sh): the split-mu lesson's numbers
# (hand-wheel correction, offset at the stop, mu under each side) in the
# result panel and the compare table equal to absim run --json, the status
# line on a split road, --set-a / --set-b, the ABS key of one run in
# compare mode, the focus, mu-slip and path views, break on event, the
# three lessons to their end, the text plots of a comparison at 80x24, the
# strips' time axis, compare rows' threshold and the end of a stop.  Run
# by `make check`; skips (exit 0) without tmux.
set -u

. "$(dirname "$0")/tui/harness.sh"

if ! command -v tmux >/dev/null 2>&1; then
	echo "SKIP: tmux is not installed"
	exit 0
fi

ROOT=$(pwd)
PRESETS=$ROOT/presets
# a value of the driver object of absim run --json: dval FILE KEY
dval() { sed -n "s/.*\"$2\": \([-0-9.e+]*\).*/\1/p" "$1" | head -n 1; }
# a number at a precision: fix VALUE PREC
fix() { awk -v v="$1" -v p="$2" 'BEGIN { printf "%.*f", p, v }'; }
# a result row of the compare table: res_row LABEL COLUMN (1 = A, 2 = B)
res_row() { sed -n "s/^$1  *\([-0-9.]*\)  *\([-0-9.]*\) .*/\\$2/p" "$scr" | head -n 1; }
# the value of a row of the single result panel: one_row LABEL
one_row() { sed -n "s/^$1  *\([-0-9.]*\)\( .*\)\{0,1\}$/\1/p" "$scr" | head -n 1; }
fast() { i=0; while [ $i -lt 8 ]; do T send-keys -t t +; i=$((i + 1)); done; }

"$ABSIM" run "$PRESETS/split-mu-abs.ini" --json "$work/fixed.json" -q
"$ABSIM" run "$PRESETS/split-mu-abs.ini" --set abs.mode=adaptive --json "$work/adaptive.json" -q
hw2_f=$(fix "$(dval "$work/fixed.json" hw_correction_2s_deg)" 1)
hwm_f=$(fix "$(dval "$work/fixed.json" hw_correction_max_deg)" 1)
hw2_a=$(fix "$(dval "$work/adaptive.json" hw_correction_2s_deg)" 1)
hwm_a=$(fix "$(dval "$work/adaptive.json" hw_correction_max_deg)" 1)

# ---- one run: the status line on a split road, the result panel --------
start 100 30 "$ABSIM" tui "$PRESETS/split-mu-abs.ini" || { bad "tmux"; exit 1; }
if wait_for '^split-mu-abs  t=.*mu 0\.80\|0\.30  pedal'; then
	ok "split mu: the status line shows both levels (mu 0.80|0.30)"
else
	bad "split mu: status line mu" "$scr"
fi
fast
if wait_for '^hw corr 2s deg ' 600; then
	got2=$(one_row 'hw corr 2s deg'); gotm=$(one_row 'hw corr deg')
	if [ "$got2" = "$hw2_f" ] && [ "$gotm" = "$hwm_f" ]; then
		ok "split mu: result panel hand-wheel correction $got2 / $gotm deg = absim run --json"
	else
		bad "split mu: hw corr '$got2' '$gotm', absim run: $hw2_f $hwm_f" "$scr"
	fi
	if grep -Eq '^mu left 0\.80 right 0\.30 ' "$scr" && grep -Eq '^Y at stop m +-?[0-9]' "$scr" &&
	   grep -Eq '^peak \|r\| rad/s +0\.[0-9]{3} ' "$scr" && grep -Eq '^ABS cycles FL [1-9]' "$scr"; then
		ok "split mu: result panel mu per side, offset at the stop, peak yaw rate, cycles"
	else
		bad "split mu: result panel rows" "$scr"
	fi
	# the steer in use is the driver's: the status line's steer is the
	# vehicle row's delta
	st=$(sed -n '1s/.*steer \([-+][0-9.]*\) deg.*/\1/p' "$scr")
	de=$(sed -n '3s/.*delta \([-+][0-9.]*\) deg.*/\1/p' "$scr")
	if [ -n "$st" ] && [ "$st" = "$de" ] && [ "$st" != "+0.00" ]; then
		ok "split mu: the status line's steer is the road-wheel angle in use ($st deg)"
	else
		bad "split mu: status steer '$st', delta '$de'" "$scr"
	fi
else
	bad "split mu: no result panel" "$scr"
fi

# ---- fixed against adaptive in one command line -------------------------
start 100 30 "$ABSIM" tui "$PRESETS/split-mu-abs.ini" --compare-abs --set-b abs.mode=adaptive ||
	{ bad "tmux"; exit 1; }
if wait_for '^B split-mu-abs +ABS adaptive ' && grep -Eq '^A split-mu-abs +ABS fixed ' "$scr"; then
	ok "--compare-abs --set-b abs.mode=adaptive: A fixed, B adaptive"
else
	bad "--set-b: run labels" "$scr"
fi
fast
if wait_for '^hw corr 2s deg ' 600; then
	if [ "$(res_row 'hw corr 2s deg' 1)" = "$hw2_f" ] && [ "$(res_row 'hw corr 2s deg' 2)" = "$hw2_a" ] &&
	   [ "$(res_row 'hw corr deg' 1)" = "$hwm_f" ] && [ "$(res_row 'hw corr deg' 2)" = "$hwm_a" ]; then
		ok "compare table: hand-wheel correction of fixed ($hw2_f) and adaptive ($hw2_a) = absim run --json"
	else
		bad "compare table: hw corr, absim run: $hw2_f $hwm_f / $hw2_a $hwm_a" "$scr"
	fi
	if grep -Eq '^mu left +0\.80 +0\.80 ' "$scr" && grep -Eq '^mu right +0\.30 +0\.30 ' "$scr" &&
	   grep -Eq '^cycles FL +[1-9]' "$scr" && grep -Eq '^Y at stop m ' "$scr" &&
	   grep -Eq '^peak \|r\| rad/s ' "$scr"; then
		ok "compare table: mu per side, cycles per wheel, offset at the stop, peak yaw rate"
	else
		bad "compare table: rows" "$scr"
	fi
else
	bad "compare --set-b: no result table" "$scr"
fi

# ---- a: B, the ABS run, cycles among the ABS modes only -----------------
start 100 30 "$ABSIM" tui "$PRESETS/split-mu.ini" --compare-abs || { bad "tmux"; exit 1; }
if wait_for '^B split-mu +ABS fixed '; then
	T send-keys -t t Space Tab Tab
	wait_for 'keys act on B' 100 >/dev/null
	T send-keys -t t a
	wait_for '^B split-mu +ABS variable ' 100 >/dev/null
	T send-keys -t t a
	wait_for '^B split-mu +ABS adaptive ' 100 >/dev/null
	T send-keys -t t a
	if wait_for '^B split-mu +ABS fixed ' 100 && grep -Eq '^A split-mu +ABS off ' "$scr"; then
		ok "Tab Tab a a a: B goes fixed, variable, adaptive, fixed (not off: A is the run without)"
	else
		bad "a on B: not back to fixed" "$scr"
	fi
else
	bad "split-mu --compare-abs: B fixed" "$scr"
fi

# ---- bad --set-b: named, exit 2 ----------------------------------------
start 100 30 "$ABSIM" tui "$PRESETS/split-mu-abs.ini" --compare-abs --set-b abs.nosuch=1 ||
	{ bad "tmux"; exit 1; }
if wait_dead 100 && [ "$estatus" = 2 ] &&
   T capture-pane -p -J -S -100 -t t | grep -q -- "--set-b abs.nosuch=1"; then
	ok "--set-b with an unknown key: exit 2, the option named"
else
	bad "--set-b abs.nosuch=1: status '$estatus'" "$scr"
fi

# ---- 80x24: the focus view's traces have at least 4 rows each ----------
start 80 24 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" || { bad "tmux"; exit 1; }
wait_for 't= *[3-9]\.' 300 >/dev/null
T send-keys -t t Space 1
if wait_for '^FL  slip .* trig 11\.0 ' 100; then
	top=$(line_of '^FL  slip '); vl=$(line_of '^valve ')
	labels=$(sed -n "$((top + 1)),$((vl - 1))p" "$scr" | grep -Ec '^(sl%|aw|MPa) ')
	rows=$((vl - top - 1))
	if [ "$labels" -ge 1 ] && [ $((rows / labels)) -ge 4 ] && grep -q '^phase ' "$scr" &&
	   grep -Eq '^t s +\+[0-9]' "$scr" && grep -Eq '[0-9]\.[0-9]{3}\|$' "$scr"; then
		ok "80x24 focus: $labels trace(s) of $((rows / labels)) rows, the trigger printed, a time axis with the cursor"
	else
		bad "80x24 focus: $labels traces in $rows rows" "$scr"
	fi
	T send-keys -t t f
	if wait_for '^aw ' 100 && ! grep -q '^sl% ' "$scr"; then
		ok "80x24 focus: f cycles to the next trace"
	else
		bad "80x24 focus: f" "$scr"
	fi
else
	bad "80x24 focus: no title with the trigger" "$scr"
fi
# x: a break at the next event of the focused wheel (FL)
T send-keys -t t x
if wait_for 'break: an event at t=[0-9.]+ s' 200; then
	bt=$(sed -n 's/.*break: an event at t=\([0-9.]*\) s.*/\1/p' "$scr" | head -n 1)
	if grep -q ' PAUSE ' "$scr" && [ "$(sim_t)" = "$bt" ]; then
		ok "x: paused at the next event of FL, t=$bt"
	else
		bad "x: not paused at $bt" "$scr"
	fi
else
	bad "x: no break" "$scr"
fi

# ---- the mu-slip view: the operating point is the CSV's slip -------------
"$ABSIM" run "$PRESETS/fig3-7-abs.ini" --csv "$work/abs5.csv" --dt-out 0.005 -q
start 100 30 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" || { bad "tmux"; exit 1; }
wait_for 't= *[3-9]\.' 300 >/dev/null
T send-keys -t t Space u
if wait_for '^FL s +[0-9.]+% mu ' 100 && grep -q 'pk 0\.[0-9][0-9]@' "$scr"; then
	t=$(sim_t)
	got=$(sed -n 's/^FL s *\([0-9.]*\)% mu .*/\1/p' "$scr" | head -n 1)
	c_sl=$(head -n 1 "$work/abs5.csv" | tr ',' '\n' | grep -nx slip_fl | cut -d: -f1)
	want=$(awk -F, -v c="$c_sl" -v t="$t" 'NR > 1 && $1 + 0 >= t - 1e-9 { printf "%.1f", 100 * $c; exit }' "$work/abs5.csv")
	if [ -n "$want" ] && [ "$got" = "$want" ] && grep -q '@' "$scr" && grep -q '|' "$scr"; then
		ok "mu-slip view: FL's operating point at t=$t is the CSV's slip ($got %), peak labelled"
	else
		bad "mu-slip view: FL slip $got, CSV $want at t=$t" "$scr"
	fi
else
	bad "mu-slip view: no frames" "$scr"
fi
T send-keys -t t u
wait_gone '^FL s ' 100 >/dev/null
# the path view: both runs marked
start 100 30 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" --compare-abs || { bad "tmux"; exit 1; }
wait_for 't= *[3-9]\.' 300 >/dev/null
T send-keys -t t Space g
if wait_for '^path \(top down, equal aspect' 100 && grep -q 'A' "$scr" && grep -Eq '\*.*o|o.*\*' "$scr" &&
   [ "$(sed -n '/^path (top/,$p' "$scr" | grep -c 'B')" -ge 1 ] && grep -q ':' "$scr"; then
	ok "path view: A and B paths, both positions and the intended circle"
else
	bad "path view" "$scr"
fi

# the path view with road.split = line: the line '=' at Y = 0 and which
# wheels crossed it (each wheel's root-found crossing), as the plot's key
# says for the same runs (tests/plot.sh; ABS: FR; ABS off: FR and RR); the
# views above (no line) say nothing of a line
if grep -q '=: line' "$scr"; then bad "path view without a line names one" "$scr"; else ok "path view without a line: no line named"; fi
start 100 30 "$ABSIM" tui "$PRESETS/split-mu-abs.ini" --set road.split=line --compare-abs ||
	{ bad "tmux"; exit 1; }
wait_for '^A [a-z]+ at t=[0-9.]+ s, B [a-z]+ at t=[0-9.]+ s; r restarts both' 600 >/dev/null
T send-keys -t t g
if wait_for '^path \(top down, equal aspect.*=: line, A FR crossed, B FR RR crossed' 100 &&
   sed -n '/^path (top/,$p' "$scr" | sed 1d | grep -v '^?Help' | grep -q '===='; then
	ok "path view on a line: the line drawn, A's FR and B's FR RR crossed it"
else
	bad "path view on a line" "$scr"
fi

# the path view after a branch: the original run stays as a ghost ','
start 100 30 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" || { bad "tmux"; exit 1; }
wait_for 't= *[4-9]\.' 300 >/dev/null
T send-keys -t t Space Home
wait_for ' REPLAY ' 100 >/dev/null
T send-keys -t t '>' '>' '>' '>' '>' '>' '>' '>' '>' '>' Down Down Down Down Down Down b
if wait_for 'branched at t=' 200; then
	T send-keys -t t Space g
	if wait_for '^path \(top down' 100 && sed -n '/^path (top/,$p' "$scr" | sed 1d | grep -v '^?Help' | grep -q ',' &&
	   sed -n '/^path (top/,$p' "$scr" | sed 1d | grep -v '^?Help' | grep -q '\*'; then
		ok "path view after a branch: the original run as a ghost beside the branch"
	else
		bad "path view: no ghost" "$scr"
	fi
else
	bad "path view: no branch" "$scr"
fi

# ---- lessons ------------------------------------------------------------
# lesson_to_end NAME STEPS: n through every step to "lesson over"
lesson_to_end() {
	k=1
	while [ $k -le "$2" ]; do
		wait_for "lesson .*: step $k/$2 at t=" 900 || return 1
		T send-keys -t t n
		k=$((k + 1))
	done
	wait_for 'lesson over' 100
}
# one-cycle: the first FL dump at the CSV's first phase_fl = 3 row
"$ABSIM" run "$PRESETS/fig3-7-abs.ini" --csv "$work/abs.csv" --dt-out 0.005 -q
c_ph=$(head -n 1 "$work/abs.csv" | tr ',' '\n' | grep -nx phase_fl | cut -d: -f1)
dump_t=$(awk -F, -v c="$c_ph" 'NR > 1 && $c == 3 { printf "%.3f", $1; exit }' "$work/abs.csv")
start 100 30 "$ABSIM" tui --lesson "$ROOT/lessons/one-cycle.ini" || { bad "tmux"; exit 1; }
if wait_for 'lesson One ABS cycle: step 1/6 at t=0\.000 s' 300 && grep -q ' PAUSE ' "$scr"; then
	ok "one-cycle: paused at t=0 with the first caption"
else
	bad "one-cycle: step 1" "$scr"
fi
T send-keys -t t n
if wait_for 'step 2/6 at t=' 600 && grep -q 'The first dump of FL' "$scr" && grep -q ' PAUSE ' "$scr" &&
   [ "$(sim_t)" = "$dump_t" ] && grep -Eq '^FL  slip .* 3 dump' "$scr"; then
	ok "one-cycle: paused at the first FL dump, t=$dump_t = the CSV's first phase_fl 3, caption shown"
else
	bad "one-cycle: first dump at $(sim_t), CSV $dump_t" "$scr"
fi
T send-keys -t t n
if wait_for 'step 3/6 at t=' 300 && grep -Eq '^FL  slip .* 4 reaccel' "$scr"; then
	ok "one-cycle: n goes on to the next step (phase 4, reaccel)"
else
	bad "one-cycle: n" "$scr"
fi
T send-keys -t t N
if wait_for 'step 2/6 at t=' 100 && grep -q ' REPLAY ' "$scr" && [ "$(sim_t)" = "$dump_t" ]; then
	ok "one-cycle: N goes back a step, the screen at its instant"
else
	bad "one-cycle: N" "$scr"
fi
# n again: step 3 (seen: its instant), then on through 4..6 to the end
T send-keys -t t n
k=3; good=1
while [ $k -le 6 ]; do
	wait_for "step $k/6 at t=" 900 || { good=0; break; }
	T send-keys -t t n
	k=$((k + 1))
done
if [ $good = 1 ] && wait_for 'lesson over' 100 && grep -q ' STOP ' "$scr"; then
	ok "one-cycle: runs to its end"
else
	bad "one-cycle: the end (step $k)" "$scr"
fi
for ln in "why-abs 4" "split-mu 3"; do
	set -- $ln
	start 100 30 "$ABSIM" tui --lesson "$ROOT/lessons/$1.ini" || { bad "tmux"; exit 1; }
	if lesson_to_end "$1" "$2" && grep -q ' STOP ' "$scr" && grep -q '^result ' "$scr"; then
		ok "$1: every step, to its end and the result table"
	else
		bad "$1: did not run to its end" "$scr"
	fi
done

# a lesson file with a bad line: FILE:LINE and exit 2; an unknown name
printf '[lesson]\npreset = default\n[step 1]\nat = 0\ndo = jump\n' >"$work/bad.ini"
start 100 30 "$ABSIM" tui --lesson "$work/bad.ini" || { bad "tmux"; exit 1; }
if wait_dead 100 && [ "$estatus" = 2 ] &&
   T capture-pane -p -J -S -100 -t t | grep -q "bad.ini:5: do: unknown action 'jump'"; then
	ok "--lesson with a bad action: FILE:LINE, exit 2"
else
	bad "--lesson bad.ini: status '$estatus'" "$scr"
fi
# by name: ./lessons (the dashboard runs in the scratch directory), the
# lesson's preset found beside it
ln -s "$ROOT/lessons" "$work/lessons"
start 100 30 "$ABSIM" tui --lesson why-abs || { bad "tmux"; exit 1; }
if wait_for 'lesson Why ABS: step 1/4 at t=0\.000 s' 300 && grep -q '^compare ' "$scr"; then
	ok "--lesson why-abs: found in ./lessons by name, its preset beside it"
else
	bad "--lesson NAME" "$scr"
fi
start 100 30 "$ABSIM" tui --lesson no-such-lesson || { bad "tmux"; exit 1; }
if wait_dead 100 && [ "$estatus" = 2 ] &&
   T capture-pane -p -J -S -100 -t t | grep -q "no lesson 'no-such-lesson' in .*lessons"; then
	ok "--lesson NAME not found: the directories named, exit 2"
else
	bad "--lesson no-such-lesson: status '$estatus'" "$scr"
fi

# ---- text plots of a comparison at 80x24 ---------------------------------
# (gnuplot's dumb terminal: each run one character, A drawn over B, the
# legend real samples off the curves, the titles whole)
if command -v gnuplot >/dev/null 2>&1; then
	start 80 24 DISPLAY= "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" --compare "$PRESETS/fig3-7.ini" ||
		{ bad "tmux"; exit 1; }
	fast
	wait_for 'stopped at t=.*stopped at t=' 600 >/dev/null
	T send-keys -t t j
	if wait_for 'Trajectory and the initial circle \(o: brake onset, X: stop\)' 300; then
		# the key below the frame (the line after the X label), each run
		# with its own sample; the overlay's title keeps the file's name
		key=$(sed -n '/X (m), along the initial heading/,$p' "$scr")
		if printf '%s\n' "$key" | grep -q 'A: fig3-7-abs (ABS fixed) \*\*\*\*\*$' &&
		   printf '%s\n' "$key" | grep -q 'B: fig3-7 (ABS off) #####$' &&
		   ! printf '%s\n' "$key" | grep -q 'A: .*|' &&
		   sed -n 2p "$scr" | grep -q '^ plot path (text; Esc closes) /.*-path-.*\.png *$' &&
		   grep -q '^ *[0-9-]* |.*\*\*\*' "$scr"; then
			ok "80x24 compare: j: the title whole, the key below the frame, A's path drawn"
		else
			bad "80x24 compare: j" "$scr"
		fi
	else
		bad "80x24 compare: j: no title" "$scr"
	fi
	T send-keys -t t Escape
	wait_gone 'Trajectory and the initial circle' 100 >/dev/null
	T send-keys -t t t
	if wait_for 'Time histories' 300 && wait_for 'steer \(deg\)' 100; then
		if grep -q '\*\*\*\*\*A *$' "$scr" && grep -q '#####B *$' "$scr" &&
		   ! grep -q '\$\$\$\$\$' "$scr" && grep -q '|.*\*\*\*.*|' "$scr"; then
			ok "80x24 compare: t: a steering panel, A ***** and B ##### in the key, no \$\$\$\$\$"
		else
			bad "80x24 compare: t: key" "$scr"
		fi
	else
		bad "80x24 compare: t: no steering panel" "$scr"
	fi
	T send-keys -t t Escape
	wait_gone 'Time histories' 100 >/dev/null
	T send-keys -t t s
	if wait_for 'A: slip threshold #####' 300; then
		# A's threshold (fixed at 0.1) a whole row of #, A's slip drawn
		# over the phases, B its own character
		if grep -q '0\.1 |#\{20,\}' "$scr" && grep -q 'A: slip \*\*\*\*\*' "$scr" &&
		   grep -q 'B: slip %%%%%' "$scr" && grep -q '^ *0\.[0-9]* |.*\*\*\*\*' "$scr"; then
			ok "80x24 compare: s: A's threshold not covered, A and B distinct, real samples"
		else
			bad "80x24 compare: s" "$scr"
		fi
	else
		bad "80x24 compare: s: no legend" "$scr"
	fi
	T send-keys -t t Escape q
	wait_dead 100 >/dev/null
fi

# ---- smaller things: short strips' time axis, compare rows' threshold,
# the end of a stop, L with a wheel focused, the onset in the log, the
# eigenvalue history's legend
start 80 24 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" || { bad "tmux"; exit 1; }
wait_for '^fig3-7-abs t=' 100 >/dev/null
T send-keys -t t v
if wait_for '^Re\(eig\) history +1 2 3: rows above' 100; then
	ok "80x24: v: the eigenvalue history's legend"
else
	bad "80x24: eigenvalue history legend" "$scr"
fi
T send-keys -t t v
if wait_for ' 0\.00 \+[0-9]s .*\+[0-9]s' 300; then
	ok "80x24: the short strip charts carry a time axis on their bottom row (+Ns)"
else
	bad "80x24: no time axis on the short strips" "$scr"
fi
T send-keys -t t 1 L
if wait_for 'event log on: it shows when the wheel focus is off \(0\)' 100; then
	ok "L with a wheel focused says where the log is"
else
	bad "L with a focus: silent" "$scr"
fi
T send-keys -t t 0
wait_for '^stopped at t=' 600 >/dev/null
# replayed from the start, ] goes to the first event: the onset
T send-keys -t t Home ']'
if wait_for ' 2\.500 -- brake onset' 100; then
	ok "event log: the brake onset at the preset's 2.500 s"
else
	bad "event log: brake onset" "$scr"
fi
T send-keys -t t q
wait_dead 100 >/dev/null
start 100 30 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" --compare "$PRESETS/fig3-7.ini" ||
	{ bad "tmux"; exit 1; }
if wait_for '^FL \[.*\] +[0-9.]+%\|8\.0 .*FR \[.*\] +[0-9.]+%\|8\.0 ' 300; then
	ok "compare: A's wheel rows print the slip threshold (|8.0)"
else
	bad "compare: threshold in the rows" "$scr"
fi
fast
if wait_for 'A stopped at t=.*B stopped at t=' 600; then
	# A's fronts: off below V_min, '=' dim; B's fronts: '#', no ABS (with
	# fixed_step, make check-fixed-step, B's locked wheel is held at
	# omega = 0 and its row says LOCKED; IDA's creeps at omega_eps)
	a_fl=$(grep -m 1 '^FL \[' "$scr"); b_fl=$(grep '^FL \[' "$scr" | sed -n 2p)
	if printf '%s\n' "$a_fl" | grep -Eq '^FL \[[=|.]*\] +99\.[0-9]%|8\.0 1 V<V_min' &&
	   printf '%s\n' "$b_fl" | grep -Eq '^FL \[#*\] .*(no ABS|LOCKED)'; then
		ok "compare: at the stop A's fronts read V<V_min with '=', B's locked '#'"
	else
		bad "compare: the end-of-stop look: '$a_fl' / '$b_fl'" "$scr"
	fi
else
	bad "compare: did not stop" "$scr"
fi
T send-keys -t t q
wait_dead 100 >/dev/null

echo "tui_teach: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
