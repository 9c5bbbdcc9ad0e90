#!/bin/sh
# bench/sweep.sh ABSIM [JOBS]: the reference sweep of doc/sweeps.md (default
# preset, road.mu 0.2-1.0 in 20 values x maneuver.pedal_kgf 10-80 in 17
# values x abs.mode off, fixed, variable = 1020 cases), once in-process with
# absim sweep, once as one `absim run` process per case (xargs -P JOBS) for
# comparison.  Prints cases/s and CPU per case of each.  A benchmark, not a
# test: nothing is asserted.
set -u
ABSIM=${1:-./absim}
JOBS=${2:-$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 2)}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

now() { date +%s.%N; }
# user+sys seconds of this shell's children so far (the second line of
# `times`, run in this shell: a $(...) subshell would count its own)
cpu() { times > "$T/times"; sed -n 2p "$T/times" | awk '{ gsub(/s/, "", $1); gsub(/s/, "", $2);
	split($1, u, "m"); split($2, s, "m"); printf "%.3f\n", u[1] * 60 + u[2] + s[1] * 60 + s[2] }' > "$T/cpu"; }

echo "reference sweep: 1020 cases, -j $JOBS, $(grep -c ^processor /proc/cpuinfo 2>/dev/null || echo '?') CPUs online"
cpu; c0=$(cat "$T/cpu"); t0=$(now)
"$ABSIM" sweep default --vary road.mu=0.2:1:20 --vary maneuver.pedal_kgf=10:80:17 \
	--vary abs.mode=off,fixed,variable -j "$JOBS" --out "$T/sweep.csv" --quiet
rc=$?
t1=$(now); cpu; c1=$(cat "$T/cpu")
n=$(grep -c '^[0-9]' "$T/sweep.csv")
awk -v n="$n" -v a="$t0" -v b="$t1" -v ca="$c0" -v cb="$c1" -v rc="$rc" 'BEGIN {
	w = b - a; c = cb - ca
	printf "absim sweep        %4d cases in %7.2f s wall: %7.1f cases/s, %6.1f ms CPU per case (exit %d)\n",
		n, w, n / w, 1000 * c / n, rc }'

# the same cases, one process each
sed '/^#/d' "$T/sweep.csv" | sed 1d | cut -d, -f2-4 | tr ',' ' ' |
	while read -r mu pedal mode; do
		printf '%s\n' "run default --set road.mu=$mu --set maneuver.pedal_kgf=$pedal --set abs.mode=$mode --json /dev/null --quiet"
	done > "$T/cmds"
cpu; c0=$(cat "$T/cpu"); t0=$(now)
xargs -P "$JOBS" -L 1 "$ABSIM" < "$T/cmds"
t1=$(now); cpu; c1=$(cat "$T/cpu")
awk -v n="$n" -v a="$t0" -v b="$t1" -v ca="$c0" -v cb="$c1" 'BEGIN {
	w = b - a; c = cb - ca
	printf "absim run per case %4d cases in %7.2f s wall: %7.1f cases/s, %6.1f ms CPU per case\n",
		n, w, n / w, 1000 * c / n }'
