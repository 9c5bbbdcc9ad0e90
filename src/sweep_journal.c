/*
 * sweep_journal.c - reading a sweep's journal back (sweep_journal.h).
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "absim.h"      /* EXIT_USAGE, EXIT_IO */
#include "linereader.h"
#include "sweep_journal.h"

int journal_scan(const char *path, const char *hdr, journal_row_fn take, void *ctx,
                 off_t *keep, char *err, size_t errlen)
{
	linereader r;
	struct stat st;
	char *line;
	size_t n;
	int got, rc = 0;
	*keep = -1;
	if (lr_open(&r, path, LR_ROW_MAX, UINT64_MAX) != 0) {
		if (errno == ENOENT)
			return 0;
		snprintf(err, errlen, "%s", r.err);
		return EXIT_IO;
	}
	if (fstat(r.fd, &st) != 0 || !S_ISREG(st.st_mode)) {
		snprintf(err, errlen, "%s: not a regular file (a journal is one)", path);
		lr_close(&r);
		return EXIT_USAGE;
	}
	r.nul_ok = 1;           /* a zero-filled tail ends the rows, not the resume */
	got = lr_next(&r, &line, &n);
	if (got > 0 && (!r.newline || strncmp(line, hdr, n) != 0 || hdr[n] != '\n')) {
		snprintf(err, errlen, "%s: the journal of another sweep (its first line differs "
		         "from '%.*s'); remove it or change --out", path, (int)strlen(hdr) - 1, hdr);
		lr_close(&r);
		return EXIT_USAGE;
	}
	if (got > 0)
		*keep = (off_t)r.offset;
	while (got > 0 && (got = lr_next(&r, &line, &n)) > 0 && r.newline && !r.cr &&
	       !memchr(line, '\0', n) && take(ctx, line, n, r.line_off))
		*keep = (off_t)r.offset;
	if (got < 0) {
		snprintf(err, errlen, "%s", r.err);
		rc = r.io ? EXIT_IO : EXIT_USAGE;
	}
	lr_close(&r);
	return rc;
}
