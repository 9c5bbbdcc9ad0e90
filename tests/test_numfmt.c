/*
 * test_numfmt.c - numfmt_g must write exactly the bytes of snprintf
 * "%.*g" in the C locale (its fast path included), "0" for both zeros and
 * "" for NaN and infinities; numfmt_shortest must read back exactly.
 * Values: random bit patterns over the whole double range, random values of
 * the magnitudes a run writes, exact decimal ties at the rounding digit and
 * their neighbours, carries to the next power of ten, powers of ten,
 * subnormals and the limits, each with both signs.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "numfmt.h"
#include "testutil.h"

static uint64_t rng_state = 0x9e3779b97f4a7c15u;

static uint64_t rng(void)
{
	uint64_t x = rng_state;             /* xorshift64* */
	x ^= x >> 12;
	x ^= x << 25;
	x ^= x >> 27;
	rng_state = x;
	return x * 0x2545f4914f6cdd1du;
}

static double from_bits(uint64_t b)
{
	double x;
	memcpy(&x, &b, sizeof x);
	return x;
}

static long checked;

/* Both signs of x at sig digits against snprintf. */
static void check_sig(double x, int sig)
{
	for (int sgn = 0; sgn < 2; sgn++, x = -x) {
		char got[NUMFMT_BUFSZ], want[NUMFMT_BUFSZ];
		memset(got, 'X', sizeof got);
		int n = numfmt_g(got, x, sig);
		if (!isfinite(x))
			want[0] = '\0';
		else if (x == 0.0)
			strcpy(want, "0");
		else
			snprintf(want, sizeof want, "%.*g", sig, x);
		if (strcmp(got, want) != 0 || n != (int)strlen(want)) {
			print_error("numfmt_g(%a, %d) = \"%s\" (%d), snprintf \"%s\"\n", x, sig, got,
			            n, want);
			fail();
		}
		checked++;
	}
}

static void check(double x)
{
	check_sig(x, NUMFMT_CSV_SIG);
}

static void test_special(void **state)
{
	(void)state;
	char b[NUMFMT_BUFSZ];
	assert_int_equal(numfmt_g(b, 0.0, 9), 1);
	assert_string_equal(b, "0");
	assert_int_equal(numfmt_g(b, -0.0, 9), 1);
	assert_string_equal(b, "0");
	assert_int_equal(numfmt_g(b, NAN, 9), 0);
	assert_string_equal(b, "");
	assert_int_equal(numfmt_g(b, -INFINITY, 9), 0);
	assert_string_equal(b, "");
	numfmt_g(b, 0.1, 9);
	assert_string_equal(b, "0.1");
	numfmt_g(b, -1234567.125, 9);           /* an exact tie: half to even */
	assert_string_equal(b, "-1234567.12");
	numfmt_g(b, 1234567.375, 9);
	assert_string_equal(b, "1234567.38");
	numfmt_g(b, 999999999.5, 9);            /* the carry to 1e9 */
	assert_string_equal(b, "1e+09");
	numfmt_g(b, 0.0001, 9);
	assert_string_equal(b, "0.0001");
	numfmt_g(b, 0.00001, 9);
	assert_string_equal(b, "1e-05");
	numfmt_g(b, 123456789.0, 9);
	assert_string_equal(b, "123456789");
	numfmt_g(b, 1234567890.0, 9);
	assert_string_equal(b, "1.23456789e+09");
	numfmt_g(b, DBL_TRUE_MIN, 9);
	assert_string_equal(b, "4.94065646e-324");
}

static void test_random_bits(void **state)
{
	(void)state;
	for (int i = 0; i < 100000; i++)
		check(from_bits(rng()));
	/* Other precisions through the same path. */
	for (int sig = 1; sig <= 17; sig++)
		for (int i = 0; i < 4000; i++)
			check_sig(from_bits(rng()), sig);
}

static void test_run_magnitudes(void **state)
{
	(void)state;
	/* Log-uniform over 1e-12 .. 1e12, and short decimals (0.005 steps of
	 * time, 1e-3 multiples) as a run writes them. */
	for (int i = 0; i < 100000; i++) {
		double u = (double)(rng() >> 11) * 0x1p-53;
		check(pow(10.0, -12.0 + 24.0 * u));
	}
	for (int i = 0; i < 20000; i++) {
		check(0.005 * i);
		check(i * 1e-3);
		check(i / 7.0);
		check((double)i);
	}
}

static void test_ties(void **state)
{
	(void)state;
	/* Exact binary values whose 10th significant digit is the last, a 5:
	 * N + 1/2 (9-digit N), N + 1/4 (8-digit N, ..25), N + 1/8 (..125), and
	 * 10-digit integers ending in 5, scaled by powers of two (still exact
	 * ties only when the decimal expansion ends there, else near-ties),
	 * each with its two neighbours. */
	for (int i = 0; i < 20000; i++) {
		double n9 = 1e8 + (double)(rng() % 900000000u);
		double n8 = 1e7 + (double)(rng() % 90000000u);
		double n7 = 1e6 + (double)(rng() % 9000000u);
		double n10 = (1e9 + (double)(rng() % 900000000u)) * 10.0 + 5.0;
		const double v[] = { n9 + 0.5, n8 + 0.25, n7 + 0.125, n10, n10 * 4, n10 * 0x1p-20,
		                     n9 + 0.5 + 1e-7 };
		for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
			check(v[k]);
			check(nextafter(v[k], 0.0));
			check(nextafter(v[k], INFINITY));
		}
	}
	/* Ties at other precisions: x.5 at sig = digits of x + 1. */
	for (int sig = 1; sig <= 12; sig++)
		for (int i = 0; i < 2000; i++) {
			double p = pow(10.0, sig - 1);
			double n = p + (double)(rng() % (uint64_t)(9 * p));
			check_sig(n + 0.5, sig);
			check_sig(nextafter(n + 0.5, 0.0), sig);
			check_sig(nextafter(n + 0.5, INFINITY), sig);
		}
}

static void test_powers_and_limits(void **state)
{
	(void)state;
	for (int e = -324; e <= 308; e++) {
		double p = pow(10.0, e);
		check(p);
		check(nextafter(p, 0.0));
		check(nextafter(p, INFINITY));
		/* Just below the carry: 9.99999999(5) x 10^e. */
		check(9.999999995 * p);
		check(nextafter(9.999999995 * p, 0.0));
		check(9.9999999949999 * p);
	}
	for (int e = -1074; e <= 1023; e++)
		check(ldexp(1.0, e));
	for (int i = 0; i < 20000; i++)         /* subnormals */
		check(from_bits(rng() & 0x000fffffffffffffu));
	check(DBL_MIN);
	check(DBL_MAX);
	check(DBL_TRUE_MIN);
	check(nextafter(DBL_MIN, 0.0));
	check(INFINITY);
	check(NAN);
}

/* The first p of 1..17 that reads back: what numfmt_shortest must find. */
static int shortest_linear(char *buf, double x)
{
	for (int p = 1; p <= 17; p++) {
		int n = snprintf(buf, NUMFMT_BUFSZ, "%.*g", p, x);
		if (strtod(buf, NULL) == x) {
			const char *e = strchr(buf, 'e');
			if (e && e[1] == '+' && atoi(e + 2) < 16)   /* a whole number */
				n = snprintf(buf, NUMFMT_BUFSZ, "%.0f", x);
			return n;
		}
	}
	return -1;
}

static void check_shortest(double x)
{
	char b[NUMFMT_BUFSZ], want[NUMFMT_BUFSZ];
	int n = numfmt_shortest(b, x);
	int nw = shortest_linear(want, x);
	if (strcmp(b, want) != 0 || n != nw || strtod(b, NULL) != x) {
		print_error("numfmt_shortest(%a) = \"%s\", the fewest digits give \"%s\"\n", x, b,
		            want);
		fail();
	}
}

static void test_shortest(void **state)
{
	(void)state;
	char b[NUMFMT_BUFSZ];
	for (int i = 0; i < 20000; i++) {
		double x = from_bits(rng());
		if (!isfinite(x) || x == 0.0)
			continue;
		check_shortest(x);
	}
	for (int i = 1; i < 20000; i++) {       /* short decimals, their neighbours */
		check_shortest(i * 1e-3);
		check_shortest(nextafter(i * 1e-3, 0.0));
		check_shortest(0.005 * i);
	}
	check_shortest(DBL_TRUE_MIN);
	check_shortest(DBL_MAX);
	check_shortest(-0.1);
	numfmt_shortest(b, 0.1);
	assert_string_equal(b, "0.1");
	numfmt_shortest(b, NAN);
	assert_string_equal(b, "null");
	numfmt_shortest(b, 50.0);               /* not 5e+01 */
	assert_string_equal(b, "50");
	numfmt_shortest(b, -1200.0);
	assert_string_equal(b, "-1200");
	numfmt_shortest(b, 1e15);
	assert_string_equal(b, "1000000000000000");
	numfmt_shortest(b, 1e16);
	assert_string_equal(b, "1e+16");
	numfmt_shortest(b, 1e-5);
	assert_string_equal(b, "1e-05");
}

static int report(void **state)
{
	(void)state;
	printf("test_numfmt: %ld values compared with snprintf\n", checked);
	return 0;
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_special),
		cmocka_unit_test(test_random_bits),
		cmocka_unit_test(test_run_magnitudes),
		cmocka_unit_test(test_ties),
		cmocka_unit_test(test_powers_and_limits),
		cmocka_unit_test(test_shortest),
	};
	return cmocka_run_group_tests(tests, NULL, report);
}
