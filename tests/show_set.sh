#!/bin/sh
# absim show PRESET --set ... > NEW.ini: the new preset's description says
# it was changed (the assignments, or how many), within the key's 160
# characters, so `absim presets` does not describe NEW as PRESET; a --set of
# preset.description is kept as given; the file loads back as a preset.
# Needs $ABSIM.
set -u
TESTS=$(cd "$(dirname "$0")" && pwd)
. "$TESTS/lib/common.sh"
cd "$(dirname "$0")/.."
mkdir -p "$T/p/presets"
"$ABSIM" show fig3-4 --set road.mu=0.5 > "$T/p/presets/wet.ini"
check "show --set: exit 0" '[ $? -eq 0 ]'
check "the description names the change" 'grep -q "^description = S3 without ABS.*; changed: road.mu=0.5 *;" "$T/p/presets/wet.ini"'
(cd "$T/p" && "$ABSIM" presets) > "$T/list"
check "absim presets describes the new preset as changed" 'grep -q "^wet .*changed: road.mu=0.5  \[local\]$" "$T/list"'
(cd "$T/p" && "$ABSIM" run wet --quiet --json "$T/w.json")
check "the new preset runs with mu 0.5" 'grep -q "\"mu\": 0.5," "$T/w.json"'
"$ABSIM" show fig3-4 --set road.mu=0.5 --set maneuver.pedal_kgf=30 --set abs.mode=fixed \
	--set maneuver.radius_m=80 --set maneuver.speed_kph=40 --set solver.dt_out_s=0.01 \
	--set road.mu=0.6 > "$T/p/presets/many.ini"
d=$(sed -n 's/^description = \(.*[^ ]\) *; one line.*/\1/p' "$T/p/presets/many.ini")
check "many sets: counted, within 160 characters" '[ "${d%changed by 7 --set}" != "$d" ] && [ ${#d} -le 160 ]'
(cd "$T/p" && "$ABSIM" show many > /dev/null)
check "the long description loads back" '[ $? -eq 0 ]'
"$ABSIM" show fig3-4 --set "preset.description=my wet fig3-4" --set road.mu=0.5 > "$T/own.ini"
check "a description given by --set stays" 'grep -q "^description = my wet fig3-4 *;" "$T/own.ini"'
"$ABSIM" show fig3-4 > "$T/same.ini"
check "no --set: the description unchanged" '! grep -q "changed" "$T/same.ini"'
echo "show_set: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
