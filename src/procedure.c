/*
 * procedure.c - the framework of absim test (proc_impl.h): the procedure
 * table, the procedure keys, one run, the tasks on the fork pool, the
 * checks and their report (text and --json).  The trace and its
 * measurements are proc_trace.c, the JUnit report proc_junit.c.  Each
 * procedure is a file of its own (proc_r13h.c, proc_type0.c,
 * proc_iso7975.c, proc_scorecard.c); each check in words: man absim(1),
 * PROCEDURES.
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
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "abs_ctrl.h"
#include "absim.h"
#include "charts.h"
#include "numfmt.h"
#include "outfile.h"
#include "plugin.h"
#include "pool.h"
#include "preset.h"
#include "proc_impl.h"
#include "run.h"
#include "strbuf.h"
#include "summary.h"
#include "json.h"
#include "monoclock.h"

#define PROC_ROW_(n) &proc_type_##n,
const proc_type *const proc_types[] = { ABSIM_PROCEDURES(PROC_ROW_, PROC_ROW_) NULL };
#undef PROC_ROW_

const char *const proc_key_names[] = {
	"test.pedal_full_kgf", "test.mu_high", "test.mu_low", "test.stops", NULL
};

const proc_type *proc_find(const char *name)
{
	for (int i = 0; proc_types[i]; i++)
		if (strcmp(name, proc_types[i]->name) == 0)
			return proc_types[i];
	return NULL;
}

const char *proc_key_owner(const proc_type *pt, const char *as)
{
	size_t kl = strcspn(as, "=");
	for (int i = 0; pt->owned && pt->owned[i]; i += 2)
		if (strlen(pt->owned[i]) == kl && strncmp(as, pt->owned[i], kl) == 0)
			return pt->owned[i + 1];
	return NULL;
}

void proc_list_names(char *buf, size_t len, unsigned flag, const char *conj)
{
	int n = 0, total = 0;
	size_t at = 0;
	for (int i = 0; proc_types[i]; i++)
		total += !flag || (proc_types[i]->flags & flag);
	buf[0] = '\0';
	for (int i = 0; proc_types[i] && at < len; i++) {
		if (flag && !(proc_types[i]->flags & flag))
			continue;
		n++;
		const char *sep = n == 1 ? "" : n == total ? conj : ", ";
		int w = snprintf(buf + at, len - at, "%s%s", sep, proc_types[i]->name);
		at += w > 0 ? (size_t)w : 0;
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

void spec_add(run_spec *rs, const char *fmt, ...)
{
	va_list ap;
	if (rs->n >= RUN_MAX_SETS)
		return;
	va_start(ap, fmt);
	vsnprintf(rs->set[rs->n++], SET_LEN, fmt, ap);
	va_end(ap);
}

void proc_num_text(char *buf, size_t len, double x)
{
	for (int p = 1; p <= 17; p++) {
		snprintf(buf, len, "%.*g", p, x);
		if (strtod(buf, NULL) == x && !strchr(buf, 'e'))
			return;
	}
	numfmt_shortest(buf, x);
}

void spec_num(run_spec *rs, const char *key, double x)
{
	char n[40];
	proc_num_text(n, sizeof n, x);
	spec_add(rs, "%s=%s", key, n);
}

void proc_spec_straight(const proc_ctx *c, run_spec *rs, int load, double mu)
{
	const absim_params *b = &c->ps->base, *d = &c->defaults;

	spec_add(rs, "maneuver.radius_m=0");
	if (!isnan(b->maneuver.steer_deg))
		spec_add(rs, "maneuver.steer_deg=");
	if (!isnan(b->maneuver.lat_accel_mps2))
		spec_add(rs, "maneuver.lat_accel_mps2=");
	spec_num(rs, "maneuver.brake_start_s", PROC_BRAKE_AT_S);
	spec_num(rs, "maneuver.t_end_s", PROC_T_END_S);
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
	sim_sample last;
	double t0_s, timeout_s;     /* the run's start (monotonic) and limit */
} last_ctx;

static double now_s(void);

/* The output-grid sink: the last sample, and the --case-timeout clock
 * (nonzero stops the run: run_stopped). */
static int keep_last(void *ctx, const sim_sample *smp)
{
	last_ctx *lc = ctx;
	lc->last = *smp;
	return lc->timeout_s > 0 && now_s() - lc->t0_s > lc->timeout_s;
}

/* The run's figures into rr once it has ended (well, or turned round). */
static void take_result(run *r, const last_ctx *lc, run_result *rr)
{
	rr->p = *sim_params(run_sim_const(r));
	for (int k = 0; k < 4; k++) {
		rr->t_lock[k] = lc->last.w[k].t_lock_s - rr->tr.t_b;
		rr->lock_passive[k] = lc->last.w[k].lock_passive;
	}
	if (run_summary(r)) {
		rr->sv = *summary_get(run_summary(r));
	} else {
		summary *m = summary_new();     /* NaN figures, as a run without a stop */
		if (m)
			rr->sv = *summary_get(m);
		summary_free(m);
	}
}

int proc_do_run(proc_ctx *c, const run_spec *rs, run_result *rr, task_out *o, strbuf *lines)
{
	char err[600];
	absim_params p = c->ps->base;
	last_ctx lc;

	command_line(c, rs, lines);
	o->nruns++;
	rr->spun = 0;
	rr->t_spun_s = NAN;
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
	if (p.abs.mode != ABS_OFF) {
		int on = abs_ctrl_truth(&p.abs);
		int *first = on ? &o->truth_on_run : &o->truth_off_run;
		if (!*first)
			*first = o->nruns;
		(*(on ? &o->truth_on : &o->truth_off))++;
	}
	memset(&lc, 0, sizeof lc);
	lc.timeout_s = c->ps->case_timeout_s;
	lc.t0_s = c->task_t0_s;
	rr->tr.t_b = p.maneuver.brake_start_s;     /* the onset, not the first sample after */
	run_desc d = { .params = &p, .name = c->ps->preset_name, .trim_memo = c->trim,
	               .ideal_memo = c->ideal };
	run_sinks k = { .sample = keep_last, .sample_ctx = &lc, .record = proc_trace_add,
	                .record_ctx = &rr->tr };
	run *r = run_new(&d, &k);
	if (!r || (run_to_end(r), rr->tr.oom)) {
		o->status = EXIT_SIM;
		snprintf(o->msg, sizeof o->msg, "out of memory");
		run_free(r);
		return -1;
	}
	int rc = 0;
	if (run_stopped(r)) {
		o->status = EXIT_SIM;
		snprintf(o->msg, sizeof o->msg, "the task took longer than --case-timeout %g s "
		         "(wall time): its run was stopped", lc.timeout_s);
		rc = -1;
	} else if (run_status(r) == EXIT_SIM && run_sim_status(r) == SIM_ERR_REVERSE) {
		rr->spun = 1;
		rr->t_spun_s = lc.last.t_s - rr->tr.t_b;
	} else if (run_status(r) != 0) {
		o->status = run_status(r);
		snprintf(o->msg, sizeof o->msg, "%s", run_error(r));
		rc = -1;
	}
	if (rc == 0)
		take_result(r, &lc, rr);
	run_free(r);
	return rc;
}

static double now_s(void)
{
	return monoclock_s();
}

static int work(void *ctx, long id, char **out, size_t *len)
{
	proc_ctx *c = ctx;
	const task_def *t = &c->tasks[id];
	task_out o;
	strbuf lines = { 0 };
	double t0 = now_s();
	c->task_t0_s = t0;
	plugin_notes_tag(&c->notes, id);     /* a crash names this task to the parent */

	memset(&o, 0, sizeof o);
	o.key_run = -1;
	t->fn(c, t, &o, &lines);
	o.wall_s = now_s() - t0;
	if (o.key_run < 0)
		o.key_run = o.nruns > 0 ? o.nruns - 1 : 0;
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
		c->died[id] = died ? died : -2;   /* no result, not a timeout */
		return;
	}
	memcpy(&c->out[id], data, sizeof(task_out));
	c->lines[id] = malloc(len - sizeof(task_out) + 1);
	if (c->lines[id]) {
		memcpy(c->lines[id], data + sizeof(task_out), len - sizeof(task_out));
		c->lines[id][len - sizeof(task_out)] = '\0';
	}
}

void proc_run_line(const proc_ctx *c, long id, int i, strbuf *b)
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

/* Task id's worker died (the wait status) or was killed at --case-timeout
 * (a controller plugin that crashed or never returned): the task failed. */
static void died_task(proc_ctx *c, long id, task_out *o)
{
	int st = c->died[id];
	char num[NUMFMT_BUFSZ];
	const char *note;
	size_t nl;

	memset(o, 0, sizeof *o);
	o->status = EXIT_SIM;
	o->nruns = 1;
	numfmt_g(num, c->ps->case_timeout_s, 6);
	if (st == POOL_TIMED_OUT)
		snprintf(o->msg, sizeof o->msg, "it took longer than --case-timeout %s s (wall "
		         "time): its run did not stop itself, and its worker was killed", num);
	else if (st > 0 && WIFSIGNALED(st))
		snprintf(o->msg, sizeof o->msg, "its worker died: signal %d (%s)", WTERMSIG(st),
		         strsignal(WTERMSIG(st)));
	else if ((note = plugin_notes_find(&c->notes, id, &nl)) != NULL)
		snprintf(o->msg, sizeof o->msg, "its worker died: %.*s", (int)nl, note);
	else if (c->ps->base.abs.plugin[0])
		snprintf(o->msg, sizeof o->msg, "its worker died (exit %d): the controller "
		         "plugin crashed (standard error names the signal and the time)",
		         st > 0 && WIFEXITED(st) ? WEXITSTATUS(st) : -1);
	else
		snprintf(o->msg, sizeof o->msg, "its worker died: exit %d",
		         st > 0 && WIFEXITED(st) ? WEXITSTATUS(st) : -1);
	o->wall_s = NAN;
}

/* The tasks' runs with a controller, counted by whether it read the truth
 * record; *first_off the first task with a run without it (-1: none). */
static void truth_tally(const proc_ctx *c, int *on, int *off, long *first_off)
{
	*on = *off = 0;
	*first_off = -1;
	for (long i = 0; c->out && i < c->ntasks; i++) {
		*on += c->out[i].truth_on;
		*off += c->out[i].truth_off;
		if (*first_off < 0 && c->out[i].truth_off_run)
			*first_off = i;
	}
}

/* The truth of the controller under test over the tasks' runs (proc_ctx);
 * with no run of it, what abs.mode = abs_on gives with these keys. */
static const char *proc_truth(const proc_ctx *c)
{
	int on, off;
	long first_off;
	truth_tally(c, &on, &off, &first_off);
	if (on || off)
		return on ? "on" : "off";
	abs_params a = c->ps->base.abs;
	const abs_ctrl_type *t = c->abs_on ? abs_ctrl_find(c->abs_on) : NULL;
	if (t)
		a.mode = t->mode;
	return a.mode != ABS_OFF && abs_ctrl_truth(&a) ? "on" : "off";
}

static int proc_truth_note(const proc_ctx *c, char *buf, size_t len)
{
	int on, off;
	long first_off;
	truth_tally(c, &on, &off, &first_off);
	if (!on || !off)
		return 0;
	strbuf b = { 0 };
	proc_run_line(c, first_off, c->out[first_off].truth_off_run - 1, &b);
	snprintf(buf, len, "the controller's runs differ in truth: %d with the truth record, %d "
	         "without, the first without: %s", on, off, b.s ? b.s : "?");
	free(b.s);
	return 1;
}

int proc_run_tasks(proc_ctx *c)
{
	char err[512];
	c->t_start_s = now_s();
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
	/* "ABS on" is the preset's mode; a procedure that compares off and on
	 * (iso7975) takes fixed for a preset without ABS, one that tests the
	 * car as it is (r13h) sets c->abs_on itself */
	if (!c->abs_on)
		c->abs_on = abs_mode_name(c->ps->base.abs.mode == ABS_OFF ? ABS_FIXED
		                                                         : c->ps->base.abs.mode);
	c->trim = sim_trim_memo_new();
	c->ideal = charts_memo_new();
	int jobs = c->ps->jobs > 0 ? c->ps->jobs : pool_default_jobs();
	if (jobs > c->ntasks)
		jobs = (int)c->ntasks;
	pool_config pc = {
		.jobs = jobs, .work = work, .work_ctx = c, .done = done, .done_ctx = c,
		.tick = NULL, .tick_ctx = NULL, .tick_ms = 1000, .stop = NULL,
		.timeout_s = c->ps->case_timeout_s,
	};
	plugin_notes_open(&c->notes);
	c->have_notes = 1;
	int pr = pool_run(&pc, ids, c->ntasks, err, sizeof err);
	sim_trim_memo_free(c->trim);
	charts_memo_free(c->ideal);
	free(ids);
	if (pr != 0) {
		fprintf(stderr, "absim: test: %s\n", err);
		return EXIT_SIM;
	}
	/* A task whose worker died or was killed, or whose run failed, fails
	 * that task only: its checks are marked (proc_mark_failed) and the
	 * others stand; any other failure (a usage error) ends the procedure. */
	int rc = 0;
	for (long i = 0; i < c->ntasks; i++) {
		task_out *o = &c->out[i];
		if (c->died[i])
			died_task(c, i, o);
		if (o->status == EXIT_SIM) {    /* no figures: NaN, as a run without a stop */
			summary *m = summary_new();
			if (m)
				o->sv = *summary_get(m);
			summary_free(m);
		}
		if (o->status > 0) {
			strbuf b = { 0 };
			proc_run_line(c, i, o->nruns - 1, &b);
			if (b.s)
				fprintf(stderr, "absim: test: %s: %s\n  in: %s\n", c->ps->preset_name,
				        o->msg, b.s);
			else        /* a dead worker's command lines died with it */
				fprintf(stderr, "absim: test: %s: task %ld: %s\n", c->ps->preset_name, i,
				        o->msg);
			free(b.s);
			if (o->status == EXIT_SIM)
				c->nfailed++;
			else if (rc == 0 || o->status < rc)
				rc = o->status;
		}
	}
	c->truth = proc_truth(c);
	if (!proc_truth_note(c, c->truth_note, sizeof c->truth_note))
		c->truth_note[0] = '\0';
	return rc;
}

int proc_check_uses(check *k, const proc_ctx *c, long id)
{
	if (!k || id < 0 || id >= c->ntasks || c->out[id].status != EXIT_SIM)
		return 0;
	if (k->task < 0 || c->out[k->task].status != EXIT_SIM)
		k->task = id;           /* the failed run it is measured from */
	return 1;
}

void proc_mark_failed(const proc_ctx *c, checklist *l)
{
	for (int i = 0; i < l->n; i++) {
		check *k = &l->c[i];
		if (k->task < 0 || c->out[k->task].status != EXIT_SIM)
			continue;
		k->verdict = V_INVALID;
		k->value = NAN;
		k->nfig = 0;
		snprintf(k->what, sizeof k->what, "no result: the run failed");
		snprintf(k->reason, sizeof k->reason, "the run failed: %.140s",
		         c->out[k->task].msg);
	}
}

int proc_status(const proc_ctx *c, int rc)
{
	return c->nfailed > 0 && (rc == 0 || rc == EXIT_FAIL) ? EXIT_SIM : rc;
}

void proc_free_tasks(proc_ctx *c)
{
	if (c->have_notes)
		plugin_notes_close(&c->notes);
	c->have_notes = 0;
	for (long i = 0; c->lines && i < c->ntasks; i++)
		free(c->lines[i]);
	free(c->lines);
	free(c->out);
	free(c->died);
}


check *proc_add_check(checklist *l, const char *id, const char *load, const char *road)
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

void proc_fig(check *k, const char *name, double v)
{
	if (k->nfig < MAX_FIGS) {
		k->fig_name[k->nfig] = name;
		k->fig[k->nfig++] = v;
	}
}

void proc_jstr(FILE *f, const char *s)
{
	json_fstr(f, s);
}

void proc_json_truth(FILE *f, const proc_ctx *c, const char *sep)
{
	fprintf(f, "%s\"truth\": ", sep);
	proc_jstr(f, c->truth ? c->truth : "off");
	fprintf(f, "%s\"truth_note\": ", sep);
	if (c->truth_note[0])
		proc_jstr(f, c->truth_note);
	else
		fputs("null", f);
}

void proc_jnum(FILE *f, double x)
{
	json_fnum(f, x);
}

static const char *verdict_name(int v)
{
	return v == V_PASS ? "PASS" : v == V_FAIL ? "FAIL" : v == V_INVALID ? "INVALID" : "-";
}

static void print_checks(const checklist *l, FILE *out)
{
	fprintf(out, "%-3s %-8s %-4s %-72s %-30s %s\n", "chk", "load", "road", "measured",
	        "limit", "verdict");
	for (int i = 0; i < l->n; i++) {
		const check *k = &l->c[i];
		fprintf(out, "%-3s %-8s %-4s %-72s %-30s %s\n", k->id, k->load, k->road, k->what,
		        k->limit[0] ? k->limit : "-", verdict_name(k->verdict));
		if (k->reason[0])
			fprintf(out, "%-3s %-8s %-4s %s: %s\n", "", "", "",
			        k->verdict == V_INVALID ? "invalid" : "note", k->reason);
	}
}

static void json_check(const proc_ctx *c, const check *k, FILE *f)
{
	fputs("\"check\": ", f);
	proc_jstr(f, k->id);
	fputs(", \"load\": ", f);
	proc_jstr(f, k->load);
	fputs(", \"road\": ", f);
	proc_jstr(f, k->road);
	fputs(", \"measured\": ", f);
	proc_jstr(f, k->what);
	fputs(", \"value\": ", f);
	proc_jnum(f, k->value);
	fputs(", \"limit\": ", f);
	proc_jstr(f, k->limit);
	fputs(", \"verdict\": ", f);
	proc_jstr(f, verdict_name(k->verdict));
	fputs(", \"reason\": ", f);
	if (k->reason[0])
		proc_jstr(f, k->reason);
	else
		fputs("null", f);
	fputs(", \"bound\": ", f);
	if (k->bound)
		proc_jstr(f, k->bound);
	else
		fputs("null", f);
	fputs(", \"figures\": {", f);
	for (int j = 0; j < k->nfig; j++) {
		fputs(j ? ", " : "", f);
		proc_jstr(f, k->fig_name[j]);
		fputs(": ", f);
		proc_jnum(f, k->fig[j]);
	}
	fputs("}, \"run\": ", f);
	if (k->task >= 0) {
		strbuf b = { 0 };
		proc_run_line(c, k->task, k->run, &b);
		proc_jstr(f, b.s ? b.s : "");
		free(b.s);
	} else {
		fputs("null", f);
	}
}

static void json_runs(const proc_ctx *c, FILE *f)
{
	int first = 1;
	for (long i = 0; i < c->ntasks; i++)
		for (int r = 0; r < c->out[i].nruns; r++) {
			strbuf b = { 0 };
			proc_run_line(c, i, r, &b);
			fputs(first ? "\n    " : ",\n    ", f);
			first = 0;
			proc_jstr(f, b.s ? b.s : "");
			free(b.s);
		}
}

int proc_write_json(const proc_ctx *c, const checklist *l, int verdict, const char *extra_key,
                    void (*extra)(const proc_ctx *, FILE *))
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
	proc_jstr(f, c->type->name);
	fputs(",\n  \"preset\": ", f);
	proc_jstr(f, ps->preset_name);
	fputs(",\n  \"verdict\": ", f);
	proc_jstr(f, verdict_name(verdict));
	fputs(",\n  \"abs_mode\": ", f);
	proc_jstr(f, c->abs_on);
	proc_json_truth(f, c, ",\n  ");
	fputs(",\n  \"pedal_full_kgf\": ", f);
	proc_jnum(f, ps->pedal_full_kgf);
	fputs(",\n  \"mu_high\": ", f);
	proc_jnum(f, ps->mu_high);
	fputs(",\n  \"mu_low\": ", f);
	proc_jnum(f, ps->mu_low);
	fputs(",\n  \"checks\": [", f);
	for (int i = 0; i < l->n; i++) {
		fputs(i ? ",\n    {" : "\n    {", f);
		json_check(c, &l->c[i], f);
		fputs("}", f);
	}
	fputs("\n  ]", f);
	if (extra) {
		fprintf(f, ",\n  \"%s\": ", extra_key);
		extra(c, f);
	}
	fputs(",\n  \"runs\": [", f);
	json_runs(c, f);
	fputs("\n  ]\n}\n", f);
	if (outfile_commit(o, err, sizeof err) != 0) {
		fprintf(stderr, "absim: %s\n", err);
		return EXIT_IO;
	}
	return 0;
}

void proc_print_runs(const proc_ctx *c, FILE *out)
{
	for (long i = 0; i < c->ntasks; i++)
		if (c->lines[i])
			fputs(c->lines[i], out);
}

void proc_check_run(check *k, const proc_ctx *c, long id)
{
	k->task = id;
	k->run = c->out[id].key_run;
}

int proc_overall(const checklist *l)
{
	int nfail = 0, ninvalid = 0;
	for (int i = 0; i < l->n; i++) {
		nfail += l->c[i].verdict == V_FAIL;
		ninvalid += l->c[i].verdict == V_INVALID;
	}
	return nfail ? V_FAIL : ninvalid ? V_INVALID : V_PASS;
}

void proc_print_truth_note(const proc_ctx *c, FILE *out)
{
	if (c->truth_note[0])
		fprintf(out, "  note: %s\n", c->truth_note);
}

int proc_report(const proc_ctx *c, const checklist *l, const char *header, FILE *out)
{
	int v = proc_overall(l), npass = 0, nfail = 0, ninvalid = 0, rc = 0;

	for (int i = 0; i < l->n; i++) {
		npass += l->c[i].verdict == V_PASS;
		nfail += l->c[i].verdict == V_FAIL;
		ninvalid += l->c[i].verdict == V_INVALID;
	}
	if (c->ps->verbose)
		proc_print_runs(c, out);
	fprintf(out, "%s\n", header);
	proc_print_truth_note(c, out);
	print_checks(l, out);
	fprintf(out, "%s: %s (%d passed, %d failed, %d invalid)\n", c->type->name,
	        verdict_name(v), npass, nfail, ninvalid);
	if (c->ps->json_path)
		rc = proc_write_json(c, l, v, NULL, NULL);
	if (rc == 0 && c->ps->junit_path)
		rc = proc_write_junit(c, l);
	if (rc == 0 && (v == V_FAIL || v == V_INVALID))
		rc = EXIT_FAIL;
	return proc_status(c, rc);
}
