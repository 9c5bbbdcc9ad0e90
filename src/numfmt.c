/*
 * numfmt.c - see numfmt.h.  absim never sets LC_NUMERIC (the dashboard sets
 * LC_CTYPE only), so snprintf's "%g" runs in the C locale; the fast path of
 * numfmt_g may replace it, but its digits must stay those of "%.*g".
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "numfmt.h"

int numfmt_g(char *buf, double x, int sig)
{
	if (!isfinite(x)) {
		buf[0] = '\0';
		return 0;
	}
	if (x == 0.0)
		x = 0.0;                        /* no "-0" */
	if (sig < 1)
		sig = 1;
	if (sig > 17)
		sig = 17;
	int n = snprintf(buf, NUMFMT_BUFSZ, "%.*g", sig, x);
	if (n == 2 && buf[0] == '-' && buf[1] == '0') {  /* -1e-300 at 9 digits is not 0 */
		buf[0] = '0';
		buf[1] = '\0';
		n = 1;
	}
	return n;
}

int numfmt_shortest(char *buf, double x)
{
	if (!isfinite(x))
		return snprintf(buf, NUMFMT_BUFSZ, "null");
	if (x == 0.0)
		return snprintf(buf, NUMFMT_BUFSZ, "0");
	for (int p = 1; p <= 17; p++) {
		int n = snprintf(buf, NUMFMT_BUFSZ, "%.*g", p, x);
		if (strtod(buf, NULL) == x)
			return n;
	}
	return snprintf(buf, NUMFMT_BUFSZ, "%.17g", x);
}
