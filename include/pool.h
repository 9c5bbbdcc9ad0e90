/*
 * pool.h - a pool of fork()ed worker processes for absim sweep.
 *
 * The parent hands case ids to the workers one at a time over a pipe per
 * worker and reads each result back over a second pipe as soon as it is
 * done, so a slow case never holds the others up and results stream in
 * the order they finish.  A worker runs work(ctx, id) in its own address
 * space (a copy of the parent's at pool_run), so a crash in one case costs
 * that case only: the worker is reaped, the case reported with its wait
 * status, and a new worker started.
 *
 * Call order: pool_run once per batch; it returns when every id is done,
 * or when *stop became non-zero (a signal handler's flag): then every
 * worker is sent SIGTERM and reaped before it returns.  Workers also end
 * when the parent dies (PR_SET_PDEATHSIG) or closes their pipe.  Workers
 * ignore SIGINT, SIGQUIT and SIGHUP (sent to a whole process group by a
 * terminal, they are the parent's to handle) and die by SIGTERM.  The parent
 * ignores SIGPIPE while pool_run runs (a dead worker is seen as EPIPE).
 */
#ifndef ABSIM_POOL_H
#define ABSIM_POOL_H

#include <signal.h>
#include <stddef.h>

/* In a worker: compute case id; *out gets malloc'd bytes (*len of them).
 * Returns 0, or -1 when the worker cannot go on (it then exits). */
typedef int (*pool_work_fn)(void *ctx, long id, char **out, size_t *len);
/* In the parent: case id's result, or (data NULL, died != 0) the wait
 * status of the worker that died running it. */
typedef void (*pool_done_fn)(void *ctx, long id, const char *data, size_t len,
                             int died);
typedef void (*pool_tick_fn)(void *ctx);

typedef struct {
	int jobs;                       /* workers, >= 1                    */
	pool_work_fn work;
	void *work_ctx;
	pool_done_fn done;
	void *done_ctx;
	pool_tick_fn tick;              /* may be NULL                       */
	void *tick_ctx;
	int tick_ms;                    /* tick at least this often          */
	volatile sig_atomic_t *stop;    /* may be NULL                       */
	/* A case's wall-time limit, kept from outside: a worker still on one
	 * case POOL_GRACE_S after timeout_s (a run that loops in a plugin
	 * controller, never reaching the run's own check) is sent SIGTERM,
	 * then SIGKILL a second later, and its case is reported done with
	 * died = POOL_TIMED_OUT.  0: no limit. */
	double timeout_s;
} pool_config;

#define POOL_TIMED_OUT (-1)
#define POOL_GRACE_S 0.5

/* Run ids[0..n-1].  Returns 0 when all are done, 1 when stopped by *stop,
 * -1 with err on a system failure (pipe, fork); workers are reaped in
 * every case. */
int pool_run(const pool_config *c, const long *ids, long n, char *err, size_t errlen);

/* The CPUs this process may run on (sched_getaffinity), at least 1. */
int pool_default_jobs(void);

#endif
