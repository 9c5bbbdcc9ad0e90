/*
 * fuzz_common.h - what the file-reading harnesses share: a scratch file
 * for the input (the readers take paths), written whole each time, and
 * standard error sent to a scratch file (the readers report there).
 */
#ifndef ABSIM_FUZZ_COMMON_H
#define ABSIM_FUZZ_COMMON_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static inline void fuzz_scratch(char *path, size_t len, const char *tag)
{
	const char *dir = getenv("TMPDIR");
	snprintf(path, len, "%s/absim-fuzz-%s-%ld", dir && *dir ? dir : "/tmp", tag,
	         (long)getpid());
}

static inline void fuzz_write(const char *path, const void *d, size_t n)
{
	FILE *f = fopen(path, "wb");
	if (!f || (n && fwrite(d, 1, n, f) != n) || fclose(f) != 0)
		abort();
}

/* Standard error into a scratch file, emptied at every input. */
static inline void fuzz_quiet_stderr(void)
{
	static char path[4096];
	if (!path[0]) {
		fuzz_scratch(path, sizeof path, "stderr");
		if (!freopen(path, "w", stderr))
			abort();
		unlink(path);   /* open, nameless: nothing left behind */
	}
	if (ftruncate(fileno(stderr), 0) != 0)
		abort();
	rewind(stderr);
}

#endif
