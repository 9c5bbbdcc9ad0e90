# bash completion for absim(1).  Installed by `make install` as
# $(DATADIR)/bash-completion/completions/absim; or: source completions/absim.bash
#
# Everything it offers comes from the program at completion time, so it
# cannot drift from it: the commands and their options from `absim --help`
# and `absim COMMAND --help` (the option tables), the preset names from
# `absim presets`, the --set keys and the names an enumerated key takes
# from `absim presets --keys` (the preset key table).
# Needs bash 4 (compopt); does not need the bash-completion package.

# The absim being completed: the word typed, if it runs, else absim on PATH.
_absim_prog()
{
	local p=${COMP_WORDS[0]}
	p=${p/#\~/${HOME-}}
	if [[ $p == */* && -x $p ]]; then
		printf '%s\n' "$p"
	else
		printf 'absim\n'
	fi
}

# The commands: the words after "absim" on the usage lines of absim --help.
_absim_commands()
{
	"$1" --help 2>/dev/null |
		sed -n 's/^\(usage:\)\{0,1\} *absim \([a-z][a-z]*\) .*/\2/p' | sort -u
}

# "--name" or "--name=" (takes a value) for every option of command $2.
_absim_options()
{
	"$1" "$2" --help 2>/dev/null |
		sed -n 's/^  \(-[a-zA-Z], \)\{0,1\}--\([a-z][a-z-]*\)\( [^ ]\{1,\}\)\{0,1\}  .*/--\2\3/p' |
		sed 's/ .*/=/'
}

# How many positional words are among $3...: those that are neither an
# option nor the value of the option before them (command $2's options).
_absim_positionals()
{
	local prog=$1 cmd=$2 n=0 skip=0 w valued
	shift 2
	# "-j" and "--jobs" of a line "  -j, --jobs N  ..."
	valued=$("$prog" "$cmd" --help 2>/dev/null |
		sed -n 's/^  \(-[a-zA-Z]\), \(--[a-z][a-z-]*\) [^ ]\{1,\}  .*/\1 \2/p
		        s/^  \(--[a-z][a-z-]*\) [^ ]\{1,\}  .*/\1/p' | tr ' ' '\n')
	for w in "$@"; do
		if [[ $skip -eq 1 ]]; then
			skip=0
		elif [[ $w == -* ]]; then
			[[ $w != *=* ]] && grep -qx -- "$w" <<< "$valued" && skip=1
		else
			n=$((n + 1))
		fi
	done
	echo "$n"
}

_absim()
{
	local prog line word prefix cmd prev i
	local -a words cands
	prog=$(_absim_prog)
	COMPREPLY=()

	# Our own split of the line up to the cursor: bash splits at '=' and
	# ':' too (COMP_WORDBREAKS), which would cut "--set=abs.mode=fixed".
	line=${COMP_LINE:0:COMP_POINT}
	read -r -a words <<< "$line"
	if [[ $line == *[[:space:]] || ${#words[@]} -eq 0 ]]; then
		word=""
	else
		word=${words[${#words[@]}-1]}
		unset 'words[${#words[@]}-1]'
	fi
	prev=""
	[[ ${#words[@]} -gt 0 ]] && prev=${words[${#words[@]}-1]}
	cmd=${words[1]:-}

	if [[ ${#words[@]} -le 1 ]]; then
		cands=($(compgen -W "$(_absim_commands "$prog") help --help --version" -- "$word"))
	elif [[ $cmd == help ]]; then
		[[ ${#words[@]} -eq 2 ]] && cands=($(compgen -W "$(_absim_commands "$prog")" -- "$word"))
	else
		local opt="" val=""
		# the value of an option: "--opt=VAL" or "--opt VAL"
		if [[ $word == --*=* ]]; then
			opt=${word%%=*}
			val=${word#*=}
		elif [[ $prev == --* && $word != -* ]] &&
		     _absim_options "$prog" "$cmd" | grep -qx -- "$prev="; then
			opt=$prev
			val=$word
		fi
		if [[ -n $opt ]]; then
			local pre=""
			[[ $word == --*=* ]] && pre="$opt="
			case $opt in
			--set|--vary)
				local key=${val%%=*} keys
				keys=$("$prog" presets --keys 2>/dev/null)
				if [[ $val == *=* ]]; then
					local names
					names=$(awk -v k="$key" '$1 == k { $1 = ""; print }' <<< "$keys")
					cands=($(compgen -P "$pre$key=" -W "$names" -- "${val#*=}"))
				else
					cands=($(compgen -P "$pre" -S = -W "$(awk '{ print $1 }' <<< "$keys")" -- "$val"))
				fi
				;;
			--csv|--json|--out|--script|--from|--cases|--merge)
				cands=($(compgen -P "$pre" -f -- "$val"))
				;;
			--keep-runs)
				cands=($(compgen -P "$pre" -d -- "$val"))
				;;
			--compare)
				# tui --compare OTHER: a preset, as for the positional one
				cands=($(compgen -P "$pre" -W "$("$prog" presets 2>/dev/null | awk '{ print $1 }')" -- "$val")
				       $(compgen -P "$pre" -f -X '!*.ini' -- "$val"))
				;;
			*)
				# a value of a few words, as the usage shows it:
				# "--kind phase|rootlocus|...", "--design grid|lhs", and
				# every usage line's own "--kind sweep", "--kind iso7975"
				local w
				w=$("$prog" "$cmd" --help 2>/dev/null |
					grep -o -- "$opt [a-z][a-z0-9]*\(|[a-z][a-z0-9]*\)*" |
					sed "s/^$opt //" | tr '|' ' ')
				[[ -n $w ]] && cands=($(compgen -P "$pre" -W "$w" -- "$val"))
				;;
			esac
		elif [[ $word == -* ]]; then
			cands=($(compgen -W "$(_absim_options "$prog" "$cmd") -h --help" -- "$word"))
		elif [[ $cmd == test ]] && [[ $(_absim_positionals "$prog" "$cmd" "${words[@]:2}") -eq 0 ]]; then
			# the procedure: the first word of the usage, "r13h|iso7975"
			local procs
			procs=$("$prog" test --help 2>/dev/null |
				sed -n 's/^usage: absim test \([a-z0-9|]*\) .*/\1/p')
			cands=($(compgen -W "${procs//|/ }" -- "$word"))
		elif [[ $cmd != presets ]]; then
			# a preset: a name found by absim presets, or an .ini file
			cands=($(compgen -W "$("$prog" presets 2>/dev/null | awk '{ print $1 }')" -- "$word")
			       $(compgen -f -X '!*.ini' -- "$word") $(compgen -d -S / -- "$word"))
		fi
	fi

	# Strip what bash holds as other words: everything up to the last
	# character of COMP_WORDBREAKS in the word (here '=' and ':').
	prefix=""
	if [[ $word == *[=:]* ]]; then
		prefix=${word%[=:]*}
		prefix="$prefix${word:${#prefix}:1}"
	fi
	for i in "${!cands[@]}"; do
		COMPREPLY+=("${cands[$i]#"$prefix"}")
	done
	# a key, "--opt=" or a directory: the user goes on typing
	if [[ ${#COMPREPLY[@]} -eq 1 && ${COMPREPLY[0]} == *[=/] ]]; then
		compopt -o nospace 2>/dev/null
	fi
	return 0
}

complete -F _absim absim
