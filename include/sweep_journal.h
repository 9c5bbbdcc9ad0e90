/*
 * sweep_journal.h - reading a sweep's journal back (--resume).
 *
 * OUT.journal is its header line ("# absim sweep journal FINGERPRINT
 * cases N shard K/N columns C") and one complete CSV row a finished case,
 * appended as the cases end.  A resume keeps the rows up to the first
 * that is not a complete row of this sweep: a torn last line, a tail
 * zero-filled by a crash, an id twice or out of range.
 */
#ifndef ABSIM_SWEEP_JOURNAL_H
#define ABSIM_SWEEP_JOURNAL_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

/* A row (NUL-terminated, no newline, n bytes, at offset off of the
 * file): 1 when it is kept, 0 when what is kept ends before it. */
typedef int (*journal_row_fn)(void *ctx, const char *row, size_t n, uint64_t off);

/* Scan path (bounded: LR_ROW_MAX a line).  *keep: the offset after the
 * header and the rows kept, or -1 when there is no journal (or it is
 * empty).  Returns 0; EXIT_USAGE with err (another sweep's header, a line
 * over the limit, not a regular file); EXIT_IO with err. */
int journal_scan(const char *path, const char *hdr, journal_row_fn take, void *ctx,
                 off_t *keep, char *err, size_t errlen);

#endif
