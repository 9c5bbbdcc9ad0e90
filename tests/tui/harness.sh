# tests/tui/harness.sh - sourced by the dashboard's tmux tests
# (tests/tui.sh, tests/tui_teach.sh): absim in a detached tmux session on a
# private socket in a scratch directory, the screen captured to $scr, and
# waits that poll the screen until a deadline (upper bounds: no assertion
# depends on how fast the machine is).  Needs tmux (the caller checks).
# Defines ok/bad (counting into $pass/$fail), start, cap, wait_for,
# wait_gone, wait_dead, sim_t, vfield, is_true, steps, line_of.

ABSIM=${ABSIM:-./absim}
case $ABSIM in /*) ;; *) ABSIM=$(pwd)/$ABSIM ;; esac

pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok - $1"; }
bad() {
	fail=$((fail + 1))
	echo "FAIL - $1"
	if [ -n "${2-}" ] && [ -f "$2" ]; then
		echo "--- screen:"
		cat "$2"
		echo "---"
	fi
}


export LC_ALL=C.UTF-8
unset TMUX
nserv=0
work=$(mktemp -d "${TMPDIR:-/tmp}/absim-tui-test.XXXXXX")
scr=$work/screen.txt
# each server's socket lives in the scratch directory, removed at the end
T() { tmux -S "$work/sock-$nserv" -f /dev/null -u "$@"; }
cleanup() { T kill-server >/dev/null 2>&1; rm -rf "$work"; }
trap cleanup EXIT
trap 'exit 1' INT TERM

# absim runs in the scratch directory (exports land there) and is given
# the bundled preset by path; its name stays "default".
PRESET=$(pwd)/presets/default.ini

# The pane runs absim through this wrapper, which records absim's pid and,
# when it has ended, its exit status (128 + N for signal N): tmux's own
# #{pane_dead_status} is not always filled in by tmux 3.3.  The wrapper
# shell catches SIGINT so that it survives a Ctrl-C meant for absim.
cat >"$work/run.sh" <<'EOF'
trap : INT QUIT
rm -f "$W/status" "$W/pid"
sh -c 'echo $$ >"$0.tmp" && mv "$0.tmp" "$0" && exec "$@"' "$W/pid" "$@"
st=$?
stty -a >"$W/stty" 2>/dev/null
echo $st >"$W/status.tmp" && mv "$W/status.tmp" "$W/status"
EOF

# start W H [ENV=VALUE...] ABSIM ARGS...: a new tmux server (its own
# socket, so it never races with the end of the last one) whose pane runs
# absim.  The pane starts as a placeholder so that remain-on-exit is set
# before absim can exit.
start() {
	w=$1
	h=$2
	shift 2
	T kill-server >/dev/null 2>&1
	nserv=$((nserv + 1))
	rm -f "$work/status" "$work/pid"
	T new-session -d -s t -x "$w" -y "$h" -c "$work" "sleep 1000000" || return 1
	T set-option -g remain-on-exit on >/dev/null
	T respawn-pane -k -t t "W='$work' exec sh '$work/run.sh' env $* " >/dev/null
}

cap() { T capture-pane -p -t t >"$scr" 2>/dev/null; }
cap_e() { T capture-pane -p -e -t t 2>/dev/null; }
fmt() { T display-message -p -t t "$1" 2>/dev/null; }

# Every wait is an upper bound (a pass returns at once): scaled for a
# loaded machine, and more under the sanitizers (check-sanitize sets
# ASAN_OPTIONS), which run the dashboard several times slower.
if [ -n "${ASAN_OPTIONS:-}" ]; then WAIT_SCALE=6; else WAIT_SCALE=3; fi

# wait_for ERE [TENTHS]: poll the screen until a line matches (default 20 s,
# times WAIT_SCALE).
wait_for() {
	n=$((${2:-200} * WAIT_SCALE))
	while [ "$n" -gt 0 ]; do
		cap
		grep -Eq -- "$1" "$scr" && return 0
		sleep 0.1
		n=$((n - 1))
	done
	return 1
}

# wait_gone ERE [TENTHS]
wait_gone() {
	n=$((${2:-200} * WAIT_SCALE))
	while [ "$n" -gt 0 ]; do
		cap
		grep -Eq -- "$1" "$scr" || return 0
		sleep 0.1
		n=$((n - 1))
	done
	return 1
}

# wait_dead [TENTHS]: until absim has exited and the pane is dead;
# then $estatus is absim's exit status
wait_dead() {
	n=$((${1:-200} * WAIT_SCALE))
	estatus=
	while [ "$n" -gt 0 ]; do
		if [ -f "$work/status" ] && [ "$(fmt '#{pane_dead}')" = 1 ]; then
			estatus=$(cat "$work/status")
			return 0
		fi
		sleep 0.1
		n=$((n - 1))
	done
	return 1
}

# simulated time on the status line (wide "t=  3.450 s" or compact "t= 3.450s")
sim_t() { cap; sed -n '1s/.*t= *\([0-9][0-9.]*\).*/\1/p' "$scr"; }
# a field of the vehicle lines: vfield LABEL -> the number after it
vfield() { cap; sed -n '2,3s/.*'"$1"' *\([-+]\{0,1\}[0-9][0-9.]*\).*/\1/p' "$scr" | head -n 1; }
# awk comparisons
is_true() { awk "BEGIN { exit !($1) }"; }
# step N: press n N times and wait for the clock to show the last one
steps() {
	k=$1
	t_from=$(sim_t)
	while [ "$k" -gt 0 ]; do
		T send-keys -t t n
		k=$((k - 1))
	done
	want=$(awk "BEGIN { printf \"%.3f\", $t_from + $1 * 0.005 }")
	wait_for "t= *$want" 100
}

# line number of the first line matching ERE
line_of() { grep -En -- "$1" "$scr" | head -n 1 | cut -d: -f1; }
