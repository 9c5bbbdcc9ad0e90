/*
 * proc_impl.h - the framework the procedures are written on (procedure.c,
 * proc_trace.c, proc_junit.c), seen only by the procedure files
 * (proc_r13h.c, proc_iso7975.c, ...).
 *
 * A procedure builds a list of tasks (task_def: the function that runs it
 * and its parameters), hands them to proc_run_tasks, which runs each on a
 * fork worker (pool.h) and gathers their task_out records and command
 * lines, then turns the records into checks (checklist) and reports them
 * with proc_report (the table, the summary line, the JSON, the exit status).
 * A task runs its simulations through proc_do_run, one run_spec each: the
 * preset, the user's --set assignments, then the spec's, applied textually,
 * so the --verbose line `absim run PRESET --set ...` reproduces the run.
 */
#ifndef ABSIM_PROC_IMPL_H
#define ABSIM_PROC_IMPL_H

#include <stdio.h>

#include "charts.h"
#include "plugin.h"
#include "procedure.h"
#include "strbuf.h"
#include "summary.h"

#define KPH (1.0 / 3.6)             /* m/s per km/h */
#define PROC_T_END_S 60.0           /* every procedure run's length after onset */
#define PROC_BRAKE_AT_S 0.5         /* brake onset of a straight-road run     */

/* ---- a run's assignments ------------------------------------------------ */

#define RUN_MAX_SETS 32
#define SET_LEN 192

typedef struct {
	char set[RUN_MAX_SETS][SET_LEN];
	int n;
} run_spec;

void spec_add(run_spec *rs, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* key=number, the fewest digits that read back exactly. */
void spec_num(run_spec *rs, const char *key, double x);
/* The fewest digits that read back as exactly x, without an exponent where
 * none is needed ("60", not "6e+01"); the C locale. */
void proc_num_text(char *buf, size_t len, double x);

typedef struct proc_ctx proc_ctx;

/* The sets a straight-road run starts with: a straight road of uniform mu,
 * braking at PROC_BRAKE_AT_S, t_end PROC_T_END_S, the open driver, both
 * axles braked, the load (0 laden; 1 unladen: vehicle.mass_unladen_kg,
 * its CG height, the yaw inertia scaled with the mass). */
void proc_spec_straight(const proc_ctx *c, run_spec *rs, int load, double mu);

/* ---- tasks ---------------------------------------------------------------- */

/* What a task sends back (then its command lines, one a line): plain bytes,
 * the same binary on both sides of the pipe. */
typedef struct {
	int status;                 /* 0, EXIT_SIM, EXIT_USAGE               */
	char msg[700];
	int nruns, key_run;         /* key_run: the run the figures are from;
	                               -1 until set: then the last run       */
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
	/* scorecard */
	double max_slip_late;       /* max |slip| after onset + 0.5 s          */
	int locked_wheels;          /* wheels with a lock above 15 km/h        */
	double drift_m;             /* max |Y - Y(onset)| over the stop        */
	/* the key run */
	int spun;                   /* the car turned round (vx <= 0) before
	                               it stopped: a lock, or a FAIL        */
	double t_spun_s;            /* when, after brake onset; NaN         */
	int abs_cycles;             /* ABS cycles, summed over the wheels   */
	double meas_lock_s;         /* the longest lock over the interval the
	                               run's figure is measured on (45 to 15
	                               km/h: epsilon, z_MALS); 0 none        */
	int meas_lock_wheel;        /* its wheel, -1                         */
	/* the truth record: the task's runs with a controller (abs.mode not
	 * off) that got it / did not, and 1 + the index of the first of each
	 * (0: none) */
	int truth_on, truth_off, truth_on_run, truth_off_run;
	summary_values sv;
	double wall_s;
} task_out;

typedef struct task_def task_def;

/* A task: 0, or -1 with o->status and o->msg set. */
typedef int (*task_fn)(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines);

struct task_def {
	task_fn fn;
	int variant;                /* the task's own switch (r13h: high-low) */
	int load;                   /* 0 laden, 1 unladen                    */
	int road;                   /* 0 high, 1 low                         */
	int axle;                   /* 0 front, 1 rear                       */
	double v_kph;               /* the speed                             */
	int abs_on;
	double radius_m, pedal_kgf; /* iso7975 (radius 0: the preset's turn) */
	int point;                  /* iso7975: index of the test point      */
};

struct proc_ctx {
	const proc_type *type;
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
	double t_start_s;           /* monotonic clock at proc_run_tasks    */
	double task_t0_s;           /* worker: its task's start             */
	int nfailed;                /* tasks whose run failed (EXIT_SIM)    */
	plugin_notes notes;         /* the workers' crash notes (plugin.h)  */
	int have_notes;             /* notes opened (closed by proc_free_tasks) */
	const void *extra_ctx;      /* for a procedure's own JSON member    */
	/* set by proc_run_tasks: "on" when a run of the controller under
	 * test got the truth record (abs.plugin_truth, or a built-in that
	 * reads it), else "off", so a result never hides that its controller
	 * knew the road (with no run reported, every worker dead, what the
	 * parameters say); truth_note, when the controller's runs differ in
	 * it, a sentence saying which, else "" */
	const char *truth;
	char truth_note[900];
};

typedef struct {
	summary_values sv;
	proc_trace tr;
	absim_params p;             /* as running                           */
	double t_lock[4];
	int lock_passive[4];
	int spun;                   /* ended by SIM_ERR_REVERSE: the trace and
	                               summary run up to the reversal       */
	double t_spun_s;            /* after brake onset                    */
} run_result;

/* One run: 0, or -1 with o->status and o->msg set.  Its command line goes
 * into lines; rr->tr must be empty (proc_trace_clear).  A car that turns
 * round (SIM_ERR_REVERSE) is a result, not a failure: 0 with rr->spun. */
int proc_do_run(proc_ctx *c, const run_spec *rs, run_result *rr, task_out *o, strbuf *lines);

/* c->type, ps, tasks and ntasks set: run every task (c->out, c->lines).
 * A task whose run failed, whose worker died (a crashing controller
 * plugin) or was killed at --case-timeout (one that never returns) fails
 * alone: its message is printed, its out[].status is EXIT_SIM, c->nfailed
 * counts it, and the procedure goes on.  0, or the exit status of the
 * first other failure (a usage error; its message printed). */
int proc_run_tasks(proc_ctx *c);
/* The procedure's exit status rc with failed tasks: 1 (EXIT_SIM) wins over
 * 0 and EXIT_FAIL. */
int proc_status(const proc_ctx *c, int rc);
void proc_free_tasks(proc_ctx *c);
/* Line i (0-based) of task id's command lines, into b (no newline). */
void proc_run_line(const proc_ctx *c, long id, int i, strbuf *b);
/* Every task's command lines, in task order. */
void proc_print_runs(const proc_ctx *c, FILE *out);

/* ---- checks --------------------------------------------------------------- */

/* A check's verdict: informational, passed, failed, or INVALID: the test
 * itself did not meet the procedure's conditions (a surface outside its
 * definition, an ABS that never cycled), so the figure proves nothing. */
enum { V_INFO = 0, V_PASS = 1, V_FAIL = 2, V_INVALID = 3 };
#define MAX_FIGS 12

typedef struct {
	char id[8];
	const char *load, *road;
	char what[200];
	char limit[64];
	int verdict;
	char reason[160];           /* why INVALID, or a note on a PASS; ""  */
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

/* A new check (figures empty, value NaN, no run); NULL when out of memory
 * (l->oom set). */
check *proc_add_check(checklist *l, const char *id, const char *load, const char *road);
void proc_fig(check *k, const char *name, double v);
/* The figures are those of task id's key run. */
void proc_check_run(check *k, const proc_ctx *c, long id);

/* Check k is computed from task id's figures too (a derived figure: r13h's
 * k_M from the k runs and the z_AL run): when that task failed, k's task
 * becomes it, so that proc_mark_failed marks k.  1 when it failed. */
int proc_check_uses(check *k, const proc_ctx *c, long id);
/* The checks whose task failed become INVALID with "the run failed: ..."
 * (the JUnit report: an <error type="ERROR">), value NaN. */
void proc_mark_failed(const proc_ctx *c, checklist *l);

/* JSON pieces for a procedure's extra member. */
void proc_jstr(FILE *f, const char *s);
void proc_jnum(FILE *f, double x);
/* The members "truth" and "truth_note" (null when the runs agree), each
 * after sep. */
void proc_json_truth(FILE *f, const proc_ctx *c, const char *sep);

/* c->truth_note as "  note: ..." on out, after a header line; nothing
 * when the runs agree. */
void proc_print_truth_note(const proc_ctx *c, FILE *out);

/* The overall verdict: FAIL if a check fails, else INVALID if one is,
 * else PASS. */
int proc_overall(const checklist *l);
/* The report of a procedure with checks: with --verbose the runs, then
 * header (one line), the table (a check's reason on the line below it),
 * "NAME: VERDICT (n passed, n failed, n invalid)", the JSON when asked for.
 * The exit status: 0, EXIT_FAIL (a FAIL or an INVALID), EXIT_IO. */
int proc_report(const proc_ctx *c, const checklist *l, const char *header, FILE *out);
/* The JUnit XML file (ps->junit_path): one testsuite (procedure.preset),
 * one testcase per check: a FAIL a <failure> with the measured value and
 * the limit, an INVALID an <error> with its reason, a line without a limit
 * <skipped>; the procedure's wall time.  0 or EXIT_IO. */
int proc_write_junit(const proc_ctx *c, const checklist *l);
/* The JSON file alone: verdict V_INFO/V_PASS/V_FAIL, extra (NULL: none) a
 * member named extra_key after the checks. */
int proc_write_json(const proc_ctx *c, const checklist *l, int verdict, const char *extra_key,
                    void (*extra)(const proc_ctx *, FILE *));

#endif
