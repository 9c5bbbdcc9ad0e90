#!/bin/sh
# make install / uninstall into a temporary DESTDIR, the staged program run
# from another directory; uninstall leaves what it did not install; the
# user preset directory ($XDG_DATA_HOME, ~/.local/share) and where
# `absim presets` says each preset came from.  Builds in a copy of the
# build directory (only the install-path objects are recompiled), so the
# tree's own build is untouched.  Needs $ABSIM.
set -u
TESTS=$(cd "$(dirname "$0")" && pwd)
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
cd "$(dirname "$0")/.."
ROOT=$(pwd)
. "$TESTS/lib/common.sh"

B=${BUILD:-build}
if [ -f "$B/libabsim.a" ]; then cp -pR "$B" "$T/build"; fi
# a packager's line: the GNU DATADIR (the share root), a staging DESTDIR
MK="make -s --no-print-directory -C $ROOT BUILD=$T/build PREFIX=/usr DATADIR=/usr/share DESTDIR=$T/stage"
$MK install > "$T/inst.log" 2>&1
check "make install PREFIX=/usr DESTDIR=...: exit 0" '[ $? -eq 0 ] || { cat "$T/inst.log"; false; }'
S=$T/stage/usr
for f in bin/absim share/man/man1/absim.1 share/man/man5/absim-preset.5 \
         share/bash-completion/completions/absim share/absim/presets/default.ini; do
	check "installed $f" '[ -f "$S/$f" ]'
done
check "every bundled preset installed" '[ "$(ls "$S/share/absim/presets" | wc -l)" -eq "$(ls presets/*.ini | wc -l)" ]'
check "every bundled lesson installed beside the presets" '[ "$(ls "$S/share/absim/lessons" | wc -l)" -eq "$(ls lessons/*.ini | wc -l)" ]'
check "binary executable" '[ -x "$S/bin/absim" ]'

# the staged program, from another directory with no ./presets, finds the
# presets of its own tree (BINDIR/../share/absim/presets)
mkdir -p "$T/elsewhere" "$T/home"
cd "$T/elsewhere"
HOME=$T/home XDG_DATA_HOME= "$S/bin/absim" presets > "$T/list" 2> "$T/err"
check "staged: absim presets from elsewhere" '[ $? -eq 0 ] && grep -q "^default .*\[installed\]$" "$T/list"'
check "staged: every preset listed" '[ "$(wc -l < "$T/list")" -eq "$(ls "$ROOT"/presets/*.ini | wc -l)" ]'
HOME=$T/home "$S/bin/absim" run fig3-2 --quiet --json "$T/s.json"
check "staged: run a bundled preset by name" '[ $? -eq 0 ] && grep -q "\"preset\": \"fig3-2\"" "$T/s.json"'
HOME=$T/home "$S/bin/absim" show nosuch 2> "$T/err"
check "staged: unknown preset names the directories" '[ $? -eq 2 ] && grep -q "/usr/share/absim/presets" "$T/err" && grep -q "$T/home/.local/share/absim/presets" "$T/err"'
"$S/bin/absim" --version > /dev/null
check "staged: --version" '[ $? -eq 0 ]'
if command -v man > /dev/null 2>&1 && man -l "$S/share/man/man1/absim.1" > /dev/null 2>&1; then
	ok
fi

# user presets: $XDG_DATA_HOME/absim/presets, else ~/.local/share/absim/presets;
# ./presets first, then the user's, then the installed ones; a name found
# earlier hides the later ones
mkdir -p "$T/xdg/absim/presets" "$T/home/.local/share/absim/presets"
sed 's/^description *=.*/description = my own S2/' "$ROOT/presets/fig3-2.ini" > "$T/xdg/absim/presets/mine.ini"
sed 's/^description *=.*/description = my default/' "$ROOT/presets/default.ini" > "$T/xdg/absim/presets/default.ini"
sed 's/^description *=.*/description = from home/' "$ROOT/presets/default.ini" > "$T/home/.local/share/absim/presets/homeonly.ini"
HOME=$T/home XDG_DATA_HOME=$T/xdg "$S/bin/absim" presets > "$T/list"
check "XDG: a user preset listed as [user]" 'grep -q "^mine .*my own S2  \[user\]$" "$T/list"'
check "XDG: a user preset hides the installed one" 'grep -q "^default .*my default  \[user\]$" "$T/list" && [ "$(grep -c "^default " "$T/list")" -eq 1 ]'
check "XDG: ~/.local/share not read when XDG_DATA_HOME is set" '! grep -q "^homeonly" "$T/list"'
HOME=$T/home XDG_DATA_HOME=$T/xdg "$S/bin/absim" run mine --quiet --json "$T/m.json"
check "XDG: run a user preset by name" '[ $? -eq 0 ] && grep -q "\"preset\": \"mine\"" "$T/m.json"'
HOME=$T/home XDG_DATA_HOME= "$S/bin/absim" presets > "$T/list"
check "no XDG_DATA_HOME: ~/.local/share/absim/presets" 'grep -q "^homeonly .*from home  \[user\]$" "$T/list"'
HOME=$T/home XDG_DATA_HOME=relative/dir "$S/bin/absim" presets > "$T/list"
check "a relative XDG_DATA_HOME is ignored (XDG spec)" 'grep -q "^homeonly .*\[user\]$" "$T/list"'
mkdir -p "$T/elsewhere/presets"
cp "$ROOT/presets/default.ini" "$T/elsewhere/presets/default.ini"
HOME=$T/home XDG_DATA_HOME=$T/xdg "$S/bin/absim" presets > "$T/list"
check "./presets first: [local]" 'grep -q "^default .*\[local\]$" "$T/list"'
HOME=$T/home XDG_DATA_HOME=$T/xdg "$S/bin/absim" show default > /dev/null
check "./presets first: run" '[ $? -eq 0 ]'
cd "$ROOT"

# uninstall removes what install wrote, and nothing else in the same
# directories
mkdir -p "$S/share/other"
echo keep > "$S/share/other/keep"
echo "[preset]" > "$S/share/absim/presets/zz-local.ini"
echo keep > "$S/bin/other-tool"
$MK uninstall > "$T/un.log" 2>&1
check "make uninstall: exit 0" '[ $? -eq 0 ] || { cat "$T/un.log"; false; }'
check "uninstall: binary gone" '[ ! -e "$S/bin/absim" ]'
check "uninstall: man pages gone" '[ ! -e "$S/share/man/man1/absim.1" ] && [ ! -e "$S/share/man/man5/absim-preset.5" ]'
check "uninstall: completion gone" '[ ! -e "$S/share/bash-completion/completions/absim" ]'
check "uninstall: bundled presets gone" '[ ! -e "$S/share/absim/presets/default.ini" ]'
check "uninstall: an unrelated preset in the same directory kept" '[ -f "$S/share/absim/presets/zz-local.ini" ]'
check "uninstall: an unrelated file in DATADIR kept" '[ -f "$S/share/other/keep" ]'
check "uninstall: an unrelated file in BINDIR kept" '[ -f "$S/bin/other-tool" ]'
rm "$S/share/absim/presets/zz-local.ini"
$MK install > /dev/null 2>&1 && $MK uninstall > /dev/null 2>&1
check "uninstall: the emptied preset directories removed" '[ ! -e "$S/share/absim" ] && [ -d "$S/share" ]'

# make clean honours BUILD (dry run: the tree's ./absim stays)
make -n -s -C "$ROOT" BUILD="$T/build" clean > "$T/clean"
check "make clean removes \$(BUILD)" 'grep -q "rm -rf $T/build" "$T/clean"'

echo "install: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
