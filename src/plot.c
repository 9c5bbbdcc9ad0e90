/*
 * plot.c - gnuplot scripts with inline data, and the pipe to gnuplot
 * (plot.h).  The only file of absim that starts gnuplot (popen).
 *
 * A script is built in memory: a header (terminal and output lines), the
 * data blocks of every source ($S1_... << EOD), then the plot commands of
 * the kind.  The same body is written to --script and to the pipe; only the
 * output line differs (the pipe writes to a temporary file that is renamed
 * over the target when gnuplot exits 0).
 *
 * Formulas drawn here, besides the columns of the run:
 *   speed V = sqrt(vx^2 + vy^2); wheel equivalent speed rw omega_k;
 *   initial circle (doc/model.md 13.2): at the brake onset row, R_b = V_0/r_0,
 *   chi_0 = psi + atan2(vy, vx), centre C = (X - R_b sin chi_0,
 *   Y + R_b cos chi_0), radius |R_b|;
 *   damping ratio 0.5 lines of the root locus (doc/model.md 9.4):
 *   Im = +/- tan(60 deg) |Re|, Re < 0;
 *   tire curves (S0): F_B/(mu_0 Fz), F_L/(mu_0 Fz) with mu_0 from (5.6);
 *   brake characteristic (S1): (6.2)-(6.7) with Pw = line pressure,
 *   1 kgf m = 9.80665 N m.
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

#define PLOT_USAGE EXIT_USAGE
#define PLOT_IO EXIT_IO

#define TIRE_CURVE_POINTS 401        /* slip -1 .. 1 by 0.005 */
#define S0_FZ_N 3825.0              /* doc/model.md 12.3, S0 */
#define S0_MU 0.85
#define DUMB_W 100
#define DUMB_H 35
#define PIX_W 1000
#define PIX_H 700

static const char *const kind_names[PLOT_KIND_COUNT] = {
	"phase", "rootlocus", "time", "slip", "path", "tire", "brake"
};

/* Colours of sources (one per overlaid run) and of wheels. */
static const char *const src_colour[] = {
	"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
	"#8c564b", "#e377c2"
};
#define NSRC_COLOUR ((int)(sizeof src_colour / sizeof src_colour[0]))
static const char *const wheel_colour[4] = { "#d62728", "#ff7f0e", "#1f77b4", "#2ca02c" };
static const int src_point[] = { 7, 5, 9, 11, 13, 15, 1, 2 };

/* ------------------------------------------------------------------ */
/* A growing string.                                                    */

typedef struct {
	char *s;
	size_t len, cap;
	int oom;
} sbuf;

static void sb_reserve(sbuf *b, size_t more)
{
	size_t ncap;
	char *ns;
	if (b->oom || b->len + more + 1 <= b->cap)
		return;
	ncap = b->cap ? b->cap : 4096;
	while (ncap < b->len + more + 1)
		ncap *= 2;
	ns = realloc(b->s, ncap);
	if (!ns) {
		b->oom = 1;
		return;
	}
	b->s = ns;
	b->cap = ncap;
}

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...)
{
	va_list ap;
	int n;
	va_start(ap, fmt);
	n = vsnprintf(NULL, 0, fmt, ap);
	va_end(ap);
	if (n < 0) {
		b->oom = 1;
		return;
	}
	sb_reserve(b, (size_t)n);
	if (b->oom)
		return;
	va_start(ap, fmt);
	vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
	va_end(ap);
	b->len += (size_t)n;
}

static void sb_puts(sbuf *b, const char *s)
{
	size_t n = strlen(s);
	sb_reserve(b, n);
	if (b->oom)
		return;
	memcpy(b->s + b->len, s, n + 1);
	b->len += n;
}

/* A gnuplot single-quoted string: ' doubles, no other escapes; control
 * characters (a newline would end the command) become blanks. */
static void sb_quote(sbuf *b, const char *s)
{
	sb_puts(b, "'");
	for (; *s; s++) {
		char c[3] = { *s, 0, 0 };
		if (*s == '\'')
			c[1] = '\'';
		else if ((unsigned char)*s < 0x20 || *s == 0x7f)
			c[0] = ' ';
		sb_puts(b, c);
	}
	sb_puts(b, "'");
}

static void sb_num(sbuf *b, double v)
{
	if (isfinite(v))
		sb_printf(b, " %.10g", v);
	else
		sb_puts(b, " NaN");
}

static void sb_free(sbuf *b)
{
	free(b->s);
	b->s = NULL;
	b->len = b->cap = 0;
}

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

const char *plot_kind_name(plot_kind k)
{
	if ((int)k < 0 || k >= PLOT_KIND_COUNT)
		return "?";
	return kind_names[k];
}

int plot_kind_parse(const char *name, plot_kind *out)
{
	int i;
	for (i = 0; i < PLOT_KIND_COUNT; i++) {
		if (strcmp(name, kind_names[i]) == 0) {
			*out = (plot_kind)i;
			return 0;
		}
	}
	return -1;
}

int plot_kind_needs_run(plot_kind k)
{
	return k != PLOT_TIRE && k != PLOT_BRAKE;
}

/* ------------------------------------------------------------------ */
/* Terminals.                                                           */

typedef enum { TC_NONE, TC_DUMB, TC_PIXEL, TC_WINDOW, TC_OTHER } term_class;

typedef struct {
	term_class cls;
	char spec[512];     /* what follows "set terminal"; empty for TC_NONE */
	int w, h;           /* the size in use (defaults filled in)          */
	int to_file;        /* 1: "set output" of out_path                   */
} term_choice;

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
/* Script pieces.                                                       */

typedef struct {
	const plot_request *rq;
	const term_choice *tc;
	sbuf *b;
	char *err;
	size_t errlen;
} ctx;

/* Axis label of the y (right = 0) or y2 (right = 1) axis.  The dumb
 * terminal drops rotated text, so there the label is written horizontally
 * above the corner of the graph. */
static void ylabel(ctx *c, const char *text, int right)
{
	if (c->tc->cls == TC_DUMB) {
		sb_printf(c->b, "set label %d ", right ? 102 : 101);
		sb_quote(c->b, text);
		sb_printf(c->b, " at graph %d, graph 1 %s offset 0,1 front\n",
		          right, right ? "right" : "left");
	} else {
		sb_puts(c->b, right ? "set y2label " : "set ylabel ");
		sb_quote(c->b, text);
		sb_puts(c->b, "\n");
	}
}

static void unset_ylabels(ctx *c)
{
	if (c->tc->cls == TC_DUMB)
		sb_puts(c->b, "unset label 101\nunset label 102\n");
	else
		sb_puts(c->b, "unset ylabel\nunset y2label\n");
}

/* Key placement inside the graph.  The dumb terminal draws curves over the
 * key text, so there the key is opaque. */
static void key_inside(ctx *c, const char *where)
{
	sb_printf(c->b, "set key %s%s\n", where, c->tc->cls == TC_DUMB ? " opaque" : "");
}

/* Title of a plot or panel.  In the dumb terminal it moves up a row, so
 * that the y axis labels fit below it (see ylabel). */
static void panel_title(ctx *c, const char *text)
{
	sb_puts(c->b, "set title ");
	sb_quote(c->b, text);
	sb_puts(c->b, c->tc->cls == TC_DUMB ? " offset 0,1\n" : "\n");
}

/* Title of one series: the source label alone when a kind draws one series
 * per source, "label: what" when several sources are overlaid, "what" for
 * a single source. */
static void series_title(ctx *c, int k, const char *what)
{
	char t[512];
	const char *label = c->rq->src[k].label;
	if (!what)
		snprintf(t, sizeof t, "%s", label);
	else if (c->rq->nsrc > 1)
		snprintf(t, sizeof t, "%s: %s", label, what);
	else
		snprintf(t, sizeof t, "%s", what);
	sb_puts(c->b, " title ");
	sb_quote(c->b, t);
}

static void main_title(ctx *c, const char *title, int multiplot, const char *layout)
{
	char t[512];
	if (c->rq->nsrc == 1)
		snprintf(t, sizeof t, "%s: %s", title, c->rq->src[0].label);
	else
		snprintf(t, sizeof t, "%s", title);
	if (multiplot) {
		sb_printf(c->b, "set multiplot layout %s title ", layout);
		sb_quote(c->b, t);
		sb_puts(c->b, "\n");
	} else {
		panel_title(c, t);
	}
}

/* The ends exactly as given (shortest round trip): "%.10g" printed
 * --yrange 1:1.000000000000001 as [1:1], an empty range gnuplot refused. */
static void range_cmd(sbuf *b, const char *axis, double lo, double hi)
{
	char num[NUMFMT_BUFSZ];

	sb_printf(b, "set %srange [", axis);
	if (isfinite(lo)) {
		numfmt_shortest(num, lo);
		sb_puts(b, num);
	} else
		sb_puts(b, "*");
	sb_puts(b, ":");
	if (isfinite(hi)) {
		numfmt_shortest(num, hi);
		sb_puts(b, num);
	} else
		sb_puts(b, "*");
	sb_puts(b, "]\n");
}

/* The user's --xrange / --yrange, after the kind's own. */
static void user_xrange(ctx *c)
{
	if (isfinite(c->rq->xmin) || isfinite(c->rq->xmax))
		range_cmd(c->b, "x", c->rq->xmin, c->rq->xmax);
}

static void user_yrange(ctx *c)
{
	if (isfinite(c->rq->ymin) || isfinite(c->rq->ymax))
		range_cmd(c->b, "y", c->rq->ymin, c->rq->ymax);
}

/* Look up required columns of source k; PLOT_USAGE with a message. */
static int need_cols(ctx *c, int k, const char *const *names, int n, int *idx)
{
	const runtable *t = c->rq->src[k].table;
	int i;
	if (!t) {
		snprintf(c->err, c->errlen, "%s: --kind %s needs a run (a preset or --from)",
		         c->rq->src[k].label, plot_kind_name(c->rq->kind));
		return PLOT_USAGE;
	}
	for (i = 0; i < n; i++) {
		idx[i] = runtable_col(t, names[i]);
		if (idx[i] < 0) {
			snprintf(c->err, c->errlen, "%s: no column '%s' (needed by --kind %s)",
			         c->rq->src[k].label, names[i], plot_kind_name(c->rq->kind));
			return PLOT_USAGE;
		}
	}
	if (runtable_rows(t) == 0) {
		snprintf(c->err, c->errlen, "%s: the run has no rows", c->rq->src[k].label);
		return PLOT_USAGE;
	}
	return 0;
}

/* Row of the brake onset: the first with pedal_N > 0; -1 if none. */
static long onset_row(const runtable *t)
{
	int cp = runtable_col(t, "pedal_N");
	size_t i, n = runtable_rows(t);
	if (cp < 0)
		return -1;
	for (i = 0; i < n; i++)
		if (runtable_get(t, i, cp) > 0.0)
			return (long)i;
	return -1;
}

/* Number of rows where both columns are finite. */
static size_t finite_pairs(const runtable *t, int cx, int cy)
{
	size_t i, n = runtable_rows(t), m = 0;
	for (i = 0; i < n; i++)
		if (isfinite(runtable_get(t, i, cx)) && isfinite(runtable_get(t, i, cy)))
			m++;
	return m;
}

/* Largest finite value of a column, -INFINITY if none. */
static double max_of(const runtable *t, int col)
{
	size_t i, n = runtable_rows(t);
	double m = -INFINITY;
	for (i = 0; i < n; i++) {
		double v = runtable_get(t, i, col);
		if (isfinite(v) && v > m)
			m = v;
	}
	return m;
}

static void widen(double *lo, double *hi, double v)
{
	if (isfinite(v)) {
		if (v < *lo)
			*lo = v;
		if (v > *hi)
			*hi = v;
	}
}

static const char *colour_of(int k)
{
	return src_colour[k % NSRC_COLOUR];
}

/* A light tint of the source's colour (secondary series of a run). */
static const char *light_of(int k)
{
	static const char *const light[] = {
		"#8fbbd9", "#eb9394", "#95d095", "#c9b3de", "#ffbf87", "#8bdee7",
		"#c5aaa5", "#f1bbe3"
	};
	return light[k % (int)(sizeof light / sizeof light[0])];
}

static int dash_of(int k)
{
	return 1 + k % 5;
}

/* A plot command built from clauses: "plot A, \\\n  B, ...". */
typedef struct {
	sbuf *b;
	int n;
} plotcmd;

static void pc_begin(plotcmd *pc, sbuf *b)
{
	pc->b = b;
	pc->n = 0;
}

static void pc_next(plotcmd *pc)
{
	sb_puts(pc->b, pc->n == 0 ? "plot " : ", \\\n     ");
	pc->n++;
}

static void pc_end(plotcmd *pc)
{
	/* A panel without any series still draws its axes. */
	if (pc->n == 0)
		sb_puts(pc->b, "plot [0:1] [0:1] NaN notitle");
	sb_puts(pc->b, "\n");
}

/* ------------------------------------------------------------------ */
/* phase: yaw acceleration against yaw rate (doc/model.md 9.4).             */

/* Title of the onset marker of source k: named for one source; with
 * several the plot title says what the dots are. */
static void onset_title(ctx *c, int k)
{
	if (c->rq->nsrc == 1)
		series_title(c, k, "brake onset");
	else
		sb_puts(c->b, " notitle");
}

static int kind_phase(ctx *c)
{
	static const char *const cols[] = { "r_radps", "rdot_radps2" };
	plotcmd pc;
	int k, idx[2], rc, grey_titled = 0;

	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		size_t i, n;
		long on;
		if ((rc = need_cols(c, k, cols, 2, idx)))
			return rc;
		n = runtable_rows(t);
		on = onset_row(t);
		/* Column 2 holds dr/dt up to the onset, column 3 from it on (the
		 * whole run when the brakes were not applied yet). */
		sb_printf(c->b, "$S%d_phase << EOD\n# r_radps rdot_radps2(before onset) "
		          "rdot_radps2(from onset)\n", k + 1);
		for (i = 0; i < n; i++) {
			double rd = runtable_get(t, i, idx[1]);
			int pre = on >= 0 && (long)i <= on;
			int brk = on < 0 || (long)i >= on;
			sb_num(c->b, runtable_get(t, i, idx[0]));
			sb_num(c->b, pre ? rd : NAN);
			sb_num(c->b, brk ? rd : NAN);
			sb_puts(c->b, "\n");
		}
		sb_puts(c->b, "EOD\n");
		if (on >= 0) {
			sb_printf(c->b, "$S%d_onset << EOD\n", k + 1);
			sb_num(c->b, runtable_get(t, (size_t)on, idx[0]));
			sb_num(c->b, runtable_get(t, (size_t)on, idx[1]));
			sb_puts(c->b, "\nEOD\n");
		}
	}
	main_title(c, c->rq->nsrc > 1
	           ? "Phase plane: yaw acceleration against yaw rate (dots: brake onset)"
	           : "Phase plane: yaw acceleration against yaw rate", 0, NULL);
	sb_puts(c->b, "set xlabel 'yaw rate r (rad/s)'\n");
	ylabel(c, "yaw acceleration dr/dt (rad/s^2)", 0);
	sb_puts(c->b, "set grid\nset xzeroaxis lt -1\n");
	key_inside(c, "top right");
	user_xrange(c);
	user_yrange(c);
	pc_begin(&pc, c->b);
	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		long on;
		need_cols(c, k, cols, 2, idx);
		if (finite_pairs(t, idx[0], idx[1]) == 0)
			continue;
		on = onset_row(t);
		if (on >= 0) {
			pc_next(&pc);
			sb_printf(c->b, "$S%d_phase using 1:2 with lines lw 1 lc rgb '#aaaaaa'", k + 1);
			if (!grey_titled)
				sb_puts(c->b, " title 'before brake onset'");
			else
				sb_puts(c->b, " notitle");
			grey_titled = 1;
		}
		pc_next(&pc);
		sb_printf(c->b, "$S%d_phase using 1:3 with lines lw 1.5 lc rgb '%s'",
		          k + 1, colour_of(k));
		series_title(c, k, NULL);
		if (on >= 0 && isfinite(runtable_get(t, (size_t)on, idx[1]))) {
			pc_next(&pc);
			sb_printf(c->b, "$S%d_onset using 1:2 with points pt 7 ps 1.5 lc rgb '%s'",
			          k + 1, colour_of(k));
			onset_title(c, k);
		}
	}
	pc_end(&pc);
	return 0;
}

/* ------------------------------------------------------------------ */
/* rootlocus: eigenvalues in the complex plane, coloured by time.       */

/* The colour of source k at the fraction f (0 early .. 1 late) of the
 * time range, as gnuplot's 0xRRGGBB: from a light tint of the source's
 * colour (70 % white) to a dark one (35 % black). */
static long run_shade(int k, double f)
{
	unsigned r, g, b;
	long out = 0;
	int i;

	if (sscanf(colour_of(k), "#%2x%2x%2x", &r, &g, &b) != 3)
		r = g = b = 0;
	f = isfinite(f) ? fmax(0.0, fmin(1.0, f)) : 1.0;
	unsigned ch[3] = { r, g, b };
	for (i = 0; i < 3; i++) {
		double light = ch[i] + 0.7 * (255.0 - ch[i]), dark = 0.65 * ch[i];
		long v = lround(light + f * (dark - light));
		out = out * 256 + (v < 0 ? 0 : v > 255 ? 255 : v);
	}
	return out;
}

static int kind_rootlocus(ctx *c)
{
	static const char *const cols[] = {
		"t_s", "eig1_re", "eig1_im", "eig2_re", "eig2_im", "eig3_re", "eig3_im"
	};
	plotcmd pc;
	int k, j, idx[7], rc;
	double tmin = INFINITY, tmax = -INFINITY;
	double remin = INFINITY, remax = -INFINITY, immax = 0.0;
	double xlo, xhi, yhi;
	size_t npts_total = 0;

	/* Overlaid runs: each in its own palette (its colour, light early to
	 * dark late) and marker; the time range is needed before the data. */
	int multi = c->rq->nsrc > 1;
	double t_lo = INFINITY, t_hi = -INFINITY;
	for (k = 0; multi && k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		size_t i;
		if ((rc = need_cols(c, k, cols, 7, idx)))
			return rc;
		for (i = 0; i < runtable_rows(t); i++)
			widen(&t_lo, &t_hi, runtable_get(t, i, idx[0]));
	}
	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		int cvx, cvy;
		size_t i, n;
		if ((rc = need_cols(c, k, cols, 7, idx)))
			return rc;
		cvx = runtable_col(t, "vx_mps");
		cvy = runtable_col(t, "vy_mps");
		n = runtable_rows(t);
		sb_printf(c->b, "$S%d_eig << EOD\n# t_s re im (eigenvalues 1..3 of each row)\n",
		          k + 1);
		for (i = 0; i < n; i++) {
			double ts = runtable_get(t, i, idx[0]);
			double V = NAN;
			if (cvx >= 0 && cvy >= 0)
				V = hypot(runtable_get(t, i, cvx), runtable_get(t, i, cvy));
			for (j = 0; j < 3; j++) {
				double re = runtable_get(t, i, idx[1 + 2 * j]);
				double im = runtable_get(t, i, idx[2 + 2 * j]);
				if (!isfinite(ts) || !isfinite(re) || !isfinite(im))
					continue;
				sb_num(c->b, ts);
				sb_num(c->b, re);
				sb_num(c->b, im);
				if (multi)
					sb_printf(c->b, " %ld", run_shade(k, t_hi > t_lo
					          ? (ts - t_lo) / (t_hi - t_lo) : 1.0));
				sb_puts(c->b, "\n");
				npts_total++;
				if (ts < tmin)
					tmin = ts;
				if (ts > tmax)
					tmax = ts;
				/* The window follows the data while the car still
				 * moves (V >= 2 m/s): below that the eigenvalues
				 * grow like 1/V (doc/model.md 12.4). */
				if (!(V < 2.0)) {
					if (re < remin)
						remin = re;
					if (re > remax)
						remax = re;
					if (fabs(im) > immax)
						immax = fabs(im);
				}
			}
		}
		sb_puts(c->b, "EOD\n");
	}
	/* Thesis Fig. 3-10: Re -45..5, Im -5..5, widened to the data. */
	xlo = -45.0;
	xhi = 5.0;
	yhi = 5.0;
	if (isfinite(remin) && remin < xlo)
		xlo = 5.0 * floor(remin / 5.0);
	if (isfinite(remax) && remax > xhi)
		xhi = 5.0 * ceil(remax / 5.0);
	if (immax > yhi)
		yhi = ceil(immax);
	if (isfinite(c->rq->xmin))
		xlo = c->rq->xmin;
	if (isfinite(c->rq->xmax))
		xhi = c->rq->xmax;
	/* zeta = 0.5: Im = +/- tan(60 deg) |Re| for Re < 0. */
	{
		double xe = xlo < 0.0 ? xlo : -1.0;
		double ye = tan(60.0 * M_PI / 180.0) * fabs(xe);
		sb_printf(c->b, "$zeta << EOD\n0 0\n%.10g %.10g\n\n\n0 0\n%.10g %.10g\nEOD\n",
		          xe, ye, xe, -ye);
	}
	main_title(c, multi ? "Root locus of the body Jacobian (eigenvalues over the runs)"
	                    : "Root locus of the body Jacobian (eigenvalues over the run)", 0, NULL);
	sb_puts(c->b, "set xlabel 'Re lambda (1/s)'\n");
	ylabel(c, "Im lambda (1/s)", 0);
	sb_puts(c->b, "set grid\nset xzeroaxis lt -1\nset yzeroaxis lt -1\n");
	sb_puts(c->b, "set key top left opaque\n");
	range_cmd(c->b, "x", xlo, xhi);
	range_cmd(c->b, "y", -yhi, yhi);
	user_yrange(c);
	if (npts_total > 0 && multi) {
		sb_puts(c->b, "unset colorbox\n");
	} else if (npts_total > 0) {
		if (!(tmax > tmin))
			tmax = tmin + 1.0;
		sb_puts(c->b, "set palette rgbformulae 33,13,10\n");
		range_cmd(c->b, "cb", tmin, tmax);
		sb_puts(c->b, "set cblabel 'time t (s)'\n");
	}
	pc_begin(&pc, c->b);
	pc_next(&pc);
	sb_puts(c->b, "$zeta using 1:2 with lines dt 2 lw 1.5 lc rgb '#555555' "
	        "title 'damping ratio 0.5'");
	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		size_t n1 = 0;
		need_cols(c, k, cols, 7, idx);
		for (j = 0; j < 3; j++)
			n1 += finite_pairs(t, idx[1 + 2 * j], idx[2 + 2 * j]);
		if (n1 == 0)
			continue;
		pc_next(&pc);
		if (multi) {
			char what[300];
			sb_printf(c->b, "$S%d_eig using 2:3:4 with points pt %d ps 0.7 lc rgb variable "
			          "notitle", k + 1, src_point[k % 8]);
			/* The key: the run's marker in its palette's middle shade. */
			pc_next(&pc);
			sb_printf(c->b, "keyentry with points pt %d ps 1.2 lc rgb '#%06lx' title ",
			          src_point[k % 8], run_shade(k, 0.5));
			snprintf(what, sizeof what, "%s (light: early, dark: late)",
			         c->rq->src[k].label);
			sb_quote(c->b, what);
			continue;
		}
		sb_printf(c->b, "$S%d_eig using 2:3:1 with points pt %d ps 0.7 lc palette",
		          k + 1, src_point[k % 8]);
		series_title(c, k, NULL);
	}
	pc_end(&pc);
	return 0;
}

/* ------------------------------------------------------------------ */
/* time: stacked time histories.                                        */

/* A round tic step (1, 2 or 5 times a power of ten) giving about n
 * intervals over range; 0 when range is not positive. */
static double nice_step(double range, int n)
{
	double raw, mag, f;
	if (!(range > 0.0) || !isfinite(range))
		return 0.0;
	raw = range / n;
	mag = pow(10.0, floor(log10(raw)));
	f = raw / mag;
	return (f <= 1.0 ? 1.0 : f <= 2.0 ? 2.0 : f <= 5.0 ? 5.0 : 10.0) * mag;
}

static double rw_of(const plot_source *s)
{
	absim_params d;

	if (s->params)
		return s->params->vehicle.rw_m;
	params_default(&d);     /* a --from run without a preset: the default car */
	return d.vehicle.rw_m;
}

/* kind time: five panels over a shared time axis.  The data block has t,
 * then the columns of these series in order (a wheel series is four
 * columns, FL FR RL RR); a panel draws its series, in order. */
typedef enum { TS_RAW, TS_HYPOT, TS_RW, TS_MPA } time_conv;

typedef struct {
	int panel;
	const char *col, *suf;  /* the CSV column: col, or col + wheel + suf   */
	int wheels;             /* 1: one series per wheel                      */
	const char *col2;       /* TS_HYPOT: hypot(col, col2)                   */
	time_conv conv;         /* TS_RW: times the wheel radius; TS_MPA: /1e6  */
	const char *title;      /* a wheel series adds " FL" ...                */
	const char *lw;         /* line width clause, or ""                     */
	const char *colour;     /* NULL: the wheel's; "": the source's          */
	const char *head;       /* the block's comment line names the column(s) */
} time_series;

static const time_series time_tab[] = {
	{ 0, "vx_mps", "", 0, "vy_mps", TS_HYPOT, "V (car)", " lw 2", "#000000", "V_mps" },
	{ 0, "omega_", "_radps", 1, NULL, TS_RW, "rw omega", "", NULL, "rw*omega_fl..rr_mps" },
	{ 1, "slip_", "", 1, NULL, TS_RAW, "slip", "", NULL, "slip_fl..rr" },
	{ 2, "r_radps", "", 0, NULL, TS_RAW, "r", " lw 1.5", "", "r_radps" },
	{ 3, "ax_mps2", "", 0, NULL, TS_RAW, "ax", "", "#d62728", "ax_mps2" },
	{ 3, "ay_mps2", "", 0, NULL, TS_RAW, "ay", "", "#1f77b4", "ay_mps2" },
	{ 4, "p_", "_Pa", 1, NULL, TS_MPA, "p", "", NULL, "p_fl..rr_MPa" },
};
#define TIME_NSERIES ((int)(sizeof time_tab / sizeof time_tab[0]))
#define TIME_NPANELS 5
#define TIME_MAXCOLS (1 + 4 * TIME_NSERIES)     /* data columns at most */

static const char *const time_ylabel[TIME_NPANELS] = {
	"speed (m/s)", "slip (-)", "yaw rate (rad/s)", "accel. (m/s^2)", "pressure (MPa)"
};

/* The time plot's input columns and, per data column after t, where its
 * inputs are among them: t_s, then the body columns of the series, then
 * the wheel columns (the order need_cols reports a missing one in). */
typedef struct {
	const char *cols[TIME_MAXCOLS + TIME_NSERIES];
	char names[TIME_MAXCOLS][32];
	int ncols, ndata;
	int in[TIME_MAXCOLS], in2[TIME_MAXCOLS], series[TIME_MAXCOLS];
} time_layout;

static void time_layout_init(time_layout *L)
{
	int s, w, j, nn = 0;

	L->cols[0] = "t_s";
	L->ncols = 1;
	for (s = 0; s < TIME_NSERIES; s++) {
		if (time_tab[s].wheels)
			continue;
		L->cols[L->ncols++] = time_tab[s].col;
		if (time_tab[s].col2)
			L->cols[L->ncols++] = time_tab[s].col2;
	}
	for (s = 0; s < TIME_NSERIES; s++) {
		if (!time_tab[s].wheels)
			continue;
		for (w = 0; w < 4; w++) {
			snprintf(L->names[nn], sizeof L->names[nn], "%s%s%s", time_tab[s].col,
			         absim_wheel_lc(w), time_tab[s].suf);
			L->cols[L->ncols++] = L->names[nn++];
		}
	}
	/* the data columns, in the series' order */
	L->ndata = 0;
	for (s = 0; s < TIME_NSERIES; s++) {
		for (w = 0; w < (time_tab[s].wheels ? 4 : 1); w++) {
			char name[32];
			int jj = L->ndata++;
			if (time_tab[s].wheels)
				snprintf(name, sizeof name, "%s%s%s", time_tab[s].col,
				         absim_wheel_lc(w), time_tab[s].suf);
			else
				snprintf(name, sizeof name, "%s", time_tab[s].col);
			L->series[jj] = s;
			L->in[jj] = L->in2[jj] = -1;
			for (j = 0; j < L->ncols; j++) {
				if (strcmp(L->cols[j], name) == 0)
					L->in[jj] = j;
				if (time_tab[s].col2 && strcmp(L->cols[j], time_tab[s].col2) == 0)
					L->in2[jj] = j;
			}
		}
	}
}

/* Data column jj of row i of a table whose inputs are idx. */
static double time_value(const time_layout *L, const runtable *t, size_t i,
                         const int *idx, int jj, double rw)
{
	double v = runtable_get(t, i, idx[L->in[jj]]);

	switch (time_tab[L->series[jj]].conv) {
	case TS_HYPOT: return hypot(v, runtable_get(t, i, idx[L->in2[jj]]));
	case TS_RW: return rw * v;
	case TS_MPA: return v / 1e6;
	default: return v;
	}
}

/* The data block of source k; widens each panel's range. */
static int time_block(ctx *c, const time_layout *L, int k, double *lo, double *hi)
{
	const runtable *t = c->rq->src[k].table;
	double rw = rw_of(&c->rq->src[k]);
	int idx[TIME_MAXCOLS + TIME_NSERIES], rc, s, jj;
	size_t i, n;

	if ((rc = need_cols(c, k, L->cols, L->ncols, idx)))
		return rc;
	n = runtable_rows(t);
	sb_printf(c->b, "$S%d_time << EOD\n# t_s", k + 1);
	for (s = 0; s < TIME_NSERIES; s++)
		sb_printf(c->b, " %s", time_tab[s].head);
	sb_printf(c->b, " (rw = %.6g m)\n", rw);
	for (i = 0; i < n; i++) {
		sb_num(c->b, runtable_get(t, i, idx[0]));
		for (jj = 0; jj < L->ndata; jj++) {
			double v = time_value(L, t, i, idx, jj, rw);
			int panel = time_tab[L->series[jj]].panel;
			sb_num(c->b, v);
			widen(&lo[panel], &hi[panel], v);
		}
		sb_puts(c->b, "\n");
	}
	sb_puts(c->b, "EOD\n");
	return 0;
}

/* The series of panel for source k into the plot command.  One source:
 * wheels in their colours, each series titled.  Several: every series of a
 * source in the source's colour (the runs are told apart by colour, the
 * wheels and ax / ay by the dash), untitled: time_panel_keys draws one
 * legend per panel, outside it. */
static void time_panel_series(ctx *c, plotcmd *pc, int panel, int k)
{
	int s, w, col = 2;      /* data column 1 is t */
	int multi = c->rq->nsrc > 1, nth = 0;

	for (s = 0; s < TIME_NSERIES; s++) {
		const time_series *ts = &time_tab[s];
		int nw = ts->wheels ? 4 : 1;

		if (ts->panel != panel) {
			col += nw;
			continue;
		}
		for (w = 0; w < nw; w++, col++) {
			const char *colour = !ts->colour ? wheel_colour[w]
			                     : ts->colour[0] ? ts->colour : colour_of(k);
			char what[64];
			pc_next(pc);
			if (multi) {
				/* V (car) thick; the wheels dashed by wheel; ax solid, ay dashed */
				int dt = ts->wheels ? 1 + w : 1 + nth;
				/* lt: the dumb terminal draws a run with one character */
				sb_printf(c->b, "$S%d_time using 1:%d with lines lt %d lw %s dt %d "
				          "lc rgb '%s' notitle", k + 1, col, 1 + k,
				          ts->col2 ? "2.5" : "1", dt, colour_of(k));
				if (!ts->wheels)
					nth++;
				continue;
			}
			sb_printf(c->b, "$S%d_time using 1:%d with lines%s dt %d lc rgb '%s'",
			          k + 1, col, ts->lw, dash_of(k), colour);
			if (ts->wheels)
				snprintf(what, sizeof what, "%s %s", ts->title, absim_wheel_uc(w));
			else
				snprintf(what, sizeof what, "%s", ts->title);
			series_title(c, k, what);
		}
	}
}

/* One legend entry without data (gnuplot 5.2.6's keyentry). */
static void key_entry(ctx *c, plotcmd *pc, int lt, const char *lw, int dt,
                      const char *colour, const char *title)
{
	pc_next(pc);
	sb_printf(c->b, "keyentry with lines lt %d lw %s dt %d lc rgb '%s' title ", lt, lw, dt,
	          colour);
	sb_quote(c->b, title);
}

/* The legend of a panel of an overlaid time plot (outside the panels, in
 * the right fifth of the page): the runs' colours on the first panel, the
 * dashes of the wheels on the slip panel, of ax and ay on theirs. */
static void time_panel_keys(ctx *c, plotcmd *pc, int panel)
{
	int k, w;

	if (c->rq->nsrc < 2)
		return;
	/* the runs' line types (1, 2, ...) for the runs; the others share one */
	int lt = c->rq->nsrc + 1;
	if (panel == 0) {
		for (k = 0; k < c->rq->nsrc; k++)
			key_entry(c, pc, 1 + k, "2.5", 1, colour_of(k), c->rq->src[k].label);
		key_entry(c, pc, lt, "2.5", 1, "#000000", "thick: V (car)");
		key_entry(c, pc, lt, "1", 1, "#000000", "thin: rw omega");
	} else if (panel == 1) {
		for (w = 0; w < 4; w++)
			key_entry(c, pc, lt, "1", 1 + w, "#000000", absim_wheel_uc(w));
	} else if (panel == 3) {
		key_entry(c, pc, lt, "1", 1, "#000000", "ax");
		key_entry(c, pc, lt, "1", 2, "#000000", "ay");
	} else if (panel == 4) {
		key_entry(c, pc, lt, "1", 1, "#000000", "dashes: wheels");
	}
}

static int kind_time(ctx *c)
{
	time_layout L;
	plotcmd pc;
	int k, rc, panel;
	double lo[TIME_NPANELS], hi[TIME_NPANELS];

	for (panel = 0; panel < TIME_NPANELS; panel++) {
		lo[panel] = INFINITY;
		hi[panel] = -INFINITY;
	}
	time_layout_init(&L);
	for (k = 0; k < c->rq->nsrc; k++)
		if ((rc = time_block(c, &L, k, lo, hi)))
			return rc;
	/* Shared time axis: tic labels on the bottom panel only; the keys sit
	 * in the right fifth of the page. */
	main_title(c, "Time histories", 1,
	           c->tc->cls == TC_DUMB ? "5,1 margins 0.1,0.78,0.08,0.93 spacing 0,0.06"
	                                 : "5,1 margins 0.1,0.78,0.08,0.93 spacing 0,0.025");
	sb_puts(c->b, "set grid\nset key outside right top vertical samplen 2\n");
	user_xrange(c);
	for (panel = 0; panel < TIME_NPANELS; panel++) {
		double step = nice_step(hi[panel] - lo[panel], 4);
		unset_ylabels(c);
		if (panel == TIME_NPANELS - 1)
			sb_puts(c->b, "set xlabel 'time t (s)'\nset format x '%g'\n");
		else
			sb_puts(c->b, "unset xlabel\nset format x ''\n");
		if (step > 0.0)
			sb_printf(c->b, "set ytics %.10g\n", step);
		else
			sb_puts(c->b, "set ytics autofreq\n");
		ylabel(c, time_ylabel[panel], 0);
		if (panel == 1)
			user_yrange(c);
		else if (panel == 2)
			sb_puts(c->b, "set autoscale y\n");
		pc_begin(&pc, c->b);
		time_panel_keys(c, &pc, panel);
		for (k = 0; k < c->rq->nsrc; k++)
			time_panel_series(c, &pc, panel, k);
		pc_end(&pc);
	}
	sb_puts(c->b, "unset multiplot\n");
	return 0;
}

/* ------------------------------------------------------------------ */
/* slip: per-wheel slip, ABS phase and threshold.                       */

/* The line type of series j (0 slip, 1 threshold, 2 phase) of source k:
 * the dumb terminal draws each line type with its own character, and the
 * legend (keyentry) shows the same one. */
static int slip_lt(int k, int j)
{
	return 1 + 3 * k + j;
}

/* The height of the slip plot's legend (a fraction of the page): its
 * entries laid out in as many columns as fit across the page, a row each
 * (the dumb terminal's rows are characters, long labels of two runs take
 * several). */
static double slip_legend_height(ctx *c, const char *const *cols, int *idx)
{
	size_t maxlen = 0;
	int k, w, nent = 0, fit, rows;
	double h;

	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		double ph = 0.0;
		need_cols(c, k, cols, 11, idx);
		for (w = 0; w < 4; w++)
			ph = fmax(ph, max_of(t, idx[5 + w]));
		nent += 1 + (finite_pairs(t, idx[0], idx[9]) + finite_pairs(t, idx[0], idx[10]) > 0) +
		        (ph > 0.0);
		/* "label: ABS phase (right axis)" is the longest entry */
		maxlen = fmax(maxlen, strlen(c->rq->src[k].label) + (c->rq->nsrc > 1 ? 24 : 22));
	}
	if (c->tc->cls == TC_DUMB) {
		fit = (int)((c->tc->w - 4) / (maxlen + 8));
		fit = fit < 1 ? 1 : fit;
		rows = (nent + fit - 1) / fit;
		h = (rows + 1.0) / c->tc->h;
	} else {
		fit = (int)((c->tc->w - 40) / (6.5 * maxlen + 60));
		fit = fit < 1 ? 1 : fit;
		rows = (nent + fit - 1) / fit;
		h = (16.0 * rows + 14.0) / c->tc->h;
	}
	return fmax(0.06, fmin(0.35, h));
}

static int kind_slip(ctx *c)
{
	const char *cols[11];
	char names[8][24];
	plotcmd pc;
	int k, w, idx[11], rc;
	double legend;

	cols[0] = "t_s";
	for (w = 0; w < 4; w++) {
		snprintf(names[w], sizeof names[w], "slip_%s", absim_wheel_lc(w));
		snprintf(names[4 + w], sizeof names[4 + w], "phase_%s", absim_wheel_lc(w));
		cols[1 + w] = names[w];
		cols[5 + w] = names[4 + w];
	}
	cols[9] = "slip_thr_front";
	cols[10] = "slip_thr_rear";
	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		size_t i, n;
		if ((rc = need_cols(c, k, cols, 11, idx)))
			return rc;
		n = runtable_rows(t);
		sb_printf(c->b, "$S%d_slip << EOD\n# t_s slip_fl..rr phase_fl..rr "
		          "slip_thr_front slip_thr_rear\n", k + 1);
		for (i = 0; i < n; i++) {
			int j;
			for (j = 0; j < 11; j++)
				sb_num(c->b, runtable_get(t, i, idx[j]));
			sb_puts(c->b, "\n");
		}
		sb_puts(c->b, "EOD\n");
	}
	/* The ABS band: slip 0 .. 0.3 (the thresholds sit at 0.02 .. 0.1),
	 * not the 0 .. 1 of a lock, which would squeeze the cycle into the
	 * bottom tenth; a locked wheel leaves through the top (--yrange
	 * changes it).  The phases (right axis) live in the upper half, above
	 * the band's slips.  The panels are placed by hand, so that one legend
	 * for all four can span the page below them. */
	{
		char t[512];
		if (c->rq->nsrc == 1)
			snprintf(t, sizeof t, "Wheel slips in the ABS band, ABS phases and slip "
			         "thresholds: %s", c->rq->src[0].label);
		else
			snprintf(t, sizeof t, "Wheel slips in the ABS band, ABS phases and slip "
			         "thresholds");
		sb_puts(c->b, "set multiplot title ");
		sb_quote(c->b, t);
		sb_puts(c->b, "\n");
	}
	sb_puts(c->b, "set grid\nset y2range [-6:5.5]\n"
	        "set y2tics 0,1,5 nomirror\nset ytics nomirror\nunset key\n");
	legend = slip_legend_height(c, cols, idx);
	if (isfinite(c->rq->ymin) || isfinite(c->rq->ymax))
		user_yrange(c);
	else
		range_cmd(c->b, "y", 0.0, 0.3);
	user_xrange(c);
	for (w = 0; w < 4; w++) {
		static const double x0[2] = { 0.09, 0.57 }, x1[2] = { 0.45, 0.93 };
		double hrow = 0.5 * (0.88 - (legend + 0.11) - 0.11);
		double y0[2] = { legend + 0.22 + hrow, legend + 0.11 };
		double y1[2] = { 0.88, legend + 0.11 + hrow };
		int col = w % 2, row = w / 2;
		sb_printf(c->b, "set lmargin at screen %.3f\nset rmargin at screen %.3f\n"
		          "set bmargin at screen %.3f\nset tmargin at screen %.3f\n",
		          x0[col], x1[col], y0[row], y1[row]);
		unset_ylabels(c);
		panel_title(c, absim_wheel_uc(w));
		if (col == 0)
			ylabel(c, "slip ratio (-)", 0);
		sb_puts(c->b, row == 0 ? "unset xlabel\n" : "set xlabel 'time t (s)'\n");
		pc_begin(&pc, c->b);
		for (k = 0; k < c->rq->nsrc; k++) {
			const runtable *t = c->rq->src[k].table;
			int thr_col = w < 2 ? 9 : 10;
			need_cols(c, k, cols, 11, idx);
			if (finite_pairs(t, idx[0], idx[1 + w]) > 0) {
				pc_next(&pc);
				sb_printf(c->b, "$S%d_slip using 1:%d with lines lt %d lw 1.2 lc rgb '%s'",
				          k + 1, 2 + w, slip_lt(k, 0), colour_of(k));
				series_title(c, k, "slip");
			}
			if (finite_pairs(t, idx[0], idx[thr_col]) > 0) {
				pc_next(&pc);
				sb_printf(c->b, "$S%d_slip using 1:%d with lines lt %d lw 1 dt 2 "
				          "lc rgb '%s'", k + 1, thr_col + 1, slip_lt(k, 1), colour_of(k));
				series_title(c, k, "slip threshold");
			}
			/* Phase 0 everywhere (ABS off) is not drawn. */
			if (max_of(t, idx[5 + w]) > 0.0) {
				pc_next(&pc);
				sb_printf(c->b, "$S%d_slip using 1:%d axes x1y2 with steps lt %d lw 0.7 "
				          "lc rgb '%s'", k + 1, 6 + w, slip_lt(k, 2),
				          c->rq->nsrc > 1 ? light_of(k) : "#888888");
				series_title(c, k, "ABS phase (right axis)");
			}
		}
		pc_end(&pc);
	}
	/* The legend: a plot of nothing across the bottom of the page. */
	sb_printf(c->b, "set lmargin at screen 0.02\nset rmargin at screen 0.98\n"
	        "set bmargin at screen 0.0\nset tmargin at screen %.3f\n", legend);
	sb_puts(c->b, "unset title\nunset xlabel\nunset border\nunset tics\nunset grid\n"
	        "set xrange [0:1]\nset yrange [0:1]\nunset y2tics\n");
	unset_ylabels(c);
	sb_printf(c->b, "set key center center horizontal samplen 2%s\n",
	          c->tc->cls == TC_DUMB ? "" : " font ',9'");
	pc_begin(&pc, c->b);
	pc_next(&pc);
	sb_puts(c->b, "NaN notitle");   /* gnuplot 5.4 asserts on keyentry alone */
	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		double thr = 0.0, ph = 0.0;
		need_cols(c, k, cols, 11, idx);
		for (w = 0; w < 4; w++)
			ph = fmax(ph, max_of(t, idx[5 + w]));
		thr = fmax(finite_pairs(t, idx[0], idx[9]), finite_pairs(t, idx[0], idx[10]));
		pc_next(&pc);
		sb_printf(c->b, "keyentry with lines lt %d lw 1.2 lc rgb '%s'", slip_lt(k, 0),
		          colour_of(k));
		series_title(c, k, "slip");
		if (thr > 0) {
			pc_next(&pc);
			sb_printf(c->b, "keyentry with lines lt %d lw 1 dt 2 lc rgb '%s'",
			          slip_lt(k, 1), colour_of(k));
			series_title(c, k, "slip threshold");
		}
		if (ph > 0.0) {
			pc_next(&pc);
			sb_printf(c->b, "keyentry with lines lt %d lw 0.7 lc rgb '%s'", slip_lt(k, 2),
			          c->rq->nsrc > 1 ? light_of(k) : "#888888");
			series_title(c, k, "ABS phase (right axis)");
		}
	}
	pc_end(&pc);
	sb_puts(c->b, "unset multiplot\n");
	return 0;
}

/* ------------------------------------------------------------------ */
/* path: trajectory and the initial circle (doc/model.md 13.2).             */

/* State at the brake onset row: X, Y, V, r, chi.  0 if there is none. */
static int path_onset(const runtable *t, const int idx[6], double o[5])
{
	long on = onset_row(t);
	size_t r;
	double vx, vy, psi;
	if (on < 0)
		return 0;
	r = (size_t)on;
	vx = runtable_get(t, r, idx[2]);
	vy = runtable_get(t, r, idx[3]);
	psi = runtable_get(t, r, idx[5]);
	o[0] = runtable_get(t, r, idx[0]);
	o[1] = runtable_get(t, r, idx[1]);
	o[2] = hypot(vx, vy);
	o[3] = runtable_get(t, r, idx[4]);
	o[4] = psi + atan2(vy, vx);
	return isfinite(o[0]) && isfinite(o[1]) && isfinite(o[2]) && isfinite(o[3]) &&
	       isfinite(o[4]);
}

/* The friction zones: on a run whose CSV has the mu_* columns
 * and whose wheels did not all see one friction, a band 1 m to each side
 * of the path, coloured by the friction under that side's wheels (the
 * mean of its front and rear wheel), into $S<k>_mu_left / _right.
 * Returns 1 when the bands were written; lo, hi widen to their range. */
#define PATH_BAND_M 1.0
#define PATH_BAND_SRC_MAX 16     /* runs that get bands (the first ones) */
static int path_road_bands(ctx *c, int k, const int idx[6], double *lo, double *hi)
{
	static const char *const mu_cols[] = { "mu_fl", "mu_fr", "mu_rl", "mu_rr" };
	const runtable *t = c->rq->src[k].table;
	size_t n = runtable_rows(t);
	int m[4], varies = 0;
	double first = NAN;

	for (int w = 0; w < 4; w++)
		if ((m[w] = runtable_col(t, mu_cols[w])) < 0)
			return 0;
	for (size_t i = 0; i < n && !varies; i++)
		for (int w = 0; w < 4; w++) {
			double v = runtable_get(t, i, m[w]);
			if (!isfinite(v))
				continue;
			if (isnan(first))
				first = v;
			else if (v != first)
				varies = 1;
		}
	if (!varies)
		return 0;
	for (int side = 0; side < 2; side++) {
		/* left: FL, RL, at -PATH_BAND_M along body y; right: FR, RR */
		double sgn = side == 0 ? -1.0 : 1.0;
		sb_printf(c->b, "$S%d_mu_%s << EOD\n# X_m Y_m mu\n", k + 1,
		          side == 0 ? "left" : "right");
		for (size_t i = 0; i < n; i++) {
			double X = runtable_get(t, i, idx[0]), Y = runtable_get(t, i, idx[1]);
			double psi = runtable_get(t, i, idx[5]);
			double mu = 0.5 * (runtable_get(t, i, m[side]) + runtable_get(t, i, m[side + 2]));
			if (!isfinite(X) || !isfinite(Y) || !isfinite(psi) || !isfinite(mu))
				continue;
			sb_num(c->b, X - sgn * PATH_BAND_M * sin(psi));
			sb_num(c->b, Y + sgn * PATH_BAND_M * cos(psi));
			sb_num(c->b, mu);
			sb_puts(c->b, "\n");
			*lo = fmin(*lo, mu);
			*hi = fmax(*hi, mu);
		}
		sb_puts(c->b, "EOD\n");
	}
	return 1;
}

static int kind_path(ctx *c)
{
	static const char *const cols[] = {
		"X_m", "Y_m", "vx_mps", "vy_mps", "r_radps", "psi_rad"
	};
	plotcmd pc;
	int k, idx[6], rc;
	double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
	double o[5], ystart = 0.0, yend = 0.0;
	double mu_lo = INFINITY, mu_hi = -INFINITY;
	int bands[PATH_BAND_SRC_MAX] = { 0 }, any_band = 0;

	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		size_t i, n;
		if ((rc = need_cols(c, k, cols, 6, idx)))
			return rc;
		n = runtable_rows(t);
		sb_printf(c->b, "$S%d_path << EOD\n# X_m Y_m\n", k + 1);
		for (i = 0; i < n; i++) {
			double X = runtable_get(t, i, idx[0]), Y = runtable_get(t, i, idx[1]);
			sb_num(c->b, X);
			sb_num(c->b, Y);
			sb_puts(c->b, "\n");
			if (isfinite(X) && isfinite(Y)) {
				xmin = fmin(xmin, X);
				xmax = fmax(xmax, X);
				ymin = fmin(ymin, Y);
				ymax = fmax(ymax, Y);
			}
		}
		sb_puts(c->b, "EOD\n");
		if (k < PATH_BAND_SRC_MAX && path_road_bands(c, k, idx, &mu_lo, &mu_hi))
			bands[k] = any_band = 1;
		/* The stop (or the end of the run): the last row with a position. */
		for (i = n; i-- > 0;) {
			double X = runtable_get(t, i, idx[0]), Y = runtable_get(t, i, idx[1]);
			if (isfinite(X) && isfinite(Y)) {
				sb_printf(c->b, "$S%d_stop << EOD\n", k + 1);
				sb_num(c->b, X);
				sb_num(c->b, Y);
				sb_puts(c->b, "\nEOD\n");
				if (k == 0) {
					ystart = runtable_get(t, 0, idx[1]);
					yend = Y;
				}
				break;
			}
		}
		if (path_onset(t, idx, o)) {
			double X0 = o[0], Y0 = o[1], V0 = o[2], r0 = o[3], chi = o[4];
			int j;
			sb_printf(c->b, "$S%d_onset << EOD\n", k + 1);
			sb_num(c->b, X0);
			sb_num(c->b, Y0);
			sb_puts(c->b, "\nEOD\n");
			sb_printf(c->b, "$S%d_circle << EOD\n", k + 1);
			if (V0 > 0.0 && fabs(r0) * 1e4 > V0) {
				double Rb = V0 / r0;
				double Cx = X0 - Rb * sin(chi), Cy = Y0 + Rb * cos(chi);
				sb_printf(c->b, "# initial circle: centre (%.6f, %.6f) m, R_b %.6f m\n",
				          Cx, Cy, Rb);
				for (j = 0; j <= 720; j++) {
					double th = 2.0 * M_PI * j / 720.0;
					sb_num(c->b, Cx + fabs(Rb) * cos(th));
					sb_num(c->b, Cy + fabs(Rb) * sin(th));
					sb_puts(c->b, "\n");
				}
			} else {
				/* Straight line (R_b beyond 10 km): the tangent through
				 * the onset point. */
				double L = 1e4;
				sb_puts(c->b, "# straight line (r_0 = 0)\n");
				sb_num(c->b, X0 - L * cos(chi));
				sb_num(c->b, Y0 - L * sin(chi));
				sb_puts(c->b, "\n");
				sb_num(c->b, X0 + L * cos(chi));
				sb_num(c->b, Y0 + L * sin(chi));
				sb_puts(c->b, "\n");
			}
			sb_puts(c->b, "EOD\n");
		}
	}
	main_title(c, c->rq->nsrc > 1
	           ? "Trajectory and the initial circle at brake onset (dots: brake onset, "
	             "triangles: stop)"
	           : "Trajectory and the initial circle at brake onset", 0, NULL);
	sb_puts(c->b, "set xlabel 'X (m), along the initial heading'\n");
	ylabel(c, "Y (m), to the right", 0);
	sb_puts(c->b, "set grid\n");
	/* The key inside, in the corner the path leaves empty: a turn to the
	 * right (Y grows) leaves the top left, one to the left the bottom. */
	key_inside(c, yend >= ystart ? "top left" : "bottom left");
	if (c->tc->cls != TC_DUMB)
		sb_puts(c->b, "set size ratio -1\n");
	if (isfinite(xmin)) {
		/* The frame fits the paths (not the circle) with a margin, and is
		 * widened along its short side to the page's shape, so that one
		 * metre is as long along X as along Y and the frame fills the
		 * page (the dumb terminal's cells are about twice as tall as
		 * wide; there the ranges alone keep the scale). */
		double dx = xmax - xmin, dy = ymax - ymin, m = 0.05 * fmax(fmax(dx, dy), 10.0);
		double x0 = xmin - m, x1 = xmax + m, y0 = ymin - m, y1 = ymax + m;
		double aw, ah, want;
		if (c->tc->cls == TC_DUMB) {
			aw = c->tc->w - 12.0;
			ah = 2.0 * (c->tc->h - 8.0);
		} else {
			aw = c->tc->w - 110.0;
			ah = c->tc->h - 110.0;
		}
		if (aw > 10.0 && ah > 10.0) {
			want = ah / aw;     /* height / width of the frame */
			if ((y1 - y0) < want * (x1 - x0)) {
				double e = 0.5 * (want * (x1 - x0) - (y1 - y0));
				y0 -= e;
				y1 += e;
			} else {
				double e = 0.5 * ((y1 - y0) / want - (x1 - x0));
				x0 -= e;
				x1 += e;
			}
		}
		range_cmd(c->b, "x", x0, x1);
		range_cmd(c->b, "y", y0, y1);
	}
	user_xrange(c);
	user_yrange(c);
	if (any_band) {
		/* light blue: low friction (ice, wet), dark grey: dry asphalt */
		sb_puts(c->b, "set palette defined (0 '#cfe6fa', 1 '#4d4d4d')\n"
		              "set cblabel 'mu under the wheels'\n");
		range_cmd(c->b, "cb", mu_hi > mu_lo ? mu_lo : mu_lo - 0.05,
		          mu_hi > mu_lo ? mu_hi : mu_hi + 0.05);
	}
	pc_begin(&pc, c->b);
	for (k = 0; k < c->rq->nsrc && k < PATH_BAND_SRC_MAX; k++) {
		if (!bands[k])
			continue;
		pc_next(&pc);
		sb_printf(c->b, "$S%d_mu_left using 1:2:3 with lines lw 7 lc palette notitle", k + 1);
		pc_next(&pc);
		sb_printf(c->b, "$S%d_mu_right using 1:2:3 with lines lw 7 lc palette notitle", k + 1);
	}
	for (k = 0; k < c->rq->nsrc; k++) {
		const runtable *t = c->rq->src[k].table;
		need_cols(c, k, cols, 6, idx);
		if (finite_pairs(t, idx[0], idx[1]) == 0)
			continue;
		pc_next(&pc);
		sb_printf(c->b, "$S%d_path using 1:2 with lines lw 2 lc rgb '%s'",
		          k + 1, colour_of(k));
		series_title(c, k, "path");
		if (path_onset(t, idx, o)) {
			/* Runs that brake from the same state share one circle:
			 * it is drawn once, for the first of them. */
			int j, dup = 0;
			double oj[5];
			for (j = 0; j < k && !dup; j++) {
				int ij[6];
				need_cols(c, j, cols, 6, ij);
				if (path_onset(c->rq->src[j].table, ij, oj) &&
				    fabs(oj[0] - o[0]) < 0.01 && fabs(oj[1] - o[1]) < 0.01 &&
				    fabs(oj[2] - o[2]) < 0.01 && fabs(oj[3] - o[3]) < 1e-4 &&
				    fabs(oj[4] - o[4]) < 1e-4)
					dup = 1;
			}
			if (!dup) {
				pc_next(&pc);
				sb_printf(c->b, "$S%d_circle using 1:2 with lines dt 2 lc rgb '%s'",
				          k + 1, colour_of(k));
				series_title(c, k, "initial circle");
			}
			pc_next(&pc);
			sb_printf(c->b, "$S%d_onset using 1:2 with points pt 7 ps 1.2 lc rgb '%s'",
			          k + 1, colour_of(k));
			onset_title(c, k);
		}
		pc_next(&pc);
		sb_printf(c->b, "$S%d_stop using 1:2 with points pt 9 ps 1.8 lc rgb '%s'",
		          k + 1, colour_of(k));
		series_title(c, k, "stop");
	}
	pc_end(&pc);
	return 0;
}

/* ------------------------------------------------------------------ */
/* tire: S0 curves.                                                     */

static int kind_tire(ctx *c)
{
	static const double alphas_deg[] = { 0, 2, 5, 10, 20 };
	double Fz = isfinite(c->rq->tire_Fz_N) ? c->rq->tire_Fz_N : S0_FZ_N;
	double mu = isfinite(c->rq->tire_mu) ? c->rq->tire_mu : S0_MU;
	plotcmd pc;
	int k, a, panel;
	char title[256];

	if (!(Fz > 0.0) || !(mu > 0.0)) {
		snprintf(c->err, c->errlen, "tire curves need a load > 0 and a road friction > 0");
		return PLOT_USAGE;
	}
	for (k = 0; k < c->rq->nsrc; k++) {
		const absim_params *p = c->rq->src[k].params;
		double mu0;
		if (!p) {
			snprintf(c->err, c->errlen, "%s: --kind tire needs a preset",
			         c->rq->src[k].label);
			return PLOT_USAGE;
		}
		mu0 = charts_tire_mu0(&p->tire, Fz, mu);
		for (a = 0; a < 5; a++) {
			charts_tire_point pt[TIRE_CURVE_POINTS];
			sb_printf(c->b, "$S%d_tire%d << EOD\n# tire %s, Fz %.6g N, mu_road %.6g, "
			          "alpha %g deg, mu_0 %.6f: s F_B/(mu_0 Fz) F_L/(mu_0 Fz)\n",
			          k + 1, a + 1, p->tire.name, Fz, mu, alphas_deg[a], mu0);
			charts_tire_curve(&p->tire, Fz, mu, alphas_deg[a] * M_PI / 180.0,
			                  TIRE_CURVE_POINTS, pt);
			for (int i = 0; i < TIRE_CURVE_POINTS; i++) {
				sb_num(c->b, pt[i].slip);
				sb_num(c->b, pt[i].FB_norm);
				sb_num(c->b, pt[i].FL_norm);
				sb_puts(c->b, "\n");
			}
			sb_puts(c->b, "EOD\n");
		}
	}
	snprintf(title, sizeof title, "Tire curves, Fz %.0f N, mu_road %.2f%s%s", Fz, mu,
	         c->rq->nsrc == 1 ? ", " : "", c->rq->nsrc == 1 ? c->rq->src[0].params->tire.name : "");
	main_title(c, title, 1, "1,2");
	sb_puts(c->b, "set grid\nset key font ',9'\nset xlabel 'longitudinal slip s (-)'\n"
	        "set xrange [-1:1]\nset xzeroaxis lt -1\nset yzeroaxis lt -1\n");
	user_xrange(c);
	user_yrange(c);     /* both panels: forces over mu_0 Fz */
	for (panel = 0; panel < 2; panel++) {
		unset_ylabels(c);
		if (panel == 0) {
			panel_title(c, "(a) braking force");
			key_inside(c, "bottom right");
			/* The band of doc/model.md S0 (thesis Fig. 2-9). */
			sb_puts(c->b, "set object 1 rect from 0.08, graph 0 to 0.30, graph 1 "
			        "fc rgb '#e8e8e8' fs solid 1.0 noborder behind\n");
			ylabel(c, "F_B/(mu_0 Fz) (-)", 0);
		} else {
			sb_puts(c->b, "unset object 1\n");
			panel_title(c, "(b) lateral force");
			key_inside(c, "top left");
			ylabel(c, "F_L/(mu_0 Fz) (-)", 0);
		}
		pc_begin(&pc, c->b);
		for (k = 0; k < c->rq->nsrc; k++) {
			for (a = 0; a < 5; a++) {
				char what[48];
				pc_next(&pc);
				sb_printf(c->b, "$S%d_tire%d using 1:%d with lines lw 1.5 dt %d lc rgb '%s'",
				          k + 1, a + 1, 2 + panel, dash_of(k), src_colour[a]);
				snprintf(what, sizeof what, "alpha %g deg", alphas_deg[a]);
				series_title(c, k, what);
			}
		}
		pc_end(&pc);
	}
	sb_puts(c->b, "unset multiplot\n");
	return 0;
}

/* ------------------------------------------------------------------ */
/* brake: S1 characteristic.                                            */

static int kind_brake(ctx *c)
{
	plotcmd pc;
	int k, panel;
	double Tmax = 0.0;

	for (k = 0; k < c->rq->nsrc; k++) {
		const absim_params *p = c->rq->src[k].params;
		int i;
		double Fj;
		if (!p) {
			snprintf(c->err, c->errlen, "%s: --kind brake needs a preset",
			         c->rq->src[k].label);
			return PLOT_USAGE;
		}
		Fj = charts_brake_jump_in_N(&p->brake) / ABSIM_G_MPS2;
		sb_printf(c->b, "$S%d_brake << EOD\n# pedal_kgf front_Nm rear_Nm "
		          "(jump-in at %.6g kgf)\n", k + 1, Fj);
		for (i = 0; i <= 1000; i++) {
			double kgf = i * 0.1;
			int pass;
			/* The jump-in is drawn as a vertical step: two points at the
			 * jump-in force, just before and just after it. */
			for (pass = 0; pass < 3; pass++) {
				double f = kgf, fN;
				charts_brake_point bp;
				double Tf, Tr;
				if (pass < 2) {
					if (!(i > 0 && Fj > kgf - 0.1 && Fj <= kgf))
						continue;
					f = Fj;
					fN = charts_brake_jump_in_N(&p->brake) * (pass ? 1.0 + 1e-9 : 1.0);
				} else {
					fN = f * ABSIM_G_MPS2;
				}
				charts_brake_point_at(&p->brake, fN, &bp);
				Tf = bp.Tf_Nm;
				Tr = bp.Tr_Nm;
				sb_num(c->b, f);
				sb_num(c->b, Tf);
				sb_num(c->b, Tr);
				sb_puts(c->b, "\n");
				if (isfinite(Tf) && Tf > Tmax)
					Tmax = Tf;
				if (isfinite(Tr) && Tr > Tmax)
					Tmax = Tr;
			}
		}
		sb_puts(c->b, "EOD\n");
	}
	main_title(c, "Brake characteristic: pedal force to brake torque", 1, "1,2");
	sb_puts(c->b, "set grid\n");
	key_inside(c, "top left");
	for (panel = 0; panel < 2; panel++) {
		unset_ylabels(c);
		if (panel == 0) {
			panel_title(c, "(a) torque against pedal force");
			sb_puts(c->b, "set xlabel 'pedal force (kgf)'\nset xrange [0:100]\n");
			user_xrange(c);
			ylabel(c, "brake torque (N m)", 0);
			ylabel(c, "brake torque (kgf m)", 1);
			/* The same scale in N m (left) and kgf m (right). */
			if (!(Tmax > 0.0))
				Tmax = 1.0;
			{
				/* --yrange: the torque axis (N m); the kgf m axis follows */
				double lo = isfinite(c->rq->ymin) ? c->rq->ymin : 0.0;
				double hi = isfinite(c->rq->ymax) ? c->rq->ymax : 1.05 * Tmax;
				if (!(hi > lo))
					hi = lo + 1.0;
				sb_printf(c->b, "set ytics nomirror\nset y2tics\nset yrange [%.10g:%.10g]\n"
				          "set y2range [%.10g:%.10g]\n", lo, hi, lo / ABSIM_G_MPS2,
				          hi / ABSIM_G_MPS2);
			}
		} else {
			panel_title(c, "(b) rear against front torque");
			sb_puts(c->b, "set xlabel 'front brake torque (N m)'\nset autoscale x\n"
			        "unset link y2\nunset y2tics\nset ytics mirror\n");
			ylabel(c, "rear brake torque (N m)", 0);
		}
		pc_begin(&pc, c->b);
		for (k = 0; k < c->rq->nsrc; k++) {
			if (panel == 0) {
				pc_next(&pc);
				sb_printf(c->b, "$S%d_brake using 1:2 with lines lw 2 dt %d lc rgb '#d62728'",
				          k + 1, dash_of(k));
				series_title(c, k, "front");
				pc_next(&pc);
				sb_printf(c->b, "$S%d_brake using 1:3 with lines lw 2 dt %d lc rgb '#1f77b4'",
				          k + 1, dash_of(k));
				series_title(c, k, "rear");
			} else {
				pc_next(&pc);
				sb_printf(c->b, "$S%d_brake using 2:3 with lines lw 2 dt %d lc rgb '%s'",
				          k + 1, dash_of(k), colour_of(k));
				series_title(c, k, "rear vs front");
			}
		}
		pc_end(&pc);
	}
	sb_puts(c->b, "unset multiplot\n");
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
	if ((int)rq->kind < 0 || rq->kind >= PLOT_KIND_COUNT) {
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
	ctx c;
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
	switch (rq->kind) {
	case PLOT_PHASE: rc = kind_phase(&c); break;
	case PLOT_ROOTLOCUS: rc = kind_rootlocus(&c); break;
	case PLOT_TIME: rc = kind_time(&c); break;
	case PLOT_SLIP: rc = kind_slip(&c); break;
	case PLOT_PATH: rc = kind_path(&c); break;
	case PLOT_TIRE: rc = kind_tire(&c); break;
	default: rc = kind_brake(&c); break;
	}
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
