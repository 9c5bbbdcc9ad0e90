/*
 * linereader.h - the one bounded line reader of every text input absim
 * reads (--cases files, sweep shards and journals, `plot --from` tables).
 *
 * A reader has a line limit and a file limit that fit its format.  Past
 * either it stops and reports "FILE:LINE: line longer than N bytes" or
 * "FILE:LINE: file longer than N bytes"; it never holds more than one
 * line (at most the line limit plus one read block) whatever the input,
 * so /dev/zero, /dev/urandom, an endless FIFO or a 300 MB line end as
 * soon as the limit is passed, with memory flat.  A NUL byte in a line is
 * reported as "FILE:LINE: NUL character in line" unless the caller
 * accepts it (a journal's torn tail may be zero-filled after a crash).
 */
#ifndef ABSIM_LINEREADER_H
#define ABSIM_LINEREADER_H

#include <stddef.h>
#include <stdint.h>

typedef struct linereader {
	int fd;                 /* read with read(2); owned (closed by lr_close) */
	const char *name;       /* FILE in the messages (not copied)             */
	size_t max_line;        /* bytes of a line, its newline not counted      */
	uint64_t max_file;      /* bytes of the whole input                      */
	int nul_ok;             /* a NUL is returned, not an error               */
	char *buf;              /* [start, end) unread; grown up to max_line + block */
	size_t cap, start, end;
	uint64_t offset;        /* input offset of buf[start]                    */
	uint64_t line_off;      /* offset where the line last returned starts    */
	long lineno;            /* number of the line last returned              */
	int newline;            /* that line ended with '\n'                     */
	int cr;                 /* a '\r' before it was removed                  */
	int eof, failed, io;    /* io: the failure is an I/O error (errno)       */
	char err[512];
} linereader;

/* Open PATH for reading; -1 with "PATH: reason" in r->err. */
int lr_open(linereader *r, const char *path, size_t max_line, uint64_t max_file);

/* The next line: 1 with *line (NUL-terminated, its '\n' and a '\r'
 * before it removed; valid until the next call) and *len; 0 at the end;
 * -1 on a failure (r->err, r->io).  A last line without a newline is
 * returned with r->newline == 0. */
int lr_next(linereader *r, char **line, size_t *len);

void lr_close(linereader *r);

/* The limits of each format, in bytes (their reasons in linereader.c). */
#define LR_ROW_MAX ((size_t)1 << 20)            /* a sweep CSV or journal row */
#define LR_CASES_FILE ((uint64_t)16 << 20)      /* a --cases file            */
#define LR_TABLE_LINE ((size_t)64 << 10)        /* a row of a run CSV         */

#endif
