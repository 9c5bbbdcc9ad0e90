#!/bin/sh
# The sweep's data path under endless input and concurrency: every text
# reader bounded (--cases, shards, journals, plot --from), --merge strict
# and streaming, one writer per output (OUT.lock), --cases with --set.
# One named check per finding of the hostile review ("finding N").
# Peak RSS is measured with /usr/bin/time (not under the sanitizers, whose
# shadow memory and quarantine it would count); nothing here is timed.
# Needs $ABSIM.  Closing line: "sweep_data: N passed, N failed".
set -u
TESTS=$(cd "$(dirname "$0")" && pwd)
. "$TESTS/lib/common.sh"
P="$TESTS/../presets/default.ini"
nowall() { sed 's/,[^,]*$//' "$1"; }
same() { nowall "$1" > "$T/cmp1" && nowall "$2" > "$T/cmp2" && cmp -s "$T/cmp1" "$T/cmp2"; }

rss=1
case "$ABSIM" in *san*) rss=0 ;; esac
[ -x /usr/bin/time ] || rss=0
[ $rss -eq 1 ] || echo "SKIPPED: peak RSS (sanitizer build or no /usr/bin/time; Debian: time)"
# run CMD...: exit status in $st, stderr in $T/err, peak RSS (KiB) in $kb
run() {
	if [ $rss -eq 1 ]; then
		/usr/bin/time -o "$T/rss" -f %M "$@" > "$T/out" 2> "$T/err"
		st=$?
		kb=$(tail -n 1 "$T/rss")
		sed -i '/^Command exited with non-zero status/d' "$T/err"
	else
		"$@" > "$T/out" 2> "$T/err"
		st=$?
		kb=0
	fi
}
small() { [ "$kb" -lt "$1" ]; }
# check, and on a failure show what the command said
checke() { if eval "$2"; then ok; else bad "$1"; sed 's/^/  /' "$T/err"; echo "  exit $st, peak RSS $kb KiB"; fi; }
rows() { n=$(grep -c '^[0-9]' "$1" 2>/dev/null); echo "${n:-0}"; }

# ---- finding 1: endless and huge inputs end at a limit, memory flat ----
mknod "$T/zero" c 1 5 && mknod "$T/urandom" c 1 9
check "private devices made" '[ -c "$T/zero" ] && [ -c "$T/urandom" ]'
# a 300 MB first line, a regular file
head -c 300000000 "$T/zero" | tr '\0' 'a' > "$T/long"
check "300 MB line written" '[ "$(wc -c < "$T/long")" -eq 300000000 ]'
# an endless FIFO of well-formed lines after a header: PROG HEADER LINE
fifo() {
	rm -f "$T/fifo"
	mkfifo "$T/fifo"
	( printf '%s\n' "$1"; yes "$2" ) > "$T/fifo" 2>/dev/null &
	fifo_pid=$!
}
endfifo() { kill $fifo_pid 2>/dev/null; wait $fifo_pid 2>/dev/null; }

for src in zero urandom long fifo; do
	# random bytes fail on what they happen to hold, always at a line
	why='\(line\|file\) longer than [0-9]* bytes$'
	[ $src = urandom ] && why=
	[ $src = fifo ] && fifo road.mu 0.5
	run "$ABSIM" sweep "$P" --cases "$T/$src" --out "$T/c.csv" -q
	[ $src = fifo ] && endfifo
	checke "finding1: --cases $src: exit 2, FILE:LINE, nothing written, RSS < 64 MB" \
		'[ $st -eq 2 ] && grep -q "^absim: $T/$src:[0-9]*: $why" "$T/err" &&
		[ ! -e "$T/c.csv" ] && [ ! -e "$T/c.csv.journal" ] && small 65536'
done

# shards: a shard's metadata beside it, its rows from the endless source
"$ABSIM" sweep "$P" --vary road.mu=0.3,0.6 --shard 0/2 --out "$T/s0.csv" -q
"$ABSIM" sweep "$P" --vary road.mu=0.3,0.6 --shard 1/2 --out "$T/s1.csv" -q
check "two shards made" '[ -s "$T/s0.csv" ] && [ -s "$T/s1.csv.meta.json" ]'
for src in zero urandom long fifo; do
	cp "$T/s1.csv.meta.json" "$T/$src.meta.json"
	[ $src = fifo ] && fifo "$(head -n 1 "$T/s1.csv")" "$(sed -n 2p "$T/s1.csv")" && cp "$T/s1.csv.meta.json" "$T/fifo.meta.json"
	run "$ABSIM" sweep --merge "$T/m.csv" "$T/s0.csv" "$T/$src"
	[ $src = fifo ] && endfifo
	checke "finding1: --merge shard $src: exit 2, FILE:LINE, nothing written, RSS < 64 MB" \
		'[ $st -eq 2 ] && grep -q "^absim: $T/$src[:]" "$T/err" && [ ! -e "$T/m.csv" ] && small 65536'
	rm -f "$T/$src.meta.json"
done

# journals: a --resume reads OUT.journal
"$ABSIM" sweep "$P" --vary road.mu=0.3,0.6 --out "$T/r.csv" -q
for src in zero long fifo; do
	rm -f "$T/r2.csv.journal"
	case $src in
	zero) mknod "$T/r2.csv.journal" c 1 5 ;;
	long) ln "$T/long" "$T/r2.csv.journal" ;;
	fifo) mkfifo "$T/r2.csv.journal"; ( yes "0,0.3,ok" ) > "$T/r2.csv.journal" 2>/dev/null & fifo_pid=$! ;;
	esac
	run "$ABSIM" sweep "$P" --vary road.mu=0.3,0.6 --out "$T/r2.csv" --resume -q
	[ $src = fifo ] && endfifo
	checke "finding1: --resume journal $src: exit 2, named, nothing written, RSS < 64 MB" \
		'[ $st -eq 2 ] && grep -q "^absim: $T/r2.csv.journal:\(1: line longer than 1048576 bytes\| not a regular file\)" "$T/err" &&
		[ ! -e "$T/r2.csv" ] && small 65536'
done
rm -f "$T/r2.csv.journal"
check "finding1: the 300 MB journal was left as it was" '[ "$(wc -c < "$T/long")" -eq 300000000 ]'

# plot --from holds a table: at most 2^24 numbers (128 MiB) plus 16 MB
for src in zero urandom long fifo; do
	[ $src = fifo ] && fifo t_s,v 0,1
	run "$ABSIM" plot --from "$T/$src" --kind time --out "$T/p.svg"
	[ $src = fifo ] && endfifo
	checke "finding1: plot --from $src: exit 2, FILE:LINE, nothing written, RSS < 144 MB" \
		'[ $st -eq 2 ] && grep -q "$T/$src:[0-9]*: " "$T/err" && [ ! -e "$T/p.svg" ] && small 147456'
done
rm -f "$T/long"

# ---- finding 2: one writer per output ----
# a sweep surely running while the second starts: its case 0 waits 2 s
# first (the test hook), then all 8 run as usual (-j 1)
L="--vary road.mu=0.2:0.9:8 -j 1"
"$ABSIM" sweep "$P" $L --out "$T/lone.csv" -q
check "a lone run" '[ $? -eq 0 ] && [ "$(wc -l < "$T/lone.csv")" -eq 9 ]'
ABSIM_SWEEP_TEST_HANG=0:2 "$ABSIM" sweep "$P" $L --out "$T/k.csv" -q 2> "$T/err1" &
p1=$!
n=0
while { [ ! -s "$T/k.csv.lock" ] || [ ! -e "$T/k.csv.journal" ]; } && [ $n -lt 400 ]; do
	sleep 0.05; n=$((n + 1))
done
"$ABSIM" sweep "$P" $L --out "$T/k.csv" -q 2> "$T/err2"
st2=$?
"$ABSIM" sweep "$P" $L --out "$T/k.csv" --resume -q 2> "$T/err3"
st3=$?
wait $p1
st1=$?
check "finding2: a second sweep on one output: exit 2, names the first's pid" \
	'[ $st2 -eq 2 ] && [ "$(cat "$T/err2")" = "absim: $T/k.csv: in use by another absim sweep (pid $p1)" ]'
check "finding2: --resume on a running sweep's journal: exit 2, names the pid" \
	'[ $st3 -eq 2 ] && grep -q "in use by another absim sweep (pid $p1)" "$T/err3"'
check "finding2: the first sweep is untouched and equals a lone run" \
	'[ $st1 -eq 0 ] && [ ! -s "$T/err1" ] && same "$T/k.csv" "$T/lone.csv" && [ ! -e "$T/k.csv.lock" ]'

# a sweep killed with SIGKILL (while its case 2 waits, the test hook)
# leaves no lock: --resume goes on
rm -f "$T/k.csv" "$T/k.csv.meta.json"
ABSIM_SWEEP_TEST_HANG=2:5 "$ABSIM" sweep "$P" $L --out "$T/k.csv" -q &
p1=$!
n=0
while [ "$(rows "$T/k.csv.journal")" -lt 2 ] && [ $n -lt 400 ]; do sleep 0.05; n=$((n + 1)); done
kill -KILL $p1
wait $p1 2>/dev/null
"$ABSIM" sweep "$P" $L --out "$T/k.csv" --resume -q 2> "$T/err"
check "finding2: after kill -9 the resume runs (the lock died with its sweep)" \
	'[ $? -eq 0 ] && [ ! -s "$T/err" ] && same "$T/k.csv" "$T/lone.csv"'

# two sweeps started together, 20 times: exactly one runs.  The one that
# wins the lock holds it at least 0.5 s (its case 0 waits first, the test
# hook): the whole sweep takes under 0.1 s, so on a busy machine (other
# tests beside this one) the second could otherwise start only after the
# first had ended, and both would rightly run.
C="--vary road.mu=0.3,0.5,0.7 -j 1"
"$ABSIM" sweep "$P" $C --out "$T/c1.csv" -q
i=0
good=0
while [ $i -lt 20 ]; do
	rm -f "$T/cc.csv" "$T/cc.csv.meta.json"
	ABSIM_SWEEP_TEST_HANG=0:0.5 "$ABSIM" sweep "$P" $C --out "$T/cc.csv" -q 2> "$T/ea" & pa=$!
	ABSIM_SWEEP_TEST_HANG=0:0.5 "$ABSIM" sweep "$P" $C --out "$T/cc.csv" -q 2> "$T/eb" & pb=$!
	wait $pa; sa=$?
	wait $pb; sb=$?
	if { [ $sa -eq 0 ] && [ $sb -eq 2 ] && grep -q "in use by another absim sweep (pid $pa)$" "$T/eb" && [ ! -s "$T/ea" ]; } ||
	   { [ $sb -eq 0 ] && [ $sa -eq 2 ] && grep -q "in use by another absim sweep (pid $pb)$" "$T/ea" && [ ! -s "$T/eb" ]; }; then
		same "$T/cc.csv" "$T/c1.csv" && good=$((good + 1))
	else
		echo "round $i: exits $sa $sb: $(cat "$T/ea" "$T/eb")"
	fi
	i=$((i + 1))
done
check "finding2: two sweeps started together, 20 times: one runs, the other exits 2 naming it; the result equals a lone run" '[ $good -eq 20 ]'

# ---- finding 3: --merge checks every row's field count ----
sed '2s/$/,extra/' "$T/s1.csv" > "$T/x1.csv"
cp "$T/s1.csv.meta.json" "$T/x1.csv.meta.json"
"$ABSIM" sweep --merge "$T/m3.csv" "$T/s0.csv" "$T/x1.csv" 2> "$T/err"
check "finding3: a row with an extra field: exit 2 naming FILE:LINE, nothing written" \
	'[ $? -eq 2 ] && grep -q "x1.csv:2: [0-9]* fields, the header has [0-9]*$" "$T/err" && [ ! -e "$T/m3.csv" ]'
sed '2s/,[^,]*$//' "$T/s1.csv" > "$T/x1.csv"
"$ABSIM" sweep --merge "$T/m3.csv" "$T/s0.csv" "$T/x1.csv" 2> "$T/err"
check "finding3: a row short of a field: exit 2 naming FILE:LINE" \
	'[ $? -eq 2 ] && grep -q "x1.csv:2: [0-9]* fields, the header has" "$T/err" && [ ! -e "$T/m3.csv" ]'
"$ABSIM" sweep --merge "$T/m3.csv" "$T/s0.csv" "$T/s1.csv"
check "the two shards merge (exit 0), equal to the unsharded run" '[ $? -eq 0 ] && same "$T/m3.csv" "$T/r.csv"'
# a shard of the previous format: its metadata in leading comment lines
fp=$(sed 's/.*"fingerprint": "\([0-9a-f]*\)".*/\1/' "$T/s1.csv.meta.json")
{ printf '# absim 1.0.0 sweep\n# command: absim sweep x\n# fingerprint: %s\n# cases: 2\n# shard: 1/2\n' "$fp"; cat "$T/s1.csv"; } > "$T/old1.csv"
"$ABSIM" sweep --merge "$T/m4.csv" "$T/s0.csv" "$T/old1.csv"
check "a shard of the previous format (comment lines) still merges" '[ $? -eq 0 ] && same "$T/m4.csv" "$T/r.csv"'

# ---- finding 4: --cases and --set on one key ----
printf 'road.mu\n0.3\n' > "$T/cm.csv"
"$ABSIM" sweep "$P" --cases "$T/cm.csv" --set road.mu=0.5 --out "$T/c4.csv" 2> "$T/err"
check "finding4: --cases and --set on one key: exit 2, nothing written" \
	'[ $? -eq 2 ] && grep -q "column road.mu is also fixed by --set road.mu=0.5" "$T/err" && [ ! -e "$T/c4.csv" ]'
"$ABSIM" sweep "$P" --cases "$T/cm.csv" --set road.mu=0.5 --dry-run > /dev/null 2> "$T/err"
check "finding4: also refused with --dry-run" '[ $? -eq 2 ]'

# ---- finding 5: quoted fields (RFC 4180): one line each, said plainly ----
printf 'road.mu,abs.mode\n"0.3","off"\n"0.5\n",fixed\n' > "$T/q.csv"
"$ABSIM" sweep "$P" --cases "$T/q.csv" --out "$T/c5.csv" 2> "$T/err"
check "finding5: a quoted field with a newline: exit 2, FILE:LINE and why" \
	'[ $? -eq 2 ] && grep -q "q.csv:3: a quoted field runs past the end of the line (fields with newlines are not read" "$T/err" && [ ! -e "$T/c5.csv" ]'
printf '\357\273\277road.mu,"abs.mode"\n"0.3","o""ff"\n' > "$T/q2.csv"
"$ABSIM" sweep "$P" --cases "$T/q2.csv" --out "$T/c6.csv" 2> "$T/err"
check "quoted fields and escaped quotes read; a UTF-8 BOM skipped" \
	'[ $? -eq 2 ] && grep -q "q2.csv:2: .*o\"ff" "$T/err"'
printf '\357\273\277road.mu,"abs.mode"\n"0.3","off"\n' > "$T/q2.csv"
"$ABSIM" sweep "$P" --cases "$T/q2.csv" --dry-run > "$T/out" 2> "$T/err"
check "a BOM before the header is skipped" '[ $? -eq 0 ] && grep -q "set road.mu=0.3 --set abs.mode=off" "$T/out"'

# ---- --case-timeout kept from outside ----
# case 1 never ends (the test hook stands for a run looping in a plugin
# controller, which never reaches the run's own check of the limit)
mkdir "$T/kr"
ABSIM_SWEEP_TEST_HANG=1 "$ABSIM" sweep "$P" --vary road.mu=0.3,0.5,0.7,0.9 --case-timeout 1 -j 2 \
	--keep-runs "$T/kr" --out "$T/to.csv" -q 2> "$T/err" &
tp=$!
wait $tp
st=$?
"$ABSIM" sweep "$P" --vary road.mu=0.3,0.5,0.7,0.9 --out "$T/to_ref.csv" -q
check "case-timeout: a case that never ends is stopped from outside, reported failed (exit 1)" \
	'[ $st -eq 1 ] && grep -q "^1,0.5,failed,\"wall-time limit of 1 s per case passed: the run did not stop itself, and its worker was stopped from outside\"" "$T/to.csv"'
check "case-timeout: every other case completes as in a run without the hang" \
	'[ "$(grep -v "^1," "$T/to.csv" | sed "s/,[^,]*$//")" = "$(grep -v "^1," "$T/to_ref.csv" | sed "s/,[^,]*$//")" ]'
check "case-timeout: no worker left, no temporary file of the stopped case" \
	'! pgrep -P $tp >/dev/null 2>&1 && [ -z "$(ls -A "$T/kr" | grep -v "^[0-9]*\.\(csv\|json\)$")" ] && [ ! -e "$T/kr/1.csv" ]'

echo "sweep_data: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
