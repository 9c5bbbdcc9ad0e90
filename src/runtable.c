/*
 * runtable.c - the CSV time history of a run as a table of doubles
 * (runtable.h).  Numbers are read with strtod in the "C" numeric locale:
 * absim never changes LC_NUMERIC (the dashboard sets LC_CTYPE only).
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "linereader.h"
#include "runtable.h"

struct runtable {
	int ncols;
	char **names;
	size_t nrows, cap;      /* rows held, rows allocated */
	double *v;              /* row-major, nrows x ncols  */
};

/*
 * Split one CSV line (without its line end) into fields, in place: the
 * returned pointers point into buf, which is modified.  Quoted fields lose
 * their quotes ("" inside stands for one "). Returns the number of fields,
 * or -1 for an unterminated quote, -2 when more than maxf fields.
 */
static int split_fields(char *buf, char **fields, int maxf)
{
	int n = 0;
	char *p = buf;
	for (;;) {
		char *start;
		if (n >= maxf)
			return -2;
		if (*p == '"') {
			char *w = ++p;
			start = w;
			for (;;) {
				if (*p == '\0')
					return -1;
				if (*p == '"') {
					if (p[1] == '"') {
						*w++ = '"';
						p += 2;
						continue;
					}
					p++;
					break;
				}
				*w++ = *p++;
			}
			/* Anything between the closing quote and the comma is an error. */
			if (*p != ',' && *p != '\0')
				return -1;
			*w = '\0';
		} else {
			start = p;
			while (*p != ',' && *p != '\0')
				p++;
		}
		fields[n++] = start;
		if (*p == '\0')
			break;
		*p++ = '\0';
	}
	return n;
}

static void strip_eol(char *s)
{
	size_t n = strlen(s);
	while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r'))
		s[--n] = '\0';
}

/* Count commas outside quotes + 1: an upper bound of the field count. */
static int count_fields(const char *s)
{
	int n = 1, q = 0;
	for (; *s; s++) {
		if (*s == '"')
			q = !q;
		else if (*s == ',' && !q)
			n++;
	}
	return n;
}

static char *dup_str(const char *s)
{
	size_t n = strlen(s) + 1;
	char *d = malloc(n);
	if (d)
		memcpy(d, s, n);
	return d;
}

/* Trim blanks around a header name (tolerated there, not in numbers). */
static char *trim(char *s)
{
	char *e;
	while (*s == ' ' || *s == '\t')
		s++;
	e = s + strlen(s);
	while (e > s && (e[-1] == ' ' || e[-1] == '\t'))
		*--e = '\0';
	return s;
}

runtable *runtable_new(const char *header, char *err, size_t errlen)
{
	runtable *t;
	char *buf, **fields;
	int n, i, j, maxf;

	buf = dup_str(header ? header : "");
	if (!buf) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	strip_eol(buf);
	if (buf[0] == '\0') {
		snprintf(err, errlen, "empty header row");
		free(buf);
		return NULL;
	}
	maxf = count_fields(buf);
	fields = malloc((size_t)maxf * sizeof *fields);
	t = calloc(1, sizeof *t);
	if (!fields || !t) {
		snprintf(err, errlen, "out of memory");
		goto fail;
	}
	n = split_fields(buf, fields, maxf);
	if (n < 0) {
		snprintf(err, errlen, "malformed header row (unterminated quote)");
		goto fail;
	}
	t->names = calloc((size_t)n, sizeof *t->names);
	if (!t->names) {
		snprintf(err, errlen, "out of memory");
		goto fail;
	}
	t->ncols = n;
	for (i = 0; i < n; i++) {
		char *name = trim(fields[i]);
		if (name[0] == '\0') {
			snprintf(err, errlen, "header: column %d has no name", i + 1);
			goto fail;
		}
		for (j = 0; j < i; j++) {
			if (strcmp(t->names[j], name) == 0) {
				snprintf(err, errlen, "header: duplicate column '%s'", name);
				goto fail;
			}
		}
		t->names[i] = dup_str(name);
		if (!t->names[i]) {
			snprintf(err, errlen, "out of memory");
			goto fail;
		}
	}
	free(fields);
	free(buf);
	return t;
fail:
	free(fields);
	free(buf);
	runtable_free(t);
	return NULL;
}

/* Parse one field as a number: NaN when empty, -1 when not a number. */
static int parse_number(const char *s, double *out)
{
	char *end;
	if (s[0] == '\0') {
		*out = NAN;
		return 0;
	}
	/* strtod would skip leading blanks; a field is the number alone. */
	if (s[0] == ' ' || s[0] == '\t')
		return -1;
	errno = 0;
	*out = strtod(s, &end);
	if (end == s || *end != '\0')
		return -1;
	/* Underflow to a subnormal or zero is fine; overflow is not a value a
	 * run writes. */
	if (errno == ERANGE && fabs(*out) > 1.0)
		return -1;
	return 0;
}

static int append_locked(runtable *t, const char *line, char *err, size_t errlen)
{
	char *buf, **fields = NULL;
	int n, i, maxf, rc = -1;
	double *row;

	buf = dup_str(line);
	if (!buf) {
		snprintf(err, errlen, "out of memory");
		return -1;
	}
	strip_eol(buf);
	maxf = count_fields(buf);
	if (maxf != t->ncols) {
		snprintf(err, errlen, "%d fields, the header has %d", maxf, t->ncols);
		goto out;
	}
	fields = malloc((size_t)maxf * sizeof *fields);
	if (!fields) {
		snprintf(err, errlen, "out of memory");
		goto out;
	}
	n = split_fields(buf, fields, maxf);
	if (n < 0) {
		snprintf(err, errlen, "malformed quoted field");
		goto out;
	}
	if (n != t->ncols) {
		snprintf(err, errlen, "%d fields, the header has %d", n, t->ncols);
		goto out;
	}
	if (t->nrows == t->cap) {
		size_t ncap = t->cap ? 2 * t->cap : 256;
		double *nv = realloc(t->v, ncap * (size_t)t->ncols * sizeof *nv);
		if (!nv) {
			snprintf(err, errlen, "out of memory");
			goto out;
		}
		t->v = nv;
		t->cap = ncap;
	}
	row = t->v + t->nrows * (size_t)t->ncols;
	for (i = 0; i < n; i++) {
		if (parse_number(fields[i], &row[i]) != 0) {
			snprintf(err, errlen, "column %s: not a number: '%.40s'",
			         t->names[i], fields[i]);
			goto out;
		}
	}
	t->nrows++;
	rc = 0;
out:
	free(fields);
	free(buf);
	return rc;
}

int runtable_append(runtable *t, const char *line, char *err, size_t errlen)
{
	int rc;
	rc = append_locked(t, line, err, errlen);
	return rc;
}

/* The lines of a table, one at a time: comment lines ('#' first) are
 * skipped wherever they are, a UTF-8 byte-order mark before the header
 * too; empty lines are tolerated only at the end. */
typedef struct {
	runtable *t;
	const char *source;
	long empty_at;          /* the first empty line after the header, or 0 */
	size_t cells_max;       /* numbers the table may hold */
} feeder;

/* A message that quotes the input shows its control characters as '?'
 * (a line of random bytes must not write to the terminal). */
static int fail_clean(char *err)
{
	for (unsigned char *p = (unsigned char *)err; *p; p++)
		if (*p < 0x20 || *p == 0x7f)
			*p = '?';
	return -1;
}

static int feed(feeder *f, char *line, long lineno, char *err, size_t errlen)
{
	char msg[256];
	if (lineno == 1 && strncmp(line, "\xEF\xBB\xBF", 3) == 0)
		line += 3;
	strip_eol(line);
	if (line[0] == '#')
		return 0;
	if (!f->t) {
		f->t = runtable_new(line, msg, sizeof msg);
		if (!f->t) {
			snprintf(err, errlen, "%s:%ld: %s", f->source, lineno, msg);
			return fail_clean(err);
		}
		return 0;
	}
	if (line[0] == '\0') {
		if (!f->empty_at)
			f->empty_at = lineno;
		return 0;
	}
	if (f->empty_at) {
		snprintf(err, errlen, "%s:%ld: empty line", f->source, f->empty_at);
		return -1;
	}
	if ((f->t->nrows + 1) * (size_t)f->t->ncols > f->cells_max) {
		snprintf(err, errlen, "%s:%ld: more than %zu numbers (the limit of a table)",
		         f->source, lineno, f->cells_max);
		return -1;
	}
	if (append_locked(f->t, line, msg, sizeof msg) != 0) {
		snprintf(err, errlen, "%s:%ld: %s", f->source, lineno, msg);
		return fail_clean(err);
	}
	return 0;
}

static runtable *fed(feeder *f, char *err, size_t errlen)
{
	if (!f->t)
		snprintf(err, errlen, "%s:1: empty file (no header row)", f->source);
	return f->t;
}

/* What a table holds: 2^24 numbers (128 MiB), an hour's run of 45
 * columns at 10 ms; the text read is bounded by the line reader. */
#define RUNTABLE_MAX_CELLS ((size_t)1 << 24)

runtable *runtable_parse(const char *text, size_t len, const char *source,
                         char *err, size_t errlen)
{
	feeder f = { NULL, source ? source : "<csv>", 0, RUNTABLE_MAX_CELLS };
	char *line = NULL;
	size_t pos = 0, cap = 0;
	long lineno = 0;

	while (pos < len) {
		size_t e = pos, n;
		while (e < len && text[e] != '\n')
			e++;
		n = e - pos;
		lineno++;
		if (n + 1 > cap) {
			char *nl2 = realloc(line, n + 1);
			if (!nl2) {
				snprintf(err, errlen, "%s: out of memory", f.source);
				goto fail;
			}
			line = nl2;
			cap = n + 1;
		}
		memcpy(line, text + pos, n);
		line[n] = '\0';
		pos = e < len ? e + 1 : e;
		if (memchr(line, '\0', n)) {
			snprintf(err, errlen, "%s:%ld: NUL byte in the text", f.source, lineno);
			goto fail;
		}
		if (feed(&f, line, lineno, err, errlen) != 0)
			goto fail;
	}
	free(line);
	return fed(&f, err, errlen);
fail:
	free(line);
	runtable_free(f.t);
	return NULL;
}

#define RUNTABLE_MAX_FILE ((uint64_t)1 << 30)     /* 1 GiB: an hour's run at 10 ms */
#define RUNTABLE_MAX_STREAM ((uint64_t)64 << 20)  /* 64 MiB from a pipe or device */

runtable *runtable_load(const char *path, int *io_error, char *err, size_t errlen)
{
	linereader r;
	struct stat st;
	feeder f = { NULL, path, 0, RUNTABLE_MAX_CELLS };
	char *line;
	size_t n;
	int got;

	if (io_error)
		*io_error = 1;
	if (lr_open(&r, path, LR_TABLE_LINE, 0) != 0) {
		snprintf(err, errlen, "%s", r.err);
		return NULL;
	}
	/* A size limit, tighter for what is not a regular file (a FIFO, a
	 * device such as /dev/zero). */
	r.max_file = fstat(r.fd, &st) == 0 && S_ISREG(st.st_mode) ? RUNTABLE_MAX_FILE
	             : RUNTABLE_MAX_STREAM;
	while ((got = lr_next(&r, &line, &n)) > 0)
		if (feed(&f, line, r.lineno, err, errlen) != 0)
			break;
	if (got < 0)
		snprintf(err, errlen, "%s", r.err);
	if (io_error)
		*io_error = got < 0 && r.io;
	lr_close(&r);
	if (got != 0) {
		runtable_free(f.t);
		return NULL;
	}
	return fed(&f, err, errlen);
}

void runtable_free(runtable *t)
{
	int i;
	if (!t)
		return;
	if (t->names)
		for (i = 0; i < t->ncols; i++)
			free(t->names[i]);
	free(t->names);
	free(t->v);
	free(t);
}

size_t runtable_rows(const runtable *t)
{
	return t ? t->nrows : 0;
}

int runtable_cols(const runtable *t)
{
	return t ? t->ncols : 0;
}

const char *runtable_col_name(const runtable *t, int col)
{
	if (!t || col < 0 || col >= t->ncols)
		return NULL;
	return t->names[col];
}

int runtable_col(const runtable *t, const char *name)
{
	int i;
	if (!t || !name)
		return -1;
	for (i = 0; i < t->ncols; i++)
		if (strcmp(t->names[i], name) == 0)
			return i;
	return -1;
}

double runtable_get(const runtable *t, size_t row, int col)
{
	if (!t || row >= t->nrows || col < 0 || col >= t->ncols)
		return NAN;
	return t->v[row * (size_t)t->ncols + (size_t)col];
}
