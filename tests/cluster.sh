#!/bin/sh
# The cluster examples run for real on a small sweep (24 short cases), each
# merged file compared with the unsharded `absim sweep` of the same cases:
#  1. examples/parallel-sweep.sh with GNU parallel on this machine, and with
#     two ssh "hosts" (-S) reached through a stand-in ssh (PARALLEL_SSH) that
#     runs the command here in another directory, so the --return/--cleanup
#     path (rsync) is the real one;
#  2. examples/slurm-sweep.sh on a single-node Slurm started here as root:
#     munged on a private socket, slurmctld and slurmd from a generated
#     slurm.conf for localhost on two free private ports, all files in a
#     private temporary directory; the daemons are stopped by their pids and
#     the directory removed at exit (also on failure or a signal).  A shard
#     that fails (exit 2) must cancel the merge job (--kill-on-invalid-dep);
#     one with a rejected case (exit 1) must not.
# Files are compared byte for byte except the last column (wall_s) of the
# non-comment lines; the comment lines (version, command, fingerprint, case
# count) are the same, since the command line they record leaves out
# --shard, --out and -j.
# Outside CI, without root or the packages (Debian: parallel, rsync,
# slurm-wlm, munge; scripts/install-deps --cluster) a part prints
# "SKIPPED: reason" and counts neither way; with CI=true it must run (as
# root, or through passwordless sudo for the Slurm part) and fails instead.
# Needs $ABSIM.  Closing line: "cluster: N passed, N failed".
set -u
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
SRC=$(pwd)
P="$SRC/presets/default.ini"
V="--vary road.mu=0.3:0.9:4 --vary abs.mode=off,fixed,variable --vary maneuver.pedal_kgf=20,40"
only_slurm=
[ "${1:-}" = --slurm-only ] && only_slurm=1
ci=
[ "${CI:-}" = true ] && ci=1
pass=0
fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
check() { if eval "$2"; then ok; else bad "$1"; return 1; fi; }
skip() { if [ -n "$ci" ]; then bad "$1 (CI=true: this must run)"; else echo "SKIPPED: $1"; fi; }
nowall() { sed '/^#/!s/,[^,]*$//' "$1"; }
same() { [ -s "$1" ] && nowall "$1" > "$T/cmp1" && nowall "$2" > "$T/cmp2" && cmp -s "$T/cmp1" "$T/cmp2"; }
now() { date +%s; }

T=$(mktemp -d "${TMPDIR:-/tmp}/absim-cluster.XXXXXX")
daemons=
jobs_submitted=
cleanup() {
	if [ -n "$jobs_submitted" ]; then
		# shellcheck disable=SC2086
		scancel $jobs_submitted 2>/dev/null
	fi
	for p in $daemons; do kill "$p" 2>/dev/null; done
	for p in $daemons; do
		i=0
		while kill -0 "$p" 2>/dev/null && [ $i -lt 50 ]; do sleep 0.1; i=$((i + 1)); done
		kill -9 "$p" 2>/dev/null
	done
	rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

closing() { echo "cluster: $pass passed, $fail failed"; [ "$fail" -eq 0 ]; exit; }

"$ABSIM" sweep "$P" $V --out "$T/ref.csv" -q
rc=$?
refok='[ $rc -eq 0 ] && [ "$(grep -c "^[0-9]*,.*,ok," "$T/ref.csv")" -eq 24 ]'
# under --slurm-only (the Slurm part through sudo) only a failure counts
if [ -z "$only_slurm" ]; then check "unsharded reference sweep exit 0" "$refok"
elif ! eval "$refok"; then bad "unsharded reference sweep exit 0"; fi

# ---- 1. GNU parallel ----------------------------------------------------
if [ -n "$only_slurm" ]; then
	:
elif ! command -v parallel >/dev/null 2>&1; then
	skip "GNU parallel: not installed (Debian: parallel)"
else
	t0=$(now)
	sh examples/parallel-sweep.sh -n 5 -a "$ABSIM" "$T/par.csv" -- "$P" $V 2> "$T/par.err"
	check "parallel-sweep.sh locally: exit 0" '[ $? -eq 0 ]' || cat "$T/par.err"
	check "parallel-sweep.sh locally: merge equals the unsharded run" 'same "$T/par.csv" "$T/ref.csv"'
	echo "parallel locally: $(($(now) - t0)) s"

	if ! command -v rsync >/dev/null 2>&1; then
		skip "GNU parallel over ssh: rsync not installed (parallel --return needs it; Debian: rsync)"
	else
		# a stand-in ssh: drops the options and the host, runs the command
		# in $T/remote as a login shell on another host would
		mkdir "$T/remote"
		cat > "$T/ssh" <<EOF
#!/bin/sh
echo "\$*" >> "$T/ssh.log"
while [ \$# -gt 0 ]; do
	case \$1 in -l|-p|-o|-i|-S|-F) shift 2 ;; -*) shift ;; *) break ;; esac
done
shift
[ "\${1:-}" = -- ] && shift
cd "$T/remote" || exit 255
exec sh -c "\$*"
EOF
		chmod +x "$T/ssh"
		t0=$(now)
		PARALLEL_SSH="$T/ssh" sh examples/parallel-sweep.sh -n 3 -S 1/nodeA,1/nodeB -a "$ABSIM" \
			"$T/ssh.csv" -- "$P" $V 2> "$T/ssh.err"
		check "parallel-sweep.sh -S: exit 0" '[ $? -eq 0 ]' || cat "$T/ssh.err"
		check "parallel-sweep.sh -S: both hosts used, shards fetched back with rsync" \
			'grep -q "^nodeA " "$T/ssh.log" && grep -q "^nodeB " "$T/ssh.log" && grep -q "rsync --server --sender" "$T/ssh.log"'
		check "parallel-sweep.sh -S: shard files removed on the hosts" '[ -z "$(ls -A "$T/remote")" ]'
		check "parallel-sweep.sh -S: merge equals the unsharded run" 'same "$T/ssh.csv" "$T/ref.csv"'
		echo "parallel over 2 ssh hosts: $(($(now) - t0)) s"
	fi
fi

# ---- 2. Slurm -----------------------------------------------------------
# the daemons are in sbin, often not on a user's PATH
PATH="$PATH:/usr/sbin:/sbin"
missing=
for c in munged munge slurmctld slurmd sbatch scontrol scancel sinfo; do
	command -v "$c" >/dev/null 2>&1 || missing="$missing $c"
done
if [ -n "$missing" ]; then
	skip "Slurm: not installed (missing:$missing; Debian: slurm-wlm munge)"
	closing
fi
if [ "$(id -u)" -ne 0 ]; then
	if [ -n "$ci" ] && [ -z "$only_slurm" ] && sudo -n true 2>/dev/null; then
		# the Slurm part as root; its counts are added to ours
		sudo -n env CI=true ABSIM="$ABSIM" TMPDIR="${TMPDIR:-/tmp}" sh "$0" --slurm-only > "$T/sudo.out" 2>&1
		cat "$T/sudo.out"
		line=$(grep '^cluster: [0-9]* passed, [0-9]* failed$' "$T/sudo.out" | tail -n 1)
		if [ -z "$line" ]; then
			bad "Slurm part under sudo gave no closing line"
		else
			set -- $line
			pass=$((pass + $2))
			fail=$((fail + $4))
		fi
	else
		skip "Slurm: needs root (to run munged as munge and slurmd)"
	fi
	closing
fi

t_start=$(now)
deadline=$((t_start + 120))
S="$T/slurm"
mkdir -p "$S/munge" "$S/state" "$S/spool"
chmod 755 "$T" "$S"
chown munge:munge "$S/munge"
# the tail of every log, when Slurm does not come up or a job goes wrong
logs() {
	for f in "$S/munge/munged.log" "$S/slurmctld.log" "$S/slurmd.log" "$S"/run/*.log; do
		[ -f "$f" ] && { echo "--- tail of $f"; tail -n 15 "$f"; }
	done
}
slurm_broken() { bad "Slurm: $1"; logs; closing; }
# a TCP port no socket here uses (local or remote side), and the next one
port_free() { ! cat /proc/net/tcp /proc/net/tcp6 2>/dev/null | grep -q "$(printf ':%04X ' "$1")"; }
port=$((20000 + $$ % 20000))
while ! port_free $port || ! port_free $((port + 1)); do port=$((port + 2)); done

# wait for a daemon's pid file, record the pid for cleanup
pidof_file() {
	until [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; do
		[ "$(now)" -lt "$deadline" ] || slurm_broken "$2 did not write $1"
		sleep 0.1
	done
	daemons="$daemons $(cat "$1")"
}
su -s /bin/sh munge -c "$(command -v munged) --socket=$S/munge/socket --pid-file=$S/munge/munged.pid \
	--log-file=$S/munge/munged.log --seed-file=$S/munge/seed" > "$S/munged.out" 2>&1 ||
	slurm_broken "munged did not start: $(cat "$S/munged.out")"
pidof_file "$S/munge/munged.pid" munged
until munge -n -S "$S/munge/socket" > /dev/null 2>&1; do
	[ "$(now)" -lt "$deadline" ] || slurm_broken "munged does not answer on $S/munge/socket"
	sleep 0.1
done

# OverSubscribe: all eight tasks of the three arrays below start at once on the
# two CPUs instead of in scheduler passes a few seconds apart
cat > "$S/slurm.conf" <<EOF
ClusterName=absimtest
SlurmctldHost=localhost
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$S/munge/socket
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$S/state
SlurmdSpoolDir=$S/spool
SlurmctldPidFile=$S/slurmctld.pid
SlurmdPidFile=$S/slurmd.pid
SlurmctldLogFile=$S/slurmctld.log
SlurmdLogFile=$S/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
MpiDefault=none
NodeName=localhost CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
EOF
export SLURM_CONF="$S/slurm.conf"
# no site defaults of the caller's environment in our jobs
unset SBATCH_PARTITION SBATCH_ACCOUNT SBATCH_TIMELIMIT SBATCH_QOS SBATCH_RESERVATION 2>/dev/null
slurmctld -f "$S/slurm.conf" > "$S/ctld.out" 2>&1 || slurm_broken "slurmctld exit $?: $(cat "$S/ctld.out")"
pidof_file "$S/slurmctld.pid" slurmctld
slurmd -f "$S/slurm.conf" > "$S/d.out" 2>&1 || slurm_broken "slurmd exit $?: $(cat "$S/d.out")"
pidof_file "$S/slurmd.pid" slurmd
until [ "$(sinfo -h -o %T 2> /dev/null)" = idle ]; do
	[ "$(now)" -lt "$deadline" ] || slurm_broken "node localhost not idle (sinfo: $(sinfo -h -o %T 2>&1))"
	sleep 0.2
done
ok
echo "slurm up: $(($(now) - t_start)) s"

# a job's state, and waiting for it to end
state() { scontrol show job "$1" 2> /dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
wait_job() {
	while :; do
		st=$(state "$1")
		case $st in
		PENDING | RUNNING | CONFIGURING | COMPLETING | SUSPENDED | REQUEUED | RESIZING | '') ;;
		*) echo "$st"; return ;;
		esac
		[ "$(now)" -lt "$deadline" ] || { echo "TIMEOUT($st)"; return; }
		sleep 0.2
	done
}
shards_ok() {
	for k in 0 1 2 3; do grep -q "\"shard\": \"$k/4\"" res.shards/shard-$k.csv.meta.json || return 1; done
}
merge_id() { sed -n 's/^merge job: \([0-9][0-9]*\).*/\1/p' "$1"; }
array_id() { sed -n 's/^array job: \([0-9][0-9]*\).*/\1/p' "$1"; }

mkdir "$S/run"
cd "$S/run" || slurm_broken "cd $S/run"
# a sweep whose shards all fail (exit 2: an unknown key): the merge is cancelled
sh "$SRC/examples/slurm-sweep.sh" -n 2 -a "$ABSIM" bad.csv -- "$P" --vary nosuch.key=1,2 > bad.out 2>&1
check "slurm-sweep.sh (failing shards) submits: exit 0" '[ $? -eq 0 ] && [ -n "$(merge_id bad.out)" ]' || cat bad.out
jobs_submitted="$(array_id bad.out) $(merge_id bad.out)"
# a sweep with a rejected case (mu 0.05 cannot hold the turn): its task
# exits 1, still counts as done, and the merge runs (and exits 1)
"$ABSIM" sweep "$P" --vary road.mu=0.05,0.3 --out "$T/rej.csv" -q
sh "$SRC/examples/slurm-sweep.sh" -n 2 -c 2 -d rej-dir -a "$ABSIM" rej.csv -- "$P" --vary road.mu=0.05,0.3 > rej.out 2>&1
check "slurm-sweep.sh (a rejected case) submits: exit 0" '[ $? -eq 0 ] && [ -n "$(merge_id rej.out)" ]' || cat rej.out
jobs_submitted="$jobs_submitted $(array_id rej.out) $(merge_id rej.out)"
# a request the node cannot fit (4 CPUs a task, the node has 2): refused
# before submitting, with Slurm's reason, instead of pending forever
sh "$SRC/examples/slurm-sweep.sh" -n 8 -c 4 -d fit-dir -a "$ABSIM" fit.csv -- "$P" --vary road.mu=0.3,0.5 > fit.out 2>&1
check "slurm-sweep.sh -c 4 on a 2-CPU node: exit 3, says why, submits nothing" \
	'[ $? -eq 3 ] && grep -q "cannot run this request (sbatch --test-only)" fit.out && ! grep -q "^array job:" fit.out' || cat fit.out
t0=$(now)
sh "$SRC/examples/slurm-sweep.sh" -n 4 -a "$ABSIM" res.csv -- "$P" $V > good.out 2>&1
check "slurm-sweep.sh submits: exit 0" '[ $? -eq 0 ] && [ -n "$(merge_id good.out)" ]' || cat good.out
jobs_submitted="$jobs_submitted $(array_id good.out) $(merge_id good.out)"
m=$(merge_id good.out)
if [ -n "$m" ]; then
	st=$(wait_job "$m")
	check "slurm merge job completed (state $st)" '[ "$st" = COMPLETED ]' || logs
	echo "slurm array of 4 shards and merge: $(($(now) - t0)) s"
	check "slurm: 4 shard files, task K wrote shard K/4" 'shards_ok'
	check "slurm: merge equals the unsharded run" 'same res.csv "$T/ref.csv"'
fi
m=$(merge_id bad.out)
if [ -n "$m" ]; then
	st=$(wait_job "$m")
	check "slurm: failing shards cancel the merge (state $st)" '[ "$st" = CANCELLED ] && [ ! -e bad.csv ]'
	check "slurm: the shard log names the bad --vary" 'grep -q "nosuch.key" bad.shards/shard-0.log'
fi
m=$(merge_id rej.out)
if [ -n "$m" ]; then
	st=$(wait_job "$m")
	check "slurm: a shard with a rejected case still lets the merge run (state $st, exit 1)" \
		'[ "$st" = FAILED ] && scontrol show job "$m" | grep -q "ExitCode=1:0"'
	check "slurm: the rejected case is a row of the merge, which equals the unsharded run" \
		'grep -q "^0,0.05,rejected," rej.csv && same rej.csv "$T/rej.csv"'
	check "slurm-sweep.sh -c 2 -d rej-dir: two CPUs per task, shards in rej-dir" \
		'scontrol show job "$(array_id rej.out)" | grep -q "CPUs/Task=2" && [ -f rej-dir/shard-1.csv ] && [ -f rej-dir/merge.log ]'
fi
cd "$SRC" || exit 3
echo "slurm part: $(($(now) - t_start)) s"
closing
