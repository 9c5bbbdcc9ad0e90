/*
 * fuzz_shard.c - libFuzzer harness for the shard reader of absim sweep
 * --merge (sweep_merge: the sidecar, the header, every row streamed).
 *
 * Input: the first byte picks the form (bit 0: a sidecar
 * SHARD.meta.json of shard 0/1 of 3 cases, else the shard must carry
 * the previous format's '#' lines; bit 1: --json-lines), the rest is the
 * shard file.  Oracles besides the sanitizers: the exit status is 0, 1
 * or 2, never a crash; on 0 or 1 the output has the header and exactly
 * the cases' rows (CSV) or one object a case (JSON lines); on 2 no
 * output exists.
 * Replayed under make check by tests/fuzz/replay.c (build/test_fuzz_shard).
 */
#include <stddef.h>
#include <stdint.h>

#include "fuzz_common.h"
#include "sweep_merge.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static long lines_of(const char *path)
{
	FILE *f = fopen(path, "rb");
	long n = 0;
	int c;
	if (!f)
		return -1;
	while ((c = getc(f)) != EOF)
		n += c == '\n';
	fclose(f);
	return n;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static char path[4096], meta[4200], out[4096], outmeta[4200];
	static const char sidecar[] = "{\"absim\": \"fuzz\", \"command\": \"absim sweep x\", "
	                              "\"fingerprint\": \"0123456789abcdef\", \"cases\": 3, "
	                              "\"shard\": \"0/1\", \"format\": \"csv\"}\n";
	if (!path[0]) {
		fuzz_scratch(path, sizeof path, "shard");
		fuzz_scratch(out, sizeof out, "merged");
		snprintf(meta, sizeof meta, "%s.meta.json", path);
		snprintf(outmeta, sizeof outmeta, "%s.meta.json", out);
	}
	if (size < 1)
		return 0;
	int with_meta = data[0] & 1, json = (data[0] & 2) != 0;
	fuzz_write(path, data + 1, size - 1);
	if (with_meta)
		fuzz_write(meta, sidecar, sizeof sidecar - 1);
	char *shards[1] = { path };
	int rc = sweep_merge(out, "fuzz", shards, 1, json);
	long n = lines_of(out);
	if (rc == 0 || rc == 1) {
		if (json ? n != 3 : n != 4)
			abort();
		if (lines_of(outmeta) != 1)
			abort();
	} else if (rc == 2) {
		if (n != -1)
			abort();
	} else {
		abort();
	}
	unlink(path);
	unlink(meta);
	unlink(out);
	unlink(outmeta);
	return 0;
}
