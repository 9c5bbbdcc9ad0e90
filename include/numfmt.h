/*
 * numfmt.h - the one number formatter of absim's machine-readable outputs
 * (the CSV time history, the JSON summary, sweep tables).  Locale-independent
 * (the decimal separator is always '.'), never prints "-0", and writes into a
 * caller buffer of NUMFMT_BUFSZ bytes (no allocation, no stdio).
 *
 *   numfmt_g(buf, x, 9)      the digits of printf("%.9g", x) in the C locale
 *                            (the CSV's precision); "" for NaN and infinities
 *   numfmt_shortest(buf, x)  the shortest decimal that strtod reads back as
 *                            exactly x (JSON), a whole number below 1e16
 *                            written with its digits (50, not 5e+01);
 *                            "null" for NaN and infinities
 *
 * Both return the length written (excluding the terminating NUL).
 */
#ifndef ABSIM_NUMFMT_H
#define ABSIM_NUMFMT_H

#include <stddef.h>

#define NUMFMT_BUFSZ 32
#define NUMFMT_CSV_SIG 9        /* significant digits of the CSV */
#define NUMFMT_WHOLE_EXP 16     /* numfmt_shortest: digits, not e+NN, below 1e16 */

int numfmt_g(char *buf, double x, int sig);
int numfmt_shortest(char *buf, double x);

#endif
