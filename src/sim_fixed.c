/*
 * sim_fixed.c - wheel integrator "fixed_step": the coupled model of
 * sim_model.c (body, wheel speeds, wheel pressures, the speed hold, the
 * arc length), the same equations IDA solves, integrated with classic RK4
 * (sim_rk4.c) at a fixed step h = solver.h_fixed_s that divides the ABS
 * period (default: one step per tick).  The fast path for many-run work.
 *
 * The wheel pressures, where they are states (a modulator, or the line
 * lag without one), are not RK4 components: each depends on nothing but
 * its valve, held over the step, and the line pressure, a function of
 * time, so each step solves it in closed form (ratelag.h, pressure_tracks)
 * and the RK4 stages read it at their instants.  The corner where the
 * modulator's rate leaves its limit (a dump ramp reaching tau_h R_dump, a
 * build coming within tau_h R of the line) is then exact wherever it falls
 * in the step; across it RK4 would drop to first order (about 1.2 kPa per
 * dump at 5 ms, enough to move later valve decisions by a tick).
 *
 * No step crosses a discontinuity of the inputs: valves and the path
 * driver's steer slope change only at ticks, which are step boundaries;
 * the steer ramp's end, brake onset and the booster's jump-in end a step
 * (the input modes are those of the step's start, sim_modes_at), and so
 * does a wheel pressure reaching its push-out pressure, the brake
 * torque's corner (pushout_corner).  Inside
 * a step the events are found on its end values and located by linear
 * interpolation between its two ends; the step is then taken again from
 * its start to the event, and the event applied there:
 *   - V = v_stop (braking): the run stops there;
 *   - a wheel's speed reaching 0: the wheel locks (below);
 *   - a locked wheel's net torque turning positive: it is released;
 *   - a wheel reaching the end of its road zone: the next zone's friction;
 *   - a wheel's contact point reaching the line (road.split = line): the
 *     other side's friction.
 * The lock record (omega = omega_lock) is interpolated without a redo.
 *
 * Locked wheels are a state (wlocked): a wheel at omega = 0 stays there,
 * domega/dt = 0, while the brake torque exceeds what the tire turns it
 * back with (rw F_B + T_d at full slip), and is released when it no longer
 * does.  The brake torque is applied in full (no solver.omega_eps_radps
 * regularisation, whose slope Tb/omega_eps at a locked wheel would be an
 * eigenvalue of order -1e5 1/s).  IDA's regularised torque lets a "locked"
 * wheel creep at omega ~ omega_eps (T_b omega/omega_eps = rw F_B); here
 * it is exactly 0.
 *
 * Low-speed guard.  A free-rolling wheel's speed has the eigenvalue
 *   lambda = d(domega/dt)/domega = -rw^2 C_k / (Iw V_k),
 * C_k = dF_B/ds at s = 0 at its load and friction (the slip
 * s = (V - rw omega)/V gives ds/domega = -rw/V).  It grows as 1/V; RK4 is
 * stable on the negative real axis for |h lambda| <= 2.785.  Each step's
 * length is h_fixed_s halved until |h lambda_max| <= GUARD_HLAMBDA over the
 * wheels that turn, lambda taken at the step's start; locked wheels have
 * no such mode.  At default parameters lambda is about -1400/V 1/s, so a
 * 5 ms step halves below about 2.8 m/s.  The pressures' own eigenvalue
 * -1/tau bounds nothing: their closed form is exact for any tau.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ratelag.h"
#include "sim_impl.h"
#include "tire.h"

#define GUARD_HLAMBDA 2.5       /* |h lambda| allowed: RK4's 2.785 with a margin */
#define GUARD_MAX_HALVINGS 10   /* h_fixed_s / 1024 at the lowest speeds      */
#define GUARD_DSLIP 1e-4        /* slip step of the stiffness difference      */
#define EVENT_TIE 1e-9          /* events this close (fraction of a step) coincide */

typedef struct {
	input_modes m;
	double ax[2];              /* the fixed point's start, then the stage's ax  */
	double axs[3];             /* ax at stages 0, 1 and 2 (the predictor's data) */
	double axdot;              /* d ax/dt at the start (the last step's)        */
	int first_cached;          /* stage 0 is s->fx_o                            */
	inputs io0;                /* stage 0's inputs and model evaluation         */
	vehicle_eval_out o0;
	int pw_exact;              /* the wheel pressures in closed form (pw[])     */
	double h_rk;               /* the RK4 step being taken (h, or to an event)  */
	ratelag pw[4];             /* each wheel's pressure over the step           */
} fixed_ctx;

#define AX_TOL 1e-10            /* |g(ax) - ax|, m/s^2: vehicle_eval_consistent's */
#define AX_MAX_EVALS 30
/* An RK4 stage's ax comes from fixed-point steps ax <- g(ax) that start
 * at a predicted ax; the loads then carry the last iterate's error times
 * the map's contraction |g'| ~ 0.01 (a load moved per m/s^2 changes FX by
 * about 1 % of m).  Stage 1 (t0 + h/2) predicts from the start with the
 * last step's slope, which a valve change at the tick breaks: two steps
 * (the second re-evaluates the loads only, vehicle_eval_reload).  Stage 2
 * (the same instant) starts from stage 1's ax, stage 3 (t0 + h) from the
 * line through the start and stage 2: one step each.  Every step's end is
 * still solved to AX_TOL (fixed_consistent).  Measured on the 79 cases of
 * make bench-agreement against IDA at rtol 1e-9 (worst fraction of a
 * tolerance): one step at every stage 0.095 yaw-rate ratio and 0.24 path
 * deviation on fig3-7-adaptive, and 426 against IDA's 451 deg of hand
 * wheel on r13h's unladen split-mu adaptive run; this rule 0.016, 0.038
 * and 450.7 deg, at 3.6 M instructions more on fig3-4-abs (two steps at
 * every stage: 10.4 M more, no closer). */
static const int stage_ax_evals[4] = { AX_MAX_EVALS, 2, 1, 1 };

/* The load-transfer fixed point ax = g(ax) = FX(Fz(ax))/m (without lateral
 * transfer) by the secant method on g(ax) - ax from ax0: the same
 * criterion as vehicle_eval_consistent's iteration (the evaluation at the
 * last ax, |g - ax| < 1e-10 m/s^2), in 2-3 model evaluations instead of
 * its ~5 from the previous stage's value; at most max_evals. */
static void solve_ax(sim *s, const model_params *mp, const vehicle_input *in,
                     const vehicle_motion *x, double ax0, int max_evals,
                     vehicle_eval_out *o)
{
	double xa = ax0;

	vehicle_eval(mp, in, x, xa, 0.0, o);
	double fa = o->ax_mps2 - xa, xb = o->ax_mps2;
	for (int it = 1; fabs(fa) >= AX_TOL && it < max_evals; it++) {
		vehicle_eval_reload(mp, in, x, xb, 0.0, o);
		s->rk4_evals++;
		double fb = o->ax_mps2 - xb;
		if (fabs(fb) < AX_TOL)
			break;
		double xn = fb != fa ? xb - fb * (xb - xa) / (fb - fa) : o->ax_mps2;
		xa = xb;
		fa = fb;
		xb = xn;
	}
}

/* Model evaluation at (t, y) under modes m with ax (ay) consistent (at
 * most max_evals evaluations for ax alone). */
static void fixed_eval(sim *s, const input_modes *m, double t, const double *y,
                       double ax[2], int max_evals, inputs *io, vehicle_eval_out *o)
{
	vehicle_motion x;
	model_params tmp;
	const model_params *mp = sim_model_at(s, y, &tmp);

	sim_inputs_at(s, m, t, y, io);
	motion_of(y, &x);
	if (HAS_AY(s))
		vehicle_eval_consistent(mp, &io->in, &x, ax[0], ax[1], o);
	else
		solve_ax(s, mp, &io->in, &x, ax[0], max_evals, o);
	s->rk4_evals++;
	ax[0] = o->ax_mps2;
	ax[1] = o->ay_mps2;
}

static void fixed_rates(sim *s, int stage, double t, const double *y, double *dy,
                        void *vctx)
{
	fixed_ctx *c = vctx;
	inputs io;
	vehicle_eval_out o;
	double yp[NX_MAX];

	if (c->pw_exact && stage > 0) {
		/* the stage's instant exactly (t - t0 would round) */
		double tau = stage == 3 ? c->h_rk : 0.5 * c->h_rk;
		memcpy(yp, y, sizeof yp);
		for (int k = 0; k < 4; k++)
			yp[IX_PW0 + k] = ratelag_at(&c->pw[k], tau);
		y = yp;
	}
	if (stage == 0 && c->first_cached) {
		sim_inputs_at(s, &c->m, t, y, &io);
		o = s->fx_o;
	} else {
		if (stage == 1)     /* at t0 + h/2 */
			c->ax[0] = c->axs[0] + 0.5 * c->h_rk * c->axdot;
		else if (stage == 2)
			c->ax[0] = c->axs[1];
		else if (stage == 3)
			c->ax[0] = 2.0 * c->axs[2] - c->axs[0];
		fixed_eval(s, &c->m, t, y, c->ax, stage_ax_evals[stage], &io, &o);
	}
	if (stage == 0) {
		c->ax[0] = o.ax_mps2;
		c->io0 = io;
		c->o0 = o;
	}
	if (stage < 3)
		c->axs[stage] = c->ax[0];
	memset(dy, 0, sizeof(double) * NX_MAX);
	sim_state_rates(s, &c->m, y, &io, &o, dy);
	for (int k = 0; k < 4; k++)
		if (s->wlocked[k])
			dy[IX_W0 + k] = 0.0;
}

/* Net torque on wheel k, N m: > 0 turns it forward. */
static double net_torque(const sim *s, const inputs *io, const vehicle_eval_out *o, int k)
{
	return s->p.vehicle.rw_m * o->FB_N[k] - io->in.Tb_Nm[k] + io->in.Td_Nm[k];
}

/* The algebraic components at s->t from the state: Pw (without a
 * modulator) the line pressure, ax (ay) the load-transfer fixed point. */
static void fixed_consistent(sim *s, const input_modes *m, inputs *io, vehicle_eval_out *o)
{
	double ax[2] = { s->y[IX_AX], HAS_AY(s) ? s->y[IX_AY] : 0.0 };

	sim_inputs_at(s, m, s->t, s->y, io);
	if (!pw_dynamic(s))
		for (int k = 0; k < 4; k++)
			s->y[IX_PW0 + k] = circuit_line(&io->line, k);
	fixed_eval(s, m, s->t, s->y, ax, AX_MAX_EVALS, io, o);
	s->y[IX_AX] = ax[0];
	if (HAS_AY(s))
		s->y[IX_AY] = ax[1];
	s->fx_o = *o;
	s->fx_valid = 1;
}

/* Halvings of h0 the low-speed guard asks for at the current state: the
 * wheels' eigenvalues (above). */
static int guard_halvings(sim *s, const input_modes *m, double h0)
{
	inputs io;
	vehicle_motion x;
	vehicle_eval_out o;
	model_params tmp;
	const model_params *mp = sim_model_at(s, s->y, &tmp);
	const vehicle_params *v = &s->p.vehicle;
	double lam = 0.0;

	if (s->fx_valid) {
		o = s->fx_o;   /* the consistent evaluation at this state */
	} else {
		sim_inputs_at(s, m, s->t, s->y, &io);
		motion_of(s->y, &x);
		vehicle_eval(mp, &io.in, &x, s->y[IX_AX], HAS_AY(s) ? s->y[IX_AY] : 0.0, &o);
	}
	for (int k = 0; k < 4; k++) {
		if (s->wlocked[k])
			continue;
		tire_input ti = { o.Fz_N[k], o.alpha_rad[k], 0.0, vehicle_wheel_mu(mp, k) };
		tire_output f0, f1;
		mp->tire_model->forces(&mp->tire, &ti, &f0);
		ti.slip = GUARD_DSLIP;
		mp->tire_model->forces(&mp->tire, &ti, &f1);
		double C = (f1.FB_N - f0.FB_N) / GUARD_DSLIP;
		double Vk = fmax(o.V_mps[k], s->p.solver.V_eps_mps);
		lam = fmax(lam, v->rw_m * v->rw_m * fabs(C) / (v->Iw_kgm2 * Vk));
	}
	int n = 0;
	for (double hl = h0 * lam; hl > GUARD_HLAMBDA && n < GUARD_MAX_HALVINGS; hl *= 0.5)
		n++;
	return n;
}

/* The next input corner after t under the modes of t (steer ramp end,
 * brake onset, booster jump-in), INFINITY if none. */
static double fixed_next_corner(const sim *s, const input_modes *m, double t)
{
	double tc = INFINITY;
	const double eps = T_CORNER_S;

	if (m->ramp_on && s->p.maneuver.steer_ramp_s > t + eps)
		tc = fmin(tc, s->p.maneuver.steer_ramp_s);
	if (!m->braking && s->t_b > t + eps)
		tc = fmin(tc, s->t_b);
	if (m->braking) {
		double tj = pedal_crossing_time(&s->pedal, t + eps,
		                                brake_pedal_jump_in_N(&s->p.brake));
		if (tj > t + eps)
			tc = fmin(tc, tj);
	}
	return tc;
}

enum { EV_NONE, EV_STOP, EV_LOCK, EV_UNLOCK, EV_ROAD, EV_LINE };

typedef struct {
	double theta;              /* fraction of the step at the first event  */
	int kind[5];               /* per slot: 0 stop, 1..4 wheels' own event  */
	double th[5];
} fixed_events;

/* Events between (y0, stage-0 evaluation) and (y1, its end evaluation). */
static void find_events(const sim *s, const input_modes *m, const double *y0,
                        const fixed_ctx *c, const double *y1, const inputs *io1,
                        const vehicle_eval_out *o1, fixed_events *ev)
{
	ev->theta = 2.0;
	for (int i = 0; i < 5; i++) {
		ev->kind[i] = EV_NONE;
		ev->th[i] = 2.0;
	}
	double V0 = hypot(y0[IX_VX], y0[IX_VY]), V1 = hypot(y1[IX_VX], y1[IX_VY]);
	double Vs = s->p.maneuver.V_stop_mps;
	if (m->braking && V1 < Vs) {
		ev->kind[0] = EV_STOP;
		ev->th[0] = V0 > Vs ? (V0 - Vs) / (V0 - V1) : 1.0;
	}
	for (int k = 0; k < 4; k++) {
		int j = IX_W0 + k;
		double th = 2.0;
		int kind = EV_NONE;
		if (!s->wlocked[k] && y1[j] <= 0.0) {
			kind = EV_LOCK;
			th = y0[j] > 0.0 ? y0[j] / (y0[j] - y1[j]) : 0.0;
		} else if (s->wlocked[k] && net_torque(s, io1, o1, k) > 0.0) {
			double n0 = net_torque(s, &c->io0, &c->o0, k), n1 = net_torque(s, io1, o1, k);
			kind = EV_UNLOCK;
			th = n0 < 0.0 ? -n0 / (n1 - n0) : 0.0;
		}
		if (s->ix_s >= 0 && s->road_live) {
			double end = road_zone_end(&s->road, road_side_of(k), s->zone[k]);
			double x0 = sim_road_x(s, y0, k), x1 = sim_road_x(s, y1, k);
			if (isfinite(end) && x1 >= end) {
				double tr = x0 < end ? (end - x0) / (x1 - x0) : 0.0;
				if (tr < th) {
					th = tr;
					kind = EV_ROAD;
				}
			}
		}
		if (s->road.line) {
			/* the distance on the side the wheel is held on */
			double g0 = sim_line_g(s, y0, k), g1 = sim_line_g(s, y1, k);
			double tr = g0 > 0.0 ? g0 / (g0 - g1) : 0.0;
			if (g1 < 0.0 && tr < th) {
				th = tr;
				kind = EV_LINE;
			}
		}
		ev->kind[1 + k] = kind;
		ev->th[1 + k] = th;
	}
	for (int i = 0; i < 5; i++)
		if (ev->kind[i] != EV_NONE)
			ev->theta = fmin(ev->theta, ev->th[i]);
}

/* Apply the events at the step's (new) end; 1 if the car stopped. */
static int apply_events(sim *s, const fixed_events *ev)
{
	int crossed = 0;

	for (int i = 1; i < 5; i++) {
		int k = i - 1;
		if (ev->kind[i] == EV_NONE || ev->th[i] > ev->theta + EVENT_TIE)
			continue;
		if (ev->kind[i] == EV_LOCK) {
			s->wlocked[k] = 1;
			s->y[IX_W0 + k] = 0.0;
		} else if (ev->kind[i] == EV_UNLOCK) {
			s->wlocked[k] = 0;
		} else if (ev->kind[i] == EV_LINE) {
			sim_line_cross(s, k);
			crossed = 1;
		} else {
			sim_road_next_zone(s, k);
			crossed = 1;
		}
	}
	if (crossed) {
		sim_road_hold(s);
		s->eval_cached = 0;
	}
	return ev->kind[0] == EV_STOP && ev->th[0] <= ev->theta + EVENT_TIE;
}

/* After an RK4 step: the last stage's ax (ay), taken at the step's end,
 * as where the end's fixed point starts (fixed_consistent; a start closer
 * than the step's first value saves it an evaluation a step). */
static void start_ax_at_last_stage(sim *s, const fixed_ctx *c)
{
	s->y[IX_AX] = c->ax[0];
	if (HAS_AY(s))
		s->y[IX_AY] = c->ax[1];
}

/* The wheel pressures over [t0, t0 + h] under modes m, where Pw is a
 * state: each follows its own rate-limited lag (ratelag.h) towards the
 * line pressure (or 0 on a dump) under the valve it holds over the step
 * (valves change only at ticks), with the line pressure taken through its
 * values at the ends and the middle of the step, the three instants at
 * which RK4 evaluates it.  Solved in closed form, not by RK4: the corner
 * where the rate leaves or meets its limit (the end of a dump ramp, a
 * build reaching the line) falls inside a step, where RK4 would lose its
 * order, and the lag's eigenvalue -1/tau then bounds no step. */
static void pressure_tracks(sim *s, const input_modes *m, double t0, double h, fixed_ctx *c)
{
	brake_line bl[3];

	for (int i = 0; i < 3; i++)
		sim_line_at(s, m, sim_pedal_at(s, m, t0 + 0.5 * h * i), &bl[i]);
	for (int k = 0; k < 4; k++) {
		abs_modulator_law law = { 1, INFINITY, INFINITY };
		double tau = s->p.brake.tau_line_s;
		if (abs_fitted(s)) {
			abs_modulator_law_of(&s->p.abs, s->abs.valve[k], &law);
			tau = s->p.abs.tau_h_s;
		}
		double g[3];
		for (int i = 0; i < 3; i++)
			g[i] = law.to_line ? circuit_line(&bl[i], k) : 0.0;
		ratelag_solve(&c->pw[k], tau, law.up, law.dn, g[0], g[1], g[2], h,
		              s->y[IX_PW0 + k]);
	}
}

/* The brake torque's corner inside the step: the first instant (as a
 * fraction of the step, > 0) at which a wheel pressure reaches its
 * push-out pressure Po (6.7: Tb = 0 below it, linear above), or 2 if
 * none does.  A corner that falls within PUSHOUT_MIN of the step's start
 * is the one the previous step ended at.  Without a pressure state Pw is
 * the line pressure, which passes Po only in the booster's jump-in, a
 * step boundary already. */
#define PUSHOUT_MIN 1e-9
static double pushout_corner(const sim *s, const fixed_ctx *c, double h)
{
	double th = 2.0;
	for (int k = 0; k < 4; k++) {
		double tau = ratelag_crossing(&c->pw[k], brake_pushout_Pa(&s->p.brake, k < 2));
		if (tau > PUSHOUT_MIN * h && tau < h)
			th = fmin(th, tau / h);
	}
	return th;
}

static void pressures_at(sim *s, const fixed_ctx *c, double tau)
{
	if (c->pw_exact)
		for (int k = 0; k < 4; k++)
			s->y[IX_PW0 + k] = ratelag_at(&c->pw[k], tau);
}

/* One RK4 step from s->t over h under modes m (ending at t_end when h
 * reaches it), cut short at the first event.  1 if the car stopped. */
static int fixed_step(sim *s, const input_modes *m, double h, double t_end)
{
	double t0 = s->t, y0[NX_MAX];
	int ix[NX_MAX], ni = 0;
	fixed_ctx c = { .m = *m, .ax = { s->y[IX_AX], HAS_AY(s) ? s->y[IX_AY] : 0.0 },
	                .first_cached = s->fx_valid, .pw_exact = pw_dynamic(s),
	                .axdot = s->fx_valid ? s->fx_axdot : 0.0 };
	inputs io1;
	vehicle_eval_out o1;
	fixed_events ev;

	for (int i = 0; i < s->n; i++)
		if (s->id[i] != 0.0 && !(c.pw_exact && i >= IX_PW0 && i < IX_PW0 + 4))
			ix[ni++] = i;
	if (c.pw_exact) {
		pressure_tracks(s, m, t0, h, &c);
		double th = pushout_corner(s, &c, h);
		if (th < 1.0) {
			/* the step ends at the corner; the tracks hold over it */
			h *= th;
			t_end = t0 + h;
		}
	}
	memcpy(y0, s->y, sizeof y0);
	c.h_rk = h;
	sim_rk4_step(s, t0, y0, h, ix, ni, fixed_rates, &c, s->y);
	pressures_at(s, &c, h);
	s->t = t_end;
	start_ax_at_last_stage(s, &c);
	fixed_consistent(s, m, &io1, &o1);
	find_events(s, m, y0, &c, s->y, &io1, &o1, &ev);
	if (ev.theta <= 1.0 && ev.theta < 1.0 - EVENT_TIE) {
		/* again from the start, to the event */
		double he = ev.theta * h;
		memcpy(s->y, y0, sizeof y0);
		c.ax[0] = y0[IX_AX];
		c.ax[1] = HAS_AY(s) ? y0[IX_AY] : 0.0;
		c.first_cached = 1;   /* stage 0 again: the start's evaluation */
		s->fx_o = c.o0;
		c.h_rk = he;
		if (he > 0.0)
			sim_rk4_step(s, t0, y0, he, ix, ni, fixed_rates, &c, s->y);
		pressures_at(s, &c, he);
		s->t = t0 + he;
		start_ax_at_last_stage(s, &c);
		fixed_consistent(s, m, &io1, &o1);
	}
	s->stats.steps++;
	if (s->t > t0)
		s->fx_axdot = (s->y[IX_AX] - y0[IX_AX]) / (s->t - t0);
	/* the lock record: omega_lock crossed inside the step */
	double wl = s->p.solver.omega_lock_radps;
	for (int k = 0; k < 4; k++) {
		double w1 = s->wlocked[k] || (ev.kind[1 + k] == EV_LOCK &&
		            ev.th[1 + k] <= ev.theta + EVENT_TIE) ? 0.0 : s->y[IX_W0 + k];
		if (m->braking && isnan(s->t_lock[k]) && w1 <= wl) {
			double w0 = y0[IX_W0 + k];
			double f = w0 > wl ? (w0 - wl) / (w0 - w1) : 1.0;
			sim_record_lock(s, k, t0 + f * (s->t - t0));
		}
	}
	if (ev.theta > 1.0)
		return 0;
	int stopped = apply_events(s, &ev);
	if (!stopped)
		fixed_consistent(s, m, &io1, &o1);  /* a lock or a new friction */
	return stopped;
}

/* Steps to t1 (the next tick with work). */
static int fixed_advance(sim *s, double t1)
{
	double h0 = s->Ts / s->n_sub;

	if (s->need_restart) {
		sim_restart(s, 0);  /* live change: re-derive the algebraic values */
		s->fx_valid = 0;
	}
	while (s->t < t1 - T_SAME_S) {
		input_modes m;
		sim_modes_at(s, s->t, &m);
		double tc = fixed_next_corner(s, &m, s->t);
		double te = fmin(t1, tc);
		double h = ldexp(h0, -guard_halvings(s, &m, h0));
		int last = te - s->t <= h * (1.0 + 1e-9);
		if (fixed_step(s, &m, last ? te - s->t : h, last ? te : s->t + h))
			return 1;
		if (!sim_finite_state(s))
			return 0;
		if (s->t == tc) {
			/* an input corner: the modes from here on, the road's onset */
			inputs io;
			vehicle_eval_out o;
			sim_modes_at(s, s->t, &s->mode);
			sim_road_onset(s, &s->mode);
			fixed_consistent(s, &s->mode, &io, &o);
		}
	}
	s->t = t1;
	return 0;
}

static int fixed_create(sim *s, char *err, size_t errlen)
{
	long nsub = 1;
	double h = s->p.solver.h_fixed_s;

	if (!isnan(h) && (!sim_check_grid(s->Ts, h, &nsub) || nsub > 100000)) {
		snprintf(err, errlen, "abs.period_s must be a multiple of solver.h_fixed_s "
		         "(at most 100000 steps per period)");
		return -1;
	}
	s->n_sub = (int)nsub;
	return 0;
}

static void fixed_stats(const sim *s, sim_stats *out)
{
	out->residual_evals = s->rk4_evals;
}

const sim_wheel_type sim_wheel_fixed_step = {
	.name = "fixed_step",
	.label = "fixed-step RK4",
	.flags = SIM_WT_OWN_TRIM,
	.create = fixed_create,
	.advance = fixed_advance,
	.stats = fixed_stats,
};
