/*
 * run.c - the one run pipeline (run.h).
 *
 * Invariants: r->s is NULL only when the sim could not be made (then the
 * run has failed); the sim's recorder is this run's record() for as long
 * as the run lives (the run is on the heap, so the pointer stays good);
 * r->sum holds exactly the recording-grid samples up to sim_time; the
 * summary is finished once, by the step that ends the run well.
 */
#include <stdlib.h>
#include <string.h>

#include "absim.h"
#include "record.h"
#include "run.h"

#define RUN_ERRLEN 1024

struct run {
	absim_params given;        /* the description's parameters, as given */
	char name[256];
	char version[96];
	charts_memo *ideal_memo;
	run_sinks k;
	sim *s;
	summary *sum;
	sim_status st;             /* of the last step                        */
	int done;                  /* ended, failed or stopped                */
	int stopped;               /* a sample sink stopped it                */
	int finished;              /* the summary is complete                 */
	int status;                /* 0, EXIT_SIM, EXIT_IO                    */
	char err[RUN_ERRLEN + 64];    /* what failed + its reason */
};

static void fail(run *r, int status, const char *what, const char *detail)
{
	if (r->status)
		return;                 /* the first failure is the one reported */
	r->status = status;
	r->done = 1;
	snprintf(r->err, sizeof r->err, "%s%s%s", what, detail ? ": " : "", detail ? detail : "");
}

/* The recording grid: the summary (whose tap is the record sink). */
static void record(void *ctx, const sim_sample *smp)
{
	run *r = ctx;

	if (r->status)
		return;
	if (summary_add(r->sum, smp) != 0)
		fail(r, EXIT_IO, "cannot record the run (out of memory)", NULL);
}

/* The output grid: CSV, ring, sample callback. */
static void output(run *r, const sim_sample *smp)
{
	if (r->k.csv && !r->status) {
		if (record_csv_write_row(r->k.csv, smp) != 0)
			fail(r, EXIT_IO, "a CSV row did not fit its buffer", NULL);
		else if (ferror(r->k.csv))
			fail(r, EXIT_IO, "cannot write the CSV", NULL);
	}
	if (r->k.ring)
		ring_push(r->k.ring, smp);
	if (r->k.sample && r->k.sample(r->k.sample_ctx, smp) != 0 && !r->done) {
		r->stopped = 1;
		r->done = 1;
	}
}

void run_set_sinks(run *r, const run_sinks *k)
{
	static const run_sinks none;

	r->k = k ? *k : none;
	summary_set_tap(r->sum, r->k.record, r->k.record_ctx);
}

run *run_new(const run_desc *d, const run_sinks *k)
{
	run *r = calloc(1, sizeof *r);
	char why[RUN_ERRLEN];
	sim_sample smp;

	if (!r)
		return NULL;
	r->sum = summary_new();
	if (!r->sum) {
		free(r);
		return NULL;
	}
	r->given = *d->params;
	snprintf(r->name, sizeof r->name, "%s", d->name ? d->name : "");
	r->ideal_memo = d->ideal_memo;
	snprintf(r->version, sizeof r->version, "%s", d->version ? d->version : "");
	summary_set_version(r->sum, r->version);
	r->st = SIM_RUNNING;
	run_set_sinks(r, k);
	if (r->k.csv && record_csv_write_header(r->k.csv) != 0)
		fail(r, EXIT_IO, "cannot write the CSV", NULL);
	r->s = sim_new_memo(&r->given, d->trim_memo, why, sizeof why);
	if (!r->s) {
		r->st = SIM_ERR_SOLVER;
		fail(r, EXIT_SIM, "simulation failed", why);
		return r;
	}
	sim_current_sample(r->s, &smp);
	record(r, &smp);
	output(r, &smp);
	sim_set_recorder(r->s, record, r);
	return r;
}

void run_free(run *r)
{
	if (!r)
		return;
	sim_free(r->s);
	summary_free(r->sum);
	free(r);
}

/* The run has ended with st (SIM_STOPPED or SIM_END, or an error). */
static void end(run *r, sim_status st)
{
	sim_stats stats;
	char why[RUN_ERRLEN];

	r->done = 1;
	if (st < 0) {
		snprintf(why, sizeof why, "%s: %s", sim_strerror(st), sim_error(r->s));
		fail(r, EXIT_SIM, "simulation failed", why);
		return;
	}
	if (r->status || r->stopped || r->finished)
		return;
	sim_get_stats(r->s, &stats);
	if (r->ideal_memo)
		summary_set_ideal_decel(r->sum, charts_ideal_decel_memo(r->ideal_memo,
		                                                        sim_params(r->s)));
	summary_finish(r->sum, sim_params(r->s), r->name, st, &stats, &r->given);
	r->finished = 1;
}

sim_status run_step(run *r)
{
	sim_sample smp;
	sim_status st;

	if (r->done)
		return r->st;
	st = sim_step(r->s, &smp);
	r->st = st;
	if (st >= 0)
		output(r, &smp);
	if (st != SIM_RUNNING || sim_done(r->s))
		end(r, st);
	return st;
}

sim_status run_advance(run *r, double t_target_s)
{
	sim_status st = r->st;

	/* the tolerance of sim_advance: a target on the grid is reached */
	while (!r->done && sim_time(r->s) < t_target_s - 1e-9)
		st = run_step(r);
	return r->done ? r->st : st;
}

int run_to_end(run *r)
{
	while (!r->done)
		run_step(r);
	return r->status;
}

int run_restore(run *r, const sim_snapshot *snap, summary *m, char *err, size_t errlen)
{
	summary_free(r->sum);
	r->sum = m;
	summary_set_version(r->sum, r->version);
	summary_set_tap(r->sum, r->k.record, r->k.record_ctx);
	r->done = r->stopped = r->finished = r->status = 0;
	r->err[0] = 0;
	r->st = SIM_RUNNING;
	if (!r->s || sim_snapshot_restore(r->s, snap, err, errlen) != 0) {
		if (!r->s)
			snprintf(err, errlen, "the run has no simulation to restore");
		r->st = SIM_ERR_SOLVER;
		fail(r, EXIT_SIM, "simulation failed", err);
		return -1;
	}
	return 0;
}

int run_done(const run *r) { return r->done; }
int run_stopped(const run *r) { return r->stopped; }
int run_status(const run *r) { return r->status; }
const char *run_error(const run *r) { return r->err; }
sim_status run_sim_status(const run *r) { return r->st; }
const summary *run_summary(const run *r) { return r->finished ? r->sum : NULL; }
sim *run_sim(run *r) { return r->s; }
const sim *run_sim_const(const run *r) { return r->s; }
const char *run_name(const run *r) { return r->name; }
