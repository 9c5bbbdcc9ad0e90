/*
 * fuzz_journal.c - libFuzzer harness for the journal reader of absim
 * sweep --resume (journal_scan).
 *
 * Input: the journal's bytes.  The rows taken are those a sweep of 8
 * cases of 3 fields would take: "ID,A,B", ID from 0 to 7, each once.
 * Oracles besides the sanitizers: the status is 0 or 2 (with "PATH..."),
 * never a crash; what is kept ends at a line end inside the input, after
 * the header; every row handed over is a whole line of the input at the
 * offset given.
 * Replayed under make check by tests/fuzz/replay.c (build/test_fuzz_journal).
 */
#include <stddef.h>
#include <stdint.h>

#include "design.h"
#include "fuzz_common.h"
#include "sweep_journal.h"
#include "sweep_out.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static const char HDR[] = "# absim sweep journal 0123456789abcdef cases 8 shard 0/0 columns 3\n";

typedef struct {
	const uint8_t *data;
	size_t size;
	int seen[8];
} ctx;

static int take(void *vc, const char *row, size_t n, uint64_t off)
{
	ctx *c = vc;
	if (off + n + 1 > c->size || memcmp(c->data + off, row, n) != 0 ||
	    c->data[off + n] != '\n' || strlen(row) != n)
		abort();
	char *copy, *f[SWEEP_MAX_FIELDS], *end;
	int nf = sweep_split_row(row, &copy, f, SWEEP_MAX_FIELDS);
	long id = nf == 3 ? strtol(f[0], &end, 10) : -1;
	int ok = nf == 3 && !*end && id >= 0 && id < 8 && !c->seen[id];
	if (ok)
		c->seen[id] = 1;
	free(copy);
	return ok;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static char path[4096];
	char err[4400];
	off_t keep;
	ctx c = { data, size, { 0 } };
	if (!path[0])
		fuzz_scratch(path, sizeof path, "journal");
	/* half the inputs get the right header, so that rows are reached */
	uint8_t *buf = malloc(size + sizeof HDR);
	if (!buf)
		abort();
	size_t len = size;
	if (size && (data[0] & 1)) {
		memcpy(buf, HDR, sizeof HDR - 1);
		memcpy(buf + sizeof HDR - 1, data + 1, size - 1);
		len = sizeof HDR - 1 + size - 1;
	} else {
		memcpy(buf, data, size);
	}
	c.data = buf;
	c.size = len;
	fuzz_write(path, buf, len);
	int rc = journal_scan(path, HDR, take, &c, &keep, err, sizeof err);
	if (rc == 0) {
		if (keep != -1 && (keep < (off_t)sizeof HDR - 1 || (size_t)keep > len ||
		                   buf[keep - 1] != '\n'))
			abort();
		if (len == 0 && keep != -1)
			abort();
	} else if (rc != 2 || strncmp(err, path, strlen(path)) != 0) {
		abort();
	}
	free(buf);
	unlink(path);
	return 0;
}
