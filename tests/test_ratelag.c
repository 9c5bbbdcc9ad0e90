/*
 * test_ratelag.c - the rate-limited first-order lag in closed form
 * (src/ratelag.c) against a fine RK4 integration of the same law,
 * dP/dtau = clamp((g(tau) - P)/T, -dn, up), with g the quadratic through
 * the given three values: on the modulator's cases (a dump ramp that ends
 * in the lag, a build that reaches the line, a hold that follows a falling
 * line down), a moving target that leaves the lag for a limit, and the
 * line lag without limits at a lag far shorter than the step.
 */
#include <math.h>

#include "testutil.h"
#include "ratelag.h"

typedef struct {
	double T, up, dn, g0, gm, g1, h, P0;
} lag_case;

static double clampd(double x, double lo, double hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

static double g_of(const lag_case *c, double t)
{
	double x = t / c->h;
	return c->g0 + (-3.0 * c->g0 + 4.0 * c->gm - c->g1) * x +
	       (2.0 * c->g0 - 4.0 * c->gm + 2.0 * c->g1) * x * x;
}

static double rate(const lag_case *c, double t, double P)
{
	return clampd((g_of(c, t) - P) / c->T, -c->dn, c->up);
}

/* P at tau by RK4 on n steps: second order across the rate's corners,
 * so n = 2e5 leaves errors far under the tolerance below. */
static double reference(const lag_case *c, double tau, int n)
{
	double P = c->P0, dt = tau / n;
	for (int i = 0; i < n; i++) {
		double t = i * dt;
		double k1 = rate(c, t, P), k2 = rate(c, t + dt / 2, P + dt / 2 * k1);
		double k3 = rate(c, t + dt / 2, P + dt / 2 * k2), k4 = rate(c, t + dt, P + dt * k3);
		P += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
	}
	return P;
}

static void check_case(const lag_case *c, int min_pieces)
{
	ratelag r;
	ratelag_solve(&r, c->T, c->up, c->dn, c->g0, c->gm, c->g1, c->h, c->P0);
	assert_true(r.n >= min_pieces);
	assert_true(ratelag_at(&r, 0.0) == c->P0);
	for (int i = 1; i <= 8; i++) {
		double tau = c->h * i / 8.0;
		double want = reference(c, tau, 200000), got = ratelag_at(&r, tau);
		/* 1e-3 Pa on MPa-sized pressures: the closed form to rounding */
		assert_close(got, want, 1e-3);
	}
}

/* The modulator's laws at 5 ms (tau_h 10 ms, R_fast 100, R_dump 80 MPa/s). */
static void test_modulator_cases(void **state)
{
	const lag_case dump = { 0.01, 0.0, 80e6, 0.0, 0.0, 0.0, 0.005, 0.9e6 };
	const lag_case build = { 0.01, 100e6, INFINITY, 5.0e6, 5.1e6, 5.2e6, 0.005, 3.8e6 };
	const lag_case hold_fall = { 0.01, 0.0, INFINITY, 3.0e6, 2.6e6, 2.2e6, 0.005, 3.0e6 };
	const lag_case hold_above = { 0.01, 0.0, INFINITY, 6.0e6, 6.2e6, 6.3e6, 0.005, 3.0e6 };
	(void)state;
	check_case(&dump, 2);        /* ramp at -80 MPa/s, then the lag to 0 */
	check_case(&build, 2);       /* ramp at 100 MPa/s, then the lag      */
	check_case(&hold_fall, 1);   /* follows the falling line             */
	check_case(&hold_above, 1);  /* held                                 */
	ratelag r;
	ratelag_solve(&r, hold_above.T, 0.0, INFINITY, 6.0e6, 6.2e6, 6.3e6, 0.005, 3.0e6);
	assert_true(ratelag_at(&r, 0.005) == 3.0e6);
}

/* A target that rises faster than the slow rate (15 MPa/s): the lag
 * leaves for the limit inside the step. */
static void test_lag_to_limit(void **state)
{
	const lag_case c = { 0.01, 15e6, INFINITY, 2.0e6, 2.2e6, 2.45e6, 0.005, 1.99e6 };
	ratelag r;
	(void)state;
	ratelag_solve(&r, c.T, c.up, c.dn, c.g0, c.gm, c.g1, c.h, c.P0);
	assert_int_equal(r.limit[0], 0);
	assert_true(r.n >= 2);
	assert_int_equal(r.limit[1], 1);
	check_case(&c, 2);
}

/* No limits and a lag of 1 us against a 5 ms step: P follows the target
 * to within T times its slope, exactly. */
static void test_short_lag(void **state)
{
	const lag_case c = { 1e-6, INFINITY, INFINITY, 1.0e6, 1.5e6, 2.0e6, 0.005, 0.0 };
	ratelag r;
	(void)state;
	ratelag_solve(&r, c.T, c.up, c.dn, c.g0, c.gm, c.g1, c.h, c.P0);
	assert_int_equal(r.n, 1);
	/* slope 2e8 Pa/s: the particular solution lags the line by T * slope */
	assert_close(ratelag_at(&r, 0.005), 2.0e6 - 1e-6 * 2e8, 1e-6);
	assert_close(ratelag_at(&r, 0.0025), 1.5e6 - 1e-6 * 2e8, 1e-6);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_modulator_cases),
		cmocka_unit_test(test_lag_to_limit),
		cmocka_unit_test(test_short_lag),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
