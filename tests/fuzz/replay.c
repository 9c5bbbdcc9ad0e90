/*
 * replay.c - a main() for a libFuzzer harness without libFuzzer (no clang
 * needed): feeds the harness every file of the given files or directories,
 * by default the committed corpus and crash reproducers of REPLAY_NAME
 * (tests/fuzz/corpus/NAME, tests/fuzz/crashes/NAME).  A crash or abort in
 * the harness fails the test; `make check` runs it as build/test_fuzz_NAME.
 */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static long replayed;

static int replay_file(const char *path)
{
	FILE *f = fopen(path, "rb");
	unsigned char *buf = NULL;
	size_t cap = 0, len = 0, got;

	if (!f) {
		perror(path);
		return -1;
	}
	do {
		if (cap - len < 4096) {
			cap = cap ? 2 * cap : 65536;
			unsigned char *nb = realloc(buf, cap);
			if (!nb) {
				free(buf);
				fclose(f);
				return -1;
			}
			buf = nb;
		}
		got = fread(buf + len, 1, cap - len, f);
		len += got;
	} while (got > 0);
	fclose(f);
	LLVMFuzzerTestOneInput(buf, len);
	free(buf);
	replayed++;
	return 0;
}

static int replay(const char *path, int must_exist)
{
	struct stat st;
	DIR *d;
	struct dirent *e;
	int rc = 0;

	if (stat(path, &st) != 0) {
		if (!must_exist)
			return 0;
		perror(path);
		return -1;
	}
	if (!S_ISDIR(st.st_mode))
		return replay_file(path);
	d = opendir(path);
	if (!d) {
		perror(path);
		return -1;
	}
	while ((e = readdir(d)) != NULL) {
		char sub[4096];
		if (e->d_name[0] == '.')
			continue;
		snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
		if (replay(sub, 1) != 0)
			rc = -1;
	}
	closedir(d);
	return rc;
}

int main(int argc, char **argv)
{
	int rc = 0;

	if (argc > 1) {
		for (int i = 1; i < argc; i++)
			if (replay(argv[i], 1) != 0)
				rc = 1;
	} else {
		if (replay("tests/fuzz/corpus/" REPLAY_NAME, 1) != 0 ||
		    replay("tests/fuzz/crashes/" REPLAY_NAME, 0) != 0)
			rc = 1;
	}
	printf("fuzz replay %s: %ld inputs, %s\n", REPLAY_NAME, replayed, rc ? "FAILED" : "ok");
	return rc;
}
