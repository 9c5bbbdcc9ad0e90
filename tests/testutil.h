/* testutil.h - shared helpers for the cmocka tests. */
#ifndef ABSIM_TESTUTIL_H
#define ABSIM_TESTUTIL_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

/* Fail, printing both values, unless |got - want| <= tol. */
#define assert_close(got, want, tol) \
	absim_assert_close((got), (want), (tol), #got, __FILE__, __LINE__)
/* Relative: |got - want| <= rel * |want|. */
#define assert_rel(got, want, rel) \
	absim_assert_close((got), (want), (rel) * fabs((double)(want)), #got, __FILE__, __LINE__)

void absim_assert_close(double got, double want, double tol, const char *expr,
                        const char *file, int line);

/* Directory of the source tree's presets (tests run from the top). */
#define TEST_PRESET_DIR "presets"

#endif

#include "params.h"
#include "sim.h"
#include "summary.h"

/* Called for every sample of a test run (the t = 0 sample included). */
typedef void (*test_sample_fn)(void *ctx, const sim_sample *s, const sim *sm);

/* Load presets/NAME.ini (or a path), apply the NULL-terminated overrides,
 * run to the end, fill *out (may be NULL).  Fails the test on any error.
 * Returns the final status. */
sim_status test_run(const char *preset, const char *const *sets, summary_values *out,
                    test_sample_fn fn, void *ctx);
/* Same from a parameter set already built. */
sim_status test_run_params(const absim_params *p, summary_values *out,
                           test_sample_fn fn, void *ctx);
/* Load a preset with overrides into *p (fails the test on error). */
void test_load(const char *preset, const char *const *sets, absim_params *p);
