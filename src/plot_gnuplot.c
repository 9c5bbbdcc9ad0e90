/*
 * plot_gnuplot.c - running gnuplot on a script (plot.h's plot_render,
 * plot_render_mem, plot_render_text, plot_render_sixel): where its output
 * goes (a temporary file renamed over the target, or memory), the check
 * that the picture is complete, its stderr, and the helpers the dashboard
 * uses (plot_da1_has_sixel, plot_unique_path).  The script itself comes
 * from plot.c.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "absim.h"
#include "charts.h"
#include "cleanup.h"
#include "outfile.h"
#include "params.h"
#include "numfmt.h"
#include "plot.h"
#include "plot_impl.h"

/* ------------------------------------------------------------------ */
/* Where gnuplot's output goes, and the check that it is complete.      */

static const int child_sigs[] = {
	SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGALRM, SIGXFSZ, SIGPIPE
};
#define NCHILD_SIGS ((int)(sizeof child_sigs / sizeof child_sigs[0]))

/* An anonymous file in $TMPDIR (created, registered, unlinked at once):
 * the descriptor, or -1 with errno. */
static int anon_file(void)
{
	char path[4096];
	const char *tmpdir = getenv("TMPDIR");
	int fd, id;
	if (!tmpdir || !*tmpdir)
		tmpdir = "/tmp";
	if ((size_t)snprintf(path, sizeof path, "%s/absim-XXXXXX", tmpdir) >= sizeof path) {
		errno = ENAMETOOLONG;
		return -1;
	}
	fd = cleanup_mkstemp(path, &id);
	if (fd < 0)
		return -1;
	unlink(path);
	cleanup_forget(id);
	fcntl(fd, F_SETFD, FD_CLOEXEC);
	return fd;
}

/* The terminal's name: the first word of its spec. */
static void term_name(const term_choice *tc, char *name, size_t len)
{
	size_t n = strcspn(tc->spec, " \t");
	if (n >= len)
		n = len - 1;
	memcpy(name, tc->spec, n);
	name[n] = '\0';
}

/* The trailer a complete file of this terminal ends with: 1 and *what
 * (for the message) for png, svg, pdf, gif and jpeg; 0 for the others. */
static int has_trailer(const char *name, const char **what)
{
	static const struct { const char *term, *what; } t[] = {
		{ "png", "PNG IEND chunk" }, { "pngcairo", "PNG IEND chunk" },
		{ "svg", "closing </svg> tag" },
		{ "pdf", "PDF trailer %%EOF" }, { "pdfcairo", "PDF trailer %%EOF" },
		{ "gif", "GIF trailer" }, { "jpeg", "JPEG end marker" },
		{ "sixelgd", "sixel string terminator ESC \\" },
	};
	size_t i;
	for (i = 0; i < sizeof t / sizeof t[0]; i++)
		if (strcmp(name, t[i].term) == 0) {
			*what = t[i].what;
			return 1;
		}
	return 0;
}

/* Does the file behind fd hold a complete picture of terminal name?
 * 0, or -1 with a reason in why. */
static int picture_complete(int fd, const char *name, int need_output, char *why, size_t len)
{
	struct stat st;
	unsigned char tail[1024];
	const char *what = "";
	size_t n, i;
	ssize_t r;

	if (fstat(fd, &st) != 0) {
		snprintf(why, len, "%s", strerror(errno));
		return -1;
	}
	if (st.st_size == 0) {
		if (!need_output)
			return 0;
		snprintf(why, len, "gnuplot wrote nothing");
		return -1;
	}
	if (!has_trailer(name, &what))
		return 0;
	n = st.st_size < (off_t)sizeof tail ? (size_t)st.st_size : sizeof tail;
	r = pread(fd, tail, n, st.st_size - (off_t)n);
	if (r != (ssize_t)n) {
		snprintf(why, len, "%s", r < 0 ? strerror(errno) : "short read");
		return -1;
	}
	while (n > 0 && (tail[n - 1] == '\n' || tail[n - 1] == '\r' || tail[n - 1] == ' ' ||
	                 tail[n - 1] == '\t'))
		n--;
	if (name[0] == 'p' && name[1] == 'n') {
		static const unsigned char iend[8] = { 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82 };
		if (n >= 8 && memcmp(tail + n - 8, iend, 8) == 0)
			return 0;
	} else if (strcmp(name, "sixelgd") == 0) {
		if (n >= 2 && tail[n - 2] == 0x1b && tail[n - 1] == '\\')
			return 0;
	} else if (name[0] == 's') {
		if (n >= 6 && memcmp(tail + n - 6, "</svg>", 6) == 0)
			return 0;
	} else if (name[0] == 'p') {
		for (i = 0; i + 5 <= n; i++)
			if (memcmp(tail + i, "%%EOF", 5) == 0)
				return 0;
	} else if (name[0] == 'g') {
		if (n >= 1 && tail[n - 1] == 0x3B)
			return 0;
	} else {
		if (n >= 2 && tail[n - 2] == 0xFF && tail[n - 1] == 0xD9)
			return 0;
	}
	snprintf(why, len, "the picture gnuplot wrote is incomplete (no %s)", what);
	return -1;
}

/* Copy everything behind fd (from its start) to f. */
static int copy_out(int fd, FILE *f)
{
	char buf[65536];
	off_t at = 0;
	ssize_t n;
	while ((n = pread(fd, buf, sizeof buf, at)) > 0) {
		if (fwrite(buf, 1, (size_t)n, f) != (size_t)n)
			return -1;
		at += n;
	}
	return n < 0 ? -1 : 0;
}

static int write_fd(int fd, const char *s, size_t n)
{
	while (n > 0) {
		ssize_t w = write(fd, s, n);
		if (w < 0) {
			if (errno == EINTR)
				continue;
			return -1;
		}
		s += w;
		n -= (size_t)w;
	}
	return 0;
}

/* Start gnuplot with the script on its standard input, its standard
 * output on out_fd (-1: ours) and its standard error on err_fd; send the
 * script; wait.  The wait status, or -1 with errno (*werr: the errno of a
 * failed write of the script, 0 if none). */
static int run_gnuplot(const char *gp, int persist, int out_fd, int err_fd,
                       const sbuf *head, const sbuf *body, int pipe_was_ignored, int *werr)
{
	int pfd[2], status, i;
	pid_t pid;
	sigset_t block, old;

	*werr = 0;
	if (pipe(pfd) != 0)
		return -1;
	fcntl(pfd[0], F_SETFD, FD_CLOEXEC);
	fcntl(pfd[1], F_SETFD, FD_CLOEXEC);
	sigemptyset(&block);
	for (i = 0; i < NCHILD_SIGS; i++)
		sigaddset(&block, child_sigs[i]);
	sigprocmask(SIG_BLOCK, &block, &old);
	fflush(NULL);
	pid = fork();
	if (pid == 0) {
		/* The child: no handler of ours may run in it (it would remove
		 * the parent's files); gnuplot gets the default actions. */
		char *argv[3];
		struct sigaction dfl, cur;
		memset(&dfl, 0, sizeof dfl);
		dfl.sa_handler = SIG_DFL;
		sigemptyset(&dfl.sa_mask);
		for (i = 0; i < NCHILD_SIGS; i++) {
			if (child_sigs[i] == SIGPIPE) {
				if (!pipe_was_ignored)
					sigaction(SIGPIPE, &dfl, NULL);
			} else if (sigaction(child_sigs[i], NULL, &cur) == 0 &&
			           cur.sa_handler != SIG_IGN) {
				sigaction(child_sigs[i], &dfl, NULL);
			}
		}
		sigprocmask(SIG_SETMASK, &old, NULL);
		if (dup2(pfd[0], STDIN_FILENO) < 0 ||
		    (out_fd >= 0 && dup2(out_fd, STDOUT_FILENO) < 0) ||
		    (err_fd >= 0 && dup2(err_fd, STDERR_FILENO) < 0))
			_exit(127);
		argv[0] = (char *)gp;
		argv[1] = persist ? (char *)"-persist" : NULL;
		argv[2] = NULL;
		execv(gp, argv);
		_exit(127);
	}
	sigprocmask(SIG_SETMASK, &old, NULL);
	close(pfd[0]);
	if (pid < 0) {
		int e = errno;
		close(pfd[1]);
		errno = e;
		return -1;
	}
	if (write_fd(pfd[1], head->s, head->len) != 0 || write_fd(pfd[1], body->s, body->len) != 0)
		*werr = errno;
	close(pfd[1]);
	while (waitpid(pid, &status, 0) < 0) {
		if (errno != EINTR)
			return -1;
	}
	return status;
}

/* Read everything behind fd (from its start) into a new buffer. */
static int slurp(int fd, char **out, size_t *outlen)
{
	char buf[65536], *m = NULL;
	size_t len = 0, cap = 0;
	off_t at = 0;
	ssize_t n;

	while ((n = pread(fd, buf, sizeof buf, at)) > 0) {
		if (len + (size_t)n + 1 > cap) {
			size_t nc = cap ? 2 * cap : 65536;
			while (nc < len + (size_t)n + 1)
				nc *= 2;
			char *nm = realloc(m, nc);
			if (!nm) {
				free(m);
				errno = ENOMEM;
				return -1;
			}
			m = nm;
			cap = nc;
		}
		memcpy(m + len, buf, (size_t)n);
		len += (size_t)n;
		at += n;
	}
	if (n < 0) {
		free(m);
		return -1;
	}
	if (!m && !(m = malloc(1)))
		return -1;
	m[len] = '\0';
	*out = m;
	*outlen = len;
	return 0;
}

/* After gnuplot ran cleanly: check that the picture is complete, then
 * hand it over (into mem, to standard output or by committing the
 * output file *ofp, which is NULL afterwards unless it is left for the
 * caller to abort).  0, or PLOT_IO with err set. */
static int deliver(const plot_request *rq, const term_choice *tc, const char *name,
                   int capfd, int gp_out, int to_stdout, outfile **ofp, char **mem,
                   size_t *memlen, char *err, size_t errlen)
{
	char why[256];
	int check_fd = capfd >= 0 ? capfd : gp_out;

	if (check_fd >= 0 &&
	    picture_complete(check_fd, name, tc->cls == TC_DUMB || tc->cls == TC_PIXEL || tc->to_file,
	                     why, sizeof why) != 0) {
		struct statvfs vfs;
		if (fstatvfs(check_fd, &vfs) == 0 && vfs.f_bavail == 0)
			snprintf(why, sizeof why, "%s", strerror(ENOSPC));
		snprintf(err, errlen, "%s: %s", tc->to_file ? rq->out_path : "standard output", why);
		return PLOT_IO;
	}
	if (to_stdout && mem) {
		if (slurp(capfd, mem, memlen) != 0) {
			snprintf(err, errlen, "reading gnuplot's output: %s", strerror(errno));
			return PLOT_IO;
		}
		return 0;
	}
	if (to_stdout) {
		*ofp = outfile_open("-", err, errlen);
		if (!*ofp)
			return PLOT_IO;
	}
	if (capfd >= 0 && *ofp && copy_out(capfd, outfile_stream(*ofp)) != 0 &&
	    !ferror(outfile_stream(*ofp))) {
		snprintf(err, errlen, "reading gnuplot's output: %s", strerror(errno));
		outfile_abort(*ofp);
		*ofp = NULL;
		return PLOT_IO;
	}
	if (*ofp) {
		outfile *o = *ofp;
		*ofp = NULL;
		if (outfile_commit(o, err, errlen) != 0)
			return PLOT_IO;
	}
	return 0;
}

/* run_gnuplot with SIGPIPE ignored while it runs (a gnuplot that dies
 * early must give a write error, not kill absim); the caller's handler is
 * put back before it returns. */
static int run_gnuplot_nosigpipe(const char *gp, int window, int gp_out, int errfd,
                                 const sbuf *head, const sbuf *body, int *werr)
{
	struct sigaction ign, old_pipe;
	int saved = 0, pipe_ignored = 0, status;

	memset(&ign, 0, sizeof ign);
	ign.sa_handler = SIG_IGN;
	sigemptyset(&ign.sa_mask);
	if (sigaction(SIGPIPE, &ign, &old_pipe) == 0) {
		saved = 1;
		pipe_ignored = old_pipe.sa_handler == SIG_IGN;
	}
	status = run_gnuplot(gp, window, gp_out, errfd, head, body, pipe_ignored, werr);
	if (saved) {
		int e = errno;
		sigaction(SIGPIPE, &old_pipe, NULL);
		errno = e;
	}
	return status;
}

/* gnuplot's exit status and write error as a message: 0 when it ran
 * cleanly, else PLOT_IO with err set. */
static int gnuplot_failed(int status, int werr, const char *gp, const char *gperr,
                          char *err, size_t errlen)
{
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && !gperr[0])
			snprintf(err, errlen, "cannot start gnuplot (%s)", gp);
		else if (gperr[0])
			snprintf(err, errlen, "gnuplot: %s", gperr);
		else if (WIFSIGNALED(status))
			snprintf(err, errlen, "gnuplot was killed by signal %d", WTERMSIG(status));
		else
			snprintf(err, errlen, "gnuplot failed (exit status %d)", WEXITSTATUS(status));
		return PLOT_IO;
	}
	if (werr) {
		snprintf(err, errlen, "writing to gnuplot: %s", strerror(werr));
		return PLOT_IO;
	}
	return 0;
}

static int render(const plot_request *rq, char **mem, size_t *memlen, char *err,
                  size_t errlen);

int plot_render(const plot_request *rq, char *err, size_t errlen)
{
	return render(rq, NULL, NULL, err, errlen);
}

int plot_render_mem(const plot_request *rq, char **out, size_t *len, char *err, size_t errlen)
{
	*out = NULL;
	*len = 0;
	if (rq->out_path || !rq->term || rq->script_only) {
		snprintf(err, errlen, "plot_render_mem: give a terminal and no output file");
		return PLOT_USAGE;
	}
	return render(rq, out, len, err, errlen);
}

int plot_render_text(const plot_request *rq, int cols, int rows, char **text, size_t *len,
                     char *err, size_t errlen)
{
	plot_request q = *rq;
	char term[64];
	int rc;

	snprintf(term, sizeof term, "dumb size %d,%d", cols, rows);
	q.term = term;
	q.width = cols;
	q.height = rows;
	q.out_path = NULL;
	q.script_only = 0;
	rc = plot_render_mem(&q, text, len, err, errlen);
	if (rc == 0) {
		/* The dumb terminal starts every page with a form feed. */
		size_t w = 0;
		for (size_t i = 0; i < *len; i++)
			if ((*text)[i] != '\f' && (*text)[i] != '\r')
				(*text)[w++] = (*text)[i];
		(*text)[w] = '\0';
		*len = w;
	}
	return rc;
}

int plot_render_sixel(const plot_request *rq, int width_px, int height_px, char **data,
                      size_t *len, char *err, size_t errlen)
{
	plot_request q = *rq;
	char term[96];

	snprintf(term, sizeof term, "sixelgd truecolor size %d,%d", width_px, height_px);
	q.term = term;
	q.width = width_px;
	q.height = height_px;
	q.out_path = NULL;
	q.script_only = 0;
	return plot_render_mem(&q, data, len, err, errlen);
}

int plot_da1_has_sixel(const char *resp, size_t len)
{
	/* The last complete reply CSI ? Ps ; ... ; Ps c (CSI: ESC [ or 0x9b). */
	int found = -1;
	size_t i = 0;

	while (i < len) {
		size_t j;
		if ((unsigned char)resp[i] == 0x9b)
			j = i + 1;
		else if (resp[i] == '\033' && i + 1 < len && resp[i + 1] == '[')
			j = i + 2;
		else {
			i++;
			continue;
		}
		if (j >= len || resp[j] != '?') {
			i = j;
			continue;
		}
		j++;
		int has4 = 0, ok = 1;
		long v = -1;
		for (; j < len; j++) {
			char ch = resp[j];
			if (ch >= '0' && ch <= '9') {
				v = (v < 0 ? 0 : v) * 10 + (ch - '0');
				if (v > 100000)
					ok = 0;
			} else if (ch == ';' || ch == 'c') {
				if (v == 4)
					has4 = 1;
				v = -1;
				if (ch == 'c')
					break;
			} else {
				ok = 0;
				break;
			}
		}
		if (j < len && resp[j] == 'c' && ok)
			found = has4;
		i = j;
	}
	return found;
}

int plot_unique_path(char *out, size_t len, const char *dir, const char *stem,
                     const char *ext)
{
	static unsigned long counter;
	char cwd[4096], stamp[32];
	time_t now = time(NULL);
	struct tm tmv;

	if (!dir || dir[0] != '/') {
		if (!getcwd(cwd, sizeof cwd))
			return -1;
		if (dir && *dir && strcmp(dir, ".") != 0) {
			size_t n = strlen(cwd);
			if (snprintf(cwd + n, sizeof cwd - n, "/%s", dir) >= (int)(sizeof cwd - n))
				return -1;
		}
		dir = cwd;
	}
	localtime_r(&now, &tmv);
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tmv);
	for (int tries = 0; tries < 1000; tries++) {
		unsigned long n = ++counter;
		int w = snprintf(out, len, "%s%sabsim-%s-%s-%ld-%lu.%s", dir,
		                 dir[strlen(dir) - 1] == '/' ? "" : "/", stem, stamp,
		                 (long)getpid(), n, ext);
		if (w < 0 || (size_t)w >= len)
			return -1;
		if (access(out, F_OK) != 0)
			return 0;
	}
	return -1;
}

static int render(const plot_request *rq, char **mem, size_t *memlen, char *err,
                  size_t errlen)
{
	term_choice tc;
	sbuf head_save = { 0 }, head_pipe = { 0 }, body = { 0 };
	char gp[4096], gperr[512], name[64];
	int rc, errfd = -1, capfd = -1, gp_out = -1, status, werr = 0;
	outfile *of = NULL;
	int to_stdout = 0;
	const char *what;

	if (errlen)
		err[0] = '\0';
	if ((rc = plot_check_request(rq, err, errlen)))
		return rc;
	if (rq->script_only && !rq->term && !rq->out_path) {
		if (!rq->script_path) {
			snprintf(err, errlen, "script_only without a script path");
			return PLOT_USAGE;
		}
	} else if (plot_find_gnuplot(gp, sizeof gp) != 0) {
		/* gnuplot is looked for before anything else is written. */
		snprintf(err, errlen,
		         "gnuplot not found on PATH; install gnuplot (Debian: gnuplot-nox)");
		return PLOT_IO;
	}
	if ((rc = plot_script_term(rq, 1, &tc, err, errlen)))
		return rc;
	rc = plot_build_script(rq, &tc, &head_save, &body, err, errlen);
	if (rc)
		goto out;
	if (rq->script_path) {
		if ((rc = plot_save_script(rq->script_path, &head_save, &body, err, errlen)))
			goto out;
	}
	if (tc.cls == TC_NONE)
		goto out;

	/* gnuplot writes to its standard output, never to a name: into the
	 * temporary file of a regular target when the picture has a trailer
	 * to check, else into an anonymous file that is checked and copied
	 * (text, a FIFO or device target, standard output).  A window
	 * terminal writes nothing. */
	term_name(&tc, name, sizeof name);
	if (tc.to_file) {
		of = outfile_open(rq->out_path, err, errlen);
		if (!of) {
			rc = PLOT_IO;
			goto out;
		}
		if (outfile_is_temp(of) && has_trailer(name, &what))
			gp_out = outfile_fd(of);
	} else if (tc.cls != TC_WINDOW) {
		to_stdout = 1;
	}
	if (gp_out < 0 && (tc.to_file || to_stdout)) {
		capfd = anon_file();
		if (capfd < 0) {
			snprintf(err, errlen, "a temporary file for gnuplot's output: %s",
			         strerror(errno));
			rc = PLOT_IO;
			goto out;
		}
		gp_out = capfd;
	}
	plot_build_head(rq, &tc, NULL, &head_pipe);
	errfd = anon_file();
	if (errfd < 0) {
		snprintf(err, errlen, "a temporary file for gnuplot's messages: %s", strerror(errno));
		rc = PLOT_IO;
		goto out;
	}
	if (head_pipe.oom) {
		snprintf(err, errlen, "out of memory while starting gnuplot");
		rc = PLOT_IO;
		goto out;
	}

	status = run_gnuplot_nosigpipe(gp, tc.cls == TC_WINDOW, gp_out, errfd, &head_pipe,
	                               &body, &werr);
	if (status == -1) {
		snprintf(err, errlen, "cannot start gnuplot: %s", strerror(errno));
		rc = PLOT_IO;
		goto out;
	}
	plot_drain_stderr(errfd, rq->quiet, gperr, sizeof gperr);
	if ((rc = gnuplot_failed(status, werr, gp, gperr, err, errlen)))
		goto out;
	rc = deliver(rq, &tc, name, capfd, gp_out, to_stdout, &of, mem, memlen, err, errlen);
out:
	outfile_abort(of);
	if (errfd >= 0)
		close(errfd);
	if (capfd >= 0)
		close(capfd);
	sb_free(&head_save);
	sb_free(&head_pipe);
	sb_free(&body);
	return rc;
}
