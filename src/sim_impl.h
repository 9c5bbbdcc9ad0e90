/*
 * sim_impl.h - the inside of a sim, shared by the files that implement
 * sim.h and by nothing else:
 *   sim.c           the tick loop, construction, samples, live changes,
 *                   and the table of wheel integrators
 *   sim_model.c     inputs, road, the model's rates, the residual, events
 *   sim_ida.c       wheel integrator "ida": the coupled DAE with SUNDIALS IDA
 *   sim_analytic.c  wheel integrator "analytic": RK4 macro steps with the
 *                   slips held, slips updated in closed form
 *   sim_driver.c    the path driver
 *   sim_trim.c      the steer trim and its memo
 *   sim_snapshot.c  snapshots and the snapshot ring
 *
 * State vector (doc/model.md 0.5), the same for every integrator:
 *   0 vx  1 vy  2 r  3 X  4 Y  5 psi  6..9 omega_FL..RR  10 z
 *   11..14 Pw_FL..RR  15 ax  [16 ay, with lateral load transfer]
 * Pw is differential while the ABS is fitted (modulator law (7.3)) and
 * algebraic (Pw = line pressure, doc/model.md 6.4) while it is off; ax (and ay)
 * are the algebraic variables of the load-transfer loop (4.2).
 */
#ifndef ABSIM_SIM_IMPL_H
#define ABSIM_SIM_IMPL_H

#include <math.h>
#include <stddef.h>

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
 * x_k - (end of wheel k's zone): each wheel's next boundary ahead; on a
 * road with a line (road.split = line) also each wheel's distance from
 * the line, positive on the side it is held on (sim_line_g). */
#define NROOTS_BASE 5
#define ROOT_ROAD0 NROOTS_BASE
#define ROOT_LINE0 (ROOT_ROAD0 + 4)
#define NROOTS (NROOTS_BASE + 8)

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
	/* road.split = line: each wheel's side of the line is a mode flag
	 * too (ROAD_LEFT/RIGHT), changed where the root of its distance is
	 * found; the least distance of the left (right) wheels from the line
	 * on their own side so far, taken at every stop of the integrator and
	 * 0 at a crossing; NaN without a line. */
	int lside[4];
	double t_line[4];        /* last crossing of the line, NaN none         */
	double line_margin[2];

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
	int wlocked[4];          /* fixed_step: the wheel is held at omega = 0 */
	/* fixed_step: the consistent model evaluation at (s->t, s->y) under
	 * the current modes, the next step's first stage (valid while
	 * fx_valid; any restart forgets it). */
	vehicle_eval_out fx_o;
	int fx_valid;
	double fx_axdot;         /* fixed_step: d ax/dt over the last step, m/s^3
	                          * (used while fx_valid)                     */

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

	/* POINTER MEMBERS: these six and no others.  A snapshot
	 * (sim_snapshot_take) is a copy of this whole struct value, so every
	 * plain field added above is captured without further code; restore
	 * keeps the target's values of these six (its own solver, recorder,
	 * ring and plugin instance, into which the snapshot's copy of the
	 * plugin's state is loaded).  A heap pointer added anywhere else would be shared
	 * between a run and its snapshots: keep new run state in plain fields
	 * or fixed arrays (tests/test_snapshot.c frees the source of a branch
	 * before running it, which ASan turns into an error if one is). */
	dae *dae;
	sim_sink_fn rec_fn;
	void *rec_ctx;
	sim_snapring *ring;      /* automatic snapshots (sim_set_snapring)    */
	abs_plugin *plug;        /* abs.plugin given: the plugin's instance   */
};

static inline int abs_fitted(const sim *s)
{
	return s->p.abs.mode != ABS_OFF;
}

/* The controller in force, as the table's functions take it (abs_ctrl.h). */
static inline abs_ctrl sim_ctrl(sim *s)
{
	abs_ctrl c = { &s->p.abs, &s->abs, s->plug, s->err, sizeof s->err };
	return c;
}

/* A read-only view for the functions that take a const abs_ctrl (the
 * descriptor, the threshold): nothing is written through it. */
static inline abs_ctrl sim_ctrl_view(const sim *s)
{
	abs_ctrl c = { &s->p.abs, (abs_state *)&s->abs, s->plug, NULL, 0 };
	return c;
}

static inline const abs_ctrl_type *sim_ctrl_type(const sim *s)
{
	return abs_ctrl_of(s->p.abs.mode);
}

static inline double sim_ctrl_threshold(const sim *s, int k)
{
	abs_ctrl c = sim_ctrl_view(s);
	return sim_ctrl_type(s)->threshold(&c, k);
}

/* The controller's own estimates (abs_ctrl_type.estimates), NaN where it
 * keeps none. */
static inline void sim_ctrl_estimates(const sim *s, abs_estimates *e)
{
	const abs_ctrl_type *t = sim_ctrl_type(s);
	for (int k = 0; k < ABS_NWHEELS; k++)
		e->P_mem_Pa[k] = e->P_est_Pa[k] = NAN;
	e->a_est_mps2 = e->a_dec_mps2 = NAN;
	if (t->estimates) {
		abs_ctrl c = sim_ctrl_view(s);
		t->estimates(&c, e);
	}
}

/* Pw is a state of its own with the ABS fitted (modulator) or with the
 * optional line-pressure lag (doc/model.md 6.4 [X]); else it is the line pressure. */
static inline int pw_dynamic(const sim *s)
{
	return abs_fitted(s) || s->p.brake.tau_line_s > 0.0;
}

/* dPw/dt of wheel k at line pressure Pl (only where pw_dynamic). */
static inline double pw_rate(const sim *s, int k, double Pw, double Pl)
{
	if (abs_fitted(s))
		return abs_modulator_rate(&s->p.abs, s->abs.valve[k], Pw, Pl);
	return (Pl - Pw) / s->p.brake.tau_line_s;
}

static inline double circuit_line(const brake_line *bl, int k)
{
	return k < 2 ? bl->Plf_Pa : bl->Plr_Pa;
}

typedef struct {
	vehicle_input in;
	brake_line line;
	double Fp_N;
	double Pw[4];
} inputs;

static inline void motion_of(const double *y, vehicle_motion *x)
{
	x->vx_mps = y[IX_VX];
	x->vy_mps = y[IX_VY];
	x->r_radps = y[IX_R];
	for (int k = 0; k < 4; k++)
		x->omega_radps[k] = y[IX_W0 + k];
}

/* ---- wheel integrators (solver.wheel) ----------------------------------
 *
 * One row of sim_wheel_types per integrator, in a file of its own (in the
 * spirit of GSL's gsl_odeiv2_step_type).  The core (sim.c) keeps the tick
 * grid, the controller, the analysis and the events; an integrator moves
 * the state from s->t to the next tick with work.  Its flags say how the
 * core treats it; its functions may be NULL where marked. */
enum {
	/* The input modes are held in s->mode between restarts (an input's
	 * corner, a valve change, a driver update ask for one); without it
	 * the modes follow time at every stage (sim_modes_at). */
	SIM_WT_HELD_MODES = 1u << 0,
	/* Steps across ticks without work and reads them off its dense
	 * output: the core stops only at ticks with work (next_tick). */
	SIM_WT_DENSE = 1u << 1,
	/* The brake torque is regularised near omega = 0
	 * (solver.omega_eps_radps); a sample reports the effective torque. */
	SIM_WT_SMOOTH_BRAKE = 1u << 2,
	/* Keeps a step history outside struct sim: a snapshot is exact only
	 * where the integrator restarts anyway (sim_snapshot_exact). */
	SIM_WT_HISTORY = 1u << 3,
	/* The steer trim's probes use this integrator too (else IDA). */
	SIM_WT_OWN_TRIM = 1u << 4
};

/* What a snapshot keeps of an integrator with a history. */
typedef struct {
	dae_stats ds;            /* the solver's counters at the instant         */
	double h_last;           /* its last accepted step there                 */
} sim_solver_mark;

/* A snapshot (sim.h): the value of struct sim, its pointer members NULL. */
struct sim_snapshot {
	struct sim s;           /* the value; its pointer members are NULL      */
	sim_solver_mark mark;   /* the integrator's history (SIM_WT_HISTORY)    */
	int pinned;             /* taken on demand: the ring's thinning keeps it */
	/* the plugin's instance (s.plug was set): its descriptor and its state
	 * (plug_bytes of it; 0 when the descriptor's state_bytes is 0 or above
	 * ABSIM_CTRL_MAX_STATE_BYTES: the snapshot cannot be restored) */
	const absim_controller *plug_desc;
	size_t plug_bytes;
	unsigned char plug_state[ABSIM_CTRL_MAX_STATE_BYTES];
};

typedef struct sim_wheel_type {
	const char *name;        /* the solver.wheel value (JSON wheel_integrator) */
	const char *label;       /* in the text summary                          */
	unsigned flags;          /* SIM_WT_*                                     */
	/* Set-up once the state of t = 0 is built and consistent: 0, or -1
	 * with the message in err (the caller frees s with sim_free). */
	int (*create)(sim *s, char *err, size_t errlen);
	/* After sim_restart has set the modes and the consistent state (NULL:
	 * nothing more); warm: the dynamics keep their time scale.  0 or -1
	 * with the message in s->err. */
	int (*restart)(sim *s, int calc_ic, int warm);
	/* Integrate from s->t to t1: 0 at t1, 1 if the car stopped (s->t the
	 * stop, the state consistent there), or a negative sim_status. */
	int (*advance)(sim *s, double t1);
	void (*free)(sim *s);                               /* may be NULL */
	/* The integrator's counters into *out (which holds s->stats). */
	void (*stats)(const sim *s, sim_stats *out);
	/* Snapshots (SIM_WT_HISTORY only): keep, and put back before the
	 * restart that a restore asks for. */
	void (*mark)(const sim *s, sim_solver_mark *m);
	void (*resume)(sim *s, const sim_solver_mark *m);
} sim_wheel_type;

/* Indexed by wheel_integrator (params.h). */
extern const sim_wheel_type *const sim_wheel_types[];
extern const sim_wheel_type sim_wheel_ida, sim_wheel_analytic, sim_wheel_fixed_step;

static inline const sim_wheel_type *sim_wheel(const sim *s)
{
	return sim_wheel_types[s->p.solver.wheel];
}

static inline unsigned sim_wheel_flags(const sim *s)
{
	return sim_wheel(s)->flags;
}

/* ---- shared between the sim_*.c files ---------------------------------- */

#pragma GCC visibility push(hidden)

/* sim.c */
double sim_now_s(void);
void sim_set_err(sim *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
int sim_finite_state(const sim *s);
int sim_restart(sim *s, int calc_ic);
int sim_check_grid(double dt, double Ts, long *ratio);
sim_status sim_advance_tick(sim *s);
sim *sim_create(const absim_params *p, double delta_rad, int no_stability,
                char *err, size_t errlen);

/* sim_model.c: inputs, road, rates, residual, events */
double sim_steer_at(const sim *s, const input_modes *m, double t);
double sim_pedal_at(const sim *s, const input_modes *m, double t);
void sim_line_at(const sim *s, const input_modes *m, double Fp, brake_line *bl);
void sim_inputs_at(const sim *s, const input_modes *m, double t, const double *y,
                   inputs *io);
void sim_modes_at(const sim *s, double t, input_modes *m);
double sim_road_x(const sim *s, const double *y, int k);
void sim_road_hold(sim *s);
void sim_road_next_zone(sim *s, int k);
unsigned sim_road_locate(sim *s);
void sim_road_onset(sim *s, const input_modes *m);
double sim_line_g(const sim *s, const double *y, int k);
void sim_line_cross(sim *s, int k);
void sim_line_start(sim *s);
void sim_line_locate(sim *s);
void sim_line_track(sim *s);
const model_params *sim_model_at(const sim *s, const double *y, model_params *tmp);
void sim_state_rates(const sim *s, const input_modes *m, const double *y,
                     const inputs *io, const vehicle_eval_out *o, double *dy);
int sim_residual(double t, const double *y, const double *yp, double *r, void *user);
void sim_make_consistent(sim *s);
void sim_set_ids(sim *s);
void sim_want_restart(sim *s, int kind);
void sim_record_lock(sim *s, int k, double t);

/* sim_rk4.c: one classic RK4 step of h from (t0, y0) over the components
 * ix[0..ni-1], into those of y1 (its others untouched; y1 may be the
 * state the caller copied y0 from).  f gives the rates at stage 0..3, at
 * t0, t0 + h/2, t0 + h/2, t0 + h. */
typedef void (*sim_rate_fn)(sim *s, int stage, double t, const double *y, double *dy,
                            void *ctx);
void sim_rk4_step(sim *s, double t0, const double *y0, double h, const int *ix, int ni,
                  sim_rate_fn f, void *ctx, double *y1);

/* sim_driver.c */
void sim_driver_tick(sim *s);

/* sim_snapshot.c */
void sim_snapring_auto(sim *s);

#pragma GCC visibility pop

#endif
