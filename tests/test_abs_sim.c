/*
 * test_abs_sim.c - behaviour of whole runs with ABS (MODEL.md 7, 8, 12.4):
 * the ABS rows of the guidance table, no lock while the ABS is active, the
 * slip held below lam_hi after the first cycle, straight-line stops against
 * the ideal deceleration, the improved ABS of section 8 (cases of thesis
 * Fig. 3-11), the estimated reference speed, the thresholds and phases in
 * the samples and the CSV, and the eigenvalue guidance with ABS.
 *
 * Tolerances are those MODEL.md 12.4 states for a conforming implementation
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
	double tb, dt_out, lam_hi, V_min, P_arm;
	/* slip band (MODEL.md 12.4: t >= t_b + 0.3 s, V >= 3 m/s) */
	double band_lo[4], band_hi[4];
	/* slip above lam_hi after the wheel's first cycle, ABS active */
	int run_len[4];            /* current run of samples above lam_hi     */
	int max_run[4];            /* longest run, in samples                 */
	double t_max_run[4];       /* start of the longest run                */
	double max_slip_active[4]; /* after the first cycle, ABS active       */
	int n_above[4];            /* samples above lam_hi, same condition    */
	/* lock while the ABS is active, seen from the samples */
	int locked_active[4];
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
	o->V_first_real = o->V_last_complex = NAN;
	for (int k = 0; k < 4; k++) {
		o->band_lo[k] = INFINITY;
		o->band_hi[k] = -INFINITY;
		o->t_max_run[k] = NAN;
	}
}

/* The ABS of wheel k acts (MODEL.md 7.4): line pressure at least P_arm and
 * reference speed (true speed, the default reference) at least V_abs_min. */
static int abs_active(const obs *o, const sim_sample *s, int k)
{
	return s->braking && s->abs_mode != ABS_OFF && s->w[k].p_line_Pa >= o->P_arm &&
	       s->w[k].V_mps >= o->V_min;
}

static void obs_sample(obs *o, const sim_sample *s)
{
	o->last = *s;
	if (!s->braking || s->t_s <= o->tb + 1e-9)
		return;
	for (int k = 0; k < 4; k++) {
		const sim_wheel_sample *w = &s->w[k];
		if (s->t_s >= o->tb + 0.3 - 1e-9 && s->V_mps >= 3.0) {
			o->band_lo[k] = fmin(o->band_lo[k], w->slip);
			o->band_hi[k] = fmax(o->band_hi[k], w->slip);
		}
		int act = abs_active(o, s, k);
		if (act && w->omega_radps <= 0.1)
			o->locked_active[k] = 1;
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
			print_error("%s: sim_step: %s: %s\n", preset, sim_strstatus(st), sim_error(s));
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
	              o->stats.reinits, o->stats.valve_restarts, o->stats.steps);
	print_message("%-10s stop %.3f s, %.2f m, mean %.3f, MFDD %.3f m/s^2 (ratio %.3f),"
	              " r(1s)/r0 %.3f, r(0.5s) %.4f, dev1 %.3f, dev %.3f m, zeta3 %.3f\n", what,
	              v->stop_time_s, v->stopping_distance_m, v->mean_decel_mps2, v->mfdd_mps2,
	              v->decel_ratio, v->yaw_rate_ratio_1s, v->yaw_rate_0p5s_radps,
	              v->path_deviation_1s_m, v->path_deviation_m, v->mean_zeta_pair_3s);
	for (int k = 0; k < 4; k++)
		print_message("%-10s %s: max slip after 1st cycle (active) %.3f, %d samples"
		              " > lam_hi, longest %d (%.0f ms at t_b + %.2f s)\n", what,
		              wname[k], o->max_slip_active[k], o->n_above[k], o->max_run[k],
		              1e3 * o->max_run[k] * o->dt_out, o->t_max_run[k]);
}

/* ---- the guidance rows of MODEL.md 12.4 with ABS ------------------------- */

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

static void check_guidance(const char *what, const summary_values *v, const obs *o,
                           const guidance *g)
{
	check_no_lock_active(what, v, o);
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
	for (int k = 0; k < 4; k++) {
		assert_true(on.abs_cycles[k] >= 1);
		/* longest excursion above lam_hi: at most 30 ms */
		assert_true(o.max_run[k] * o.dt_out <= 0.030 + 1e-9);
		/* and never far above it */
		assert_true(o.max_slip_active[k] < 0.5);
	}
}

/* ---- straight-line stops (MODEL.md 12.4) --------------------------------- */

typedef struct {
	double max_abs_r, max_abs_Y;
} straight_ctx;

static void straight_watch(void *ctx, const sim_sample *s)
{
	straight_ctx *c = ctx;
	c->max_abs_r = fmax(c->max_abs_r, fabs(s->r_radps));
	c->max_abs_Y = fmax(c->max_abs_Y, fabs(s->Y_m));
}

static void test_straight_line_stops(void **st)
{
	(void)st;
	summary_values v3, v9;
	obs o3, o9;
	straight_ctx c3 = { 0, 0 }, c9 = { 0, 0 };
	run_obs("straight-mu03-abs", NULL, &v3, &o3, straight_watch, &c3);
	run_obs("straight-mu09-abs", NULL, &v9, &o9, straight_watch, &c9);
	print_informative("mu0.3 str", &v3, &o3);
	print_informative("mu0.9 str", &v9, &o9);
	print_message("straight mu 0.3: ideal %.3f, MFDD %.3f, ratio %.3f; mu 0.9: ideal %.3f,"
	              " MFDD %.3f, ratio %.3f\n", v3.ideal_decel_mps2, v3.mfdd_mps2,
	              v3.decel_ratio, v9.ideal_decel_mps2, v9.mfdd_mps2, v9.decel_ratio);
	/* A symmetric car on a straight line: no yaw, no drift. */
	assert_true(c3.max_abs_r < 1e-9 && c3.max_abs_Y < 1e-9);
	assert_true(c9.max_abs_r < 1e-9 && c9.max_abs_Y < 1e-9);
	check_no_lock_active("straight mu 0.3", &v3, &o3);
	check_no_lock_active("straight mu 0.9", &v9, &o9);
	/* Ideal decelerations: 3.14 and 9.03 m/s^2. */
	assert_close(v3.ideal_decel_mps2, 3.14, 0.01);
	assert_close(v9.ideal_decel_mps2, 9.03, 0.01);
	/* mu 0.3: the ABS turns at least 85 % of the grip into deceleration
	 * (guidance 0.98: MFDD 3.06-3.07, mean 2.98-2.99, 32.0-32.2 m). */
	assert_true(v3.decel_ratio >= 0.85);
	assert_rel(v3.mfdd_mps2, 3.065, 0.05);
	assert_rel(v3.mean_decel_mps2, 2.985, 0.05);
	assert_rel(v3.stopping_distance_m, 32.1, 0.05);
	/* mu 0.9: guidance MFDD 6.93-7.08 (0.77-0.78), mean 6.6-6.9,
	 * 14.2-14.9 m; the band mid-points with 5 %. */
	assert_rel(v9.mfdd_mps2, 7.005, 0.05);
	assert_rel(v9.mean_decel_mps2, 6.75, 0.05);
	assert_rel(v9.stopping_distance_m, 14.55, 0.05);
	assert_close(v9.decel_ratio, 0.775, 0.04);
	/* The slippery road is used better than the dry one (the thresholds
	 * lie below the dry-road peak slip, the rear brakes are too weak). */
	assert_true(v3.decel_ratio > v9.decel_ratio);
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

/* ---- estimated reference speed (MODEL.md 7.2 [X]) ------------------------ */

static void test_estimated_reference(void **st)
{
	(void)st;
	const char *est[] = { "abs.reference=estimated", NULL };
	const char *presets[] = { "fig3-4-abs", "fig3-7-abs", "fig3-6-50kgf-abs",
	                          "straight-mu03-abs", "straight-mu09-abs" };
	for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
		summary_values t, e;
		obs ot, oe;
		run_obs(presets[i], NULL, &t, &ot, NULL, NULL);
		run_obs(presets[i], est, &e, &oe, NULL, NULL);
		double rel = e.stopping_distance_m / t.stopping_distance_m - 1.0;
		print_message("%-18s estimated reference: %.2f m against %.2f m (%+.2f %%),"
		              " cycles %d %d %d %d, locks after passive %d %d %d %d\n",
		              presets[i], e.stopping_distance_m, t.stopping_distance_m,
		              100 * rel, e.abs_cycles[0], e.abs_cycles[1], e.abs_cycles[2],
		              e.abs_cycles[3], e.lock_after_passive[0], e.lock_after_passive[1],
		              e.lock_after_passive[2], e.lock_after_passive[3]);
		assert_true(e.stopped);
		for (int k = 0; k < 4; k++)
			assert_true(isnan(e.lock_time_s[k]));
		assert_true(fabs(rel) <= 0.05);
	}
}

/* ---- thresholds and phases in the samples and the CSV --------------------- */

typedef struct {
	int mode;
	double front, rear, rmin, rmax;       /* expected thresholds          */
	double seen_rmin, seen_rmax;          /* rear threshold seen          */
	int bad_front, bad_rear, bad_phase, bad_csv;
	int phase_seen[6];
	int col_thr_f, col_thr_r, col_phase[4];
	char row[8192];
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
		if (s->t_s < 2.5 - 1e-9 && s->slip_thr_rear != c->rmin)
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

/* ---- eigenvalues with ABS (MODEL.md 12.4) -------------------------------- */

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
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_S3_abs_guidance),
		cmocka_unit_test(test_S5_abs_guidance),
		cmocka_unit_test(test_S4_50kgf_abs_guidance),
		cmocka_unit_test(test_S7_bc_guidance),
		cmocka_unit_test(test_S3_locks_and_slip_limit),
		cmocka_unit_test(test_straight_line_stops),
		cmocka_unit_test(test_improved_abs_case_c_best),
		cmocka_unit_test(test_estimated_reference),
		cmocka_unit_test(test_thresholds_and_phases_in_output),
		cmocka_unit_test(test_eigenvalues_with_abs),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
