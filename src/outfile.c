/*
 * outfile.c - output files that are never left half-written (outfile.h).
 *
 * The stream handed out is a stdio stream over our own write function
 * (fopencookie), so the errno of the first failing write(2) is kept: stdio
 * itself only remembers that an error happened, and errno is long gone by
 * the time the output is committed.
 *
 * A regular target: the symbolic links of the path are followed to the
 * final name; ".absimXXXXXX" is created in that name's directory with
 * cleanup_mkstemp (registered for the signal handler), given the old
 * file's owner and mode, written, checked at close and renamed.  The
 * temporary name does not grow with the target's name, so any valid
 * target name has a valid temporary name beside it.
 */
#ifndef _GNU_SOURCE
#define _GNU_SOURCE             /* fopencookie */
#endif
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "cleanup.h"
#include "outfile.h"

#ifndef PATH_MAX
#define PATH_MAX 4096
#endif

enum { OF_TEMP, OF_DIRECT, OF_STDOUT };

struct outfile {
	FILE *f;
	int fd;
	int kind;           /* OF_TEMP, OF_DIRECT or OF_STDOUT               */
	int werr;           /* errno of the first failed write, 0 if none    */
	int cid;            /* cleanup.h id of the temporary file, or -1     */
	char *path;         /* the target as given (for messages)            */
	char *final;        /* OF_TEMP: the name the rename replaces         */
	char *tmp;          /* OF_TEMP: the temporary file                   */
};

static void set_err(char *err, size_t errlen, const char *path, int e)
{
	if (err && errlen)
		snprintf(err, errlen, "%s: %s", path, strerror(e));
}

/* ---- the stream ---------------------------------------------------- */

static ssize_t of_write(void *cookie, const char *buf, size_t n)
{
	outfile *o = cookie;
	size_t done = 0;

	if (o->werr) {
		errno = o->werr;
		return 0;
	}
	while (done < n) {
		ssize_t w = write(o->fd, buf + done, n - done);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			o->werr = errno;
			return 0;
		}
		if (w == 0) {
			o->werr = EIO;
			errno = EIO;
			return 0;
		}
		done += (size_t)w;
	}
	return (ssize_t)n;
}

static int of_close(void *cookie)
{
	outfile *o = cookie;
	int fd = o->fd;

	o->fd = -1;
	if (o->kind == OF_STDOUT || fd < 0)
		return 0;
	return close(fd);
}

static int make_stream(outfile *o)
{
	cookie_io_functions_t io = { NULL, of_write, NULL, of_close };

	o->f = fopencookie(o, "w", io);
	return o->f ? 0 : -1;
}

/* ---- names ---------------------------------------------------------- */

int outfile_is_stdout(const char *path)
{
	return path && (strcmp(path, "-") == 0 || strcmp(path, "/dev/stdout") == 0 ||
	                strcmp(path, "/dev/fd/1") == 0 || strcmp(path, "/proc/self/fd/1") == 0);
}

static int is_magic(const char *p)
{
	return strncmp(p, "/proc/", 6) == 0 || strncmp(p, "/dev/fd/", 8) == 0;
}

/* Follow the symbolic links of path (the last component, repeatedly) into
 * out.  *magic = 1 when the chain goes through /proc or /dev/fd (a
 * descriptor of this process: written directly).  0, or -1 with errno. */
static int follow_links(const char *path, char *out, size_t len, int *magic)
{
	char cur[PATH_MAX], link[PATH_MAX], next[PATH_MAX];
	struct stat st;
	int hops;

	*magic = is_magic(path);
	if (strlen(path) >= sizeof cur) {
		errno = ENAMETOOLONG;
		return -1;
	}
	strcpy(cur, path);
	for (hops = 0; !*magic; hops++) {
		ssize_t n;
		if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
			break;
		if (hops >= 40) {
			errno = ELOOP;
			return -1;
		}
		n = readlink(cur, link, sizeof link - 1);
		if (n < 0)
			return -1;
		link[n] = '\0';
		if (link[0] == '/') {
			strcpy(next, link);
		} else {
			const char *slash = strrchr(cur, '/');
			int dl = slash ? (int)(slash - cur) + 1 : 0;
			if ((size_t)dl + (size_t)n >= sizeof next) {
				errno = ENAMETOOLONG;
				return -1;
			}
			memcpy(next, cur, (size_t)dl);
			memcpy(next + dl, link, (size_t)n + 1);
		}
		strcpy(cur, next);
		*magic = is_magic(cur);
	}
	if (strlen(cur) >= len) {
		errno = ENAMETOOLONG;
		return -1;
	}
	strcpy(out, cur);
	return 0;
}

/* The directory part of path ("." for a bare name) into out. */
static void dir_of(const char *path, char *out, size_t len)
{
	const char *slash = strrchr(path, '/');
	if (!slash)
		snprintf(out, len, ".");
	else if (slash == path)
		snprintf(out, len, "/");
	else
		snprintf(out, len, "%.*s", (int)(slash - path), path);
}

/* The final name of path with links, "." and ".." resolved (the last
 * component need not exist). */
static int resolved(const char *path, char *out, size_t len)
{
	char fin[PATH_MAX], dir[PATH_MAX], real[PATH_MAX];
	const char *base;
	int magic;

	if (follow_links(path, fin, sizeof fin, &magic) != 0)
		return -1;
	dir_of(fin, dir, sizeof dir);
	base = strrchr(fin, '/');
	base = base ? base + 1 : fin;
	if (!realpath(dir, real))
		return -1;
	if ((size_t)snprintf(out, len, "%s/%s", strcmp(real, "/") ? real : "", base) >= len) {
		errno = ENAMETOOLONG;
		return -1;
	}
	return 0;
}

int outfile_same(const char *a, const char *b)
{
	struct stat sa, sb;
	char ra[PATH_MAX], rb[PATH_MAX];
	int oa = outfile_is_stdout(a), ob = outfile_is_stdout(b);
	int ha, hb;

	if (!a || !b)
		return 0;
	if (oa && ob)
		return 1;
	ha = oa ? fstat(STDOUT_FILENO, &sa) == 0 : stat(a, &sa) == 0;
	hb = ob ? fstat(STDOUT_FILENO, &sb) == 0 : stat(b, &sb) == 0;
	if (ha && hb)
		return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino &&
		       !S_ISCHR(sa.st_mode);
	if (ha || hb || oa || ob)
		return 0;
	if (resolved(a, ra, sizeof ra) != 0 || resolved(b, rb, sizeof rb) != 0)
		return strcmp(a, b) == 0;
	return strcmp(ra, rb) == 0;
}

/* ---- open, commit, abort ------------------------------------------ */

static void outfile_free(outfile *o)
{
	free(o->tmp);
	free(o->final);
	free(o->path);
	free(o);
}

static mode_t new_file_mode(void)
{
	mode_t mask = umask(0);
	umask(mask);
	return (mode_t)(0666 & ~mask);
}

static int open_direct(outfile *o, const struct stat *st)
{
	int flags = O_WRONLY | O_NOCTTY;

	/* A regular file behind /dev/fd/N: append, as the descriptor's owner
	 * (a shell's > or >>) has already decided about truncation. */
	if (S_ISREG(st->st_mode))
		flags |= O_APPEND;
	o->kind = OF_DIRECT;
	o->fd = open(o->path, flags);
	if (o->fd < 0)
		return -1;
	fcntl(o->fd, F_SETFD, FD_CLOEXEC);
	return 0;
}

static int open_temp(outfile *o, const char *fin)
{
	char dir[PATH_MAX], tmpl[PATH_MAX];
	struct stat st;
	int have_old;

	if (!(o->final = strdup(fin)))
		return -1;
	have_old = stat(fin, &st) == 0;
	if (have_old && S_ISDIR(st.st_mode)) {
		errno = EISDIR;
		return -1;
	}
	dir_of(fin, dir, sizeof dir);
	if ((size_t)snprintf(tmpl, sizeof tmpl, "%s/.absimXXXXXX", dir) >= sizeof tmpl) {
		errno = ENAMETOOLONG;
		return -1;
	}
	o->kind = OF_TEMP;
	o->fd = cleanup_mkstemp(tmpl, &o->cid);
	if (o->fd < 0)
		return -1;
	if (!(o->tmp = strdup(tmpl))) {
		int e = errno;
		unlink(tmpl);
		cleanup_forget(o->cid);
		o->cid = -1;
		errno = e;
		return -1;
	}
	fcntl(o->fd, F_SETFD, FD_CLOEXEC);
	if (have_old) {
		/* The owner where permitted (root, or a group of ours), then the
		 * mode (a chown may clear set-id bits). */
		if (fchown(o->fd, st.st_uid, st.st_gid) != 0 && fchown(o->fd, (uid_t)-1, st.st_gid) != 0)
			errno = 0;
		if (fchmod(o->fd, st.st_mode & 07777) != 0)
			return -1;
	} else if (fchmod(o->fd, new_file_mode()) != 0) {
		return -1;
	}
	return 0;
}

/* Remove the temporary file and forget it. */
static void drop_temp(outfile *o)
{
	if (o->tmp) {
		unlink(o->tmp);
		cleanup_forget(o->cid);
		o->cid = -1;
	}
}

outfile *outfile_open(const char *path, char *err, size_t errlen)
{
	outfile *o;
	struct stat st;
	const char *slash;
	int rc, e;

	if (!path || !*path) {
		set_err(err, errlen, "(empty file name)", ENOENT);
		return NULL;
	}
	o = calloc(1, sizeof *o);
	if (!o || !(o->path = strdup(path))) {
		free(o);
		set_err(err, errlen, path, ENOMEM);
		return NULL;
	}
	o->fd = -1;
	o->cid = -1;
	if (outfile_is_stdout(path)) {
		fflush(stdout);
		o->kind = OF_STDOUT;
		o->fd = STDOUT_FILENO;
		rc = 0;
	} else {
		char fin[PATH_MAX];
		int magic = 0;
		slash = strrchr(path, '/');
		if (slash && slash[1] == '\0') {
			errno = EISDIR;
			rc = -1;
		} else if (follow_links(path, fin, sizeof fin, &magic) != 0) {
			rc = -1;
		} else if (magic || (stat(path, &st) == 0 && !S_ISREG(st.st_mode))) {
			/* A descriptor of ours, a FIFO, a device: written directly. */
			if (stat(path, &st) != 0) {
				rc = -1;
			} else if (S_ISDIR(st.st_mode)) {
				errno = EISDIR;
				rc = -1;
			} else {
				rc = open_direct(o, &st);
			}
		} else {
			rc = open_temp(o, fin);
		}
	}
	if (rc == 0 && make_stream(o) != 0)
		rc = -1;
	if (rc != 0) {
		e = errno ? errno : EIO;
		if (o->kind != OF_STDOUT && o->fd >= 0)
			close(o->fd);
		drop_temp(o);
		set_err(err, errlen, path, e);
		outfile_free(o);
		return NULL;
	}
	return o;
}

FILE *outfile_stream(outfile *o)
{
	return o ? o->f : NULL;
}

int outfile_fd(outfile *o)
{
	return o ? o->fd : -1;
}

int outfile_is_temp(const outfile *o)
{
	return o && o->kind == OF_TEMP;
}

int outfile_commit(outfile *o, char *err, size_t errlen)
{
	int e = 0;
	const char *what;

	if (!o)
		return -1;
	what = o->kind == OF_STDOUT ? "standard output" : o->path;
	if (fflush(o->f) != 0 || ferror(o->f))
		e = o->werr ? o->werr : (errno ? errno : EIO);
	if (!e && o->werr)
		e = o->werr;
	if (fclose(o->f) != 0 && !e)
		e = o->werr ? o->werr : (errno ? errno : EIO);
	o->f = NULL;
	if (!e && o->kind == OF_TEMP && rename(o->tmp, o->final) != 0)
		e = errno;
	if (e) {
		drop_temp(o);
		set_err(err, errlen, what, e);
		outfile_free(o);
		return -1;
	}
	if (o->kind == OF_TEMP)
		cleanup_forget(o->cid);
	outfile_free(o);
	return 0;
}

void outfile_abort(outfile *o)
{
	if (!o)
		return;
	if (o->f)
		fclose(o->f);
	drop_temp(o);
	outfile_free(o);
}

/* ---- standard streams at exit -------------------------------------- */

int outfile_close_stdio(void)
{
	int rc = 0, e = 0;

	errno = 0;
	if (fflush(stdout) != 0)
		e = errno ? errno : EIO;
	else if (ferror(stdout))
		e = EIO;
	if (fclose(stdout) != 0 && !e)
		e = errno ? errno : EIO;
	if (e) {
		fprintf(stderr, "absim: standard output: %s\n", strerror(e));
		rc = -1;
	}
	errno = 0;
	if (fflush(stderr) != 0 || ferror(stderr))
		rc = -1;
	if (fclose(stderr) != 0)
		rc = -1;
	return rc;
}
