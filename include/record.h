/*
 * record.h - turning samples into the CSV time history of doc/interface.md, and
 * the run summary (JSON and human text) computed from the sample stream.
 */
#ifndef ABSIM_RECORD_H
#define ABSIM_RECORD_H

#include <stddef.h>
#include <stdio.h>
#include "numfmt.h"
#include "sim.h"

/* Number of CSV columns (record_csv_columns() counts the header's: a test
 * holds the two equal). */
#define RECORD_CSV_COLUMNS 63
/* A row buffer that always fits: each field at most NUMFMT_BUFSZ - 1
 * bytes plus its separator, then the line ending and the NUL. */
#define RECORD_CSV_ROW_BUFSZ (RECORD_CSV_COLUMNS * NUMFMT_BUFSZ + 2)

/* The header row: doc/interface.md's columns, the road's and the driver's
 * last (mu_fl .. mu_rr, steer_hw_deg), no newline. */
const char *record_csv_header(void);
/* Number of CSV columns. */
int record_csv_columns(void);
/* One row (no newline) into buf; returns its length, or -1 if it did not
 * fit (never with RECORD_CSV_ROW_BUFSZ bytes).  Non-existent values (NaN)
 * are empty fields. */
int record_csv_row(const sim_sample *s, char *buf, size_t len);
/* The row's values in column order into out[RECORD_CSV_COLUMNS] (NaN
 * where the row has an empty field); returns RECORD_CSV_COLUMNS.  The
 * CSV row is these numbers printed (numfmt_g, 9 significant digits). */
int record_values(const sim_sample *s, double *out);

/* The CSV writer of every CSV time history (run, sweep --keep-runs, the
 * dashboard export): the header or one row, each ended by the CSV's line
 * ending (LF).  Return 0, or -1 if a row could not be formatted; a write
 * error is the stream's (ferror), for the caller to check. */
int record_csv_write_header(FILE *f);
int record_csv_write_row(FILE *f, const sim_sample *s);

#endif
