/*
 * report.h - the one way every front end reports an error to the user:
 * "absim: " + the message on standard error, one line.
 */
#ifndef ABSIM_REPORT_H
#define ABSIM_REPORT_H

/* Print "absim: " + message + newline to stderr. */
void report_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

#endif
