/*
 * plot.c - gnuplot scripts with inline data, and the pipe to gnuplot
 * (plot.h).  The only file of absim that starts gnuplot (popen).
 *
 * A script is built in memory: a header (terminal and output lines), the
 * data blocks of every source ($S1_... << EOD), then the plot commands of
 * the kind, written by the kind's row of plot_kinds.c (its builder lives
 * in the file of its family: plot_time.c, plot_phase.c, plot_path.c,
 * plot_chart.c, sweepplot.c; their shared pieces in plot_script.c).  The
 * same body is written to --script and to the pipe; only the output line
 * differs (the pipe writes to a temporary file that is renamed
 * over the target when gnuplot exits 0).
 *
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

#define DUMB_W 100
#define DUMB_H 35
#define PIX_W 1000
#define PIX_H 700

/* ------------------------------------------------------------------ */
/* Kinds.                                                               */

void plot_request_init(plot_request *rq)
{
	memset(rq, 0, sizeof *rq);
	rq->kind = PLOT_PHASE;
	rq->xmin = rq->xmax = rq->ymin = rq->ymax = NAN;
	rq->tire_Fz_N = NAN;
	rq->tire_mu = NAN;
}

/* ------------------------------------------------------------------ */
/* Terminals.                                                           */

static term_class class_of(const char *name)
{
	static const char *const pixel[] = {
		"pngcairo", "png", "svg", "sixelgd", "gif", "jpeg", "canvas", NULL
	};
	static const char *const window[] = { "qt", "wxt", "x11", NULL };
	int i;
	if (strcmp(name, "dumb") == 0)
		return TC_DUMB;
	for (i = 0; pixel[i]; i++)
		if (strcmp(name, pixel[i]) == 0)
			return TC_PIXEL;
	for (i = 0; window[i]; i++)
		if (strcmp(name, window[i]) == 0)
			return TC_WINDOW;
	return TC_OTHER;
}

static const char *extension(const char *path)
{
	const char *slash = strrchr(path, '/');
	const char *dot = strrchr(path, '.');
	if (!dot || (slash && dot < slash) || dot == path || (slash && dot == slash + 1))
		return "";
	return dot;
}

static int check_size(term_choice *tc, const plot_request *rq, char *err, size_t errlen)
{
	int dumb = tc->cls == TC_DUMB;
	int lo_w = dumb ? 30 : 100, lo_h = dumb ? 10 : 100;
	int hi = dumb ? 2000 : 20000;
	tc->w = rq->width > 0 ? rq->width : (dumb ? DUMB_W : PIX_W);
	tc->h = rq->height > 0 ? rq->height : (dumb ? DUMB_H : PIX_H);
	if (rq->width < 0 || rq->height < 0 || tc->w < lo_w || tc->h < lo_h ||
	    tc->w > hi || tc->h > hi) {
		snprintf(err, errlen, "--size %dx%d: out of range (%s: %dx%d to %dx%d)",
		         tc->w, tc->h, dumb ? "characters" : "pixels", lo_w, lo_h, hi, hi);
		return PLOT_USAGE;
	}
	return 0;
}

/* Decide the terminal.  probe: may ask gnuplot for window terminals. */
static int choose_term(const plot_request *rq, int probe, term_choice *tc,
                       char *err, size_t errlen)
{
	char name[64];
	memset(tc, 0, sizeof *tc);
	if (rq->term && rq->term[0]) {
		size_t n = strcspn(rq->term, " \t");
		if (n >= sizeof name || strlen(rq->term) >= sizeof tc->spec - 32 ||
		    strpbrk(rq->term, "\n\r;")) {
			snprintf(err, errlen, "--term '%.40s': not a terminal name", rq->term);
			return PLOT_USAGE;
		}
		memcpy(name, rq->term, n);
		name[n] = '\0';
		tc->cls = class_of(name);
		tc->to_file = rq->out_path != NULL;
		if (tc->cls != TC_OTHER && check_size(tc, rq, err, errlen))
			return PLOT_USAGE;
		if (tc->cls != TC_OTHER && rq->term[n] == '\0')
			snprintf(tc->spec, sizeof tc->spec, "%s size %d,%d", name, tc->w, tc->h);
		else
			snprintf(tc->spec, sizeof tc->spec, "%s", rq->term);
		if (tc->cls == TC_OTHER) {
			tc->w = rq->width > 0 ? rq->width : PIX_W;
			tc->h = rq->height > 0 ? rq->height : PIX_H;
		}
		return 0;
	}
	if (rq->out_path) {
		const char *ext = extension(rq->out_path);
		if (strcmp(ext, ".png") == 0) {
			tc->cls = TC_PIXEL;
			strcpy(name, "pngcairo");
		} else if (strcmp(ext, ".svg") == 0) {
			tc->cls = TC_PIXEL;
			strcpy(name, "svg");
		} else if (strcmp(ext, ".txt") == 0) {
			tc->cls = TC_DUMB;
			strcpy(name, "dumb");
		} else {
			snprintf(err, errlen, "--out %s: unknown extension (use .png, .svg or .txt, "
			         "or give --term)", rq->out_path);
			return PLOT_USAGE;
		}
		tc->to_file = 1;
		if (check_size(tc, rq, err, errlen))
			return PLOT_USAGE;
		snprintf(tc->spec, sizeof tc->spec, "%s size %d,%d", name, tc->w, tc->h);
		return 0;
	}
	if (rq->script_only) {
		tc->cls = TC_NONE;
		tc->w = PIX_W;
		tc->h = PIX_H;
		return 0;
	}
	if (probe && plot_window_available(name, sizeof name)) {
		tc->cls = TC_WINDOW;
		if (check_size(tc, rq, err, errlen))
			return PLOT_USAGE;
		snprintf(tc->spec, sizeof tc->spec, "%s size %d,%d", name, tc->w, tc->h);
		return 0;
	}
	tc->cls = TC_DUMB;
	if (check_size(tc, rq, err, errlen))
		return PLOT_USAGE;
	snprintf(tc->spec, sizeof tc->spec, "dumb size %d,%d", tc->w, tc->h);
	return 0;
}

/* ------------------------------------------------------------------ */
/* The whole script.                                                    */

const char *plot_range_error(double lo, double hi)
{
	if (!isfinite(lo) || !isfinite(hi))
		return NULL;
	if (!(lo < hi))
		return "the low end must be below the high end";
	if (!isfinite(hi - lo))
		return "the span overflows";
	return NULL;
}

static int check_request(const plot_request *rq, char *err, size_t errlen)
{
	int k;
	if (rq->body)
		return 0;               /* prepared elsewhere (sweepplot.c) */
	if (!plot_kind_class_of(rq->kind) || !plot_kind_class_of(rq->kind)->build) {
		snprintf(err, errlen, "unknown plot kind");
		return PLOT_USAGE;
	}
	if (rq->nsrc < 1 || !rq->src) {
		snprintf(err, errlen, "nothing to plot: give a preset or --from RUN.csv");
		return PLOT_USAGE;
	}
	for (k = 0; k < rq->nsrc; k++) {
		if (!rq->src[k].label) {
			snprintf(err, errlen, "source %d has no label", k + 1);
			return PLOT_USAGE;
		}
	}
	for (k = 0; k < 2; k++) {
		double lo = k ? rq->ymin : rq->xmin, hi = k ? rq->ymax : rq->xmax;
		const char *why = plot_range_error(lo, hi);

		if (why) {
			char l[NUMFMT_BUFSZ], h[NUMFMT_BUFSZ];
			numfmt_shortest(l, lo);
			numfmt_shortest(h, hi);
			snprintf(err, errlen, "--%crange %s:%s: %s", k ? 'y' : 'x', l, h, why);
			return PLOT_USAGE;
		}
	}
	return 0;
}

/* The body: data blocks and plot commands (no terminal or output line). */
static int build_body(const plot_request *rq, const term_choice *tc, sbuf *b,
                      char *err, size_t errlen)
{
	plot_ctx c;
	int rc;
	c.rq = rq;
	c.tc = tc;
	c.b = b;
	c.err = err;
	c.errlen = errlen;

	sb_puts(b, "set termoption noenhanced\nset encoding utf8\n");
	if (tc->cls == TC_DUMB)
		sb_puts(b, "set tmargin 4\n");
	if (rq->body) {
		sb_puts(b, rq->body);
		return b->oom ? (snprintf(err, errlen, "out of memory while building the plot"),
		                 PLOT_IO) : 0;
	}
	rc = plot_kinds[rq->kind]->build(&c);
	if (rc == 0 && b->oom) {
		snprintf(err, errlen, "out of memory while building the plot");
		rc = PLOT_IO;
	}
	return rc;
}

/* Header: a comment naming the plot, the terminal and output lines. */
static void build_head(const plot_request *rq, const term_choice *tc,
                       const char *output, sbuf *b)
{
	int k;
	sb_printf(b, "# absim plot --kind %s:", rq->body ? rq->body_name : plot_kind_name(rq->kind));
	for (k = 0; k < rq->nsrc; k++) {
		sb_puts(b, k ? ", " : " ");
		sb_quote(b, rq->src[k].label);
	}
	sb_puts(b, "\n# gnuplot script with its data inline; run it with gnuplot\n");
	if (tc->cls != TC_NONE) {
		sb_printf(b, "set terminal %s\n", tc->spec);
		if (output) {
			sb_puts(b, "set output ");
			sb_quote(b, output);
			sb_puts(b, "\n");
		}
	}
}

static int write_all(FILE *f, const char *s, size_t n)
{
	return fwrite(s, 1, n, f) == n ? 0 : -1;
}

/* The terminal of the script: none when there is neither --term nor --out
 * and nothing is drawn (probe 0: plot_write_script; script_only); else
 * choose_term's.  probe: may ask gnuplot for window terminals. */
static int script_term(const plot_request *rq, int probe, term_choice *tc,
                       char *err, size_t errlen)
{
	if (!rq->term && !rq->out_path && (!probe || rq->script_only)) {
		memset(tc, 0, sizeof *tc);
		tc->cls = TC_NONE;
		return 0;
	}
	return choose_term(rq, probe, tc, err, errlen);
}

/* The script of rq for the terminal tc: head (comment, terminal and output
 * lines) and body.  The one builder of plot_write_script and plot_render. */
static int build_script(const plot_request *rq, const term_choice *tc, sbuf *head,
                        sbuf *body, char *err, size_t errlen)
{
	int rc = build_body(rq, tc, body, err, errlen);

	if (rc)
		return rc;
	build_head(rq, tc, tc->to_file ? rq->out_path : NULL, head);
	if (head->oom) {
		snprintf(err, errlen, "out of memory while building the plot");
		return PLOT_IO;
	}
	return 0;
}

/* head + body to f; a write error as "WHAT: reason".  The one writer of
 * plot_write_script and plot_render's --script. */
static int write_script(FILE *f, const sbuf *head, const sbuf *body, const char *what,
                        char *err, size_t errlen)
{
	if (write_all(f, head->s, head->len) || write_all(f, body->s, body->len)) {
		snprintf(err, errlen, "%s: %s", what, strerror(errno ? errno : EIO));
		return PLOT_IO;
	}
	return 0;
}

/* Save the script to path (atomically, outfile.h). */
static int save_script(const char *path, const sbuf *head, const sbuf *body,
                       char *err, size_t errlen)
{
	outfile *o = outfile_open(path, err, errlen);

	if (!o)
		return PLOT_IO;
	if (write_script(outfile_stream(o), head, body, path, err, errlen)) {
		outfile_abort(o);
		return PLOT_IO;
	}
	if (outfile_commit(o, err, errlen) != 0)
		return PLOT_IO;
	return 0;
}

int plot_write_script(const plot_request *rq, FILE *f, char *err, size_t errlen)
{
	term_choice tc;
	sbuf head = { 0 }, body = { 0 };
	int rc;

	if ((rc = check_request(rq, err, errlen)))
		return rc;
	if ((rc = script_term(rq, 0, &tc, err, errlen)))
		return rc;
	rc = build_script(rq, &tc, &head, &body, err, errlen);
	if (rc == 0)
		rc = write_script(f, &head, &body, "writing the script", err, errlen);
	if (rc == 0 && fflush(f) != 0) {
		snprintf(err, errlen, "writing the script: %s", strerror(errno ? errno : EIO));
		rc = PLOT_IO;
	}
	sb_free(&head);
	sb_free(&body);
	return rc;
}

/* ------------------------------------------------------------------ */
/* gnuplot.                                                             */

int plot_find_gnuplot(char *path, size_t len)
{
	const char *p = getenv("PATH");
	if (!p || !*p)
		return -1;
	while (*p) {
		const char *e = strchr(p, ':');
		size_t n = e ? (size_t)(e - p) : strlen(p);
		char cand[4096];
		struct stat st;
		/* An empty PATH entry means the current directory. */
		if (n == 0)
			snprintf(cand, sizeof cand, "./gnuplot");
		else if (n < sizeof cand - 9)
			snprintf(cand, sizeof cand, "%.*s/gnuplot", (int)n, p);
		else
			cand[0] = '\0';
		if (cand[0] && stat(cand, &st) == 0 && S_ISREG(st.st_mode) &&
		    access(cand, X_OK) == 0) {
			if (strlen(cand) + 1 > len)
				return -1;
			strcpy(path, cand);
			return 0;
		}
		if (!e)
			break;
		p = e + 1;
	}
	return -1;
}

/* A shell word: '...' with ' as '\''. */
static void sb_shell_quote(sbuf *b, const char *s)
{
	sb_puts(b, "'");
	for (; *s; s++) {
		if (*s == '\'')
			sb_puts(b, "'\\''");
		else {
			char c[2] = { *s, 0 };
			sb_puts(b, c);
		}
	}
	sb_puts(b, "'");
}

int plot_window_available(char *term, size_t len)
{
	static const char *const pref[] = { "qt", "wxt", "x11" };
	char gp[4096], line[512];
	int found[3] = { 0, 0, 0 }, i;
	const char *disp = getenv("DISPLAY");
	sbuf cmd = { 0 };
	FILE *f;

	if (!disp || !*disp)
		return 0;
	if (plot_find_gnuplot(gp, sizeof gp) != 0)
		return 0;
	sb_shell_quote(&cmd, gp);
	sb_puts(&cmd, " -e 'set terminal' </dev/null 2>&1");
	if (cmd.oom) {
		sb_free(&cmd);
		return 0;
	}
	fflush(NULL);
	f = popen(cmd.s, "r");
	sb_free(&cmd);
	if (!f)
		return 0;
	while (fgets(line, sizeof line, f)) {
		char name[32];
		/* Lines look like "            qt  Qt cross-platform interactive terminal";
		 * a page break may prefix one with "Press return for more:". */
		char *s = line, *more = strstr(line, "Press return for more:");
		if (more)
			s = more + strlen("Press return for more:");
		if (sscanf(s, "%31s", name) != 1)
			continue;
		for (i = 0; i < 3; i++)
			if (strcmp(name, pref[i]) == 0)
				found[i] = 1;
	}
	pclose(f);
	for (i = 0; i < 3; i++) {
		if (found[i]) {
			if (term && len > strlen(pref[i]))
				strcpy(term, pref[i]);
			return 1;
		}
	}
	return 0;
}

/* One line of gnuplot's stderr: remember the first error line ("line N:
 * message", gnuplot's format) and the last non-empty line. */
static void note_line(char *cur, char *first_err, char *last, size_t len)
{
	size_t a = 0;
	const char *l;
	while (cur[a] == ' ' || cur[a] == '\t')
		a++;
	if (!cur[a] || cur[a] == '^')
		return;
	snprintf(last, len, "%s", cur + a);
	l = strstr(cur + a, "line ");
	if (!first_err[0] && l) {
		const char *d = l + 5;
		while (*d >= '0' && *d <= '9')
			d++;
		if (d > l + 5 && *d == ':')
			snprintf(first_err, len, "%s", l);
	}
}

/* Read the captured stderr of gnuplot; copy it to ours unless quiet; put
 * its first error line, or else its last non-empty line, into msg. */
static void drain_stderr(int fd, int quiet, char *msg, size_t msglen)
{
	char buf[4096], last[512] = "", first_err[512] = "", cur[512];
	size_t curlen = 0;
	ssize_t n;
	if (msglen)
		msg[0] = '\0';
	if (fd < 0)
		return;
	lseek(fd, 0, SEEK_SET);
	while ((n = read(fd, buf, sizeof buf)) > 0) {
		ssize_t i;
		if (!quiet)
			fwrite(buf, 1, (size_t)n, stderr);
		for (i = 0; i < n; i++) {
			if (buf[i] == '\n') {
				cur[curlen] = '\0';
				note_line(cur, first_err, last, sizeof last);
				curlen = 0;
			} else if (curlen < sizeof cur - 1) {
				cur[curlen++] = buf[i];
			}
		}
	}
	if (curlen) {
		cur[curlen] = '\0';
		note_line(cur, first_err, last, sizeof last);
	}
	if (!quiet)
		fflush(stderr);
	snprintf(msg, msglen, "%s", first_err[0] ? first_err : last);
}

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
	char gp[4096], gperr[512], name[64], why[256];
	int rc, errfd = -1, capfd = -1, gp_out = -1, status, werr = 0;
	outfile *of = NULL;
	struct sigaction ign, old_pipe;
	int sig_saved = 0, pipe_ignored = 0, to_stdout = 0, check_fd = -1;
	const char *what;

	if (errlen)
		err[0] = '\0';
	if ((rc = check_request(rq, err, errlen)))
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
	if ((rc = script_term(rq, 1, &tc, err, errlen)))
		return rc;
	rc = build_script(rq, &tc, &head_save, &body, err, errlen);
	if (rc)
		goto out;
	if (rq->script_path) {
		if ((rc = save_script(rq->script_path, &head_save, &body, err, errlen)))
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
	build_head(rq, &tc, NULL, &head_pipe);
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

	memset(&ign, 0, sizeof ign);
	ign.sa_handler = SIG_IGN;
	sigemptyset(&ign.sa_mask);
	if (sigaction(SIGPIPE, &ign, &old_pipe) == 0) {
		sig_saved = 1;
		pipe_ignored = old_pipe.sa_handler == SIG_IGN;
	}
	status = run_gnuplot(gp, tc.cls == TC_WINDOW, gp_out, errfd, &head_pipe, &body,
	                     pipe_ignored, &werr);
	if (sig_saved) {
		sigaction(SIGPIPE, &old_pipe, NULL);
		sig_saved = 0;
	}
	if (status == -1) {
		snprintf(err, errlen, "cannot start gnuplot: %s", strerror(errno));
		rc = PLOT_IO;
		goto out;
	}
	drain_stderr(errfd, rq->quiet, gperr, sizeof gperr);
	if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
		if (WIFEXITED(status) && WEXITSTATUS(status) == 127 && !gperr[0])
			snprintf(err, errlen, "cannot start gnuplot (%s)", gp);
		else if (gperr[0])
			snprintf(err, errlen, "gnuplot: %s", gperr);
		else if (WIFSIGNALED(status))
			snprintf(err, errlen, "gnuplot was killed by signal %d", WTERMSIG(status));
		else
			snprintf(err, errlen, "gnuplot failed (exit status %d)", WEXITSTATUS(status));
		rc = PLOT_IO;
		goto out;
	}
	if (werr) {
		snprintf(err, errlen, "writing to gnuplot: %s", strerror(werr));
		rc = PLOT_IO;
		goto out;
	}
	check_fd = capfd >= 0 ? capfd : gp_out;
	if (check_fd >= 0 &&
	    picture_complete(check_fd, name, tc.cls == TC_DUMB || tc.cls == TC_PIXEL || tc.to_file,
	                     why, sizeof why) != 0) {
		struct statvfs vfs;
		if (fstatvfs(check_fd, &vfs) == 0 && vfs.f_bavail == 0)
			snprintf(why, sizeof why, "%s", strerror(ENOSPC));
		snprintf(err, errlen, "%s: %s", tc.to_file ? rq->out_path : "standard output", why);
		rc = PLOT_IO;
		goto out;
	}
	if (to_stdout && mem) {
		if (slurp(capfd, mem, memlen) != 0) {
			snprintf(err, errlen, "reading gnuplot's output: %s", strerror(errno));
			rc = PLOT_IO;
		}
		goto out;
	}
	if (to_stdout) {
		of = outfile_open("-", err, errlen);
		if (!of) {
			rc = PLOT_IO;
			goto out;
		}
	}
	if (capfd >= 0 && of && copy_out(capfd, outfile_stream(of)) != 0 &&
	    !ferror(outfile_stream(of))) {
		snprintf(err, errlen, "reading gnuplot's output: %s", strerror(errno));
		outfile_abort(of);
		of = NULL;
		rc = PLOT_IO;
		goto out;
	}
	if (of) {
		outfile *o = of;
		of = NULL;
		if (outfile_commit(o, err, errlen) != 0) {
			rc = PLOT_IO;
			goto out;
		}
	}
out:
	if (sig_saved)
		sigaction(SIGPIPE, &old_pipe, NULL);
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
