#!/bin/sh
# examples/parallel-sweep.sh - one absim sweep split into shards that GNU
# parallel runs, on this machine or on ssh hosts, then merged into the file
# an unsharded `absim sweep` would write.
#
#   examples/parallel-sweep.sh [-n SHARDS] [-S HOSTS] [-a ABSIM] RESULTS.csv \
#           -- PRESET [sweep options: --vary, --cases, --design, --set ...]
#
#   -n SHARDS  number of shards (default $SHARDS, else 4 x the local CPUs,
#              or 2 per host)
#   -S HOSTS   GNU parallel's --sshlogin list ("host1,4/host2,:" ...); each
#              host needs absim on its PATH (or -a) and the preset (a bundled
#              name, or the same path there).  Each host runs one shard at a
#              time with all its CPUs (absim's default -j); the shard files
#              come back with --return and are removed there (--cleanup).
#              Without -S the shards run here, each with -j 1, as many at
#              once as there are CPUs.
#   -a ABSIM   the absim program (default $ABSIM, else absim)
#
# Shard K of N runs the case ids with id mod N = K (absim sweep --shard).
# The merge refuses shards of different sweeps, a missing shard or a case
# given twice.  Example:
#   examples/parallel-sweep.sh -n 6 mu-pedal.csv -- default \
#       --vary road.mu=0.2:1:20 --vary maneuver.pedal_kgf=10:80:17 \
#       --vary abs.mode=off,fixed,variable
set -eu
# GNU parallel quotes the command for the shell named by $SHELL; without it
# (cron, CI runners, `env -i`) the remote jobs do not run at all
SHELL=${SHELL:-/bin/sh}
export SHELL
n=${SHARDS:-}
hosts=
absim=${ABSIM:-absim}
while getopts n:S:a: opt; do
	case $opt in
	n) n=$OPTARG ;;
	S) hosts=$OPTARG ;;
	a) absim=$OPTARG ;;
	*) echo "usage: $0 [-n SHARDS] [-S HOSTS] [-a ABSIM] RESULTS.csv -- PRESET [sweep options]" >&2
	   exit 2 ;;
	esac
done
shift $((OPTIND - 1))
[ $# -ge 3 ] && [ "$2" = "--" ] || {
	echo "usage: $0 [-n SHARDS] [-S HOSTS] [-a ABSIM] RESULTS.csv -- PRESET [sweep options]" >&2
	exit 2
}
out=$1
shift 2
command -v parallel >/dev/null 2>&1 || { echo "$0: GNU parallel not found (Debian: apt install parallel)" >&2; exit 3; }
cpus=$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)
if [ -z "$n" ]; then
	if [ -n "$hosts" ]; then n=$(( $(printf '%s\n' "$hosts" | tr ',' '\n' | grep -c .) * 2 )); else n=$((4 * cpus)); fi
fi
dir=$(mktemp -d "${TMPDIR:-/tmp}/absim-shards.XXXXXX")
trap 'rm -rf "$dir"' EXIT

# the sweep's options, quoted once for the remote shell
args=
for a in "$@"; do
	args="$args '$(printf '%s' "$a" | sed "s/'/'\\\\''/g")'"
done

if [ -n "$hosts" ]; then
	# one shard per host at a time; the shard file and its metadata sidecar
	# come back, and are removed there
	(cd "$dir" && seq 0 $((n - 1)) | parallel --sshlogin "$hosts" --jobs 1 --halt now,fail=1 \
		--return "shard-{}.csv" --return "shard-{}.csv.meta.json" --cleanup \
		"$absim sweep $args --shard {}/$n --out shard-{}.csv --quiet || [ \$? -eq 1 ]")
else
	seq 0 $((n - 1)) | parallel --jobs "$cpus" --halt now,fail=1 \
		"$absim sweep $args --shard {}/$n -j 1 --out '$dir/shard-{}.csv' --quiet || [ \$? -eq 1 ]"
fi
# exit 1 of a shard (some case failed or was rejected) is a result; the
# merge reports it again
files=
k=0
while [ $k -lt "$n" ]; do
	files="$files $dir/shard-$k.csv"
	k=$((k + 1))
done
# shellcheck disable=SC2086
"$absim" sweep --merge "$out" $files
