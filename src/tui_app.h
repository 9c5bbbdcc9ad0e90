/*
 * tui_app.h - private to the dashboard (src/tui.c: terminal, loop, keys,
 * export, plots; src/tui_view.c: drawing; src/tui_replay.c: replay, branch,
 * the plot overlay).  The only files that include <curses.h>, and the only
 * ones the Makefile compiles with curses' flags.
 *
 * The app holds one run (tui_run.h) or two in compare mode, on one clock.
 * Everything drawn comes from tui_run_view() of each run and its record
 * (the ring, the event log), never from the sim: a replay that sets
 * run.view shows the recorded sample instead of the live one.
 */
#ifndef ABSIM_TUI_APP_H
#define ABSIM_TUI_APP_H

#include <curses.h>
#include <sys/types.h>

#include "tui_draw.h"
#include "tui_run.h"

#define MAX_PLOTS 4
/* How long ncurses waits for the rest of a key's escape sequence before an
 * Esc counts alone: prompt for Esc (closes a plot), long enough for a
 * loaded machine or an SSH link; a sequence split past it is swallowed
 * (tui_replay.c late_csi). */
#define TUI_ESCDELAY_MS 100
#define STRIP_S_PER_COL 0.2      /* strip chart: simulated seconds a column */
#define FOCUS_S_PER_COL 0.01     /* focus traces: at least 2 ticks of 5 ms a column */
#define FOCUS_MIN_S 1.0          /* focus traces: at least this much history  */

enum {
	CP_STATUS = 1, CP_GREEN, CP_YELLOW, CP_RED, CP_CYAN, CP_MAGENTA, CP_BLUE,
	CP_KEY, CP_COUNT
};

typedef struct {
	tui_run run[2];
	int nrun;               /* 1, or 2 in compare mode                  */
	int target;             /* live keys act on: -1 both, 0 A, 1 B      */
	/* the clock */
	int paused, speed_idx;
	double goal_s;          /* simulated time to reach (finite factors) */
	double wall_prev;       /* wall clock at the previous advance       */
	int slice;              /* output steps per advance call            */
	double rate;            /* achieved simulated s per wall s          */
	/* the screen */
	tui_layout L;
	tui_clayout C;
	int small;
	int color;
	int help;               /* 0 off, 1 keys, 2 reading the screen      */
	int eig_history;        /* 0 root locus, 1 Re(eig) against time     */
	int focus;              /* -1 off, else the wheel in focus          */
	int show_log;           /* the event log instead of a strip chart   */
	int dirty;
	tui_grid *g_eig, *g_strip[2], *g_focus[3];
	double *xs, *ys[4];     /* plot scratch, 3 x ring capacity + 1 each */
	size_t nscr;
	char msg[256];
	int msg_pair;
	double msg_until;
	/* frame statistics (exponential averages, ms) */
	double sim_ms, draw_ms, frame_ms, frame_ms_max;
	long frames;
	int quit;
	int term_lost;          /* the terminal went away (EOF, EIO)        */
} tui_app;

/* tui.c */
double tui_now_s(void);
void tui_set_msg(tui_app *a, int pair, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
double tui_steer_now_deg(const sim *s);

/* tui_view.c */
void tui_colors_init(tui_app *a);
void tui_draw(tui_app *a);
void tui_relayout(tui_app *a);

#endif
