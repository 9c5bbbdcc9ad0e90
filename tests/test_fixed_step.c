/*
 * test_fixed_step.c - the fixed_step wheel integrator (src/sim_fixed.c)
 * against IDA: a fixed subset of make bench-agreement within the
 * tolerances of bench/compare-metrics (doc/model.md 12.4: 1 % / 5 % on the
 * stop, 0.02 / 0.08 on the yaw-rate ratio, 0.1 / 0.2 m on the path
 * deviation, 0.02 s on lock times, without / with ABS) of IDA at rtol
 * 1e-9; the halving rule; its own trim against IDA's; a locked wheel held
 * at exactly zero.  Snapshots: tests/test_snapshot.c.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"
#include "sim.h"

/* Equal NaN-ness; close where defined. */
static void close_or_nan(double got, double want, double tol)
{
	assert_int_equal(isnan(got), isnan(want));
	if (!isnan(want))
		assert_close(got, want, tol);
}

static void check_close_runs(const char *preset, const char *const *extra_ref,
                             const char *const *extra_new)
{
	summary_values a, b;
	absim_params p;
	const char *ref[8] = { "solver.rtol=1e-9" }, *nw[8] = { "solver.wheel=fixed_step" };
	size_t i;

	for (i = 0; extra_ref && extra_ref[i]; i++)
		ref[1 + i] = extra_ref[i];
	ref[1 + i] = NULL;
	for (i = 0; extra_new && extra_new[i]; i++)
		nw[1 + i] = extra_new[i];
	nw[1 + i] = NULL;
	test_load(preset, ref, &p);
	int abs_on = p.abs.mode != ABS_OFF;
	double rel = abs_on ? 0.05 : 0.01, yaw = abs_on ? 0.08 : 0.02;
	double path = abs_on ? 0.2 : 0.1;
	test_run(preset, ref, &a, NULL, NULL);
	test_run(preset, nw, &b, NULL, NULL);
	assert_int_equal(a.stopped, b.stopped);
	assert_rel(b.stop_time_s, a.stop_time_s, rel);
	assert_rel(b.stopping_distance_m, a.stopping_distance_m, rel);
	assert_rel(b.mean_decel_mps2, a.mean_decel_mps2, rel);
	close_or_nan(b.yaw_rate_ratio_1s, a.yaw_rate_ratio_1s, yaw);
	close_or_nan(b.path_deviation_1s_m, a.path_deviation_1s_m, path);
	close_or_nan(b.path_deviation_m, a.path_deviation_m, path);
	for (int k = 0; k < 4; k++) {
		assert_int_equal(isnan(a.lock_time_s[k]), isnan(b.lock_time_s[k]));
		if (!isnan(a.lock_time_s[k]))
			assert_close(b.lock_time_s[k], a.lock_time_s[k], 0.02);
	}
}

/* A turn with locking fronts, ABS on the wet turn, the adaptive ABS, a
 * split road with the path driver, a friction jump. */
static void test_agreement_subset(void **state)
{
	static const char *const presets[] = {
		"fig3-4", "fig3-4-abs", "fig3-7-adaptive", "split-mu-abs", "mu-jump-high-low-abs"
	};
	(void)state;
	for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++)
		check_close_runs(presets[i], NULL, NULL);
}

/* Halving h_fixed_s moves no metric by more than the tolerance. */
static void test_halving_rule(void **state)
{
	const char *const ref[] = { "solver.wheel=fixed_step", NULL };
	const char *const half[] = { "solver.wheel=fixed_step", "solver.h_fixed_s=0.0025", NULL };
	summary_values a, b;
	(void)state;
	test_run("fig3-7-abs", ref, &a, NULL, NULL);
	test_run("fig3-7-abs", half, &b, NULL, NULL);
	assert_rel(b.stopping_distance_m, a.stopping_distance_m, 0.05);
	assert_rel(b.stop_time_s, a.stop_time_s, 0.05);
	assert_close(b.path_deviation_m, a.path_deviation_m, 0.2);
}

/* The trim with fixed_step itself agrees with IDA's within 1e-4 deg. */
static void test_own_trim(void **state)
{
	static const char *const presets[] = { "fig3-7", "fig3-9" };
	const char *const fx[] = { "solver.wheel=fixed_step", NULL };
	char err[512];
	(void)state;
	for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
		absim_params p, q;
		test_load(presets[i], NULL, &p);
		test_load(presets[i], fx, &q);
		sim *a = sim_new(&p, err, sizeof err), *b = sim_new(&q, err, sizeof err);
		assert_non_null(a);
		assert_non_null(b);
		assert_close(sim_steer_trimmed_deg(b), sim_steer_trimmed_deg(a), 1e-4);
		assert_true(fabs(sim_steer_trimmed_deg(a)) > 1.0);
		sim_free(a);
		sim_free(b);
	}
}

typedef struct {
	int locked_seen, crept;
} lock_ctx;

static void on_sample(void *vctx, const sim_sample *s, const sim *sm)
{
	lock_ctx *c = vctx;
	(void)sm;
	for (int k = 0; k < 2; k++)
		if (!isnan(s->w[k].t_lock_s) && s->t_s > s->w[k].t_lock_s + 0.05 &&
		    s->V_mps > 3.0) {
			c->locked_seen = 1;
			c->crept |= s->w[k].omega_radps != 0.0;
		}
}

/* fig3-2's front wheels lock: held at exactly omega = 0 (IDA's
 * regularised torque lets them creep near omega_eps). */
static void test_locked_wheel_state(void **state)
{
	const char *const fx[] = { "solver.wheel=fixed_step", NULL };
	lock_ctx c = { 0 };
	(void)state;
	test_run("fig3-2", fx, NULL, on_sample, &c);
	assert_true(c.locked_seen);
	assert_false(c.crept);
}

/* Short line lags (brake.line_lag_s, no ABS): the wheel pressure is a
 * state with the eigenvalue -1/tau, up to -1e6 1/s here, which RK4 at
 * 5 ms could not step (|h lambda| = 5000); fixed_step solves it in closed
 * form and agrees with IDA's. */
static void test_pressure_lag_exact(void **state)
{
	static const char *const lags[] = { "brake.line_lag_s=1e-4", "brake.line_lag_s=1e-6",
	                                    "brake.line_lag_s=0.05" };
	(void)state;
	for (size_t i = 0; i < sizeof lags / sizeof lags[0]; i++) {
		const char *lag[] = { lags[i], NULL };
		check_close_runs("fig3-2", lag, lag);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_agreement_subset),
		cmocka_unit_test(test_halving_rule),
		cmocka_unit_test(test_own_trim),
		cmocka_unit_test(test_locked_wheel_state),
		cmocka_unit_test(test_pressure_lag_exact),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
