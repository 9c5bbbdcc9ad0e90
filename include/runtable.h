/*
 * runtable.h - an in-memory table of a run: the column names of a CSV time
 * history (doc/interface.md) and its rows as doubles, NaN for empty fields.
 *
 * The text is RFC 4180 as `absim run --csv` writes it: one header row, comma
 * separated, no comment lines; CRLF or LF line ends; a field may be quoted
 * ("1.5").  Every data row must have as many fields as the header, every
 * non-empty field must be a number (strtod, the whole field).  Columns are
 * found by name, so a table with extra or reordered columns is accepted; a
 * caller checks the columns it needs with runtable_col().
 *
 * Error messages have the form "SOURCE:LINE: message" (SOURCE is the file
 * name, or the name given to runtable_parse), without the "absim: " prefix.
 *
 * Building a table row by row (the dashboard: the run so far):
 *   runtable *t = runtable_new(record_csv_header(), err, sizeof err);
 *   for each sample: record_csv_row(&smp, buf, RECORD_CSV_ROW_BUFSZ);
 *                    runtable_append(t, buf, err, sizeof err);
 *   ... plot_render() with t ...
 *   runtable_free(t);
 */
#ifndef ABSIM_RUNTABLE_H
#define ABSIM_RUNTABLE_H

#include <stddef.h>

typedef struct runtable runtable;

/* A table with the columns of a header line (no newline needed) and no rows.
 * NULL with a message on a malformed header (empty or duplicate names) or
 * when out of memory. */
runtable *runtable_new(const char *header, char *err, size_t errlen);

/* Append one data row (a CSV line, a trailing CR/LF is ignored).  Returns 0,
 * or -1 with a message (wrong number of fields, a field that is not a
 * number, out of memory); the table is unchanged on failure. */
int runtable_append(runtable *t, const char *line, char *err, size_t errlen);

/* Parse a whole CSV text of len bytes (it need not be NUL-terminated).
 * source names the text in messages.  NULL with "SOURCE:LINE: message" on
 * failure; a text with a header and no rows is valid (0 rows). */
runtable *runtable_parse(const char *text, size_t len, const char *source,
                         char *err, size_t errlen);

/* Read and parse a file.  NULL on failure: "PATH: reason" when the file
 * cannot be read (*io_error set to 1), "PATH:LINE: message" for its content
 * (*io_error set to 0).  io_error may be NULL. */
runtable *runtable_load(const char *path, int *io_error, char *err, size_t errlen);

void runtable_free(runtable *t);               /* NULL is a no-op */

size_t runtable_rows(const runtable *t);
int runtable_cols(const runtable *t);
const char *runtable_col_name(const runtable *t, int col);
/* Index of the named column, or -1. */
int runtable_col(const runtable *t, const char *name);
/* Value at (row, col); NaN for an empty field or an index out of range. */
double runtable_get(const runtable *t, size_t row, int col);

#endif
