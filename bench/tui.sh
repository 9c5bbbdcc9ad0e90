#!/bin/sh
# bench/tui.sh ABSIM [SECONDS]: the dashboard's cost (doc/performance.md), measured in
# a detached tmux at 100x30 while fig3-7-abs runs at 1x: one run, then
# compare mode (--compare-abs).  For each: CPU of one core over SECONDS of
# wall clock from t = 0.5 s (/proc/PID/stat), the frame time the help
# overlay reports, write() calls and bytes per second to the terminal
# (strace -f, in a second pass, since tracing slows the process), and peak
# resident memory (VmHWM).  A benchmark, not a test: nothing is asserted.
# Needs tmux; strace is optional (the write counts are left out without it).
set -u
ABSIM=${1:-./absim}
SECS=${2:-5}
case $ABSIM in /*) ;; *) ABSIM=$(pwd)/$ABSIM ;; esac
PRESET=$(pwd)/presets/fig3-7-abs.ini
command -v tmux >/dev/null 2>&1 || { echo "bench-tui: needs tmux"; exit 0; }
T=$(mktemp -d "${TMPDIR:-/tmp}/absim-bench-tui.XXXXXX")
S=$T/sock
trap 'tmux -S "$S" kill-server >/dev/null 2>&1; rm -rf "$T"' EXIT
HZ=$(getconf CLK_TCK)

# start CMD...: a fresh tmux server running CMD in a 100x30 pane
start() {
	tmux -S "$S" kill-server >/dev/null 2>&1
	tmux -S "$S" -f /dev/null new-session -d -s b -x 100 -y 30 -c "$T" \
		"sh -c 'echo \$\$ >$T/pid; exec \"\$@\"' x $*"
	n=50
	while [ "$n" -gt 0 ] && [ ! -s "$T/pid" ]; do sleep 0.1; n=$((n - 1)); done
}
ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat"; }

measure() {     # LABEL ARGS...
	label=$1
	shift
	rm -f "$T/pid"
	start "$ABSIM" tui "$PRESET" "$@"
	pid=$(cat "$T/pid")
	sleep 0.5
	c0=$(ticks "$pid")
	sleep "$SECS"
	c1=$(ticks "$pid")
	tmux -S "$S" send-keys -t b '?'
	sleep 0.3
	frame=$(tmux -S "$S" capture-pane -p -t b | sed -n 's/.*frame \([0-9.]*\) ms (sim \([0-9.]*\) draw \([0-9.]*\), max \([0-9.]*\)).*/\1 ms (sim \2, draw \3, max \4)/p')
	hwm=$(awk '/^VmHWM:/ { print $2 }' "/proc/$pid/status")
	tmux -S "$S" send-keys -t b q
	wr="(no strace)"
	if command -v strace >/dev/null 2>&1; then
		rm -f "$T/pid"
		start strace -f -e trace=write -o "$T/trace" "$ABSIM" tui "$PRESET" "$@"
		sleep "$(awk -v s="$SECS" 'BEGIN { print s + 0.5 }')"
		tmux -S "$S" send-keys -t b q
		sleep 0.5
		wr=$(awk -v s="$SECS" '/write\(1,/ { n++; sub(/.*= /, ""); b += $0 }
			END { printf "%.0f writes/s, %.0f bytes/s", n / (s + 0.5), b / (s + 0.5) }' "$T/trace")
	fi
	awk -v l="$label" -v c="$((c1 - c0))" -v hz="$HZ" -v s="$SECS" -v f="$frame" -v m="$hwm" -v w="$wr" 'BEGIN {
		printf "%-12s CPU %5.1f %% of a core; frame %s; %s; peak RSS %.1f MiB\n",
			l, 100 * c / hz / s, f, w, m / 1024 }'
}

echo "absim tui fig3-7-abs at 1x, 100x30, ${SECS} s from t = 0.5 s ($(grep -c ^processor /proc/cpuinfo) CPUs, load $(cut -d' ' -f1 /proc/loadavg))"
measure "one run"
measure "compare" --compare-abs
