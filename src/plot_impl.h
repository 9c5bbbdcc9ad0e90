/*
 * plot_impl.h - what the plot kinds' script builders share, private to the
 * plot module (plot.c, plot_script.c and the kind files): the growing
 * string a script is built in, the terminal in use, a builder's context,
 * and the helpers every kind writes titles, labels, ranges and plot
 * commands with.  A kind is a row of plot_kinds.c (plot.h's
 * plot_kind_class): its builder writes the data blocks and plot commands
 * of its plot into c->b, or returns PLOT_USAGE with a message in c->err.
 */
#ifndef ABSIM_PLOT_IMPL_H
#define ABSIM_PLOT_IMPL_H

#include <stddef.h>

#include "absim.h"
#include "plot.h"
#include "runtable.h"

#define PLOT_USAGE EXIT_USAGE
#define PLOT_IO EXIT_IO

#define S0_FZ_N 3825.0              /* doc/model.md 12.3, S0 */
#define S0_MU 0.85

/* A growing string; oom is set (and sticks) when an allocation failed. */
typedef struct {
	char *s;
	size_t len, cap;
	int oom;
} sbuf;

void sb_reserve(sbuf *b, size_t more);
void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void sb_puts(sbuf *b, const char *s);
/* A gnuplot single-quoted string: ' doubles, no other escapes; control
 * characters (a newline would end the command) become blanks. */
void sb_quote(sbuf *b, const char *s);
/* " %.10g", or " NaN" for a value that is not finite. */
void sb_num(sbuf *b, double v);
void sb_free(sbuf *b);

typedef enum { TC_NONE, TC_DUMB, TC_PIXEL, TC_WINDOW, TC_OTHER } term_class;

typedef struct {
	term_class cls;
	char spec[512];     /* what follows "set terminal"; empty for TC_NONE */
	int w, h;           /* the size in use (defaults filled in)          */
	int to_file;        /* 1: "set output" of out_path                   */
} term_choice;

/* A kind builder's context. */
struct plot_ctx {
	const plot_request *rq;
	const term_choice *tc;
	sbuf *b;
	char *err;
	size_t errlen;
};
typedef struct plot_ctx plot_ctx;

/* A plot command built from clauses: "plot A, \\\n  B, ...". */
typedef struct {
	sbuf *b;
	int n;
} plotcmd;

/* Colours of wheels FL, FR, RL, RR; point types of overlaid sources. */
extern const char *const plot_wheel_colour[4];
extern const int plot_src_point[8];

/* Axis label of the y (right = 0) or y2 (right = 1) axis; the dumb
 * terminal drops rotated text, so there it is written above the corner. */
void ylabel(plot_ctx *c, const char *text, int right);
void unset_ylabels(plot_ctx *c);
/* Key placement inside the graph (opaque on the dumb terminal). */
void key_inside(plot_ctx *c, const char *where);
/* Title of a plot or panel (a row up on the dumb terminal). */
void panel_title(plot_ctx *c, const char *text);
/* " title ...": the source label alone (what = NULL), "label: what" when
 * several sources are overlaid, "what" for a single source. */
void series_title(plot_ctx *c, int k, const char *what);
/* The plot's title, naming the source when there is one; multiplot: a
 * "set multiplot layout LAYOUT title ..." line instead. */
void main_title(plot_ctx *c, const char *title, int multiplot, const char *layout);
/* The brake onset marker's title: named for one source, none for several. */
void onset_title(plot_ctx *c, int k);
/* "set AXISrange [lo:hi]", ends as given (shortest round trip), NaN: "*". */
void range_cmd(sbuf *b, const char *axis, double lo, double hi);
/* The user's --xrange / --yrange, after the kind's own. */
void user_xrange(plot_ctx *c);
void user_yrange(plot_ctx *c);
/* The columns names[0..n) of source k into idx; PLOT_USAGE with a message
 * when the source has no run, lacks one, or has no rows. */
int need_cols(plot_ctx *c, int k, const char *const *names, int n, int *idx);
/* Row of the brake onset: the first with pedal_N > 0; -1 if none. */
long onset_row(const runtable *t);
/* Number of rows where both columns are finite. */
size_t finite_pairs(const runtable *t, int cx, int cy);
/* Largest finite value of a column, -INFINITY if none. */
double max_of(const runtable *t, int col);
/* lo, hi widened to take in v (when finite). */
void widen(double *lo, double *hi, double v);
/* Source k's colour, a light tint of it, and its dash type. */
const char *colour_of(int k);
const char *light_of(int k);
int dash_of(int k);
void pc_begin(plotcmd *pc, sbuf *b);
void pc_next(plotcmd *pc);
/* Ends the command; a panel without any series still draws its axes. */
void pc_end(plotcmd *pc);

/* plot.c, for plot_gnuplot.c: the request's checks, the script's header
 * and body for the terminal in use, --script, and gnuplot's stderr. */
int plot_check_request(const plot_request *rq, char *err, size_t errlen);
void plot_build_head(const plot_request *rq, const term_choice *tc,
                     const char *output, sbuf *b);
int plot_script_term(const plot_request *rq, int probe, term_choice *tc,
                     char *err, size_t errlen);
int plot_build_script(const plot_request *rq, const term_choice *tc, sbuf *head,
                      sbuf *body, char *err, size_t errlen);
int plot_save_script(const char *path, const sbuf *head, const sbuf *body,
                     char *err, size_t errlen);
void plot_drain_stderr(int fd, int quiet, char *msg, size_t msglen);

#endif
