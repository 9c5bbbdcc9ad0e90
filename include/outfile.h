/*
 * outfile.h - output files that are never left half-written and never
 * clobber what they should write into.
 *
 * What a target path gets:
 *   "-", /dev/stdout, /dev/fd/1, /proc/self/fd/1
 *                   standard output, written directly (never closed).
 *   an existing non-regular file (FIFO, character device such as
 *   /dev/null or a terminal, a socket), or any path through /dev/fd/N or
 *   /proc/ (so /dev/stdout redirected to a file, and bash's >(cmd))
 *                   opened and written directly: no temporary, no rename.
 *   anything else (a regular file, or a name that does not exist yet)
 *                   written to a temporary file ".absimXXXXXX" in the
 *                   directory of the final target (symbolic links are
 *                   followed, so the link stays and its target is
 *                   replaced), created with the mode and, where permitted,
 *                   the owner and group of the file it replaces (a new
 *                   file: 0666 minus the umask).  outfile_commit checks
 *                   every write and the close, then renames it over the
 *                   target; a hard-linked target is thereby replaced (the
 *                   other names keep the old contents).  Until then an old
 *                   file is untouched; on any failure it stays untouched.
 * Every temporary file is registered with cleanup.h from its creation to
 * its rename or removal, so a signal removes it.
 *
 * Errors carry the real reason ("run.csv: No space left on device"): the
 * first failing write(2) of the stream records its errno.
 */
#ifndef ABSIM_OUTFILE_H
#define ABSIM_OUTFILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct outfile outfile;

/* Open for writing; NULL with "PATH: reason" in err on failure. */
outfile *outfile_open(const char *path, char *err, size_t errlen);
FILE *outfile_stream(outfile *o);
/* The descriptor under the stream, for a child process that writes into
 * the output itself (gnuplot); the stream must then stay unused. */
int outfile_fd(outfile *o);
/* 1 when o is a temporary file renamed at commit (it can be read back
 * through outfile_fd with pread), 0 when written directly. */
int outfile_is_temp(const outfile *o);
/* Flush, check, close and rename.  Returns 0, or -1 with "PATH: reason";
 * in both cases o is freed and, on failure, the temporary file removed. */
int outfile_commit(outfile *o, char *err, size_t errlen);
/* Discard: close and remove the temporary file (NULL is a no-op). */
void outfile_abort(outfile *o);

/* 1 for the names of standard output ("-", /dev/stdout, /dev/fd/1,
 * /proc/self/fd/1). */
int outfile_is_stdout(const char *path);
/* 1 when two output paths name the same file: both standard output, the
 * same device and inode for existing files (character devices such as
 * /dev/null excepted: writing twice into them is harmless), else the same
 * path once symbolic links and "." / ".." are resolved. */
int outfile_same(const char *a, const char *b);

/* At exit: fflush, ferror and fclose standard output, then standard
 * error.  0, or -1 after a message "absim: standard output: REASON" to
 * stderr (when stderr still works); the caller exits with status 3. */
int outfile_close_stdio(void);

#endif
