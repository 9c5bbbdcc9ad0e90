#!/bin/sh
# examples/slurm-sweep.sh - one absim sweep as a Slurm job array, one shard
# per array task, plus a merge job that runs when every task has succeeded
# and writes the file an unsharded `absim sweep` would write.
#
#   examples/slurm-sweep.sh [-n SHARDS] [-d DIR] [-c CPUS] [-a ABSIM]
#           RESULTS.csv -- PRESET [sweep options: --vary, --cases, --design, --set ...]
#
#   -n SHARDS  number of array tasks = shards (default $SHARDS, else 4)
#   -d DIR     shared directory for the job scripts, shard files and logs
#              (default $SHARD_DIR, else RESULTS.shards beside RESULTS.csv);
#              every node must see it at the same path
#   -c CPUS    --cpus-per-task of each array task (default: the cluster's);
#              absim sweep's default -j is the CPUs the task is allowed
#              (sched_getaffinity), so each shard uses its allocation
#   -a ABSIM   the absim program on the nodes (default $ABSIM, else absim)
#
# Submits `sbatch --array=0-(SHARDS-1)`: task K runs
#   ABSIM sweep PRESET ... --shard $SLURM_ARRAY_TASK_ID/SHARDS
#         --resume --out DIR/shard-K.csv
# (SHARDS written into DIR/shard.sh, not Slurm's task count, so that
# `sbatch --array=K1,K2 DIR/shard.sh` reruns only tasks K1 and K2)
# (shard K of N holds the case ids with id mod N = K; --resume makes a
# requeued or resubmitted task run only the ids its journal lacks), then
#   sbatch --dependency=afterok:ARRAY --kill-on-invalid-dep=yes
# for `ABSIM sweep --merge RESULTS.csv DIR/shard-0.csv ...`.  A task whose
# sweep exits 1 (some case failed or was rejected) still counts as done: the
# failures are rows of the results, and the merge job exits 1 for them.  Any
# other failure of a task (bad command line, I/O, killed) cancels the merge.
# The merge refuses shards of different sweeps, a missing shard or a case
# given twice.  A relative PRESET, RESULTS or DIR is taken from the
# directory you submit from (the jobs run there too).
#
# Before submitting, `sbatch --test-only` checks that Slurm can run the
# array at all; when it cannot (more CPUs per task than any node has, an
# unknown partition), the script says why and exits 3 with nothing
# submitted, instead of leaving jobs pending forever.
#
# Partition, account, time limit and the like come from sbatch's own input
# environment variables (SBATCH_PARTITION, SBATCH_ACCOUNT, SBATCH_TIMELIMIT,
# ...), which apply to both jobs.  Prints the two job ids; the last line is
# "merge job: ID".  Watch with `squeue -u $USER`; logs are DIR/shard-K.log
# and DIR/merge.log.  Example:
#   examples/slurm-sweep.sh -n 8 -c 4 mu-pedal.csv -- default \
#       --vary road.mu=0.2:1:20 --vary maneuver.pedal_kgf=10:80:17 \
#       --vary abs.mode=off,fixed,variable
set -eu
n=${SHARDS:-4}
dir=${SHARD_DIR:-}
cpus=
absim=${ABSIM:-absim}
usage() {
	echo "usage: $0 [-n SHARDS] [-d DIR] [-c CPUS] [-a ABSIM] RESULTS.csv -- PRESET [sweep options]" >&2
	exit 2
}
while getopts n:d:c:a: opt; do
	case $opt in
	n) n=$OPTARG ;;
	d) dir=$OPTARG ;;
	c) cpus=$OPTARG ;;
	a) absim=$OPTARG ;;
	*) usage ;;
	esac
done
shift $((OPTIND - 1))
[ $# -ge 3 ] && [ "$2" = "--" ] || usage
case $n in '' | *[!0-9]* | 0*) echo "$0: -n $n: want a whole number >= 1" >&2; exit 2 ;; esac
case $cpus in *[!0-9]* | 0*) echo "$0: -c $cpus: want a whole number >= 1" >&2; exit 2 ;; esac
out=$1
shift 2
command -v sbatch >/dev/null 2>&1 || { echo "$0: sbatch not found (Slurm's client commands; Debian: slurm-client)" >&2; exit 3; }

abspath() { case $1 in /*) printf '%s\n' "$1" ;; *) printf '%s/%s\n' "$(pwd)" "$1" ;; esac; }
out=$(abspath "$out")
[ -n "$dir" ] || dir=${out%.csv}.shards
dir=$(abspath "$dir")
case $absim in */*) absim=$(abspath "$absim") ;; esac
mkdir -p "$dir" "$(dirname "$out")"

# quote one word for sh
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
args=
for a in "$@"; do args="$args $(q "$a")"; done

cat >"$dir/shard.sh" <<EOF
#!/bin/sh
# one shard of the sweep; written by slurm-sweep.sh
k=\$SLURM_ARRAY_TASK_ID
$(q "$absim") sweep$args --shard "\$k/$n" --resume --out $(q "$dir")/shard-"\$k".csv --quiet
rc=\$?
[ \$rc -eq 1 ] && exit 0   # failed or rejected cases are results; the merge reports them
exit \$rc
EOF
files=
k=0
while [ $k -lt "$n" ]; do
	files="$files $(q "$dir/shard-$k.csv")"
	k=$((k + 1))
done
cat >"$dir/merge.sh" <<EOF
#!/bin/sh
# the merge of the sweep's shards; written by slurm-sweep.sh
exec $(q "$absim") sweep --merge $(q "$out")$files
EOF

# Ask Slurm first whether the request can run at all: a request no
# partition can fit (more CPUs per task than any node has, a partition
# that does not exist) is otherwise accepted and stays pending forever.
if ! why=$(sbatch --test-only --job-name=absim-sweep --array=0-$((n - 1)) \
	${cpus:+--cpus-per-task="$cpus"} --output=/dev/null "$dir/shard.sh" 2>&1); then
	echo "$0: Slurm cannot run this request (sbatch --test-only):" >&2
	printf '%s\n' "$why" | sed 's/^/  /' >&2
	echo "$0: nothing submitted; check -c against the nodes' CPUs (sinfo -o '%P %c %D') and SBATCH_PARTITION" >&2
	exit 3
fi

array=$(sbatch --parsable --job-name=absim-sweep --array=0-$((n - 1)) \
	${cpus:+--cpus-per-task="$cpus"} --output="$dir/shard-%a.log" "$dir/shard.sh")
array=${array%%;*}
echo "array job: $array ($n shards in $dir)"
merge=$(sbatch --parsable --job-name=absim-merge --dependency=afterok:"$array" \
	--kill-on-invalid-dep=yes --output="$dir/merge.log" "$dir/merge.sh")
merge=${merge%%;*}
echo "merge job: $merge (writes $out)"
