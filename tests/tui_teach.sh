#!/bin/sh
# tests/tui_teach.sh - the dashboard as a teacher uses it, in a detached
# tmux session (tests/tui/harness.sh): the split-mu lesson's numbers
# (hand-wheel correction, offset at the stop, mu under each side) in the
# result panel and the compare table equal to absim run --json, the status
# line on a split road, --set-a / --set-b, and the ABS key of one run in
# compare mode.  Run by `make check`; skips (exit 0) without tmux.
set -u

. "$(dirname "$0")/tui/harness.sh"

if ! command -v tmux >/dev/null 2>&1; then
	echo "SKIP: tmux is not installed"
	exit 0
fi

PRESETS=$(pwd)/presets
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

echo "tui_teach: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
