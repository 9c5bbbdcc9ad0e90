/*
 * json.c - the one JSON writer (json.h).
 */
#include <string.h>

#include "json.h"
#include "numfmt.h"

size_t json_utf8_len(const unsigned char *s)
{
	unsigned char c = s[0];
	size_t n, i;
	unsigned long cp;

	if (c < 0x80)
		return 1;
	if (c >= 0xC2 && c <= 0xDF) {
		n = 2;
		cp = c & 0x1F;
	} else if (c >= 0xE0 && c <= 0xEF) {
		n = 3;
		cp = c & 0x0F;
	} else if (c >= 0xF0 && c <= 0xF4) {
		n = 4;
		cp = c & 0x07;
	} else {
		return 0;
	}
	for (i = 1; i < n; i++) {
		if ((s[i] & 0xC0) != 0x80)
			return 0;
		cp = (cp << 6) | (s[i] & 0x3F);
	}
	if ((n == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
	    (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
		return 0;
	return n;
}

typedef void (*put_fn)(void *to, const char *s, size_t n);

static void put_file(void *to, const char *s, size_t n)
{
	fwrite(s, 1, n, (FILE *)to);
}

static void put_buf(void *to, const char *s, size_t n)
{
	strbuf_add((strbuf *)to, s, n);
}

/* The escaped string, in runs of bytes that need no escape. */
static void put_str(put_fn put, void *to, const char *s)
{
	const unsigned char *u = (const unsigned char *)s;
	const unsigned char *run = u;

	put(to, "\"", 1);
	while (*u) {
		size_t n = json_utf8_len(u);
		char esc[8];
		if (n == 1 && *u != '"' && *u != '\\' && *u >= 0x20 && *u != 0x7F) {
			u++;
			continue;
		}
		if (n > 1) {
			u += n;
			continue;
		}
		put(to, (const char *)run, (size_t)(u - run));
		if (n == 0)
			put(to, "\\ufffd", 6);
		else if (*u == '"' || *u == '\\') {
			esc[0] = '\\';
			esc[1] = (char)*u;
			put(to, esc, 2);
		} else {
			snprintf(esc, sizeof esc, "\\u%04x", *u);
			put(to, esc, 6);
		}
		u++;
		run = u;
	}
	put(to, (const char *)run, (size_t)(u - run));
	put(to, "\"", 1);
}

void json_fstr(FILE *f, const char *s)
{
	put_str(put_file, f, s);
}

void json_bstr(strbuf *b, const char *s)
{
	put_str(put_buf, b, s);
}

void json_fnum(FILE *f, double x)
{
	char buf[NUMFMT_BUFSZ];

	numfmt_shortest(buf, x);
	fputs(buf, f);
}

void json_bnum(strbuf *b, double x)
{
	char buf[NUMFMT_BUFSZ];

	numfmt_shortest(buf, x);
	strbuf_str(b, buf);
}
