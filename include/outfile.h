/*
 * outfile.h - output files that are never left half-written: data goes to a
 * temporary file in the target's directory, which is checked at close
 * (fflush, ferror, fclose) and renamed over the target only when complete.
 * The path "-" means standard output (written directly).
 */
#ifndef ABSIM_OUTFILE_H
#define ABSIM_OUTFILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct outfile outfile;

/* Open for writing; NULL with "PATH: reason" in err on failure. */
outfile *outfile_open(const char *path, char *err, size_t errlen);
FILE *outfile_stream(outfile *o);
/* Flush, check, close and rename.  Returns 0, or -1 with "PATH: reason";
 * in both cases o is freed and, on failure, the temporary file removed. */
int outfile_commit(outfile *o, char *err, size_t errlen);
/* Discard: close and remove the temporary file (NULL is a no-op). */
void outfile_abort(outfile *o);

#endif
