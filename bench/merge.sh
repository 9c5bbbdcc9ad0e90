#!/bin/sh
# bench/merge.sh ABSIM [ROWS] [SHARDS] - the peak memory and time of
# `absim sweep --merge` on ROWS cases (default 1000000) in SHARDS shards
# (default 4): a benchmark, not a test.  The shards are made here (not by
# running the cases): a real sweep's header and first row, the row
# repeated with its id rewritten, in the shards' id order, with their
# sidecars.  Peak RSS from /usr/bin/time -v (Debian: time); the disk needs
# about 2 x ROWS x 730 bytes in TMPDIR.
set -eu
absim=$1
rows=${2:-1000000}
shards=${3:-4}
root=$(cd "$(dirname "$0")/.." && pwd)
dir=$(mktemp -d "${TMPDIR:-/tmp}/absim-bench-merge.XXXXXX")
trap 'rm -rf "$dir"' EXIT
"$absim" sweep "$root/presets/default.ini" --vary road.mu=0.5 --out "$dir/one.csv" -q
fp=$(sed 's/.*"fingerprint": "\([0-9a-f]*\)".*/\1/' "$dir/one.csv.meta.json")
k=0
while [ $k -lt "$shards" ]; do
	head -n 1 "$dir/one.csv" > "$dir/s$k.csv"
	sed -n 2p "$dir/one.csv" | awk -v k=$k -v n="$shards" -v rows="$rows" '
		{ sub(/^[0-9]+,/, ""); for (id = k; id < rows; id += n) print id "," $0 }' >> "$dir/s$k.csv"
	printf '{"absim": "bench", "command": "bench", "fingerprint": "%s", "cases": %d, "shard": "%d/%d", "format": "csv"}\n' \
		"$fp" "$rows" $k "$shards" > "$dir/s$k.csv.meta.json"
	k=$((k + 1))
done
echo "bench-merge: $rows rows in $shards shards, $(cat "$dir"/s*.csv | wc -c) bytes"
/usr/bin/time -v "$absim" sweep --merge "$dir/merged.csv" "$dir"/s[0-9]*.csv 2> "$dir/time" || {
	cat "$dir/time"; exit 1; }
rss=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$dir/time")
wall=$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$dir/time")
user=$(sed -n 's/.*User time (seconds): //p' "$dir/time")
sys=$(sed -n 's/.*System time (seconds): //p' "$dir/time")
lines=$(wc -l < "$dir/merged.csv")
echo "bench-merge: merged $((lines - 1)) rows: peak RSS $rss KiB, wall $wall, user $user s, sys $sys s"
