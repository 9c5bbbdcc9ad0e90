#!/bin/sh
# tests/tui.sh - the live dashboard (absim tui) driven in a detached tmux
# session: what the screen shows at 100x30 and 80x24, the effect of the
# keys, resizing, colours and NO_COLOR, quitting with q, SIGTERM and SIGQUIT
# with the terminal restored, Ctrl-Z and fg, a pty closed under it
# (tests/tui_ptyclose.py), and the refusal to start without a terminal.
# Run by `make check` with ABSIM pointing at the binary.  Skips (exit 0)
# only when tmux is not installed.  Waits poll the screen until a deadline;
# no assertion depends on how fast the machine is.
set -u

. "$(dirname "$0")/tui/harness.sh"

# No terminal at all: a clear message and exit 2 (needs no tmux).
out=$("$ABSIM" tui </dev/null 2>&1)
rc=$?
if [ "$rc" -eq 2 ] && printf '%s\n' "$out" | grep -q "stdin is not a tty" &&
   printf '%s\n' "$out" | grep -q "absim run"; then
	ok "no tty: exit 2 with a message pointing to absim run"
else
	bad "no tty: rc=$rc, output: $out"
fi

if ! command -v tmux >/dev/null 2>&1; then
	echo "SKIP: tmux is not installed"
	echo "tui: $pass passed, $fail failed"
	[ "$fail" -eq 0 ]
	exit
fi

check_layout() {     # $1: label
	if wait_for 'Eigenvalues' && grep -q 'FL ' "$scr" && grep -q 'RR ' "$scr"; then
		lfl=$(line_of '^FL '); lrl=$(line_of '^RL ')
		if [ -n "$lfl" ] && [ -n "$lrl" ] && [ "$lrl" -gt "$lfl" ] &&
		   sed -n "${lfl}p" "$scr" | grep -q ' FR ' && sed -n "${lrl}p" "$scr" | grep -q ' RR '; then
			ok "$1: wheels laid out FL FR over RL RR"
		else
			bad "$1: wheel layout" "$scr"
		fi
	else
		bad "$1: the dashboard did not come up" "$scr"
		return 1
	fi
	if [ "$(grep -Eo 'slip \[[-#.|]+\] +-?[0-9.]+%' "$scr" | wc -l)" -eq 4 ] &&
	   [ "$(grep -Eo 'pres \[[-#.|]+\] +[0-9.]+ MPa' "$scr" | wc -l)" -eq 4 ]; then
		ok "$1: slip and pressure bars of four wheels"
	else
		bad "$1: slip / pressure bars" "$scr"
	fi
	if grep -q 'km/h (car ' "$scr" && grep -Eq 'Fz +[0-9]+ Fx +[-+][0-9]+ Fy +[-+][0-9]+ N' "$scr"; then
		ok "$1: wheel speeds beside the car speed, Fz Fx Fy"
	else
		bad "$1: wheel speeds / forces" "$scr"
	fi
	neig=$(sed -n '/Eigenvalues/,/root locus\|Re(eig)/p' "$scr" | grep -Ec '^[ *] [-+][0-9]+\.[0-9]+( [-+][0-9.]+j)?')
	if [ "$neig" -eq 3 ] && grep -Eq 'STABLE|SPIN|UNSTABLE' "$scr" && grep -Eq 'zeta_pair +-?[0-9]' "$scr"; then
		ok "$1: three eigenvalues, zeta_pair and the stability verdict"
	else
		bad "$1: eigenvalues ($neig lines)" "$scr"
	fi
	if grep -q 'root locus' "$scr" && grep -q 'yaw rate r' "$scr" && grep -q 'speed \[km/h\]' "$scr"; then
		ok "$1: root locus and strip chart"
	else
		bad "$1: plots" "$scr"
	fi
	if grep -q 'Pause' "$scr" && grep -q 'Quit' "$scr" && grep -q '^?Help' "$scr"; then
		ok "$1: key help line, ?Help first"
	else
		bad "$1: key help line" "$scr"
	fi
	# nothing wider than the terminal
	if awk -v w="$2" 'length($0) > w { bad = 1 } END { exit bad }' "$scr"; then
		ok "$1: fits the width"
	else
		bad "$1: a line is wider than $2" "$scr"
	fi
}

# ---------------------------------------------------------------- 100x30
start 100 30 "$ABSIM" tui "$PRESET" --set abs.mode=fixed || { bad "tmux new-session"; exit 1; }
cap >/dev/null   # the first capture of a new server can be off by a character
check_layout "100x30" 100
if grep -Eq '^default  t= +[0-9.]+ s  1x +RUN +mu 0\.30  pedal  30 kgf  steer \+[0-9.]+ deg  ABS fixed' "$scr"; then
	ok "100x30: status line with preset, time, speed, state, mu, pedal, steer, ABS"
else
	bad "100x30: status line" "$scr"
fi
if cap_e | grep -q "$(printf '\033')\[3[0-7]m"; then
	ok "colours are used"
else
	bad "no colour in the screen"
fi

# the ABS acts after brake onset (t = 2.5 s): phases by number and name
# (phase 1, build, holds from the start)
if wait_for '(FL|FR|RL|RR) .*1 build' 100 && wait_for '(FL|FR|RL|RR) .*[2-5] (slow|dump|reaccel|reapply)' 300; then
	ok "ABS phases by number and name"
else
	bad "ABS phases" "$scr"
fi
if wait_for 'slip \[[#]*\|' 100; then
	ok "the slip threshold in force is marked"
else
	bad "slip threshold marker" "$scr"
fi

# pause stops the clock (once the pedal force has settled, t > 3.3 s)
wait_for 't= +(3\.[3-9]|[4-9]\.)' 300 >/dev/null
T send-keys -t t Space
if wait_for ' PAUSE ' 100; then
	t1=$(sim_t)
	sleep 1
	t2=$(sim_t)
	if [ -n "$t1" ] && [ "$t1" = "$t2" ]; then
		ok "pause stops the clock (t=$t1)"
	else
		bad "pause: t went from '$t1' to '$t2'" "$scr"
	fi
else
	bad "space did not pause" "$scr"
fi

# single step: exactly one controller tick (abs.period_s = 5 ms; the
# dashboard keeps every tick), not the preset's dt_out (10 ms)
t1=$(sim_t)
want=$(awk "BEGIN { printf \"%.3f\", $t1 + 0.005 }")
T send-keys -t t n
if wait_for "t= *$want s" 100 && sleep 0.3 && [ "$(sim_t)" = "$want" ]; then
	ok "n advances by one tick of 5 ms ($t1 -> $want)"
else
	bad "n: expected t=$want" "$scr"
fi

# pedal: the status line shows the new force, and the force rises in the run
p0=$(vfield 'pedal')
T send-keys -t t Up
if wait_for 'pedal  35 kgf' 100; then
	ok "Up raises the pedal to 35 kgf in the status line"
else
	bad "Up: pedal not 35 kgf" "$scr"
fi
steps 10
p1=$(vfield 'pedal')
if [ -n "$p0" ] && [ -n "$p1" ] && is_true "$p0 > 29.5 && $p0 < 30.01 && $p1 > 31.5 && $p1 < 35.01"; then
	ok "the pedal force of the run rises toward 35 kgf ($p0 -> $p1)"
else
	bad "pedal force in the run: '$p0' -> '$p1'" "$scr"
fi
T send-keys -t t Down Down
if wait_for 'pedal  25 kgf' 100; then
	ok "Down lowers the pedal force"
else
	bad "Down" "$scr"
fi
T send-keys -t t Up
wait_for 'pedal  30 kgf' 100 >/dev/null

# mu: the status line, and the run: on mu 0.3 the deceleration is friction
# limited near 0.3 g; on 0.9 the same pedal decelerates harder
ax0=$(vfield 'ax')
i=0
while [ $i -lt 12 ]; do T send-keys -t t M; i=$((i + 1)); done
if wait_for 'mu 0\.90' 100; then
	ok "M raises mu to 0.90 in the status line"
else
	bad "M: mu not 0.90" "$scr"
fi
steps 30
ax1=$(vfield 'ax')
if [ -n "$ax0" ] && [ -n "$ax1" ] && is_true "$ax0 > -0.36 && $ax1 < -0.45"; then
	ok "higher mu changes the run: ax $ax0 g -> $ax1 g"
else
	bad "mu did not change the deceleration: ax '$ax0' -> '$ax1'" "$scr"
fi
T send-keys -t t m
if wait_for 'mu 0\.85' 100; then
	ok "m lowers mu"
else
	bad "m" "$scr"
fi

# steer
cap
s0=$(sed -n '1s/.*steer \([-+][0-9.]*\) deg.*/\1/p' "$scr")
s1=$(awk "BEGIN { printf \"%+.2f\", $s0 + 0.1 }")
T send-keys -t t Right
if [ -n "$s0" ] && wait_for "steer \\$s1 deg" 100; then
	ok "Right steers 0.1 deg more ($s0 -> $s1)"
else
	bad "Right: steer '$s0' -> expected '$s1'" "$scr"
fi
s2=$(awk "BEGIN { printf \"%+.2f\", $s0 - 0.1 }")
T send-keys -t t Left Left
if wait_for "steer \\$s2 deg" 100; then ok "Left steers back"; else bad "Left: expected $s2" "$scr"; fi

# ABS cycles fixed -> variable -> adaptive -> off -> fixed
T send-keys -t t a
if wait_for 'ABS variable' 100; then ok "a: fixed -> variable"; else bad "a: variable" "$scr"; fi
T send-keys -t t a
if wait_for 'ABS adaptive' 100; then ok "a: variable -> adaptive"; else bad "a: adaptive" "$scr"; fi
steps 1
if grep -q 'ECU a_est' "$scr"; then ok "adaptive: the ECU's estimates shown"; else bad "adaptive: no ECU line" "$scr"; fi
T send-keys -t t a
if wait_for 'ABS off' 100; then ok "a: adaptive -> off"; else bad "a: off" "$scr"; fi
steps 1
if [ "$(grep -o 'no ABS' "$scr" | wc -l)" -eq 4 ]; then
	ok "with ABS off every wheel shows no ABS phase"
else
	bad "ABS off: phases" "$scr"
fi
T send-keys -t t a
if wait_for 'ABS fixed' 100; then ok "a: off -> fixed"; else bad "a: fixed" "$scr"; fi

# the help overlay; any key closes it
T send-keys -t t '?'
if wait_for 'absim tui - keys' 100 && grep -q 'single step' "$scr"; then
	ok "? shows the help"
else
	bad "?: no help" "$scr"
fi
T send-keys -t t x
if wait_gone 'absim tui - keys' 100; then ok "a key closes the help"; else bad "help stays" "$scr"; fi
T send-keys -t t F1
if wait_for 'absim tui - keys' 100; then ok "F1 shows the help"; else bad "F1" "$scr"; fi
T send-keys -t t Escape
wait_gone 'absim tui - keys' 100 >/dev/null

# export the run so far as CSV, into the working directory
T send-keys -t t e
if wait_for 'exported [0-9]+ rows to absim-default-[0-9-]+\.csv' 100; then
	f=$(sed -n 's/.*exported [0-9]* rows to \(absim-default-[0-9-]*\.csv\).*/\1/p' "$scr" | head -n 1)
	rows=$(sed -n 's/.*exported \([0-9]*\) rows.*/\1/p' "$scr" | head -n 1)
	if [ -f "$work/$f" ] && head -n 1 "$work/$f" | grep -q '^t_s,vx_mps,vy_mps,r_radps,' &&
	   [ "$(($(wc -l <"$work/$f") - 1))" -eq "$rows" ] && [ "$rows" -gt 250 ]; then
		ok "e exports $rows rows with the CSV header"
	else
		bad "export file $f" "$scr"
	fi
else
	bad "e: no export message" "$scr"
fi

# v switches the eigenvalue plot between root locus and history
T send-keys -t t v
if wait_for 'Re\(eig\) history' 100; then ok "v shows the eigenvalue history"; else bad "v" "$scr"; fi
T send-keys -t t v
wait_for 'root locus' 100 >/dev/null

# a plot of the run so far, drawn by a child process: the dashboard goes on
T send-keys -t t p
if wait_for 'plot phase: drawing the run so far' 100; then
	ok "p starts a phase-plane plot in the background"
else
	bad "p: no plot message" "$scr"
fi
if command -v gnuplot >/dev/null 2>&1; then
	# an absolute name, and (no DISPLAY) the plot on screen,
	# which Esc closes
	if wait_for 'plot phase: wrote /[^ ]*/absim-default-phase-[0-9-]+\.png' 300; then
		f=$(sed -n 's/.*plot phase: wrote \(\/[^ ]*\/absim-default-phase-[0-9-]*\.png\).*/\1/p' "$scr" | head -n 1)
		if [ -s "$f" ] && [ "$(head -c 4 "$f" | tail -c 3)" = PNG ] && [ "$(dirname "$f")" -ef "$work" ]; then
			ok "the plot is written as a PNG ($f)"
		else
			bad "plot file '$f'" "$scr"
		fi
	else
		bad "p: no plot written" "$scr"
	fi
	T send-keys -t t Escape
	wait_gone '^ plot phase \(text; Esc closes\)' 100 >/dev/null
else
	if wait_for 'plot phase: failed' 300; then ok "p without gnuplot: reported"; else bad "p without gnuplot" "$scr"; fi
fi

# restart: back to t = 0 and the inputs of the preset
T send-keys -t t Up M a
wait_for 'ABS variable' 100 >/dev/null
T send-keys -t t r
if wait_for '^default +t= +0\.000 s .*mu 0\.30  pedal  30 kgf .*ABS fixed' 100; then
	ok "r restarts the run with the preset's inputs"
else
	bad "r: not restarted" "$scr"
fi

# resize re-lays out: 80x24 compact, too small, back to 100x30
T resize-window -t t -x 80 -y 24
if wait_for '^default t= *0\.000s ' 100 && check_layout "resized to 80x24" 80; then
	:
else
	bad "resize to 80x24" "$scr"
fi
T resize-window -t t -x 60 -y 20
if wait_for 'terminal too small: 60x20' 100; then
	ok "a terminal too small gets a message"
else
	bad "too small" "$scr"
fi
T resize-window -t t -x 100 -y 30
if wait_for '^default  t= ' 100 && wait_for 'Eigenvalues' 50; then
	ok "back to 100x30"
else
	bad "resize back" "$scr"
fi

# q quits with status 0 and the terminal restored
T send-keys -t t q
if wait_dead 100; then
	st=$estatus
	alt=$(fmt '#{alternate_on}')
	if [ "$st" = 0 ] && [ "$alt" = 0 ]; then
		ok "q exits 0, alternate screen left"
	else
		bad "q: status '$st', alternate_on '$alt'"
	fi
else
	bad "q did not quit" "$scr"
fi

# ---------------------------------------------------------------- 80x24
start 80 24 NO_COLOR=1 "$ABSIM" tui "$PRESET" --set abs.mode=variable || { bad "tmux"; exit 1; }
cap >/dev/null
check_layout "80x24" 80
if grep -Eq '^default t= *[0-9.]+s 1x +RUN +mu=0\.30 pedal=30kgf steer=\+[0-9.]+deg ABS=variable' "$scr"; then
	ok "80x24: compact status line"
else
	bad "80x24: status line" "$scr"
fi
if wait_for '(FL|FR|RL|RR) .*[2-5] (slow|dump|reaccel|reapply)' 300; then
	ok "80x24: ABS phases"
else
	bad "80x24: ABS phases" "$scr"
fi
if cap_e | grep -q "$(printf '\033')\[3[0-7]m"; then
	bad "NO_COLOR: colours used"
else
	ok "NO_COLOR: no colours"
fi

# speed factor: + steps up the ladder to max, - steps down
T send-keys -t t +
if wait_for ' 2x +RUN' 100; then ok "+ doubles the speed factor"; else bad "+" "$scr"; fi
T send-keys -t t - - - - - - -
if wait_for ' 0\.01x RUN' 100; then ok "- steps down to 0.01x"; else bad "-" "$scr"; fi
i=0
while [ $i -lt 14 ]; do T send-keys -t t +; i=$((i + 1)); done
if wait_for ' max +(RUN|STOP)' 100; then ok "+ up to max"; else bad "max" "$scr"; fi

# at max the run goes to its end; the screen stays with the final state
if wait_for 'stopped at t=[0-9.]+ s' 600 && grep -q ' STOP ' "$scr" && grep -q 'result (= absim run --json)' "$scr" &&
   grep -q 'FL .*RR ' "$scr"; then
	ok "the stopped run stays on screen with its result panel: $(grep -o 'stopped at t=[0-9.]* s' "$scr" | head -n 1)"
else
	bad "run end" "$scr"
fi
T send-keys -t t n
if wait_for 'the run is over; r restarts' 100; then ok "no stepping past the end"; else bad "n after end" "$scr"; fi
T send-keys -t t - - - - - - r
if wait_for ' RUN ' 100 && is_true "$(sim_t) < 3.0"; then
	ok "r restarts a stopped run"
else
	bad "r after stop" "$scr"
fi

# SIGTERM: absim dies of it, the terminal restored
pid=$(cat "$work/pid")
kill -TERM "$pid"
if wait_dead 100; then
	alt=$(fmt '#{alternate_on}')
	if [ "$alt" = 0 ] && [ "$estatus" = 143 ]; then
		ok "SIGTERM: terminal restored, died of the signal"
	else
		bad "SIGTERM: alternate_on '$alt', status '$estatus'" "$scr"
	fi
else
	bad "SIGTERM did not end absim" "$scr"
fi

# Ctrl-C quits like q
start 80 24 "$ABSIM" tui "$PRESET" || { bad "tmux"; exit 1; }
if wait_for 'Eigenvalues'; then
	T send-keys -t t C-c
	if wait_dead 100 && [ "$estatus" = 0 ] && [ "$(fmt '#{alternate_on}')" = 0 ]; then
		ok "Ctrl-C quits, exit 0, terminal restored"
	else
		bad "Ctrl-C: status '$estatus'" "$scr"
	fi
else
	bad "start for Ctrl-C" "$scr"
fi

# F10 quits; a preset error is reported after the screen is given back
start 80 24 "$ABSIM" tui "$PRESET" || { bad "tmux"; exit 1; }
if wait_for 'Eigenvalues'; then
	T send-keys -t t F10
	if wait_dead 100 && [ "$estatus" = 0 ]; then ok "F10 quits"; else bad "F10: status '$estatus'" "$scr"; fi
fi
start 80 24 "$ABSIM" tui no-such-preset-xyz || { bad "tmux"; exit 1; }
if wait_dead 100 && [ "$estatus" = 2 ] &&
   T capture-pane -p -J -S -100 -t t | grep -q 'absim: no-such-preset-xyz'; then
	ok "an unknown preset: message and exit 2"
else
	bad "unknown preset: status '$estatus'" "$scr"
fi

# Ctrl-\ (SIGQUIT) restores the terminal (canonical
# mode, echo, main screen) and absim dies of the signal
start 80 24 "$ABSIM" tui "$PRESET" || { bad "tmux"; exit 1; }
if wait_for 'Eigenvalues'; then
	T send-keys -t t 'C-\'
	if wait_dead 100 && [ "$estatus" = 131 ] && [ "$(fmt '#{alternate_on}')" = 0 ] &&
	   grep -q ' icanon' "$work/stty" && grep -q ' echo ' "$work/stty"; then
		ok "finding8: SIGQUIT: terminal restored, died of the signal"
	else
		bad "finding8: SIGQUIT: status '$estatus', alternate_on '$(fmt '#{alternate_on}')', stty: $(cat "$work/stty" 2>/dev/null | tr '\n' ' ')" "$scr"
	fi
else
	bad "start for SIGQUIT" "$scr"
fi

# Ctrl-Z (SIGTSTP) suspends through ncurses (the screen given back) and fg
# redraws; q still quits with 0.  Job control needs an interactive shell:
# the pane runs bash -i (its history file in the scratch directory) and the
# command is typed into it.
if command -v bash >/dev/null 2>&1; then
	T kill-server >/dev/null 2>&1
	nserv=$((nserv + 1))
	rm -f "$work/status" "$work/pid"
	T new-session -d -s t -x 80 -y 24 -c "$work" "env PS1='$ ' HISTFILE='$work/bash_history' bash --norc --noprofile -i" &&
	T send-keys -t t "sh -c 'echo \$\$ >pid; exec \"\$@\"' x '$ABSIM' tui '$PRESET'" Enter
	if wait_for 'Eigenvalues'; then
		pid=$(cat "$work/pid")
		T send-keys -t t C-z
		n=100
		while [ "$n" -gt 0 ] && ! ps -o stat= -p "$pid" 2>/dev/null | grep -q T; do
			sleep 0.1
			n=$((n - 1))
			# One lost Ctrl-Z was seen once, under the sanitizers on a
			# machine at load 8: a second press, as a user would.
			[ "$n" = 50 ] && T send-keys -t t C-z
		done
		alt=$(fmt '#{alternate_on}')
		T send-keys -t t "fg; echo \$? >status" Enter
		if [ "$n" -gt 0 ] && [ "$alt" = 0 ] && wait_for 'Eigenvalues' 100 &&
		   [ "$(fmt '#{alternate_on}')" = 1 ]; then
			T send-keys -t t q
			k=100
			while [ "$k" -gt 0 ] && [ ! -s "$work/status" ]; do sleep 0.1; k=$((k - 1)); done
			if [ "$(cat "$work/status" 2>/dev/null)" = 0 ]; then
				ok "finding8: Ctrl-Z suspends with the screen given back, fg redraws"
			else
				bad "finding8: Ctrl-Z: q after fg: status '$(cat "$work/status" 2>/dev/null)'" "$scr"
			fi
		else
			bad "finding8: Ctrl-Z: stopped '$n', alternate_on '$alt', no redraw after fg" "$scr"
		fi
	else
		bad "start for Ctrl-Z" "$scr"
	fi
fi

# The pty master closed without a SIGHUP (absim's pty is not its controlling
# terminal): read() gives EIO; absim ends at once with status 3, no busy loop
if command -v python3 >/dev/null 2>&1; then
	res=$(python3 tests/tui_ptyclose.py "$ABSIM")
	case $res in
	"exit 3 "*) ok "finding8: pty closed under the dashboard: $res" ;;
	*) bad "finding8: pty closed under the dashboard: $res" ;;
	esac
fi


# ------------------- compare mode, wheel focus, event log, result panel
PRESETS=$(pwd)/presets

# an unknown or dumb TERM is refused with a message and exit 2
for term in dumb no-such-terminal-xyz; do
	start 80 24 TERM=$term "$ABSIM" tui "$PRESET" || { bad "tmux"; exit 1; }
	if wait_dead 100 && [ "$estatus" = 2 ] &&
	   T capture-pane -p -J -S -100 -t t | grep -q "absim: tui: terminal type '$term'.*absim run"; then
		ok "dashboard: TERM=$term: a message and exit 2"
	else
		bad "dashboard: TERM=$term: status '$estatus'" "$scr"
	fi
done

# a result row of the compare table: res_row LABEL COLUMN (1 = A, 2 = B)
res_row() { sed -n "s/^$1  *\([-0-9.]*\)  *\([-0-9.]*\) .*/\\$2/p" "$scr" | head -n 1; }
# a value of absim run --json: jval FILE KEY
jval() { sed -n "s/^  \"$2\": \([-0-9.e+]*\),*$/\1/p" "$1"; }

# compare mode: fig3-7-abs (A) against fig3-7 (B), both labelled; after
# the stop the table's stop times and distances are those of absim run
"$ABSIM" run "$PRESETS/fig3-7-abs.ini" --json "$work/a.json" -q
"$ABSIM" run "$PRESETS/fig3-7.ini" --json "$work/b.json" -q
start 100 30 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" --compare "$PRESETS/fig3-7.ini" || { bad "tmux"; exit 1; }
if wait_for '^B fig3-7 +ABS off ' && grep -Eq '^A fig3-7-abs +ABS fixed ' "$scr" &&
   [ "$(grep -Ec '^(FL|RL) \[.*(FR|RR) \[' "$scr")" -eq 4 ] && grep -q '^compare ' "$scr"; then
	ok "dashboard: compare: runs A and B labelled with their ABS modes, four wheels each"
else
	bad "dashboard: compare: labels" "$scr"
fi
if grep -q 'A\* .* Bo ' "$scr"; then ok "dashboard: compare: strip charts overlaid (A * B o)"; else bad "dashboard: compare strips" "$scr"; fi
i=0
while [ $i -lt 7 ]; do T send-keys -t t +; i=$((i + 1)); done
if wait_for '^stop dist m ' 600; then
	good=1
	for pair in "stop time s:stop_time_s:3" "stop dist m:stopping_distance_m:2"; do
		lab=${pair%%:*}; rest=${pair#*:}; key=${rest%%:*}; prec=${rest#*:}
		for col in 1 2; do
			f=$work/a.json; [ $col = 2 ] && f=$work/b.json
			want=$(awk -v v="$(jval "$f" "$key")" -v p="$prec" 'BEGIN { printf "%.*f", p, v }')
			got=$(res_row "$lab" $col)
			[ "$got" = "$want" ] || { good=0; echo "# $lab column $col: $got, absim run: $want"; }
		done
	done
	if [ $good = 1 ]; then
		ok "dashboard: compare: stop times and distances of A and B = absim run --json"
	else
		bad "dashboard: compare: result table" "$scr"
	fi
	if grep -Eq '^result +A +B +A - B' "$scr" && grep -Eq '^lock FL s ' "$scr" && grep -Eq '^MFDD' "$scr"; then
		ok "dashboard: compare: the result table has A, B, A - B and the lock times"
	else
		bad "dashboard: compare: table layout" "$scr"
	fi
	# stopped cars: the verdict LOW SPEED, not a SPIN / UNSTABLE flicker
	if [ "$(grep -Ec '^[AB] .* LOW SPEED +STOP' "$scr")" -eq 2 ]; then
		ok "dashboard: compare: both stopped cars judged LOW SPEED"
	else
		bad "dashboard: compare: table layout" "$scr"
	fi
else
	bad "dashboard: compare: no result table" "$scr"
fi
T send-keys -t t e
if wait_for 'exported A [0-9]+ rows to absim-fig3-7-abs-A-.*B [0-9]+ rows to absim-fig3-7-B-' 100; then
	ok "dashboard: compare: e exports both runs, named by run"
else
	bad "dashboard: compare export" "$scr"
fi
T send-keys -t t c
if wait_for '^fig3-7-abs +t= ' 100 && ! grep -q '^B ' "$scr"; then ok "dashboard: c leaves compare mode"; else bad "dashboard: c back" "$scr"; fi
T send-keys -t t c
if wait_for '^B fig3-7-abs +ABS off ' 100; then ok "dashboard: c pairs the preset with itself, ABS off"; else bad "dashboard: c" "$scr"; fi
T send-keys -t t Tab
if wait_for 'keys: A \(Tab\)' 100; then ok "dashboard: Tab: keys act on A"; else bad "dashboard: Tab" "$scr"; fi
T send-keys -t t q
wait_dead 100 >/dev/null

# 80x24 compare: everything needed fits, ? visible
start 80 24 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" --compare-abs || { bad "tmux"; exit 1; }
if wait_for '^B fig3-7-abs +ABS off' && [ "$(grep -Ec '^(FL|RL) \[.*(FR|RR) \[' "$scr")" -eq 4 ] &&
   grep -q '^?Help' "$scr" && awk 'length($0) > 80 { bad = 1 } END { exit bad }' "$scr"; then
	ok "dashboard: 80x24 compare: both runs' wheels and ?Help fit"
else
	bad "dashboard: 80x24 compare" "$scr"
fi
T send-keys -t t q
wait_dead 100 >/dev/null

# wheel focus during fig3-7-abs: every front cycle (dump to dump) passes
# phase 4; single step moves the clock by one 5 ms tick
"$ABSIM" run "$PRESETS/fig3-7-abs.ini" --csv "$work/abs.csv" --dt-out 0.005 -q
start 100 30 "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" || { bad "tmux"; exit 1; }
wait_for 't= +(4\.[5-9]|[5-9]\.)' 300 >/dev/null
T send-keys -t t Space
wait_for ' PAUSE ' 100 >/dev/null
for k in 1 2; do
	T send-keys -t t $k
	w=FL; [ $k = 2 ] && w=FR
	if wait_for "^$w  slip " 100; then
		ph=$(sed -n 's/^phase   //p' "$scr")
		# the cycles between the first and the last dump seen
		cyc=$(printf '%s\n' "$ph" | sed 's/^[^3]*3*//; s/3*[^3]*$//' | tr -s 3 '\n' | grep -c .)
		no4=$(printf '%s\n' "$ph" | sed 's/^[^3]*3*//; s/3*[^3]*$//' | tr -s 3 '\n' | grep -vc 4)
		if [ "$cyc" -ge 3 ] && [ "$no4" -eq 0 ]; then
			ok "dashboard: focus $w: phase 4 in each of $cyc cycles"
		else
			bad "dashboard: focus $w: $cyc cycles, $no4 without phase 4: $ph" "$scr"
		fi
		# 100x30: two traces of at least 4 rows (slip, aw); f brings the
		# pressure in
		sl=$(grep -c '^sl% ' "$scr"); T send-keys -t t f
		if wait_for '^MPa ' 100 && grep -Eq '^valve +[AFSHD ]*D' "$scr" && grep -q '^aw ' "$scr" &&
		   [ "$sl" = 1 ] && ! grep -q '^sl% ' "$scr"; then
			T send-keys -t t f f
			ok "dashboard: focus $w: slip, aw, pressure (f), valve and phase traces"
		else
			bad "dashboard: focus $w: traces" "$scr"
		fi
	else
		bad "dashboard: focus $w" "$scr"
	fi
done
t1=$(sim_t)
want=$(awk "BEGIN { printf \"%.3f\", $t1 + 0.005 }")
T send-keys -t t n
if wait_for "t= *$want s" 100 && sleep 0.3 && [ "$(sim_t)" = "$want" ]; then
	ok "dashboard: focus: n moves the clock by 5 ms ($t1 -> $want)"
else
	bad "dashboard: focus: n: expected $want" "$scr"
fi
T send-keys -t t w w w
if wait_gone '^(FL|FR|RL|RR)  slip ' 100 && grep -q 'Eigenvalues' "$scr"; then ok "dashboard: w cycles the focus off"; else bad "dashboard: w" "$scr"; fi

# event log: the first dump of each front wheel at the first phase-3 row
# of the CSV
T send-keys -t t L
if wait_for 'events +dump/reaccel' 100; then
	good=1
	for w in FL FR; do
		col=21; [ $w = FR ] && col=30
		want=$(awk -F, -v c=$col 'NR > 1 && $c == 3 { printf "%.3f", $1; exit }' "$work/abs.csv")
		got=$(sed -n "s/.*$w *[0-9]*\/ *[0-9]*\/ *[0-9]*\/[0-9]* 1st dump \([0-9.]*\).*/\1/p" "$scr" | head -n 1)
		[ -n "$want" ] && [ "$got" = "$want" ] || { good=0; echo "# $w: log $got, CSV $want"; }
	done
	if [ $good = 1 ]; then ok "dashboard: event log: first dumps at the CSV's first phase 3"; else bad "dashboard: event log" "$scr"; fi
	if grep -Eq ' [0-9]+\.[0-9]{3} (FL|FR|RL|RR) (dump \(3\)|reaccel \(4\)|reapply \(5\))' "$scr"; then
		ok "dashboard: event log lists dump / reaccel / reapply with times"
	else
		bad "dashboard: event log entries" "$scr"
	fi
else
	bad "dashboard: L: no event log" "$scr"
fi
T send-keys -t t Up
if wait_for ' [0-9]+\.[0-9]{3} -- pedal 35 kgf' 100; then ok "dashboard: event log: a live input change"; else bad "dashboard: input event" "$scr"; fi

# the help: every key, then the page on reading the screen
T send-keys -t t '?'
if wait_for 'absim tui - keys' 100 && grep -q 'compare' "$scr" && grep -q 'wheel focus' "$scr" &&
   grep -q 'event log' "$scr"; then
	ok "dashboard: help lists the new keys"
else
	bad "dashboard: help keys" "$scr"
fi
T send-keys -t t '?'
if wait_for 'reading the screen' 100 && grep -q 'LOW SPEED' "$scr" && grep -q 'UNSTABLE' "$scr" &&
   grep -q 'zeta_pair' "$scr"; then
	ok "dashboard: help explains the verdict"
else
	bad "dashboard: help page 2" "$scr"
fi
T send-keys -t t x
wait_gone 'reading the screen' 100 >/dev/null
# the result panel at the end of the run, until the restart; after r
# (the preset's inputs again) its numbers are those of absim run
T send-keys -t t L Space + + + + + + +
if wait_for 'result \(= absim run' 600; then
	ok "dashboard: the result panel at the end"
else
	bad "dashboard: result panel" "$scr"
fi
T send-keys -t t - - - - - - - r
if wait_for ' RUN ' 100 && wait_gone 'result \(= absim run' 100; then
	ok "dashboard: the result panel stays until the restart"
else
	bad "dashboard: result panel after r" "$scr"
fi
T send-keys -t t + + + + + + +
if wait_for 'result \(= absim run' 600; then
	want=$(awk -v v="$(jval "$work/a.json" stopping_distance_m)" 'BEGIN { printf "%.2f", v }')
	got=$(sed -n 's/^stop dist m  *\([0-9.]*\).*/\1/p' "$scr")
	want2=$(awk -v v="$(jval "$work/a.json" stop_time_s)" 'BEGIN { printf "%.3f", v }')
	got2=$(sed -n 's/^stop time s  *\([0-9.]*\).*/\1/p' "$scr")
	if [ "$got" = "$want" ] && [ "$got2" = "$want2" ]; then
		ok "dashboard: result panel = absim run --json ($got m, $got2 s)"
	else
		bad "dashboard: result panel: $got m $got2 s, absim run: $want m $want2 s" "$scr"
	fi
else
	bad "dashboard: no result panel after the second run" "$scr"
fi
T send-keys -t t q
wait_dead 100 >/dev/null

# ---- replay, branch, plots inside the terminal ---------------------------
"$ABSIM" run "$PRESETS/fig3-7-abs.ini" --csv "$work/r15.csv" --dt-out 0.005 --json "$work/r15.json" -q
# column of a CSV field by name
csv_col() { head -n 1 "$work/r15.csv" | tr ',' '\n' | grep -nx "$1" | cut -d: -f1; }
c_t=$(csv_col t_s)
c_ph=$(csv_col phase_fl)
c_sl=$(csv_col slip_fl)
dump_t=$(awk -F, -v c=$c_ph -v ct=$c_t 'NR > 1 && $c == 3 { printf "%.3f", $ct; exit }' "$work/r15.csv")
dump_slip=$(awk -F, -v c=$c_ph -v cs=$c_sl 'NR > 1 && $c == 3 { printf "%.1f", 100 * $cs; exit }' "$work/r15.csv")
# to_first_dump: Home, then ] until the message names the first FL dump
to_first_dump() {
	T send-keys -t t Home
	wait_for ' REPLAY ' 100 >/dev/null || return 1
	i=0
	while [ $i -lt 10 ]; do
		T send-keys -t t ']'
		sleep 0.2
		cap
		grep -q 'event [0-9.]* s FL dump' "$scr" && return 0
		i=$((i + 1))
	done
	return 1
}
fl_slip() { cap; sed -n 's/^FL  slip *\([0-9.]*\)%.*/\1/p' "$scr" | head -n 1; }

start 100 30 DISPLAY= "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" || { bad "tmux"; exit 1; }
T send-keys -t t + + + + + + +
wait_for 'stopped at t=' 600 >/dev/null
T send-keys -t t 1
if to_first_dump && [ "$(sim_t)" = "$dump_t" ] && [ "$(fl_slip)" = "$dump_slip" ] &&
   grep -q "^fig3-7-abs *t= *$dump_t s .* REPLAY " "$scr"; then
	ok "replay: ] scrubs to the first FL dump: t=$dump_t s and slip $dump_slip % as the CSV"
else
	bad "replay: replay to the first dump (CSV: t=$dump_t slip $dump_slip; screen t=$(sim_t) slip $(fl_slip))" "$scr"
fi
# , and . : one recorded tick back and on, the CSV's row there
prev_t=$(awk "BEGIN { printf \"%.3f\", $dump_t - 0.005 }")
prev_slip=$(awk -F, -v ct=$c_t -v cs=$c_sl -v t=$prev_t 'NR > 1 && sprintf("%.3f", $ct) == t { printf "%.1f", 100 * $cs; exit }' "$work/r15.csv")
T send-keys -t t ','
if wait_for "t= *$prev_t s" 100 && [ "$(fl_slip)" = "$prev_slip" ]; then
	T send-keys -t t '.'
	if wait_for "t= *$dump_t s" 100; then ok "replay: , and . step one tick ($prev_t s, slip $prev_slip %)"
	else bad "replay: ." "$scr"; fi
else
	bad "replay: , (want t=$prev_t slip $prev_slip)" "$scr"
fi
# branch there with the pedal released, slowly, then 0.5 s (100 ticks) on
T send-keys -t t - - - - - - - - - - - - -
fl0=$(sed -n 's/^FL *\([0-9.]*\) km\/h.*/\1/p' "$scr" | head -n 1)
T send-keys -t t Down Down Down Down Down Down
wait_for 'branch input: pedal 0 kgf' 100 >/dev/null
T send-keys -t t b
if wait_for "branched at t=$dump_t s with new inputs" 100; then
	T send-keys -t t Space
	wait_for ' PAUSE ' 100 >/dev/null
	# the newest entries of the log: the branch and its input
	T send-keys -t t 0 L
	if wait_for " $dump_t -- branch at $dump_t s" 100 && grep -q " $dump_t -- pedal 0 kgf" "$scr"; then
		ok "replay: the branch and its input in the event log"
	else
		bad "replay: branch in the log" "$scr"
	fi
	T send-keys -t t L
	wait_for 'Eigenvalues' 100 >/dev/null
	t_b=$(sim_t)
	n100=$(awk "BEGIN { print int((($dump_t + 0.5) - $t_b) / 0.005 + 0.5) }")
	steps "$n100" >/dev/null
	cap
	slips=$(grep -Eo 'slip \[[^]]*\] +-?[0-9.]+%' "$scr" | sed 's/.*\] *//; s/%//')
	fl1=$(sed -n 's/^FL *\([0-9.]*\) km\/h.*/\1/p' "$scr" | head -n 1)
	nsl=$(printf '%s\n' "$slips" | grep -c .)
	big=$(printf '%s\n' "$slips" | awk '$1 > 2.0 || $1 < -2.0' | head -n 1)
	if [ "$(sim_t)" = "$(awk "BEGIN { printf \"%.3f\", $dump_t + 0.5 }")" ] && [ "$nsl" -eq 4 ] &&
	   [ -z "$big" ] && ! grep -q LOCKED "$scr" && is_true "$fl1 > $fl0"; then
		ok "replay: branch with the pedal released: 0.5 s later no wheel locked, slips $(echo $slips), FL $fl0 -> $fl1 km/h"
	else
		bad "replay: branch, pedal released (t=$(sim_t), slips $(echo $slips), FL $fl0 -> $fl1)" "$scr"
	fi
else
	bad "replay: b (pedal released)" "$scr"
fi
# branch with nothing changed: the stop of the original run
want_d=$(sed -n 's/.*"stopping_distance_m": *\([-0-9.e+]*\).*/\1/p' "$work/r15.json" | head -n 1)
want_d=$(awk "BEGIN { printf \"%.2f\", $want_d }")
T send-keys -t t r
wait_for ' PAUSE ' 100 >/dev/null     # r keeps the run paused
T send-keys -t t + + + + + + + + + + + + + Space
wait_for 'stopped at t=' 600 >/dev/null
# at 1x, so that the message stays while the branch runs
if to_first_dump && T send-keys -t t - - - - - - b && wait_for "branched at t=$dump_t s" 100 &&
   T send-keys -t t + + + + + + && wait_for 'stopped at t=' 600; then
	got_d=$(sed -n 's/^stop dist m *\([0-9.]*\).*/\1/p' "$scr" | head -n 1)
	if [ "$got_d" = "$want_d" ]; then
		ok "replay: branch unchanged at the first dump: stop distance $got_d m = absim run --json"
	else
		bad "replay: branch unchanged: stop distance $got_d, JSON $want_d" "$scr"
	fi
else
	bad "replay: branch unchanged" "$scr"
fi
# the slip plot: on screen (no DISPLAY: gnuplot's text), Esc closes it,
# the PNG at its absolute path, in the event log; twice within a second:
# two files
if command -v gnuplot >/dev/null 2>&1; then
	T send-keys -t t s
	if wait_for 'Wheel slips in the ABS band' 300 && wait_for 'plot slip: wrote /' 300; then
		png=$(sed -n 's/.*plot slip: wrote \(\/[^ ]*\.png\).*/\1/p' "$scr" | head -n 1)
		if [ -s "$png" ] && [ "$(head -c 4 "$png" | tail -c 3)" = PNG ] && grep -q '^ plot slip (text; Esc closes) /' "$scr"; then
			ok "replay: s draws the slip plot on screen and writes $png"
		else
			bad "replay: s: PNG '$png'" "$scr"
		fi
		T send-keys -t t Escape
		if wait_gone 'Wheel slips in the ABS band' 100; then ok "replay: Esc closes the plot"; else bad "replay: Esc" "$scr"; fi
		T send-keys -t t L
		if wait_for ' -- plot slip /' 100; then ok "replay: the PNG's path is in the event log"; else bad "replay: plot in the log" "$scr"; fi
		T send-keys -t t L
		n0=$(ls "$work"/absim-fig3-7-abs-slip-*.png | wc -l)
		T send-keys -t t s s
		i=0
		while [ $i -lt 100 ] && [ "$(ls "$work"/absim-fig3-7-abs-slip-*.png | wc -l)" -lt $((n0 + 2)) ]; do
			sleep 0.1
			i=$((i + 1))
		done
		if [ "$(ls "$work"/absim-fig3-7-abs-slip-*.png | wc -l)" -eq $((n0 + 2)) ]; then
			ok "replay: s twice within a second: two PNG files"
		else
			bad "replay: s s: $(ls "$work"/absim-fig3-7-abs-slip-*.png)" "$scr"
		fi
		wait_for 'Wheel slips in the ABS band' 300 >/dev/null
		T send-keys -t t Escape
	else
		bad "replay: s: no plot on screen" "$scr"
	fi
fi
T send-keys -t t q
wait_dead 100 >/dev/null

# compare mode: the plot overlays both runs; replay and branch both
if command -v gnuplot >/dev/null 2>&1; then
	start 100 30 DISPLAY= "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" --compare "$PRESETS/fig3-7.ini" || { bad "tmux"; exit 1; }
	T send-keys -t t + + + + + + +
	wait_for 'A stopped at t=.*B stopped at t=' 600 >/dev/null
	T send-keys -t t j
	if wait_for 'plot path: wrote /[^ ]*absim-fig3-7-abs-A-fig3-7-B-path-' 300 &&
	   grep -q 'A: fig3-7-abs (ABS fixed)' "$scr" && grep -q 'B: fig3-7 (ABS off)' "$scr"; then
		ok "replay: compare: the path plot overlays A and B"
	else
		bad "replay: compare plot" "$scr"
	fi
	T send-keys -t t Escape
	wait_gone 'Trajectory and the initial circle' 100 >/dev/null
	T send-keys -t t Home ']' ']' b
	if wait_for 'branched at t=[0-9.]* s \(both runs\)' 100; then ok "replay: compare: b branches both runs"; else bad "replay: compare branch" "$scr"; fi
	T send-keys -t t q
	wait_dead 100 >/dev/null
fi

# --plots: png writes the file only; a bad value is refused.  tmux 3.3a
# answers the DA1 query without sixel, so the default draws text (above);
# sixel itself cannot be seen here (tests/test_termq.c asks a fake
# terminal; tests/test_plot.c checks the sixel bytes).
start 100 30 DISPLAY= "$ABSIM" tui "$PRESETS/fig3-7-abs.ini" --plots png || { bad "tmux"; exit 1; }
wait_for 't= +[1-9]' 300 >/dev/null
T send-keys -t t s
if wait_for 'plot slip: wrote /' 300 && ! grep -q 'Wheel slips in the ABS band' "$scr"; then
	ok "replay: --plots png: the PNG, no overlay"
else
	bad "replay: --plots png" "$scr"
fi
# a reply to the DA1 query that comes late (a slow link) is not taken for
# keys: ESC [ ? 1 ; 2 c would otherwise be Esc, [ (replay), ? (help), 1
# (focus), 2, c (compare)
T send-keys -t t -l "$(printf '\033[?1;2c')"
sleep 0.5
cap
if ! grep -q 'absim tui - keys' "$scr" && ! grep -q ' REPLAY ' "$scr" && ! grep -q '^B ' "$scr" &&
   ! grep -q '^FL  slip ' "$scr"; then
	ok "replay: a late DA1 reply is swallowed, not read as keys"
else
	bad "replay: late DA1 reply" "$scr"
fi
T send-keys -t t q
wait_dead 100 >/dev/null
out=$(script -qc "$ABSIM tui --plots jpeg" /dev/null 2>&1 </dev/null)
if printf '%s\n' "$out" | grep -q -- '--plots jpeg: expected sixel, text, png or window'; then
	ok "replay: --plots with a bad value: the message"
else
	bad "replay: --plots jpeg: $out"
fi

echo "tui: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
