/*
 * pool.c - fork()ed workers fed case ids over pipes; see pool.h.
 *
 * Wire format, native byte order (parent and workers are one binary):
 *   parent -> worker: int64 id
 *   worker -> parent: int64 id, uint64 length, then length bytes
 * A worker that reads end of file on its id pipe exits 0.
 */
#define _GNU_SOURCE
#include <errno.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cleanup.h"
#include "pool.h"
#include "monoclock.h"

typedef struct {
	pid_t pid;              /* 0: no worker in this slot */
	int cmd_fd;             /* parent writes ids          */
	int res_fd;             /* parent reads results       */
	long id;                /* case in hand, -1 none      */
	double started;         /* when it got that case      */
	double term_at;         /* when it was sent SIGTERM   */
	int timed_out;          /* past the case's limit      */
} worker;

static double mono_now(void)
{
	return monoclock_s();
}

/* Stop the workers past their case's limit: SIGTERM (its temporary files
 * are removed, cleanup.h), SIGKILL a second later if it is still there. */
static void enforce_timeout(const pool_config *c, worker *w, int nw)
{
	double t = mono_now();
	for (int i = 0; i < nw && c->timeout_s > 0; i++) {
		if (w[i].pid <= 0 || w[i].id < 0)
			continue;
		if (!w[i].timed_out && t - w[i].started > c->timeout_s + POOL_GRACE_S) {
			kill(w[i].pid, SIGTERM);
			w[i].timed_out = 1;
			w[i].term_at = t;
		} else if (w[i].timed_out && t - w[i].term_at > 1.0) {
			kill(w[i].pid, SIGKILL);
		}
	}
}

int pool_default_jobs(void)
{
	cpu_set_t set;
	CPU_ZERO(&set);
	if (sched_getaffinity(0, sizeof set, &set) == 0) {
		int n = CPU_COUNT(&set);
		if (n >= 1)
			return n;
	}
	long n = sysconf(_SC_NPROCESSORS_ONLN);
	return n >= 1 ? (int)n : 1;
}

static int write_full(int fd, const void *buf, size_t len)
{
	const char *p = buf;
	while (len > 0) {
		ssize_t w = write(fd, p, len);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		p += w;
		len -= (size_t)w;
	}
	return 0;
}

/* 1 read all, 0 end of file before anything, -1 error or short. */
static int read_full(int fd, void *buf, size_t len)
{
	char *p = buf;
	size_t got = 0;
	while (got < len) {
		ssize_t r = read(fd, p + got, len - got);
		if (r < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		if (r == 0)
			return got == 0 ? 0 : -1;
		got += (size_t)r;
	}
	return 1;
}

static void worker_main(const pool_config *c, int in, int out)
{
	int64_t id;
	/* The parent relays a stop as SIGTERM, which removes the worker's
	 * temporary files (cleanup.h) and ends it; a terminal's SIGINT or
	 * SIGQUIT to the whole process group is the parent's to handle.  The
	 * parent's own handlers, inherited, are replaced first. */
	static const int dfl[] = { SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGALRM };
	static const int ign[] = { SIGINT, SIGQUIT, SIGHUP };
	for (size_t i = 0; i < sizeof dfl / sizeof dfl[0]; i++)
		signal(dfl[i], SIG_DFL);
	cleanup_install();
	for (size_t i = 0; i < sizeof ign / sizeof ign[0]; i++)
		signal(ign[i], SIG_IGN);
	sigset_t none;
	sigemptyset(&none);
	sigprocmask(SIG_SETMASK, &none, NULL);
	while (read_full(in, &id, sizeof id) == 1) {
		char *data = NULL;
		size_t len = 0;
		if (c->work(c->work_ctx, (long)id, &data, &len) != 0)
			_exit(1);
		uint64_t l = len;
		if (write_full(out, &id, sizeof id) || write_full(out, &l, sizeof l) ||
		    write_full(out, data, len))
			_exit(1);
		free(data);
	}
	_exit(0);
}

static int spawn(const pool_config *c, worker *w, int nw, int slot, char *err, size_t errlen)
{
	int cmd[2], res[2];
	pid_t parent = getpid();

	if (pipe(cmd) != 0) {
		snprintf(err, errlen, "pipe: %s", strerror(errno));
		return -1;
	}
	if (pipe(res) != 0) {
		snprintf(err, errlen, "pipe: %s", strerror(errno));
		close(cmd[0]);
		close(cmd[1]);
		return -1;
	}
	fflush(NULL);           /* nothing buffered may be written twice */
	pid_t pid = fork();
	if (pid < 0) {
		snprintf(err, errlen, "fork: %s", strerror(errno));
		close(cmd[0]);
		close(cmd[1]);
		close(res[0]);
		close(res[1]);
		return -1;
	}
	if (pid == 0) {
		prctl(PR_SET_PDEATHSIG, SIGTERM);
		if (getppid() != parent)
			_exit(1);
		for (int i = 0; i < nw; i++)
			if (w[i].pid > 0) {
				close(w[i].cmd_fd);
				close(w[i].res_fd);
			}
		close(cmd[1]);
		close(res[0]);
		worker_main(c, cmd[0], res[1]);
	}
	close(cmd[0]);
	close(res[1]);
	w[slot].pid = pid;
	w[slot].cmd_fd = cmd[1];
	w[slot].res_fd = res[0];
	w[slot].id = -1;
	return 0;
}

static int reap(worker *w)
{
	int status = 0;
	if (w->pid <= 0)
		return 0;
	close(w->cmd_fd);
	close(w->res_fd);
	while (waitpid(w->pid, &status, 0) < 0 && errno == EINTR)
		;
	w->pid = 0;
	w->id = -1;
	w->timed_out = 0;
	return status;
}

/* Give every idle worker the next id (a dead one is replaced first):
 * 0, or -1 when a worker cannot be started. */
static int hand_out(const pool_config *c, worker *w, int nw, const long *ids, long n,
                    long *next, char *err, size_t errlen)
{
	for (int i = 0; i < nw && *next < n; i++) {
		if (w[i].pid <= 0) {
			if (spawn(c, w, nw, i, err, errlen) != 0) {
				return -1;
			}
		}
		if (w[i].id >= 0)
			continue;
		int64_t id = ids[*next];
		if (write_full(w[i].cmd_fd, &id, sizeof id) != 0) {
			int st = reap(&w[i]);      /* died idle: start another */
			(void)st;
			i--;
			continue;
		}
		w[i].id = ids[(*next)++];
		w[i].started = mono_now();
		w[i].timed_out = 0;
	}
	return 0;
}

/* The results of the workers poll found ready: each case reported done
 * (c->done); returns how many. */
static long collect(const pool_config *c, worker *w, const struct pollfd *pfd,
                    const int *slot_of, int np)
{
	long done = 0;
	for (int k = 0; k < np; k++) {
		worker *x = &w[slot_of[k]];
		int64_t id;
		uint64_t len;
		if (!(pfd[k].revents & (POLLIN | POLLHUP | POLLERR)))
			continue;
		int r = read_full(x->res_fd, &id, sizeof id);
		if (r == 1)
			r = read_full(x->res_fd, &len, sizeof len);
		char *data = NULL;
		if (r == 1 && (id != x->id || !(data = malloc(len ? len : 1))))
			r = -1;
		if (r == 1 && len > 0)
			r = read_full(x->res_fd, data, len);
		if (r != 1) {
			long lost = x->id;
			int timed_out = x->timed_out;
			int st = reap(x);
			free(data);
			if (st == 0)
				st = 1 << 8;    /* exit status 1: it quit with a case in hand */
			c->done(c->done_ctx, lost, NULL, 0, timed_out ? POOL_TIMED_OUT : st);
			done++;
			continue;
		}
		x->id = -1;
		c->done(c->done_ctx, (long)id, data, len, 0);
		free(data);
		done++;
	}
	return done;
}

int pool_run(const pool_config *c, const long *ids, long n, char *err, size_t errlen)
{
	int nw = c->jobs < 1 ? 1 : c->jobs;
	long next = 0, done = 0;
	int rc = 0;
	struct sigaction ign, old_pipe;
	worker *w;
	struct pollfd *pfd;
	int *slot_of;

	if (n <= 0)
		return 0;
	if (nw > n)
		nw = (int)n;
	w = calloc((size_t)nw, sizeof *w);
	pfd = calloc((size_t)nw, sizeof *pfd);
	slot_of = calloc((size_t)nw, sizeof *slot_of);
	if (!w || !pfd || !slot_of) {
		snprintf(err, errlen, "%s", strerror(ENOMEM));
		free(w);
		free(pfd);
		free(slot_of);
		return -1;
	}
	memset(&ign, 0, sizeof ign);
	ign.sa_handler = SIG_IGN;
	sigemptyset(&ign.sa_mask);
	sigaction(SIGPIPE, &ign, &old_pipe);

	for (int i = 0; i < nw; i++)
		if (spawn(c, w, nw, i, err, errlen) != 0) {
			rc = -1;
			goto out;
		}
	while (done < n) {
		if (c->stop && *c->stop) {
			rc = 1;
			goto out;
		}
		if (hand_out(c, w, nw, ids, n, &next, err, errlen) != 0) {
			rc = -1;
			goto out;
		}
		int np = 0;
		for (int i = 0; i < nw; i++)
			if (w[i].pid > 0 && w[i].id >= 0) {
				pfd[np].fd = w[i].res_fd;
				pfd[np].events = POLLIN;
				pfd[np].revents = 0;
				slot_of[np++] = i;
			}
		int pr = poll(pfd, (nfds_t)np, c->tick_ms > 0 ? c->tick_ms : 1000);
		if (pr < 0 && errno != EINTR) {
			snprintf(err, errlen, "poll: %s", strerror(errno));
			rc = -1;
			goto out;
		}
		if (c->tick)
			c->tick(c->tick_ctx);
		enforce_timeout(c, w, nw);
		if (pr <= 0)
			continue;
		done += collect(c, w, pfd, slot_of, np);
	}
out:
	if (rc != 0)
		for (int i = 0; i < nw; i++)
			if (w[i].pid > 0)
				kill(w[i].pid, SIGTERM);
	for (int i = 0; i < nw; i++)
		reap(&w[i]);
	sigaction(SIGPIPE, &old_pipe, NULL);
	free(w);
	free(pfd);
	free(slot_of);
	return rc;
}
