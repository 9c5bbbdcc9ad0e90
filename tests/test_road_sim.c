/*
 * test_road_sim.c - friction changes in the running model: the
 * crossing instant of each wheel on a straight coast against the analytic
 * one, the ramp of road.transition_m, the analytic wheel variant's crossing
 * at its macro steps, a uniform segment list giving the uniform run.
 */
#include <math.h>
#include <string.h>

#include "preset.h"
#include "road.h"
#include "testutil.h"

#define KPH 50.0
#define V0 (KPH / 3.6)

typedef struct {
	double t_prev;          /* time of the previous sample          */
	double mu_old, mu_new;
	double t_cross[4];      /* analytic crossing instants           */
	double tol;             /* how late the model may switch        */
	int n, bad;
	double t_road[4];       /* last t_road_s seen                   */
	double vmin, vmax;
} cross_ctx;

static void on_sample(void *vctx, const sim_sample *s, const sim *sm)
{
	cross_ctx *c = vctx;
	(void)sm;
	c->n++;
	c->vmin = fmin(c->vmin, s->V_mps);
	c->vmax = fmax(c->vmax, s->V_mps);
	for (int k = 0; k < 4; k++) {
		/* no wheel sees the new friction before its crossing, and every
		 * wheel sees it once the crossing (plus the tolerance) is past */
		if (s->t_s < c->t_cross[k] && s->w[k].mu != c->mu_old)
			c->bad++;
		if (s->t_s > c->t_cross[k] + c->tol && s->w[k].mu != c->mu_new)
			c->bad++;
		c->t_road[k] = s->w[k].t_road_s;
	}
	c->t_prev = s->t_s;
}

static void cross_init(cross_ctx *c, const absim_params *p, double x_boundary, double t0,
                       double tol)
{
	memset(c, 0, sizeof *c);
	c->vmin = INFINITY;
	c->vmax = -INFINITY;
	c->mu_old = p->mu;
	c->mu_new = p->road.both.mu[0];
	c->tol = tol;
	for (int k = 0; k < 4; k++) {
		c->t_cross[k] = t0 + (x_boundary - road_wheel_offset(&p->vehicle, k)) / V0;
		c->t_road[k] = NAN;
	}
}

static const char *const coast[] = {
	"maneuver.radius_m=0", "maneuver.pedal_kgf=0", "maneuver.t_end_s=4",
	"road.mu=0.3", "road.segments=20:0.8", "solver.dt_out_s=0.005", NULL
};

/* IDA: every wheel's crossing within 1e-6 s of (20 - d_k) / V0, the fronts
 * (a + b) / V0 before the rears. */
static void test_crossing_ida(void **state)
{
	absim_params p;
	cross_ctx c;
	(void)state;
	test_load("default", coast, &p);
	cross_init(&c, &p, 20.0, 0.0, 0.0);
	test_run_params(&p, NULL, on_sample, &c);
	assert_int_equal(c.bad, 0);
	assert_true(c.vmax - c.vmin < 1e-9);   /* a coast at constant speed */
	for (int k = 0; k < 4; k++)
		assert_close(c.t_road[k], c.t_cross[k], 1e-6);
	assert_close(c.t_road[W_RL] - c.t_road[W_FL], (p.vehicle.a_m + p.vehicle.b_m) / V0, 1e-6);
	assert_close(c.t_road[W_RR] - c.t_road[W_FR], (p.vehicle.a_m + p.vehicle.b_m) / V0, 1e-6);
	assert_true(c.t_road[W_FL] < c.t_road[W_RL]);
}

/* Counted from brake onset: the wheels are at s - s(t_b) + d. */
static void test_crossing_from_brake(void **state)
{
	absim_params p;
	cross_ctx c;
	const char *const more[] = { "road.segments_from=brake", "road.segments=5:0.8", NULL };
	(void)state;
	test_load("default", coast, &p);
	for (int i = 0; more[i]; i++) {
		char err[256];
		assert_int_equal(preset_apply_set(&p, more[i], err, sizeof err), 0);
	}
	cross_init(&c, &p, 5.0, p.maneuver.brake_start_s, 0.0);
	test_run_params(&p, NULL, on_sample, &c);
	assert_int_equal(c.bad, 0);
	for (int k = 0; k < 4; k++)
		assert_close(c.t_road[k], c.t_cross[k], 1e-6);
}

/* The analytic variant finds a crossing at the end of the macro step that
 * holds it: no earlier, at most h_a later. */
static void test_crossing_analytic(void **state)
{
	absim_params p;
	cross_ctx c;
	char err[256];
	(void)state;
	test_load("default", coast, &p);
	assert_int_equal(preset_apply_set(&p, "solver.wheel=analytic", err, sizeof err), 0);
	cross_init(&c, &p, 20.0, 0.0, p.solver.h_analytic_s);
	test_run_params(&p, NULL, on_sample, &c);
	assert_int_equal(c.bad, 0);
	for (int k = 0; k < 4; k++) {
		assert_true(c.t_road[k] >= c.t_cross[k] - 1e-9);
		assert_true(c.t_road[k] <= c.t_cross[k] + p.solver.h_analytic_s + 1e-9);
	}
}

typedef struct {
	double a, T, S, mu0, mu1;
	double worst;
	int inside;
} ramp_ctx;

static void on_ramp(void *vctx, const sim_sample *s, const sim *sm)
{
	ramp_ctx *c = vctx;
	(void)sm;
	double x = V0 * s->t_s + c->a;    /* FL's road coordinate */
	double want = x < c->S ? c->mu0
	              : x < c->S + c->T ? c->mu0 + (c->mu1 - c->mu0) * (x - c->S) / c->T
	              : c->mu1;
	if (x > c->S && x < c->S + c->T)
		c->inside++;
	c->worst = fmax(c->worst, fabs(s->w[W_FL].mu - want));
}

/* A ramp: mu follows the position continuously between S and S + T. */
static void test_ramp(void **state)
{
	absim_params p;
	ramp_ctx c = { 0 };
	char err[256];
	(void)state;
	test_load("default", coast, &p);
	assert_int_equal(preset_apply_set(&p, "road.transition_m=5", err, sizeof err), 0);
	c.a = p.vehicle.a_m;
	c.T = 5.0;
	c.S = 20.0;
	c.mu0 = 0.3;
	c.mu1 = 0.8;
	test_run_params(&p, NULL, on_ramp, &c);
	assert_true(c.inside > 50);    /* 0.36 s in the ramp at 5 ms */
	assert_true(c.worst < 1e-6);
}

/* A segment list that repeats the road's friction is the uniform road:
 * the same samples, number for number. */
typedef struct {
	int n;
	sim_sample s[2048];
} keep_ctx;

static void on_keep(void *vctx, const sim_sample *s, const sim *sm)
{
	keep_ctx *c = vctx;
	(void)sm;
	if (c->n < 2048)
		c->s[c->n++] = *s;
}

static keep_ctx ka, kb;

static void test_uniform_segments(void **state)
{
	absim_params p, q;
	char err[256];
	(void)state;
	test_load("fig3-7-abs", NULL, &p);
	q = p;
	assert_int_equal(preset_apply_set(&q, "road.segments=0:0.3 25:0.3", err, sizeof err), 0);
	assert_int_equal(preset_apply_set(&q, "road.mu_left=0.3", err, sizeof err), 0);
	memset(&ka, 0, sizeof ka);
	memset(&kb, 0, sizeof kb);
	test_run_params(&p, NULL, on_keep, &ka);
	test_run_params(&q, NULL, on_keep, &kb);
	assert_int_equal(ka.n, kb.n);
	for (int i = 0; i < ka.n; i++) {
		assert_true(ka.s[i].X_m == kb.s[i].X_m);
		assert_true(ka.s[i].r_radps == kb.s[i].r_radps);
		for (int k = 0; k < 4; k++)
			assert_true(ka.s[i].w[k].p_Pa == kb.s[i].w[k].p_Pa);
	}
}

/* The path driver holds the circle of onset: with ABS on the wet turn
 * (fig3-7-abs) the final path deviation is a fraction of the open-loop
 * one; coasting on the circle (no pedal) it hardly corrects at all. */
static void test_driver_circle(void **state)
{
	summary_values open_v, path_v, coast_v;
	const char *const path[] = { "driver.mode=path", NULL };
	const char *const coast_sets[] = { "driver.mode=path", "maneuver.pedal_kgf=0",
	                                   "maneuver.t_end_s=8", NULL };
	(void)state;
	test_run("fig3-7-abs", NULL, &open_v, NULL, NULL);
	test_run("fig3-7-abs", path, &path_v, NULL, NULL);
	assert_true(fabs(open_v.path_deviation_m) > 1.0);
	assert_true(fabs(path_v.path_deviation_m) < 0.25 * fabs(open_v.path_deviation_m));
	assert_true(open_v.hw_correction_max_deg == 0.0);
	assert_true(path_v.hw_correction_max_deg > 10.0);
	test_run("fig3-7", coast_sets, &coast_v, NULL, NULL);
	assert_true(coast_v.hw_correction_max_deg < 3.0);
	assert_true(fabs(coast_v.path_deviation_1s_m) < 0.05);
}

typedef struct {
	double ratio, rate, t_prev, hw_prev, worst_rate, worst_lock, worst_open;
	int n, path;
} hw_ctx;

static void on_hw(void *vctx, const sim_sample *s, const sim *sm)
{
	hw_ctx *c = vctx;
	(void)sm;
	if (c->n++ > 0 && s->t_s > c->t_prev)
		c->worst_rate = fmax(c->worst_rate, fabs(s->steer_hw_deg - c->hw_prev) /
		                                    (s->t_s - c->t_prev));
	c->worst_lock = fmax(c->worst_lock, fabs(s->steer_hw_deg) - 40.0 * c->ratio);
	c->worst_open = fmax(c->worst_open, fabs(s->steer_hw_deg -
	                                         s->delta_rad * 180.0 / M_PI * c->ratio));
	c->t_prev = s->t_s;
	c->hw_prev = s->steer_hw_deg;
}

/* The hand wheel moves at most at its rate limit, stays within the lock,
 * and is always the road-wheel angle times the steering ratio. */
static void test_driver_limits(void **state)
{
	hw_ctx c = { 0 };
	const char *const sets[] = { "driver.hw_rate_degps=200", "driver.steering_ratio=15",
	                             "solver.dt_out_s=0.005", NULL };
	(void)state;
	c.ratio = 15.0;
	test_run("split-mu", sets, NULL, on_hw, &c);
	assert_true(c.worst_rate <= 200.0 * (1.0 + 1e-9));
	assert_true(c.worst_rate > 150.0);       /* the limit is reached */
	assert_true(c.worst_lock <= 1e-9);
	assert_true(c.worst_open < 1e-9);
}

/* The two wheel integrators agree on the road presets (the analytic one
 * switches friction up to h_a late, the driver runs in both). */
static void test_integrators_agree(void **state)
{
	static const char *const presets[] = {
		"split-mu-abs", "mu-jump-high-low-abs", "mu-jump-low-high-abs"
	};
	const char *const analytic[] = { "solver.wheel=analytic", NULL };
	(void)state;
	for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++) {
		summary_values a, b;
		test_run(presets[i], NULL, &a, NULL, NULL);
		test_run(presets[i], analytic, &b, NULL, NULL);
		assert_true(a.stopped && b.stopped);
		assert_rel(b.stop_time_s, a.stop_time_s, 0.01);
		assert_rel(b.stopping_distance_m, a.stopping_distance_m, 0.01);
		for (int k = 0; k < 4; k++)
			assert_rel(b.mu_wheel_mean[k], a.mu_wheel_mean[k], 0.01);
		assert_close(b.hw_correction_max_deg, a.hw_correction_max_deg,
		             0.02 * a.hw_correction_max_deg + 1e-9);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_crossing_ida),
		cmocka_unit_test(test_crossing_from_brake),
		cmocka_unit_test(test_crossing_analytic),
		cmocka_unit_test(test_ramp),
		cmocka_unit_test(test_uniform_segments),
		cmocka_unit_test(test_driver_circle),
		cmocka_unit_test(test_driver_limits),
		cmocka_unit_test(test_integrators_agree),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
