/* test_outfile.c - outfile.h and cleanup.h: where each kind of target is
 * written, what survives, the real write error, same-path detection and
 * the temporary-file registry. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#include "testutil.h"
#include "cleanup.h"
#include "outfile.h"

static char dir[256];

static int setup(void **state)
{
	(void)state;
	snprintf(dir, sizeof dir, "%s/absim-test-outfile.XXXXXX",
	         getenv("TMPDIR") && *getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
	return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
	char cmd[600];
	(void)state;
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	return system(cmd) == 0 ? 0 : -1;
}

/* Number of names in d starting with ".absim". */
static int temps_in(const char *d)
{
	DIR *h = opendir(d);
	struct dirent *e;
	int n = 0;
	assert_non_null(h);
	while ((e = readdir(h)) != NULL)
		if (strncmp(e->d_name, ".absim", 6) == 0)
			n++;
	closedir(h);
	return n;
}

static void slurp(const char *path, char *buf, size_t len)
{
	FILE *f = fopen(path, "r");
	size_t n;
	assert_non_null(f);
	n = fread(buf, 1, len - 1, f);
	buf[n] = '\0';
	fclose(f);
}

static void put(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fputs(text, f);
	assert_int_equal(fclose(f), 0);
}

static void test_regular_mode_kept(void **state)
{
	char p[512], err[1024], buf[64];
	struct stat st;
	outfile *o;
	(void)state;

	snprintf(p, sizeof p, "%s/private.json", dir);
	put(p, "old\n");
	assert_int_equal(chmod(p, 0600), 0);
	o = outfile_open(p, err, sizeof err);
	assert_non_null(o);
	assert_int_equal(outfile_is_temp(o), 1);
	assert_int_equal(temps_in(dir), 1);
	fputs("new\n", outfile_stream(o));
	slurp(p, buf, sizeof buf);
	assert_string_equal(buf, "old\n");           /* untouched until commit */
	assert_int_equal(outfile_commit(o, err, sizeof err), 0);
	slurp(p, buf, sizeof buf);
	assert_string_equal(buf, "new\n");
	assert_int_equal(stat(p, &st), 0);
	assert_int_equal(st.st_mode & 07777, 0600);
	assert_int_equal(temps_in(dir), 0);
}

static void test_symlink_kept(void **state)
{
	char real[512], link[512], err[1024], buf[64], got[512];
	struct stat st;
	ssize_t n;
	outfile *o;
	(void)state;

	snprintf(real, sizeof real, "%s/real.csv", dir);
	snprintf(link, sizeof link, "%s/link.csv", dir);
	put(real, "old\n");
	assert_int_equal(symlink("real.csv", link), 0);
	o = outfile_open(link, err, sizeof err);
	assert_non_null(o);
	fputs("new\n", outfile_stream(o));
	assert_int_equal(outfile_commit(o, err, sizeof err), 0);
	assert_int_equal(lstat(link, &st), 0);
	assert_true(S_ISLNK(st.st_mode));
	n = readlink(link, got, sizeof got - 1);
	assert_true(n > 0);
	got[n] = '\0';
	assert_string_equal(got, "real.csv");
	slurp(real, buf, sizeof buf);
	assert_string_equal(buf, "new\n");
}

static void test_long_name(void **state)
{
	char p[600], name[256], err[1024];
	outfile *o;
	(void)state;

	memset(name, 'n', 255);
	name[255] = '\0';
	snprintf(p, sizeof p, "%s/%s", dir, name);
	o = outfile_open(p, err, sizeof err);
	assert_non_null(o);
	fputs("x\n", outfile_stream(o));
	assert_int_equal(outfile_commit(o, err, sizeof err), 0);
	assert_int_equal(access(p, F_OK), 0);
}

static void test_fifo_direct(void **state)
{
	char p[512], err[1024], buf[64];
	struct stat st;
	outfile *o;
	int rd;
	ssize_t n;
	(void)state;

	snprintf(p, sizeof p, "%s/fifo", dir);
	assert_int_equal(mkfifo(p, 0600), 0);
	rd = open(p, O_RDONLY | O_NONBLOCK);
	assert_true(rd >= 0);
	o = outfile_open(p, err, sizeof err);
	assert_non_null(o);
	assert_int_equal(outfile_is_temp(o), 0);
	assert_int_equal(temps_in(dir), 0);
	fputs("through\n", outfile_stream(o));
	assert_int_equal(outfile_commit(o, err, sizeof err), 0);
	n = read(rd, buf, sizeof buf - 1);
	assert_int_equal(n, 8);
	buf[n] = '\0';
	assert_string_equal(buf, "through\n");
	close(rd);
	assert_int_equal(stat(p, &st), 0);
	assert_true(S_ISFIFO(st.st_mode));
}

/* /dev/full: a character device, written directly; the real errno. */
static void test_write_error_named(void **state)
{
	char err[1024], big[8192];
	outfile *o;
	(void)state;

	if (access("/dev/full", W_OK) != 0)
		skip();
	o = outfile_open("/dev/full", err, sizeof err);
	assert_non_null(o);
	memset(big, 'x', sizeof big);
	fwrite(big, 1, sizeof big, outfile_stream(o));
	fwrite(big, 1, sizeof big, outfile_stream(o));
	errno = 0;                                  /* lost by the time of the commit */
	assert_int_equal(outfile_commit(o, err, sizeof err), -1);
	assert_string_equal(err, "/dev/full: No space left on device");
}

static void test_abort_leaves_old(void **state)
{
	char p[512], err[1024], buf[64];
	outfile *o;
	(void)state;

	snprintf(p, sizeof p, "%s/keep.csv", dir);
	put(p, "old\n");
	o = outfile_open(p, err, sizeof err);
	assert_non_null(o);
	fputs("half", outfile_stream(o));
	outfile_abort(o);
	slurp(p, buf, sizeof buf);
	assert_string_equal(buf, "old\n");
	assert_int_equal(temps_in(dir), 0);
}

static void test_same(void **state)
{
	char a[512], b[512], c[512], cwd[PATH_MAX];
	(void)state;

	snprintf(a, sizeof a, "%s/x", dir);
	snprintf(b, sizeof b, "%s/./x", dir);
	snprintf(c, sizeof c, "%s/y", dir);
	assert_int_equal(outfile_same(a, b), 1);      /* neither exists yet */
	assert_int_equal(outfile_same(a, c), 0);
	put(a, "x");
	assert_int_equal(outfile_same(a, b), 1);      /* device and inode */
	assert_int_equal(symlink("x", c), 0);
	assert_int_equal(outfile_same(a, c), 1);      /* through the link */
	assert_non_null(getcwd(cwd, sizeof cwd));
	assert_int_equal(chdir(dir), 0);
	assert_int_equal(outfile_same("x", a), 1);
	assert_int_equal(outfile_same("new", "sub/../new"), 0);   /* sub does not exist */
	assert_int_equal(chdir(cwd), 0);
	assert_int_equal(outfile_same("-", "/dev/stdout"), 1);
	assert_int_equal(outfile_same("-", "-"), 1);
	assert_int_equal(outfile_same("/dev/zero", "/dev/zero"), 0);  /* a character device */
	assert_int_equal(outfile_is_stdout("/dev/fd/1"), 1);
	assert_int_equal(outfile_is_stdout("/dev/fd/2"), 0);
}

static void test_registry(void **state)
{
	char p[CLEANUP_MAX + 1][512];
	int id[CLEANUP_MAX + 1], fd, i;
	(void)state;

	for (i = 0; i < CLEANUP_MAX; i++) {
		snprintf(p[i], sizeof p[i], "%s/.absimRegXXXXXX", dir);
		fd = cleanup_mkstemp(p[i], &id[i]);
		assert_true(fd >= 0);
		assert_true(id[i] >= 0);
		close(fd);
	}
	/* full: nothing is created */
	snprintf(p[CLEANUP_MAX], sizeof p[CLEANUP_MAX], "%s/.absimRegXXXXXX", dir);
	errno = 0;
	assert_int_equal(cleanup_mkstemp(p[CLEANUP_MAX], &id[CLEANUP_MAX]), -1);
	assert_int_equal(errno, ENOSPC);
	assert_int_equal(temps_in(dir), CLEANUP_MAX);
	cleanup_forget(id[0]);                     /* forgotten: survives */
	cleanup_forget(-1);
	cleanup_remove_all();
	assert_int_equal(temps_in(dir), 1);
	assert_int_equal(access(p[0], F_OK), 0);
	unlink(p[0]);
	for (i = 1; i < CLEANUP_MAX; i++)
		cleanup_forget(id[i]);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_regular_mode_kept, setup, teardown),
		cmocka_unit_test_setup_teardown(test_symlink_kept, setup, teardown),
		cmocka_unit_test_setup_teardown(test_long_name, setup, teardown),
		cmocka_unit_test_setup_teardown(test_fifo_direct, setup, teardown),
		cmocka_unit_test_setup_teardown(test_write_error_named, setup, teardown),
		cmocka_unit_test_setup_teardown(test_abort_leaves_old, setup, teardown),
		cmocka_unit_test_setup_teardown(test_same, setup, teardown),
		cmocka_unit_test_setup_teardown(test_registry, setup, teardown),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
