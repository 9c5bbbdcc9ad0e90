/*
 * cleanup.c - the signal and temporary-file rules of the headless commands
 * (cleanup.h).
 *
 * The registry is a fixed array of fixed-size paths.  A slot is filled or
 * emptied only with every handled signal blocked, so the handler sees
 * either a complete path with its flag set, or a free slot.  The handler
 * calls only unlink(2), sigaction(2) and raise(3), which are
 * async-signal-safe.
 *
 * A signal that was ignored when cleanup_install() ran (nohup's SIGHUP, a
 * background job's SIGINT, a parent's `trap '' PIPE`) stays ignored.
 */
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cleanup.h"

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

static const int handled[] = {
	SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGALRM, SIGXFSZ, SIGPIPE
};
#define NHANDLED ((int)(sizeof handled / sizeof handled[0]))

static char slot_path[CLEANUP_MAX][PATH_MAX];
static volatile sig_atomic_t slot_used[CLEANUP_MAX];

static void block_all(sigset_t *old)
{
	sigset_t set;
	int i;

	sigemptyset(&set);
	for (i = 0; i < NHANDLED; i++)
		sigaddset(&set, handled[i]);
	sigprocmask(SIG_BLOCK, &set, old);
}

static void restore_mask(const sigset_t *old)
{
	sigprocmask(SIG_SETMASK, old, NULL);
}

void cleanup_remove_all(void)
{
	int i;

	for (i = 0; i < CLEANUP_MAX; i++)
		if (slot_used[i])
			unlink(slot_path[i]);
}

static void on_signal(int sig)
{
	struct sigaction dfl;
	int saved = errno;

	cleanup_remove_all();
	memset(&dfl, 0, sizeof dfl);
	dfl.sa_handler = SIG_DFL;
	sigemptyset(&dfl.sa_mask);
	sigaction(sig, &dfl, NULL);
	/* Pending until this handler returns and the mask is restored; then
	 * the default action ends the process by sig. */
	raise(sig);
	errno = saved;
}

void cleanup_install(void)
{
	struct sigaction sa, old;
	int i;

	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	for (i = 0; i < NHANDLED; i++)
		sigaddset(&sa.sa_mask, handled[i]);
	for (i = 0; i < NHANDLED; i++) {
		if (sigaction(handled[i], NULL, &old) != 0)
			continue;
		if (old.sa_handler == SIG_IGN)
			continue;
		sigaction(handled[i], &sa, NULL);
	}
}

int cleanup_add(const char *path)
{
	sigset_t old;
	size_t n = strlen(path);
	int i, id = -1;

	if (n >= PATH_MAX) {
		errno = ENAMETOOLONG;
		return -1;
	}
	block_all(&old);
	for (i = 0; i < CLEANUP_MAX; i++) {
		if (!slot_used[i]) {
			memcpy(slot_path[i], path, n + 1);
			slot_used[i] = 1;
			id = i;
			break;
		}
	}
	restore_mask(&old);
	if (id < 0)
		errno = ENOSPC;
	return id;
}

void cleanup_forget(int id)
{
	sigset_t old;

	if (id < 0 || id >= CLEANUP_MAX)
		return;
	block_all(&old);
	slot_used[id] = 0;
	slot_path[id][0] = '\0';
	restore_mask(&old);
}

int cleanup_mkstemp(char *tmpl, int *id)
{
	sigset_t old;
	int fd, e;

	*id = -1;
	block_all(&old);
	fd = mkstemp(tmpl);
	if (fd >= 0) {
		*id = cleanup_add(tmpl);
		if (*id < 0) {
			e = errno;
			unlink(tmpl);
			close(fd);
			errno = e;
			fd = -1;
		}
	}
	e = errno;
	restore_mask(&old);
	errno = e;
	return fd;
}
