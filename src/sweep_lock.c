/*
 * sweep_lock.c - one writer per sweep output (sweep_lock.h).
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "absim.h"      /* EXIT_USAGE, EXIT_IO */
#include "report.h"
#include "sweep_lock.h"

static void lock_path(const char *out, char *buf, size_t len)
{
	snprintf(buf, len, "%s.lock", out);
}

/* The holder's pid: from the file, or from F_GETLK while it has not
 * written it yet; 0 when neither knows. */
static long holder(int fd)
{
	char buf[32];
	ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
	long pid = 0;
	if (n > 0) {
		buf[n] = '\0';
		pid = strtol(buf, NULL, 10);
	}
	if (pid <= 0) {
		struct flock fl = { .l_type = F_WRLCK, .l_whence = SEEK_SET };
		if (fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK)
			pid = (long)fl.l_pid;
	}
	return pid > 0 ? pid : 0;
}

int sweep_lock(const char *out, int *rc)
{
	char path[4200], pid[32];
	lock_path(out, path, sizeof path);
	for (int tries = 0; tries < 100; tries++) {
		struct stat a, b;
		int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
		if (fd < 0) {
			report_error("%s: %s", path, strerror(errno));
			*rc = EXIT_IO;
			return -1;
		}
		struct flock fl = { .l_type = F_WRLCK, .l_whence = SEEK_SET };
		if (fcntl(fd, F_SETLK, &fl) != 0) {
			int e = errno;
			if (e == EACCES || e == EAGAIN) {
				long p = holder(fd);
				if (p)
					report_error("%s: in use by another absim sweep (pid %ld)", out, p);
				else
					report_error("%s: in use by another absim sweep (pid unknown)", out);
				*rc = EXIT_USAGE;
			} else {
				report_error("%s: cannot lock: %s", path, strerror(e));
				*rc = EXIT_IO;
			}
			close(fd);
			return -1;
		}
		if (fstat(fd, &a) != 0 || stat(path, &b) != 0 || a.st_ino != b.st_ino ||
		    a.st_dev != b.st_dev) {
			close(fd);      /* removed by the holder that just let go: again */
			continue;
		}
		int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
		if (ftruncate(fd, 0) != 0 || pwrite(fd, pid, (size_t)n, 0) != n) {
			report_error("%s: %s", path, strerror(errno));
			close(fd);
			*rc = EXIT_IO;
			return -1;
		}
		return fd;
	}
	report_error("%s: cannot lock: it keeps being replaced", path);
	*rc = EXIT_IO;
	return -1;
}

void sweep_unlock(const char *out, int fd)
{
	char path[4200];
	if (fd < 0)
		return;
	lock_path(out, path, sizeof path);
	unlink(path);
	close(fd);
}
