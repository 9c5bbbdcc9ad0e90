/*
 * linereader.c - the bounded line reader (linereader.h).
 *
 * The buffer holds the unread bytes; a line is looked for in what was
 * read, and more is read (a block at a time) only while no newline is
 * there and the line is still within its limit.  So the buffer never
 * exceeds the line limit plus one block, and the input is never read
 * past the file limit plus one block.
 *
 * The limits (linereader.h):
 *   LR_ROW_MAX    1 MiB: the longest row absim writes into a sweep CSV or
 *                 journal is an id, 64 values of at most 1 KiB, a status,
 *                 a message of a few hundred bytes and 256 numbers (under
 *                 80 KiB); a --cases row has at most 64 values.  A shard
 *                 or a journal holds at most its cases' rows, so a row
 *                 count bounds it, not a byte count.
 *   LR_CASES_FILE 16 MiB: a --cases file is held in memory (a million
 *                 cases of three short values is about 15 MiB).
 *   LR_TABLE_LINE 64 KiB: a run CSV row of 40-odd numbers is under 1 KiB.
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "linereader.h"

#define LR_BLOCK ((size_t)64 << 10)

int lr_open(linereader *r, const char *path, size_t max_line, uint64_t max_file)
{
	memset(r, 0, sizeof *r);
	r->name = path;
	r->max_line = max_line;
	r->max_file = max_file;
	r->fd = open(path, O_RDONLY | O_CLOEXEC);
	if (r->fd < 0) {
		int e = errno;
		snprintf(r->err, sizeof r->err, "%s: %s", path, strerror(e));
		r->failed = r->io = 1;
		errno = e;
		return -1;
	}
	return 0;
}

static int fail(linereader *r, int io, const char *what, uint64_t n)
{
	if (io)
		snprintf(r->err, sizeof r->err, "%s: %s", r->name, strerror(errno ? errno : EIO));
	else if (n)
		snprintf(r->err, sizeof r->err, "%s:%ld: %s %llu bytes", r->name, r->lineno + 1,
		         what, (unsigned long long)n);
	else
		snprintf(r->err, sizeof r->err, "%s:%ld: %s", r->name, r->lineno + 1, what);
	r->failed = 1;
	r->io = io;
	return -1;
}

/* Read one block more into the buffer; 0 at the end of the input. */
static int fill(linereader *r)
{
	if (r->start > 0 && r->start == r->end)
		r->start = r->end = 0;
	if (r->start > 0 && r->cap - r->end < LR_BLOCK + 1) {
		memmove(r->buf, r->buf + r->start, r->end - r->start);
		r->end -= r->start;
		r->start = 0;
	}
	if (r->cap - r->end < LR_BLOCK + 1) {
		size_t nc = r->end + LR_BLOCK + 1;
		nc = nc < 2 * r->cap ? 2 * r->cap : nc;
		if (nc > r->max_line + 2 * LR_BLOCK + 2)
			nc = r->max_line + 2 * LR_BLOCK + 2;
		char *nb = realloc(r->buf, nc);
		if (!nb) {
			errno = ENOMEM;
			return -1;
		}
		r->buf = nb;
		r->cap = nc;
	}
	for (;;) {
		ssize_t got = read(r->fd, r->buf + r->end, LR_BLOCK);
		if (got < 0 && errno == EINTR)
			continue;
		if (got < 0)
			return -1;
		r->end += (size_t)got;
		return got > 0;
	}
}

int lr_next(linereader *r, char **line, size_t *len)
{
	size_t scanned = 0;
	char *nl = NULL;

	if (r->failed)
		return -1;
	for (;;) {
		size_t have = r->end - r->start;
		nl = have > scanned ? memchr(r->buf + r->start + scanned, '\n', have - scanned) : NULL;
		if (nl || r->eof)
			break;
		scanned = have;
		if (have > r->max_line + 1)
			return fail(r, 0, "line longer than", r->max_line);
		if (r->offset + have > r->max_file)
			return fail(r, 0, "file longer than", r->max_file);
		errno = 0;
		int got = fill(r);
		if (got < 0)
			return fail(r, 1, NULL, 0);
		if (got == 0)
			r->eof = 1;
	}
	size_t n = nl ? (size_t)(nl - (r->buf + r->start)) : r->end - r->start;
	if (!nl && n == 0)
		return 0;
	if (r->offset + n + (nl != NULL) > r->max_file)
		return fail(r, 0, "file longer than", r->max_file);
	char *s = r->buf + r->start;
	size_t used = n + (nl != NULL);
	r->cr = n > 0 && s[n - 1] == '\r';
	n -= (size_t)r->cr;
	if (n > r->max_line)
		return fail(r, 0, "line longer than", r->max_line);
	if (!r->nul_ok && memchr(s, '\0', n))
		return fail(r, 0, "NUL character in line", 0);
	s[n] = '\0';            /* over the newline, or the spare byte past end */
	r->line_off = r->offset;
	r->offset += used;
	r->start += used;
	r->lineno++;
	r->newline = nl != NULL;
	*line = s;
	*len = n;
	return 1;
}

void lr_close(linereader *r)
{
	if (r->fd >= 0)
		close(r->fd);
	r->fd = -1;
	free(r->buf);
	r->buf = NULL;
}
