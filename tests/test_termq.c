/*
 * test_termq.c - the DA1 query against a pseudo-terminal whose other end
 * answers as a sixel terminal, a plain one, or not at all.  (The reply
 * parser itself: test_plot.c.)
 */
#define _XOPEN_SOURCE 600
#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "testutil.h"
#include "termq.h"

/* The terminal's side: wait for ESC [ c on the master, answer reply (NULL:
 * stay silent); the query runs on the slave in this process. */
static int query_with(const char *reply, const char *typed_before)
{
	int m = posix_openpt(O_RDWR | O_NOCTTY);
	assert_true(m >= 0);
	assert_int_equal(grantpt(m), 0);
	assert_int_equal(unlockpt(m), 0);
	int sl = open(ptsname(m), O_RDWR | O_NOCTTY);
	assert_true(sl >= 0);
	if (typed_before)
		assert_int_equal(write(m, typed_before, strlen(typed_before)),
		                 (ssize_t)strlen(typed_before));
	pid_t pid = fork();
	assert_true(pid >= 0);
	if (pid == 0) {
		char q[16];
		size_t n = 0;
		struct pollfd p = { m, POLLIN, 0 };
		while (n < 3 && poll(&p, 1, 2000) > 0) {
			ssize_t r = read(m, q + n, sizeof q - n);
			if (r <= 0)
				_exit(1);
			n += (size_t)r;
		}
		if (n < 3 || memcmp(q + n - 3, "\033[c", 3) != 0)
			_exit(2);
		if (reply && write(m, reply, strlen(reply)) != (ssize_t)strlen(reply))
			_exit(3);
		{
			struct timespec d = { 0, 400000000L };   /* keep the master open */
			nanosleep(&d, NULL);
		}
		_exit(0);
	}
	int rc = termq_sixel(sl, sl, 300);
	int st;
	waitpid(pid, &st, 0);
	assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);   /* it saw ESC [ c */
	close(sl);
	close(m);
	return rc;
}

static void test_sixel_terminal(void **state)
{
	(void)state;
	assert_int_equal(query_with("\033[?63;1;2;4;6;9;15;22c", NULL), 1);
}

static void test_plain_terminal(void **state)
{
	(void)state;
	assert_int_equal(query_with("\033[?1;2c", NULL), 0);   /* tmux 3.3a's reply */
}

static void test_silent_terminal(void **state)
{
	(void)state;
	assert_int_equal(query_with(NULL, NULL), -1);
}

static void test_not_a_terminal(void **state)
{
	(void)state;
	int p[2];
	assert_int_equal(pipe(p), 0);
	assert_int_equal(termq_sixel(p[0], p[1], 100), -1);
	close(p[0]);
	close(p[1]);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sixel_terminal),
		cmocka_unit_test(test_plain_terminal),
		cmocka_unit_test(test_silent_terminal),
		cmocka_unit_test(test_not_a_terminal),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
