/*
 * absim/absim.h - libabsim, the stable C API of absim: run a preset with
 * changes, step a run live, read its samples and its summary, take and
 * restore snapshots.  absim(1) drives the same run pipeline.
 *
 *   cc $(pkg-config --cflags absim) -o mine mine.c $(pkg-config --libs absim)
 *
 *   char err[1024];
 *   absim_config *c = absim_config_load("fig3-4-abs",
 *           (const char *[]){ "road.mu=0.5" }, 1, err, sizeof err);
 *   absim_run *r = c ? absim_run_new(c, err, sizeof err) : NULL;
 *   if (!r || absim_run_to_end(r) != 0)
 *           fprintf(stderr, "%s\n", r ? absim_run_error(r) : err);
 *   else
 *           printf("%g m\n", absim_run_metric(r, "stopping_distance_m"));
 *   absim_run_free(r);
 *   absim_config_free(c);
 *
 * Self-contained: this header includes only standard C headers and
 * absim/controller.h.  Units
 * are SI unless a name says otherwise (steer_hw_deg, set_steer_deg,
 * set_pedal_kgf).  Strings returned are the library's, valid until the
 * object they came from is freed (or, for absim_run_error, changed);
 * absim_run_summary_json's string is the caller's (free()).  Errors are
 * messages in err (or absim_run_error), in the wording absim(1) prints:
 * a preset's FILE:LINE and key, or the assignment that set it.  Nothing
 * here prints, exits or keeps global state; distinct runs may be used from
 * distinct threads.
 *
 * Presets are found as absim(1) finds them (its FILES section): ./presets,
 * the user's directory, then the installed presets relative to the
 * library's own location (LIBDIR/../share/absim/presets and the multiarch
 * LIBDIR/../../share/absim/presets) or the program's.  A path (with a '/'
 * or ending in .ini) names a file.
 */
#ifndef ABSIM_ABSIM_PUBLIC_H
#define ABSIM_ABSIM_PUBLIC_H

#include <stddef.h>

#include "absim/controller.h"

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__) && !defined(ABSIM_STATIC_ONLY)
#define ABSIM_API __attribute__((visibility("default")))
#else
#define ABSIM_API
#endif

/* The API this header describes; absim_api_version() is the library's.
 * It grows by additions only while the SONAME stays libabsim.so.1. */
#define ABSIM_API_VERSION 1

/* absim's version ("1.0.0", or git describe's string in a checkout). */
ABSIM_API const char *absim_version(void);
ABSIM_API int absim_api_version(void);

/* ---- parameters: a preset after its assignments ----------------------- */

typedef struct absim_config absim_config;

/* Load PRESET (a name or a path), apply the nsets "section.key=value"
 * assignments in order, validate.  NULL with the message in err on any
 * error. */
ABSIM_API absim_config *absim_config_load(const char *preset, const char *const *sets,
                                          int nsets, char *err, size_t errlen);
ABSIM_API void absim_config_free(absim_config *c);        /* NULL: no-op */
ABSIM_API const char *absim_config_name(const absim_config *c);  /* "fig3-4-abs" */

/* Run c's ABS with a controller of the program's own: desc (the interface
 * of absim/controller.h, as a plugin's entry would return it, alive as
 * long as any run of c) with the argument string args for its create()
 * and, when truth is nonzero, the truth record for its tick()
 * (abs.plugin_truth).  Sets abs.mode = plugin; the run's JSON names the
 * plugin "(in-process)/NAME".  A descriptor whose state_bytes is 0 makes
 * the runs' snapshots refused.  Up to 8 controllers (plugins and these,
 * by name) per process.  0, or -1 with the message in err (a malformed
 * descriptor, an ABI other than ABSIM_CONTROLLER_ABI). */
ABSIM_API int absim_config_set_controller(absim_config *c, const absim_controller *desc,
                                          const char *args, int truth, char *err,
                                          size_t errlen);

/* The presets found, one callback per name (sorted, each once, the first
 * found wins as in `absim presets`).  Returns how many, or -1 with the
 * message in err when none is found. */
ABSIM_API int absim_presets(void (*each)(void *ctx, const char *name, const char *description,
                                         const char *origin),
                            void *ctx, char *err, size_t errlen);

/* ---- a run ------------------------------------------------------------- */

typedef struct absim_run absim_run;

/* Run states (absim_run_step / absim_run_advance). */
enum {
	ABSIM_RUNNING = 0,      /* a sample was produced, more to come         */
	ABSIM_STOPPED = 1,      /* the car stopped: the final sample           */
	ABSIM_END = 2,          /* maneuver.t_end_s reached: the final sample  */
	ABSIM_FAILED = -1       /* the run failed: absim_run_error says why    */
};

/* A run of c at t = 0 (the steer trim done).  NULL with the message in err
 * when the run cannot start (bad parameters, the trim failed, out of
 * memory).  The run keeps its own copy of c. */
ABSIM_API absim_run *absim_run_new(const absim_config *c, char *err, size_t errlen);
ABSIM_API void absim_run_free(absim_run *r);              /* NULL: no-op */

/* Every output sample (every solver.dt_out_s, t = 0 first, the final one
 * last) from now on, as the CSV's values: values[i] is column i
 * (absim_sample_column), NaN where the CSV has an empty field.  Returning
 * nonzero stops the run there (absim_run_to_end then returns 0 and the
 * run has no summary).  fn NULL: none. */
typedef int (*absim_sample_fn)(void *ctx, const double *values, int ncolumns);
ABSIM_API void absim_run_on_sample(absim_run *r, absim_sample_fn fn, void *ctx);

/* Advance one output interval; a state above.  After the end it returns
 * the final state again. */
ABSIM_API int absim_run_step(absim_run *r);
/* Advance until t >= t_s or the end; the state of the last step. */
ABSIM_API int absim_run_advance(absim_run *r, double t_s);
/* To the end: 0, or absim(1)'s exit status (1 the simulation failed,
 * 3 out of memory) with absim_run_error set. */
ABSIM_API int absim_run_to_end(absim_run *r);
ABSIM_API int absim_run_done(const absim_run *r);
ABSIM_API const char *absim_run_error(const absim_run *r);  /* "" if none */
ABSIM_API double absim_run_time(const absim_run *r);        /* s */

/* The current sample, the CSV's columns (absim_sample_columns() values). */
ABSIM_API int absim_run_sample(const absim_run *r, double *values);
ABSIM_API int absim_sample_columns(void);
ABSIM_API const char *absim_sample_column(int i);   /* the CSV header's names */

/* Live inputs, from the current time on (the dashboard's keys). */
ABSIM_API void absim_run_set_pedal_kgf(absim_run *r, double kgf);
ABSIM_API void absim_run_set_steer_deg(absim_run *r, double road_wheel_deg);
ABSIM_API void absim_run_set_mu(absim_run *r, double mu);
/* mode: an abs.mode name (off, fixed, variable, adaptive); 0, or -1 with
 * the message in err for a name it does not take. */
ABSIM_API int absim_run_set_abs_mode(absim_run *r, const char *mode, char *err, size_t errlen);

/* ---- the summary ------------------------------------------------------- */

/* The summary as `absim run --json` writes it (a malloc'd string, the
 * caller frees it), once the run has ended well; NULL before, after a
 * failure, or when a sample callback stopped it. */
ABSIM_API char *absim_run_summary_json(const absim_run *r);
/* One number of it by its JSON name at the top level
 * ("stopping_distance_m"); NaN when the run has no summary or no such
 * number. */
ABSIM_API double absim_run_metric(const absim_run *r, const char *name);

/* ---- snapshots --------------------------------------------------------- */

typedef struct absim_snapshot absim_snapshot;

/* The run's full state now; NULL with the message in err (out of memory,
 * or a controller that cannot be copied). */
ABSIM_API absim_snapshot *absim_run_snapshot(const absim_run *r, char *err, size_t errlen);
ABSIM_API void absim_snapshot_free(absim_snapshot *s);    /* NULL: no-op */
ABSIM_API double absim_snapshot_time(const absim_snapshot *s);
/* Put the run back to the snapshot's instant (a snapshot of this run) and
 * go on from there: the samples and the summary continue as if the run had
 * been at that instant; 0, or -1 with the message in err.  A restored run
 * repeats the original to the solver's tolerance (absim(1), REPLAY). */
ABSIM_API int absim_run_restore(absim_run *r, const absim_snapshot *s, char *err,
                                size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
