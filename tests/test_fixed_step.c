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

typedef struct {
	double t, ax;              /* the instant asked for, ax there */
} onset_ctx;

static void on_onset_sample(void *vctx, const sim_sample *s, const sim *sm)
{
	onset_ctx *c = vctx;
	(void)sm;
	if (fabs(s->t_s - c->t) < 1e-9)
		c->ax = s->ax_mps2;
}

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

/* A pedal step at onset (r13h's split-mu run, unladen, the adaptive ABS
 * and the path driver): both integrators' controllers read the full pedal
 * at the onset tick itself, and the hand-wheel correction, which the run's
 * valve pattern decides, agrees within 5 % (compare-metrics' tolerance with
 * ABS).  When IDA's controller read the pedal a tick late the two differed
 * fourfold (120 against 451 deg); with one fixed-point step at every RK4
 * stage fixed_step's was 426 deg. */
static void test_pedal_step_onset(void **state)
{
	static const char *const run[] = {
		"abs.mode=adaptive", "maneuver.radius_m=0", "maneuver.brake_start_s=0.5",
		"vehicle.mass_kg=1000", "vehicle.yaw_inertia_kgm2=1251.5384615384614",
		"maneuver.pedal_kgf=100", "maneuver.pedal_tau_s=0", "road.mu_left=0.8",
		"road.mu_right=0.3", "road.split=line", "driver.mode=path", NULL
	};
	const char *ref[16], *nw[16];
	summary_values a, b;
	size_t n = 0;
	(void)state;
	for (; run[n]; n++)
		ref[n] = nw[n] = run[n];
	ref[n] = NULL;
	nw[n] = "solver.wheel=fixed_step";
	nw[n + 1] = NULL;
	test_run("default", ref, &a, NULL, NULL);
	test_run("default", nw, &b, NULL, NULL);
	print_message("hand wheel in 2 s: IDA %.1f deg, fixed_step %.1f deg\n",
	              a.hw_correction_2s_deg, b.hw_correction_2s_deg);
	assert_true(a.hw_correction_2s_deg > 120.0);   /* the R13-H limit: failed */
	assert_rel(b.hw_correction_2s_deg, a.hw_correction_2s_deg, 0.05);
	assert_rel(b.stopping_distance_m, a.stopping_distance_m, 0.05);
}

/* The brake torque's corner at the push-out pressure (6.7) ends a step: a
 * full pedal step on a straight stop, where the modulator's 100 MPa/s ramp
 * passes Po 0.5 ms (front) and 1 ms (rear) after onset, inside the first
 * 5 ms step.  Stepped across, RK4 dropped to second order there: ax at
 * the first output after onset 2.3 % from IDA's at rtol 1e-9, now 0.12 %. */
static void test_pushout_corner(void **state)
{
	const char *ref[] = { "maneuver.radius_m=0", "maneuver.brake_start_s=0.5",
	                      "maneuver.pedal_kgf=100", "maneuver.pedal_tau_s=0",
	                      "abs.mode=fixed", "solver.dt_out_s=0.005", "solver.rtol=1e-9",
	                      "solver.atol=1e-11", NULL };
	const char *nw[] = { "maneuver.radius_m=0", "maneuver.brake_start_s=0.5",
	                     "maneuver.pedal_kgf=100", "maneuver.pedal_tau_s=0",
	                     "abs.mode=fixed", "solver.dt_out_s=0.005",
	                     "solver.wheel=fixed_step", NULL };
	onset_ctx a = { 0.505, NAN }, b = { 0.505, NAN };
	(void)state;
	test_run("default", ref, NULL, on_onset_sample, &a);
	test_run("default", nw, NULL, on_onset_sample, &b);
	assert_false(isnan(a.ax));
	assert_true(a.ax < -0.05);
	assert_rel(b.ax, a.ax, 5e-3);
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
		cmocka_unit_test(test_pedal_step_onset),
		cmocka_unit_test(test_pushout_corner),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
