/*
 * procedure.c - absim test: the procedures r13h and iso7975 (procedure.h;
 * each check in words: man absim(1), PROCEDURES).
 *
 * Every run is the preset, the user's --set assignments, then the
 * procedure's own assignments (run_spec), applied through preset_apply_set
 * and validated, so `absim run PRESET --set ...` (the --verbose lines)
 * reproduces it exactly.  A task is one run or a chain of runs that depend
 * on each other; tasks go to the fork pool (pool.h), each worker with its
 * own steer-trim and ideal-deceleration memos (as absim sweep), and send
 * back a task_out (plain bytes: one binary) followed by the command lines.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "absim.h"
#include "charts.h"
#include "numfmt.h"
#include "outfile.h"
#include "pool.h"
#include "preset.h"
#include "procedure.h"
#include "strbuf.h"
#include "summary.h"

#ifndef ABSIM_VERSION
#define ABSIM_VERSION "dev"
#endif

#define KPH (1.0 / 3.6)             /* m/s per km/h */

/* The procedure's fixed choices (man absim(1), PROCEDURES). */
#define BRAKE_AT_S 0.5              /* r13h: brake onset on the straight   */
#define T_END_S 60.0                /* r13h, iso7975: run length           */
#define BISECT_ITER 9               /* pedal bisection: 200 kgf / 2^9      */
#define LOCK_V_MIN_KPH 15.0         /* ABS wheels must not lock above      */
#define LOCK_SHORT_S 0.1            /* shorter locks are allowed           */
#define K_LOCK_V_MIN_KPH 20.0       /* k runs: a lock above this counts    */
#define JUMP_RUNUP_KPH 10.0         /* mu-jump: brake this much above      */
#define JUMP_TOL_KPH 2.0            /* crossing within this of the speed   */
#define JUMP_LH_KPH 50.0
#define R13H_V_MAX_MIN_KPH 50.0     /* 0.8 v_max >= 40 km/h, v_max >= 50   */
#define RISE_FRACTION 0.9           /* low-high: 90 % of the high level    */
#define RISE_WINDOW_S 0.1           /* trailing mean of the deceleration   */
#define RISE_LIMIT_S 1.0
#define HW_2S_LIMIT_DEG 120.0
#define HW_ALL_LIMIT_DEG 240.0
#define ISO_RADIUS_M 100.0
#define ISO_AY_FRACTION 0.8         /* a test point needs ay <= 0.8 mu g   */
#define ISO_PEDAL_SPAN 64.0         /* pedal series: full / 64 .. full     */

const char *const proc_names[] = { "r13h", "iso7975", NULL };
const char *const proc_key_names[] = {
	"test.pedal_full_kgf", "test.mu_high", "test.mu_low", "test.stops", NULL
};

/* ---- formulas ----------------------------------------------------------- */

void r13h_vehicle_of(const vehicle_params *v, r13h_vehicle *out)
{
	out->P_kg = v->mass_kg;
	out->g = ABSIM_G;
	out->E_m = v->a_m + v->b_m;
	out->h_m = v->cg_height_m;
	out->Ff_N = v->mass_kg * ABSIM_G * v->b_m / out->E_m;
	out->Fr_N = v->mass_kg * ABSIM_G * v->a_m / out->E_m;
}

double r13h_k_front(const r13h_vehicle *v, double z)
{
	double zPg = z * v->P_kg * v->g;
	return (zPg - 0.015 * v->Fr_N) / (v->Ff_N + v->h_m / v->E_m * zPg);
}

double r13h_k_rear(const r13h_vehicle *v, double z)
{
	double zPg = z * v->P_kg * v->g;
	return (zPg - 0.010 * v->Ff_N) / (v->Fr_N - v->h_m / v->E_m * zPg);
}

double r13h_k_M(const r13h_vehicle *v, double kf, double kr, double z_AL)
{
	double dF = v->h_m / v->E_m * z_AL * v->P_kg * v->g;
	return (kf * (v->Ff_N + dF) + kr * (v->Fr_N - dF)) / (v->P_kg * v->g);
}

/* ---- the trace ---------------------------------------------------------- */

void proc_trace_clear(proc_trace *tr)
{
	free(tr->p);
	memset(tr, 0, sizeof *tr);
	tr->t_b = NAN;
}

int proc_trace_push(proc_trace *tr, const proc_point *pt)
{
	if (tr->n == tr->cap) {
		size_t cap = tr->cap ? 2 * tr->cap : 1024;
		proc_point *np = realloc(tr->p, cap * sizeof *np);
		if (!np) {
			tr->oom = 1;
			return -1;
		}
		tr->p = np;
		tr->cap = cap;
	}
	proc_point q = *pt;
	if (q.braking && isnan(tr->t_b))
		tr->t_b = q.t;
	q.s = 0.0;
	if (tr->n > 0) {
		const proc_point *a = &tr->p[tr->n - 1];
		q.s = a->s + 0.5 * (a->V + q.V) * (q.t - a->t);
	}
	tr->p[tr->n++] = q;
	return 0;
}

void proc_trace_add(void *ctx, const sim_sample *s)
{
	proc_trace *tr = ctx;
	proc_point pt;

	memset(&pt, 0, sizeof pt);
	pt.t = s->t_s;
	pt.V = s->V_mps;
	pt.ax = s->ax_mps2;
	pt.r = s->r_radps;
	for (int k = 0; k < 4; k++) {
		pt.omega[k] = s->w[k].omega_radps;
		pt.mu[k] = s->w[k].mu;
	}
	pt.hw_deg = s->steer_hw_deg;
	pt.braking = s->braking;
	if (!tr->oom)
		proc_trace_push(tr, &pt);
}

/* The arc length from the start at time t (linear between samples). */
static double s_at_time(const proc_trace *tr, double t)
{
	if (tr->n == 0)
		return NAN;
	if (t <= tr->p[0].t)
		return tr->p[0].s;
	for (size_t i = 1; i < tr->n; i++) {
		const proc_point *a = &tr->p[i - 1], *b = &tr->p[i];
		if (b->t >= t)
			return a->s + (t - a->t) / (b->t - a->t) * (b->s - a->s);
	}
	return tr->p[tr->n - 1].s;
}

/* Index i of the first braking sample with V <= V_mps (i > 0 and the one
 * before above it), or 0 when none. */
static size_t crossing_index(const proc_trace *tr, double V_mps)
{
	for (size_t i = 1; i < tr->n; i++) {
		const proc_point *a = &tr->p[i - 1], *b = &tr->p[i];
		if (!b->braking)
			continue;
		if (b->V <= V_mps)
			return (a->braking || a->V > V_mps) && a->V > V_mps ? i : 0;
	}
	return 0;
}

double proc_time_at_speed(const proc_trace *tr, double V_mps)
{
	size_t i = crossing_index(tr, V_mps);
	if (i == 0)
		return NAN;
	const proc_point *a = &tr->p[i - 1], *b = &tr->p[i];
	return a->t + (a->V - V_mps) / (a->V - b->V) * (b->t - a->t);
}

double proc_dist_at_speed(const proc_trace *tr, double V_mps)
{
	size_t i = crossing_index(tr, V_mps);
	if (i == 0)
		return NAN;
	const proc_point *a = &tr->p[i - 1], *b = &tr->p[i];
	/* the trapezoid from the sample before to the crossing, as s is summed */
	double t = a->t + (a->V - V_mps) / (a->V - b->V) * (b->t - a->t);
	return a->s + 0.5 * (a->V + V_mps) * (t - a->t) - s_at_time(tr, tr->t_b);
}

double proc_time_between_kph(const proc_trace *tr, double v_hi_kph, double v_lo_kph)
{
	return proc_time_at_speed(tr, v_lo_kph * KPH) - proc_time_at_speed(tr, v_hi_kph * KPH);
}

/* Time and speed where the arc length reaches s_m (first time); NaN. */
static void at_distance(const proc_trace *tr, double s_rel_m, double *t, double *V)
{
	double s_m = s_rel_m + s_at_time(tr, tr->t_b);
	*t = *V = NAN;
	for (size_t i = 1; i < tr->n; i++) {
		const proc_point *a = &tr->p[i - 1], *b = &tr->p[i];
		if (b->t > tr->t_b && a->s < s_m && b->s >= s_m) {
			double f = (s_m - a->s) / (b->s - a->s);
			*t = a->t + f * (b->t - a->t);
			*V = a->V + f * (b->V - a->V);
			return;
		}
	}
}

void proc_lock_scan(const proc_trace *tr, double omega_lock, double v_min_mps, double short_s,
                    unsigned mask, proc_locks *out)
{
	memset(out, 0, sizeof *out);
	out->long_v_kph = out->long_t_s = out->long_dur_s = NAN;
	out->long_wheel = -1;
	for (int k = 0; k < 4; k++) {
		if (!(mask & (1u << k)))
			continue;
		size_t start = 0;
		int in = 0;
		for (size_t i = 0; i <= tr->n; i++) {
			int locked = i < tr->n && tr->p[i].braking && tr->p[i].omega[k] <= omega_lock;
			if (locked && !in) {
				in = 1;
				start = i;
			} else if (!locked && in) {
				in = 0;
				const proc_point *a = &tr->p[start];
				/* the episode lasts until the first free sample (or the end) */
				double t_end = i < tr->n ? tr->p[i].t : tr->p[tr->n - 1].t;
				double dur = t_end - a->t;
				if (a->V <= v_min_mps)
					continue;
				if (dur > out->longest_s)
					out->longest_s = dur;
				if (dur > short_s || (i == tr->n && a->V > v_min_mps &&
				                      tr->p[tr->n - 1].V > v_min_mps)) {
					out->n_long++;
					if (isnan(out->long_t_s) || a->t - tr->t_b < out->long_t_s) {
						out->long_t_s = a->t - tr->t_b;
						out->long_v_kph = a->V / KPH;
						out->long_dur_s = dur;
						out->long_wheel = k;
					}
				} else {
					out->n_short++;
				}
			}
		}
	}
}

/* ---- procedure keys ------------------------------------------------------ */

void proc_setup_init(proc_setup *ps)
{
	memset(ps, 0, sizeof *ps);
	ps->pedal_full_kgf = 100.0;
	ps->mu_high = 0.8;
	ps->mu_low = 0.3;
	ps->stops = 8;
	ps->jobs = 0;
}

int proc_setup_key(proc_setup *ps, const char *as, char *err, size_t errlen)
{
	const char *eq = strchr(as, '=');
	char *end;
	double pmin, pmax;

	if (!eq) {
		snprintf(err, errlen, "--set %s: expected test.KEY=VALUE", as);
		return -1;
	}
	size_t kl = (size_t)(eq - as);
	const char *v = eq + 1;
	double x = strtod(v, &end);
	int num = end != v && *end == '\0' && isfinite(x);
	if (preset_key_limits("maneuver", "pedal_kgf", &pmin, &pmax) != 0)
		pmax = 200.0;
	if (kl == 19 && strncmp(as, "test.pedal_full_kgf", kl) == 0) {
		if (!num || !(x > 0) || x > pmax) {
			snprintf(err, errlen, "--set %s: test.pedal_full_kgf takes a force in (0, %g] kgf",
			         as, pmax);
			return -1;
		}
		ps->pedal_full_kgf = x;
	} else if ((kl == 12 && strncmp(as, "test.mu_high", kl) == 0) ||
	           (kl == 11 && strncmp(as, "test.mu_low", kl) == 0)) {
		double lo, hi;
		if (preset_key_limits("road", "mu", &lo, &hi) != 0) {
			lo = 0.01;
			hi = 2.0;
		}
		if (!num || x < lo || x > hi) {
			snprintf(err, errlen, "--set %s: a friction level in [%g, %g]", as, lo, hi);
			return -1;
		}
		if (kl == 12)
			ps->mu_high = x;
		else
			ps->mu_low = x;
	} else if (kl == 10 && strncmp(as, "test.stops", kl) == 0) {
		if (!num || x < 1 || x > 100 || x != floor(x)) {
			snprintf(err, errlen, "--set %s: test.stops takes a whole number 1 to 100", as);
			return -1;
		}
		ps->stops = (int)x;
	} else {
		snprintf(err, errlen, "--set %s: unknown procedure key (test.pedal_full_kgf, "
		         "test.mu_high, test.mu_low, test.stops)", as);
		return -1;
	}
	return 0;
}

/* ---- runs ---------------------------------------------------------------- */

#define RUN_MAX_SETS 32
#define SET_LEN 192

typedef struct {
	char set[RUN_MAX_SETS][SET_LEN];
	int n;
} run_spec;

static void spec_add(run_spec *rs, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void spec_add(run_spec *rs, const char *fmt, ...)
{
	va_list ap;
	if (rs->n >= RUN_MAX_SETS)
		return;
	va_start(ap, fmt);
	vsnprintf(rs->set[rs->n++], SET_LEN, fmt, ap);
	va_end(ap);
}

/* The fewest digits that read back as exactly x, without an exponent
 * where one is not needed ("60", not "6e+01"); the C locale. */
static void num_text(char *buf, size_t len, double x)
{
	for (int p = 1; p <= 17; p++) {
		snprintf(buf, len, "%.*g", p, x);
		if (strtod(buf, NULL) == x && !strchr(buf, 'e'))
			return;
	}
	numfmt_shortest(buf, x);
}

/* key=number, read back exactly. */
static void spec_num(run_spec *rs, const char *key, double x)
{
	char n[40];
	num_text(n, sizeof n, x);
	spec_add(rs, "%s=%s", key, n);
}

/* What a task sends back (then its command lines, one a line). */
typedef struct {
	int status;                 /* 0, EXIT_SIM, EXIT_USAGE               */
	char msg[700];
	int nruns, key_run;         /* key_run: the run the figures are from */
	/* k */
	double pedal_kgf;
	int lockable;
	double t_m_s, z;
	/* locks of the key run */
	proc_locks lk;
	double first_lock_t_s[4];   /* sim's lock times after onset; NaN     */
	int first_lock_passive[4];
	/* mu-jump */
	double boundary_m, v_cross_kph, t_cross_s;
	double rise_s, level_mps2, yaw_peak_radps;
	/* split-mu */
	double hw_2s_deg, hw_all_deg;
	/* the key run's summary */
	summary_values sv;
	double wall_s;
} task_out;

typedef enum { T_K, T_EPS, T_LOCK, T_JUMP_HL, T_JUMP_LH, T_SPLIT, T_ISO } task_kind;

typedef struct {
	task_kind kind;
	int load;                   /* 0 laden, 1 unladen                    */
	int road;                   /* 0 high, 1 low                         */
	int axle;                   /* T_K: 0 front, 1 rear                  */
	double v_kph;               /* T_LOCK, T_JUMP_HL: the speed; T_ISO   */
	int abs_on;                 /* T_ISO                                 */
	double radius_m, pedal_kgf; /* T_ISO (radius 0: the preset's turn)   */
	int point;                  /* T_ISO: index of the test point        */
} task_def;

typedef struct {
	const proc_setup *ps;
	const task_def *tasks;
	long ntasks;
	const char *abs_on;         /* the mode name of "ABS on"             */
	absim_params defaults;
	sim_trim_memo *trim;
	charts_memo *ideal;
	/* parent: the results */
	task_out *out;
	char **lines;
	int *died;
} proc_ctx;

static void command_line(const proc_ctx *c, const run_spec *rs, strbuf *b)
{
	strbuf_str(b, "absim run ");
	strbuf_shell_word(b, c->ps->preset_arg, 0);
	for (int i = 0; i < c->ps->nuser; i++) {
		strbuf_str(b, " --set ");
		strbuf_shell_word(b, c->ps->user_sets[i], 0);
	}
	for (int i = 0; i < rs->n; i++) {
		strbuf_str(b, " --set ");
		strbuf_shell_word(b, rs->set[i], 0);
	}
	strbuf_str(b, "\n");
}

typedef struct {
	summary_values sv;
	proc_trace tr;
	absim_params p;             /* as running                           */
	double t_lock[4];
	int lock_passive[4];
} run_result;

typedef struct {
	sim_sample last;
} last_ctx;

static int keep_last(void *ctx, const sim_sample *smp)
{
	((last_ctx *)ctx)->last = *smp;
	return 0;
}

/* One run: 0, or o->status and o->msg set.  Its command line goes into
 * lines; rr->tr must be empty (proc_trace_clear). */
static int do_run(proc_ctx *c, const run_spec *rs, run_result *rr, task_out *o, strbuf *lines)
{
	char err[600];
	absim_params p = c->ps->base;
	sim *s = NULL;
	summary *m = NULL;
	last_ctx lc;
	int rc = -1;

	command_line(c, rs, lines);
	o->nruns++;
	for (int i = 0; i < rs->n; i++)
		if (preset_apply_set(&p, rs->set[i], err, sizeof err) != 0) {
			o->status = EXIT_USAGE;
			snprintf(o->msg, sizeof o->msg, "%s", err);
			return -1;
		}
	if (preset_validate(&p, err, sizeof err) != 0) {
		o->status = EXIT_USAGE;
		snprintf(o->msg, sizeof o->msg, "%s", err);
		return -1;
	}
	m = summary_new();
	if (!m)
		goto oom;
	s = sim_new_memo(&p, c->trim, err, sizeof err);
	if (!s) {
		o->status = EXIT_SIM;
		snprintf(o->msg, sizeof o->msg, "simulation failed: %s", err);
		goto out;
	}
	rr->tr.t_b = p.maneuver.brake_start_s;     /* the onset, not the first sample after */
	summary_set_tap(m, proc_trace_add, &rr->tr);
	int oom = 0;
	sim_status st = summary_run(m, s, keep_last, &lc, &oom);
	if (oom || rr->tr.oom)
		goto oom;
	if (st < 0) {
		o->status = EXIT_SIM;
		snprintf(o->msg, sizeof o->msg, "simulation failed: %s: %s", sim_strerror(st),
		         sim_error(s));
		goto out;
	}
	sim_stats stats;
	sim_get_stats(s, &stats);
	summary_set_ideal_decel(m, charts_ideal_decel_memo(c->ideal, sim_params(s)));
	summary_finish(m, sim_params(s), c->ps->preset_name, st, &stats, &p);
	rr->sv = *summary_get(m);
	rr->p = *sim_params(s);
	for (int k = 0; k < 4; k++) {
		rr->t_lock[k] = lc.last.w[k].t_lock_s - rr->tr.t_b;
		rr->lock_passive[k] = lc.last.w[k].lock_passive;
	}
	rc = 0;
	goto out;
oom:
	o->status = EXIT_SIM;
	snprintf(o->msg, sizeof o->msg, "out of memory");
out:
	sim_free(s);
	summary_free(m);
	return rc;
}

/* The sets every r13h run starts with: a straight road of uniform mu,
 * braking at BRAKE_AT_S, the open driver, both axles braked, the load. */
static void spec_r13h(const proc_ctx *c, run_spec *rs, int load, double mu)
{
	const absim_params *b = &c->ps->base, *d = &c->defaults;

	spec_add(rs, "maneuver.radius_m=0");
	if (!isnan(b->maneuver.steer_deg))
		spec_add(rs, "maneuver.steer_deg=");
	if (!isnan(b->maneuver.lat_accel_mps2))
		spec_add(rs, "maneuver.lat_accel_mps2=");
	spec_num(rs, "maneuver.brake_start_s", BRAKE_AT_S);
	spec_num(rs, "maneuver.t_end_s", T_END_S);
	spec_num(rs, "road.mu", mu);
	if (!(isnan(b->road.mu_left) && isnan(d->road.mu_left)) && !(b->road.mu_left == d->road.mu_left))
		spec_add(rs, "road.mu_left=");
	if (!(isnan(b->road.mu_right) && isnan(d->road.mu_right)) && !(b->road.mu_right == d->road.mu_right))
		spec_add(rs, "road.mu_right=");
	if (b->road.both.n)
		spec_add(rs, "road.segments=");
	if (b->road.left.n)
		spec_add(rs, "road.segments_left=");
	if (b->road.right.n)
		spec_add(rs, "road.segments_right=");
	if (b->road.transition_m != d->road.transition_m)
		spec_add(rs, "road.transition_m=");
	if (b->driver.mode != DRIVER_OPEN)
		spec_add(rs, "driver.mode=open");
	if (b->brake.axles != BRAKE_AXLES_BOTH)
		spec_add(rs, "brake.axles=both");
	if (load) {
		const vehicle_params *v = &b->vehicle;
		double h = isnan(v->cg_height_unladen_m) ? v->cg_height_m : v->cg_height_unladen_m;
		spec_num(rs, "vehicle.mass_kg", v->mass_unladen_kg);
		if (h != v->cg_height_m)
			spec_num(rs, "vehicle.cg_height_m", h);
		spec_num(rs, "vehicle.yaw_inertia_kgm2", v->Iz_kgm2 * v->mass_unladen_kg / v->mass_kg);
	}
}

static double mu_of(const proc_setup *ps, int road)
{
	return road ? ps->mu_low : ps->mu_high;
}

static double v_high_kph(const proc_setup *ps)
{
	double v = 0.8 * ps->base.vehicle.v_max_kph;
	return v < 120.0 ? v : 120.0;
}

static void take_locks(task_out *o, const run_result *rr, double v_min_kph, double short_s,
                       unsigned mask)
{
	proc_lock_scan(&rr->tr, rr->p.solver.omega_lock_radps, v_min_kph * KPH, short_s, mask,
	               &o->lk);
	for (int k = 0; k < 4; k++) {
		o->first_lock_t_s[k] = rr->t_lock[k];
		o->first_lock_passive[k] = rr->lock_passive[k];
	}
	o->sv = rr->sv;
}

/* Check 1: the pedal bisected for the highest rate without lock. */
static int task_k(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines)
{
	double lo = 0.0, hi, pmin;
	unsigned mask = t->axle ? 0xCu : 0x3u;
	run_result rr, best;
	int have_best = 0, best_run = -1;

	if (preset_key_limits("maneuver", "pedal_kgf", &pmin, &hi) != 0)
		hi = 200.0;
	memset(&rr, 0, sizeof rr);
	memset(&best, 0, sizeof best);
	proc_trace_clear(&rr.tr);
	proc_trace_clear(&best.tr);
	for (int it = -1; it < BISECT_ITER; it++) {
		double pedal = it < 0 ? hi : 0.5 * (lo + hi);
		run_spec rs = { .n = 0 };
		spec_r13h(c, &rs, t->load, mu_of(c->ps, t->road));
		spec_add(&rs, "abs.mode=off");
		spec_add(&rs, "brake.axles=%s", t->axle ? "rear" : "front");
		spec_num(&rs, "maneuver.speed_kph", 50.0);
		spec_num(&rs, "maneuver.pedal_kgf", pedal);
		proc_trace_clear(&rr.tr);
		if (do_run(c, &rs, &rr, o, lines) != 0)
			goto fail;
		proc_locks lk;
		proc_lock_scan(&rr.tr, rr.p.solver.omega_lock_radps, K_LOCK_V_MIN_KPH * KPH, 0.0,
		               mask, &lk);
		int locked = lk.n_long > 0;
		if (it < 0) {
			o->lockable = locked;
			if (!locked) {
				o->pedal_kgf = pedal;
				best_run = o->nruns - 1;
				proc_trace_clear(&best.tr);
				best = rr;
				memset(&rr.tr, 0, sizeof rr.tr);
				have_best = 1;
				break;
			}
			continue;
		}
		if (locked) {
			hi = pedal;
		} else {
			lo = pedal;
			o->pedal_kgf = pedal;
			best_run = o->nruns - 1;
			proc_trace_clear(&best.tr);
			best = rr;
			memset(&rr.tr, 0, sizeof rr.tr);
			proc_trace_clear(&rr.tr);
			have_best = 1;
		}
	}
	if (!have_best) {
		o->pedal_kgf = NAN;
		o->t_m_s = o->z = NAN;
	} else {
		o->key_run = best_run;
		o->t_m_s = proc_time_between_kph(&best.tr, 40.0, 20.0);
		o->z = R13H_C_40_20 / o->t_m_s;
		o->sv = best.sv;
	}
	proc_trace_clear(&rr.tr);
	proc_trace_clear(&best.tr);
	return 0;
fail:
	proc_trace_clear(&rr.tr);
	proc_trace_clear(&best.tr);
	return -1;
}

/* A single ABS run at full pedal: check 2 (sudden = 0: the preset's pedal
 * rise), 3 and the others (sudden = 1: a step). */
static void spec_abs_stop(const proc_ctx *c, run_spec *rs, int load, double mu, double v_kph,
                          int sudden)
{
	spec_r13h(c, rs, load, mu);
	spec_add(rs, "abs.mode=%s", c->abs_on);
	spec_num(rs, "maneuver.speed_kph", v_kph);
	spec_num(rs, "maneuver.pedal_kgf", c->ps->pedal_full_kgf);
	if (sudden)
		spec_num(rs, "maneuver.pedal_tau_s", 0.0);
}

static int task_eps(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines)
{
	run_spec rs = { .n = 0 };
	run_result rr;
	memset(&rr, 0, sizeof rr);
	proc_trace_clear(&rr.tr);
	spec_abs_stop(c, &rs, t->load, mu_of(c->ps, t->road), 55.0, 0);
	if (do_run(c, &rs, &rr, o, lines) != 0) {
		proc_trace_clear(&rr.tr);
		return -1;
	}
	o->t_m_s = proc_time_between_kph(&rr.tr, 45.0, 15.0);
	o->z = R13H_C_45_15 / o->t_m_s;
	take_locks(o, &rr, LOCK_V_MIN_KPH, LOCK_SHORT_S, 0xFu);
	proc_trace_clear(&rr.tr);
	return 0;
}

static int task_lock(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines)
{
	run_spec rs = { .n = 0 };
	run_result rr;
	memset(&rr, 0, sizeof rr);
	proc_trace_clear(&rr.tr);
	spec_abs_stop(c, &rs, t->load, mu_of(c->ps, t->road), t->v_kph, 1);
	if (do_run(c, &rs, &rr, o, lines) != 0) {
		proc_trace_clear(&rr.tr);
		return -1;
	}
	take_locks(o, &rr, LOCK_V_MIN_KPH, LOCK_SHORT_S, 0xFu);
	proc_trace_clear(&rr.tr);
	return 0;
}

/* Check 4: a preliminary stop on the first surface finds where the car is
 * at the crossing speed; the boundary goes there plus a (the front axle
 * crosses first), measured from brake onset. */
static int task_jump(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines)
{
	int hl = t->kind == T_JUMP_HL;
	double mu1 = hl ? c->ps->mu_high : c->ps->mu_low, mu2 = hl ? c->ps->mu_low : c->ps->mu_high;
	double v = hl ? t->v_kph : JUMP_LH_KPH, v0 = v + JUMP_RUNUP_KPH;
	double a_m = c->ps->base.vehicle.a_m;
	run_spec rs = { .n = 0 };
	run_result rr;
	char seg[96], n1[40], n2[40];
	int rc = -1;

	memset(&rr, 0, sizeof rr);
	proc_trace_clear(&rr.tr);
	spec_abs_stop(c, &rs, t->load, mu1, v0, 1);
	if (do_run(c, &rs, &rr, o, lines) != 0)
		goto out;
	double s_v = proc_dist_at_speed(&rr.tr, v * KPH);
	if (isnan(s_v)) {
		o->status = EXIT_SIM;
		snprintf(o->msg, sizeof o->msg, "the preliminary run never slowed to %g km/h", v);
		goto out;
	}
	o->boundary_m = s_v + a_m;
	if (!hl) {
		/* the high-mu level: the same stop on the second surface alone */
		run_spec ref = { .n = 0 };
		proc_trace_clear(&rr.tr);
		spec_abs_stop(c, &ref, t->load, mu2, v, 1);
		if (do_run(c, &ref, &rr, o, lines) != 0)
			goto out;
		o->level_mps2 = (45.0 - 15.0) * KPH / proc_time_between_kph(&rr.tr, 45.0, 15.0);
	}
	num_text(n1, sizeof n1, o->boundary_m);
	num_text(n2, sizeof n2, mu2);
	snprintf(seg, sizeof seg, "road.segments=%s:%s", n1, n2);
	spec_add(&rs, "%s", seg);
	spec_add(&rs, "road.segments_from=brake");
	proc_trace_clear(&rr.tr);
	if (do_run(c, &rs, &rr, o, lines) != 0)
		goto out;
	o->key_run = o->nruns - 1;
	take_locks(o, &rr, LOCK_V_MIN_KPH, LOCK_SHORT_S, 0xFu);
	at_distance(&rr.tr, o->boundary_m - a_m, &o->t_cross_s, &o->v_cross_kph);
	o->v_cross_kph /= KPH;
	/* the friction the front left wheel reports must change there */
	for (size_t i = 1; i < rr.tr.n; i++)
		if (rr.tr.p[i].mu[0] != rr.tr.p[0].mu[0]) {
			if (!(rr.tr.p[i].t >= o->t_cross_s && rr.tr.p[i - 1].t < o->t_cross_s + 1e-9)) {
				o->status = EXIT_SIM;
				snprintf(o->msg, sizeof o->msg, "the front wheel saw the new friction "
				         "at %.4f s, the crossing was computed at %.4f s", rr.tr.p[i].t,
				         o->t_cross_s);
				goto out;
			}
			break;
		}
	o->t_cross_s -= rr.tr.t_b;
	o->rise_s = NAN;
	o->yaw_peak_radps = 0.0;
	for (size_t i = 0; i < rr.tr.n; i++) {
		const proc_point *q = &rr.tr.p[i];
		if (!q->braking || q->t - rr.tr.t_b < o->t_cross_s)
			continue;
		if (fabs(q->r) > o->yaw_peak_radps)
			o->yaw_peak_radps = fabs(q->r);
		if (hl || !isnan(o->rise_s))
			continue;
		double sum = 0.0;
		int n = 0;
		for (size_t j = i + 1; j-- > 0 && rr.tr.p[j].t > q->t - RISE_WINDOW_S - 1e-9;) {
			sum += -rr.tr.p[j].ax;
			n++;
		}
		if (n > 0 && sum / n >= RISE_FRACTION * o->level_mps2)
			o->rise_s = q->t - rr.tr.t_b - o->t_cross_s;
	}
	rc = 0;
out:
	proc_trace_clear(&rr.tr);
	return rc;
}

static int task_split(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines)
{
	run_spec rs = { .n = 0 };
	run_result rr;
	memset(&rr, 0, sizeof rr);
	proc_trace_clear(&rr.tr);
	spec_abs_stop(c, &rs, t->load, c->ps->mu_high, 50.0, 1);
	spec_num(&rs, "road.mu_left", c->ps->mu_high);
	spec_num(&rs, "road.mu_right", c->ps->mu_low);
	spec_add(&rs, "driver.mode=path");
	if (do_run(c, &rs, &rr, o, lines) != 0) {
		proc_trace_clear(&rr.tr);
		return -1;
	}
	take_locks(o, &rr, LOCK_V_MIN_KPH, LOCK_SHORT_S, 0xFu);
	o->t_m_s = proc_time_between_kph(&rr.tr, 45.0, 15.0);
	o->z = R13H_C_45_15 / o->t_m_s;
	double hw0 = NAN;
	o->hw_2s_deg = o->hw_all_deg = 0.0;
	for (size_t i = 0; i < rr.tr.n; i++) {
		const proc_point *q = &rr.tr.p[i];
		if (!q->braking)
			continue;
		if (isnan(hw0))
			hw0 = q->hw_deg;
		double d = fabs(q->hw_deg - hw0);
		if (d > o->hw_all_deg)
			o->hw_all_deg = d;
		if (q->t - rr.tr.t_b <= 2.0 + 1e-9 && d > o->hw_2s_deg)
			o->hw_2s_deg = d;
	}
	proc_trace_clear(&rr.tr);
	return 0;
}

static int task_iso(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines)
{
	run_spec rs = { .n = 0 };
	run_result rr;
	const absim_params *b = &c->ps->base;
	memset(&rr, 0, sizeof rr);
	proc_trace_clear(&rr.tr);
	if (t->radius_m > 0) {
		spec_num(&rs, "maneuver.radius_m", t->radius_m);
		spec_num(&rs, "maneuver.speed_kph", t->v_kph);
		if (!isnan(b->maneuver.steer_deg))
			spec_add(&rs, "maneuver.steer_deg=");
		if (!isnan(b->maneuver.lat_accel_mps2))
			spec_add(&rs, "maneuver.lat_accel_mps2=");
	}
	if (b->driver.mode != DRIVER_OPEN)
		spec_add(&rs, "driver.mode=open");
	spec_add(&rs, "abs.mode=%s", t->abs_on ? c->abs_on : "off");
	spec_num(&rs, "maneuver.pedal_kgf", t->pedal_kgf);
	spec_num(&rs, "maneuver.t_end_s", b->maneuver.brake_start_s + T_END_S);
	if (do_run(c, &rs, &rr, o, lines) != 0) {
		proc_trace_clear(&rr.tr);
		return -1;
	}
	o->sv = rr.sv;
	o->pedal_kgf = t->pedal_kgf;
	proc_trace_clear(&rr.tr);
	return 0;
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int work(void *ctx, long id, char **out, size_t *len)
{
	proc_ctx *c = ctx;
	const task_def *t = &c->tasks[id];
	task_out o;
	strbuf lines = { 0 };
	double t0 = now_s();

	memset(&o, 0, sizeof o);
	o.key_run = 0;
	switch (t->kind) {
	case T_K: task_k(c, t, &o, &lines); break;
	case T_EPS: task_eps(c, t, &o, &lines); break;
	case T_LOCK: task_lock(c, t, &o, &lines); break;
	case T_JUMP_HL:
	case T_JUMP_LH: task_jump(c, t, &o, &lines); break;
	case T_SPLIT: task_split(c, t, &o, &lines); break;
	case T_ISO: task_iso(c, t, &o, &lines); break;
	}
	o.wall_s = now_s() - t0;
	if (o.key_run == 0 && o.nruns > 0 && t->kind != T_K)
		o.key_run = o.nruns - 1;
	if (lines.oom) {
		free(lines.s);
		return -1;
	}
	*len = sizeof o + lines.len;
	*out = malloc(*len + 1);
	if (!*out) {
		free(lines.s);
		return -1;
	}
	memcpy(*out, &o, sizeof o);
	if (lines.len)
		memcpy(*out + sizeof o, lines.s, lines.len);
	free(lines.s);
	return 0;
}

static void done(void *ctx, long id, const char *data, size_t len, int died)
{
	proc_ctx *c = ctx;
	if (!data || len < sizeof(task_out)) {
		c->died[id] = died ? died : -1;
		return;
	}
	memcpy(&c->out[id], data, sizeof(task_out));
	c->lines[id] = malloc(len - sizeof(task_out) + 1);
	if (c->lines[id]) {
		memcpy(c->lines[id], data + sizeof(task_out), len - sizeof(task_out));
		c->lines[id][len - sizeof(task_out)] = '\0';
	}
}

/* Line i (0-based) of the task's command lines, into b (no newline). */
static void run_line(const proc_ctx *c, long id, int i, strbuf *b)
{
	const char *s = c->lines[id];
	for (; s && i > 0; i--) {
		s = strchr(s, '\n');
		if (s)
			s++;
	}
	if (!s || !*s)
		return;
	const char *e = strchr(s, '\n');
	strbuf_add(b, s, e ? (size_t)(e - s) : strlen(s));
}

/* Run every task; the exit status of a failure (message printed), else 0. */
static int run_tasks(proc_ctx *c)
{
	char err[512];
	long *ids = malloc((size_t)c->ntasks * sizeof *ids);
	c->out = calloc((size_t)c->ntasks, sizeof *c->out);
	c->lines = calloc((size_t)c->ntasks, sizeof *c->lines);
	c->died = calloc((size_t)c->ntasks, sizeof *c->died);
	if (!ids || !c->out || !c->lines || !c->died) {
		free(ids);
		fprintf(stderr, "absim: test: out of memory\n");
		return EXIT_SIM;
	}
	for (long i = 0; i < c->ntasks; i++) {
		ids[i] = i;
		c->died[i] = 0;
		c->out[i].status = -1;
	}
	params_default(&c->defaults);
	c->abs_on = abs_mode_name(c->ps->base.abs.mode == ABS_OFF ? ABS_FIXED : c->ps->base.abs.mode);
	c->trim = sim_trim_memo_new();
	c->ideal = charts_memo_new();
	int jobs = c->ps->jobs > 0 ? c->ps->jobs : pool_default_jobs();
	if (jobs > c->ntasks)
		jobs = (int)c->ntasks;
	pool_config pc = {
		.jobs = jobs, .work = work, .work_ctx = c, .done = done, .done_ctx = c,
		.tick = NULL, .tick_ctx = NULL, .tick_ms = 1000, .stop = NULL,
	};
	int pr = pool_run(&pc, ids, c->ntasks, err, sizeof err);
	sim_trim_memo_free(c->trim);
	charts_memo_free(c->ideal);
	free(ids);
	if (pr != 0) {
		fprintf(stderr, "absim: test: %s\n", err);
		return EXIT_SIM;
	}
	/* the first failure, in task order */
	int rc = 0;
	for (long i = 0; i < c->ntasks; i++) {
		const task_out *o = &c->out[i];
		if (c->died[i]) {
			fprintf(stderr, "absim: test: a worker died (status %d) running task %ld\n",
			        c->died[i], i);
			return EXIT_SIM;
		}
		if (o->status > 0) {
			strbuf b = { 0 };
			run_line(c, i, o->nruns - 1, &b);
			fprintf(stderr, "absim: test: %s: %s\n  in: %s\n", c->ps->preset_name, o->msg,
			        b.s ? b.s : "?");
			free(b.s);
			if (rc == 0 || o->status < rc)
				rc = o->status;
		}
	}
	return rc;
}

static void free_tasks(proc_ctx *c)
{
	for (long i = 0; c->lines && i < c->ntasks; i++)
		free(c->lines[i]);
	free(c->lines);
	free(c->out);
	free(c->died);
}

/* ---- checks: one line each, and the JSON ---------------------------------- */

enum { V_INFO = 0, V_PASS = 1, V_FAIL = 2 };
#define MAX_FIGS 12

typedef struct {
	char id[8];
	const char *load, *road;
	char what[200];
	char limit[64];
	int verdict;
	const char *bound;          /* NULL, "lower", "upper"                  */
	double value;
	int nfig;
	const char *fig_name[MAX_FIGS];
	double fig[MAX_FIGS];
	long task;                  /* the run the figures are from; -1 none   */
	int run;
} check;

typedef struct {
	check *c;
	int n, cap;
	int oom;
} checklist;

static check *add_check(checklist *l, const char *id, const char *load, const char *road)
{
	if (l->n == l->cap) {
		int cap = l->cap ? 2 * l->cap : 64;
		check *nc = realloc(l->c, (size_t)cap * sizeof *nc);
		if (!nc) {
			l->oom = 1;
			return NULL;
		}
		l->c = nc;
		l->cap = cap;
	}
	check *k = &l->c[l->n++];
	memset(k, 0, sizeof *k);
	snprintf(k->id, sizeof k->id, "%s", id);
	k->load = load;
	k->road = road;
	k->value = NAN;
	k->task = -1;
	return k;
}

static void fig(check *k, const char *name, double v)
{
	if (k->nfig < MAX_FIGS) {
		k->fig_name[k->nfig] = name;
		k->fig[k->nfig++] = v;
	}
}

static void jstr(FILE *f, const char *s)
{
	fputc('"', f);
	for (; *s; s++) {
		if (*s == '"' || *s == '\\')
			fprintf(f, "\\%c", *s);
		else if ((unsigned char)*s < 0x20)
			fprintf(f, "\\u%04x", (unsigned char)*s);
		else
			fputc(*s, f);
	}
	fputc('"', f);
}

static void jnum(FILE *f, double x)
{
	char b[NUMFMT_BUFSZ];
	numfmt_shortest(b, x);
	fputs(b, f);
}

static const char *verdict_name(int v)
{
	return v == V_PASS ? "PASS" : v == V_FAIL ? "FAIL" : "-";
}

static void print_checks(const checklist *l, FILE *out)
{
	fprintf(out, "%-3s %-8s %-4s %-72s %-30s %s\n", "chk", "load", "road", "measured",
	        "limit", "verdict");
	for (int i = 0; i < l->n; i++) {
		const check *k = &l->c[i];
		fprintf(out, "%-3s %-8s %-4s %-72s %-30s %s\n", k->id, k->load, k->road, k->what,
		        k->limit[0] ? k->limit : "-", verdict_name(k->verdict));
	}
}

static int write_json(const proc_ctx *c, const checklist *l, const char *proc, int verdict,
                      const char *extra_key, void (*extra)(const proc_ctx *, FILE *))
{
	char err[1200];
	const proc_setup *ps = c->ps;
	outfile *o = outfile_open(ps->json_path, err, sizeof err);
	if (!o) {
		fprintf(stderr, "absim: %s\n", err);
		return EXIT_IO;
	}
	FILE *f = outfile_stream(o);
	fputs("{\n  \"procedure\": ", f);
	jstr(f, proc);
	fputs(",\n  \"preset\": ", f);
	jstr(f, ps->preset_name);
	fputs(",\n  \"verdict\": ", f);
	jstr(f, verdict == V_FAIL ? "FAIL" : verdict == V_PASS ? "PASS" : "-");
	fputs(",\n  \"abs_mode\": ", f);
	jstr(f, c->abs_on);
	fputs(",\n  \"pedal_full_kgf\": ", f);
	jnum(f, ps->pedal_full_kgf);
	fputs(",\n  \"mu_high\": ", f);
	jnum(f, ps->mu_high);
	fputs(",\n  \"mu_low\": ", f);
	jnum(f, ps->mu_low);
	fputs(",\n  \"checks\": [", f);
	for (int i = 0; i < l->n; i++) {
		const check *k = &l->c[i];
		fputs(i ? ",\n    {" : "\n    {", f);
		fputs("\"check\": ", f);
		jstr(f, k->id);
		fputs(", \"load\": ", f);
		jstr(f, k->load);
		fputs(", \"road\": ", f);
		jstr(f, k->road);
		fputs(", \"measured\": ", f);
		jstr(f, k->what);
		fputs(", \"value\": ", f);
		jnum(f, k->value);
		fputs(", \"limit\": ", f);
		jstr(f, k->limit);
		fputs(", \"verdict\": ", f);
		jstr(f, verdict_name(k->verdict));
		fputs(", \"bound\": ", f);
		if (k->bound)
			jstr(f, k->bound);
		else
			fputs("null", f);
		fputs(", \"figures\": {", f);
		for (int j = 0; j < k->nfig; j++) {
			fputs(j ? ", " : "", f);
			jstr(f, k->fig_name[j]);
			fputs(": ", f);
			jnum(f, k->fig[j]);
		}
		fputs("}, \"run\": ", f);
		if (k->task >= 0) {
			strbuf b = { 0 };
			run_line(c, k->task, k->run, &b);
			jstr(f, b.s ? b.s : "");
			free(b.s);
		} else {
			fputs("null", f);
		}
		fputs("}", f);
	}
	fputs("\n  ]", f);
	if (extra) {
		fprintf(f, ",\n  \"%s\": ", extra_key);
		extra(c, f);
	}
	fputs(",\n  \"runs\": [", f);
	int first = 1;
	for (long i = 0; i < c->ntasks; i++)
		for (int r = 0; r < c->out[i].nruns; r++) {
			strbuf b = { 0 };
			run_line(c, i, r, &b);
			fputs(first ? "\n    " : ",\n    ", f);
			first = 0;
			jstr(f, b.s ? b.s : "");
			free(b.s);
		}
	fputs("\n  ]\n}\n", f);
	if (outfile_commit(o, err, sizeof err) != 0) {
		fprintf(stderr, "absim: %s\n", err);
		return EXIT_IO;
	}
	return 0;
}

static void print_runs(const proc_ctx *c, FILE *out)
{
	for (long i = 0; i < c->ntasks; i++)
		if (c->lines[i])
			fputs(c->lines[i], out);
}

/* ---- r13h ------------------------------------------------------------------ */

static const char *const load_names[] = { "laden", "unladen" };
static const char *const road_names[] = { "H", "L" };

/* Task indices of one load (nspeeds = 2: 40 km/h and the high speed). */
typedef struct {
	long k[2][2];       /* [road][axle] */
	long eps[2];
	long lock[2][2];    /* [road][speed] */
	long hl[2];         /* [speed] */
	long lh, split;
} r13h_index;

static void lock_text(const task_out *o, char *buf, size_t len)
{
	if (o->lk.n_long)
		snprintf(buf, len, "%s locked at %.1f km/h for %.2f s (%d lock%s > %.1f s)",
		         absim_wheel_uc(o->lk.long_wheel), o->lk.long_v_kph, o->lk.long_dur_s,
		         o->lk.n_long, o->lk.n_long > 1 ? "s" : "", LOCK_SHORT_S);
	else
		snprintf(buf, len, "no lock (%d short, longest %.2f s)", o->lk.n_short,
		         o->lk.longest_s);
}

static void lock_figs(check *k, const task_out *o)
{
	fig(k, "long_locks", o->lk.n_long);
	fig(k, "short_locks", o->lk.n_short);
	fig(k, "longest_lock_s", o->lk.longest_s);
	fig(k, "first_long_lock_kph", o->lk.long_v_kph);
	fig(k, "first_long_lock_t_s", o->lk.long_t_s);
	fig(k, "first_long_lock_dur_s", o->lk.long_dur_s);
	for (int w = 0; w < 4; w++) {
		static const char *const nm[4] = {
			"sim_first_lock_fl_s", "sim_first_lock_fr_s", "sim_first_lock_rl_s",
			"sim_first_lock_rr_s"
		};
		fig(k, nm[w], o->first_lock_t_s[w]);
	}
}

static void r13h_load_checks(const proc_ctx *c, const r13h_index *x, int load, checklist *l,
                             double kM_out[2], int kM_bound[2])
{
	const proc_setup *ps = c->ps;
	const char *ln = load_names[load];
	vehicle_params v = ps->base.vehicle;
	r13h_vehicle rv;
	char lt[160];

	if (load) {
		if (!isnan(v.cg_height_unladen_m))
			v.cg_height_m = v.cg_height_unladen_m;
		v.mass_kg = v.mass_unladen_kg;
	}
	r13h_vehicle_of(&v, &rv);
	for (int road = 0; road < 2; road++) {
		const char *rn = road_names[road];
		const task_out *ke = &c->out[x->eps[road]];
		double k_ax[2];
		int bound = 0;
		for (int axle = 0; axle < 2; axle++) {
			const task_out *o = &c->out[x->k[road][axle]];
			check *k = add_check(l, "1", ln, rn);
			if (!k)
				return;
			k_ax[axle] = axle ? r13h_k_rear(&rv, o->z) : r13h_k_front(&rv, o->z);
			k->value = k_ax[axle];
			k->task = x->k[road][axle];
			k->run = o->key_run;
			if (!o->lockable) {
				bound = 1;
				k->bound = "lower";
				snprintf(k->what, sizeof k->what, "k_%s >= %.3f: no lock within %.0f kgf "
				         "(z_m %.3f, t_m %.3f s)", axle ? "r" : "f", k_ax[axle],
				         o->pedal_kgf, o->z, o->t_m_s);
			} else {
				snprintf(k->what, sizeof k->what, "k_%s = %.3f (z_m %.3f at %.1f kgf, "
				         "t_m %.3f s 40-20 km/h)", axle ? "r" : "f", k_ax[axle], o->z,
				         o->pedal_kgf, o->t_m_s);
			}
			fig(k, "k", k_ax[axle]);
			fig(k, "z_m", o->z);
			fig(k, "t_m_s", o->t_m_s);
			fig(k, "pedal_kgf", o->pedal_kgf);
			fig(k, "lock_reached", o->lockable);
		}
		double kM = r13h_k_M(&rv, k_ax[0], k_ax[1], ke->z);
		kM_out[road] = kM;
		kM_bound[road] = bound;
		check *k = add_check(l, "1", ln, rn);
		if (!k)
			return;
		k->value = kM;
		k->bound = bound ? "lower" : NULL;
		snprintf(k->what, sizeof k->what, "k_M %s %.3f (k_f F_fdyn + k_r F_rdyn)/(P g), "
		         "z_AL %.3f", bound ? ">=" : "=", kM, ke->z);
		fig(k, "k_M", kM);
		fig(k, "k_f", k_ax[0]);
		fig(k, "k_r", k_ax[1]);
		fig(k, "z_AL", ke->z);
		/* check 2 */
		double eps = ke->z / kM;
		k = add_check(l, "2", ln, rn);
		if (!k)
			return;
		k->value = eps;
		k->bound = bound ? "upper" : NULL;
		k->task = x->eps[road];
		k->run = ke->key_run;
		if (bound)
			snprintf(k->what, sizeof k->what, "epsilon <= %.3f, an upper bound (z_AL %.3f, "
			         "t_m %.3f s 45-15 km/h)", eps, ke->z, ke->t_m_s);
		else
			snprintf(k->what, sizeof k->what, "epsilon = z_AL/k_M = %.3f (z_AL %.3f, t_m %.3f s "
			         "45-15 km/h)", eps, ke->z, ke->t_m_s);
		snprintf(k->limit, sizeof k->limit, ">= 0.75");
		k->verdict = eps >= 0.75 ? V_PASS : V_FAIL;
		fig(k, "epsilon", eps);
		fig(k, "z_AL", ke->z);
		fig(k, "t_m_s", ke->t_m_s);
		fig(k, "k_M", kM);
		/* check 3 */
		for (int sp = 0; sp < 2; sp++) {
			const task_out *o = &c->out[x->lock[road][sp]];
			k = add_check(l, "3", ln, rn);
			if (!k)
				return;
			double vk = sp ? v_high_kph(ps) : 40.0;
			lock_text(o, lt, sizeof lt);
			snprintf(k->what, sizeof k->what, "full pedal step at %.0f km/h: %s", vk, lt);
			snprintf(k->limit, sizeof k->limit, "no lock > %.1f s above %.0f km/h", LOCK_SHORT_S,
			         LOCK_V_MIN_KPH);
			k->verdict = o->lk.n_long ? V_FAIL : V_PASS;
			k->value = o->lk.n_long;
			k->task = x->lock[road][sp];
			k->run = o->key_run;
			fig(k, "speed_kph", vk);
			lock_figs(k, o);
		}
	}
	/* check 4: high to low at both speeds, low to high */
	for (int sp = 0; sp < 2; sp++) {
		const task_out *o = &c->out[x->hl[sp]];
		double vk = sp ? v_high_kph(ps) : 40.0;
		int placed = fabs(o->v_cross_kph - vk) <= JUMP_TOL_KPH;
		check *k = add_check(l, "4", ln, "H-L");
		if (!k)
			return;
		lock_text(o, lt, sizeof lt);
		snprintf(k->what, sizeof k->what, "crossing at %.1f km/h (%.1f m): %s%s",
		         o->v_cross_kph, o->boundary_m, lt, placed ? "" : " MISPLACED");
		snprintf(k->limit, sizeof k->limit, "no lock > %.1f s above %.0f km/h", LOCK_SHORT_S,
		         LOCK_V_MIN_KPH);
		k->verdict = o->lk.n_long || !placed ? V_FAIL : V_PASS;
		k->value = o->lk.n_long;
		k->task = x->hl[sp];
		k->run = o->key_run;
		fig(k, "target_kph", vk);
		fig(k, "crossing_kph", o->v_cross_kph);
		fig(k, "crossing_t_s", o->t_cross_s);
		fig(k, "boundary_m", o->boundary_m);
		lock_figs(k, o);
	}
	{
		const task_out *o = &c->out[x->lh];
		int placed = fabs(o->v_cross_kph - JUMP_LH_KPH) <= JUMP_TOL_KPH;
		check *k = add_check(l, "4", ln, "L-H");
		if (!k)
			return;
		snprintf(k->what, sizeof k->what, "crossing at %.1f km/h (%.1f m): decel at "
		         "%.0f%% of %.2f m/s^2 after %.3f s%s", o->v_cross_kph, o->boundary_m,
		         100 * RISE_FRACTION, o->level_mps2, o->rise_s, placed ? "" : " MISPLACED");
		snprintf(k->limit, sizeof k->limit, "<= %.0f s", RISE_LIMIT_S);
		k->verdict = placed && o->rise_s <= RISE_LIMIT_S ? V_PASS : V_FAIL;
		k->value = o->rise_s;
		k->task = x->lh;
		k->run = o->key_run;
		fig(k, "rise_s", o->rise_s);
		fig(k, "level_mps2", o->level_mps2);
		fig(k, "crossing_kph", o->v_cross_kph);
		fig(k, "crossing_t_s", o->t_cross_s);
		fig(k, "boundary_m", o->boundary_m);
		fig(k, "yaw_rate_peak_radps", o->yaw_peak_radps);
		k = add_check(l, "4", ln, "L-H");
		if (!k)
			return;
		snprintf(k->what, sizeof k->what, "yaw-rate peak after the crossing %.4f rad/s "
		         "(%.2f deg/s)", o->yaw_peak_radps, o->yaw_peak_radps * 180.0 / M_PI);
		k->value = o->yaw_peak_radps;
		k->task = x->lh;
		k->run = o->key_run;
		fig(k, "yaw_rate_peak_radps", o->yaw_peak_radps);
	}
	/* check 5: split-mu */
	{
		const task_out *o = &c->out[x->split];
		check *k = add_check(l, "5", ln, "H|L");
		if (!k)
			return;
		lock_text(o, lt, sizeof lt);
		snprintf(k->what, sizeof k->what, "split-mu 50 km/h, driver path: %s", lt);
		snprintf(k->limit, sizeof k->limit, "no lock > %.1f s above %.0f km/h", LOCK_SHORT_S,
		         LOCK_V_MIN_KPH);
		k->verdict = o->lk.n_long ? V_FAIL : V_PASS;
		k->value = o->lk.n_long;
		k->task = x->split;
		k->run = o->key_run;
		lock_figs(k, o);
		double kH = kM_out[0], kL = kM_out[1];
		double lim = fmax(0.75 * (4 * kL + kH) / 5.0, kL);
		int bnd = kM_bound[0] || kM_bound[1];
		k = add_check(l, "5", ln, "H|L");
		if (!k)
			return;
		snprintf(k->what, sizeof k->what, "z_MALS = %.3f (t_m %.3f s; k_H %.3f, k_L %.3f%s)",
		         o->z, o->t_m_s, kH, kL, bnd ? ", bounds" : "");
		snprintf(k->limit, sizeof k->limit, ">= %.3f %s", lim,
		         lim == kL ? "(k_L)" : "(0.75(4k_L+k_H)/5)");
		k->verdict = o->z >= lim ? V_PASS : V_FAIL;
		k->value = o->z;
		k->bound = bnd ? "limit_lower" : NULL;
		k->task = x->split;
		k->run = o->key_run;
		fig(k, "z_MALS", o->z);
		fig(k, "t_m_s", o->t_m_s);
		fig(k, "k_H", kH);
		fig(k, "k_L", kL);
		fig(k, "limit", lim);
		k = add_check(l, "5", ln, "H|L");
		if (!k)
			return;
		snprintf(k->what, sizeof k->what, "hand-wheel correction in the first 2 s %.1f deg",
		         o->hw_2s_deg);
		snprintf(k->limit, sizeof k->limit, "<= %.0f deg", HW_2S_LIMIT_DEG);
		k->verdict = o->hw_2s_deg <= HW_2S_LIMIT_DEG ? V_PASS : V_FAIL;
		k->value = o->hw_2s_deg;
		k->task = x->split;
		k->run = o->key_run;
		fig(k, "hw_correction_2s_deg", o->hw_2s_deg);
		k = add_check(l, "5", ln, "H|L");
		if (!k)
			return;
		snprintf(k->what, sizeof k->what, "hand-wheel correction over the stop %.1f deg",
		         o->hw_all_deg);
		snprintf(k->limit, sizeof k->limit, "<= %.0f deg", HW_ALL_LIMIT_DEG);
		k->verdict = o->hw_all_deg <= HW_ALL_LIMIT_DEG ? V_PASS : V_FAIL;
		k->value = o->hw_all_deg;
		k->task = x->split;
		k->run = o->key_run;
		fig(k, "hw_correction_deg", o->hw_all_deg);
	}
}

static int overall(const checklist *l)
{
	int v = V_PASS;
	for (int i = 0; i < l->n; i++)
		if (l->c[i].verdict == V_FAIL)
			v = V_FAIL;
	return v;
}

int proc_run_r13h(const proc_setup *ps, FILE *out)
{
	proc_ctx c;
	task_def tasks[64];
	r13h_index ix[2];
	long n = 0;
	int nloads = isnan(ps->base.vehicle.mass_unladen_kg) ? 1 : 2;
	checklist l = { 0 };

	if (nloads == 2 && ps->base.vehicle.mass_unladen_kg > ps->base.vehicle.mass_kg) {
		fprintf(stderr, "absim: test r13h: vehicle.mass_unladen_kg = %g is more than "
		        "vehicle.mass_kg = %g (the laden mass)\n", ps->base.vehicle.mass_unladen_kg,
		        ps->base.vehicle.mass_kg);
		return EXIT_USAGE;
	}
	/* the fixed-speed runs are at 40 and 50 km/h and the high speed is
	 * 0.8 v_max: below 50 km/h the high-speed checks ran at a speed where
	 * no lock can count (15 km/h) and passed for nothing */
	if (ps->base.vehicle.v_max_kph < R13H_V_MAX_MIN_KPH) {
		fprintf(stderr, "absim: test r13h: vehicle.v_max_kph = %g: the procedure drives at "
		        "40 and 50 km/h and at 0.8 v_max, so v_max must be at least %g km/h\n",
		        ps->base.vehicle.v_max_kph, R13H_V_MAX_MIN_KPH);
		return EXIT_USAGE;
	}
	/* t_m is timed down to 15 km/h (z_AL 45-15, k 40-20) and locks count
	 * above 15 km/h: a stop criterion at or above it made every k, z and
	 * epsilon nan (maneuver.v_stop_mps = 10) and the checks FAIL on nan */
	if (!(ps->base.maneuver.V_stop_mps < LOCK_V_MIN_KPH * KPH)) {
		fprintf(stderr, "absim: test r13h: maneuver.v_stop_mps = %g: the procedure measures "
		        "down to %g km/h (%.4g m/s), so the stop criterion must be below that\n",
		        ps->base.maneuver.V_stop_mps, LOCK_V_MIN_KPH, LOCK_V_MIN_KPH * KPH);
		return EXIT_USAGE;
	}
	if (!(ps->mu_low < ps->mu_high)) {
		fprintf(stderr, "absim: test r13h: test.mu_low = %g must be below test.mu_high = %g\n",
		        ps->mu_low, ps->mu_high);
		return EXIT_USAGE;
	}
	memset(&c, 0, sizeof c);
	memset(tasks, 0, sizeof tasks);
	c.ps = ps;
	for (int load = 0; load < nloads; load++) {
		r13h_index *x = &ix[load];
		for (int road = 0; road < 2; road++) {
			for (int axle = 0; axle < 2; axle++) {
				x->k[road][axle] = n;
				tasks[n++] = (task_def){ .kind = T_K, .load = load, .road = road, .axle = axle };
			}
			x->eps[road] = n;
			tasks[n++] = (task_def){ .kind = T_EPS, .load = load, .road = road };
			for (int sp = 0; sp < 2; sp++) {
				x->lock[road][sp] = n;
				tasks[n++] = (task_def){ .kind = T_LOCK, .load = load, .road = road,
				                         .v_kph = sp ? v_high_kph(ps) : 40.0 };
			}
		}
		for (int sp = 0; sp < 2; sp++) {
			x->hl[sp] = n;
			tasks[n++] = (task_def){ .kind = T_JUMP_HL, .load = load,
			                         .v_kph = sp ? v_high_kph(ps) : 40.0 };
		}
		x->lh = n;
		tasks[n++] = (task_def){ .kind = T_JUMP_LH, .load = load };
		x->split = n;
		tasks[n++] = (task_def){ .kind = T_SPLIT, .load = load };
	}
	c.tasks = tasks;
	c.ntasks = n;
	int rc = run_tasks(&c);
	if (rc == 0) {
		double kM[2][2];
		int kb[2][2];
		for (int load = 0; load < nloads; load++)
			r13h_load_checks(&c, &ix[load], load, &l, kM[load], kb[load]);
		if (l.oom) {
			fprintf(stderr, "absim: test: out of memory\n");
			rc = EXIT_SIM;
		}
	}
	if (rc == 0) {
		const vehicle_params *v = &ps->base.vehicle;
		if (ps->verbose)
			print_runs(&c, out);
		fprintf(out, "r13h on %s: ABS %s, full pedal %g kgf, mu %g / %g, v_max %g km/h, "
		        "laden %g kg", ps->preset_name, c.abs_on, ps->pedal_full_kgf, ps->mu_high,
		        ps->mu_low, v->v_max_kph, v->mass_kg);
		if (nloads == 2)
			fprintf(out, ", unladen %g kg", v->mass_unladen_kg);
		fputc('\n', out);
		print_checks(&l, out);
		int ov = overall(&l);
		int npass = 0, nfail = 0;
		for (int i = 0; i < l.n; i++) {
			npass += l.c[i].verdict == V_PASS;
			nfail += l.c[i].verdict == V_FAIL;
		}
		fprintf(out, "r13h: %s (%d passed, %d failed)\n", ov == V_FAIL ? "FAIL" : "PASS",
		        npass, nfail);
		if (ps->json_path)
			rc = write_json(&c, &l, "r13h", ov, NULL, NULL);
		if (rc == 0 && ov == V_FAIL)
			rc = EXIT_FAIL;
	}
	free(l.c);
	free_tasks(&c);
	return rc;
}

/* ---- iso7975 --------------------------------------------------------------- */

/* The JSON names of the summary metrics written per stop (the sweep's
 * columns of the same names). */
typedef struct {
	const char *name;
	size_t off;
} metric;

#define SV(f) { #f, offsetof(summary_values, f) }
static const metric iso_metrics[] = {
	SV(stop_time_s), SV(stopping_distance_m), SV(mean_decel_mps2), SV(mfdd_mps2),
	SV(ideal_decel_mps2), SV(decel_ratio), SV(yaw_rate_at_brake_radps),
	SV(yaw_rate_0p5s_radps), SV(yaw_rate_ratio_1s), SV(yaw_rate_diff_1s_radps),
	SV(ay_at_brake_mps2), SV(lat_accel_ratio_1s), SV(lat_accel_diff_1s_mps2),
	SV(heading_deviation_1s_rad), SV(mean_decel_1s_mps2), SV(min_zeta_pair),
	SV(mean_zeta_pair_3s), SV(max_eig_re), SV(unstable_time_s), SV(unstable_time_pair_s),
	SV(path_deviation_1s_m), SV(path_deviation_m),
};
#define NMETRICS ((int)(sizeof iso_metrics / sizeof iso_metrics[0]))

static double sv_get(const summary_values *v, int i)
{
	return *(const double *)((const char *)v + iso_metrics[i].off);
}

static void csv_key(FILE *f, double x)
{
	char b[40];
	num_text(b, sizeof b, x);
	fputs(b, f);
}

static void csv_num(FILE *f, double x)
{
	char b[NUMFMT_BUFSZ];
	numfmt_shortest(b, x);
	fputs(isfinite(x) ? b : "", f);
}

static int write_iso_csv(const proc_ctx *c)
{
	char err[1200];
	const proc_setup *ps = c->ps;
	outfile *o = outfile_open(ps->csv_path, err, sizeof err);
	if (!o) {
		fprintf(stderr, "absim: %s\n", err);
		return EXIT_IO;
	}
	FILE *f = outfile_stream(o);
	fprintf(f, "# absim %s iso7975\n# command: %s\n# cases: %ld\n", ABSIM_VERSION,
	        ps->command_line ? ps->command_line : "absim test iso7975", c->ntasks);
	fputs("id,maneuver.radius_m,maneuver.speed_kph,abs.mode,maneuver.pedal_kgf,status,"
	      "message,stopped", f);
	for (int i = 0; i < NMETRICS; i++)
		fprintf(f, ",%s", iso_metrics[i].name);
	fputs(",lock_time_s.fl,lock_time_s.fr,lock_time_s.rl,lock_time_s.rr,wall_s\n", f);
	for (long id = 0; id < c->ntasks; id++) {
		const task_def *t = &c->tasks[id];
		const task_out *r = &c->out[id];
		const absim_params *b = &ps->base;
		fprintf(f, "%ld,", id);
		csv_key(f, t->radius_m > 0 ? t->radius_m : b->maneuver.radius_m);
		fputc(',', f);
		csv_key(f, t->radius_m > 0 ? t->v_kph : b->maneuver.speed_kph);
		fprintf(f, ",%s,", t->abs_on ? c->abs_on : "off");
		csv_key(f, t->pedal_kgf);
		fprintf(f, ",ok,\"\",%s", r->sv.stopped ? "true" : "false");
		for (int i = 0; i < NMETRICS; i++) {
			fputc(',', f);
			csv_num(f, sv_get(&r->sv, i));
		}
		for (int k = 0; k < 4; k++) {
			fputc(',', f);
			csv_num(f, r->sv.lock_time_s[k]);
		}
		fputc(',', f);
		char w[NUMFMT_BUFSZ];
		numfmt_g(w, r->wall_s, 6);
		fputs(w, f);
		fputc('\n', f);
	}
	if (outfile_commit(o, err, sizeof err) != 0) {
		fprintf(stderr, "absim: %s\n", err);
		return EXIT_IO;
	}
	return 0;
}

static void iso_json(const proc_ctx *c, FILE *f)
{
	fputs("[", f);
	for (long id = 0; id < c->ntasks; id++) {
		const task_def *t = &c->tasks[id];
		const task_out *r = &c->out[id];
		fputs(id ? ",\n    {" : "\n    {", f);
		fputs("\"radius_m\": ", f);
		jnum(f, t->radius_m > 0 ? t->radius_m : c->ps->base.maneuver.radius_m);
		fputs(", \"speed_kph\": ", f);
		jnum(f, t->radius_m > 0 ? t->v_kph : c->ps->base.maneuver.speed_kph);
		fputs(", \"abs_mode\": ", f);
		jstr(f, t->abs_on ? c->abs_on : "off");
		fputs(", \"pedal_kgf\": ", f);
		jnum(f, t->pedal_kgf);
		fprintf(f, ", \"stopped\": %s", r->sv.stopped ? "true" : "false");
		for (int i = 0; i < NMETRICS; i++) {
			fprintf(f, ", \"%s\": ", iso_metrics[i].name);
			jnum(f, sv_get(&r->sv, i));
		}
		fputs(", \"run\": ", f);
		strbuf b = { 0 };
		run_line(c, id, 0, &b);
		jstr(f, b.s ? b.s : "");
		free(b.s);
		fputs("}", f);
	}
	fputs("\n  ]", f);
}

/* Stop i of 1..stops: a geometric series from pedal_full / 64 up to
 * pedal_full (one stop: pedal_full), rounded to 0.01 kgf. */
static double iso_pedal(const proc_setup *ps, int i)
{
	if (ps->stops == 1)
		return ps->pedal_full_kgf;
	double f = pow(ISO_PEDAL_SPAN, (double)(i - ps->stops) / (ps->stops - 1));
	return i == ps->stops ? ps->pedal_full_kgf : round(100.0 * ps->pedal_full_kgf * f) / 100.0;
}

int proc_run_iso7975(const proc_setup *ps, FILE *out)
{
	proc_ctx c;
	const absim_params *b = &ps->base;
	static const double ay_points[] = { 5.0, 6.0 };
	double radius[2], speed[2];
	int npoints = 0;

	for (int i = 0; i < 2; i++)
		if (ay_points[i] <= ISO_AY_FRACTION * b->mu * ABSIM_G) {
			radius[npoints] = ISO_RADIUS_M;
			speed[npoints] = round(10.0 * sqrt(ay_points[i] * ISO_RADIUS_M) / KPH) / 10.0;
			npoints++;
		}
	if (npoints == 0) {
		radius[0] = 0.0;        /* the preset's own turn */
		speed[0] = b->maneuver.speed_kph;
		npoints = 1;
	}
	long n = (long)npoints * 2 * ps->stops;
	task_def *tasks = calloc((size_t)n, sizeof *tasks);
	if (!tasks) {
		fprintf(stderr, "absim: test: out of memory\n");
		return EXIT_SIM;
	}
	long id = 0;
	for (int pt = 0; pt < npoints; pt++)
		for (int abs_on = 0; abs_on < 2; abs_on++)
			for (int i = 1; i <= ps->stops; i++)
				tasks[id++] = (task_def){ .kind = T_ISO, .abs_on = abs_on, .point = pt,
				                          .radius_m = radius[pt], .v_kph = speed[pt],
				                          .pedal_kgf = iso_pedal(ps, i) };
	memset(&c, 0, sizeof c);
	c.ps = ps;
	c.tasks = tasks;
	c.ntasks = n;
	int rc = run_tasks(&c);
	if (rc == 0) {
		if (ps->verbose)
			print_runs(&c, out);
		fprintf(out, "iso7975 on %s: braking in a turn, ABS off and %s, %d stops per point "
		        "up to %g kgf\n", ps->preset_name, c.abs_on, ps->stops, ps->pedal_full_kgf);
		fprintf(out, "%-7s %-8s %-8s %-8s %-9s %-9s %-10s %-10s %-9s %s\n", "R_m", "V_kph",
		        "ay_mps2", "ABS", "pedal", "decel", "yaw_ratio", "dev_1s_m", "stop_m",
		        "locks");
		for (long i = 0; i < n; i++) {
			const task_def *t = &tasks[i];
			const task_out *r = &c.out[i];
			char locks[16] = "";
			for (int k = 0; k < 4; k++)
				if (!isnan(r->sv.lock_time_s[k])) {
					if (locks[0])
						strcat(locks, ",");
					strcat(locks, absim_wheel_uc(k));
				}
			fprintf(out, "%-7.1f %-8.1f %-8.2f %-8s %-9.1f %-9.3f %-10.3f %-10.3f %-9.2f %s\n",
			        t->radius_m > 0 ? t->radius_m : b->maneuver.radius_m,
			        t->radius_m > 0 ? t->v_kph : b->maneuver.speed_kph,
			        r->sv.ay_at_brake_mps2, t->abs_on ? c.abs_on : "off", t->pedal_kgf,
			        r->sv.mean_decel_mps2, r->sv.yaw_rate_ratio_1s, r->sv.path_deviation_1s_m,
			        r->sv.stopping_distance_m, locks[0] ? locks : "-");
		}
		if (ps->json_path) {
			checklist l = { 0 };
			rc = write_json(&c, &l, "iso7975", V_INFO, "stops", iso_json);
		}
		if (rc == 0 && ps->csv_path)
			rc = write_iso_csv(&c);
	}
	free_tasks(&c);
	free(tasks);
	return rc;
}
