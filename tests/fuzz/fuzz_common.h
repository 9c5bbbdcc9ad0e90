/*
 * fuzz_common.h - what the file-reading harnesses share: a scratch file
 * for the input (the readers take paths), written whole each time.
 */
#ifndef ABSIM_FUZZ_COMMON_H
#define ABSIM_FUZZ_COMMON_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static inline void fuzz_scratch(char *path, size_t len, const char *tag)
{
	/* not under /dev/ (make fuzz's /dev/shm): outfile writes a path
	 * through /dev/ directly, as a device, and the oracles need files */
	const char *dir = getenv("TMPDIR");
	if (!dir || !*dir || strncmp(dir, "/dev/", 5) == 0)
		dir = "/tmp";
	snprintf(path, len, "%s/absim-fuzz-%s-%ld", dir, tag,
	         (long)getpid());
}

static inline void fuzz_write(const char *path, const void *d, size_t n)
{
	FILE *f = fopen(path, "wb");
	if (!f || (n && fwrite(d, 1, n, f) != n) || fclose(f) != 0)
		abort();
}

#endif
