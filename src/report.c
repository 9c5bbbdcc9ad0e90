/*
 * report.c - report_error (report.h).
 */
#include <stdarg.h>
#include <stdio.h>

#include "report.h"

void report_error(const char *fmt, ...)
{
	va_list ap;

	fputs("absim: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
}
