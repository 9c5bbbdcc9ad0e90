#!/bin/sh
# Output files, signals and write errors: temporary-and-rename outputs, no
# partial file after a signal, write errors as exit 3; driving the real binary.  Needs
# $ABSIM (set by tests/run).  Cases that need root (a tmpfs mount, a
# read-only mount, /dev/null as root) print SKIPPED with the reason
# otherwise.  Prints "ok - ..." / "not ok - ..." and a closing
# "outputs: N passed, N failed".
set -u
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
PRESET="$(pwd)/presets/default.ini"
T=$(mktemp -d "${TMPDIR:-/tmp}/absim-outputs-test.XXXXXX") || exit 1
MNT=""
cleanup() {
	[ -n "$MNT" ] && umount "$MNT" 2>/dev/null
	rm -rf "$T"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
ulimit -c 0 2>/dev/null        # SIGQUIT and SIGXFSZ would dump core
pass=0
fail=0
ok() { pass=$((pass + 1)); echo "ok - $1"; }
bad() { fail=$((fail + 1)); echo "not ok - $1"; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; fi; }
skip() { echo "ok - $1 # SKIPPED: $2"; }
is_root() { [ "$(id -u)" -eq 0 ]; }
# No temporary file of absim left in directory $1.
no_temp() { [ -z "$(ls -A "$1" | grep '^\.absim')" ]; }
run() { "$ABSIM" run "$PRESET" --quiet "$@"; }
# A run long enough to be caught in the middle (a 10 min coast, a row every
# 5 ms: about 60 MB of CSV if it were left to finish).
LONG="--set maneuver.t_end_s=600 --set maneuver.pedal_kgf=0 --dt-out 0.005"
# Wait (at most about 20 s) until directory $1 holds a temporary file.
wait_temp() {
	_w=0
	while [ $_w -lt 200 ]; do
		ls -A "$1" | grep -q '^\.absim' && return 0
		sleep 0.1
		_w=$((_w + 1))
	done
	return 1
}
json_ok() {
	if command -v python3 >/dev/null 2>&1; then
		python3 -c 'import json,sys; json.load(open(sys.argv[1], encoding="utf-8"))' "$1" 2>/dev/null
	else
		# No python3: at least no byte outside printable ASCII and UTF-8 é/€.
		! LC_ALL=C grep -q "$(printf '[\200-\377]')" "$1" ||
			[ "$(LC_ALL=C.UTF-8 grep -c -a -v -x '.*' "$1")" -eq 0 ]
	fi
}

mkdir "$T/d"
D="$T/d"

# ---- 1. outputs replace what they should write into ----------------------
mkfifo "$D/fifo"
cat "$D/fifo" > "$T/fifo.out" &
reader=$!
run --csv "$D/fifo"; rc=$?
wait $reader
check "1 FIFO target: exit 0" '[ $rc -eq 0 ]'
check "1 FIFO target: still a FIFO" '[ -p "$D/fifo" ]'
check "1 FIFO target: the reader got the CSV" '[ "$(head -c 4 "$T/fifo.out")" = "t_s," ] && [ $(wc -l < "$T/fifo.out") -gt 100 ]'
check "1 FIFO target: no temporary file" 'no_temp "$D"'
rm -f "$D/fifo"

echo old > "$D/real.json"
ln -s real.json "$D/link.json"
run --json "$D/link.json"; rc=$?
check "1 symlink target: exit 0" '[ $rc -eq 0 ]'
check "1 symlink target: the link is kept" '[ -L "$D/link.json" ] && [ "$(readlink "$D/link.json")" = real.json ]'
check "1 symlink target: the link's target is replaced" 'grep -q "\"stopping_distance_m\"" "$D/real.json"'
ln -s sub/dangling.json "$D/dangling.json"
mkdir "$D/sub"
run --json "$D/dangling.json"; rc=$?
check "1 dangling symlink: its target is created, the link kept" '[ $rc -eq 0 ] && [ -L "$D/dangling.json" ] && [ -f "$D/sub/dangling.json" ]'
rm -rf "$D/sub" "$D/dangling.json" "$D/link.json" "$D/real.json"

# /dev/null is shared by everything on the machine, so the test writes into
# a private node of the same device (c 1 3), which needs root like the
# finding.
if is_root && mknod -m 666 "$T/null" c 1 3 2>/dev/null; then
	run --json "$T/null"; rc=$?
	check "1 --json /dev/null as root: exit 0" '[ $rc -eq 0 ]'
	check "1 --json /dev/null as root: it stays a character device" '[ -c "$T/null" ]'
	check "1 --json /dev/null as root: no temporary file beside it" 'no_temp "$T"'
	rm -f "$T/null"
else
	skip "1 --json /dev/null as root" "not root (mknod)"
fi

run --csv /dev/stdout > "$T/stdout.csv"; rc=$?
check "1 --csv /dev/stdout: exit 0, the CSV on standard output" '[ $rc -eq 0 ] && [ "$(head -c 4 "$T/stdout.csv")" = "t_s," ]'
check "1 --csv /dev/stdout: only the CSV (the summary goes to stderr)" '! grep -q stopped "$T/stdout.csv"'
run --csv /dev/fd/1 | wc -l > "$T/pipe.n"
check "1 --csv /dev/fd/1 into a pipe" '[ "$(cat "$T/pipe.n")" -gt 100 ]'

if command -v bash >/dev/null 2>&1 && command -v gzip >/dev/null 2>&1; then
	ABSIM="$ABSIM" PRESET="$PRESET" D="$D" bash -c \
		'"$ABSIM" run "$PRESET" --quiet --csv >(gzip > "$D/ps.csv.gz"); rc=$?; wait; exit $rc'
	rc=$?
	sleep 0.2
	check "1 --csv >(gzip): exit 0" '[ $rc -eq 0 ]'
	check "1 --csv >(gzip): gzip got the CSV" '[ "$(gzip -dc "$D/ps.csv.gz" | head -c 4)" = "t_s," ]'
	rm -f "$D/ps.csv.gz"
else
	skip "1 --csv >(gzip)" "no bash or gzip"
fi

echo private > "$D/private.json"
chmod 600 "$D/private.json"
run --json "$D/private.json"; rc=$?
check "1 a 0600 file stays 0600" '[ $rc -eq 0 ] && [ "$(ls -l "$D/private.json" | cut -c1-10)" = "-rw-------" ]'
chmod 640 "$D/private.json"
run --json "$D/private.json"
check "1 a 0640 file stays 0640" '[ "$(ls -l "$D/private.json" | cut -c1-10)" = "-rw-r-----" ]'
if is_root && chown 1234:1234 "$D/private.json" 2>/dev/null; then
	run --json "$D/private.json"
	check "1 as root the owner is kept" '[ "$(ls -ln "$D/private.json" | awk "{print \$3\":\"\$4}")" = "1234:1234" ]'
else
	skip "1 as root the owner is kept" "not root"
fi
rm -f "$D/private.json"

long=$(printf '%0250d' 0 | tr 0 n)
run --json "$D/$long"; rc=$?
check "1 a 250-character file name: exit 0, written" '[ $rc -eq 0 ] && [ -s "$D/$long" ]'
long255=$(printf '%0255d' 0 | tr 0 m)
run --json "$D/$long255"; rc=$?
check "1 a 255-character file name (NAME_MAX): written" '[ $rc -eq 0 ] && [ -s "$D/$long255" ]'
check "1 long names: no temporary file" 'no_temp "$D"'
rm -f "$D/$long" "$D/$long255"

echo shared > "$D/hard.json"
ln "$D/hard.json" "$D/hard2.json"
run --json "$D/hard.json"; rc=$?
check "1 a hard-linked target is replaced (man page): the other name keeps the old data" \
	'[ $rc -eq 0 ] && grep -q stopping_distance "$D/hard.json" && [ "$(cat "$D/hard2.json")" = shared ]'
rm -f "$D/hard.json" "$D/hard2.json"

# A read-only directory: root ignores directory permissions, so a
# read-only tmpfs mount (root only).
if is_root && mkdir "$T/ro" && mount -t tmpfs -o size=1m tmpfs "$T/ro" 2>/dev/null; then
	MNT="$T/ro"
	echo old > "$T/ro/keep.csv"
	if mount -o remount,ro "$T/ro" 2>/dev/null; then
		run --csv "$T/ro/keep.csv" 2> "$T/err"; rc=$?
		check "1 a read-only directory: exit 3" '[ $rc -eq 3 ]'
		check "1 a read-only directory: the reason is named" 'grep -q "keep.csv: Read-only file system" "$T/err"'
		check "1 a read-only directory: the old file is untouched" '[ "$(cat "$T/ro/keep.csv")" = old ]'
	else
		skip "1 a read-only directory" "cannot remount read-only"
	fi
	umount "$T/ro"
	MNT=""
elif ! is_root; then
	mkdir "$T/ro"
	echo old > "$T/ro/keep.csv"
	chmod 555 "$T/ro"
	run --csv "$T/ro/keep.csv" 2> "$T/err"; rc=$?
	chmod 755 "$T/ro"
	check "1 a read-only directory: exit 3, the reason named, the old file untouched" \
		'[ $rc -eq 3 ] && grep -q "keep.csv: Permission denied" "$T/err" && [ "$(cat "$T/ro/keep.csv")" = old ]'
else
	skip "1 a read-only directory" "root without tmpfs mounts (root ignores directory permissions)"
fi

# ---- 3 and 9. full disk, full standard output ------------------------------
if is_root && mkdir "$T/full" && mount -t tmpfs -o size=256k tmpfs "$T/full" 2>/dev/null; then
	MNT="$T/full"
	echo old > "$T/full/run.csv"
	run --csv "$T/full/run.csv" 2> "$T/err"; rc=$?
	check "9 ENOSPC on a CSV: exit 3" '[ $rc -eq 3 ]'
	check "9 ENOSPC on a CSV: \"No space left on device\"" 'grep -q "run.csv: No space left on device" "$T/err"'
	check "9 ENOSPC on a CSV: the old file untouched, no temporary" '[ "$(cat "$T/full/run.csv")" = old ] && no_temp "$T/full"'
	if command -v gnuplot >/dev/null 2>&1; then
		"$ABSIM" plot "$PRESET" --kind phase --out "$T/full/old.png" --size 300x200 2>/dev/null
		cp "$T/full/old.png" "$T/old.png"
		# Fill the file system, leaving less than a 1000x700 picture needs.
		dd if=/dev/zero of="$T/full/filler" bs=1k count=2000 2>/dev/null
		"$ABSIM" plot "$PRESET" --kind time --out "$T/full/old.png" 2> "$T/err"; rc=$?
		check "3 plot --out on a full disk: exit 3" '[ $rc -eq 3 ]'
		check "3 plot --out on a full disk: the reason is named" 'grep -q "old.png: No space left on device" "$T/err"'
		check "3 plot --out on a full disk: the old PNG untouched" 'cmp -s "$T/full/old.png" "$T/old.png"'
		check "3 plot --out on a full disk: no temporary file" 'no_temp "$T/full"'
		"$ABSIM" plot "$PRESET" --kind time --out "$T/full/new.png" 2> "$T/err"; rc=$?
		check "3 plot --out on a full file system: exit 3, no 0-byte file" '[ $rc -eq 3 ] && [ ! -e "$T/full/new.png" ]'
		"$ABSIM" plot "$PRESET" --kind phase --out "$T/full/new.txt" 2> "$T/err"; rc=$?
		check "3 plot --out x.txt on a full file system: exit 3 with the reason, no file" \
			'[ $rc -eq 3 ] && grep -q "new.txt: No space left on device" "$T/err" && [ ! -e "$T/full/new.txt" ]'
		check "3 plots on a full disk: no temporary file" 'no_temp "$T/full"'
	else
		skip "3 plot --out on a full disk" "no gnuplot"
	fi
	umount "$T/full"
	MNT=""
else
	skip "9 ENOSPC on a CSV; 3 plot on a full disk" "needs root and tmpfs mounts"
fi

if [ -w /dev/full ]; then
	"$ABSIM" run "$PRESET" > /dev/full 2> "$T/err"; rc=$?
	check "9 run > /dev/full: exit 3 with the reason" '[ $rc -eq 3 ] && grep -q "standard output: No space left on device" "$T/err"'
	"$ABSIM" presets > /dev/full 2> "$T/err"; rc=$?
	check "9 presets > /dev/full: exit 3" '[ $rc -eq 3 ] && grep -q "No space left" "$T/err"'
	"$ABSIM" --help > /dev/full 2> "$T/err"; rc=$?
	check "9 --help > /dev/full: exit 3" '[ $rc -eq 3 ] && grep -q "No space left" "$T/err"'
	"$ABSIM" show "$PRESET" > /dev/full 2> "$T/err"; rc=$?
	check "9 show > /dev/full: exit 3" '[ $rc -eq 3 ]'
	run --csv - > /dev/full 2> "$T/err"; rc=$?
	check "9 run --csv - > /dev/full: exit 3 with the reason" '[ $rc -eq 3 ] && grep -q "standard output: No space left on device" "$T/err"'
	if command -v gnuplot >/dev/null 2>&1; then
		"$ABSIM" plot "$PRESET" --kind phase --term dumb > /dev/full 2> "$T/err"; rc=$?
		check "9 plot --term dumb > /dev/full: exit 3" '[ $rc -eq 3 ] && grep -q "No space left" "$T/err"'
	else
		skip "9 plot --term dumb > /dev/full" "no gnuplot"
	fi
else
	skip "9 writes to /dev/full" "no /dev/full"
fi

# A closed standard output: nothing to write is fine, a lost summary is 3.
run >&- 2> "$T/err"; rc=$?
check "9 stdout closed, nothing written to it (--quiet): exit 0" '[ $rc -eq 0 ] && [ ! -s "$T/err" ]'
"$ABSIM" run "$PRESET" >&- 2> "$T/err"; rc=$?
check "9 stdout closed, the summary lost: exit 3" '[ $rc -eq 3 ] && grep -q "standard output" "$T/err"'

# A broken pipe ends absim quietly with SIGPIPE (141), no temporary left.
ABSIM="$ABSIM" PRESET="$PRESET" D="$D" sh -c \
	'cd "$D" && { "$ABSIM" run "$PRESET" --csv - --json j.json 2> "$D/pipe.err"; echo $? > "$D/pipe.rc"; } | head -c 10 > /dev/null'
check "5 a broken pipe on stdout: status 141, nothing printed, no temporary" \
	'[ "$(cat "$D/pipe.rc")" -eq 141 ] && [ ! -s "$D/pipe.err" ] && no_temp "$D" && [ ! -e "$D/j.json" ]'
rm -f "$D/pipe.rc" "$D/pipe.err"

# ---- 5. signals leave files ----------------------------------------------
# env --default-signal: an asynchronous list of sh starts with SIGINT and
# SIGQUIT ignored, a run under nohup with SIGHUP ignored, and absim leaves
# ignored signals ignored (as nohup wants): each signal sent here is set to
# its default for absim first.
SIGS="INT TERM HUP QUIT ALRM XFSZ"
if env --default-signal=INT true 2>/dev/null; then
	DEFSIG="env --default-signal=$(echo $SIGS | tr ' ' ,)"
else
	DEFSIG=""
fi
for sig in $SIGS; do
	case $sig in INT) n=2 ;; TERM) n=15 ;; HUP) n=1 ;; QUIT) n=3 ;; ALRM) n=14 ;; XFSZ) n=25 ;; esac
	if [ -z "$DEFSIG" ] && { [ $sig = INT ] || [ $sig = QUIT ]; }; then
		skip "5 SIG$sig mid-run" "no env --default-signal to undo the shell's SIG$sig ignore"
		continue
	fi
	mkdir "$T/sig"
	$DEFSIG "$ABSIM" run "$PRESET" --quiet $LONG --csv "$T/sig/run.csv" --json "$T/sig/run.json" &
	pid=$!
	if wait_temp "$T/sig"; then
		sleep 0.3
		kill -$sig $pid
		wait $pid
		rc=$?
		check "5 SIG$sig mid-run: status $((128 + n))" '[ $rc -eq $((128 + n)) ]'
		check "5 SIG$sig mid-run: no file left" '[ -z "$(ls -A "$T/sig")" ]'
	else
		kill -KILL $pid 2>/dev/null
		wait $pid 2>/dev/null
		bad "5 SIG$sig mid-run: the temporary file never appeared"
	fi
	rm -rf "$T/sig"
done

# SIGXFSZ as the kernel sends it: a file size limit (ulimit -f, 512-byte
# blocks) reached while the CSV is written.
mkdir "$T/fsz"
(ulimit -f 400 && exec "$ABSIM" run "$PRESET" --quiet $LONG --csv "$T/fsz/run.csv" 2>/dev/null)
rc=$?
check "5 a file size limit (SIGXFSZ from the kernel): status 153, no file left" \
	'[ $rc -eq 153 ] && [ -z "$(ls -A "$T/fsz")" ]'
rm -rf "$T/fsz"

# A killed plot: gnuplot renders a long run; absim is killed while the
# temporary picture exists.
if command -v gnuplot >/dev/null 2>&1; then
	run --set maneuver.t_end_s=40 --set maneuver.pedal_kgf=0 --dt-out 0.005 --csv "$T/long.csv"
	mkdir "$T/plot"
	"$ABSIM" plot --from "$T/long.csv" --kind time --out "$T/plot/k.png" 2>/dev/null &
	pid=$!
	if wait_temp "$T/plot"; then
		kill -TERM $pid
		wait $pid
		rc=$?
		sleep 0.5
		check "5 a killed plot: status 143" '[ $rc -eq 143 ]'
		check "5 a killed plot: no file left" '[ -z "$(ls -A "$T/plot")" ]'
	else
		wait $pid
		bad "5 a killed plot: the temporary picture never appeared"
	fi
	# And no anonymous capture left in $TMPDIR by a plot to standard output.
	mkdir "$T/tmpdir"
	TMPDIR="$T/tmpdir" "$ABSIM" plot "$PRESET" --kind phase --term dumb > "$T/dumb.txt"; rc=$?
	check "3 plot --term dumb: exit 0, a picture, nothing left in TMPDIR" \
		'[ $rc -eq 0 ] && [ -s "$T/dumb.txt" ] && [ -z "$(ls -A "$T/tmpdir")" ]'
	"$ABSIM" plot "$PRESET" --kind phase --out "$D/p.svg"; rc=$?
	check "3 plot --out x.svg: complete (closing </svg>)" '[ $rc -eq 0 ] && tail -c 20 "$D/p.svg" | grep -q "</svg>"'
	mkfifo "$D/p.fifo"
	cat "$D/p.fifo" > "$T/p.fifo.out" &
	reader=$!
	"$ABSIM" plot "$PRESET" --kind phase --term pngcairo --out "$D/p.fifo"; rc=$?
	wait $reader
	check "1 plot --out FIFO: written into the FIFO" '[ $rc -eq 0 ] && [ -p "$D/p.fifo" ] && [ "$(head -c 4 "$T/p.fifo.out" | tail -c 3)" = PNG ]'
	rm -f "$D/p.fifo" "$D/p.svg"
else
	skip "5 a killed plot" "no gnuplot"
fi

# ---- 10. the same path twice ---------------------------------------------
run --csv "$D/x" --json "$D/x" 2> "$T/err"; rc=$?
check "10 --csv x --json x: exit 2, nothing written" '[ $rc -eq 2 ] && [ ! -e "$D/x" ] && grep -q "same file" "$T/err"'
(cd "$D" && run --csv x --json ./x 2> "$T/err"); rc=$?
check "10 --csv x --json ./x: exit 2" '[ $rc -eq 2 ] && [ ! -e "$D/x" ]'
echo old > "$D/y"
ln -s y "$D/ylink"
run --csv "$D/y" --json "$D/ylink" 2> "$T/err"; rc=$?
check "10 --csv y --json LINK-TO-y: exit 2, y untouched" '[ $rc -eq 2 ] && [ "$(cat "$D/y")" = old ]'
run --csv - --json /dev/stdout > /dev/null 2> "$T/err"; rc=$?
check "10 --csv - --json /dev/stdout: exit 2" '[ $rc -eq 2 ]'
if [ -c /dev/null ]; then
	run --csv /dev/null --json /dev/null; rc=$?
	check "10 /dev/null twice is allowed" '[ $rc -eq 0 ]'
else
	skip "10 /dev/null twice is allowed" "/dev/null is not a character device on this machine"
fi
if command -v gnuplot >/dev/null 2>&1; then
	"$ABSIM" plot "$PRESET" --kind phase --out "$D/x.png" --script "$D/x.png" 2> "$T/err"; rc=$?
	check "10 plot --out x --script x: exit 2, nothing written" '[ $rc -eq 2 ] && [ ! -e "$D/x.png" ]'
fi
rm -f "$D/y" "$D/ylink"

# ---- 12. JSON validity ---------------------------------------------------
bad_name="$D/$(printf 'lat\351').ini"
cp "$PRESET" "$bad_name"
"$ABSIM" run "$bad_name" --quiet --json "$D/bad.json"; rc=$?
check "12 a non-UTF-8 preset file name: valid JSON" '[ $rc -eq 0 ] && json_ok "$D/bad.json"'
check "12 a non-UTF-8 preset file name: U+FFFD for the bad byte" 'grep -q "\"preset\": \"lat\\\\ufffd\"" "$D/bad.json"'
mb_name="$D/$(printf '%0125d' 0 | tr 0 q)$(printf '\342\202\254')"     # 125 ASCII + one 3-byte character
cp "$PRESET" "$mb_name.ini"
"$ABSIM" run "$mb_name.ini" --quiet --json "$D/mb.json"; rc=$?
check "12 a 126-character name ending in a multi-byte character: valid JSON" '[ $rc -eq 0 ] && json_ok "$D/mb.json"'
check "12 a 126-character name ending in a multi-byte character: not cut" \
	'grep -q "q$(printf "\342\202\254")\"," "$D/mb.json"'
if command -v python3 >/dev/null 2>&1; then
	run --json "$D/num.json" --csv "$D/num.csv"
	check "12 JSON numbers round-trip (shortest exact, more digits than %.10g)" \
		'python3 -c "
import json,sys
d = json.load(open(sys.argv[1]))
x = d[\"stopping_distance_m\"]
assert isinstance(x, float) and repr(x) == json.dumps(x)
assert len(repr(x).replace(\".\", \"\")) > 10
" "$D/num.json"'
fi
rm -f "$bad_name" "$mb_name.ini" "$D/bad.json" "$D/mb.json" "$D/num.json" "$D/num.csv"

check "no temporary file left anywhere in the test directory" '[ -z "$(find "$T" -name ".absim*")" ]'

echo "outputs: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
