/*
 * record.h - turning samples into the CSV time history of INTERFACE.md, and
 * the run summary (JSON and human text) computed from the sample stream.
 */
#ifndef ABSIM_RECORD_H
#define ABSIM_RECORD_H

#include <stddef.h>
#include <stdio.h>
#include "sim.h"

/* The header row, exactly INTERFACE.md's columns (no newline). */
const char *record_csv_header(void);
/* Number of CSV columns. */
int record_csv_columns(void);
/* One row (no newline) into buf; returns its length, or -1 if it did not
 * fit.  Non-existent values (NaN) are empty fields. */
int record_csv_row(const sim_sample *s, char *buf, size_t len);

#endif
