#!/bin/sh
# The bash completion (completions/absim.bash) against the program: every
# key of the preset key table completes after --set (both forms), every
# name of an enumerated key completes after KEY=, and so do the commands,
# every option of every command, the bundled preset names and the plot
# kinds.  Drives the completion function with COMP_LINE/COMP_POINT/
# COMP_WORDS as bash sets them.  Needs $ABSIM and bash (skipped without).
set -u
ABSIM=${ABSIM:-./absim}
case "$ABSIM" in /*) ;; *) ABSIM="$(pwd)/$ABSIM" ;; esac
cd "$(dirname "$0")/.."
if ! command -v bash > /dev/null 2>&1; then
	echo "completion: skipped (no bash)"
	exit 0
fi
exec bash -s "$ABSIM" "$(pwd)/completions/absim.bash" <<'BASH'
ABSIM=$1
set -u
pass=0 fail=0
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $*"; }
source "$2" || { echo "FAIL: cannot source $2"; exit 1; }
[[ "$(complete -p absim 2>/dev/null)" == *"-F _absim"*absim ]] && ok || bad "complete -p absim: not registered"

# complete LINE: COMPREPLY for the cursor at the end of LINE ("absim" is
# replaced by $ABSIM, as a user typing a path would)
complete_line() {
	COMP_LINE="$ABSIM${1#absim}"
	COMP_POINT=${#COMP_LINE}
	# bash's own split, wordbreaks included, for COMP_WORDS/COMP_CWORD
	local l=${COMP_LINE//=/ = }
	l=${l//:/ : }
	read -r -a COMP_WORDS <<< "$l"
	[[ $COMP_LINE == *" " || $COMP_LINE == *[=:] ]] && COMP_WORDS+=("")
	COMP_CWORD=$((${#COMP_WORDS[@]} - 1))
	COMPREPLY=()
	_absim absim "${COMP_WORDS[COMP_CWORD]}" "${COMP_WORDS[COMP_CWORD-1]:-}"
}
# has LINE WORD...: every WORD is among the completions of LINE
has() {
	local line=$1 w r found
	shift
	complete_line "$line"
	for w in "$@"; do
		found=0
		for r in "${COMPREPLY[@]}"; do [[ $r == "$w" ]] && found=1; done
		[[ $found -eq 1 ]] && ok || bad "'$line<TAB>' does not offer '$w' (got: ${COMPREPLY[*]:0:8})"
	done
}

has "absim " run tui plot show presets sweep test help --help --version
has "absim pr" presets
has "absim help s" show

# every key of the table: all at once after "--set ", by section after
# "--set=SECTION.", and every name of every key that takes names
mapfile -t table < <("$ABSIM" presets --keys)
[[ ${#table[@]} -gt 50 ]] && ok || bad "only ${#table[@]} keys from presets --keys"
allkeys=() sections=""
for l in "${table[@]}"; do
	allkeys+=("${l%% *}=")
	sec=${l%%.*}
	[[ " $sections " == *" $sec "* ]] || sections="$sections $sec"
done
has "absim run default --set " "${allkeys[@]}"
n=0
for sec in $sections; do
	n=$((n + 1))
	keys=()
	for k in "${allkeys[@]}"; do [[ $k == "$sec".* ]] && keys+=("$k"); done
	if [[ $((n % 2)) -eq 0 ]]; then
		has "absim show default --set=$sec." "${keys[@]}"
	else
		has "absim plot default --set $sec." "${keys[@]}"
	fi
done
for l in "${table[@]}"; do
	key=${l%% *}
	[[ $l == *" "* ]] || continue
	names=${l#* }
	n=$((n + 1))
	if [[ $((n % 2)) -eq 0 ]]; then
		has "absim run default --set $key=" $names
	else
		has "absim tui --set=$key=" $names
	fi
done
has "absim run default --set vehicle.mass_k" vehicle.mass_kg=
has "absim run default --set abs.mode=" off fixed variable
has "absim run default --set tire.type=" P185/70R13 155SR13 P155/80D13
has "absim run default --set solver.wheel=an" analytic
has "absim run default --set=abs.mode=v" variable

# every option of every command
# tui --compare OTHER: a preset name
has "absim tui fig3-7-abs --compare fig3-" fig3-7 fig3-7-abs
has "absim tui --compare=fig3-7" fig3-7 fig3-7-abs
for c in run tui plot show presets sweep test; do
	opts=$("$ABSIM" $c --help | sed -n 's/^  \(-[a-z], \)\{0,1\}\(--[a-z][a-z-]*\).*/\2/p')
	[[ -n $opts ]] && ok || bad "$c: no options in --help"
	for o in $opts; do
		complete_line "absim $c default $o"
		found=0
		for r in "${COMPREPLY[@]}"; do [[ $r == "$o" || $r == "$o=" ]] && found=1; done
		[[ $found -eq 1 ]] && ok || bad "'absim $c default $o<TAB>': got '${COMPREPLY[*]}'"
	done
done

# preset names and plot kinds
while read -r name _; do
	has "absim run ${name%?}" "$name"
done < <("$ABSIM" presets)
has "absim plot default --kind " phase rootlocus time slip path tire brake sweep heatmap iso7975
has "absim plot default --kind=ti" tire
has "absim sweep default --design " grid lhs
has "absim sweep default --vary abs.mo" abs.mode=
has "absim sweep default --vary=abs.mode=" off fixed variable
has "absim test " r13h iso7975
has "absim test r1" r13h
has "absim test -j 2 --verbose i" iso7975
has "absim test r13h def" default
complete_line "absim run default --dt-out "
[[ ${#COMPREPLY[@]} -eq 0 ]] && ok || bad "--dt-out offers '${COMPREPLY[*]}'"

echo "completion: $pass passed, $fail failed"
[[ $fail -eq 0 ]]
BASH
