#!/bin/sh
# man_keys.sh - man/absim-preset.5 documents exactly the keys of the preset
# key table, each in its section, with the default that the program uses.
# The table is read from `$ABSIM show` of an empty preset (every key at its
# default, doc/model.md values); the man page from its ".SS [section]" headers
# and ".TP / .B key" entries, whose text carries "default: VALUE".
: "${ABSIM:?ABSIM must point at the absim binary}"
man=man/absim-preset.5
[ -f "$man" ] || { echo "man_keys: $man missing"; exit 1; }

tmp=$(mktemp -d "${TMPDIR:-/tmp}/absim-man-keys.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT INT TERM
: > "$tmp/empty.ini"

if ! "$ABSIM" show "$tmp/empty.ini" > "$tmp/show.ini"; then
	echo "man_keys: '$ABSIM show' failed"
	exit 1
fi

# section.key<TAB>default, from the show output
awk '
	/^\[/ { sec = substr($0, 2, index($0, "]") - 2); next }
	/^;/ || /^$/ { next }
	{
		i = index($0, " = ")
		if (i == 0) { print "bad show line: " $0 > "/dev/stderr"; exit 1 }
		key = substr($0, 1, i - 1)
		val = substr($0, i + 3)
		sub(/[ \t]+;.*$/, "", val)
		sub(/^[ \t]*;.*$/, "", val)
		sub(/[ \t]+$/, "", val)
		if (val == "") val = "(empty)"
		print sec "." key "\t" val
	}
' "$tmp/show.ini" | sort > "$tmp/table" || exit 1

# the same from the man page
awk '
	function flush() {
		if (key != "") {
			if (def == "") print "no default for " sec "." key > "/dev/stderr"
			print sec "." key "\t" def
		}
		key = ""; def = ""
	}
	/^\.SH/ { flush(); insec = ($0 ~ /SECTIONS AND KEYS/); sec = ""; next }
	!insec { next }
	/^\.SS \[/ { flush(); sec = substr($0, 6, index($0, "]") - 6); next }
	/^\.TP/ { flush(); want = 1; next }
	want && /^\.B / { key = substr($0, 4); want = 0; next }
	{ want = 0 }
	key != "" && /default: / {
		d = substr($0, index($0, "default: ") + 9)
		gsub(/\\-/, "-", d)
		if (d ~ /^\(empty\)/) d = "(empty)"
		else { sub(/[ ;].*$/, "", d); sub(/\.$/, "", d) }
		def = d
	}
	END { flush() }
' "$man" | sort > "$tmp/man" || exit 1

n=$(wc -l < "$tmp/table")
if [ "$n" -lt 90 ]; then
	echo "man_keys: only $n keys in the show output"
	exit 1
fi
if ! cmp -s "$tmp/table" "$tmp/man"; then
	echo "man_keys: $man and the key table disagree (< table, > man page):"
	diff "$tmp/table" "$tmp/man"
	exit 1
fi
echo "man_keys: $n keys documented with their defaults"
exit 0
