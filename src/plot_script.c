/*
 * plot_script.c - the pieces every plot kind builds its script from
 * (plot_impl.h): a growing string, titles, axis labels, ranges, column
 * lookups and plot commands.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "numfmt.h"
#include "plot_impl.h"

/* Colours of sources (one per overlaid run) and of wheels. */
static const char *const src_colour[] = {
	"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
	"#8c564b", "#e377c2"
};
#define NSRC_COLOUR ((int)(sizeof src_colour / sizeof src_colour[0]))
const char *const plot_wheel_colour[4] = { "#d62728", "#ff7f0e", "#1f77b4", "#2ca02c" };
const int plot_src_point[8] = { 7, 5, 9, 11, 13, 15, 1, 2 };

/* ------------------------------------------------------------------ */
/* A growing string.                                                    */


void sb_reserve(sbuf *b, size_t more)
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

void sb_printf(sbuf *b, const char *fmt, ...)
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

void sb_puts(sbuf *b, const char *s)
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
void sb_quote(sbuf *b, const char *s)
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

void sb_num(sbuf *b, double v)
{
	if (isfinite(v))
		sb_printf(b, " %.10g", v);
	else
		sb_puts(b, " NaN");
}

void sb_free(sbuf *b)
{
	free(b->s);
	b->s = NULL;
	b->len = b->cap = 0;
}

/* ------------------------------------------------------------------ */
/* Script pieces.                                                       */


/* Axis label of the y (right = 0) or y2 (right = 1) axis.  The dumb
 * terminal drops rotated text, so there the label is written horizontally
 * above the corner of the graph. */
void ylabel(plot_ctx *c, const char *text, int right)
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

void unset_ylabels(plot_ctx *c)
{
	if (c->tc->cls == TC_DUMB)
		sb_puts(c->b, "unset label 101\nunset label 102\n");
	else
		sb_puts(c->b, "unset ylabel\nunset y2label\n");
}

/* Key placement inside the graph.  The dumb terminal draws curves over the
 * key text, so there the key is opaque. */
void key_inside(plot_ctx *c, const char *where)
{
	sb_printf(c->b, "set key %s%s\n", where, c->tc->cls == TC_DUMB ? " opaque" : "");
}

/* Title of a plot or panel.  In the dumb terminal it moves up a row, so
 * that the y axis labels fit below it (see ylabel). */
void panel_title(plot_ctx *c, const char *text)
{
	sb_puts(c->b, "set title ");
	sb_quote(c->b, text);
	sb_puts(c->b, c->tc->cls == TC_DUMB ? " offset 0,1\n" : "\n");
}

/* Title of one series: the source label alone when a kind draws one series
 * per source, "label: what" when several sources are overlaid, "what" for
 * a single source. */
void series_title(plot_ctx *c, int k, const char *what)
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

void main_title(plot_ctx *c, const char *title, int multiplot, const char *layout)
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
void range_cmd(sbuf *b, const char *axis, double lo, double hi)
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
void user_xrange(plot_ctx *c)
{
	if (isfinite(c->rq->xmin) || isfinite(c->rq->xmax))
		range_cmd(c->b, "x", c->rq->xmin, c->rq->xmax);
}

void user_yrange(plot_ctx *c)
{
	if (isfinite(c->rq->ymin) || isfinite(c->rq->ymax))
		range_cmd(c->b, "y", c->rq->ymin, c->rq->ymax);
}

/* Look up required columns of source k; PLOT_USAGE with a message. */
int need_cols(plot_ctx *c, int k, const char *const *names, int n, int *idx)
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
long onset_row(const runtable *t)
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
size_t finite_pairs(const runtable *t, int cx, int cy)
{
	size_t i, n = runtable_rows(t), m = 0;
	for (i = 0; i < n; i++)
		if (isfinite(runtable_get(t, i, cx)) && isfinite(runtable_get(t, i, cy)))
			m++;
	return m;
}

/* Largest finite value of a column, -INFINITY if none. */
double max_of(const runtable *t, int col)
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

void widen(double *lo, double *hi, double v)
{
	if (isfinite(v)) {
		if (v < *lo)
			*lo = v;
		if (v > *hi)
			*hi = v;
	}
}

const char *colour_of(int k)
{
	return src_colour[k % NSRC_COLOUR];
}

/* A light tint of the source's colour (secondary series of a run). */
const char *light_of(int k)
{
	static const char *const light[] = {
		"#8fbbd9", "#eb9394", "#95d095", "#c9b3de", "#ffbf87", "#8bdee7",
		"#c5aaa5", "#f1bbe3"
	};
	return light[k % (int)(sizeof light / sizeof light[0])];
}

int dash_of(int k)
{
	return 1 + k % 5;
}

/* A plot command built from clauses: "plot A, \\\n  B, ...". */

void pc_begin(plotcmd *pc, sbuf *b)
{
	pc->b = b;
	pc->n = 0;
}

void pc_next(plotcmd *pc)
{
	sb_puts(pc->b, pc->n == 0 ? "plot " : ", \\\n     ");
	pc->n++;
}

void pc_end(plotcmd *pc)
{
	/* A panel without any series still draws its axes. */
	if (pc->n == 0)
		sb_puts(pc->b, "plot [0:1] [0:1] NaN notitle");
	sb_puts(pc->b, "\n");
}

