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

int plot_check_request(const plot_request *rq, char *err, size_t errlen)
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
void plot_build_head(const plot_request *rq, const term_choice *tc,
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
int plot_script_term(const plot_request *rq, int probe, term_choice *tc,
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
int plot_build_script(const plot_request *rq, const term_choice *tc, sbuf *head,
                      sbuf *body, char *err, size_t errlen)
{
	int rc = build_body(rq, tc, body, err, errlen);

	if (rc)
		return rc;
	plot_build_head(rq, tc, tc->to_file ? rq->out_path : NULL, head);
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
int plot_save_script(const char *path, const sbuf *head, const sbuf *body,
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

	if ((rc = plot_check_request(rq, err, errlen)))
		return rc;
	if ((rc = plot_script_term(rq, 0, &tc, err, errlen)))
		return rc;
	rc = plot_build_script(rq, &tc, &head, &body, err, errlen);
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
void plot_drain_stderr(int fd, int quiet, char *msg, size_t msglen)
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
