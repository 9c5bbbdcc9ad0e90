/*
 * test_abs_sim.c - behaviour of whole runs with ABS (doc/model.md 7, 8, 12.4):
 * the ABS rows of the guidance table, no lock while the ABS is active, the
 * slip held below lam_hi after the first cycle, straight-line stops against
 * the ideal deceleration, the improved ABS of section 8 (cases of thesis
 * Fig. 3-11), the estimated reference speed, the thresholds and phases in
 * the samples and the CSV, and the eigenvalue guidance with ABS.
 *
 * Tolerances are those doc/model.md 12.4 states for a conforming implementation
 * with ABS: stop time, distance, mean deceleration and MFDD +/- 5 %, yaw-rate
 * ratios +/- 0.08, path deviations +/- 0.2 m, eigenvalue-derived values as
 * in test_sim.c.  Informative figures (slip bands, cycle rates, solver
 * restarts) are printed, not asserted.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"
#include "record.h"
#include "sim.h"
#include "summary.h"

/* ---- a run with its per-sample observations ------------------------------ */

typedef struct {
	/* configuration */
	double tb, dt_out, lam_hi, V_min, P_arm, omega_lock;
	/* slip band (doc/model.md 12.4: t >= t_b + 0.3 s, V >= 3 m/s) */
	double band_lo[4], band_hi[4];
	/* slip above lam_hi after the wheel's first cycle, ABS active */
	int run_len[4];            /* current run of samples above lam_hi     */
	int max_run[4];            /* longest run, in samples                 */
	double t_max_run[4];       /* start of the longest run                */
	double max_slip_active[4]; /* after the first cycle, ABS active       */
	int n_above[4];            /* samples above lam_hi, same condition    */
	/* lock while the ABS is active, seen from the samples */
	int locked_active[4];
	double V_lock[4];          /* car speed at the first lock after t_b    */
	double max_slip_any[4];    /* largest slip while active, any time      */
	double max_re_early;       /* max Re over (t_b, t_b + 0.15 s]          */
	sim_sample before;         /* the sample 10 ms before t_b              */
	/* eigenvalues */
	int seen_real;             /* the pair has been real after t_b        */
	double V_first_real;       /* V at the first real-pair sample          */
	double V_last_complex;     /* V at the last complex-pair sample        */
	/* the last sample */
	sim_sample last;
	sim_stats stats;
} obs;

static void obs_init(obs *o, const absim_params *p)
{
	memset(o, 0, sizeof *o);
	o->tb = p->maneuver.brake_start_s;
	o->dt_out = p->solver.dt_out_s;
	o->lam_hi = p->abs.lam_hi;
	o->V_min = p->abs.V_min_mps;
	o->P_arm = p->abs.P_arm_Pa;
	o->omega_lock = p->solver.omega_lock_radps;
	o->V_first_real = o->V_last_complex = NAN;
	for (int k = 0; k < 4; k++) {
		o->band_lo[k] = INFINITY;
		o->band_hi[k] = -INFINITY;
		o->t_max_run[k] = NAN;
		o->V_lock[k] = NAN;
	}
	o->max_re_early = -INFINITY;
}

/* The ABS of wheel k acts (doc/model.md 7.4): line pressure at least P_arm and
 * reference speed (true speed, the default reference) at least V_abs_min. */
static int abs_active(const obs *o, const sim_sample *s, int k)
{
	return s->braking && s->abs_mode != ABS_OFF && s->w[k].p_line_Pa >= o->P_arm &&
	       s->w[k].V_mps >= o->V_min;
}

static void obs_sample(obs *o, const sim_sample *s)
{
	o->last = *s;
	if (fabs(s->t_s - (o->tb - 0.01)) < 1e-9)
		o->before = *s;
	if (!s->braking || s->t_s <= o->tb + 1e-9)
		return;
	if (s->t_s <= o->tb + 0.15 + 1e-9)
		o->max_re_early = fmax(o->max_re_early, s->stab.max_re);
	for (int k = 0; k < 4; k++) {
		const sim_wheel_sample *w = &s->w[k];
		if (s->t_s >= o->tb + 0.3 - 1e-9 && s->V_mps >= 3.0) {
			o->band_lo[k] = fmin(o->band_lo[k], w->slip);
			o->band_hi[k] = fmax(o->band_hi[k], w->slip);
		}
		int act = abs_active(o, s, k);
		if (act && w->omega_radps <= o->omega_lock)
			o->locked_active[k] = 1;
		if (isnan(o->V_lock[k]) && w->omega_radps <= o->omega_lock)
			o->V_lock[k] = s->V_mps;
		if (act)
			o->max_slip_any[k] = fmax(o->max_slip_any[k], w->slip);
		if (act && w->abs_cycles >= 1) {
			o->max_slip_active[k] = fmax(o->max_slip_active[k], w->slip);
			if (w->slip > o->lam_hi) {
				o->n_above[k]++;
				if (++o->run_len[k] > o->max_run[k]) {
					o->max_run[k] = o->run_len[k];
					o->t_max_run[k] = s->t_s - (o->run_len[k] - 1) * o->dt_out - o->tb;
				}
			} else {
				o->run_len[k] = 0;
			}
		} else {
			o->run_len[k] = 0;
		}
	}
	if (s->stab.complex_pair) {
		o->V_last_complex = s->V_mps;
	} else if (!o->seen_real) {
		o->seen_real = 1;
		o->V_first_real = s->V_mps;
	}
}

typedef void (*extra_fn)(void *ctx, const sim_sample *s);

/* Run a preset with overrides to the end, observing every sample. */
static sim_status run_obs(const char *preset, const char *const *sets, summary_values *v,
                          obs *o, extra_fn fn, void *ctx)
{
	absim_params p;
	char err[1024];

	test_load(preset, sets, &p);
	obs_init(o, &p);
	sim *s = sim_new(&p, err, sizeof err);
	if (!s) {
		print_error("%s: sim_new: %s\n", preset, err);
		fail();
	}
	summary *m = summary_new();
	assert_non_null(m);
	sim_sample smp;
	sim_current_sample(s, &smp);
	assert_int_equal(summary_add(m, &smp), 0);
	obs_sample(o, &smp);
	if (fn)
		fn(ctx, &smp);
	sim_status st;
	do {
		st = sim_step(s, &smp);
		if (st < 0) {
			print_error("%s: sim_step: %s: %s\n", preset, sim_strerror(st), sim_error(s));
			sim_free(s);
			summary_free(m);
			fail();
		}
		assert_int_equal(summary_add(m, &smp), 0);
		obs_sample(o, &smp);
		if (fn)
			fn(ctx, &smp);
	} while (st == SIM_RUNNING);
	sim_get_stats(s, &o->stats);
	summary_finish(m, sim_params(s), preset, st, &o->stats, &p);
	*v = *summary_get(m);
	summary_free(m);
	sim_free(s);
	return st;
}

static const char *const wname[4] = { "FL", "FR", "RL", "RR" };

static void print_informative(const char *what, const summary_values *v, const obs *o)
{
	print_message("%-10s slip band front %.3f-%.3f rear %.3f-%.3f"
	              " (FL %.3f-%.3f FR %.3f-%.3f RL %.3f-%.3f RR %.3f-%.3f)\n", what,
	              fmin(o->band_lo[0], o->band_lo[1]), fmax(o->band_hi[0], o->band_hi[1]),
	              fmin(o->band_lo[2], o->band_lo[3]), fmax(o->band_hi[2], o->band_hi[3]),
	              o->band_lo[0], o->band_hi[0], o->band_lo[1], o->band_hi[1],
	              o->band_lo[2], o->band_hi[2], o->band_lo[3], o->band_hi[3]);
	print_message("%-10s cycles %d %d %d %d, rate %.2f %.2f %.2f %.2f Hz;"
	              " restarts %ld (valve %ld), steps %ld\n", what,
	              v->abs_cycles[0], v->abs_cycles[1], v->abs_cycles[2], v->abs_cycles[3],
	              v->abs_cycle_rate_hz[0], v->abs_cycle_rate_hz[1],
	              v->abs_cycle_rate_hz[2], v->abs_cycle_rate_hz[3],
	              o->stats.restarts, o->stats.valve_restarts, o->stats.steps);
	print_message("%-10s stop %.3f s, %.2f m, mean %.3f, MFDD %.3f m/s^2 (ratio %.3f),"
	              " r(1s)/r0 %.3f, r(0.5s) %.4f, dev1 %.3f, dev %.3f m, zeta3 %.3f\n", what,
	              v->stop_time_s, v->stopping_distance_m, v->mean_decel_mps2, v->mfdd_mps2,
	              v->decel_ratio, v->yaw_rate_ratio_1s, v->yaw_rate_0p5s_radps,
	              v->path_deviation_1s_m, v->path_deviation_m, v->mean_zeta_pair_3s);
	for (int k = 0; k < 4; k++)
		print_message("%-10s %s: max slip while active %.3f, after the 1st cycle %.3f;"
		              " %d samples > lam_hi, longest run %d (%.0f ms from t_b + %.2f s);"
		              " locks at V = %.2f m/s\n",
		              what, wname[k], o->max_slip_any[k], o->max_slip_active[k],
		              o->n_above[k], o->max_run[k], 1e3 * o->max_run[k] * o->dt_out,
		              o->t_max_run[k], o->V_lock[k]);
}

/* ---- the guidance rows of doc/model.md 12.4 with ABS ------------------------- */

typedef struct {
	double stop_time, dist, mean_decel, mfdd, r_ratio, dev1, dev_stop;
} guidance;

/* "none while ABS active": no lock time for any wheel; a lock reported
 * after the ABS went passive is allowed. */
static void check_no_lock_active(const char *what, const summary_values *v, const obs *o)
{
	for (int k = 0; k < 4; k++) {
		if (!isnan(v->lock_time_s[k])) {
			print_error("%s: %s locked at t_b + %.3f s while the ABS was active\n",
			            what, wname[k], v->lock_time_s[k]);
			fail();
		}
		if (o->locked_active[k]) {
			print_error("%s: %s at or below omega_lock in a sample with the ABS active\n",
			            what, wname[k]);
			fail();
		}
	}
}

/* After each wheel's first cycle, with the ABS active, the slip exceeds
 * lam_hi only briefly.  Above lam_hi DUMP_TRIGGER holds in every phase, so
 * the valve dumps from the next tick on (<= Ts = 5 ms); how long the slip
 * then stays high is set by the wheel's recovery under the falling
 * pressure (R_dump, tau_h = 10 ms, and the heavy wheel, Iw = 4.07 kg m^2).
 * Bound: 30 ms on the output grid (3 samples at 10 ms, 6 at 5 ms), under
 * half the shortest cycle period (front wheels, about 14 cycles/s on
 * mu 0.3), and never more than 0.2 above lam_hi.  Measured with the
 * defaults: no sample above lam_hi at all; the largest slip while active is
 * the overshoot of the first dump, 0.18 (S3, 50 kgf).  The bound can
 * fail: with lam_hi lowered to 0.15 the S3 fronts stay above it for
 * 50-60 ms. */
#define MAX_EXCURSION_S 0.030

static void check_slip_limit(const char *what, const obs *o)
{
	for (int k = 0; k < 4; k++) {
		double dur = o->max_run[k] * o->dt_out;
		if (dur > MAX_EXCURSION_S + 1e-9 || o->max_slip_active[k] > o->lam_hi + 0.2) {
			print_error("%s: %s slip above lam_hi for %.0f ms (max %.3f) after its"
			            " first cycle\n", what, wname[k], 1e3 * dur,
			            o->max_slip_active[k]);
			fail();
		}
	}
}

static void check_guidance(const char *what, const summary_values *v, const obs *o,
                           const guidance *g)
{
	check_no_lock_active(what, v, o);
	check_slip_limit(what, o);
	assert_true(v->stopped);
	assert_rel(v->stop_time_s, g->stop_time, 0.05);
	assert_rel(v->stopping_distance_m, g->dist, 0.05);
	assert_rel(v->mean_decel_mps2, g->mean_decel, 0.05);
	assert_rel(v->mfdd_mps2, g->mfdd, 0.05);
	assert_close(v->yaw_rate_ratio_1s, g->r_ratio, 0.08);
	assert_close(v->path_deviation_1s_m, g->dev1, 0.2);
	assert_close(v->path_deviation_m, g->dev_stop, 0.2);
}

static void test_S3_abs_guidance(void **st)
{
	(void)st;
	summary_values v;
	obs o;
	run_obs("fig3-4-abs", NULL, &v, &o, NULL, NULL);
	print_informative("S3 ABS", &v, &o);
	guidance g = { 4.53, 32.6, 2.95, 3.02, 0.47, 0.46, 2.5 };
	check_guidance("S3 ABS", &v, &o, &g);
	/* Guidance: ABS raises the mean deceleration by 18 % (2.95 against
	 * 2.50); the thesis reports about 10 %.  At least 10 %. */
	summary_values off;
	obs oo;
	const char *nosets[] = { "abs.mode=off", NULL };
	run_obs("fig3-4-abs", nosets, &off, &oo, NULL, NULL);
	print_message("S3 mean decel with / without ABS: %.3f / %.3f = %.3f\n",
	              v.mean_decel_mps2, off.mean_decel_mps2,
	              v.mean_decel_mps2 / off.mean_decel_mps2);
	assert_true(v.mean_decel_mps2 > 1.10 * off.mean_decel_mps2);
	assert_true(v.stopping_distance_m < off.stopping_distance_m);
}

static void test_S5_abs_guidance(void **st)
{
	(void)st;
	summary_values v, a;
	obs o, oa;
	run_obs("fig3-7-abs", NULL, &v, &o, NULL, NULL);
	print_informative("S5 ABS", &v, &o);
	guidance g = { 4.50, 32.5, 2.97, 3.04, 0.25, 0.46, 2.9 };
	check_guidance("S5 ABS", &v, &o, &g);
	/* S7 (a) is S5 with ABS: the same run. */
	run_obs("fig3-11a", NULL, &a, &oa, NULL, NULL);
	check_guidance("S7 (a)", &a, &oa, &g);
	assert_close(a.stopping_distance_m, v.stopping_distance_m, 1e-9);
	assert_close(a.path_deviation_m, v.path_deviation_m, 1e-9);
}

static void test_S4_50kgf_abs_guidance(void **st)
{
	(void)st;
	summary_values v, off;
	obs o, oo;
	run_obs("fig3-6-50kgf-abs", NULL, &v, &o, NULL, NULL);
	print_informative("S4-50 ABS", &v, &o);
	guidance g = { 2.14, 15.7, 6.25, 6.45, 0.52, 0.19, 0.2 };
	check_guidance("S4-50 ABS", &v, &o, &g);
	/* Thesis: ABS keeps the path closer to the circle than locked fronts. */
	run_obs("fig3-6-50kgf", NULL, &off, &oo, NULL, NULL);
	assert_true(fabs(v.path_deviation_m) < off.path_deviation_m);
	assert_true(v.path_deviation_1s_m < off.path_deviation_1s_m);
}

static void test_S7_bc_guidance(void **st)
{
	(void)st;
	summary_values b, c;
	obs ob, oc;
	run_obs("fig3-11b", NULL, &b, &ob, NULL, NULL);
	print_informative("S7 (b)", &b, &ob);
	guidance gb = { 4.55, 32.7, 2.94, 3.02, 0.25, 0.46, 3.1 };
	check_guidance("S7 (b)", &b, &ob, &gb);
	run_obs("fig3-11c", NULL, &c, &oc, NULL, NULL);
	print_informative("S7 (c)", &c, &oc);
	guidance gc = { 4.55, 32.7, 2.94, 3.02, 0.26, 0.39, 2.5 };
	check_guidance("S7 (c)", &c, &oc, &gc);
}

/* ---- lock order without ABS, slip limit with ABS (mu 0.3, 50 kgf, turn) --- */

static void test_S3_locks_and_slip_limit(void **st)
{
	(void)st;
	summary_values off, on;
	obs oo, o;
	const char *nosets[] = { "abs.mode=off", NULL };
	run_obs("fig3-4-abs", nosets, &off, &oo, NULL, NULL);
	/* Without ABS every wheel locks, both fronts before either rear. */
	for (int k = 0; k < 4; k++)
		assert_false(isnan(off.lock_time_s[k]));
	double front_last = fmax(off.lock_time_s[W_FL], off.lock_time_s[W_FR]);
	double rear_first = fmin(off.lock_time_s[W_RL], off.lock_time_s[W_RR]);
	print_message("S3 no ABS: locks FL %.3f FR %.3f RL %.3f RR %.3f s\n",
	              off.lock_time_s[0], off.lock_time_s[1], off.lock_time_s[2],
	              off.lock_time_s[3]);
	assert_true(front_last < rear_first);

	/* With ABS: no lock while active; after each wheel's first cycle the
	 * slip stays at or below lam_hi but for brief excursions.  The output
	 * grid is refined to the ABS period (5 ms) to measure them. */
	const char *fine[] = { "solver.dt_out_s=0.005", NULL };
	run_obs("fig3-4-abs", fine, &on, &o, NULL, NULL);
	print_informative("S3 ABS 5ms", &on, &o);
	check_no_lock_active("S3 ABS", &on, &o);
	check_slip_limit("S3 ABS", &o);
	for (int k = 0; k < 4; k++) {
		assert_true(on.abs_cycles[k] >= 1);
		/* the wheels lock only once the ABS is passive, near the stop */
		if (!isnan(o.V_lock[k])) {
			assert_true(on.lock_after_passive[k]);
			assert_true(o.V_lock[k] < o.V_min);
		}
	}
}

/* ---- straight-line stops (doc/model.md 12.4) --------------------------------- */

typedef struct {
	double max_abs_r, max_abs_Y;
} straight_ctx;

static void straight_watch(void *ctx, const sim_sample *s)
{
	straight_ctx *c = ctx;
	c->max_abs_r = fmax(c->max_abs_r, fabs(s->r_radps));
	c->max_abs_Y = fmax(c->max_abs_Y, fabs(s->Y_m));
}

/* doc/model.md 12.4 guidance for straight-line ABS stops at 30 and 50 kgf (the
 * ranges span the two pedal forces): mu 0.3 MFDD 3.06-3.07, mean 2.98-2.99,
 * 32.0-32.2 m; mu 0.9 MFDD 6.93-7.08, mean 6.6-6.9, 14.2-14.9 m.  Each run
 * within 5 % of the range. */
typedef struct {
	const char *preset, *pedal;
	double mfdd_lo, mfdd_hi, mean_lo, mean_hi, dist_lo, dist_hi;
} straight_case;

static void assert_in_band(const char *what, double x, double lo, double hi)
{
	if (!(x >= lo * 0.95 && x <= hi * 1.05)) {
		print_error("%s = %.4f outside %.3f .. %.3f (+/- 5 %%)\n", what, x, lo, hi);
		fail();
	}
}

static void test_straight_line_stops(void **st)
{
	(void)st;
	const straight_case cases[] = {
		{ "straight-mu03-abs", "maneuver.pedal_kgf=50", 3.06, 3.07, 2.98, 2.99, 32.0, 32.2 },
		{ "straight-mu03-abs", "maneuver.pedal_kgf=30", 3.06, 3.07, 2.98, 2.99, 32.0, 32.2 },
		{ "straight-mu09-abs", "maneuver.pedal_kgf=50", 6.93, 7.08, 6.6, 6.9, 14.2, 14.9 },
		{ "straight-mu09-abs", "maneuver.pedal_kgf=30", 6.93, 7.08, 6.6, 6.9, 14.2, 14.9 },
	};
	double ratio[4];
	for (int i = 0; i < 4; i++) {
		const straight_case *c = &cases[i];
		const char *sets[] = { c->pedal, NULL };
		summary_values v;
		obs o;
		straight_ctx sc = { 0, 0 };
		char what[64];
		snprintf(what, sizeof what, "%s %s", c->preset, c->pedal + 9);
		run_obs(c->preset, sets, &v, &o, straight_watch, &sc);
		print_informative(i < 2 ? "mu0.3 str" : "mu0.9 str", &v, &o);
		print_message("%s: ideal %.3f, MFDD %.3f, mean %.3f m/s^2, %.2f m,"
		              " decel_ratio %.3f\n", what, v.ideal_decel_mps2, v.mfdd_mps2,
		              v.mean_decel_mps2, v.stopping_distance_m, v.decel_ratio);
		/* A symmetric car on a straight line: no yaw, no drift. */
		assert_true(sc.max_abs_r < 1e-9 && sc.max_abs_Y < 1e-9);
		check_no_lock_active(what, &v, &o);
		check_slip_limit(what, &o);
		assert_true(v.stopped);
		assert_in_band("MFDD", v.mfdd_mps2, c->mfdd_lo, c->mfdd_hi);
		assert_in_band("mean decel", v.mean_decel_mps2, c->mean_lo, c->mean_hi);
		assert_in_band("distance", v.stopping_distance_m, c->dist_lo, c->dist_hi);
		/* Ideal decelerations 3.14 and 9.03 m/s^2. */
		assert_close(v.ideal_decel_mps2, i < 2 ? 3.14 : 9.03, 0.01);
		assert_close(v.decel_ratio, v.mfdd_mps2 / v.ideal_decel_mps2, 1e-12);
		ratio[i] = v.decel_ratio;
	}
	/* mu 0.3: the ABS turns at least 85 % of the grip into deceleration
	 * (guidance 0.98).  mu 0.9: guidance 0.77-0.78 (the thresholds lie below
	 * the dry-road peak slip and the rear brakes cannot reach the rear
	 * limit), so the slippery road is used better than the dry one. */
	assert_true(ratio[0] >= 0.85 && ratio[1] >= 0.85);
	assert_in_band("decel_ratio mu 0.9", ratio[2], 0.77, 0.78);
	assert_in_band("decel_ratio mu 0.9", ratio[3], 0.77, 0.78);
	assert_true(ratio[0] > ratio[2] && ratio[1] > ratio[3]);
}

/* ---- improved ABS: the cases of thesis Fig. 3-11 ------------------------- */

static void test_improved_abs_case_c_best(void **st)
{
	(void)st;
	summary_values a, b, c;
	obs oa, ob, oc;
	run_obs("fig3-11a", NULL, &a, &oa, NULL, NULL);
	run_obs("fig3-11b", NULL, &b, &ob, NULL, NULL);
	run_obs("fig3-11c", NULL, &c, &oc, NULL, NULL);
	print_message("S7 r(0.5 s): %.4f %.4f %.4f rad/s; dev at stop %.3f %.3f %.3f m;"
	              " mean zeta_pair 3 s %.3f %.3f %.3f\n",
	              a.yaw_rate_0p5s_radps, b.yaw_rate_0p5s_radps, c.yaw_rate_0p5s_radps,
	              a.path_deviation_m, b.path_deviation_m, c.path_deviation_m,
	              a.mean_zeta_pair_3s, b.mean_zeta_pair_3s, c.mean_zeta_pair_3s);
	/* (c) ends closest to the circle and keeps the most yaw rate early. */
	assert_true(c.path_deviation_m < a.path_deviation_m);
	assert_true(c.path_deviation_m < b.path_deviation_m);
	assert_true(c.yaw_rate_0p5s_radps > a.yaw_rate_0p5s_radps);
	assert_true(c.yaw_rate_0p5s_radps > b.yaw_rate_0p5s_radps);
	/* Guidance 0.021, 0.021, 0.044 rad/s; the yaw-rate ratio tolerance
	 * (0.08) times r0 = 0.139 rad/s is 0.011 rad/s. */
	double tol = 0.08 * a.yaw_rate_at_brake_radps;
	assert_close(a.yaw_rate_0p5s_radps, 0.021, tol);
	assert_close(b.yaw_rate_0p5s_radps, 0.021, tol);
	assert_close(c.yaw_rate_0p5s_radps, 0.044, tol);
	/* Mean zeta_pair over the first 3 s: 0.76, 0.74, 0.79; (c) best damped. */
	assert_close(a.mean_zeta_pair_3s, 0.76, 0.05);
	assert_close(b.mean_zeta_pair_3s, 0.74, 0.05);
	assert_close(c.mean_zeta_pair_3s, 0.79, 0.05);
	assert_true(c.mean_zeta_pair_3s > a.mean_zeta_pair_3s);
	assert_true(c.mean_zeta_pair_3s > b.mean_zeta_pair_3s);
}

/* ---- estimated reference speed (doc/model.md 7.2 [X]) ------------------------ */

typedef struct {
	const char *preset;
	double margin;      /* allowed |relative change| of the stopping distance */
} est_case;

static double first_lock_speed(const obs *o)
{
	double v = NAN;
	for (int k = 0; k < 4; k++)
		if (!isnan(o->V_lock[k]) && (isnan(v) || o->V_lock[k] > v))
			v = o->V_lock[k];
	return v;
}

static void check_estimated(const char *preset, const char *const *sets, double margin,
                            double V_lock_max)
{
	summary_values t, e;
	obs ot, oe;
	run_obs(preset, NULL, &t, &ot, NULL, NULL);
	run_obs(preset, sets, &e, &oe, NULL, NULL);
	double rel = e.stopping_distance_m / t.stopping_distance_m - 1.0;
	print_message("%-18s %-20s %.2f m against %.2f m (%+.2f %%), MFDD %.3f / %.3f,"
	              " cycles %d %d %d %d, first lock at V = %.2f m/s (true ref %.2f)\n",
	              preset, sets[1] ? sets[1] + 4 : "a_ref auto", e.stopping_distance_m,
	              t.stopping_distance_m, 100 * rel, e.mfdd_mps2, t.mfdd_mps2,
	              e.abs_cycles[0], e.abs_cycles[1], e.abs_cycles[2], e.abs_cycles[3],
	              first_lock_speed(&oe), first_lock_speed(&ot));
	assert_true(e.stopped);
	/* no lock while active (doc/model.md 13.2: V_ref >= V_abs_min) */
	for (int k = 0; k < 4; k++)
		assert_true(isnan(e.lock_time_s[k]));
	assert_true(fabs(rel) <= margin);
	double vl = first_lock_speed(&oe);
	if (!isnan(vl) && vl > V_lock_max) {
		print_error("%s: a wheel locked at a true speed of %.2f m/s\n", preset, vl);
		fail();
	}
}

/* With the automatic a_ref (mu_road g: no more than the car can decelerate
 * on that road) the estimate follows the car: the stopping distance stays
 * within 3 % of the true-reference run (measured +0.7 .. +2.1 %, the largest
 * for case (c); -3.0 % on the dry straight, where the estimate runs above
 * the true speed and the fronts brake a little harder) and the ABS stays
 * active down to about the true speed at which it goes passive with the
 * true reference: no wheel locks above 2 m/s.
 *
 * With doc/model.md 7.2's rule (0.5 g when mu < 0.5, abs.ref_decel_g = 0.5) the
 * estimate falls faster than the car (0.31 g) whenever all four wheels
 * slip, as they do at 50 kgf on mu 0.3: the true slips drift far above
 * what the controller sees and the ABS goes passive (V_ref < 1.5 m/s) at a
 * true speed of about 5.8 m/s, after which all wheels lock.  That rule is
 * kept as an option and checked for what it is: a longer stop (measured
 * +7.0 % S3, +8.3 % straight mu 0.3; margin 10 %) with early locks. */
static void test_estimated_reference(void **st)
{
	(void)st;
	const char *aut[] = { "abs.reference=estimated", NULL, NULL };
	const char *m05[] = { "abs.reference=estimated", "abs.ref_decel_g=0.5", NULL };
	const est_case slippery[] = {
		{ "fig3-4-abs", 0.03 }, { "fig3-7-abs", 0.03 }, { "fig3-11c", 0.03 },
		{ "straight-mu03-abs", 0.03 },
	};
	const est_case dry[] = {
		{ "fig3-6-50kgf-abs", 0.03 }, { "fig3-9-abs", 0.03 }, { "straight-mu09-abs", 0.035 },
	};
	for (size_t i = 0; i < sizeof slippery / sizeof slippery[0]; i++)
		check_estimated(slippery[i].preset, aut, slippery[i].margin, 2.0);
	for (size_t i = 0; i < sizeof dry / sizeof dry[0]; i++)
		check_estimated(dry[i].preset, aut, dry[i].margin, 2.0);
	check_estimated("fig3-4-abs", m05, 0.10, INFINITY);
	check_estimated("straight-mu03-abs", m05, 0.10, INFINITY);
}

/* ---- thresholds and phases in the samples and the CSV --------------------- */

typedef struct {
	int mode;
	double tb;                            /* brake onset                  */
	double front, rear, rmin, rmax;       /* expected thresholds          */
	double seen_rmin, seen_rmax;          /* rear threshold seen          */
	int bad_front, bad_rear, bad_phase, bad_csv;
	int phase_seen[6];
	int col_thr_f, col_thr_r, col_phase[4];
	char row[RECORD_CSV_ROW_BUFSZ];
} thr_ctx;

/* Field i (0-based) of a CSV row without quotes, into buf. */
static void csv_field(const char *row, int i, char *buf, size_t len)
{
	const char *p = row;
	for (int j = 0; j < i && p; j++) {
		p = strchr(p, ',');
		if (p)
			p++;
	}
	if (!p) {
		buf[0] = '\0';
		return;
	}
	size_t n = strcspn(p, ",");
	if (n >= len)
		n = len - 1;
	memcpy(buf, p, n);
	buf[n] = '\0';
}

static int csv_column(const char *name)
{
	const char *h = record_csv_header();
	char f[64];
	for (int i = 0; i < record_csv_columns(); i++) {
		csv_field(h, i, f, sizeof f);
		if (strcmp(f, name) == 0)
			return i;
	}
	print_error("no CSV column %s\n", name);
	fail();
	return -1;
}

static void thr_watch(void *ctx, const sim_sample *s)
{
	thr_ctx *c = ctx;
	char f[64];
	int n = record_csv_row(s, c->row, sizeof c->row);
	if (n < 0) {
		c->bad_csv++;
		return;
	}
	for (int k = 0; k < 4; k++) {
		int ph = s->w[k].phase;
		if (ph < 0 || ph > 5 || (c->mode == ABS_OFF) != (ph == 0))
			c->bad_phase++;
		else
			c->phase_seen[ph]++;
		csv_field(c->row, c->col_phase[k], f, sizeof f);
		if (atoi(f) != ph || f[0] == '\0')
			c->bad_csv++;
	}
	char ff[64], fr[64];
	csv_field(c->row, c->col_thr_f, ff, sizeof ff);
	csv_field(c->row, c->col_thr_r, fr, sizeof fr);
	if (c->mode == ABS_OFF) {
		if (!isnan(s->slip_thr_front))
			c->bad_front++;
		if (!isnan(s->slip_thr_rear))
			c->bad_rear++;
		if (ff[0] || fr[0])
			c->bad_csv++;
		return;
	}
	if (!(s->slip_thr_front == c->front))
		c->bad_front++;
	if (!ff[0] || fabs(strtod(ff, NULL) - s->slip_thr_front) > 1e-9)
		c->bad_csv++;
	if (!fr[0] || fabs(strtod(fr, NULL) - s->slip_thr_rear) > 1e-9)
		c->bad_csv++;
	if (c->mode == ABS_FIXED) {
		if (!(s->slip_thr_rear == c->rear))
			c->bad_rear++;
	} else {
		if (!(s->slip_thr_rear >= c->rmin - 1e-12 && s->slip_thr_rear <= c->rmax + 1e-12))
			c->bad_rear++;
		/* before the first update at or after t_b: lam_r,min */
		if (s->t_s < c->tb - 1e-9 && s->slip_thr_rear != c->rmin)
			c->bad_rear++;
	}
	c->seen_rmin = fmin(c->seen_rmin, s->slip_thr_rear);
	c->seen_rmax = fmax(c->seen_rmax, s->slip_thr_rear);
}

static void run_thr(const char *preset, int mode, double front, double rear, double rmin,
                    double rmax, thr_ctx *c)
{
	summary_values v;
	obs o;
	memset(c, 0, sizeof *c);
	c->mode = mode;
	c->front = front;
	c->rear = rear;
	c->rmin = rmin;
	c->rmax = rmax;
	c->tb = 2.5;                          /* every bundled preset */
	c->seen_rmin = INFINITY;
	c->seen_rmax = -INFINITY;
	c->col_thr_f = csv_column("slip_thr_front");
	c->col_thr_r = csv_column("slip_thr_rear");
	static const char *const ph[4] = { "phase_fl", "phase_fr", "phase_rl", "phase_rr" };
	for (int k = 0; k < 4; k++)
		c->col_phase[k] = csv_column(ph[k]);
	run_obs(preset, NULL, &v, &o, thr_watch, c);
	print_message("%-10s rear threshold %.4f .. %.4f; phase samples 0:%d 1:%d 2:%d 3:%d"
	              " 4:%d 5:%d\n", preset, c->seen_rmin, c->seen_rmax, c->phase_seen[0],
	              c->phase_seen[1], c->phase_seen[2], c->phase_seen[3], c->phase_seen[4],
	              c->phase_seen[5]);
	assert_int_equal(c->bad_front, 0);
	assert_int_equal(c->bad_rear, 0);
	assert_int_equal(c->bad_phase, 0);
	assert_int_equal(c->bad_csv, 0);
}

/* The one CSV writer: as many fields as the header, LF line endings, and
 * RECORD_CSV_ROW_BUFSZ holds the longest row (every field the longest
 * number numfmt_g prints). */
static void test_csv_writer(void **st)
{
	(void)st;
	sim_sample smp;
	const double big = -1.23456789e-300;     /* 16 bytes, the longest "%.9g" */
	char *buf = NULL;
	size_t len = 0;
	FILE *f;

	assert_int_equal(record_csv_columns(), RECORD_CSV_COLUMNS);
	memset(&smp, 0, sizeof smp);
	smp.t_s = smp.vx_mps = smp.vy_mps = smp.r_radps = smp.rdot_radps2 = big;
	smp.ax_mps2 = smp.ay_mps2 = smp.X_m = smp.Y_m = smp.psi_rad = big;
	smp.delta_rad = smp.pedal_N = smp.slip_thr_front = smp.slip_thr_rear = big;
	for (int k = 0; k < 4; k++) {
		sim_wheel_sample *w = &smp.w[k];
		w->omega_radps = w->slip = w->alpha_rad = w->Fx_N = w->Fy_N = big;
		w->Fz_N = w->p_Pa = w->Tb_Nm = big;
		w->phase = -2147483647;
	}
	for (int i = 0; i < 3; i++)
		smp.stab.re[i] = smp.stab.im[i] = big;
	smp.stab.zeta_min = smp.stab.zeta_pair = big;

	f = open_memstream(&buf, &len);
	assert_non_null(f);
	assert_int_equal(record_csv_write_header(f), 0);
	assert_int_equal(record_csv_write_row(f, &smp), 0);
	assert_int_equal(fclose(f), 0);
	size_t hl = strlen(record_csv_header());
	assert_true(len > hl + 1);
	assert_memory_equal(buf, record_csv_header(), hl);
	assert_int_equal(buf[hl], '\n');
	const char *row = buf + hl + 1;
	size_t rl = strlen(row);
	assert_int_equal(row[rl - 1], '\n');
	assert_null(strchr(row, '\r'));
	assert_true(rl + 1 <= RECORD_CSV_ROW_BUFSZ);
	int fields = 1;
	for (const char *c = row; *c; c++)
		fields += *c == ',';
	assert_int_equal(fields, RECORD_CSV_COLUMNS);
	assert_non_null(strstr(row, "-1.23456789e-300,"));
	free(buf);
}

static void test_thresholds_and_phases_in_output(void **st)
{
	(void)st;
	thr_ctx c;
	run_thr("fig3-7", ABS_OFF, NAN, NAN, NAN, NAN, &c);
	assert_true(c.phase_seen[0] > 0);

	run_thr("fig3-11a", ABS_FIXED, 0.08, 0.08, 0.02, 0.05, &c);
	/* every phase of the cycle shows up in the output */
	for (int ph = 1; ph <= 5; ph++)
		assert_true(c.phase_seen[ph] > 0);

	run_thr("fig3-11b", ABS_VARIABLE, 0.08, NAN, 0.02, 0.05, &c);
	/* the rear threshold moves within its bounds */
	assert_true(c.seen_rmax - c.seen_rmin > 0.01);
	for (int ph = 1; ph <= 5; ph++)
		assert_true(c.phase_seen[ph] > 0);

	run_thr("fig3-11c", ABS_VARIABLE, 0.05, NAN, 0.02, 0.03, &c);
	assert_true(c.seen_rmax - c.seen_rmin > 0.005);
}

/* ---- eigenvalues with ABS (doc/model.md 12.4) -------------------------------- */

static void test_eigenvalues_with_abs(void **st)
{
	(void)st;
	summary_values on, off;
	obs o, oo;
	run_obs("fig3-7-abs", NULL, &on, &o, NULL, NULL);
	run_obs("fig3-7", NULL, &off, &oo, NULL, NULL);
	print_message("S5 mean zeta_pair 3 s: %.3f with ABS, %.3f without; pair real from"
	              " V = %.2f m/s (last complex at %.2f) with ABS, %.2f (%.2f) without\n",
	              on.mean_zeta_pair_3s, off.mean_zeta_pair_3s, o.V_first_real,
	              o.V_last_complex, oo.V_first_real, oo.V_last_complex);
	/* Guidance 0.76 with ABS; the thesis: more damping with ABS. */
	assert_close(on.mean_zeta_pair_3s, 0.76, 0.05);
	assert_true(on.mean_zeta_pair_3s > off.mean_zeta_pair_3s + 0.1);
	/* The complex pair turns real at V = 7.4 m/s with ABS (4.5 without). */
	assert_true(o.seen_real);
	/* The speed of the first instant with a real pair.  At 4.07 s
	 * (9.3 m/s) the pair comes within Im = 0.44 1/s of a double root,
	 * so this speed is sensitive to the trajectory's valve decisions:
	 * both integrators must get those right (fixed_step solves the
	 * wheel pressures in closed form for that reason). */
	assert_close(o.V_first_real, 7.4, 0.5);
	assert_true(o.V_first_real > oo.V_first_real);

	/* S6 conditions with ABS (thesis Fig. 3-9 with ABS). */
	summary_values s6, s6off;
	obs o6, o6off;
	run_obs("fig3-9-abs", NULL, &s6, &o6, NULL, NULL);
	run_obs("fig3-9", NULL, &s6off, &o6off, NULL, NULL);
	print_informative("S6 ABS", &s6, &o6);
	print_message("S6 mean zeta_pair 3 s: %.3f with ABS, %.3f without; pair real from"
	              " V = %.2f (ABS), %.2f m/s (no ABS); max Re %.3f / %.3f\n",
	              s6.mean_zeta_pair_3s, s6off.mean_zeta_pair_3s, o6.V_first_real,
	              o6off.V_first_real, s6.max_eig_re, s6off.max_eig_re);
	check_no_lock_active("S6 ABS", &s6, &o6);
	check_slip_limit("S6 ABS", &o6);
	/* Before braking the ABS does nothing: the steady-turn eigenvalues are
	 * those without ABS (guidance mu 0.9: -0.076 and -6.132 +/- 2.742 j). */
	for (int i = 0; i < 3; i++) {
		assert_close(o6.before.stab.re[i], o6off.before.stab.re[i], 1e-6);
		assert_close(o6.before.stab.im[i], o6off.before.stab.im[i], 1e-6);
	}
	assert_true(o6.before.stab.complex_pair);
	assert_close(o6.before.stab.re[0], -0.076, 0.05);
	assert_close(o6.before.stab.re[1], -6.132, 0.05);
	assert_close(o6.before.stab.im[1], 2.742, 0.05);
	/* As soon as braking starts an eigenvalue has a positive real part
	 * (guidance for every braked run: within 0.15 s, +0.04 .. +0.10). */
	print_message("max Re within 0.15 s of onset: S6 ABS %.3f, S6 %.3f, S5 ABS %.3f\n",
	              o6.max_re_early, o6off.max_re_early, o.max_re_early);
	assert_true(o6.max_re_early > 0.02 && o6.max_re_early < 0.12);
	assert_true(o.max_re_early > 0.02 && o.max_re_early < 0.12);
}

/* ---- the ABS presets ------------------------------------------------------ */

typedef struct {
	const char *name, *names;     /* preset, what its description names */
	double mu, radius_m, steer_deg, pedal_kgf;
	abs_mode mode;
	double front, rear, rmin, rmax;
} abs_preset;

/* The keys doc/interface.md requires in a preset, as section.key. */
static const char *const iface_keys[] = {
	"preset.description", "vehicle.mass_kg", "vehicle.cg_height_m", "tire.type",
	"road.mu", "maneuver.speed_kph", "maneuver.radius_m", "maneuver.steer_deg",
	"maneuver.steer_ramp_s", "maneuver.brake_start_s", "maneuver.pedal_kgf",
	"maneuver.pedal_tau_s", "maneuver.t_end_s", "abs.mode", "abs.reference",
	"abs.slip_threshold_front", "abs.slip_threshold_rear", "abs.slip_threshold_rear_min",
	"abs.slip_threshold_rear_max", "solver.wheel", "solver.rtol", "solver.atol",
	"solver.dt_out_s",
};

/* 1 if the file has "key =" (or "key=") inside [section]. */
static int file_has_key(const char *path, const char *seckey)
{
	char sec[64], line[512], cur[64] = "";
	const char *dot = strchr(seckey, '.');
	size_t ns = (size_t)(dot - seckey), nk = strlen(dot + 1);
	memcpy(sec, seckey, ns);
	sec[ns] = '\0';
	FILE *f = fopen(path, "r");
	assert_non_null(f);
	int found = 0;
	while (!found && fgets(line, sizeof line, f)) {
		if (line[0] == '[') {
			char *e = strchr(line, ']');
			if (e && (size_t)(e - line - 1) < sizeof cur) {
				memcpy(cur, line + 1, (size_t)(e - line - 1));
				cur[e - line - 1] = '\0';
			}
			continue;
		}
		if (strcmp(cur, sec) == 0 && strncmp(line, dot + 1, nk) == 0 &&
		    (line[nk] == ' ' || line[nk] == '='))
			found = 1;
	}
	fclose(f);
	return found;
}

static void test_abs_presets(void **st)
{
	(void)st;
	const abs_preset ps[] = {
		{ "fig3-4-abs", "Fig. 3-4", 0.3, 100, NAN, 50, ABS_FIXED, 0.08, 0.08, 0.02, 0.05 },
		{ "fig3-6-50kgf-abs", "Figs. 3-6, 3-8", 0.8, 40, NAN, 50, ABS_FIXED,
		  0.08, 0.08, 0.02, 0.05 },
		{ "fig3-7-abs", "Figs. 3-7, 3-10", 0.3, 100, NAN, 30, ABS_FIXED,
		  0.08, 0.08, 0.02, 0.05 },
		{ "fig3-9-abs", "Fig. 3-9", 0.9, 40, NAN, 50, ABS_FIXED, 0.08, 0.08, 0.02, 0.05 },
		{ "fig3-11a", "S7 (a)", 0.3, 100, NAN, 30, ABS_FIXED, 0.08, 0.08, 0.02, 0.05 },
		{ "fig3-11b", "S7 (b)", 0.3, 100, NAN, 30, ABS_VARIABLE, 0.08, 0.08, 0.02, 0.05 },
		{ "fig3-11c", "S7 (c)", 0.3, 100, NAN, 30, ABS_VARIABLE, 0.05, 0.08, 0.02, 0.03 },
		{ "straight-mu03-abs", "Straight-line", 0.3, 0, 0, 50, ABS_FIXED,
		  0.08, 0.08, 0.02, 0.05 },
		{ "straight-mu09-abs", "Straight-line", 0.9, 0, 0, 50, ABS_FIXED,
		  0.08, 0.08, 0.02, 0.05 },
	};
	for (size_t i = 0; i < sizeof ps / sizeof ps[0]; i++) {
		const abs_preset *x = &ps[i];
		absim_params p;
		char path[256];
		snprintf(path, sizeof path, "%s/%s.ini", TEST_PRESET_DIR, x->name);
		test_load(x->name, NULL, &p);
		if (!strstr(p.description, x->names))
			fail_msg("%s: description '%s' does not name %s", x->name, p.description,
			         x->names);
		for (size_t k = 0; k < sizeof iface_keys / sizeof iface_keys[0]; k++)
			if (!file_has_key(path, iface_keys[k]))
				fail_msg("%s does not list %s", path, iface_keys[k]);
		assert_close(p.mu, x->mu, 0);
		assert_close(p.maneuver.radius_m, x->radius_m, 0);
		if (isnan(x->steer_deg))
			assert_true(isnan(p.maneuver.steer_deg));
		else
			assert_close(p.maneuver.steer_deg, x->steer_deg, 0);
		assert_close(p.maneuver.pedal_kgf, x->pedal_kgf, 0);
		assert_close(p.maneuver.speed_kph, 50, 0);
		assert_close(p.maneuver.brake_start_s, 2.5, 0);
		assert_close(p.maneuver.pedal_tau_s, 0.13, 0);
		assert_int_equal(p.abs.mode, x->mode);
		assert_int_equal(p.abs.reference, ABS_REF_TRUE);
		assert_close(p.abs.slip_threshold_front, x->front, 0);
		assert_close(p.abs.slip_threshold_rear, x->rear, 0);
		assert_close(p.abs.slip_threshold_rear_min, x->rmin, 0);
		assert_close(p.abs.slip_threshold_rear_max, x->rmax, 0);
		assert_string_equal(p.tire_type, "P185/70R13");
		assert_int_equal(p.solver.wheel, WHEEL_IDA);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_abs_presets),
		cmocka_unit_test(test_S3_abs_guidance),
		cmocka_unit_test(test_S5_abs_guidance),
		cmocka_unit_test(test_S4_50kgf_abs_guidance),
		cmocka_unit_test(test_S7_bc_guidance),
		cmocka_unit_test(test_S3_locks_and_slip_limit),
		cmocka_unit_test(test_straight_line_stops),
		cmocka_unit_test(test_improved_abs_case_c_best),
		cmocka_unit_test(test_estimated_reference),
		cmocka_unit_test(test_csv_writer),
		cmocka_unit_test(test_thresholds_and_phases_in_output),
		cmocka_unit_test(test_eigenvalues_with_abs),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
