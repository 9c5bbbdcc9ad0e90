#!/bin/sh
# road.sh - [road] and [driver] keys (issue 12): segment syntax errors name
# FILE:LINE: KEY and exit 2; the keys round-trip through `absim show`.
set -u
. "$(dirname "$0")/lib/common.sh"
cd "$(dirname "$0")/.."

# bad_file NAME VALUE PATTERN: a preset with road.segments = VALUE on line 3
# fails with exit 2 and a message FILE:3: road.segments: ... PATTERN.
bad_file() {
	printf '[road]\nmu = 0.5\nsegments = %s\n' "$2" > "$T/bad.ini"
	"$ABSIM" run "$T/bad.ini" --quiet > /dev/null 2> "$T/err"
	rc=$?
	check "$1: exit 2" '[ $rc -eq 2 ]'
	pat=$3
	check "$1: message" 'grep -q "bad.ini:3: road.segments: .*$pat" "$T/err"'
}
bad_file unsorted "0:0.8 30:0.3 20:0.5" "distances must increase"
bad_file equal "0:0.8 30:0.3 30:0.5" "distances must increase"
bad_file negative "-5:0.3" "is negative"
bad_file mu-high "0:2.5" "out of range"
bad_file mu-low "0:0" "out of range"
bad_file no-colon "0-0.8" "is not DISTANCE:MU"
bad_file two-colons "0:0.8:1" "is not DISTANCE:MU"
bad_file not-number "0:abc" "not a number"
bad_file too-many "0:.1 1:.1 2:.1 3:.1 4:.1 5:.1 6:.1 7:.1 8:.1 9:.1 10:.1 11:.1 12:.1 13:.1 14:.1 15:.1 16:.1" "more than 16"

# the same through --set names the override
"$ABSIM" show default --set road.segments_left="10:0.3 5:0.8" > /dev/null 2> "$T/err"
rc=$?
check "--set: exit 2" '[ $rc -eq 2 ]'
check "--set: message" 'grep -q "^absim: --set road.segments_left=10:0.3 5:0.8: distances must increase" "$T/err"'

# a ramp longer than a gap is refused, naming the key's line
printf '[road]\nsegments = 0:0.8 10:0.3\ntransition_m = 12\n' > "$T/ramp.ini"
"$ABSIM" run "$T/ramp.ini" --quiet > /dev/null 2> "$T/err"
rc=$?
check "ramp: exit 2" '[ $rc -eq 2 ]'
check "ramp: message" 'grep -q "ramp.ini:3: road.transition_m = 12 is not shorter" "$T/err"'

# show writes the keys back in a form that loads to the same values
"$ABSIM" show default --set road.segments="0:0.8 30.5:0.25" --set road.mu_left=0.9 \
	--set road.segments_from=brake --set driver.mode=path --set driver.steering_ratio=16 \
	> "$T/shown.ini" 2> "$T/err"
check "show: segments" 'grep -q "^segments = 0:0.8 30.5:0.25 " "$T/shown.ini"'
check "show: mu_left" 'grep -q "^mu_left = 0.9 " "$T/shown.ini"'
check "show: from" 'grep -q "^segments_from = brake " "$T/shown.ini"'
check "show: driver" 'grep -q "^mode = path " "$T/shown.ini" && grep -q "^steering_ratio = 16 " "$T/shown.ini"'
"$ABSIM" show "$T/shown.ini" > "$T/shown2.ini" 2> "$T/err"
check "show: round trip" 'cmp -s "$T/shown.ini" "$T/shown2.ini"'

echo "road: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
