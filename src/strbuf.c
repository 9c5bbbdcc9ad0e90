/* strbuf.c - see strbuf.h.  Capacity doubles, so n additions cost O(n). */
#include <stdlib.h>
#include <string.h>

#include "strbuf.h"

void strbuf_add(strbuf *b, const char *s, size_t n)
{
	if (b->oom)
		return;
	if (b->len + n + 1 > b->cap) {
		size_t nc = 2 * (b->len + n + 1) + 64;
		char *t = realloc(b->s, nc);
		if (!t) {
			b->oom = 1;
			return;
		}
		b->s = t;
		b->cap = nc;
	}
	memcpy(b->s + b->len, s, n);
	b->len += n;
	b->s[b->len] = '\0';
}

void strbuf_str(strbuf *b, const char *s)
{
	strbuf_add(b, s, strlen(s));
}

void strbuf_free(strbuf *b)
{
	free(b->s);
	b->s = NULL;
	b->len = b->cap = 0;
	b->oom = 0;
}

void strbuf_shell_word(strbuf *b, const char *s, int one_line)
{
	if (*s && !strpbrk(s, " \t\n'\"\\$`*?[]{}()<>|&;#~!")) {
		strbuf_str(b, s);
		return;
	}
	strbuf_add(b, "'", 1);
	for (; *s; s++) {
		if (*s == '\'')
			strbuf_str(b, "'\\''");
		else if (*s == '\n' && one_line)
			strbuf_add(b, " ", 1);
		else
			strbuf_add(b, s, 1);
	}
	strbuf_add(b, "'", 1);
}
