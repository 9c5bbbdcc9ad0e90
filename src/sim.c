/*
 * sim.c - owns one run: state, inputs, integrator, ABS controller,
 * stability analysis, events.  The stepping API is in sim.h.
 *
 * State vector (doc/model.md 0.5), the same for both integrators:
 *   0 vx  1 vy  2 r  3 X  4 Y  5 psi  6..9 omega_FL..RR  10 z
 *   11..14 Pw_FL..RR  15 ax  [16 ay, with lateral load transfer]
 * Pw is differential while the ABS is fitted (modulator law (7.3)) and
 * algebraic (Pw = line pressure, doc/model.md 6.4) while it is off; ax (and ay)
 * are the algebraic variables of the load-transfer loop (4.2).
 *
 * Time is organised on the controller grid t_j = j Ts (Ts = abs.period_s):
 * at every tick the ABS runs (if fitted); the stability analysis and the
 * variable rear threshold run every stab_dt, where the recorder (the metrics'
 * grid, sim_set_recorder) gets a sample too; a sample is produced every
 * dt_out (doc/model.md 14.1 order of work).  Tick ratios are whole numbers
 * checked before any integer conversion and clamped to the run's length.  Between ticks the IDA variant
 * integrates with a stop time at the next tick and restarts only at input
 * corners (steer ramp end, brake onset, booster jump-in), at ABS valve
 * changes, at recorded wheel locks and after live changes (doc/model.md 14.4).
 * The inputs that switch there are held in mode flags that change only at
 * those restarts, so no residual evaluation straddles a corner.  The
 * analytic variant (doc/model.md 14.2) advances the body with RK4 over 1 ms
 * macro steps with the slips held, then updates each slip in closed form.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "abs_ctrl.h"
#include "dae.h"
#include "plugin.h"
#include "road.h"
#include "sim.h"

enum {
	IX_VX = 0, IX_VY, IX_R, IX_X, IX_Y, IX_PSI, IX_W0, IX_Z = IX_W0 + 4,
	IX_PW0, IX_AX = IX_PW0 + 4, IX_AY,
	NX_MAX = IX_AY + 2  /* room for the road's arc length s (ix_s) */
};

#define HAS_AY(s) ((s)->p.vehicle.lat_load_transfer != 0)

enum { RESTART_WARM = 1, RESTART_COLD = 2 };

/* Time tolerances, each for one purpose (s, or a fraction of a tick). */
#define T_SAME_S 1e-12       /* two instants this close are the same instant  */
#define T_CORNER_S 1e-10     /* an input corner this close after t is passed  */
#define T_END_S 1e-9         /* a step this close to t_end ends the run       */
#define T_PROBE_S 1e-9       /* "just after t" when probing an input's side   */
#define TICK_ROUND 1e-9      /* tick counts: time / Ts within this of a whole */
#define JUMP_IN_MARGIN 1e-12 /* booster on: pedal force just above jump-in    */

/* V - V_stop, omega_k - omega_lock; on a road with boundaries also
 * x_k - (end of wheel k's zone): each wheel's next boundary ahead. */
#define NROOTS_BASE 5
#define ROOT_ROAD0 NROOTS_BASE
#define NROOTS (NROOTS_BASE + 4)

/* Input modes: change only at restarts (IDA) or are derived from time
 * (analytic variant). */
typedef struct {
	int ramp_on;      /* steer still ramping                            */
	int drive_on;     /* speed controller active (before brake onset)   */
	int braking;      /* pedal input started                            */
	int booster_on;   /* booster input above its drag force             */
} input_modes;

struct sim {
	absim_params p;          /* as running, including live changes        */
	model_params mp;
	int n;                   /* state dimension                           */
	double y[NX_MAX], yp[NX_MAX], id[NX_MAX], atol[NX_MAX];
	double t;
	long tick;               /* index of the last processed tick          */
	long n_out, n_stab;      /* ticks per output, per analysis (clamped to n_run) */
	long n_run;              /* ticks to t_end                             */
	int n_sub;               /* analytic macro steps per tick              */
	double Ts;

	double V0;               /* target speed of the speed hold            */
	double delta_max_rad;    /* trimmed or given steer angle              */
	double steer_trim_deg;
	int steer_live;          /* a live steer change replaced the ramp      */
	double steer_live_rad;
	double t_b;              /* brake onset (live changes may move it)    */
	pedal_profile pedal;
	input_modes mode;

	abs_state abs;
	stability_result stab;
	double t_stab;
	int no_stability;        /* trim runs skip the analysis               */

	double t_lock[4];
	int lock_passive[4];

	/* The road (road.h).  Each wheel's zone is a mode flag: it changes only
	 * at a restart, when a root function finds the wheel at the end of its
	 * zone (IDA), or at a macro step (analytic variant).  The CG's arc
	 * length s is the differential state ix_s, ds/dt = hypot(vx, vy), on a
	 * road with boundaries only (-1 otherwise: uniform and split-mu roads
	 * keep the state vector of doc/model.md 0.5). */
	road road;
	int ix_s;
	int nroots;
	int zone[4];
	int road_ramp;           /* some wheel is on a ramp (mu follows s)     */
	int road_live;           /* positions count: from the start, or after onset */
	double s_origin;         /* s at the road's distance 0                 */
	double t_road[4];        /* last boundary crossing per wheel, NaN none */

	/* The path driver (driver.mode = path), sampled at the ABS ticks: from
	 * brake onset the hand wheel moves linearly over each tick from
	 * drv_hw0 (at drv_t0) to drv_hw1 (at drv_t0 + Ts), deg. */
	int drv_on;
	double drv_t0, drv_hw0, drv_hw1;
	double drv_delta0;       /* road-wheel angle at onset, rad             */
	double drv_X0, drv_Y0;   /* the path: a point of it (the CG at onset),  */
	double drv_chi0;         /* its direction there (the course angle),     */
	double drv_kappa;        /* curvature r/V at onset, > 0 to the right;   */
	double drv_cx, drv_cy;   /* the circle's centre (kappa != 0)            */
	double slip[4];          /* analytic variant: the slip states         */

	int need_restart;        /* 0 none, RESTART_WARM, RESTART_COLD        */
	long quiet_end;          /* ABS: first tick a valve may change (valid
	                          * while > tick; 0 after any restart)         */
	int ida_fresh;           /* IDA restarted, no IDASolve since          */
	int done;                /* 0 running, else the final sim_status      */
	sim_stats stats;
	long rk4_evals;
	char err[512];
	/* The model evaluation of the last analysis, reused by the sample taken
	 * at the same instant; invalid once the state or an input changes. */
	vehicle_eval_out eval;
	int eval_cached;
	/* The rear slip threshold the ABS used at t_thr, before the analysis at
	 * that instant updated it (reported as the one in force there). */
	double thr_rear_used, t_thr;
	/* The recording grid (sim_set_recorder): every n_stab-th tick and the
	 * final sample; rec holds the last sample given to the recorder while
	 * the state has not moved (rec_valid), for sim_step to reuse. */
	sim_sample rec;
	int rec_valid;

	/* POINTER MEMBERS: these five and no others.  A snapshot
	 * (sim_snapshot_take) is a copy of this whole struct value, so every
	 * plain field added above is captured without further code; restore
	 * keeps the target's values of these four (its own solver, recorder
	 * and ring).  A heap pointer added anywhere else would be shared
	 * between a run and its snapshots: keep new run state in plain fields
	 * or fixed arrays (tests/test_snapshot.c frees the source of a branch
	 * before running it, which ASan turns into an error if one is). */
	dae *dae;
	sim_sink_fn rec_fn;
	void *rec_ctx;
	sim_snapring *ring;      /* automatic snapshots (sim_set_snapring)    */
	abs_plugin *plug;        /* abs.plugin given: the plugin's instance   */
};

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void set_err(sim *s, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(s->err, sizeof s->err, fmt, ap);
	va_end(ap);
}

static int abs_fitted(const sim *s)
{
	return s->p.abs.mode != ABS_OFF;
}

/* The controller in force, as the table's functions take it. */
static abs_ctrl ctrl_of(sim *s)
{
	abs_ctrl c = { &s->p.abs, &s->abs, s->plug, s->err, sizeof s->err };
	return c;
}

static const abs_ctrl_type *ctrl_type(const sim *s)
{
	return abs_ctrl_of(s->p.abs.mode);
}

/* A read-only view for the functions that take a const abs_ctrl (the
 * descriptor, the threshold): nothing is written through it. */
static abs_ctrl ctrl_view(const sim *s)
{
	abs_ctrl c = { &s->p.abs, (abs_state *)&s->abs, s->plug, NULL, 0 };
	return c;
}

static double ctrl_threshold(const sim *s, int k)
{
	abs_ctrl c = ctrl_view(s);
	return ctrl_type(s)->threshold(&c, k);
}

/* Pw is a state of its own with the ABS fitted (modulator) or with the
 * optional line-pressure lag (doc/model.md 6.4 [X]); else it is the line pressure. */
static int pw_dynamic(const sim *s)
{
	return abs_fitted(s) || s->p.brake.tau_line_s > 0.0;
}

/* dPw/dt of wheel k at line pressure Pl (only where pw_dynamic). */
static double pw_rate(const sim *s, int k, double Pw, double Pl)
{
	if (abs_fitted(s))
		return abs_modulator_rate(&s->p.abs, s->abs.valve[k], Pw, Pl);
	return (Pl - Pw) / s->p.brake.tau_line_s;
}

/* ---- inputs ---------------------------------------------------------- */

static double steer_at(const sim *s, const input_modes *m, double t)
{
	if (s->steer_live)
		return s->steer_live_rad;
	if (s->drv_on) {
		double f = (t - s->drv_t0) / s->Ts;
		double hw = s->drv_hw0 + (s->drv_hw1 - s->drv_hw0) * fmin(fmax(f, 0.0), 1.0);
		return hw / s->p.driver.steering_ratio * (M_PI / 180.0);
	}
	if (m->ramp_on)
		return s->delta_max_rad * t / s->p.maneuver.steer_ramp_s;
	return s->delta_max_rad;
}

static double pedal_at(const sim *s, const input_modes *m, double t)
{
	return m->braking ? fmax(pedal_force(&s->pedal, t), 0.0) : 0.0;
}

/* Line pressures with the booster jump-in held to its mode flag. */
static void line_at(const sim *s, const input_modes *m, double Fp, brake_line *bl)
{
	const brake_params *b = &s->p.brake;
	double jump = brake_pedal_jump_in_N(b);

	if (!m->booster_on)
		Fp = fmin(Fp, jump);
	else if (Fp <= jump)
		Fp = jump * (1.0 + JUMP_IN_MARGIN) + JUMP_IN_MARGIN;
	brake_chain(b, Fp, bl);
	if (s->p.abs.ebd && abs_fitted(s))
		bl->Plr_Pa = bl->Pmc_Pa;  /* EBD: no mechanical valve, the ABS valves govern */
}

static double circuit_line(const brake_line *bl, int k)
{
	return k < 2 ? bl->Plf_Pa : bl->Plr_Pa;
}

typedef struct {
	vehicle_input in;
	brake_line line;
	double Fp_N;
	double Pw[4];
} inputs;

static void inputs_at(const sim *s, const input_modes *m, double t, const double *y,
                      inputs *io)
{
	io->in.delta_rad = steer_at(s, m, t);
	io->Fp_N = pedal_at(s, m, t);
	line_at(s, m, io->Fp_N, &io->line);
	double Td = 0.0;
	if (m->drive_on)
		Td = fmax(0.0, s->p.maneuver.speed_kp * (s->V0 - y[IX_VX])
		               + s->p.maneuver.speed_ki * y[IX_Z]);
	for (int k = 0; k < 4; k++) {
		io->Pw[k] = pw_dynamic(s) ? y[IX_PW0 + k] : circuit_line(&io->line, k);
		io->in.Tb_Nm[k] = brake_torque(&s->p.brake, k < 2, io->Pw[k]);
		io->in.Td_Nm[k] = k < 2 ? 0.5 * Td : 0.0;
	}
}

/* Modes implied by time alone: used by the analytic variant at every stage
 * and by the IDA variant just after a restart. */
static void modes_at(const sim *s, double t, input_modes *m)
{
	m->ramp_on = !s->steer_live && s->p.maneuver.steer_ramp_s > 0 &&
	             t < s->p.maneuver.steer_ramp_s - T_SAME_S;
	m->braking = t >= s->t_b - T_SAME_S;
	m->drive_on = !m->braking;
	double jump = brake_pedal_jump_in_N(&s->p.brake);
	/* Look just past t: the mode holds over the interval that starts at t. */
	m->booster_on = m->braking && pedal_force(&s->pedal, t + T_PROBE_S) > jump;
}

static void motion_of(const double *y, vehicle_motion *x)
{
	x->vx_mps = y[IX_VX];
	x->vy_mps = y[IX_VY];
	x->r_radps = y[IX_R];
	for (int k = 0; k < 4; k++)
		x->omega_radps[k] = y[IX_W0 + k];
}

/* ---- the road ---------------------------------------------------------- */

/* Road coordinate of wheel k at state y. */
static double road_x(const sim *s, const double *y, int k)
{
	return y[s->ix_s] - s->s_origin + road_wheel_offset(&s->p.vehicle, k);
}

static int road_ramping(const sim *s)
{
	for (int k = 0; k < 4; k++)
		if (road_zone_ramps(&s->road, road_side_of(k), s->zone[k]))
			return 1;
	return 0;
}

/* Hold each wheel's friction of its zone in s->mp (on a ramp: at s->y). */
static void road_hold(sim *s)
{
	s->road_ramp = s->ix_s >= 0 && road_ramping(s);
	for (int k = 0; k < 4; k++)
		s->mp.mu_wheel[k] = road_zone_mu(&s->road, road_side_of(k), s->zone[k],
		                                  s->ix_s >= 0 && s->road_live
		                                  ? road_x(s, s->y, k) : 0.0);
}

/* Every wheel's zone from its position (at the start, at onset, and after
 * each macro step of the analytic variant); returns a mask of the wheels
 * whose zone changed. */
static unsigned road_locate(sim *s)
{
	unsigned changed = 0;

	for (int k = 0; k < 4; k++) {
		int z = s->ix_s >= 0 && s->road_live
		        ? road_zone(&s->road, road_side_of(k), road_x(s, s->y, k)) : 0;
		if (z != s->zone[k])
			changed |= 1u << k;
		s->zone[k] = z;
	}
	road_hold(s);
	return changed;
}

/* With road.segments_from = brake the positions count from brake onset. */
static void road_onset(sim *s, const input_modes *m)
{
	if (s->ix_s < 0 || s->road_live || !m->braking)
		return;
	s->road_live = 1;
	s->s_origin = s->y[s->ix_s];
	unsigned c = road_locate(s);
	for (int k = 0; k < 4; k++)
		if (c & (1u << k))
			s->t_road[k] = s->t;
}

/* The model parameters at state y: s->mp, or on a ramp a copy in *tmp
 * with the friction of each ramping wheel at its position in y. */
static const model_params *model_at(const sim *s, const double *y, model_params *tmp)
{
	if (!s->road_ramp || !s->road_live)
		return &s->mp;
	*tmp = s->mp;
	for (int k = 0; k < 4; k++)
		if (road_zone_ramps(&s->road, road_side_of(k), s->zone[k]))
			tmp->mu_wheel[k] = road_zone_mu(&s->road, road_side_of(k), s->zone[k],
			                                road_x(s, y, k));
	return tmp;
}

/* ---- the DAE ---------------------------------------------------------- */

/* Rates of the differential states (doc/model.md 1, 2.1, 7.5, 10, 14.3) from a
 * model evaluation o at state y under modes m; Pw only where it is a state.
 * Shared by the DAE residual and the analytic variant's RK4. */
static void state_rates(const sim *s, const input_modes *m, const double *y,
                        const inputs *io, const vehicle_eval_out *o, double *dy)
{
	vehicle_position_rates(y[IX_VX], y[IX_VY], y[IX_R], y[IX_PSI], &dy[IX_X],
	                       &dy[IX_Y], &dy[IX_PSI]);
	dy[IX_VX] = o->dvx;
	dy[IX_VY] = o->dvy;
	dy[IX_R] = o->dr;
	for (int k = 0; k < 4; k++)
		dy[IX_W0 + k] = o->domega[k];
	dy[IX_Z] = m->drive_on ? s->V0 - y[IX_VX] : 0.0;
	if (s->ix_s >= 0)
		dy[s->ix_s] = hypot(y[IX_VX], y[IX_VY]);  /* speed along the path */
	for (int k = 0; k < 4; k++)
		dy[IX_PW0 + k] = pw_dynamic(s)
		    ? pw_rate(s, k, y[IX_PW0 + k], circuit_line(&io->line, k)) : 0.0;
}

/* Residual r = y' - f(t, y) for differential components, the algebraic
 * equations for the others.  Also usable with yp = 0 to get -f. */
static int residual(double t, const double *y, const double *yp, double *r, void *user)
{
	sim *s = user;
	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;
	model_params tmp;
	double dy[NX_MAX];

	inputs_at(s, &s->mode, t, y, &io);
	motion_of(y, &x);
	vehicle_eval(model_at(s, y, &tmp), &io.in, &x, y[IX_AX],
	             s->p.vehicle.lat_load_transfer ? y[IX_AY] : 0.0, &o);
	state_rates(s, &s->mode, y, &io, &o, dy);
	for (int i = 0; i < IX_AX; i++)
		r[i] = yp[i] - dy[i];
	if (s->ix_s >= 0)
		r[s->ix_s] = yp[s->ix_s] - dy[s->ix_s];
	if (!pw_dynamic(s))
		for (int k = 0; k < 4; k++)  /* Pw = line pressure, scaled to MPa */
			r[IX_PW0 + k] = (y[IX_PW0 + k] - circuit_line(&io.line, k)) * 1e-6;
	r[IX_AX] = y[IX_AX] - o.ax_mps2;
	if (HAS_AY(s))
		r[IX_AY] = y[IX_AY] - o.ay_mps2;
	for (int i = 0; i < s->n; i++)
		if (!isfinite(r[i]))
			return 1;  /* recoverable: IDA retries with a smaller step */
	return 0;
}

static int roots(double t, const double *y, const double *yp, double *g, void *user)
{
	sim *s = user;
	(void)t;
	(void)yp;
	double V = hypot(y[IX_VX], y[IX_VY]);

	g[0] = s->mode.braking ? V - s->p.maneuver.V_stop_mps : 1.0;
	for (int k = 0; k < 4; k++)
		g[1 + k] = (s->mode.braking && isnan(s->t_lock[k]))
		           ? y[IX_W0 + k] - s->p.solver.omega_lock_radps : 1.0;
	for (int k = 0; k < 4 && s->nroots > ROOT_ROAD0; k++) {
		double end = road_zone_end(&s->road, road_side_of(k), s->zone[k]);
		g[ROOT_ROAD0 + k] = s->road_live && isfinite(end) ? road_x(s, y, k) - end : -1.0;
	}
	for (int i = 0; i < s->nroots; i++)
		if (!isfinite(g[i]))
			g[i] = 1.0;
	return 0;
}

/*
 * Solver Jacobian J = dF/dy + cj dF/dy'.  With F = y' - f for the
 * differential rows, J = dF0/dy + cj diag(id), F0(y) = F(y, 0).  Columns:
 * vx, vy, r, ax (ay) by forward differences of the whole residual; each
 * wheel speed by a difference of its own tire only (omega_k enters through
 * s_k alone); X, Y (absent from f), psi, z and Pw analytically or by
 * scalar differences.  Eight model-sized evaluations instead of sixteen.
 */
static int jacobian(double t, double cj, const double *y, const double *yp,
                    const double *r, double *J, void *user)
{
	sim *s = user;
	const int n = s->n;
	const vehicle_params *v = &s->p.vehicle;
	double F0[NX_MAX], yy[NX_MAX], Fp[NX_MAX], zero[NX_MAX] = { 0 };
	const double sq = 1.4901161193847656e-8;  /* sqrt(DBL_EPSILON) */
#define JE(i, j) J[(size_t)(j) * (size_t)n + (size_t)(i)]

	for (int i = 0; i < n; i++)
		F0[i] = r[i] - s->id[i] * yp[i];
	memcpy(yy, y, (size_t)n * sizeof(double));
	/* s enters the model only on a ramp; its own row (ds/dt = V) comes
	 * with the vx and vy columns. */
	const int full[] = { IX_VX, IX_VY, IX_R, IX_AX, IX_AY, s->ix_s };
	for (size_t c = 0; c < sizeof full / sizeof full[0]; c++) {
		int j = full[c];
		/* (without lateral load transfer s sits where ay would) */
		if (j < 0 || (j == s->ix_s ? !s->road_ramp : j == IX_AY && !HAS_AY(s)))
			continue;
		if (c > 0 && full[c - 1] == j)
			continue;
		double h = sq * fmax(fabs(y[j]), 1.0);
		yy[j] = y[j] + h;
		if (residual(t, yy, zero, Fp, s) != 0)
			return 1;
		yy[j] = y[j];
		for (int i = 0; i < n; i++)
			JE(i, j) = (Fp[i] - F0[i]) / h;
	}

	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;
	model_params tmp;
	const model_params *mp = model_at(s, y, &tmp);
	inputs_at(s, &s->mode, t, y, &io);
	motion_of(y, &x);
	vehicle_eval(mp, &io.in, &x, y[IX_AX], HAS_AY(s) ? y[IX_AY] : 0.0, &o);
	for (int k = 0; k < 4; k++) {
		int j = IX_W0 + k;
		double xk, yk, Fx, Fy, FB;
		double h = sq * fmax(fabs(y[j]), 1.0);
		vehicle_wheel_position(v, k, &xk, &yk);
		vehicle_wheel_forces_at(mp, io.in.delta_rad, &o, k, y[j] + h, &Fx, &Fy, &FB);
		double dFx = (Fx - o.Fx_N[k]) / h, dFy = (Fy - o.Fy_N[k]) / h;
		double dFB = (FB - o.FB_N[k]) / h;
		double dTb = 0.0;
		if (s->mp.omega_eps_radps > 0.0) {
			double e = s->mp.omega_eps_radps;
			double g1 = fmax(-1.0, fmin(1.0, (y[j] + h) / e));
			double g0 = fmax(-1.0, fmin(1.0, y[j] / e));
			dTb = io.in.Tb_Nm[k] * (g1 - g0) / h;
		}
		JE(IX_VX, j) = -dFx / v->mass_kg;
		JE(IX_VY, j) = -dFy / v->mass_kg;
		JE(IX_R, j) = -(xk * dFy - yk * dFx) / v->Iz_kgm2;
		JE(j, j) = -(v->rw_m * dFB - dTb) / v->Iw_kgm2;
		JE(IX_AX, j) = -dFx / v->mass_kg;
		if (HAS_AY(s))
			JE(IX_AY, j) = -dFy / v->mass_kg;
	}
	/* psi: only the position rates depend on it. */
	double sp = sin(y[IX_PSI]), cp = cos(y[IX_PSI]);
	JE(IX_X, IX_PSI) = y[IX_VX] * sp + y[IX_VY] * cp;
	JE(IX_Y, IX_PSI) = -(y[IX_VX] * cp - y[IX_VY] * sp);
	/* z: the integral term of the speed hold drives the front wheels. */
	if (s->mode.drive_on &&
	    s->p.maneuver.speed_kp * (s->V0 - y[IX_VX]) + s->p.maneuver.speed_ki * y[IX_Z] > 0.0) {
		JE(IX_W0 + W_FL, IX_Z) = -0.5 * s->p.maneuver.speed_ki / v->Iw_kgm2;
		JE(IX_W0 + W_FR, IX_Z) = -0.5 * s->p.maneuver.speed_ki / v->Iw_kgm2;
	}
	/* Pw: brake torque of its wheel and the modulator law. */
	for (int k = 0; k < 4; k++) {
		int j = IX_PW0 + k;
		if (!pw_dynamic(s)) {
			JE(j, j) = 1e-6;
			continue;
		}
		double P = y[j], h = sq * fmax(fabs(P), 1e3);
		double Pl = circuit_line(&io.line, k);
		double dT = (brake_torque(&s->p.brake, k < 2, P + h) -
		             brake_torque(&s->p.brake, k < 2, P)) / h;
		double reg = 1.0;
		if (s->mp.omega_eps_radps > 0.0)
			reg = fmax(-1.0, fmin(1.0, y[IX_W0 + k] / s->mp.omega_eps_radps));
		JE(IX_W0 + k, j) = dT * reg / v->Iw_kgm2;
		JE(j, j) = -(pw_rate(s, k, P + h, Pl) - pw_rate(s, k, P, Pl)) / h;
	}
	for (int i = 0; i < n; i++)
		JE(i, i) += cj * s->id[i];
#undef JE
	return 0;
}

/* Make the state consistent at s->t under the current modes: algebraic
 * components from their equations, y' = f. */
static void make_consistent(sim *s)
{
	s->eval_cached = 0;
	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;
	double zero[NX_MAX] = { 0 }, r[NX_MAX];

	inputs_at(s, &s->mode, s->t, s->y, &io);
	if (!pw_dynamic(s))
		for (int k = 0; k < 4; k++)
			s->y[IX_PW0 + k] = circuit_line(&io.line, k);
	model_params tmp;
	inputs_at(s, &s->mode, s->t, s->y, &io);
	motion_of(s->y, &x);
	vehicle_eval_consistent(model_at(s, s->y, &tmp), &io.in, &x, s->y[IX_AX],
	                        HAS_AY(s) ? s->y[IX_AY] : 0.0, &o);
	s->y[IX_AX] = o.ax_mps2;
	if (HAS_AY(s))
		s->y[IX_AY] = o.ay_mps2;
	residual(s->t, s->y, zero, r, s);
	for (int i = 0; i < s->n; i++)
		s->yp[i] = s->id[i] != 0.0 ? -r[i] : 0.0;
}

static void set_ids(sim *s)
{
	for (int i = 0; i < s->n; i++)
		s->id[i] = 1.0;
	for (int k = 0; k < 4; k++)
		s->id[IX_PW0 + k] = pw_dynamic(s) ? 1.0 : 0.0;
	s->id[IX_AX] = 0.0;
	if (HAS_AY(s))
		s->id[IX_AY] = 0.0;
}

/* Ask for a restart before the next integration; a cold one wins. */
static void want_restart(sim *s, int kind)
{
	if (kind > s->need_restart)
		s->need_restart = kind;
	s->quiet_end = 0;
}

static double next_corner(const sim *s, double t);
static long quiet_end_tick(sim *s, double tc);

static int restart(sim *s, int calc_ic)
{
	int warm = s->need_restart == RESTART_WARM;

	set_ids(s);
	modes_at(s, s->t, &s->mode);
	road_onset(s, &s->mode);
	make_consistent(s);
	s->need_restart = 0;
	if (s->p.solver.wheel != WHEEL_IDA)
		return 0;
	/* Jacobian reuse, measured (callgrind, make bench): with valves that
	 * switch every few ms a stale Jacobian costs less than forming it again
	 * (0.5); without them the Newton iterations a fresh one saves win (0.1,
	 * a quarter less work than 0.5).  An ABS-fitted run whose valves cannot
	 * change at the next tick (quiet_end_tick: before brake onset) steps
	 * as a run without ABS does. */
	s->ida_fresh = 1;
	int valves_may_switch = abs_fitted(s) &&
	                        quiet_end_tick(s, next_corner(s, s->t)) <= s->tick + 1;
	if (dae_set_jacobian_reuse(s->dae, valves_may_switch ? 0.5 : 0.1) != 0 ||
	    dae_restart(s->dae, s->t, s->y, s->yp, s->id, calc_ic, warm, s->t + s->Ts) != 0) {
		set_err(s, "%s", dae_error(s->dae));
		return -1;
	}
	return 0;
}

/* The next input corner after t (IDA variant). */
static double next_corner(const sim *s, double t)
{
	double tc = INFINITY;
	const double eps = T_CORNER_S;

	if (s->mode.ramp_on && s->p.maneuver.steer_ramp_s > t + eps)
		tc = fmin(tc, s->p.maneuver.steer_ramp_s);
	if (!s->mode.braking && s->t_b > t + eps)
		tc = fmin(tc, s->t_b);
	if (s->mode.braking) {
		double tj = pedal_crossing_time(&s->pedal, t + eps,
		                                brake_pedal_jump_in_N(&s->p.brake));
		if (tj > t + eps)
			tc = fmin(tc, tj);
	}
	return tc;
}

/* ---- events ------------------------------------------------------------ */

static void record_lock(sim *s, int k, double t)
{
	if (!isnan(s->t_lock[k]))
		return;
	s->t_lock[k] = t;
	abs_ctrl c = ctrl_view(s);
	s->lock_passive[k] = abs_fitted(s) &&
	                     abs_ctrl_role(abs_ctrl_desc(&c), (int)s->abs.phase[k]) ==
	                     ABSIM_ROLE_PASSIVE;
}

/* ---- the path driver ---------------------------------------------------- */

#define DRV_KAPPA_LINE 1e-6  /* 1/m: a straight line below this curvature */
#define DRV_LOCK_DEG 40.0    /* largest road-wheel angle the driver asks for */

/* Lateral offset of the preview point (X, Y) + L (cos psi, sin psi) from
 * where it would be on the path with the car on it and headed along it,
 * > 0 to the right (man absim-preset.5 [driver]). */
static double driver_offset(const sim *s, double L)
{
	double X = s->y[IX_X], Y = s->y[IX_Y], psi = s->y[IX_PSI];
	double px = X + L * cos(psi), py = Y + L * sin(psi);

	if (fabs(s->drv_kappa) < DRV_KAPPA_LINE)
		return (px - s->drv_X0) * -sin(s->drv_chi0) + (py - s->drv_Y0) * cos(s->drv_chi0);
	double R = 1.0 / fabs(s->drv_kappa);
	double dist = hypot(px - s->drv_cx, py - s->drv_cy);
	double on = sqrt(R * R + L * L);
	return s->drv_kappa > 0.0 ? on - dist : dist - on;
}

/* The driver's work at a tick (IDA: at every tick from onset; the steer
 * is continuous, so the restart there is warm). */
static void driver_tick(sim *s)
{
	const driver_params *d = &s->p.driver;
	const double deg = 180.0 / M_PI;

	if (d->mode != DRIVER_PATH || s->steer_live || s->t < s->t_b - T_SAME_S)
		return;
	double hw_now = steer_at(s, &s->mode, s->t) * d->steering_ratio * deg;
	if (!s->drv_on) {
		/* the path the car is on at onset */
		double V = hypot(s->y[IX_VX], s->y[IX_VY]);
		s->drv_delta0 = steer_at(s, &s->mode, s->t);
		s->drv_X0 = s->y[IX_X];
		s->drv_Y0 = s->y[IX_Y];
		s->drv_chi0 = s->y[IX_PSI] + atan2(s->y[IX_VY], s->y[IX_VX]);
		s->drv_kappa = V > 0.0 ? s->y[IX_R] / V : 0.0;
		if (fabs(s->drv_kappa) >= DRV_KAPPA_LINE) {
			s->drv_cx = s->drv_X0 - sin(s->drv_chi0) / s->drv_kappa;
			s->drv_cy = s->drv_Y0 + cos(s->drv_chi0) / s->drv_kappa;
		}
		s->drv_on = 1;
	}
	double V = hypot(s->y[IX_VX], s->y[IX_VY]);
	double L = fmax(V * d->preview_s, d->preview_min_m);
	double e = driver_offset(s, L);
	double wb = s->p.vehicle.a_m + s->p.vehicle.b_m;
	double hw_d = (s->drv_delta0 - 2.0 * wb * e / (L * L)) * d->steering_ratio * deg;
	double hw_next = d->lag_s > 0.0 ? hw_d + (hw_now - hw_d) * exp(-s->Ts / d->lag_s) : hw_d;
	double step = d->hw_rate_degps * s->Ts;
	hw_next = fmin(fmax(hw_next, hw_now - step), hw_now + step);
	/* the steering lock: a road-wheel angle of at most 40 deg */
	double lock = DRV_LOCK_DEG * d->steering_ratio;
	hw_next = fmin(fmax(hw_next, -lock), lock);
	s->drv_t0 = s->t;
	s->drv_hw0 = hw_now;
	s->drv_hw1 = hw_next;
	s->eval_cached = 0;
	if (s->p.solver.wheel == WHEEL_IDA)
		want_restart(s, RESTART_WARM);
}

/* ---- the analytic variant (doc/model.md 14.2) ------------------------------ */

/* Body derivatives with the slips held; fills details of the stage. */
static void rk4_deriv(sim *s, double t, const double *y, double *dy, double *ax_guess,
                      vehicle_eval_out *o)
{
	input_modes m;
	inputs io;
	vehicle_motion x;

	model_params tmp;
	modes_at(s, t, &m);
	inputs_at(s, &m, t, y, &io);
	motion_of(y, &x);
	vehicle_eval_slip_consistent(model_at(s, y, &tmp), &io.in, &x, s->slip, ax_guess[0],
	                             ax_guess[1], o);
	s->rk4_evals++;
	ax_guess[0] = o->ax_mps2;
	ax_guess[1] = o->ay_mps2;
	memset(dy, 0, sizeof(double) * NX_MAX);
	state_rates(s, &m, y, &io, o, dy);
	for (int k = 0; k < 4; k++)
		dy[IX_W0 + k] = 0.0;  /* the slips are held; omega follows them after the step */
}

/* One macro step of h; returns 1 if the car stopped in it. */
static int analytic_step(sim *s, double h)
{
	double t0 = s->t, y0[NX_MAX], k1[NX_MAX], k2[NX_MAX], k3[NX_MAX], k4[NX_MAX];
	double yt[NX_MAX], ax[2] = { s->y[IX_AX], HAS_AY(s) ? s->y[IX_AY] : 0.0 };
	vehicle_eval_out o1, o;
	input_modes m0, m1;
	inputs io0;
	const int nb = IX_AX;  /* integrated components (omega is overwritten) */

	memcpy(y0, s->y, sizeof y0);
	double mu_k0[4];
	{
		model_params tmp;
		const model_params *mp0 = model_at(s, y0, &tmp);
		for (int k = 0; k < 4; k++)
			mu_k0[k] = vehicle_wheel_mu(mp0, k);
	}
	modes_at(s, t0, &m0);
	inputs_at(s, &m0, t0, y0, &io0);
	rk4_deriv(s, t0, y0, k1, ax, &o1);
	double ax1[2] = { ax[0], ax[1] };
	/* the integrated components: 0 .. nb-1, and s on a road with boundaries */
	const int ni = s->ix_s >= 0 ? nb + 1 : nb;
#define IC(c) ((c) < nb ? (c) : s->ix_s)
	memcpy(yt, y0, sizeof yt);
	for (int c = 0; c < ni; c++)
		yt[IC(c)] = y0[IC(c)] + 0.5 * h * k1[IC(c)];
	rk4_deriv(s, t0 + 0.5 * h, yt, k2, ax, &o);
	for (int c = 0; c < ni; c++)
		yt[IC(c)] = y0[IC(c)] + 0.5 * h * k2[IC(c)];
	rk4_deriv(s, t0 + 0.5 * h, yt, k3, ax, &o);
	for (int c = 0; c < ni; c++)
		yt[IC(c)] = y0[IC(c)] + h * k3[IC(c)];
	rk4_deriv(s, t0 + h, yt, k4, ax, &o);
	for (int c = 0; c < ni; c++)
		s->y[IC(c)] = y0[IC(c)] + (h / 6.0) * (k1[IC(c)] + 2 * k2[IC(c)] + 2 * k3[IC(c)] + k4[IC(c)]);
#undef IC
	s->t = t0 + h;
	s->y[IX_AX] = ax1[0];  /* the fixed point restarts from k1's ax (14.1 step 6) */
	if (HAS_AY(s))
		s->y[IX_AY] = ax1[1];

	modes_at(s, s->t, &m1);
	double d1 = steer_at(s, &m1, s->t);
	for (int k = 0; k < 4; k++) {
		double V1 = vehicle_heading_speed(&s->p.vehicle, k, s->y[IX_VX], s->y[IX_VY],
		                                  s->y[IX_R], d1);
		double dVdt = s->p.solver.wheel_dvdt ? (V1 - o1.V_mps[k]) / h : 0.0;
		double omega_prev = y0[IX_W0 + k];
		/* the friction of this wheel over the step (its value at the
		 * step's start: the zones change between macro steps) */
		model_params mk = s->mp;
		mk.mu_road = mu_k0[k];
		mk.mu_per_wheel = 0;
		s->slip[k] = vehicle_slip_update(&mk, s->slip[k], o1.Fz_N[k],
		                                 o1.alpha_rad[k], io0.in.Tb_Nm[k],
		                                 io0.in.Td_Nm[k], o1.V_mps[k], dVdt, h);
		s->y[IX_W0 + k] = fmax(V1 * (1.0 - s->slip[k]) / s->p.vehicle.rw_m, 0.0);
		double wl = s->p.solver.omega_lock_radps;
		if (m1.braking && isnan(s->t_lock[k]) && s->y[IX_W0 + k] <= wl) {
			double f = omega_prev > wl
			           ? (omega_prev - wl) / (omega_prev - s->y[IX_W0 + k]) : 1.0;
			record_lock(s, k, t0 + f * h);
		}
	}
	if (!pw_dynamic(s)) {
		/* No unit fitted: Pw is the line pressure (doc/model.md 6.4). */
		inputs io1;
		inputs_at(s, &m1, s->t, s->y, &io1);
		for (int k = 0; k < 4; k++)
			s->y[IX_PW0 + k] = io1.Pw[k];
	}
	/* The road at the macro step's end: onset, then each wheel's zone from
	 * its position (a crossing inside the step acts from the next step). */
	if (s->ix_s >= 0) {
		road_onset(s, &m1);
		unsigned c = road_locate(s);
		for (int k = 0; k < 4; k++)
			if (c & (1u << k))
				s->t_road[k] = s->t;
	}
	s->stats.steps++;
	double V = hypot(s->y[IX_VX], s->y[IX_VY]);
	return m1.braking && s->t > s->t_b + T_SAME_S && V < s->p.maneuver.V_stop_mps;
}

/* ---- stepping ---------------------------------------------------------- */

static int finite_state(const sim *s)
{
	for (int i = 0; i < s->n; i++)
		if (!isfinite(s->y[i]))
			return 0;
	return 1;
}

/* With the ABS fitted: the first tick after s->tick at which a valve may
 * change.  A wheel whose line pressure is below P_arm at a tick is passive
 * there and its valve APPLY (doc/model.md 7.4); so while every valve is APPLY
 * and every line pressure stays below P_arm (before brake onset, after a
 * release, a light pedal) no tick can change a valve, and IDA need not stop
 * at those ticks: they are read from its dense output, as without the ABS.
 * The line pressure is a function of time within the current input modes,
 * so the scan ends at the next input corner tc; any restart (a corner, a
 * live change, a valve change) forgets the result. */
static long quiet_end_tick(sim *s, double tc)
{
	if (s->quiet_end > s->tick)
		return s->quiet_end;
	long j = s->tick + 1;
	for (int k = 0; k < 4; k++)
		if (s->abs.valve[k] != VALVE_APPLY)
			return s->quiet_end = j;
	for (; j < s->n_run && (double)j * s->Ts < tc - T_SAME_S; j++) {
		double t = (double)j * s->Ts;
		input_modes m = s->mode;
		brake_line bl;
		line_at(s, &m, pedal_at(s, &m, t), &bl);
		int armed = 0;
		for (int k = 0; k < 4; k++)
			armed |= circuit_line(&bl, k) >= s->p.abs.P_arm_Pa;
		if (armed)
			break;
	}
	return s->quiet_end = j;
}

/* Integrate from s->t to t1 (IDA).  Returns 0, 1 if the car stopped, or a
 * negative sim_status. */
static int ida_advance(sim *s, double t1)
{
	while (s->t < t1 - T_SAME_S) {
		if (s->need_restart && restart(s, 0) != 0)
			return SIM_ERR_SOLVER;
		double tc = next_corner(s, s->t);
		/* With the ABS fitted the valves may change at every tick, so IDA
		 * stops there unless none can change (quiet_end_tick); otherwise
		 * it steps freely and the ticks are read from its dense output,
		 * stopping only at input corners. */
		double tstop = fmin(tc, s->p.maneuver.t_end_s);
		if (abs_fitted(s))
			tstop = fmin(tstop, fmax(t1, (double)quiet_end_tick(s, tc) * s->Ts));
		/* IDA's first step after a restart scales with the distance to
		 * the first output time asked for; aiming at the next tick makes
		 * the step sequence independent of dt_out and the same with and
		 * without the ABS while no valve can switch. */
		if (s->drv_on)
			tstop = fmin(tstop, t1);  /* the steer's slope changes at the tick */
		double tout = fmin(t1, tstop);
		if (s->ida_fresh)
			tout = fmin(tout, (floor(s->t / s->Ts + TICK_ROUND) + 1.0) * s->Ts);
		s->ida_fresh = 0;
		int rf[NROOTS] = { 0 };
		int road_cross = 0;
		double t = s->t;
		int rc = dae_solve(s->dae, tout, tstop, &t, s->y, s->yp, rf);
		s->t = t;
		if (rc == DAE_FAIL) {
			set_err(s, "%s", dae_error(s->dae));
			return SIM_ERR_SOLVER;
		}
		if (rc == DAE_ROOT) {
			int locked = 0;
			for (int k = 0; k < 4; k++)
				if (rf[1 + k] && isnan(s->t_lock[k])) {
					record_lock(s, k, s->t);
					locked = 1;
				}
			/* A wheel at the end of its zone: the next zone from now on. */
			for (int k = 0; k < 4 && s->nroots > ROOT_ROAD0; k++)
				if (rf[ROOT_ROAD0 + k]) {
					/* and past every boundary the wheel is already
					 * at: a ramp end closer than the root's
					 * tolerance (road.transition_m of 1e-7 m), or
					 * equal to its start (S_i + T == S_i), gives
					 * no sign change of its own */
					int side = road_side_of(k);
					double x = road_x(s, s->y, k);
					s->zone[k]++;
					while (road_zone_end(&s->road, side, s->zone[k]) <= x)
						s->zone[k]++;
					s->t_road[k] = s->t;
					road_cross = 1;
				}
			if (road_cross) {
				road_hold(s);
				s->eval_cached = 0;
			}
			if (rf[0] && s->mode.braking)
				return 1;
			if (road_cross)
				want_restart(s, RESTART_COLD);  /* the friction changed */
			else if (locked)
				want_restart(s, RESTART_WARM);  /* a fresh start forgets the root */
			continue;
		}
		if (fabs(s->t - tc) < T_SAME_S)
			want_restart(s, RESTART_COLD);  /* an input corner: switch modes */
	}
	s->t = t1;
	return 0;
}

/* The two input records of a tick (include/absim/controller.h): what an
 * ECU measures, and what only the simulation knows. */
static void sense(sim *s, absim_sensors *in, absim_truth *tr)
{
	input_modes m = s->mode;
	brake_line bl;
	model_params tmp;

	in->t_s = s->t;
	line_at(s, &m, pedal_at(s, &m, s->t), &bl);
	double d = steer_at(s, &m, s->t);
	const model_params *mp = model_at(s, s->y, &tmp);
	for (int k = 0; k < 4; k++) {
		in->omega_radps[k] = s->y[IX_W0 + k];
		in->P_line_Pa[k] = circuit_line(&bl, k);
		in->Pw_Pa[k] = s->y[IX_PW0 + k];
		tr->V_ref_mps[k] = vehicle_heading_speed(&s->p.vehicle, k, s->y[IX_VX],
		                                         s->y[IX_VY], s->y[IX_R], d);
		double u = s->p.vehicle.rw_m * s->y[IX_W0 + k];
		tr->slip[k] = (tr->V_ref_mps[k] - u) / fmax(tr->V_ref_mps[k], s->p.solver.V_eps_mps);
		tr->mu_road[k] = vehicle_wheel_mu(mp, k);
	}
	in->P_mc_Pa = bl.Pmc_Pa;
	in->ax_mps2 = s->y[IX_AX];
	in->ay_mps2 = HAS_AY(s) ? s->y[IX_AY] : 0.0;
	in->brake_switch = pedal_at(s, &m, s->t) > 0.0;
	tr->mu_nominal = s->mp.mu_road;
	tr->t_analysis_s = s->t_stab;
	tr->zeta_pair = s->stab.zeta_pair;
	tr->spin = s->stab.spin;
	for (int i = 0; i < 3; i++) {
		tr->eig_re[i] = s->stab.re[i];
		tr->eig_im[i] = s->stab.im[i];
	}
	tr->t_brake_s = s->t_b;
}

static void analyse(sim *s)
{
	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;

	model_params tmp;
	const model_params *mp;

	if (s->p.solver.wheel != WHEEL_IDA)
		modes_at(s, s->t, &s->mode);
	mp = model_at(s, s->y, &tmp);
	inputs_at(s, &s->mode, s->t, s->y, &io);
	motion_of(s->y, &x);
	vehicle_eval_consistent(mp, &io.in, &x, s->y[IX_AX],
	                        HAS_AY(s) ? s->y[IX_AY] : 0.0, &o);
	s->eval = o;
	s->eval_cached = 1;
	stability_analyze(mp, &io.in, &x, o.Fz_N, o.slip, s->p.solver.jac,
	                  s->p.abs.sigma_spin, &s->stab);
	s->t_stab = s->t;
	s->thr_rear_used = abs_fitted(s) ? ctrl_threshold(s, W_RL) : NAN;
	s->t_thr = s->t;
	const abs_ctrl_type *ct = ctrl_type(s);
	if (ct->analysed && s->t >= s->t_b - T_SAME_S) {
		abs_ctrl c = ctrl_of(s);
		absim_sensors in;
		absim_truth tr;
		sense(s, &in, &tr);
		ct->analysed(&c, &tr);
	}
}

/* Work at tick j (doc/model.md 14.1 steps 1 and 3); 0, or -1 when the
 * controller failed (its message in s->err). */
static int do_tick(sim *s)
{
	if (s->p.solver.wheel != WHEEL_IDA)
		modes_at(s, s->t, &s->mode);
	absim_sensors in;
	absim_truth tr;
	sense(s, &in, &tr);
	if (s->p.abs.wheel_teeth > 0.0)
		abs_tooth_sample(&s->p.abs, &s->abs.tooth, s->t, in.omega_radps, in.omega_radps);
	const abs_ctrl_type *ct = ctrl_type(s);
	abs_ctrl c = ctrl_of(s);
	unsigned changed = 0;
	if (ct->tick(&c, &in, ct->truth(&s->p.abs) ? &tr : NULL, &changed) != 0)
		return -1;
	driver_tick(s);
	if (changed && abs_fitted(s)) {
		s->stats.valve_restarts++;
		if (s->p.solver.wheel == WHEEL_IDA)
			want_restart(s, RESTART_WARM);
	}
	if (!s->no_stability && s->tick % s->n_stab == 0)
		analyse(s);
	return 0;
}

static sim_status finish(sim *s, sim_status st)
{
	s->done = st;
	return st;
}

/* The next tick with work to do: every tick with the ABS fitted (or for the
 * analytic variant, whose macro steps run tick by tick); else the next
 * output or analysis tick, so that IDA is asked for half as many points. */
static long next_tick(const sim *s)
{
	long j = s->tick + 1;

	int driver = s->p.driver.mode == DRIVER_PATH && !s->steer_live;
	if (abs_fitted(s) || s->p.solver.wheel != WHEEL_IDA ||
	    (driver && (double)j * s->Ts >= s->t_b - T_SAME_S))
		return j;
	/* The next multiple of n_out or (with the analysis) of n_stab, but not
	 * past the end of the run: computed, not searched tick by tick. */
	long jn = (s->tick / s->n_out + 1) * s->n_out;
	if (!s->no_stability) {
		long js = (s->tick / s->n_stab + 1) * s->n_stab;
		if (js < jn)
			jn = js;
	}
	if (jn > s->n_run)
		jn = s->n_run;
	if (driver) {
		/* the path driver starts at the first tick at or after onset */
		double jb = ceil(s->t_b / s->Ts - TICK_ROUND);
		if ((double)jn > jb)
			jn = (long)jb;
	}
	return jn > j ? jn : j;
}

/* Advance to the next tick with work (next_tick).  Returns SIM_RUNNING,
 * SIM_STOPPED, SIM_END or an error. */
static void record(sim *s)
{
	if (!s->rec_fn)
		return;
	sim_current_sample(s, &s->rec);
	s->rec_valid = 1;
	s->rec_fn(s->rec_ctx, &s->rec);
}

static void snapring_auto(sim *s);
static void snapshot_fill(sim_snapshot *snap, const sim *s);

static sim_status advance_tick(sim *s)
{
	s->eval_cached = 0;
	s->rec_valid = 0;
	long jn = next_tick(s);
	double t1 = (double)jn * s->Ts;
	int stopped = 0, ended = 0;

	if (t1 >= s->p.maneuver.t_end_s - T_END_S) {
		t1 = s->p.maneuver.t_end_s;
		ended = 1;
	}
	if (s->p.solver.wheel == WHEEL_IDA) {
		int rc = ida_advance(s, t1);
		if (rc < 0)
			return finish(s, (sim_status)rc);
		stopped = rc == 1;
	} else {
		double h = s->Ts / s->n_sub;
		if (s->need_restart)
			restart(s, 0);  /* live change: re-derive the algebraic values */
		for (int i = 0; i < s->n_sub && !stopped; i++) {
			stopped = analytic_step(s, h);
			if (!finite_state(s))
				break;
		}
		if (!stopped)
			s->t = t1;
	}
	if (!finite_state(s)) {
		set_err(s, "the state became non-finite at t = %.6f s", s->t);
		return finish(s, SIM_ERR_NONFINITE);
	}
	if (stopped) {
		if (s->p.solver.wheel == WHEEL_IDA)
			make_consistent(s);
		if (!s->no_stability)
			analyse(s);
		record(s);
		return finish(s, SIM_STOPPED);
	}
	if (s->y[IX_VX] <= 0.0) {
		/* V >= |vx|: with V still above V_stop the car slides sideways
		 * or backwards, a sideslip of 90 deg or more: it spun (else it
		 * came to rest before the stop criterion applied, e.g. rolling
		 * resistance before brake onset) */
		double V = hypot(s->y[IX_VX], s->y[IX_VY]);
		set_err(s, "vx fell to %.4g m/s at t = %.6f s before the stop criterion "
		        "(speed %.3g m/s, sideslip %.0f deg%s)", s->y[IX_VX], s->t, V,
		        atan2(s->y[IX_VY], s->y[IX_VX]) * 180.0 / M_PI,
		        V >= s->p.maneuver.V_stop_mps ? ": the car spun" : "");
		return finish(s, SIM_ERR_REVERSE);
	}
	s->tick = jn;
	if (ended) {
		if (!s->no_stability)
			analyse(s);
		record(s);
		return finish(s, SIM_END);
	}
	if (do_tick(s) != 0)
		return finish(s, SIM_ERR_CONTROLLER);
	if (s->tick % s->n_stab == 0)
		record(s);
	if (s->ring)
		snapring_auto(s);
	return SIM_RUNNING;
}

void sim_current_sample(const sim *s, sim_sample *out)
{
	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;
	input_modes m;
	const double *y = s->y;
	model_params tmp;
	const model_params *mp = model_at(s, y, &tmp);
	abs_ctrl c = ctrl_view(s);
	const abs_ctrl_type *ct = ctrl_type(s);
	const absim_controller *desc = abs_ctrl_desc(&c);

	if (s->p.solver.wheel == WHEEL_IDA)
		m = s->mode;
	else
		modes_at(s, s->t, &m);
	memset(out, 0, sizeof *out);
	inputs_at(s, &m, s->t, y, &io);
	motion_of(y, &x);
	if (s->eval_cached)
		o = s->eval;
	else
		vehicle_eval_consistent(mp, &io.in, &x, y[IX_AX],
		                        HAS_AY(s) ? y[IX_AY] : 0.0, &o);
	out->t_s = s->t;
	out->vx_mps = y[IX_VX];
	out->vy_mps = y[IX_VY];
	out->r_radps = y[IX_R];
	out->rdot_radps2 = o.dr;
	out->ax_mps2 = o.ax_mps2;
	out->ay_mps2 = o.ay_mps2;
	out->X_m = y[IX_X];
	out->Y_m = y[IX_Y];
	out->psi_rad = y[IX_PSI];
	out->delta_rad = io.in.delta_rad;
	out->steer_hw_deg = io.in.delta_rad * (180.0 / M_PI) * s->p.driver.steering_ratio;
	out->pedal_N = io.Fp_N;
	out->V_mps = hypot(y[IX_VX], y[IX_VY]);
	out->FX_N = o.FX_N;
	out->FY_N = o.FY_N;
	out->MZ_Nm = o.MZ_Nm;
	for (int k = 0; k < 4; k++) {
		sim_wheel_sample *w = &out->w[k];
		w->omega_radps = y[IX_W0 + k];
		w->slip = o.slip[k];
		w->alpha_rad = o.alpha_rad[k];
		w->Fx_N = o.Fx_N[k];
		w->Fy_N = o.Fy_N[k];
		w->Fz_N = o.Fz_N[k];
		w->FB_N = o.FB_N[k];
		w->FL_N = o.FL_N[k];
		w->V_mps = o.V_mps[k];
		w->p_Pa = io.Pw[k];
		w->p_line_Pa = circuit_line(&io.line, k);
		w->Tb_Nm = s->p.solver.wheel == WHEEL_IDA ? o.Tb_eff_Nm[k] : io.in.Tb_Nm[k];
		w->Td_Nm = io.in.Td_Nm[k];
		w->phase = abs_fitted(s) ? (int)s->abs.phase[k] : 0;
		w->role = abs_ctrl_role(desc, w->phase);
		w->valve = (int)s->abs.valve[k];
		w->abs_cycles = s->abs.cycles[k];
		w->lam_ctrl = s->abs.lam[k];
		int ad = s->p.abs.mode == ABS_ADAPTIVE;
		w->p_mem_Pa = ad ? s->abs.ecu.P_mem_Pa[k] : NAN;
		w->p_est_Pa = ad ? s->abs.ecu.P_est_Pa[k] : NAN;
		w->t_lock_s = s->t_lock[k];
		w->lock_passive = s->lock_passive[k];
		w->mu = vehicle_wheel_mu(mp, k);
		w->t_road_s = s->t_road[k];
	}
	out->stab = s->stab;
	out->t_stab_s = s->t_stab;
	out->abs_mode = (int)s->p.abs.mode;
	out->slip_thr_front = abs_fitted(s) ? ct->threshold(&c, W_FL) : NAN;
	/* In force at this instant: at an analysis instant the one the ABS used
	 * there, not the update that acts from the next tick on (doc/model.md 14.1). */
	out->slip_thr_rear = !abs_fitted(s) ? NAN
	                     : s->t_thr == s->t ? s->thr_rear_used
	                     : ct->threshold(&c, W_RL);
	out->mu_road = s->mp.mu_road;
	out->road_s_m = s->ix_s >= 0 && s->road_live ? y[s->ix_s] - s->s_origin : NAN;
	out->abs_decel_est_mps2 = s->p.abs.mode == ABS_ADAPTIVE ? s->abs.ecu.a_est_mps2 : NAN;
	out->abs_decel_thr_mps2 = s->p.abs.mode == ABS_ADAPTIVE ? s->abs.ecu.a_dec_mps2 : NAN;
	out->kinetic_energy_J = vehicle_kinetic_energy(&s->p.vehicle, &x);
	out->braking = m.braking;
}

sim_status sim_step(sim *s, sim_sample *out)
{
	if (s->done) {
		sim_current_sample(s, out);
		return (sim_status)s->done;
	}
	double w0 = now_s();
	sim_status st;
	do {
		st = advance_tick(s);
	} while (st == SIM_RUNNING && s->tick % s->n_out != 0);
	if (s->rec_valid)
		*out = s->rec;  /* the same instant, already built for the recorder */
	else
		sim_current_sample(s, out);
	s->stats.wall_s += now_s() - w0;
	return st;
}

sim_status sim_advance(sim *s, double t_target_s, sim_sink_fn sink, void *ctx)
{
	sim_sample smp;
	sim_status st = s->done ? (sim_status)s->done : SIM_RUNNING;

	while (!s->done && s->t < t_target_s - T_SAME_S) {
		st = sim_step(s, &smp);
		if (st < 0)
			return st;
		if (sink)
			sink(ctx, &smp);
	}
	return st;
}

/* ---- construction ------------------------------------------------------ */

/* The largest tick count a run may have: t_end_s / period_s within the
 * preset ranges (3600 s / 1e-4 s), with room; keeps every tick product below
 * LONG_MAX on any platform with a 32-bit long. */
#define SIM_MAX_TICKS 100000000L

/* dt = ratio * Ts for a whole ratio >= 1, to 1e-6 relative.  The ratio is
 * checked before any conversion to an integer (an out-of-range double to
 * long conversion is undefined behaviour). */
static int check_grid(double dt, double Ts, long *ratio)
{
	double q = dt / Ts;

	if (!isfinite(q) || !(q >= 0.5))
		return 0;
	if (q > (double)SIM_MAX_TICKS) {
		/* longer than any run: the multiple test is moot */
		*ratio = SIM_MAX_TICKS;
		return 1;
	}
	double n = floor(q + 0.5);
	if (!(fabs(q - n) < 1e-6 * q))
		return 0;
	/* Intervals longer than the run are equivalent to one of the run's
	 * length (no tick past the end is reached): clamp, never wrap. */
	*ratio = (long)n;
	return 1;
}

static sim *sim_create(const absim_params *p, double delta_rad, int no_stability,
                       char *err, size_t errlen)
{
	sim *s = calloc(1, sizeof *s);

	if (!s) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	s->p = *p;
	s->no_stability = no_stability;
	s->Ts = p->abs.period_s;
	double run_ticks = p->maneuver.t_end_s / s->Ts;
	if (!(s->Ts > 0) || !(run_ticks >= 0) || run_ticks > (double)SIM_MAX_TICKS) {
		snprintf(err, errlen, "maneuver.t_end_s / abs.period_s = %g ticks; at most %ld "
		         "are allowed", run_ticks, SIM_MAX_TICKS);
		free(s);
		return NULL;
	}
	s->n_run = (long)ceil(run_ticks - TICK_ROUND);
	if (s->n_run < 1)
		s->n_run = 1;
	if (!check_grid(p->solver.dt_out_s, s->Ts, &s->n_out) ||
	    !check_grid(p->solver.stab_dt_s, s->Ts, &s->n_stab)) {
		snprintf(err, errlen, "solver.dt_out_s and solver.stab_dt_s must be positive "
		         "multiples of abs.period_s (%g s)", s->Ts);
		free(s);
		return NULL;
	}
	long nsub = 1;
	if (p->solver.wheel == WHEEL_ANALYTIC &&
	    (!check_grid(s->Ts, p->solver.h_analytic_s, &nsub) || nsub > 100000)) {
		snprintf(err, errlen, "abs.period_s must be a multiple of solver.h_analytic_s "
		         "(at most 100000 macro steps per period)");
		free(s);
		return NULL;
	}
	s->n_sub = (int)nsub;
	if (p->solver.wheel == WHEEL_IDA)
		s->n_sub = 1;
	if (s->n_out > s->n_run)
		s->n_out = s->n_run;
	if (s->n_stab > s->n_run)
		s->n_stab = s->n_run;
	s->mp.veh = p->vehicle;
	s->mp.tire = p->tire;
	s->mp.mu_road = p->mu;
	s->mp.V_eps_mps = p->solver.V_eps_mps;
	s->p.abs.V_eps_mps = p->solver.V_eps_mps;   /* one V_eps for model and ABS */
	s->mp.omega_eps_radps = p->solver.wheel == WHEEL_IDA ? p->solver.omega_eps_radps : 0.0;
	s->n = p->vehicle.lat_load_transfer ? IX_AY + 1 : IX_AX + 1;
	road_init(&s->road, p);
	s->mp.mu_per_wheel = road_has_boundaries(&s->road) ||
	                     s->road.side[ROAD_LEFT].base != p->mu ||
	                     s->road.side[ROAD_RIGHT].base != p->mu;
	s->ix_s = road_has_boundaries(&s->road) ? s->n++ : -1;
	s->nroots = s->ix_s >= 0 ? NROOTS : NROOTS_BASE;
	s->road_live = p->road.from == ROAD_FROM_START;
	s->s_origin = 0.0;
	s->V0 = p->maneuver.speed_kph / 3.6;
	s->delta_max_rad = delta_rad;
	s->t_b = p->maneuver.brake_start_s;
	s->pedal.t_change_s = s->t_b;
	s->pedal.F_start_N = 0.0;
	s->pedal.F_target_N = p->maneuver.pedal_kgf * ABSIM_G;
	s->pedal.tau_s = p->maneuver.pedal_tau_s;
	for (int k = 0; k < 4; k++) {
		s->t_lock[k] = NAN;
		s->t_road[k] = NAN;
		s->slip[k] = 0.0;
	}
	s->t_thr = NAN;
	s->y[IX_VX] = s->V0;
	for (int k = 0; k < 4; k++)
		s->y[IX_W0 + k] = s->V0 / p->vehicle.rw_m;
	s->p.abs.ebd = p->brake.proportioning == BRAKE_PROP_EBD;
	s->p.abs.Pk_Pa = p->brake.Pk_Pa;
	s->p.abs.alpha_p = p->brake.alpha_p;
	/* the adaptive ECU's calibration: the car's brake gains, wheel inertia, mass */
	s->p.abs.ecu.kT_front = p->brake.Awf_m2 * p->brake.BFf * p->brake.rdf_m;
	s->p.abs.ecu.kT_rear = p->brake.Awr_m2 * p->brake.BFr * p->brake.rdr_m;
	s->p.abs.ecu.Po_front_Pa = p->brake.Pof_Pa;
	s->p.abs.ecu.Po_rear_Pa = p->brake.Por_Pa;
	s->p.abs.ecu.Iw_kgm2 = p->vehicle.Iw_kgm2;
	s->p.abs.ecu.mass_kg = p->vehicle.mass_kg;
	s->p.abs.rw_m = p->vehicle.rw_m;
	s->p.abs.analysis_dt_s = p->solver.stab_dt_s;
	if (p->abs.plugin[0]) {
		s->plug = plugin_new(&s->p.abs, err, errlen);
		if (!s->plug) {
			free(s);
			return NULL;
		}
	}
	abs_ctrl c = ctrl_of(s);
	if (!ctrl_type(s)->init || ctrl_type(s)->init(&c, s->y + IX_W0, s->V0) != 0 ||
	    (s->p.abs.mode == ABS_PLUGIN && !s->plug)) {
		snprintf(err, errlen, "%s", s->p.abs.mode == ABS_PLUGIN && !s->plug
		         ? "abs.mode = plugin needs abs.plugin = PATH" : s->err);
		plugin_free(s->plug);
		free(s);
		return NULL;
	}
	abs_tooth_init(&s->p.abs, &s->abs.tooth, 0.0, s->y + IX_W0);
	road_locate(s);  /* s = 0: the wheels at their offsets (from the start) */

	/* Absolute tolerances: atol on SI states; pressures in MPa. */
	for (int i = 0; i < s->n; i++)
		s->atol[i] = p->solver.atol;
	for (int k = 0; k < 4; k++)
		s->atol[IX_PW0 + k] = p->solver.atol * 1e6;
	s->t = 0.0;
	set_ids(s);
	modes_at(s, 0.0, &s->mode);
	make_consistent(s);
	if (p->solver.wheel == WHEEL_IDA) {
		int dir[NROOTS] = { -1, -1, -1, -1, -1, 1, 1, 1, 1 };
		s->dae = dae_new(s->n, residual, s, s->nroots, roots, dir, p->solver.rtol,
		                 s->atol, p->solver.max_step_s, err, errlen);
		if (!s->dae) {
			free(s);
			return NULL;
		}
		if (dae_set_jacobian(s->dae, jacobian) != 0) {
			snprintf(err, errlen, "%s", dae_error(s->dae));
			sim_free(s);
			return NULL;
		}
		if (restart(s, 1) != 0) {
			snprintf(err, errlen, "%s", s->err);
			sim_free(s);
			return NULL;
		}
	}
	/* Tick 0 (doc/model.md 14.1: ABS tick and analysis on the state at t = 0). */
	s->tick = 0;
	if (do_tick(s) != 0 || (s->need_restart && restart(s, 0) != 0)) {
		snprintf(err, errlen, "%s", s->err);
		sim_free(s);
		return NULL;
	}
	return s;
}

/* Yaw rate at t_trim with the steer angle delta (no braking).  The probe
 * always integrates with IDA, whichever wheel integrator the run uses: the
 * wheels roll freely to t_trim, where the analytic variant's RK4 at 1 ms
 * cost 17x IDA's instructions (a trim of 32-46 ms against 1.3-1.4 ms), and
 * the two trims agreed to 1.7e-5 deg on every preset, under 1/70 of what the
 * trim's own yaw-rate tolerance allows (1e-4 rad/s is about 1.3e-3 deg on
 * the dry road).  tests/test_sim.c checks the analytic run's r(t_trim). */
static int trim_probe(const absim_params *p, double delta, double *r_out, long *work,
                      char *err, size_t errlen)
{
	absim_params q = *p;

	q.maneuver.brake_start_s = 1e9;
	q.maneuver.t_end_s = p->maneuver.trim_time_s;
	q.abs.mode = ABS_OFF;
	q.solver.wheel = WHEEL_IDA;
	sim *s = sim_create(&q, delta, 1, err, errlen);
	if (!s)
		return -1;
	/* Tick by tick, without building samples: only r(t_trim) is wanted. */
	sim_status st;
	do
		st = advance_tick(s);
	while (st == SIM_RUNNING);
	if (st < 0) {
		snprintf(err, errlen, "steer trim: %s", s->err);
		sim_free(s);
		return -1;
	}
	*r_out = s->y[IX_R];
	*work += s->stats.steps;
	sim_free(s);
	return 0;
}

#define TRIM_MAX_STEER_RAD 0.7  /* 40 deg */

/* Secant on the steer angle to the target radius (doc/model.md 12.2). */
static int trim_steer(const absim_params *p, double *delta_out, long *iters,
                      char *err, size_t errlen)
{
	double L = p->vehicle.a_m + p->vehicle.b_m;
	double V0 = p->maneuver.speed_kph / 3.6;
	/* The target radius, or the one of the target lateral acceleration. */
	double R0 = isnan(p->maneuver.lat_accel_mps2) ? p->maneuver.radius_m
	                                               : V0 * V0 / p->maneuver.lat_accel_mps2;
	double rstar = V0 / R0;
	double d0 = L / R0, d1 = 1.2 * L / R0, r0, r1;
	long work = 0;

	if (trim_probe(p, d0, &r0, &work, err, errlen) ||
	    trim_probe(p, d1, &r1, &work, err, errlen))
		return -1;
	*iters = 2;
	for (int i = 0; i < 8 && fabs(r1 - rstar) >= 1e-4; i++) {
		if (r1 == r0)
			break;
		double d2 = d1 + (rstar - r1) * (d1 - d0) / (r1 - r0);
		/* Keep the search among road-wheel angles a car has. */
		d2 = fmax(-TRIM_MAX_STEER_RAD, fmin(TRIM_MAX_STEER_RAD, d2));
		d0 = d1;
		r0 = r1;
		d1 = d2;
		if (trim_probe(p, d1, &r1, &work, err, errlen))
			return -1;
		(*iters)++;
	}
	if (fabs(r1 - rstar) >= 1e-4) {
		snprintf(err, errlen, "steer trim did not reach radius %g m: yaw rate %.5f rad/s "
		         "against %.5f rad/s after %ld runs (the road may not hold this turn)",
		         R0, r1, rstar, *iters);
		return -1;
	}
	*delta_out = d1;
	return 0;
}

/* ---- the trim memo ---------------------------------------------------- */

#define TRIM_MEMO_SLOTS 16

struct sim_trim_memo {
	absim_params key[TRIM_MEMO_SLOTS];
	double delta[TRIM_MEMO_SLOTS];
	long iters[TRIM_MEMO_SLOTS];
	int n, next;
};

/* The trim inputs of p (see sim.h); memcpy so that padding compares too. */
static void trim_key(const absim_params *p, absim_params *k)
{
	memcpy(k, p, sizeof *k);
	k->maneuver.brake_start_s = 0.0;
	k->maneuver.t_end_s = 0.0;
	k->maneuver.pedal_kgf = 0.0;
	k->maneuver.pedal_tau_s = 0.0;
	k->abs.mode = ABS_OFF;
	/* the path driver acts from brake onset only; the steering ratio
	 * scales an output */
	memset(&k->driver, 0, sizeof k->driver);
}

sim_trim_memo *sim_trim_memo_new(void)
{
	return calloc(1, sizeof(sim_trim_memo));
}

void sim_trim_memo_free(sim_trim_memo *m)
{
	free(m);
}

/* The steer angle of p: given, trimmed (through the memo when m is not
 * NULL), or 0 for a straight run.  0, or -1 with the message in err. */
static int steer_of(const absim_params *p, sim_trim_memo *m, double *delta, long *iters,
                    char *err, size_t errlen)
{
	absim_params k;

	*delta = 0.0;
	*iters = 0;
	if (!isnan(p->maneuver.steer_deg)) {
		*delta = p->maneuver.steer_deg * M_PI / 180.0;
		return 0;
	}
	if (!(p->maneuver.radius_m > 0.0 || !isnan(p->maneuver.lat_accel_mps2)))
		return 0;
	if (m) {
		trim_key(p, &k);
		for (int i = 0; i < m->n; i++)
			if (memcmp(&m->key[i], &k, sizeof k) == 0) {
				*delta = m->delta[i];
				*iters = m->iters[i];
				return 0;
			}
	}
	if (trim_steer(p, delta, iters, err, errlen))
		return -1;
	if (m) {
		m->key[m->next] = k;
		m->delta[m->next] = *delta;
		m->iters[m->next] = *iters;
		m->next = (m->next + 1) % TRIM_MEMO_SLOTS;
		if (m->n < TRIM_MEMO_SLOTS)
			m->n++;
	}
	return 0;
}

sim *sim_new_memo(const absim_params *p, sim_trim_memo *m, char *err, size_t errlen)
{
	double w0 = now_s();
	double delta;
	long iters;

	if (steer_of(p, m, &delta, &iters, err, errlen))
		return NULL;
	sim *s = sim_create(p, delta, 0, err, errlen);
	if (!s)
		return NULL;
	s->steer_trim_deg = delta * 180.0 / M_PI;
	s->p.maneuver.steer_deg = s->steer_trim_deg;
	s->stats.trim_iterations = iters;
	s->stats.wall_s = now_s() - w0;
	return s;
}

sim *sim_new(const absim_params *p, char *err, size_t errlen)
{
	return sim_new_memo(p, NULL, err, errlen);
}

void sim_free(sim *s)
{
	if (!s)
		return;
	dae_free(s->dae);
	plugin_free(s->plug);
	free(s);
}

void sim_set_recorder(sim *s, sim_sink_fn fn, void *ctx)
{
	s->rec_fn = fn;
	s->rec_ctx = ctx;
	s->rec_valid = 0;
}

int sim_done(const sim *s)
{
	return s->done != 0;
}

double sim_time(const sim *s)
{
	return s->t;
}

const absim_params *sim_params(const sim *s)
{
	return &s->p;
}

double sim_steer_trimmed_deg(const sim *s)
{
	return s->steer_trim_deg;
}

void sim_get_stats(const sim *s, sim_stats *out)
{
	*out = s->stats;
	if (s->dae) {
		dae_stats d;
		dae_get_stats(s->dae, &d);
		out->steps = d.steps;
		out->residual_evals = d.residual_evals;
		out->jacobian_evals = d.jacobian_evals;
		out->newton_iters = d.newton_iters;
		out->err_test_fails = d.err_test_fails;
		out->conv_fails = d.conv_fails;
		out->restarts = d.restarts;
	} else {
		out->residual_evals = s->rk4_evals;
	}
}

const char *sim_error(const sim *s)
{
	return s->err;
}

const char *sim_strerror(sim_status st)
{
	switch (st) {
	case SIM_RUNNING: return "running";
	case SIM_STOPPED: return "stopped";
	case SIM_END: return "reached t_end";
	case SIM_ERR_SOLVER: return "solver failure";
	case SIM_ERR_NONFINITE: return "non-finite state";
	case SIM_ERR_REVERSE: return "vehicle reversed before stopping";
	case SIM_ERR_CONTROLLER: return "the ABS controller failed";
	}
	return "unknown status";
}

/* ---- live changes ------------------------------------------------------ */

void sim_set_pedal_kgf(sim *s, double kgf)
{
	s->eval_cached = 0;
	if (s->done)
		return;
	double F = fmax(kgf, 0.0) * ABSIM_G;
	s->p.maneuver.pedal_kgf = fmax(kgf, 0.0);
	if (s->t < s->t_b - T_SAME_S) {
		s->pedal.F_target_N = F;  /* takes effect at brake onset */
		return;
	}
	s->pedal.F_start_N = pedal_at(s, &s->mode, s->t);
	s->pedal.t_change_s = s->t;
	s->pedal.F_target_N = F;
	want_restart(s, RESTART_COLD);
}

void sim_set_steer_deg(sim *s, double deg)
{
	s->eval_cached = 0;
	if (s->done)
		return;
	s->steer_live = 1;
	s->steer_live_rad = deg * M_PI / 180.0;
	s->p.maneuver.steer_deg = deg;
	want_restart(s, RESTART_COLD);
}

void sim_set_mu(sim *s, double mu)
{
	s->eval_cached = 0;
	if (s->done || !(mu > 0.0))
		return;
	s->mp.mu_road = mu;
	s->p.mu = mu;
	/* a uniform road from now on (the arc length state, if any, stays) */
	s->p.road.mu_left = s->p.road.mu_right = NAN;
	s->p.road.both.n = s->p.road.left.n = s->p.road.right.n = 0;
	road_init(&s->road, &s->p);
	s->mp.mu_per_wheel = 0;
	for (int k = 0; k < 4; k++)
		s->zone[k] = 0;
	road_hold(s);
	want_restart(s, RESTART_COLD);
}

int sim_set_abs_mode(sim *s, abs_mode m)
{
	s->eval_cached = 0;
	const abs_ctrl_type *to = abs_ctrl_of(m);
	if (s->done || m == s->p.abs.mode || !to || (to->needs_plugin && !s->plug))
		return 0;
	abs_mode from = s->p.abs.mode;
	abs_switch w;
	input_modes md = s->mode;
	brake_line bl;
	line_at(s, &md, pedal_at(s, &md, s->t), &bl);
	for (int k = 0; k < 4; k++) {
		w.omega_radps[k] = s->y[IX_W0 + k];
		w.P_line_Pa[k] = circuit_line(&bl, k);
		w.Pw_Pa[k] = s->y[IX_PW0 + k];
	}
	w.V0_mps = hypot(s->y[IX_VX], s->y[IX_VY]);
	s->p.abs.mode = m;
	abs_ctrl c = ctrl_of(s);
	/* the row carries over what the controllers share, or starts over */
	int rc = to->switch_in(&c, from, &w);
	want_restart(s, RESTART_COLD);
	if (rc != 0) {
		s->p.abs.mode = from;
		return -1;
	}
	return 0;
}

const absim_controller *sim_controller(const sim *s)
{
	abs_ctrl c = ctrl_view(s);
	return abs_ctrl_desc(&c);
}

const char *sim_abs_label(const sim *s)
{
	if (s->p.abs.mode == ABS_PLUGIN)
		return sim_controller(s)->name;
	return abs_mode_name(s->p.abs.mode);
}

const char *sim_phase_name(const sim *s, int ph)
{
	const absim_controller *d = sim_controller(s);

	if (ph == 0)
		return "none";
	return ph > 0 && ph < d->nphases ? d->phase_names[ph] : "?";
}

/* ---- snapshots (sim.h) ------------------------------------------------- */

struct sim_snapshot {
	struct sim s;           /* the value; its pointer members are NULL      */
	dae_stats ds;           /* the solver's counters at the instant         */
	double h_last;          /* IDA's last accepted step there               */
	int pinned;             /* taken on demand: the ring's thinning keeps it */
};

sim_snapshot *sim_snapshot_take(const sim *s)
{
	sim_snapshot *snap = malloc(sizeof *snap);

	if (!snap)
		return NULL;
	snapshot_fill(snap, s);
	return snap;
}

static void snapshot_fill(sim_snapshot *snap, const sim *s)
{
	memset(snap, 0, sizeof *snap);
	snap->s = *s;
	snap->s.dae = NULL;
	snap->s.rec_fn = NULL;
	snap->s.rec_ctx = NULL;
	snap->s.ring = NULL;
	if (s->dae) {
		dae_get_stats(s->dae, &snap->ds);
		snap->h_last = dae_last_step(s->dae);
	}
}

void sim_snapshot_free(sim_snapshot *snap)
{
	free(snap);
}

double sim_snapshot_time(const sim_snapshot *snap)
{
	return snap->s.t;
}

int sim_snapshot_exact(const sim_snapshot *snap)
{
	return snap->s.p.solver.wheel != WHEEL_IDA || snap->s.done != 0 ||
	       snap->s.need_restart != 0;
}

size_t sim_snapshot_bytes(void)
{
	return sizeof(sim_snapshot);
}

int sim_snapshot_restore(sim *s, const sim_snapshot *snap, char *err, size_t errlen)
{
	const struct sim *o = &snap->s;

	if (o->p.solver.wheel != s->p.solver.wheel || o->n != s->n ||
	    o->p.solver.rtol != s->p.solver.rtol || o->p.solver.atol != s->p.solver.atol ||
	    o->p.solver.max_step_s != s->p.solver.max_step_s) {
		snprintf(err, errlen, "the snapshot's solver (wheel integrator, state size, "
		         "tolerances, step limit) differs from this run's; use sim_branch");
		return -1;
	}
	dae *d = s->dae;
	sim_sink_fn fn = s->rec_fn;
	void *ctx = s->rec_ctx;
	sim_snapring *ring = s->ring;
	*s = *o;
	s->dae = d;
	s->rec_fn = fn;
	s->rec_ctx = ctx;
	s->ring = ring;
	s->rec_valid = 0;
	if (ring)
		sim_snapring_truncate(ring, s->t);   /* this run goes on from here */
	/* IDA's step history (its order, the divided differences of its
	 * last steps, its error weights) has no public setter: the solver
	 * restarts here from the state, at order 1, from the last step the
	 * original took (a pending restart, which the original took here
	 * too, is the same restart and repeats it bit for bit).  The analytic
	 * variant keeps its whole state in the struct and needs no restart. */
	if (d) {
		dae_set_stats(d, &snap->ds);
		dae_set_last_step(d, snap->h_last);
		if (!s->done)
			want_restart(s, RESTART_WARM);
	}
	return 0;
}

sim *sim_branch(const sim_snapshot *snap, char *err, size_t errlen)
{
	/* A run of the snapshot's own parameters (no trim: its steer angle
	 * is the snapshot's), its state then replaced by the snapshot's. */
	sim *s = sim_create(&snap->s.p, snap->s.delta_max_rad, snap->s.no_stability,
	                    err, errlen);

	if (!s)
		return NULL;
	if (sim_snapshot_restore(s, snap, err, errlen) != 0) {
		sim_free(s);
		return NULL;
	}
	return s;
}

/* ---- the snapshot ring ------------------------------------------------- */

struct sim_snapring {
	sim_snapshot *slot;     /* cap slots, n used, in time order            */
	int cap, n;
	double interval_s;      /* automatic: every interval_s of run time     */
	double interval0_s;
	double next_t;          /* the next automatic snapshot's time          */
	long thinned;           /* times the interval was doubled              */
};

sim_snapring *sim_snapring_new(int capacity, double interval_s)
{
	if (capacity < 2 || capacity > SIM_SNAPRING_MAX || !(interval_s > 0.0) ||
	    !isfinite(interval_s))
		return NULL;
	sim_snapring *r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->slot = calloc((size_t)capacity, sizeof *r->slot);
	if (!r->slot) {
		free(r);
		return NULL;
	}
	r->cap = capacity;
	r->interval_s = r->interval0_s = interval_s;
	r->next_t = 0.0;
	return r;
}

void sim_snapring_free(sim_snapring *r)
{
	if (!r)
		return;
	free(r->slot);
	free(r);
}

size_t sim_snapring_bytes(const sim_snapring *r)
{
	return sizeof *r + (size_t)r->cap * sizeof *r->slot;
}

int sim_snapring_count(const sim_snapring *r)
{
	return r->n;
}

double sim_snapring_interval(const sim_snapring *r)
{
	return r->interval_s;
}

const sim_snapshot *sim_snapring_get(const sim_snapring *r, int i)
{
	return i >= 0 && i < r->n ? &r->slot[i] : NULL;
}

const sim_snapshot *sim_snapring_at(const sim_snapring *r, double t_s)
{
	for (int i = r->n - 1; i >= 0; i--)
		if (r->slot[i].s.t <= t_s + T_SAME_S)
			return &r->slot[i];
	return NULL;
}

static void snapring_next(sim_snapring *r, double t)
{
	r->next_t = (floor(t / r->interval_s + TICK_ROUND) + 1.0) * r->interval_s;
}

void sim_snapring_truncate(sim_snapring *r, double t_s)
{
	while (r->n > 0 && r->slot[r->n - 1].s.t > t_s + T_SAME_S)
		r->n--;
	snapring_next(r, r->n > 0 ? r->slot[r->n - 1].s.t : t_s);
}

void sim_snapring_clear(sim_snapring *r)
{
	r->n = 0;
	r->interval_s = r->interval0_s;
	r->thinned = 0;
	r->next_t = 0.0;
}

/* Full: drop every second automatic snapshot (the first one stays) and
 * double the interval, so the ring spans the whole run at half the
 * resolution; if every snapshot is pinned, drop the oldest. */
static void snapring_thin(sim_snapring *r)
{
	int w = 0, nauto = 0;

	for (int i = 0; i < r->n; i++) {
		int keep = r->slot[i].pinned || (nauto++ % 2) == 0;
		if (keep) {
			if (w != i)
				r->slot[w] = r->slot[i];
			w++;
		}
	}
	if (w == r->n) {
		memmove(r->slot, r->slot + 1, (size_t)(r->n - 1) * sizeof *r->slot);
		w = r->n - 1;
	} else {
		r->interval_s *= 2.0;
		r->thinned++;
	}
	r->n = w;
}

static int snapring_add(sim_snapring *r, const sim *s, int pinned)
{
	/* A later run of the same ring (a branch) forgets what lay after it. */
	while (r->n > 0 && r->slot[r->n - 1].s.t > s->t + T_SAME_S)
		r->n--;
	if (r->n > 0 && fabs(r->slot[r->n - 1].s.t - s->t) <= T_SAME_S) {
		pinned |= r->slot[r->n - 1].pinned;
		r->n--;          /* the same instant: the newer state replaces it */
	}
	if (r->n == r->cap)
		snapring_thin(r);
	snapshot_fill(&r->slot[r->n], s);
	r->slot[r->n].pinned = pinned;
	r->n++;
	snapring_next(r, s->t);
	return r->n - 1;
}

int sim_snapring_push(sim_snapring *r, const sim *s)
{
	return snapring_add(r, s, 1);
}

/* Due every interval; taken at the first tick from then on at which the
 * solver restarts anyway (an ABS valve change, a corner, a lock: the
 * snapshot is then exact, sim_snapshot_exact), or half an interval late
 * at the latest. */
static void snapring_auto(sim *s)
{
	sim_snapring *r = s->ring;

	if (s->t < r->next_t - T_SAME_S)
		return;
	if (s->dae && !s->need_restart && s->t < r->next_t + 0.5 * r->interval_s - T_SAME_S)
		return;
	snapring_add(r, s, 0);
}

sim_snapring *sim_get_snapring(const sim *s)
{
	return s->ring;
}

void sim_set_snapring(sim *s, sim_snapring *r)
{
	s->ring = r;
	if (r) {
		snapring_next(r, s->t);
		if (r->n == 0 || r->slot[r->n - 1].s.t < s->t - T_SAME_S)
			snapring_add(r, s, 0);   /* the instant it is attached */
	}
}
