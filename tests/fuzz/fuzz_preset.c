/*
 * fuzz_preset.c - libFuzzer harness for the preset loader with --set
 * overrides: no input may crash or hang it.
 *
 * Input: the preset file's text, then optionally a NUL byte and up to 8
 * NUL-separated --set assignments.  The text is written to a scratch file
 * and loaded (preset_load_origin), the assignments applied
 * (preset_apply_override), the result validated.  Oracles besides the
 * sanitizers: every error message is "PATH:LINE: ...", "PATH: ..." or
 * "--set ...: ..." without control characters; a valid result written by
 * preset_show loads again, validates, and shows the same text (round trip).
 *
 * Built two ways: with clang -fsanitize=fuzzer (make fuzz), and with
 * tests/fuzz/replay.c's main() as build/test_fuzz_preset, which replays
 * the committed corpus and crash reproducers under make check.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "preset.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char in_path[4096], show_path[4096];

static void scratch(char *path, size_t len, const char *tag)
{
	const char *dir = getenv("TMPDIR");
	int fd;

	snprintf(path, len, "%s/absim-fuzz-%s-XXXXXX", dir && *dir ? dir : "/tmp", tag);
	fd = mkstemp(path);
	if (fd < 0) {
		perror("mkstemp");
		abort();
	}
	close(fd);
}

static void remove_scratch(void)
{
	unlink(in_path);
	unlink(show_path);
}

static void write_file(const char *path, const uint8_t *d, size_t n)
{
	FILE *f = fopen(path, "wb");

	if (!f || fwrite(d, 1, n, f) != n || fclose(f) != 0)
		abort();
}

static char *read_file(const char *path, size_t *n)
{
	FILE *f = fopen(path, "rb");
	char *buf = NULL;
	size_t cap = 0, len = 0, got;

	if (!f)
		abort();
	do {
		if (cap - len < 4096) {
			cap = cap ? 2 * cap : 65536;
			buf = realloc(buf, cap);
			if (!buf)
				abort();
		}
		got = fread(buf + len, 1, cap - len, f);
		len += got;
	} while (got > 0);
	fclose(f);
	*n = len;
	return buf;
}

/* An error message names where: the file (with or without a line) or the
 * override; no control characters. */
static void check_message(const char *err)
{
	size_t pl = strlen(in_path);

	for (const char *q = err; *q; q++)
		if ((unsigned char)*q < 0x20 && *q != '\t')
			abort();
	if (strncmp(err, in_path, pl) == 0 && (err[pl] == ':'))
		return;
	if (strncmp(err, "--set ", 6) == 0)
		return;
	abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static int ready;
	const char *sets[8];
	char *copy, err[2048];
	size_t flen, nsets = 0;
	absim_params *p, *q;
	preset_origin *o;

	if (!ready) {
		scratch(in_path, sizeof in_path, "in");
		scratch(show_path, sizeof show_path, "show");
		atexit(remove_scratch);
		ready = 1;
	}
	/* the file part, then NUL-separated assignments */
	copy = malloc(size + 1);
	p = malloc(sizeof *p);
	q = malloc(sizeof *q);
	o = malloc(sizeof *o);
	if (!copy || !p || !q || !o)
		abort();
	memcpy(copy, data, size);
	copy[size] = '\0';
	flen = strlen(copy);
	write_file(in_path, data, flen);
	for (size_t i = flen; i < size && nsets < 8; i++)
		if (copy[i] == '\0' && i + 1 <= size)
			sets[nsets++] = copy + i + 1;

	int rc = preset_load_origin(in_path, p, o, err, sizeof err);
	for (size_t i = 0; rc == 0 && i < nsets; i++)
		rc = preset_apply_override(p, sets[i], NULL, o, err, sizeof err);
	if (rc == 0)
		rc = preset_validate_origin(p, o, err, sizeof err);
	if (rc != 0) {
		check_message(err);
	} else {
		/* round trip through absim show */
		FILE *f = fopen(show_path, "w");
		size_t n1, n2;
		if (!f)
			abort();
		preset_show(f, p);
		if (fclose(f) != 0)
			abort();
		char *t1 = read_file(show_path, &n1);
		if (preset_load(show_path, q, err, sizeof err) != 0 ||
		    preset_validate(q, err, sizeof err) != 0) {
			fprintf(stderr, "show output does not load: %s\n", err);
			abort();
		}
		f = fopen(show_path, "w");
		if (!f)
			abort();
		preset_show(f, q);
		if (fclose(f) != 0)
			abort();
		char *t2 = read_file(show_path, &n2);
		if (n1 != n2 || memcmp(t1, t2, n1) != 0) {
			fprintf(stderr, "show round trip differs\n");
			abort();
		}
		free(t1);
		free(t2);
	}
	free(copy);
	free(p);
	free(q);
	free(o);
	return 0;
}
