/*
 * fuzz_csv.c - libFuzzer harness for the CSV reader of `absim plot --from`
 * (runtable_parse, the parser behind runtable_load).  Oracles besides the
 * sanitizers: a failure names "fuzz:LINE: " or "fuzz: "; a table has
 * named columns, and every cell reads back (NaN or a finite or infinite
 * number, never a crash) with runtable_col finding each name.
 * Replayed under make check by tests/fuzz/replay.c (build/test_fuzz_csv).
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "runtable.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char err[1024];
	runtable *t = runtable_parse((const char *)data, size, "fuzz", err, sizeof err);

	if (!t) {
		if (strncmp(err, "fuzz:", 5) != 0)
			abort();
		return 0;
	}
	int nc = runtable_cols(t);
	if (nc < 1)
		abort();
	for (int c = 0; c < nc; c++) {
		const char *name = runtable_col_name(t, c);
		if (!name || runtable_col(t, name) != c)
			abort();
	}
	volatile double sum = 0.0;
	for (size_t r = 0; r < runtable_rows(t); r++)
		for (int c = 0; c < nc; c++) {
			double v = runtable_get(t, r, c);
			if (!isnan(v))
				sum += v;
		}
	if (!isnan(runtable_get(t, runtable_rows(t), 0)) || !isnan(runtable_get(t, 0, nc)))
		abort();
	runtable_free(t);
	return 0;
}
