/*
 * presetdir.h - where bundled and user presets are looked up, in order:
 *   1. ./presets                                   ("local")
 *   2. $XDG_DATA_HOME/absim/presets, or ~/.local/share/absim/presets when
 *      XDG_DATA_HOME is unset, empty or relative (XDG Base Directory
 *      specification)                              ("user")
 *   3. the installed presets, found relative to the running program and
 *      to the library that holds this code (libabsim.so.1 in a program
 *      that loaded it, such as python3 through the binding; the program
 *      itself when absim is linked statically): BINDIR/../share/absim/presets,
 *      LIBDIR/../share/absim/presets and, for a multiarch LIBDIR such as
 *      /usr/lib/x86_64-linux-gnu, LIBDIR/../../share/absim/presets.  No
 *      directory is compiled in, so installing to another PREFIX or DESTDIR
 *      rebuilds nothing and a staged or relocated tree finds its own
 *                                                  ("installed")
 *   4. a checkout's presets/: beside the program (./absim) or above the
 *      library (build/libabsim.so.1), so that a checkout's binary run from
 *      another directory finds them                ("bundled")
 * Paths are resolved (realpath); a directory already listed is not listed
 * again.  Of 3 and 4 only those that exist are listed, except that when no
 * installed directory exists, BINDIR/../share/absim/presets is listed as
 * the place it would be (for the messages).
 */
#ifndef ABSIM_PRESETDIR_H
#define ABSIM_PRESETDIR_H

#include <stddef.h>

#define PRESETDIR_MAX 8
#define PRESETDIR_PATH 4096

typedef struct {
	char path[PRESETDIR_PATH];
	const char *origin;     /* "local", "user", "installed" or "bundled" */
} presetdir;

/* Fill dirs[] in lookup order; returns how many (<= PRESETDIR_MAX). */
int presetdir_list(presetdir dirs[PRESETDIR_MAX]);

/* "./presets, ~/.local/share/absim/presets or /usr/share/absim/presets":
 * the directories for a message. */
void presetdir_describe(char *buf, size_t len);

#endif
