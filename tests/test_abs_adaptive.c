/*
 * test_abs_adaptive.c - the adaptive ABS mode, EBD and the toothed-wheel
 * sensor (man absim(1) ADAPTIVE ABS):
 *   - no wheel lock while the ABS is active on every bundled preset run
 *     with abs.mode = adaptive (EBD on and off, both references), and on
 *     the roads of absim test r13h (uniform, mu jumps, split mu with the
 *     path driver; full pedal at 50 and 120 km/h);
 *   - on dry roads the true slip stays below 0.3 after each wheel's first
 *     cycle while the ABS is active (car above V_min + 1 m/s);
 *   - adaptive against fixed on the straight dry stop: decel ratio higher by
 *     at least 0.08;
 *   - EBD with the ABS off changes nothing (samples bitwise equal to the
 *     valve law); with the ABS on dry the rear pressure exceeds the valve's
 *     output while the mean rear slip stays below the mean front slip;
 *   - the ECU's pressure estimate follows the simulated wheel pressure;
 *   - the ingredients can be switched off, and each costs deceleration;
 *   - the toothed-wheel sensor: steady speed read to rounding, a stopped
 *     wheel read as falling like one pitch over the time since its last
 *     edge, and an adaptive run with 48 teeth that does not lock.
 * Behaviour tests with margins; the exact figures live in make bench-abs.
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "abs.h"
#include "brake.h"
#include "sim.h"
#include "summary.h"

typedef struct {
	double V_min;
	double max_slip_after[4];   /* true slip after the first cycle, active */
	int locked_active[4];
	double rear_over_valve;     /* largest Pw_rear - valve-law Plr, Pa       */
	double slip_f_sum, slip_r_sum;
	int n_slip;
	double max_est_err;         /* |P_est - Pw| after brake onset, Pa       */
	const brake_params *b;
	int abs_off;
} obs;

static void observe(void *ctx, const sim_sample *s, const sim *sm)
{
	obs *o = ctx;
	(void)sm;

	if (!s->braking)
		return;
	for (int k = 0; k < 4; k++) {
		const sim_wheel_sample *w = &s->w[k];
		int active = s->V_mps > o->V_min + 1.0;

		if (active && w->omega_radps <= 0.1)
			o->locked_active[k] = 1;
		if (active && w->abs_cycles > 0 && w->slip > o->max_slip_after[k])
			o->max_slip_after[k] = w->slip;
		if (!isnan(w->p_est_Pa) && fabs(w->p_est_Pa - w->p_Pa) > o->max_est_err)
			o->max_est_err = fabs(w->p_est_Pa - w->p_Pa);
	}
	if (o->b && s->V_mps > o->V_min + 1.0) {
		brake_line bl;
		brake_chain(o->b, s->pedal_N, &bl);
		for (int k = 2; k < 4; k++)
			if (s->w[k].p_Pa - bl.Plr_Pa > o->rear_over_valve)
				o->rear_over_valve = s->w[k].p_Pa - bl.Plr_Pa;
		o->slip_f_sum += 0.5 * (s->w[0].slip + s->w[1].slip);
		o->slip_r_sum += 0.5 * (s->w[2].slip + s->w[3].slip);
		o->n_slip++;
	}
}

static void run_obs(const char *preset, const char *const *sets, summary_values *v, obs *o)
{
	absim_params p;

	test_load(preset, sets, &p);
	memset(o, 0, sizeof *o);
	o->V_min = p.abs.V_min_mps;
	o->b = &p.brake;
	sim_status st = test_run_params(&p, v, observe, o);
	assert_true(st == SIM_STOPPED || st == SIM_END);
	o->b = NULL;
}

/* ---- no lock while active, every preset ---------------------------------- */

static void test_no_lock_every_preset(void **state)
{
	(void)state;
	DIR *d = opendir(TEST_PRESET_DIR);
	struct dirent *e;
	int n = 0;
	static const char *const variants[][4] = {
		{ "abs.mode=adaptive", "brake.proportioning=ebd", NULL, NULL },
		{ "abs.mode=adaptive", "brake.proportioning=valve", NULL, NULL },
		{ "abs.mode=adaptive", "brake.proportioning=ebd", "abs.reference=estimated", NULL },
	};

	assert_non_null(d);
	while ((e = readdir(d)) != NULL) {
		size_t len = strlen(e->d_name);
		char name[256];

		if (len < 5 || len >= sizeof name || strcmp(e->d_name + len - 4, ".ini") != 0)
			continue;
		snprintf(name, sizeof name, "%.*s", (int)(len - 4), e->d_name);
		for (size_t i = 0; i < sizeof variants / sizeof variants[0]; i++) {
			summary_values v;
			obs o;

			run_obs(name, variants[i], &v, &o);
			for (int k = 0; k < 4; k++) {
				if (o.locked_active[k] || !isnan(v.lock_time_s[k]))
					fprintf(stderr, "%s %s %s: wheel %d locked while active\n",
					        name, variants[i][1],
					        variants[i][2] ? variants[i][2] : "", k);
				assert_false(o.locked_active[k]);
				assert_true(isnan(v.lock_time_s[k]));
			}
		}
		n++;
	}
	closedir(d);
	assert_true(n >= 15);
}

/* ---- no lock on the r13h roads (absim test r13h's runs) ------------------ */

static void test_no_lock_r13h_roads(void **state)
{
	(void)state;
	static const char *const roads[][4] = {
		{ "road.mu=0.8", NULL, NULL, NULL },
		{ "road.mu=0.3", NULL, NULL, NULL },
		{ "road.mu=0.8", "road.segments=6.5:0.3", "road.segments_from=brake", NULL },
		{ "road.mu=0.3", "road.segments=15.3:0.8", "road.segments_from=brake", NULL },
		{ "road.mu=0.8", "road.mu_left=0.8", "road.mu_right=0.3", "driver.mode=path" },
	};
	static const char *const speeds[] = { "maneuver.speed_kph=50", "maneuver.speed_kph=120" };
	static const char *const refs[] = { "abs.reference=true", "abs.reference=estimated" };

	for (size_t i = 0; i < sizeof roads / sizeof roads[0]; i++)
		for (size_t j = 0; j < 2; j++)
			for (size_t r = 0; r < 2; r++) {
				const char *sets[16];
				int n = 0;
				/* split mu at 50 km/h only, as r13h check 5 (at 120 km/h
				 * the path driver loses every mode, fixed included) */
				if (i == 4 && j == 1)
					continue;
				sets[n++] = "abs.mode=adaptive";
				sets[n++] = "brake.proportioning=ebd";
				sets[n++] = refs[r];
				sets[n++] = "maneuver.pedal_kgf=100";
				sets[n++] = "maneuver.pedal_tau_s=0";
				sets[n++] = "maneuver.brake_start_s=0.5";
				sets[n++] = "maneuver.t_end_s=60";
				sets[n++] = speeds[j];
				for (int q = 0; q < 4 && roads[i][q]; q++)
					sets[n++] = roads[i][q];
				sets[n] = NULL;
				summary_values v;
				obs o;

				run_obs("straight-mu09-abs", sets, &v, &o);
				for (int k = 0; k < 4; k++) {
					if (o.locked_active[k])
						fprintf(stderr, "r13h road %zu at %s, %s: wheel %d locked\n",
						        i, speeds[j], refs[r], k);
					assert_false(o.locked_active[k]);
				}
			}
}

/* ---- slip on dry after the first cycle ---------------------------------- */

static void test_dry_slip_below_0p3(void **state)
{
	(void)state;
	static const char *const presets[] = { "straight-mu09-abs", "fig3-9-abs" };
	static const char *const refs[] = { "abs.reference=true", "abs.reference=estimated" };

	for (size_t i = 0; i < 2; i++)
		for (size_t j = 0; j < 2; j++) {
			const char *sets[] = { "abs.mode=adaptive", "brake.proportioning=ebd", refs[j], NULL };
			summary_values v;
			obs o;

			run_obs(presets[i], sets, &v, &o);
			for (int k = 0; k < 4; k++) {
				if (o.max_slip_after[k] >= 0.3)
					fprintf(stderr, "%s %s wheel %d: slip %.3f\n", presets[i], refs[j],
					        k, o.max_slip_after[k]);
				assert_true(o.max_slip_after[k] < 0.3);
				assert_true(v.abs_cycles[k] > 0 || k >= 2);
			}
		}
}

/* ---- adaptive against fixed on the dry straight stop --------------------- */

static void test_adaptive_beats_fixed_dry(void **state)
{
	(void)state;
	summary_values fx, ad;

	assert_int_equal(test_run("straight-mu09-abs", NULL, &fx, NULL, NULL), SIM_STOPPED);
	assert_int_equal(test_run("straight-mu09-adaptive", NULL, &ad, NULL, NULL), SIM_STOPPED);
	fprintf(stderr, "decel ratio fixed %.3f adaptive %.3f\n", fx.decel_ratio, ad.decel_ratio);
	assert_true(ad.decel_ratio >= fx.decel_ratio + 0.08);
	assert_true(ad.decel_ratio >= 0.90);
	for (int k = 0; k < 2; k++) {
		/* production cycle rates, 4-12 Hz */
		assert_true(ad.abs_cycle_rate_hz[k] >= 4.0 && ad.abs_cycle_rate_hz[k] <= 12.0);
	}
}

/* ---- EBD ------------------------------------------------------------------- */

typedef struct {
	sim_sample s[2000];
	int n;
} trace;

static void keep(void *ctx, const sim_sample *s, const sim *sm)
{
	trace *t = ctx;
	(void)sm;
	if (t->n < 2000)
		t->s[t->n++] = *s;
}

static void test_ebd_without_abs_changes_nothing(void **state)
{
	(void)state;
	static trace a, b;
	const char *sv[] = { "abs.mode=off", "brake.proportioning=valve", NULL };
	const char *se[] = { "abs.mode=off", "brake.proportioning=ebd", NULL };

	a.n = b.n = 0;
	test_run("fig3-6-50kgf", sv, NULL, keep, &a);
	test_run("fig3-6-50kgf", se, NULL, keep, &b);
	assert_int_equal(a.n, b.n);
	assert_true(a.n > 100);
	for (int i = 0; i < a.n; i++)
		for (int k = 0; k < 4; k++) {
			assert_true(a.s[i].w[k].p_Pa == b.s[i].w[k].p_Pa);
			assert_true(a.s[i].w[k].omega_radps == b.s[i].w[k].omega_radps);
		}
}

static void test_ebd_with_abs_dry(void **state)
{
	(void)state;
	static const char *const modes[] = { "abs.mode=fixed", "abs.mode=adaptive" };

	for (size_t i = 0; i < 2; i++) {
		const char *sets[] = { modes[i], "brake.proportioning=ebd", NULL };
		summary_values v;
		obs o;

		run_obs("straight-mu09-abs", sets, &v, &o);
		double sf = o.slip_f_sum / o.n_slip, sr = o.slip_r_sum / o.n_slip;
		fprintf(stderr, "%s EBD: rear above the valve by %.2f MPa, mean slip front "
		        "%.3f rear %.3f\n", modes[i], o.rear_over_valve / 1e6, sf, sr);
		assert_true(o.rear_over_valve > 1e6);   /* well past the valve's output */
		assert_true(sr < sf);
	}
}

/* ---- the ECU's own pressure model ---------------------------------------- */

static void test_pressure_estimate_tracks(void **state)
{
	(void)state;
	const char *sets[] = { "abs.mode=adaptive", "brake.proportioning=ebd", NULL };
	summary_values v;
	obs o;

	run_obs("straight-mu03-abs", sets, &v, &o);
	fprintf(stderr, "largest |P_est - Pw| %.3f MPa\n", o.max_est_err / 1e6);
	/* the model has the plant's law but sees the line pressure one tick
	 * late: a few tenths of a MPa at most */
	assert_true(o.max_est_err < 0.5e6);
	assert_true(o.max_est_err > 0.0);      /* it is an estimate, not a copy */
}

/* ---- ingredients ---------------------------------------------------------- */

static void test_ingredients_switchable(void **state)
{
	(void)state;
	static const char *const off[] = {
		"brake.proportioning=valve", "abs.adaptive_memory=off", "abs.adaptive_adapt=off"
	};
	summary_values all;

	assert_int_equal(test_run("straight-mu09-adaptive", NULL, &all, NULL, NULL), SIM_STOPPED);
	for (size_t i = 0; i < 3; i++) {
		const char *sets[] = { off[i], NULL };
		summary_values v;

		assert_int_equal(test_run("straight-mu09-adaptive", sets, &v, NULL, NULL),
		                 SIM_STOPPED);
		fprintf(stderr, "without %s: decel ratio %.3f (all %.3f)\n", off[i],
		        v.decel_ratio, all.decel_ratio);
		assert_true(v.decel_ratio < all.decel_ratio - 0.01);
	}
}

/* ---- toothed-wheel sensor ------------------------------------------------- */

static void test_tooth_sensor(void **state)
{
	(void)state;
	abs_params p;
	abs_tooth_sensor ts;
	double w0[4] = { 40, 40, 40, 0 }, w[4], out[4];

	memset(&p, 0, sizeof p);
	p.wheel_teeth = 48;
	abs_tooth_init(&p, &ts, 0.0, w0);
	for (int j = 1; j <= 100; j++) {
		for (int k = 0; k < 4; k++)
			w[k] = w0[k];
		abs_tooth_sample(&p, &ts, 0.005 * j, w, out);
	}
	/* steady speed: the time between edges gives it back to rounding */
	for (int k = 0; k < 3; k++)
		assert_close(out[k], 40.0, 1e-9);
	/* a wheel that never turns reads at most one pitch over the elapsed time */
	assert_true(out[3] <= 2.0 * M_PI / 48 / 0.5 + 1e-12);
	/* the wheel stops: the reading falls as dphi / (t - t_edge) */
	double prev = out[0];
	for (int j = 101; j <= 200; j++) {
		double z[4] = { 0, 0, 0, 0 };
		abs_tooth_sample(&p, &ts, 0.005 * j, z, out);
		assert_true(out[0] <= prev);
		prev = out[0];
	}
	assert_true(out[0] < 0.5);
	/* off: the sensor passes the speed through */
	p.wheel_teeth = 0;
	abs_tooth_sample(&p, &ts, 1.5, w0, out);
	assert_true(out[0] == 40.0);
}

static void test_tooth_sensor_run(void **state)
{
	(void)state;
	static const char *const presets[] = { "straight-mu09-adaptive", "straight-mu03-abs" };
	for (size_t i = 0; i < 2; i++) {
		const char *sets[] = { "abs.mode=adaptive", "brake.proportioning=ebd",
		                       "abs.wheel_teeth=48", NULL };
		summary_values v;
		obs o;

		run_obs(presets[i], sets, &v, &o);
		fprintf(stderr, "%s with 48 teeth: decel ratio %.3f\n", presets[i], v.decel_ratio);
		for (int k = 0; k < 4; k++)
			assert_true(isnan(v.lock_time_s[k]));
		assert_true(v.decel_ratio > 0.85);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_no_lock_every_preset),
		cmocka_unit_test(test_no_lock_r13h_roads),
		cmocka_unit_test(test_dry_slip_below_0p3),
		cmocka_unit_test(test_adaptive_beats_fixed_dry),
		cmocka_unit_test(test_ebd_without_abs_changes_nothing),
		cmocka_unit_test(test_ebd_with_abs_dry),
		cmocka_unit_test(test_pressure_estimate_tracks),
		cmocka_unit_test(test_ingredients_switchable),
		cmocka_unit_test(test_tooth_sensor),
		cmocka_unit_test(test_tooth_sensor_run),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
