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
