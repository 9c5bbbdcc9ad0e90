/*
 * presetdir.c - the preset search path of presetdir.h.
 */
#define _GNU_SOURCE             /* dladdr */
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "presetdir.h"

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

/* The directory of file (resolved: no symlink, no ".."), or "". */
static void dir_of(const char *file, char *out, size_t len)
{
	char real[PATH_MAX];
	char *slash;

	out[0] = '\0';
	if (!file || !file[0] || !realpath(file, real))
		return;
	slash = strrchr(real, '/');
	if (!slash)
		return;
	*slash = '\0';
	snprintf(out, len, "%s", real[0] ? real : "/");
}

/* The running program's directory, "" when /proc/self/exe is not there. */
static void exe_dir(char *out, size_t len)
{
	dir_of("/proc/self/exe", out, len);
}

/* The directory of the object that holds this code: libabsim.so's when a
 * program (python3 through the binding) loaded it, else the program's. */
static void lib_dir(char *out, size_t len)
{
	Dl_info info;

	out[0] = '\0';
	if (dladdr((void *)lib_dir, &info) && info.dli_fname)
		dir_of(info.dli_fname, out, len);
}

/* The same directory, by inode (a symlinked prefix is the same place). */
static int same_dir(const char *a, const char *b)
{
	struct stat sa, sb;
	return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
	       sa.st_ino == sb.st_ino;
}

/* Add base + rel, resolved, when it is a directory not listed yet. */
static int add_found(presetdir *d, int n, const char *origin, const char *base, const char *rel)
{
	char path[PRESETDIR_PATH], real[PATH_MAX];

	if (!base[0] || (size_t)snprintf(path, sizeof path, "%s%s", base, rel) >= sizeof path)
		return n;
	if (!is_dir(path) || !realpath(path, real))
		return n;
	for (int i = 0; i < n; i++)
		if (same_dir(d[i].path, real))
			return n;
	return add(d, n, origin, real, "");
}

int presetdir_list(presetdir dirs[PRESETDIR_MAX])
{
	const char *xdg = getenv("XDG_DATA_HOME"), *home = getenv("HOME");
	char exe[PRESETDIR_PATH], lib[PRESETDIR_PATH];
	int n = 0, n0;

	n = add(dirs, n, "local", "presets", "");
	if (xdg && xdg[0] == '/')
		n = add(dirs, n, "user", xdg, "/absim/presets");
	else if (home && home[0])
		n = add(dirs, n, "user", home, "/.local/share/absim/presets");
	exe_dir(exe, sizeof exe);
	lib_dir(lib, sizeof lib);
	n0 = n;
	/* installed: BINDIR/../share, LIBDIR/../share, and a multiarch
	 * LIBDIR (/usr/lib/x86_64-linux-gnu)/../../share */
	n = add_found(dirs, n, "installed", exe, "/../share/absim/presets");
	n = add_found(dirs, n, "installed", lib, "/../share/absim/presets");
	n = add_found(dirs, n, "installed", lib, "/../../share/absim/presets");
	if (n == n0 && exe[0])          /* none there: name where it would be */
		n = add(dirs, n, "installed", exe, "/../share/absim/presets");
	/* a checkout: ./absim beside presets/, build/libabsim.so.1 below it */
	n = add_found(dirs, n, "bundled", exe, "/presets");
	n = add_found(dirs, n, "bundled", lib, "/../presets");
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
