/*
 * test_summary.c - the metrics of doc/model.md 13.2 against hand-computed values
 * on synthetic sample streams with known answers: a car that keeps to its
 * circle while it slows at a constant rate, one that drifts out, and
 * eigenvalue histories with known unstable times.
 */
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "charts.h"
#include "summary.h"

#define R0 100.0     /* m      */
#define V0 13.888888888888889
#define TB 2.5       /* s      */
#define DT 0.01      /* s      */
#define DECEL 3.0    /* m/s^2  */

/* A point on the circle of radius R (centre (0, R), right turn, Y to the
 * right of the initial heading) after arc length s, moving at V. */
static void on_circle(sim_sample *m, double R, double s, double V)
{
	double psi = s / R;
	m->X_m = R * sin(psi);
	m->Y_m = R - R * cos(psi);
	m->psi_rad = psi;
	m->vx_mps = V;
	m->vy_mps = 0.0;
	m->V_mps = V;
	m->r_radps = V / R;
	m->ay_mps2 = V * V / R;
}

static void base_sample(sim_sample *m, double t)
{
	memset(m, 0, sizeof *m);
	m->t_s = t;
	m->braking = t >= TB - 1e-12;
	for (int k = 0; k < 4; k++)
		m->w[k].t_lock_s = NAN;
	m->stab.zeta_pair = 0.7;
	m->stab.max_re = -0.01;
	m->stab.pair_re_max = -5.0;
	m->t_stab_s = t;
}

/* Steady circle to TB, then a constant deceleration on the same circle
 * until V < 0.5 m/s; the last sample is at the exact stop instant. */
static summary *circle_run(double R_brake, const absim_params *p, double *t_stop)
{
	summary *m = summary_new();
	assert_non_null(m);
	double s = 0.0, t = 0.0;
	sim_sample smp;
	const double Vstop = 0.5;
	double ts = TB + (V0 - Vstop) / DECEL;

	for (int i = 0;; i++) {
		t = i * DT;
		if (t > ts)
			t = ts;
		double V = t <= TB ? V0 : V0 - DECEL * (t - TB);
		s = t <= TB ? V0 * t : V0 * TB + V0 * (t - TB) - 0.5 * DECEL * (t - TB) * (t - TB);
		base_sample(&smp, t);
		on_circle(&smp, t <= TB ? R0 : R_brake, s, V);
		if (t > TB && R_brake != R0) {
			/* drift out: a larger circle tangent at the onset point */
			double s0 = V0 * TB, psi0 = s0 / R0;
			double X0 = R0 * sin(psi0), Y0 = R0 - R0 * cos(psi0);
			double ds = s - s0, ang = ds / R_brake;
			double cx = X0 - R_brake * sin(psi0), cy = Y0 + R_brake * cos(psi0);
			smp.psi_rad = psi0 + ang;
			smp.X_m = cx + R_brake * sin(smp.psi_rad);
			smp.Y_m = cy - R_brake * cos(smp.psi_rad);
			smp.r_radps = V / R_brake;
			smp.ay_mps2 = V * V / R_brake;
		}
		assert_int_equal(summary_add(m, &smp), 0);
		if (t >= ts)
			break;
	}
	sim_stats st;
	memset(&st, 0, sizeof st);
	summary_finish(m, p, "synthetic", SIM_STOPPED, &st, p);
	*t_stop = ts;
	return m;
}

static void test_constant_deceleration_on_the_circle(void **state)
{
	absim_params p;
	double ts;
	(void)state;
	params_default(&p);
	summary *m = circle_run(R0, &p, &ts);
	const summary_values *v = summary_get(m);

	assert_true(v->stopped);
	assert_close(v->stop_time_s, ts - TB, 1e-12);
	/* Uniform deceleration: mean decel and MFDD are exactly the rate (the
	 * speed is linear in time, the trapezoid path length exact). */
	assert_close(v->mean_decel_mps2, DECEL, 1e-9);
	/* MFDD: the crossing path lengths are interpolated linearly between
	 * samples (doc/model.md 13.2) while s(t) is quadratic: error below
	 * a dt^2/8 per crossing over some 30 m, about 1e-6 relative. */
	assert_close(v->mfdd_mps2, DECEL, 1e-5);
	assert_close(v->stopping_distance_m, (V0 * V0 - 0.25) / (2 * DECEL), 1e-9);
	/* On the initial circle: no path or heading deviation, the yaw rate
	 * keeps the radius (difference 0), ratio = V(1 s)/V0. */
	assert_close(v->path_deviation_1s_m, 0.0, 1e-9);
	assert_close(v->path_deviation_m, 0.0, 1e-9);
	assert_close(v->yaw_rate_ratio_1s, (V0 - DECEL) / V0, 1e-12);
	assert_close(v->yaw_rate_diff_1s_radps, 0.0, 1e-12);
	assert_close(v->lat_accel_diff_1s_mps2, 0.0, 1e-12);
	assert_close(v->lat_accel_ratio_1s, pow((V0 - DECEL) / V0, 2), 1e-12);
	assert_close(v->heading_deviation_1s_rad, 0.0, 1e-9);
	assert_close(v->mean_decel_1s_mps2, DECEL, 1e-9);
	assert_close(v->yaw_rate_at_brake_radps, V0 / R0, 1e-12);
	assert_close(v->ay_at_brake_mps2, V0 * V0 / R0, 1e-12);
	assert_close(v->yaw_rate_0p5s_radps, (V0 - 0.5 * DECEL) / R0, 1e-12);
	for (int k = 0; k < 4; k++) {
		assert_true(isnan(v->lock_time_s[k]));
		assert_false(v->lock_after_passive[k]);
	}
	summary_free(m);
}

/* Drift-out onto a circle of twice the radius, tangent at the onset: the
 * deviation is the distance from the initial centre minus R0. */
static void test_drift_out_deviation(void **state)
{
	absim_params p;
	double ts;
	(void)state;
	params_default(&p);
	summary *m = circle_run(2 * R0, &p, &ts);
	const summary_values *v = summary_get(m);

	/* Closed form: both circles pass through the onset point with the same
	 * tangent; after arc ds on the big one the point is at distance d from
	 * the small centre with d^2 = R^2 + (2R - R)^2 ... computed directly. */
	double s0 = V0 * TB, psi0 = s0 / R0;
	double X0 = R0 * sin(psi0), Y0 = R0 - R0 * cos(psi0);
	double c1x = X0 - R0 * sin(psi0), c1y = Y0 + R0 * cos(psi0);
	double ds = V0 * 1.0 - 0.5 * DECEL, R2 = 2 * R0;
	double c2x = X0 - R2 * sin(psi0), c2y = Y0 + R2 * cos(psi0);
	double ang = psi0 + ds / R2;
	double px = c2x + R2 * sin(ang), py = c2y - R2 * cos(ang);
	double want = hypot(px - c1x, py - c1y) - R0;
	assert_true(want > 0.1);                     /* outward */
	assert_close(v->path_deviation_1s_m, want, 1e-9);
	assert_true(v->path_deviation_m > v->path_deviation_1s_m);
	assert_true(v->yaw_rate_diff_1s_radps < 0.0);   /* < 0 drifts out */
	summary_free(m);
}

/* Unstable times count the analysis grid after onset. */
static void test_unstable_times_and_damping(void **state)
{
	absim_params p;
	(void)state;
	params_default(&p);
	summary *m = summary_new();
	sim_sample smp;
	for (int i = 0; i <= 600; i++) {
		double t = i * DT;
		base_sample(&smp, t);
		on_circle(&smp, R0, V0 * t, V0);
		if (t > TB + 1e-9 && t <= TB + 0.5 + 1e-9)
			smp.stab.max_re = 0.004;       /* any eigenvalue: 50 grid points */
		if (t > TB + 1.0 + 1e-9 && t <= TB + 1.2 + 1e-9) {
			smp.stab.pair_re_max = 0.2;    /* the pair: 20 grid points */
			smp.stab.max_re = 0.2;
			smp.stab.zeta_pair = -1.0;
		}
		summary_add(m, &smp);
	}
	sim_stats st;
	memset(&st, 0, sizeof st);
	summary_finish(m, &p, "synthetic", SIM_END, &st, &p);
	const summary_values *v = summary_get(m);
	assert_false(v->stopped);
	assert_true(isnan(v->stop_time_s) && isnan(v->stopping_distance_m));
	assert_close(v->unstable_time_s, 0.70, 1e-9);
	assert_close(v->unstable_time_pair_s, 0.20, 1e-9);
	assert_close(v->min_zeta_pair, -1.0, 0.0);
	assert_close(v->max_eig_re, 0.2, 0.0);
	/* mean over the first 3 s after onset: 300 points, 20 of them -1 */
	assert_close(v->mean_zeta_pair_3s, (280 * 0.7 - 20.0) / 300.0, 1e-12);
	summary_free(m);
}

/* Ideal deceleration: the fixed point of doc/interface.md, doc/model.md guidance
 * 3.14 m/s^2 on mu 0.3 and 9.03 m/s^2 on mu 0.9. */
static void test_ideal_deceleration(void **state)
{
	absim_params p;
	(void)state;
	params_default(&p);
	p.mu = 0.3;
	assert_close(charts_ideal_decel(&p), 3.14, 0.005);
	p.mu = 0.9;
	assert_close(charts_ideal_decel(&p), 9.03, 0.005);
	/* It is a fixed point: the loads at that deceleration give it back. */
	double a = charts_ideal_decel(&p), Fz[4], F = 0.0;
	vehicle_loads(&p.vehicle, -a, 0.0, Fz);
	for (int k = 0; k < 4; k++)
		F += tire_peak_brake_coeff(&p.tire, Fz[k], p.mu, NULL) * Fz[k];
	assert_close(F / p.vehicle.mass_kg, a, 1e-6);
}

/* The ideal-deceleration memo returns exactly charts_ideal_decel's value,
 * for a repeated and for a changed road. */
static void test_ideal_memo(void **state)
{
	(void)state;
	absim_params p;
	charts_memo *m = charts_memo_new();

	assert_non_null(m);
	params_default(&p);
	for (int i = 0; i < 40; i++) {
		p.mu = 0.1 + 0.05 * (i % 20);
		assert_true(charts_ideal_decel_memo(m, &p) == charts_ideal_decel(&p));
	}
	assert_true(charts_ideal_decel_memo(NULL, &p) == charts_ideal_decel(&p));
	charts_memo_free(m);
	charts_memo_free(NULL);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_ideal_memo),
		cmocka_unit_test(test_constant_deceleration_on_the_circle),
		cmocka_unit_test(test_drift_out_deviation),
		cmocka_unit_test(test_unstable_times_and_damping),
		cmocka_unit_test(test_ideal_deceleration),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
