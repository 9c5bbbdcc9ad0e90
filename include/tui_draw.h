/*
 * tui_draw.h - the curses-free half of the dashboard: screen layout
 * arithmetic, bars, number formatting, the status line, the speed-factor
 * ladder, the frame clock and text plots into character grids.  Everything
 * here is pure (no terminal, no globals) and is tested without a terminal;
 * src/tui.c turns the results into curses calls.
 *
 * Cells carry a class (tui_cell) besides their character so that tui.c can
 * colour them; without colours the characters alone must read well.
 */
#ifndef ABSIM_TUI_DRAW_H
#define ABSIM_TUI_DRAW_H

#include <stddef.h>
#include "road.h"
#include "stability.h"

/* ---- layout ------------------------------------------------------------ */

enum { TUI_MIN_COLS = 80, TUI_MIN_ROWS = 24 };
enum { TUI_WHEEL_ROWS = 4 };   /* rows of one wheel block */
enum { TUI_EIG_TEXT_ROWS = 4 };/* rows of the eigenvalue text */

typedef struct { int y, x, h, w; } tui_rect;

typedef struct {
	int rows, cols;
	tui_rect status;        /* row 0: preset, time, speed, state, inputs  */
	tui_rect vehicle;       /* 2 rows: speeds, rates, accelerations, pose */
	tui_rect wheel[4];      /* FL FR over RL RR, TUI_WHEEL_ROWS rows each */
	tui_rect car;           /* the body drawn between the four wheels     */
	tui_rect eig;           /* eigenvalue text                            */
	tui_rect eigplot;       /* root locus or eigenvalue history           */
	tui_rect strip[2];      /* strip chart: yaw rate, speed (title row + plot) */
	tui_rect msg;           /* one row of messages                        */
	tui_rect help;          /* one row of key help                        */
	tui_rect bottom;        /* eig, eigplot and strips together (focus view) */
	int bar_w;              /* cells between the brackets of a wheel bar  */
} tui_layout;

/* Lay out a rows x cols screen.  Returns 0, or -1 (and *L untouched except
 * rows/cols) when the screen is smaller than TUI_MIN_COLS x TUI_MIN_ROWS.
 * Every rectangle lies inside the screen and no two overlap. */
int tui_layout_compute(int rows, int cols, tui_layout *L);

/* Compare mode (two runs): the status line, for each run a head row and
 * two rows of compact wheels (FL FR, RL RR), the bottom split in halves
 * (left: yaw-rate strip or the result table; right: speed strip), message
 * and key rows.  Returns 0, or -1 below TUI_MIN_COLS x TUI_MIN_ROWS. */
typedef struct {
	int rows, cols;
	tui_rect status;
	tui_rect head[2];       /* run A, run B: label, mode, speeds, verdict */
	tui_rect wheel[2][4];   /* one row each                                */
	tui_rect left, right;   /* the bottom halves                           */
	tui_rect bottom;        /* both halves together (focus view)           */
	tui_rect msg, help;
	int bar_w;              /* cells of a compact slip bar                 */
	int show_p;             /* room for the wheel pressure (>= 100 columns) */
} tui_clayout;
int tui_clayout_compute(int rows, int cols, tui_clayout *L);

/* ---- bars -------------------------------------------------------------- */

typedef enum {
	TUI_CELL_PLAIN = 0,     /* text, axes                                 */
	TUI_CELL_EMPTY,         /* bar: not filled, outside the band          */
	TUI_CELL_BAND,          /* bar: not filled, inside the band           */
	TUI_CELL_FILL,          /* bar: filled, below the band (or no band)   */
	TUI_CELL_FILL_BAND,     /* bar: filled, inside the band               */
	TUI_CELL_FILL_HIGH,     /* bar: filled, above the band                */
	TUI_CELL_MARK,          /* bar: the marker (threshold, line pressure) */
	TUI_CELL_SERIES1,       /* plots: first series                        */
	TUI_CELL_SERIES2,
	TUI_CELL_SERIES3,
	TUI_CELL_GUIDE,         /* plots: guide lines (zero, zeta = 0.5)      */
	TUI_CELL_CURRENT,       /* plots: the newest point                    */
	TUI_CELL_COUNT
} tui_cell;

/*
 * A horizontal bar of w cells for frac in [0, 1] (clamped; NaN: nothing
 * filled).  Cell i stands for [i/w, (i+1)/w); the first round(frac w) cells
 * are filled ('#').  Cells whose centre lies in [band_lo, band_hi] are the
 * band ('-' when empty); NaN bounds: no band.  The cell containing mark
 * (mark = 1 is the last cell) shows '|' whatever its fill; NaN: no mark.
 * out gets w characters and a NUL (so it must hold w + 1); cls (may be NULL)
 * gets w tui_cell values.
 */
void tui_bar(char *out, unsigned char *cls, int w, double frac,
             double band_lo, double band_hi, double mark);

/* The slip bar's scale: 0-30 % slip on the first three quarters of the
 * bar, 30-100 % on the last quarter (the ABS band lies in the first
 * part).  slip clamped to [0, 1]; NaN stays NaN. */
#define TUI_SLIP_KNEE 0.30
#define TUI_SLIP_KNEE_FRAC 0.75
double tui_slip_frac(double slip);

/* ---- numbers ----------------------------------------------------------- */

/*
 * v right-aligned in exactly width characters (width < len) with prec
 * decimals, or fewer decimals if it does not fit, then exponent notation,
 * then width '*'.  NaN is "--", infinities "inf"/"-inf" (right-aligned).
 * Returns buf.
 */
char *tui_fmt(char *buf, size_t len, double v, int width, int prec);
/* The same with about sig significant digits (decimals chosen from the
 * magnitude, at most sig - 1). */
char *tui_fmt_sig(char *buf, size_t len, double v, int width, int sig);
/* An eigenvalue: "-5.531" for a real one, "-5.531 +2.734j" for a complex
 * one (|im| > 1e-9), each part with about 4 significant digits;
 * "--" when re is NaN.  Returns buf. */
char *tui_fmt_eig(char *buf, size_t len, double re, double im);

/* ---- the speed-factor ladder ------------------------------------------ */

enum { TUI_SPEED_COUNT = 13, TUI_SPEED_1X = 6 };
/* Factor of step idx (clamped to the ladder): 0.01 ... 50, then INFINITY
 * for "max" (as fast as the machine goes). */
double tui_speed_factor(int idx);
/* "0.01x", "1x", "50x", "max". */
const char *tui_speed_label(int idx);
/* idx moved by dir steps, clamped to [0, TUI_SPEED_COUNT - 1]. */
int tui_speed_step(int idx, int dir);

/* ---- the frame clock --------------------------------------------------- */

enum { TUI_FRAME_MS = 33, TUI_IDLE_MS = 500 };
/* getch timeout (ms) from now_s until the frame due at next_s, in
 * [0, TUI_FRAME_MS]; TUI_IDLE_MS when idle (paused or the run is over). */
int tui_frame_timeout_ms(double now_s, double next_s, int idle);
/*
 * The simulated time to reach after dt_wall_s more seconds of wall clock at
 * a finite factor: goal_prev + dt_wall_s factor, but never more than
 * max_ahead_s beyond t_sim_s (so a machine that cannot keep up does not
 * pile up a debt it would later race through) and never behind t_sim_s.
 */
double tui_sim_goal(double goal_prev_s, double t_sim_s, double dt_wall_s,
                    double factor, double max_ahead_s);
/* The last output instant t_sim + k dt_out (k >= 0 whole steps) not after
 * goal_s, less a rounding allowance; t_sim when no whole step fits. */
double tui_step_target(double t_sim_s, double goal_s, double dt_out_s);

/* ---- the status line --------------------------------------------------- */

typedef struct {
	const char *preset;     /* preset name                                */
	double t_s;             /* simulated time                             */
	const char *speed;      /* speed label, "1x"                          */
	const char *state;      /* "RUN", "PAUSE", "STOP", "END", "FAIL"      */
	double mu;
	double pedal_kgf;       /* driver's pedal force setting               */
	double steer_deg;       /* road-wheel angle in use                    */
	const char *abs_mode;   /* "off", "fixed", "variable"                 */
	double mu_right;        /* NaN: one level, mu; else mu is the left
	                           side's and this the right side's ("mu
	                           0.80|0.30")                                */
} tui_status;

/* Compose the status line into buf, at most width characters (and < len):
 * wide spacing when it fits, else compact; the preset name is shortened
 * (ending in '~') before any other field.  Returns its length. */
int tui_status_line(char *buf, size_t len, int width, const tui_status *st);

/* ---- stability at a glance --------------------------------------------- */

typedef enum {
	TUI_STAB_UNKNOWN = 0,   /* no analysis yet (NaN)                      */
	TUI_STAB_STABLE,        /* pair well in the left half plane           */
	TUI_STAB_SPIN,          /* spin flag of doc/model.md 9.3, pair not yet > 0 */
	TUI_STAB_UNSTABLE,      /* pair real part > 1e-3 1/s (doc/model.md 9.2)   */
	TUI_STAB_LOW_SPEED      /* V below TUI_STAB_V_MIN_MPS: not judged     */
} tui_stab;

/* Below this speed the linearisation's eigenvalues grow like 1/V and the
 * verdict means little (the eigenvalue plots leave these instants out). */
#define TUI_STAB_V_MIN_MPS 2.0
/* A new verdict is shown once it has held for this many analyses in a row
 * (10 ms each): no flip on one sample. */
#define TUI_STAB_HOLD 5

/* The verdict on screen, with hysteresis.  tui_verdict_update is called
 * with every sample shown; it acts once per new analysis (t_stab_s). */
typedef struct {
	tui_stab shown, cand;
	int n;
	double t_last;
} tui_verdict;
void tui_verdict_reset(tui_verdict *v);
tui_stab tui_verdict_update(tui_verdict *v, const stability_result *st, double t_stab_s,
                            double V_mps);

/* Judged by the lateral-yaw pair and the spin flag only (the near-zero
 * speed mode is ignored: it sits slightly positive through most of a
 * braked run, doc/model.md 13.1). */
tui_stab tui_stability(const stability_result *st);
/* "STABLE", "SPIN", "UNSTABLE", "LOW SPEED", "--" */
const char *tui_stab_label(tui_stab v);

/* ---- the key line ------------------------------------------------------ */

typedef struct { const char *key, *label; } tui_key_item;
/*
 * Fit the key items into width columns: "kLabel" items separated by one
 * space; when they do not all fit, labels are dropped ("k") from the last
 * item backward (the first two keep theirs), then items are left off the
 * end.  The first item ("?Help") is always there when width allows.  Writes the key/label
 * spans as offsets: out_key[i] (or -1 when item i is left off) and
 * out_lab[i] (-1 when its label is dropped); returns the line's length.
 */
int tui_key_line(const tui_key_item *items, int n, int width, int *out_key, int *out_lab);

/* ---- per-column traces ------------------------------------------------- */

/* The value shown in a column of a trace that covers several samples: the
 * one in vals[0..n-1] that comes first in the priority string prio (as
 * characters '0' + value), else vals[n - 1]; -1 when n is 0.  For the
 * phase row the priority is "43521": a short phase 4 is never hidden by
 * its neighbours. */
int tui_column_pick(const int *vals, size_t n, const char *prio);

/* ---- text plots -------------------------------------------------------- */

typedef struct {
	int w, h;
	char *ch;               /* w h characters, row-major, row 0 at the top */
	unsigned char *cls;     /* w h tui_cell values                         */
} tui_grid;

/* A blank grid (w, h >= 1); NULL when out of memory. */
tui_grid *tui_grid_new(int w, int h);
void tui_grid_free(tui_grid *g);          /* NULL is a no-op */
void tui_grid_clear(tui_grid *g);         /* spaces, TUI_CELL_PLAIN */
/* Set one cell; outside the grid is ignored. */
void tui_grid_set(tui_grid *g, int x, int y, char c, unsigned char cls);
/* Character at (x, y); '\0' outside. */
char tui_grid_get(const tui_grid *g, int x, int y);

/* Cell index of v on n cells spanning [lo, hi] (lo -> 0, hi -> n - 1);
 * -1 when v is NaN or outside [lo, hi] or the span is empty. */
int tui_scale(double v, double lo, double hi, int n);

/* A tidy range containing the finite values of v[0..n-1]: at least
 * min_span wide, bounds rounded outward to a 1-2-5 step; [0, 1] when no
 * value is finite. */
void tui_nice_range(const double *v, size_t n, double min_span,
                    double *lo, double *hi);

/* A window for eigenvalue real parts from mn to mx (NaN: none): it always
 * holds [-1, 0]; the lower bound is rounded outward to a 1-2-5 step, the
 * upper one is max(mx, 0) plus a tenth of the span, so that a root near
 * zero is never on the edge (and a tiny positive one does not double the
 * window). */
void tui_real_window(double mn, double mx, double *lo, double *hi);

/* The points (x[i], y[i]) on the window [x0, x1] x [y0, y1] (y up),
 * consecutive points joined so the trace has no gaps; NaN breaks the line;
 * points outside the window are dropped (with the segments to them). */
void tui_plot_line(tui_grid *g, const double *x, const double *y, size_t n,
                   double x0, double x1, double y0, double y1,
                   char c, unsigned char cls);
/* The same, unjoined. */
void tui_plot_points(tui_grid *g, const double *x, const double *y, size_t n,
                     double x0, double x1, double y0, double y1,
                     char c, unsigned char cls);
/* Horizontal line at y = yv, vertical line at x = xv (no-op outside). */
void tui_plot_hline(tui_grid *g, double yv, double y0, double y1, char c,
                    unsigned char cls);
void tui_plot_vline(tui_grid *g, double xv, double x0, double x1, char c,
                    unsigned char cls);
/* Root-locus guides: the constant-damping rays of ratio zeta (0 < zeta < 1)
 * in the left half plane, Im = +/- tan(acos zeta) |Re|, on empty cells. */
void tui_plot_zeta_rays(tui_grid *g, double zeta, double x0, double x1,
                        double y0, double y1, char c, unsigned char cls);

/* ---- the road: split-mu and friction segments --------------------------- */

/* The friction ahead on one side of the road: w cells, cell i for the road
 * coordinate x0_m + (i + 0.5) span_m / w, each the tenths digit of mu there
 * ('3' for 0.3; '9' for 0.9 and above).  out gets w characters and a NUL. */
void tui_road_strip(char *out, int w, const road *r, int side, double x0_m,
                    double span_m);
/* The dashboard's road row on a non-uniform road, at most width characters
 * (and < len): "mu FL 0.80 FR 0.30 RL 0.80 RR 0.30", then, when there is
 * room, "  next 40 m L 8888833333 R 3333333333": the strips of both sides
 * ahead of the front wheels (road coordinate x_front_m; NaN: from the
 * road's origin).  Returns its length. */
int tui_road_line(char *buf, size_t len, int width, const double mu[4], const road *r,
                  double x_front_m);

#endif
