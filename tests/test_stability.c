/*
 * test_stability.c - doc/model.md section 9: the eigenvalue analysis of known
 * matrices (sorting, damping ratios, the lateral-yaw pair and its spin flag
 * of 9.3), and the chain-rule Jacobian against the central differences of
 * (9.1) on every output state of real runs (9.1's acceptance: 1e-4 of
 * max|J|).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "stability.h"

static void test_real_roots_pair_by_eigenvector(void **st)
{
	(void)st;
	/* diag: the vx direction is the first axis, so -1 is the speed mode. */
	const double J[9] = { -1, 0, 0, 0, -2, 0, 0, 0, -3 };
	stability_result r;
	assert_int_equal(stability_eigen(J, 0.5, &r), 0);
	assert_close(r.re[0], -1, 1e-12);
	assert_close(r.re[1], -2, 1e-12);
	assert_close(r.re[2], -3, 1e-12);
	assert_false(r.complex_pair);
	assert_int_equal(r.pair[0], 1);
	assert_int_equal(r.pair[1], 2);
	assert_close(r.zeta_pair, 5.0 / (2.0 * sqrt(6.0)), 1e-12);  /* over-damped, >= 1 */
	assert_false(r.spin);
	assert_close(r.zeta_min, 1.0, 1e-12);
	assert_close(r.max_re, -1, 1e-12);

	/* Speed mode in the middle of the sort order: still dropped. */
	const double K[9] = { -2, 0, 0, 0, -1, 0, 0, 0, -3 };
	assert_int_equal(stability_eigen(K, 0.5, &r), 0);
	assert_int_equal(r.pair[0], 0);   /* -1 (vy) */
	assert_int_equal(r.pair[1], 2);   /* -3 (r)  */
	assert_close(r.pair_re_max, -1, 1e-12);
}

static void test_complex_pair(void **st)
{
	(void)st;
	/* vx decoupled at -0.01; (vy, r) block with roots -5.5 +/- 2.7 j. */
	const double s = -5.5, w = 2.7;
	const double J[9] = { -0.01, 0, 0, 0, s, w, 0, -w, s };
	stability_result r;
	assert_int_equal(stability_eigen(J, 0.5, &r), 0);
	assert_close(r.re[0], -0.01, 1e-12);
	assert_close(r.im[0], 0, 0);
	assert_close(r.re[1], s, 1e-12);
	assert_close(r.im[1], w, 1e-12);    /* positive imaginary part first */
	assert_close(r.im[2], -w, 1e-12);
	assert_true(r.complex_pair);
	assert_close(r.zeta_pair, -s / hypot(s, w), 1e-12);
	assert_close(r.zeta[1], r.zeta_pair, 1e-15);
	assert_close(r.zeta[0], 1.0, 1e-12);
	assert_false(r.spin);
}

static void test_spin_flags(void **st)
{
	(void)st;
	stability_result r;
	/* One root of the pair in the right half plane: zeta_pair = -1, spin. */
	const double A[9] = { -0.01, 0, 0, 0, 0.3, 0, 0, 0, -4 };
	assert_int_equal(stability_eigen(A, 0.5, &r), 0);
	assert_close(r.zeta_pair, -1.0, 0);
	assert_true(r.spin);
	assert_close(r.zeta_min, -1.0, 1e-12);
	/* Stable, but within the spin margin (-0.3 > -0.5). */
	const double B[9] = { -0.01, 0, 0, 0, -0.3, 0, 0, 0, -4 };
	assert_int_equal(stability_eigen(B, 0.5, &r), 0);
	assert_true(r.spin);
	assert_true(r.zeta_pair > 1.0);
	/* A slightly positive speed mode alone: zeta_min -1, no spin. */
	const double C[9] = { 0.004, 0, 0, 0, -5, 2, 0, -2, -5 };
	assert_int_equal(stability_eigen(C, 0.5, &r), 0);
	assert_close(r.zeta_min, -1.0, 1e-12);
	assert_false(r.spin);
	assert_close(r.max_re, 0.004, 1e-12);
	/* A zero eigenvalue has no damping ratio; zeta_min ignores it. */
	const double D[9] = { 0, 0, 0, 0, -5, 2, 0, -2, -5 };
	assert_int_equal(stability_eigen(D, 0.5, &r), 0);
	assert_true(isnan(r.zeta[0]));
	assert_close(r.zeta_min, 5 / hypot(5, 2), 1e-12);
	/* A non-finite matrix: no eigenvalues, an error, no crash. */
	const double E[9] = { NAN, 0, 0, 0, -5, 2, 0, -2, -5 };
	assert_int_not_equal(stability_eigen(E, 0.5, &r), 0);
	assert_true(isnan(r.re[0]) && isnan(r.zeta_pair));
}

typedef struct {
	double worst;     /* max over samples of max|Ja - Jcd| / max|Jcd| */
	long n;
} jac_ctx;

static void compare_jacobians(void *ctx, const sim_sample *s, const sim *sm)
{
	jac_ctx *c = ctx;
	const absim_params *p = sim_params(sm);
	model_params mp = { .veh = p->vehicle, .tire = p->tire, .mu_road = s->mu_road,
	                    .V_eps_mps = p->solver.V_eps_mps };
	vehicle_input in;
	memset(&in, 0, sizeof in);
	in.delta_rad = s->delta_rad;
	vehicle_motion x = { s->vx_mps, s->vy_mps, s->r_radps, { 0, 0, 0, 0 } };
	double Fz[4], slip[4], xb[3] = { s->vx_mps, s->vy_mps, s->r_radps };
	double Ja[9], Jc[9];
	for (int k = 0; k < 4; k++) {
		Fz[k] = s->w[k].Fz_N;
		slip[k] = s->w[k].slip;
		x.omega_radps[k] = s->w[k].omega_radps;
	}
	vehicle_body_jacobian_slip_frozen(&mp, &in, xb, slip, Fz, Ja);
	stability_jacobian_cd(&mp, &in, &x, Fz, slip, JAC_FREEZE_SLIP, Jc);
	double mx = 0, d = 0;
	for (int i = 0; i < 9; i++) {
		mx = fmax(mx, fabs(Jc[i]));
		d = fmax(d, fabs(Ja[i] - Jc[i]));
	}
	c->worst = fmax(c->worst, d / mx);
	c->n++;
}

static void test_chain_rule_jacobian_matches_9_1(void **st)
{
	(void)st;
	const char *presets[] = { "fig3-4", "fig3-6-50kgf", "fig3-7-abs", "fig3-11b",
	                          "straight-mu09-abs" };
	for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
		jac_ctx c = { 0, 0 };
		test_run(presets[i], NULL, NULL, compare_jacobians, &c);
		print_message("%-18s %ld states, worst |J - J(9.1)| = %.2e max|J|\n", presets[i],
		              c.n, c.worst);
		assert_true(c.n > 100);
		assert_true(c.worst < 1e-4);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_real_roots_pair_by_eigenvector),
		cmocka_unit_test(test_complex_pair),
		cmocka_unit_test(test_spin_flags),
		cmocka_unit_test(test_chain_rule_jacobian_matches_9_1),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
