/*
 * preset_validate.c - the checks across keys (preset_validate): what no
 * single key's range can say (a step that divides another, a road whose
 * segments fit, the work of one run bounded), each failure naming the
 * key that set it last (the file's line, or the --set).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "preset_impl.h"

/* Work bounds of one run (preset_validate), each about 10 s of computing at
 * most: at the default abs.period_s (5 ms) and solver.stab_dt_s (10 ms)
 * every t_end_s up to 3600 s passes; the analytic variant at its default
 * 1 ms macro step runs up to 400 s. */
#define PRESET_MAX_TICKS 1e6

#define PRESET_MAX_RECORDS 4e5

#define PRESET_MAX_MACRO_STEPS 4e5

/* ---- cross-field checks ----------------------------------------------- */

/* x is a whole multiple n >= 1 of base, to 1e-9 relative. */
static int is_multiple(double x, double base)
{
	double n = floor(x / base + 0.5);
	return n >= 1.0 && fabs(x - n * base) <= 1e-9 * x;
}

/* Where key k was given: 2 by an override, 1 in the file, 0 default. */
static int origin_rank(const preset_origin *o, int k)
{
	if (k < 0 || !o)
		return 0;
	if (o->set[k])
		return 2;
	return o->line[k] ? 1 : 0;
}

/* A cross-field error, prefixed with where the blamed key was given: the
 * first of keys set by an override, else the one given last in the file,
 * else (all defaults) the file itself.  Returns -2. */
static int vfail(const preset_origin *o, char *err, size_t errlen,
                 const char *const *keys, const char *fmt, ...)
	__attribute__((format(printf, 5, 6)));

static int vfail(const preset_origin *o, char *err, size_t errlen,
                 const char *const *keys, const char *fmt, ...)
{
	char msg[600], who[600], sec[32];
	int best = -1, rank = 0;
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	for (int i = 0; keys[i] && o; i++) {
		const char *dot = strchr(keys[i], '.');
		snprintf(sec, sizeof sec, "%.*s", (int)(dot - keys[i]), keys[i]);
		int k = preset_key_find(sec, dot + 1);
		int r = origin_rank(o, k);
		if (r > rank || (r == 1 && rank == 1 && o->line[k] > o->line[best])) {
			best = k;
			rank = r;
		}
	}
	if (o && rank == 2) {
		preset_override_name(o->set[best], o->option[best], who, sizeof who);
		snprintf(err, errlen, "%s: %s", who, msg);
	} else if (o && rank == 1) {
		snprintf(err, errlen, "%s:%d: %s", o->path, o->line[best], msg);
	} else if (o && o->path) {
		snprintf(err, errlen, "%s: %s", o->path, msg);
	} else {
		snprintf(err, errlen, "%s", msg);
	}
	if (errlen > 0)
		preset_no_controls(err);
	return -2;
}

/* road.split = line: a straight start (the line runs along the initial
 * heading: a car that turns from the start has no heading to draw it
 * along) and no segments (the line is the road's only boundary).  0, or
 * vfail's -2. */
static int validate_split_line(const absim_params *p, const preset_origin *o,
                               char *err, size_t errlen)
{
	const maneuver_params *m = &p->maneuver;

	if (p->road.split != ROAD_SPLIT_LINE)
		return 0;
	if (isnan(m->steer_deg) && (m->radius_m > 0.0 || !isnan(m->lat_accel_mps2)))
		return vfail(o, err, errlen,
		             (const char *const[]){ "road.split", "maneuver.radius_m",
		                                    "maneuver.lat_accel_mps2", NULL },
		             "road.split = line needs a straight start: the steer is trimmed "
		             "to a turn (maneuver.radius_m = %g); set maneuver.radius_m = 0 "
		             "or maneuver.steer_deg = 0", m->radius_m);
	if (!isnan(m->steer_deg) && m->steer_deg != 0.0)
		return vfail(o, err, errlen,
		             (const char *const[]){ "road.split", "maneuver.steer_deg", NULL },
		             "road.split = line needs a straight start: maneuver.steer_deg = %g "
		             "turns the car from the start (0 = straight)", m->steer_deg);
	if (p->road.both.n > 0 || p->road.left.n > 0 || p->road.right.n > 0)
		return vfail(o, err, errlen,
		             (const char *const[]){ "road.split", "road.segments",
		                                    "road.segments_left", "road.segments_right", NULL },
		             "road.split = line takes no road.segments, segments_left or "
		             "segments_right: the line is the road's only boundary");
	return 0;
}

/* The road's ramps and the run's bounded work (ticks, records, steps) of
 * preset_validate_origin: 0, or vfail's -2. */
static int validate_road_and_work(const absim_params *p, const preset_origin *o,
                                  char *err, size_t errlen)
{
	const solver_params *s = &p->solver;
	const abs_params *a = &p->abs;
	const maneuver_params *m = &p->maneuver;

	if (validate_split_line(p, o, err, errlen) != 0)
		return -2;

	/* A ramp shorter than 1 mm is a step that IDA cannot follow (the
	 * friction changes within ~1e-11 s: error test failures with 1e-5 m,
	 * a ramp end equal to its start with 1e-300 m): 0 is the step. */
	if (p->road.transition_m > 0.0 && p->road.transition_m < ROAD_TRANSITION_MIN_M)
		return vfail(o, err, errlen, (const char *const[]){ "road.transition_m", NULL },
		             "road.transition_m = %g: a ramp is at least %g m long (0 = a step)",
		             p->road.transition_m, ROAD_TRANSITION_MIN_M);
	/* A ramp after a boundary must end before the next boundary. */
	if (p->road.transition_m > 0.0) {
		static const char *const names[3] = {
			"road.segments", "road.segments_left", "road.segments_right"
		};
		const road_segments *lists[3] = { &p->road.both, &p->road.left, &p->road.right };
		for (int l = 0; l < 3; l++)
			for (int i = 1; i < lists[l]->n; i++)
				if (lists[l]->s_m[i] - lists[l]->s_m[i - 1] <= p->road.transition_m)
					return vfail(o, err, errlen,
					             (const char *const[]){ "road.transition_m", names[l], NULL },
					             "road.transition_m = %g is not shorter than the "
					             "%g m between boundaries %.12g and %.12g of %s",
					             p->road.transition_m,
					             lists[l]->s_m[i] - lists[l]->s_m[i - 1],
					             lists[l]->s_m[i - 1], lists[l]->s_m[i], names[l]);
	}
	/* Bounded work: controller ticks, recorded samples (the metrics' trace
	 * and the analysis), macro steps of the analytic variant. */
	if (m->t_end_s / a->period_s > PRESET_MAX_TICKS)
		return vfail(o, err, errlen,
		             (const char *const[]){ "maneuver.t_end_s", "abs.period_s", NULL },
		             "maneuver.t_end_s / abs.period_s = %.0f controller ticks; at most %.0f "
		             "are allowed", m->t_end_s / a->period_s, PRESET_MAX_TICKS);
	if (m->t_end_s / s->stab_dt_s > PRESET_MAX_RECORDS)
		return vfail(o, err, errlen,
		             (const char *const[]){ "maneuver.t_end_s", "solver.stab_dt_s", NULL },
		             "maneuver.t_end_s / solver.stab_dt_s = %.0f analysis instants; at most "
		             "%.0f are allowed", m->t_end_s / s->stab_dt_s, PRESET_MAX_RECORDS);
	if (s->wheel == WHEEL_FIXED_STEP && !isnan(s->h_fixed_s) &&
	    m->t_end_s / s->h_fixed_s > PRESET_MAX_TICKS)
		return vfail(o, err, errlen,
		             (const char *const[]){ "maneuver.t_end_s", "solver.h_fixed_s", NULL },
		             "maneuver.t_end_s / solver.h_fixed_s = %.0f steps; at most %.0f "
		             "are allowed", m->t_end_s / s->h_fixed_s, PRESET_MAX_TICKS);
	if (s->wheel == WHEEL_ANALYTIC && m->t_end_s / s->h_analytic_s > PRESET_MAX_MACRO_STEPS)
		return vfail(o, err, errlen,
		             (const char *const[]){ "maneuver.t_end_s", "solver.h_analytic_s", NULL },
		             "maneuver.t_end_s / solver.h_analytic_s = %.0f macro steps; at most %.0f "
		             "are allowed", m->t_end_s / s->h_analytic_s, PRESET_MAX_MACRO_STEPS);
	return 0;
}

int preset_validate_origin(const absim_params *p, const preset_origin *o, char *err,
                           size_t errlen)
{
	const solver_params *s = &p->solver;
	const abs_params *a = &p->abs;
	const maneuver_params *m = &p->maneuver;
	double v0 = m->speed_kph / 3.6;

	if (!is_multiple(s->dt_out_s, a->period_s)) {
		return vfail(o, err, errlen, (const char *const[]){ "solver.dt_out_s", "abs.period_s", NULL },
		             "solver.dt_out_s = %g is not a positive multiple of "
		         "abs.period_s = %g", s->dt_out_s, a->period_s);
	}
	if (!is_multiple(s->stab_dt_s, a->period_s)) {
		return vfail(o, err, errlen, (const char *const[]){ "solver.stab_dt_s", "abs.period_s", NULL },
		             "solver.stab_dt_s = %g is not a positive multiple of "
		         "abs.period_s = %g", s->stab_dt_s, a->period_s);
	}
	if (s->wheel == WHEEL_ANALYTIC && !is_multiple(a->period_s, s->h_analytic_s)) {
		return vfail(o, err, errlen, (const char *const[]){ "solver.h_analytic_s", "abs.period_s", "solver.wheel", NULL },
		             "abs.period_s = %g is not a multiple of "
		         "solver.h_analytic_s = %g (solver.wheel = analytic)",
		         a->period_s, s->h_analytic_s);
	}
	if (s->wheel == WHEEL_FIXED_STEP && !isnan(s->h_fixed_s) &&
	    !is_multiple(a->period_s, s->h_fixed_s)) {
		return vfail(o, err, errlen, (const char *const[]){ "solver.h_fixed_s", "abs.period_s", "solver.wheel", NULL },
		             "abs.period_s = %g is not a multiple of "
		         "solver.h_fixed_s = %g (solver.wheel = fixed_step)",
		         a->period_s, s->h_fixed_s);
	}
	if (a->slip_threshold_rear_min > a->slip_threshold_rear_max) {
		return vfail(o, err, errlen, (const char *const[]){ "abs.slip_threshold_rear_min", "abs.slip_threshold_rear_max", NULL },
		             "abs.slip_threshold_rear_min = %g exceeds "
		         "abs.slip_threshold_rear_max = %g",
		         a->slip_threshold_rear_min, a->slip_threshold_rear_max);
	}
	if (!(a->zeta_lo < a->zeta_hi)) {
		return vfail(o, err, errlen, (const char *const[]){ "abs.zeta_lo", "abs.zeta_hi", NULL },
		             "abs.zeta_lo = %g must be below abs.zeta_hi = %g",
		         a->zeta_lo, a->zeta_hi);
	}
	if (!(m->t_end_s > m->brake_start_s)) {
		return vfail(o, err, errlen, (const char *const[]){ "maneuver.t_end_s", "maneuver.brake_start_s", NULL },
		             "maneuver.t_end_s = %g must be later than "
		         "maneuver.brake_start_s = %g", m->t_end_s, m->brake_start_s);
	}
	/* A steady turn needs ay = V0^2/R0; the tires give at most about mu g
	 * (their peak lateral coefficient is within 10 % of mu, doc/model.md 5.6). */
	if (isnan(m->steer_deg) && !isnan(m->lat_accel_mps2) &&
	    m->lat_accel_mps2 > 1.1 * p->mu * ABSIM_G) {
		return vfail(o, err, errlen, (const char *const[]){ "maneuver.lat_accel_mps2", "road.mu", NULL },
		             "maneuver.lat_accel_mps2 = %g is more than road.mu = %g "
		         "allows (about %.3g m/s^2)", m->lat_accel_mps2, p->mu, p->mu * ABSIM_G);
	}
	if (m->radius_m > 0.0 && isnan(m->steer_deg) && isnan(m->lat_accel_mps2) &&
	    v0 * v0 / m->radius_m > 1.1 * p->mu * ABSIM_G) {
		return vfail(o, err, errlen, (const char *const[]){ "maneuver.radius_m", "maneuver.speed_kph", "road.mu", NULL },
		             "maneuver.radius_m = %g at %g km/h needs a lateral "
		         "acceleration of %.3g m/s^2; road.mu = %g allows about %.3g m/s^2",
		         m->radius_m, m->speed_kph, v0 * v0 / m->radius_m, p->mu,
		         p->mu * ABSIM_G);
	}
	if (!(m->V_stop_mps < v0)) {
		return vfail(o, err, errlen, (const char *const[]){ "maneuver.v_stop_mps", "maneuver.speed_kph", NULL },
		             "maneuver.v_stop_mps = %g must be below the initial "
		         "speed (maneuver.speed_kph = %g, %g m/s)", m->V_stop_mps,
		         m->speed_kph, v0);
	}
	if (!(p->brake.Fbr_N > p->brake.Fbd_N)) {
		return vfail(o, err, errlen, (const char *const[]){ "brake.booster_runout_N", "brake.booster_drag_N", NULL },
		             "brake.booster_runout_N = %g must exceed "
		         "brake.booster_drag_N = %g", p->brake.Fbr_N, p->brake.Fbd_N);
	}
	if (s->wheel == WHEEL_IDA && s->omega_eps_radps > s->omega_lock_radps) {
		return vfail(o, err, errlen, (const char *const[]){ "solver.omega_eps_radps", "solver.omega_lock_radps", NULL },
		             "solver.omega_eps_radps = %g exceeds "
		         "solver.omega_lock_radps = %g: a locked wheel would creep above "
		         "the lock threshold (doc/model.md 2.1)", s->omega_eps_radps,
		         s->omega_lock_radps);
	}
	/* A tone wheel has a whole number of teeth: 0.5 or 1e-300 teeth gave
	 * an edge every 720 deg or never, a sensor frozen at the first speed. */
	if (a->wheel_teeth != 0.0 && (a->wheel_teeth < 1.0 || a->wheel_teeth != floor(a->wheel_teeth)))
		return vfail(o, err, errlen, (const char *const[]){ "abs.wheel_teeth", NULL },
		             "abs.wheel_teeth = %g: a whole number of teeth from 1 to 1000 "
		             "(0 = the ideal sensor)", a->wheel_teeth);
	return validate_road_and_work(p, o, err, errlen);
}

int preset_validate(const absim_params *p, char *err, size_t errlen)
{
	return preset_validate_origin(p, NULL, err, errlen);
}
