/*
 * json.h - the one JSON writer of absim (the run summary, absim test
 * --json, the sweep's --json-lines and journal).  Every string is written
 * one way: quotes and backslashes escaped, control characters and DEL as
 * \u00XX, a byte that starts no valid UTF-8 sequence (RFC 3629: no
 * overlong forms, no surrogates, nothing above U+10FFFF) as U+FFFD, so the
 * output is valid UTF-8 whatever the input.  Every number is the shortest
 * text that reads back as the same double (numfmt_shortest), null when it
 * is not finite.  Output goes to a FILE or to a strbuf.
 */
#ifndef ABSIM_JSON_H
#define ABSIM_JSON_H

#include <stddef.h>
#include <stdio.h>

#include "strbuf.h"

/* Length of the valid UTF-8 sequence at s (1 to 4 bytes), or 0 when the
 * byte at s does not start one. */
size_t json_utf8_len(const unsigned char *s);

/* s as a JSON string, quotes included. */
void json_fstr(FILE *f, const char *s);
void json_bstr(strbuf *b, const char *s);

/* x as a JSON number, or null. */
void json_fnum(FILE *f, double x);
void json_bnum(strbuf *b, double x);

#endif
