/*
 * fuzz_cases.c - libFuzzer harness for the --cases reader
 * (design_load_cases through the bounded line reader).
 *
 * Input: the file's bytes.  Oracles besides the sanitizers: a failure is
 * -2 (bad input) with a message "PATH:LINE: ..." or "PATH: ...", never a
 * crash; a file that loads expands to one case a row, and every case's
 * every value reads back (non-empty or empty, never past its buffer) and
 * applies to the preset as absim run --set would.
 * Replayed under make check by tests/fuzz/replay.c (build/test_fuzz_cases).
 */
#include <stddef.h>
#include <stdint.h>

#include "design.h"
#include "fuzz_common.h"
#include "params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static char path[4096];
	static absim_params base;
	char err[2048], val[1024];
	if (!path[0]) {
		fuzz_scratch(path, sizeof path, "cases");
		params_default(&base);
	}
	fuzz_write(path, data, size);
	design *d = design_new(&base);
	if (!d)
		abort();
	int rc = design_load_cases(d, path, err, sizeof err);
	if (rc != 0) {
		if (rc != -2 || strncmp(err, path, strlen(path)) != 0 || err[strlen(path)] != ':')
			abort();
	} else if (design_expand(d, DESIGN_CASES, 0, 0, 1, err, sizeof err) == 0) {
		long n = design_count(d);
		if (n < 1)
			abort();
		for (long id = 0; id < n; id++) {
			absim_params p = base;
			for (int k = 0; k < design_nkeys(d); k++)
				if (!design_value(d, id, k, val, sizeof val))
					abort();
			if (design_apply(d, id, &p, err, sizeof err) != 0)
				abort();    /* every value was checked when read */
		}
	}
	design_free(d);
	unlink(path);
	return 0;
}
