/*
 * numfmt.c - see numfmt.h.  absim never sets LC_NUMERIC (the dashboard sets
 * LC_CTYPE only), so snprintf's "%g" runs in the C locale; the fast path of
 * numfmt_g replaces it where it can be sure of the same bytes.
 *
 * The fast path of numfmt_g (sig <= 12, 1e-19 <= |x| < 1e36 roughly):
 * scale |x| by one exact power of ten in long double (64-bit significand),
 * so that s = |x| 10^(sig-1-E) lies in [10^(sig-1), 10^sig); the single
 * rounding of that product or quotient errs by at most 10^sig 2^-64
 * (5.4e-8 at 12 digits), so rounding s to the nearest integer gives
 * printf's digits unless s is within 1e-6 of a half-integer: then printf's
 * exact round-half-even decides (snprintf).  The digits are then laid out
 * as "%g" does: fixed notation when -4 <= E < sig, else d.ddde+XX, trailing
 * zeros and a bare point removed.  tests/test_numfmt.c compares the bytes
 * with snprintf on random bit patterns, ties, powers of ten and limits.
 */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "numfmt.h"

#if LDBL_MANT_DIG >= 64
#define NUMFMT_FAST 1
#define FAST_MAX_SIG 12
#define FAST_MAX_POW 27         /* 10^27 = 2^27 5^27, 5^27 < 2^63: exact */

static const long double pow10l_tab[FAST_MAX_POW + 1] = {
	1e0L, 1e1L, 1e2L, 1e3L, 1e4L, 1e5L, 1e6L, 1e7L, 1e8L, 1e9L,
	1e10L, 1e11L, 1e12L, 1e13L, 1e14L, 1e15L, 1e16L, 1e17L, 1e18L, 1e19L,
	1e20L, 1e21L, 1e22L, 1e23L, 1e24L, 1e25L, 1e26L, 1e27L,
};

/* |x| scaled by 10^k, one correctly rounded operation; k in +-FAST_MAX_POW. */
static long double scale10(double ax, int k)
{
	return k >= 0 ? (long double)ax * pow10l_tab[k] : (long double)ax / pow10l_tab[-k];
}

/*
 * The sig-digit integer m and the decimal exponent e of |x| (x != 0) as
 * "%.*e" rounds it.  Returns 0 when unsure (near a tie, out of range).
 */
static int fast_digits(double ax, int sig, uint64_t *m_out, int *e_out)
{
	uint64_t bits;

	memcpy(&bits, &ax, sizeof bits);
	int be = (int)((bits >> 52) & 0x7ff);
	if (be == 0)
		return 0;                       /* subnormal */
	be -= 1023;                             /* 2^be <= ax < 2^(be+1) */
	/* floor(be log10 2) is E or E - 1 (E = floor(log10 ax)). */
	int e = (int)floor((double)be * 0.30102999566398120);
	const long double lo = pow10l_tab[sig - 1], hi = pow10l_tab[sig];
	long double s = 0;
	for (int tries = 0; tries < 3; tries++) {
		int k = sig - 1 - e;
		if (k > FAST_MAX_POW || k < -FAST_MAX_POW)
			return 0;
		s = scale10(ax, k);
		if (s >= hi)
			e++;
		else if (s < lo)
			e--;
		else
			break;
	}
	if (s < lo || s >= hi)
		return 0;
	long double fl = floorl(s);
	long double frac = s - fl;
	if (fabsl(frac - 0.5L) < 1e-6L)
		return 0;                       /* printf's exact tie rule decides */
	uint64_t m = (uint64_t)fl + (frac > 0.5L);
	if ((long double)m >= hi) {             /* 9.999...95 rounds up to 10.0 */
		m /= 10;
		e++;
	}
	*m_out = m;
	*e_out = e;
	return 1;
}

/* "%.*g" layout of the digits of m (sig of them) with exponent e. */
static int layout_g(char *buf, int neg, uint64_t m, int e, int sig)
{
	char d[20];
	int nd = sig;

	for (int i = sig - 1; i >= 0; i--) {
		d[i] = (char)('0' + m % 10);
		m /= 10;
	}
	while (nd > 1 && d[nd - 1] == '0')
		nd--;
	char *p = buf;
	if (neg)
		*p++ = '-';
	if (e >= -4 && e < sig) {
		if (e >= 0) {
			for (int i = 0; i <= e; i++)
				*p++ = d[i];
			if (nd > e + 1) {
				*p++ = '.';
				for (int i = e + 1; i < nd; i++)
					*p++ = d[i];
			}
		} else {
			*p++ = '0';
			*p++ = '.';
			for (int i = 0; i < -e - 1; i++)
				*p++ = '0';
			for (int i = 0; i < nd; i++)
				*p++ = d[i];
		}
	} else {
		*p++ = d[0];
		if (nd > 1) {
			*p++ = '.';
			for (int i = 1; i < nd; i++)
				*p++ = d[i];
		}
		*p++ = 'e';
		*p++ = e < 0 ? '-' : '+';
		int ae = e < 0 ? -e : e;
		if (ae >= 100) {
			*p++ = (char)('0' + ae / 100);
			ae %= 100;
		}
		*p++ = (char)('0' + ae / 10);
		*p++ = (char)('0' + ae % 10);
	}
	*p = '\0';
	return (int)(p - buf);
}
#endif

int numfmt_g(char *buf, double x, int sig)
{
	if (!isfinite(x)) {
		buf[0] = '\0';
		return 0;
	}
	if (x == 0.0) {                         /* no "-0" */
		buf[0] = '0';
		buf[1] = '\0';
		return 1;
	}
	if (sig < 1)
		sig = 1;
	if (sig > 17)
		sig = 17;
#ifdef NUMFMT_FAST
	if (sig <= FAST_MAX_SIG) {
		uint64_t m;
		int e;
		if (fast_digits(fabs(x), sig, &m, &e))
			return layout_g(buf, x < 0, m, e, sig);
	}
#endif
	int n = snprintf(buf, NUMFMT_BUFSZ, "%.*g", sig, x);
	if (n == 2 && buf[0] == '-' && buf[1] == '0') {  /* -1e-300 at 9 digits is not 0 */
		buf[0] = '0';
		buf[1] = '\0';
		n = 1;
	}
	return n;
}

/*
 * The fewest digits p with strtod("%.{p}g") == x, by bisection: if p digits
 * read back, so do p + 1 (the p-digit decimal is also a (p+1)-digit one, and
 * the nearest (p+1)-digit decimal is no farther from x), so the property is
 * monotone in p and 17 always holds.  About 4 formats instead of up to 17.
 */
int numfmt_shortest(char *buf, double x)
{
	if (!isfinite(x))
		return snprintf(buf, NUMFMT_BUFSZ, "null");
	if (x == 0.0)
		return snprintf(buf, NUMFMT_BUFSZ, "0");
	int lo = 1, hi = 17;                    /* hi reads back; below lo nothing does */
	while (lo < hi) {
		int mid = (lo + hi) / 2;
		int n = snprintf(buf, NUMFMT_BUFSZ, "%.*g", mid, x);
		if (n > 0 && n < NUMFMT_BUFSZ && strtod(buf, NULL) == x)
			hi = mid;
		else
			lo = mid + 1;
	}
	int n = snprintf(buf, NUMFMT_BUFSZ, "%.*g", hi, x);
	/* %g writes a whole number with trailing zeros (50, 1200) as 5e+01,
	 * 1.2e+03: below 1e16 write its digits instead (exactly the same
	 * value, since such a double is a whole number) */
	const char *e = strchr(buf, 'e');
	if (e && e[1] == '+' && atoi(e + 2) < NUMFMT_WHOLE_EXP)
		n = snprintf(buf, NUMFMT_BUFSZ, "%.0f", x);
	return n;
}
