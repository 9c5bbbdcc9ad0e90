/*
 * run.h - the one run pipeline: the only code that creates and drives a
 * sim for a whole run.  Every front end (absim run, the sweep workers, the
 * procedures, the dashboard's runs, plot's runs, libabsim) describes a run
 * and hands it sinks; the pipeline makes the sim, feeds each sample to the
 * sinks, computes the summary from the run's recording grid, and reports a
 * failure one way, in one wording.
 *
 * A run's description is its parameters after the preset and the sets
 * (validated: params_load, or preset_apply_set + preset_validate), whose
 * solver.dt_out_s is the output grid, and the preset's name.  Two grids
 * feed the sinks:
 *   - the output grid (every dt_out, the t = 0 sample first, the final
 *     sample at the stop or t_end last): csv, ring, sample;
 *   - the recording grid (every solver.stab_dt_s, whatever dt_out is, the
 *     t = 0 sample first, the final sample last): the summary, record.
 * The metrics therefore never depend on dt_out.
 *
 * Whole run (absim run, a sweep case, a procedure's run):
 *
 *   run_desc d = { .params = &p, .name = "fig3-4" };
 *   run_sinks k = { .csv = f };
 *   run *r = run_new(&d, &k);           // NULL only when out of memory
 *   if (run_to_end(r) != 0)             // 0, EXIT_SIM or EXIT_IO
 *           report_error("%s: %s", d.name, run_error(r));
 *   else
 *           summary_write_json(run_summary(r), out);
 *   run_free(r);
 *
 * Frame by frame (the dashboard): the same object, with run_step or
 * run_advance(r, t) once a frame; live inputs and snapshots through
 * run_sim(r) (sim.h's sim_set_*, sim_snapshot_*, sim_set_snapring); the
 * summary is finished by the step that ends the run.
 *
 * A failure is a state of the run, never a NULL or a message printed here:
 * a sim that cannot be made (bad parameters, the steer trim failed), a
 * solver failure, a sink out of memory, a CSV stream with a write error.
 * run_status says which exit status it is (doc/interface.md), run_error
 * says what happened: "simulation failed: REASON" for the first two,
 * "cannot record the run (out of memory)", "cannot write the CSV" (the
 * stream's own error: the caller that owns the file says which, e.g.
 * outfile_commit's message), "a CSV row did not fit its buffer".
 * A front end prefixes the run's name ("NAME: simulation failed: ...") or
 * keeps it as the case's message (a sweep), but never rewords it.
 */
#ifndef ABSIM_RUN_H
#define ABSIM_RUN_H

#include <stdio.h>
#include "charts.h"
#include "params.h"
#include "ring.h"
#include "sim.h"
#include "summary.h"

typedef struct run run;

/* What to run.  Only params is required. */
typedef struct {
	const absim_params *params;  /* after preset and sets, validated; copied */
	const char *name;            /* the preset's name: JSON "preset"; copied */
	sim_trim_memo *trim_memo;    /* many runs of one vehicle (sim_new_memo); NULL: none */
	charts_memo *ideal_memo;     /* the same for the ideal deceleration; NULL: none */
	const char *version;         /* the JSON's "absim_version"; NULL: none */
} run_desc;

/* Where the samples go.  Every member may be zero / NULL. */
typedef struct {
	/* The CSV writer (record.h): the header at run_new, then one row per
	 * output sample.  The caller owns the stream; a write error stops the
	 * run (EXIT_IO, "cannot write the CSV"). */
	FILE *csv;
	/* Every output sample is pushed into it (the dashboard's history). */
	ring *ring;
	/* Every output sample; nonzero stops the run there (a sweep's
	 * wall-time limit): run_stopped says so, and the run is not finished. */
	int (*sample)(void *ctx, const sim_sample *smp);
	void *sample_ctx;
	/* Every sample of the recording grid, as the summary sees it (a
	 * procedure's trace). */
	void (*record)(void *ctx, const sim_sample *smp);
	void *record_ctx;
} run_sinks;

/* Make the sim and feed the t = 0 sample to every sink.  NULL only when
 * out of memory; a sim that cannot be made gives a run that has failed
 * (run_status EXIT_SIM, run_error says why). */
run *run_new(const run_desc *d, const run_sinks *k);
void run_free(run *r);                   /* run_free(NULL) is a no-op */

/* One output interval (or to the stop / t_end), the samples fed to the
 * sinks.  The status of sim_step; after the end (or a failure, or a sink's
 * stop) it returns the final status again without stepping. */
sim_status run_step(run *r);
/* Step until t >= t_target_s or the run ends; the status of the last step,
 * SIM_RUNNING when t_target_s was reached. */
sim_status run_advance(run *r, double t_target_s);
/* Step to the end: run_status afterwards (0, EXIT_SIM or EXIT_IO; 0 also
 * when a sample sink stopped the run: see run_stopped). */
int run_to_end(run *r);

int run_done(const run *r);         /* ended, failed or stopped by a sink */
int run_stopped(const run *r);      /* a sample sink stopped it           */
/* 0 while going and after a good end; EXIT_SIM (the sim could not be made,
 * the solver failed) or EXIT_IO (out of memory, the CSV not written). */
int run_status(const run *r);
const char *run_error(const run *r);     /* "" when run_status is 0 */
sim_status run_sim_status(const run *r); /* of the last step (SIM_RUNNING at first) */

/* The summary: complete once the run has ended well (run_done, status 0,
 * not stopped); NULL before and otherwise. */
const summary *run_summary(const run *r);
/* The run's sim, for its state (sim_time, sim_params, sim_get_stats), live
 * inputs (sim_set_*) and snapshots.  NULL when it could not be made.  It
 * stays the run's: never sim_free it, and never step it but through
 * run_step / run_advance (the sinks would miss samples). */
sim *run_sim(run *r);
const sim *run_sim_const(const run *r);
const char *run_name(const run *r);

/* Other sinks from now on (the dashboard re-simulating from a snapshot to
 * the instant it branches at, then back to its own). */
void run_set_sinks(run *r, const run_sinks *k);
/* Go back to a snapshot of this run (sim_snapshot_restore) and go on from
 * there: m becomes the run's summary (taken, freed by the run), holding
 * the recording-grid samples up to the snapshot's instant (for example
 * replay_summary_upto); the run is going again, whatever it was.  0, or
 * -1 with the message in err (the run has then failed, EXIT_SIM).  m is
 * the run's either way. */
int run_restore(run *r, const sim_snapshot *snap, summary *m, char *err, size_t errlen);

#endif
