/*
 * sweep_lock.h - one writer per sweep output.
 *
 * A sweep (and --resume, and --merge) holds an exclusive fcntl(2) record
 * lock on OUT.lock from before it truncates or writes anything (the
 * journal, the output, the sidecar) to its end; the file holds the
 * holder's pid, since a lock cannot name its holder everywhere (F_GETLK's
 * pid means nothing across NFS).  A second sweep on the same output gets
 * "OUT: in use by another absim sweep (pid N)" and exit 2 at once.
 *
 * Why fcntl and not flock: fcntl locks work on NFS (through the lock
 * manager), where cluster sweeps keep their shards and journals, and
 * they belong to the process, not to the open file: the forked workers
 * do not inherit them, so a sweep killed with SIGKILL frees its output
 * at once even while its workers are still finishing.  (A flock lock
 * would live on in the workers' copies of the descriptor.)  The price of
 * fcntl, that closing any descriptor of the file drops the lock, is kept
 * away by opening OUT.lock once, here only.
 *
 * The holder removes OUT.lock before it lets go; a taker checks, once it
 * holds the lock, that the name still leads to the file it locked, and
 * tries again if not.  A lock file left by a killed sweep holds no lock
 * and is taken over.
 */
#ifndef ABSIM_SWEEP_LOCK_H
#define ABSIM_SWEEP_LOCK_H

/* Take the lock of out: its descriptor, or -1 after printing why, with
 * *rc EXIT_USAGE (held by another sweep) or EXIT_IO. */
int sweep_lock(const char *out, int *rc);

/* Remove OUT.lock and let go (fd < 0: nothing). */
void sweep_unlock(const char *out, int fd);

#endif
