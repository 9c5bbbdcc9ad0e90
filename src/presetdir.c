/*
 * presetdir.c - the preset search path of presetdir.h.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "presetdir.h"

#ifndef ABSIM_PRESET_DIR
#define ABSIM_PRESET_DIR "/usr/local/share/absim/presets"
#endif

static int is_dir(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int add(presetdir *d, int n, const char *origin, const char *a, const char *b)
{
	if (n >= PRESETDIR_MAX)
		return n;
	if ((size_t)snprintf(d[n].path, sizeof d[n].path, "%s%s", a, b) >= sizeof d[n].path)
		return n;
	d[n].origin = origin;
	return n + 1;
}

/* DIR_OF_EXE/../share/absim/presets, or "" when /proc/self/exe is not there. */
static void beside_exe(char *out, size_t len)
{
	char exe[PRESETDIR_PATH];
	ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
	char *slash;

	out[0] = '\0';
	if (n <= 0)
		return;
	exe[n] = '\0';
	slash = strrchr(exe, '/');
	if (!slash)
		return;
	*slash = '\0';
	if ((size_t)snprintf(out, len, "%s/../share/absim/presets", exe) >= len)
		out[0] = '\0';
}

/* The same directory, by inode (a symlinked prefix is the same place). */
static int same_dir(const char *a, const char *b)
{
	struct stat sa, sb;
	return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
	       sa.st_ino == sb.st_ino;
}

int presetdir_list(presetdir dirs[PRESETDIR_MAX])
{
	const char *xdg = getenv("XDG_DATA_HOME"), *home = getenv("HOME");
	char rel[PRESETDIR_PATH];
	int n = 0;

	n = add(dirs, n, "local", "presets", "");
	if (xdg && xdg[0] == '/')
		n = add(dirs, n, "user", xdg, "/absim/presets");
	else if (home && home[0])
		n = add(dirs, n, "user", home, "/.local/share/absim/presets");
	n = add(dirs, n, "installed", ABSIM_PRESET_DIR, "");
	beside_exe(rel, sizeof rel);
	if (rel[0] && is_dir(rel) && !same_dir(rel, ABSIM_PRESET_DIR) && !same_dir(rel, "presets"))
		n = add(dirs, n, "installed", rel, "");
	return n;
}

void presetdir_describe(char *buf, size_t len)
{
	presetdir d[PRESETDIR_MAX];
	int n = presetdir_list(d);
	size_t used = 0;

	buf[0] = '\0';
	for (int i = 0; i < n; i++) {
		int m = snprintf(buf + used, len - used, "%s%s%s", i == 0 ? "./" : "",
		                 d[i].path, i + 2 < n ? ", " : i + 1 < n ? " or " : "");
		if (m < 0 || (size_t)m >= len - used)
			return;
		used += (size_t)m;
	}
}
