/*
 * sim.h - the one stepping API.  A sim owns the state of one run: the
 * continuous state, the solver (IDA or the analytic wheel variant), the ABS
 * controller, the stability analysis on its 10 ms grid, and the lock and
 * stop events.  Both front ends (headless `absim run` and the dashboard)
 * drive it through these calls only.
 *
 * Call order:
 *   sim *s = sim_new(&params, err, sizeof err);   trims the steer angle
 *   sim_current_sample(s, &smp);                   optional, the t = 0 row
 *   sim_set_recorder(s, fn, ctx);                  optional, the metrics' grid
 *   while ((st = sim_step(s, &smp)) == SIM_RUNNING) ...one row per dt_out...
 *   (st is SIM_STOPPED or SIM_END for the last row, or an error)
 *   sim_free(s);
 * Live changes (sim_set_*) may be made between steps; they act from the
 * current time on.  After an error the sim refuses to step further; the
 * last good sample stays valid.
 */
#ifndef ABSIM_SIM_H
#define ABSIM_SIM_H

#include <stddef.h>
#include "params.h"
#include "stability.h"

typedef struct sim sim;
typedef struct sim_snapshot sim_snapshot;
typedef struct sim_snapring sim_snapring;

typedef enum {
	SIM_RUNNING = 0,     /* a sample was produced, more to come             */
	SIM_STOPPED = 1,     /* final sample at the stop (V < V_stop after t_b) */
	SIM_END = 2,         /* final sample at t_end                           */
	SIM_ERR_SOLVER = -1, /* the solver failed: see sim_error()              */
	SIM_ERR_NONFINITE = -2, /* a state became NaN or infinite               */
	SIM_ERR_REVERSE = -3, /* vx <= 0 before the stop criterion (doc/model.md 3) */
	SIM_ERR_CONTROLLER = -4 /* the ABS controller failed (a plugin's tick or
	                           output): see sim_error()                     */
} sim_status;

typedef struct {
	double omega_radps, slip, alpha_rad;
	double Fx_N, Fy_N, Fz_N;       /* body axes                             */
	double FB_N, FL_N;             /* tire-model outputs                    */
	double V_mps;                  /* contact-point speed along heading     */
	double p_Pa;                   /* wheel-cylinder pressure               */
	double p_line_Pa;              /* line pressure of its circuit          */
	double Tb_Nm;                  /* brake torque applied                  */
	double Td_Nm;                  /* drive torque                          */
	int phase;                     /* ABS phase (0 = ABS off)               */
	int valve;                     /* abs_valve in force                    */
	int abs_cycles;                /* entries into phase 3 so far           */
	double lam_ctrl;               /* slip seen by the controller           */
	int role;                      /* the role of phase (ABSIM_ROLE_*)      */
	double t_lock_s;               /* first lock time (absolute), NaN if none */
	int lock_passive;              /* the first lock came with the ABS passive */
	double mu;                     /* friction under the wheel now (road.h) */
	double t_road_s;               /* its last crossing of a road boundary,
	                                  NaN if none (absolute time)           */
	double line_m;                 /* road.split = line: its contact point's
	                                  distance from the line, > 0 right of
	                                  it; NaN without a line            */
	double t_line_s;               /* its last crossing of the line, NaN if
	                                  none (absolute time)              */
	double p_mem_Pa;               /* adaptive ABS: pressure memory (0 before
	                                  the first cycle); NaN in other modes  */
	double p_est_Pa;               /* adaptive ABS: the ECU's estimate of p_Pa;
	                                  NaN in other modes                     */
} sim_wheel_sample;

typedef struct {
	double t_s;
	double vx_mps, vy_mps, r_radps, rdot_radps2, ax_mps2, ay_mps2;
	double X_m, Y_m, psi_rad, delta_rad, pedal_N;
	double steer_hw_deg;           /* hand-wheel angle: delta steering_ratio */
	double V_mps;
	double FX_N, FY_N, MZ_Nm;
	sim_wheel_sample w[4];
	stability_result stab;         /* latest analysis (10 ms grid)          */
	double t_stab_s;               /* when it was computed                  */
	double slip_thr_front, slip_thr_rear;  /* NaN when ABS off              */
	int abs_mode;                  /* abs_mode in force                     */
	double mu_road;
	/* The CG's road coordinate (the origin of road.segments_from), m; NaN
	 * where positions do not count: a road without boundaries, or before
	 * onset with segments_from = brake. */
	double road_s_m;
	/* road.split = line: the least distance of the left (right) wheels'
	 * contact points from the line so far, positive on their own side
	 * (the left wheels left of it), at most 0 once one crossed; taken at
	 * every stop of the integrator (at least every solver.stab_dt_s) and
	 * at each crossing.  NaN without a line. */
	double line_margin_m[2];
	double abs_decel_est_mps2;     /* adaptive ABS: estimated deceleration a_est */
	double abs_decel_thr_mps2;     /* adaptive ABS: -a threshold in force;
	                                  both NaN in other modes                */
	double kinetic_energy_J;
	int braking;                   /* t >= brake onset                       */
} sim_sample;

typedef struct {
	long steps;              /* integrator steps                          */
	long residual_evals;     /* model evaluations by the integrator       */
	long jacobian_evals;     /* solver Jacobian evaluations               */
	long newton_iters;       /* IDA nonlinear (Newton) iterations         */
	long err_test_fails;     /* IDA local error test failures             */
	long conv_fails;         /* IDA nonlinear convergence failures        */
	long restarts;           /* solver restarts (discontinuities, valves);
	                            JSON solver.reinits (doc/interface.md)       */
	long valve_restarts;     /* of which for an ABS valve change          */
	long trim_iterations;    /* secant iterations of the steer trim       */
	double wall_s;           /* wall time spent in sim_new + sim_step     */
} sim_stats;

/* Create a run.  Trims the steer angle when maneuver.steer_deg is NaN and
 * radius_m > 0 (doc/model.md 12.2).  Returns NULL with a message in err on
 * failure (bad parameters, solver failure in the trim). */
sim *sim_new(const absim_params *p, char *err, size_t errlen);
void sim_free(sim *s);                  /* sim_free(NULL) is a no-op */

/* A memo of steer trims for many runs (a sweep's worker): sim_new_memo is
 * sim_new, except that a run whose trim inputs equal an earlier one's
 * reuses that trim.  The trim inputs are the parameters with what the trim
 * never sees set aside: the brake onset and t_end (the trim runs to
 * trim_time_s without braking), the pedal (zero before onset) and the ABS
 * mode (the trim runs without ABS), and the [driver] keys (the driver acts
 * from onset only); every other field must be bitwise
 * equal, so a reused trim is exactly the one sim_new would compute, its
 * iteration count included (tests/test_sim.c holds both equal).
 * sim_new_memo(p, NULL, ...) is sim_new(p, ...). */
typedef struct sim_trim_memo sim_trim_memo;
sim_trim_memo *sim_trim_memo_new(void);
void sim_trim_memo_free(sim_trim_memo *m);      /* NULL is a no-op */
sim *sim_new_memo(const absim_params *p, sim_trim_memo *m, char *err, size_t errlen);

/* The sample at the current time without advancing. */
void sim_current_sample(const sim *s, sim_sample *out);

/* Advance one output interval (or to the stop / t_end, whichever is first)
 * and fill *out with the sample there. */
sim_status sim_step(sim *s, sim_sample *out);

/* Advance, sample by sample, until t >= t_target_s or the run ends; calls
 * sink(ctx, sample) for every sample produced (sink may be NULL).  Returns
 * the status of the last step, or SIM_RUNNING if t_target was reached. */
typedef void (*sim_sink_fn)(void *ctx, const sim_sample *smp);
sim_status sim_advance(sim *s, double t_target_s, sim_sink_fn sink, void *ctx);

/* The run's recording grid (doc/model.md 13.2's "output grid"): from now on
 * fn(ctx, sample) is called for the sample at every solver.stab_dt_s (the
 * analysis grid, whatever dt_out is) and for the final sample (stop or
 * t_end); not for the current sample.  Metrics computed from these samples
 * do not depend on dt_out, which only thins what sim_step returns.  fn NULL
 * turns it off. */
void sim_set_recorder(sim *s, sim_sink_fn fn, void *ctx);

int sim_done(const sim *s);             /* stopped, ended or failed */
double sim_time(const sim *s);
const absim_params *sim_params(const sim *s);  /* as running (after trims, live changes) */
double sim_steer_trimmed_deg(const sim *s);    /* steer angle in use (deg) */
void sim_get_stats(const sim *s, sim_stats *out);
/* A wheel integrator's (params.h wheel_integrator) name, as solver.wheel
 * spells it (NULL outside the table: the preset's list of the values
 * reads it), and its label in the text summary. */
const char *sim_wheel_name(int wheel);
const char *sim_wheel_label(int wheel);
const char *sim_error(const sim *s);           /* message of the last error */
const char *sim_strerror(sim_status st);

/* Live what-if changes, effective from the current time. */
void sim_set_pedal_kgf(sim *s, double kgf);   /* new first-order rise from now */
void sim_set_steer_deg(sim *s, double deg);   /* step to the new road-wheel angle */
void sim_set_mu(sim *s, double mu);
/* The controller from now on (the dashboard's `a`): 0, or -1 when it could
 * not start (a plugin's create failed: the mode stays, sim_error says why);
 * abs.mode = plugin only with a plugin given. */
int sim_set_abs_mode(sim *s, abs_mode m);
/* The descriptor of the controller in force: its name, phase names and
 * roles, signal names (include/absim/controller.h). */
const absim_controller *sim_controller(const sim *s);
/* The controller's name for a status line: the abs.mode value, or the
 * plugin's own name; and the name of its phase ph ("?" outside). */
const char *sim_abs_label(const sim *s);
const char *sim_phase_name(const sim *s, int ph);
/* The controller's named signals of wheel k at the last tick, in the order
 * of sim_controller(s)->signal_names, into v (NaN: none); their number. */
int sim_ctrl_signals(const sim *s, int k, double v[ABSIM_CTRL_MAX_SIGNALS]);

/* ---- snapshots: go back to an instant and run on from there ----------
 *
 * A snapshot is the full state of a run at one instant: the continuous
 * state y, y', the ABS controller, the inputs and their ramps (pedal
 * profile, steer, the live changes made so far), the events (locks, the
 * stop), the stability analysis, the position on the recording grid and
 * the statistics, and a controller plugin's state (its descriptor's
 * state_bytes, loaded into the restored run's own instance; a plugin with
 * state_bytes 0 makes restoring fail).  It is a copy of the sim's value
 * (struct sim keeps no heap pointer in it besides the solver, the
 * recorder, the ring and the plugin's instance, which the restored run
 * keeps its own of).  sim_snapshot_bytes() bytes each, about 14 kB
 * (14,400 bytes on x86-64: 4 kB of them hold a plugin's state,
 * ABSIM_CTRL_MAX_STATE_BYTES).
 *
 * Restoring goes through a solver restart (IDAReInit at the instant, from
 * the state, at order 1, first step the original's last step): IDA's step
 * history (its order and the divided differences of its last steps) has
 * no public setter in SUNDIALS, so a restored run repeats the original
 * only to the solver's tolerance, not bit for bit, unless the original
 * restarted at that very instant too (an ABS valve change, an input
 * corner, a live change, a lock): then it is the same restart and the
 * rest of the run is identical (sim_snapshot_exact).  tests/test_snapshot.c
 * measures both.  The analytic wheel variant has no solver history and is
 * always exact. */
sim_snapshot *sim_snapshot_take(const sim *s);    /* NULL: out of memory */
void sim_snapshot_free(sim_snapshot *snap);       /* NULL is a no-op */
double sim_snapshot_time(const sim_snapshot *snap);
int sim_snapshot_exact(const sim_snapshot *snap); /* 1: restores bit for bit */
size_t sim_snapshot_bytes(void);
/* Put the snapshot's state into s, which must use the same solver settings
 * (wheel integrator, state size, tolerances, step limit: any run of the same
 * preset does) and the same controller plugin, if any; s keeps its
 * recorder and ring (which forgets what lay after the instant).  0, or -1
 * with the message in err (s untouched). */
int sim_snapshot_restore(sim *s, const sim_snapshot *snap, char *err, size_t errlen);
/* A new run from the snapshot (no steer trim), as if it had run to there;
 * NULL with the message in err.  Live changes act from the instant on:
 * sim_set_pedal_kgf(b, 0) is "the driver releases the pedal here". */
sim *sim_branch(const sim_snapshot *snap, char *err, size_t errlen);

/* A bounded ring of snapshots, taken automatically every interval_s of run
 * time (on the controller tick grid: at the first tick from the due time
 * on where the solver restarts anyway, so that the snapshot is exact, or
 * half an interval later at the latest) once attached to a run with
 * sim_set_snapring, and on demand (sim_snapring_push, e.g. after every
 * live change, so that re-running from the snapshot before an instant
 * reaches it with the same inputs).  Its memory is fixed when it is made:
 * sim_snapring_bytes() = capacity x sim_snapshot_bytes() + a few bytes.
 * When it is full, every second automatic snapshot is dropped and the
 * interval doubles (the ring keeps spanning the whole run); snapshots
 * pushed on demand are kept (when all are, the oldest goes).  The ring
 * belongs to the caller; one ring serves one run at a time (a branch
 * restored into the run cuts the ring at the branch instant).  A run whose
 * controller plugin's state cannot be copied (state_bytes 0) puts none in
 * it (sim_snapring_push returns -1), so that what the ring holds can
 * always be restored. */
#define SIM_SNAPRING_MAX 100000
sim_snapring *sim_snapring_new(int capacity, double interval_s);  /* NULL: bad args, OOM */
void sim_snapring_free(sim_snapring *r);                          /* NULL is a no-op */
void sim_set_snapring(sim *s, sim_snapring *r);  /* takes one at once; NULL detaches */
sim_snapring *sim_get_snapring(const sim *s);    /* the one attached, NULL if none */
int sim_snapring_push(sim_snapring *r, const sim *s);    /* index of the new one; -1: none */
const sim_snapshot *sim_snapring_at(const sim_snapring *r, double t_s); /* latest <= t */
const sim_snapshot *sim_snapring_get(const sim_snapring *r, int i);    /* oldest first */
int sim_snapring_count(const sim_snapring *r);
double sim_snapring_interval(const sim_snapring *r);     /* in force now */
void sim_snapring_truncate(sim_snapring *r, double t_s); /* drop those after t */
void sim_snapring_clear(sim_snapring *r);
size_t sim_snapring_bytes(const sim_snapring *r);

#endif
