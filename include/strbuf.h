/*
 * strbuf.h - a growing NUL-terminated string, for the text that absim builds
 * before writing it (sweep rows and messages, gnuplot scripts).  Allocation
 * failure is sticky: after it every call is a no-op and oom stays 1, so a
 * caller checks once at the end.  A zeroed strbuf is empty and valid; s is
 * NULL until the first addition.
 */
#ifndef ABSIM_STRBUF_H
#define ABSIM_STRBUF_H

#include <stddef.h>

typedef struct {
	char *s;
	size_t len, cap;
	int oom;
} strbuf;

void strbuf_add(strbuf *b, const char *s, size_t n);
void strbuf_str(strbuf *b, const char *s);
void strbuf_free(strbuf *b);      /* back to the zeroed state */
/* s as one word for a POSIX shell: as it is when it holds nothing the
 * shell would act on, else in single quotes ('\'' for a quote).  With
 * one_line, a newline becomes a space (for a header line of a table). */
void strbuf_shell_word(strbuf *b, const char *s, int one_line);

#endif
