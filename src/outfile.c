/*
 * outfile.c - output files that are never left half-written.
 *
 * outfile_open("dir/run.csv") creates "dir/.run.csv.XXXXXX" with mkstemp in
 * the target's own directory (so that the final rename stays on one file
 * system and is atomic), mode 0666 minus the umask like any file created
 * with fopen.  outfile_commit flushes, checks ferror, closes (checking the
 * result) and renames over the target; any failure removes the temporary
 * file.  outfile_abort removes it.  "-" is standard output: commit only
 * flushes and checks it, and stdout is never closed.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include "outfile.h"

struct outfile {
	FILE *f;
	char *path;     /* the target                           */
	char *tmp;      /* the temporary file; NULL for stdout  */
};

static void set_err(char *err, size_t errlen, const char *path, int e)
{
	if (err && errlen)
		snprintf(err, errlen, "%s: %s", path, strerror(e));
}

/* "dir/.base.XXXXXX" for path "dir/base" ("" dir for a bare name). */
static char *temp_name(const char *path)
{
	const char *slash = strrchr(path, '/');
	size_t dirlen = slash ? (size_t)(slash - path) + 1 : 0;
	const char *base = path + dirlen;
	char *t = malloc(strlen(path) + 10);
	if (!t)
		return NULL;
	memcpy(t, path, dirlen);
	sprintf(t + dirlen, ".%s.XXXXXX", base);
	return t;
}

static mode_t file_mode(void)
{
	mode_t mask = umask(0);
	umask(mask);
	return (mode_t)(0666 & ~mask);
}

outfile *outfile_open(const char *path, char *err, size_t errlen)
{
	outfile *o;
	struct stat st;
	int fd;
	const char *slash;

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
	if (strcmp(path, "-") == 0) {
		o->f = stdout;
		return o;
	}
	slash = strrchr(path, '/');
	if ((slash && slash[1] == '\0') ||
	    (stat(path, &st) == 0 && S_ISDIR(st.st_mode))) {
		set_err(err, errlen, path, EISDIR);
		goto fail;
	}
	o->tmp = temp_name(path);
	if (!o->tmp) {
		set_err(err, errlen, path, ENOMEM);
		goto fail;
	}
	fd = mkstemp(o->tmp);
	if (fd < 0) {
		set_err(err, errlen, path, errno);
		goto fail;
	}
	if (fchmod(fd, file_mode()) != 0 || !(o->f = fdopen(fd, "w"))) {
		int e = errno;
		close(fd);
		unlink(o->tmp);
		set_err(err, errlen, path, e);
		goto fail;
	}
	return o;
fail:
	free(o->tmp);
	free(o->path);
	free(o);
	return NULL;
}

FILE *outfile_stream(outfile *o)
{
	return o ? o->f : NULL;
}

static void outfile_free(outfile *o)
{
	free(o->tmp);
	free(o->path);
	free(o);
}

int outfile_commit(outfile *o, char *err, size_t errlen)
{
	int e = 0;

	if (!o)
		return -1;
	if (!o->tmp) {                          /* standard output */
		errno = 0;
		if (fflush(o->f) != 0 || ferror(o->f)) {
			set_err(err, errlen, "standard output", errno ? errno : EIO);
			outfile_free(o);
			return -1;
		}
		outfile_free(o);
		return 0;
	}
	errno = 0;
	if (fflush(o->f) != 0 || ferror(o->f))
		e = errno ? errno : EIO;
	if (fclose(o->f) != 0 && !e)
		e = errno ? errno : EIO;
	o->f = NULL;
	if (!e && rename(o->tmp, o->path) != 0)
		e = errno;
	if (e) {
		unlink(o->tmp);
		set_err(err, errlen, o->path, e);
		outfile_free(o);
		return -1;
	}
	outfile_free(o);
	return 0;
}

void outfile_abort(outfile *o)
{
	if (!o)
		return;
	if (o->tmp) {
		if (o->f)
			fclose(o->f);
		unlink(o->tmp);
	} else {
		fflush(o->f);
	}
	outfile_free(o);
}
