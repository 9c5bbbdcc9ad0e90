/*
 * presetdir.h - where bundled and user presets are looked up, in order:
 *   1. ./presets                                   ("local")
 *   2. $XDG_DATA_HOME/absim/presets, or ~/.local/share/absim/presets when
 *      XDG_DATA_HOME is unset, empty or relative (XDG Base Directory
 *      specification)                              ("user")
 *   3. the installed directory ABSIM_PRESET_DIR ($(DATADIR)/absim/presets,
 *      given by the Makefile), then the same layout relative to the
 *      running program, DIR_OF_EXE/../share/absim/presets, so that a
 *      staged install (DESTDIR) or a relocated tree finds its presets
 *                                                  ("installed")
 * Directories that do not exist are still listed (the lookup just finds
 * nothing there); the relative fallback is listed only when it exists and
 * is not the compiled-in directory.
 */
#ifndef ABSIM_PRESETDIR_H
#define ABSIM_PRESETDIR_H

#include <stddef.h>

#define PRESETDIR_MAX 4
#define PRESETDIR_PATH 4096

typedef struct {
	char path[PRESETDIR_PATH];
	const char *origin;     /* "local", "user" or "installed" */
} presetdir;

/* Fill dirs[] in lookup order; returns how many (<= PRESETDIR_MAX). */
int presetdir_list(presetdir dirs[PRESETDIR_MAX]);

/* "./presets, ~/.local/share/absim/presets or /usr/share/absim/presets":
 * the directories for a message. */
void presetdir_describe(char *buf, size_t len);

#endif
