/*
 * tui.c - `absim tui`: the live dashboard.  The only file that includes
 * <curses.h>.  It drives the run through the sim_* API of sim.h alone (the
 * same stepping calls as `absim run`) and records every sample in a ring
 * (ring.h); the layout, bars, numbers and text plots come from the
 * curses-free tui_draw.h.
 *
 * The event loop (one pass per key or per frame):
 *   1. reap finished plot children, take note of a signal flag;
 *   2. when running: move the simulated time on by wall clock x speed
 *      factor with sim_advance() into the ring, at most ADVANCE_BUDGET_S of
 *      work per pass;
 *   3. redraw (only when something changed while paused or stopped);
 *   4. getch() with the time left to the next frame (TUI_FRAME_MS) as its
 *      timeout, or TUI_IDLE_MS when paused or stopped, and handle at most
 *      one key.
 * Signal handlers only set flags.  stderr goes to an unlinked temporary
 * file while curses is up and is replayed after endwin().  Plots run in a
 * forked child (plot.h) that reports back through a pipe.
 */
#include <curses.h>
#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <poll.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "outfile.h"
#include "plot.h"
#include "record.h"
#include "preset.h"
#include "ring.h"
#include "runtable.h"
#include "sim.h"
#include "tui_draw.h"

#define ADVANCE_BUDGET_S 0.020   /* simulation work per pass, wall seconds */
#define MSG_SECONDS 4.0          /* how long a message stays               */
#define STRIP_S_PER_COL 0.2      /* strip chart: simulated seconds a column */
#define RING_MIN 1024
#define RING_MAX 60000           /* 10 min at 10 ms; about 60 MB           */
#define PEDAL_STEP_KGF 5.0
#define STEER_STEP_DEG 0.1
#define MU_STEP 0.05
#define MAX_PLOTS 4

static const opts_spec tui_opts[] = {
	{ "set", 0, OPTS_VALUE, 1, "SECTION.KEY=VALUE",
	  "override a preset key; repeatable, later ones win" },
	OPTS_END_TABLE
};

const opts_command cli_tui_command = {
	"tui", "[PRESET] [--set SECTION.KEY=VALUE]...",
	"The live dashboard of PRESET (default: default) on the terminal.", tui_opts
};

/* ---- process-wide state: signal flags and the terminal ---------------- */

static volatile sig_atomic_t sig_quit;      /* SIGINT: quit like 'q'        */
static volatile sig_atomic_t sig_fatal;     /* SIGTERM, SIGHUP, SIGQUIT     */

static SCREEN *tui_screen;                  /* non-NULL while curses is up  */
static int err_fd = -1, saved_stderr = -1;  /* the stderr redirection       */

static void on_signal(int sig)
{
	if (sig == SIGINT)
		sig_quit = 1;
	else
		sig_fatal = sig;
}

static int install_signals(void)
{
	struct sigaction sa;

	memset(&sa, 0, sizeof sa);
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sa.sa_flags = 0;        /* no SA_RESTART: getch() returns at once */
	if (sigaction(SIGINT, &sa, NULL) != 0 || sigaction(SIGTERM, &sa, NULL) != 0 ||
	    sigaction(SIGHUP, &sa, NULL) != 0 || sigaction(SIGQUIT, &sa, NULL) != 0)
		return -1;
	return 0;
}

/* stderr into an unlinked temporary file while the screen is ours. */
static void stderr_redirect(void)
{
	const char *dir = getenv("TMPDIR");
	char path[4096];
	int fd;

	if (!dir || !*dir)
		dir = "/tmp";
	snprintf(path, sizeof path, "%s/absim-tui-XXXXXX", dir);
	fd = mkstemp(path);
	if (fd < 0)
		return;             /* then stderr stays where it is */
	unlink(path);
	fflush(stderr);
	saved_stderr = dup(STDERR_FILENO);
	if (saved_stderr < 0 || dup2(fd, STDERR_FILENO) < 0) {
		if (saved_stderr >= 0)
			close(saved_stderr);
		saved_stderr = -1;
		close(fd);
		return;
	}
	err_fd = fd;
}

/* Put stderr back and replay what was written meanwhile. */
static void stderr_restore(void)
{
	char buf[4096];
	ssize_t n;

	if (saved_stderr < 0)
		return;
	fflush(stderr);
	dup2(saved_stderr, STDERR_FILENO);
	close(saved_stderr);
	saved_stderr = -1;
	if (lseek(err_fd, 0, SEEK_SET) == 0) {
		while ((n = read(err_fd, buf, sizeof buf)) > 0) {
			ssize_t off = 0;

			while (off < n) {
				ssize_t w = write(STDERR_FILENO, buf + off, (size_t)(n - off));

				if (w <= 0)
					break;
				off += w;
			}
			if (off < n)
				break;
		}
	}
	close(err_fd);
	err_fd = -1;
}

/* Leave curses and give the terminal back; safe to call more than once. */
static void terminal_restore(void)
{
	if (tui_screen) {
		endwin();
		delscreen(tui_screen);
		tui_screen = NULL;
	}
	stderr_restore();
}

static void restore_at_exit(void)
{
	terminal_restore();
}

/* A fatal error: restore the terminal first, then say why. */
static void tui_die(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));
static void tui_die(const char *fmt, ...)
{
	va_list ap;

	terminal_restore();
	fputs("absim: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	exit(EXIT_SIM);
}

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- the application --------------------------------------------------- */

enum {
	CP_STATUS = 1, CP_GREEN, CP_YELLOW, CP_RED, CP_CYAN, CP_MAGENTA, CP_BLUE,
	CP_KEY, CP_COUNT
};

typedef struct {
	pid_t pid;
	int fd;                 /* read end of the child's result pipe */
	char kind[16];
} plot_child;

typedef struct {
	/* the run */
	absim_params params0;   /* as loaded: what 'r' restarts             */
	char preset[256];
	sim *s;
	ring *rg;
	sim_sample cur;         /* the sample on screen                     */
	sim_status st;
	int done;
	double p_scale_Pa;      /* full scale of the pressure bars          */
	/* the clock */
	int paused, speed_idx;
	double goal_s;          /* simulated time to reach (finite factors) */
	double wall_prev;       /* wall clock at the previous advance       */
	int slice;              /* output steps per sim_advance call        */
	double rate;            /* achieved simulated s per wall s          */
	/* the screen */
	tui_layout L;
	int small;
	int color;
	int help;
	int eig_history;        /* 0 root locus, 1 Re(eig) against time     */
	int dirty;
	tui_grid *g_eig, *g_strip[2];
	double *xs, *ys[3];     /* plot scratch, 3 x ring capacity + 1 each */
	char msg[256];
	int msg_pair;
	double msg_until;
	/* frame statistics (exponential averages, ms) */
	double sim_ms, draw_ms, frame_ms, frame_ms_max;
	long frames;
	plot_child plots[MAX_PLOTS];
	int quit;
	int term_lost;          /* the terminal went away (EOF, EIO)        */
} tui_app;

static void set_msg(tui_app *a, int pair, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void set_msg(tui_app *a, int pair, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(a->msg, sizeof a->msg, fmt, ap);
	va_end(ap);
	a->msg_pair = pair;
	a->msg_until = now_s() + MSG_SECONDS;
	a->dirty = 1;
}

/* A live change stays within the key's range of the preset table (the one
 * home of every range), so the dashboard never makes a run that a preset
 * could not. */
static double clamp_to_key(double v, const char *section, const char *key)
{
	double lo, hi;

	if (preset_key_limits(section, key, &lo, &hi) != 0)
		return v;
	return fmin(fmax(v, lo), hi);
}

static double steer_now_deg(const sim *s)
{
	const absim_params *p = sim_params(s);

	return isnan(p->maneuver.steer_deg) ? sim_steer_trimmed_deg(s) : p->maneuver.steer_deg;
}

static void note_sample(tui_app *a, const sim_sample *smp)
{
	int k;

	a->cur = *smp;
	for (k = 0; k < 4; k++) {
		double p = fmax(smp->w[k].p_line_Pa, smp->w[k].p_Pa);

		if (p * 1.1 > a->p_scale_Pa)
			a->p_scale_Pa = ceil(p * 1.1 / 1e6) * 1e6;
	}
}

static void run_finished(tui_app *a, sim_status st)
{
	double t = sim_time(a->s);

	a->done = 1;
	a->st = st;
	if (st == SIM_STOPPED)
		set_msg(a, CP_GREEN, "stopped at t=%.3f s; r restarts", t);
	else if (st == SIM_END)
		set_msg(a, CP_YELLOW, "reached t_end at t=%.3f s; r restarts", t);
	else
		set_msg(a, CP_RED, "simulation failed at t=%.3f s: %s; r restarts", t,
		        sim_error(a->s) && *sim_error(a->s) ? sim_error(a->s) : sim_strerror(st));
	a->msg_until = INFINITY;
}

/* Start (or restart) the run with params p.  Returns 0, or -1 with err. */
static int run_start(tui_app *a, const absim_params *p, char *err, size_t errlen)
{
	sim *s = sim_new(p, err, errlen);
	sim_sample smp;

	if (!s)
		return -1;
	sim_free(a->s);
	a->s = s;
	ring_clear(a->rg);
	a->p_scale_Pa = 5e6;
	a->done = 0;
	a->st = SIM_RUNNING;
	a->goal_s = sim_time(s);
	a->wall_prev = now_s();
	a->rate = 0;
	sim_current_sample(s, &smp);
	ring_push(a->rg, &smp);
	note_sample(a, &smp);
	a->dirty = 1;
	return 0;
}

/* Move the run on by the wall clock; returns 1 if samples were produced. */
static int advance(tui_app *a)
{
	double t0 = now_s(), dt_wall = t0 - a->wall_prev;
	double dt_out = sim_params(a->s)->solver.dt_out_s;
	double factor = tui_speed_factor(a->speed_idx);
	double t_sim0 = sim_time(a->s), t = t_sim0, goal;
	int calls = 0;

	a->wall_prev = t0;
	if (isinf(factor)) {
		goal = INFINITY;
	} else {
		a->goal_s = tui_sim_goal(a->goal_s, t, dt_wall, factor,
		                         fmax(0.25 * factor, 2.0 * dt_out));
		goal = a->goal_s;
	}
	while (!a->done) {
		double lim = t + a->slice * dt_out, target, w0, w1;
		sim_status st;

		target = tui_step_target(t, goal < lim ? goal : lim, dt_out);
		if (!(target > t))
			break;
		w0 = now_s();
		st = sim_advance(a->s, target, ring_sink, a->rg);
		w1 = now_s();
		calls++;
		t = sim_time(a->s);
		if (st != SIM_RUNNING || sim_done(a->s)) {
			sim_sample smp;

			sim_current_sample(a->s, &smp);
			note_sample(a, &smp);
			run_finished(a, st);
			break;
		}
		/* keep one call well inside the budget */
		if (w1 - w0 > ADVANCE_BUDGET_S / 4 && a->slice > 1)
			a->slice /= 2;
		else if (w1 - w0 < ADVANCE_BUDGET_S / 16 && a->slice < 64)
			a->slice *= 2;
		if (w1 - t0 > ADVANCE_BUDGET_S)
			break;
	}
	if (calls && !a->done && ring_last(a->rg))
		note_sample(a, ring_last(a->rg));
	if (dt_wall > 0 && dt_wall < 1.0)
		a->rate += (dt_wall / (0.5 + dt_wall)) * ((t - t_sim0) / dt_wall - a->rate);
	a->sim_ms += 0.1 * (1e3 * (now_s() - t0) - a->sim_ms);
	return calls > 0;
}

/* ---- colours and attributes -------------------------------------------- */

static attr_t pair_attr(const tui_app *a, int pair)
{
	return a->color && pair > 0 ? (attr_t)COLOR_PAIR(pair) : A_NORMAL;
}

static attr_t cell_attr(const tui_app *a, unsigned char cls)
{
	switch (cls) {
	case TUI_CELL_EMPTY: return a->color ? A_DIM : A_NORMAL;
	case TUI_CELL_BAND: return pair_attr(a, CP_BLUE);
	case TUI_CELL_FILL: return pair_attr(a, CP_GREEN);
	case TUI_CELL_FILL_BAND: return pair_attr(a, CP_YELLOW);
	case TUI_CELL_FILL_HIGH: return pair_attr(a, CP_RED);
	case TUI_CELL_MARK: return A_BOLD;
	case TUI_CELL_SERIES1: return pair_attr(a, CP_CYAN);
	case TUI_CELL_SERIES2: return pair_attr(a, CP_YELLOW);
	case TUI_CELL_SERIES3: return pair_attr(a, CP_MAGENTA);
	case TUI_CELL_GUIDE: return a->color ? pair_attr(a, CP_BLUE) : A_DIM;
	case TUI_CELL_CURRENT: return A_BOLD | pair_attr(a, CP_RED);
	default: return A_NORMAL;
	}
}

static attr_t phase_attr(const tui_app *a, int phase)
{
	static const int pairs[6] = { 0, CP_GREEN, CP_CYAN, CP_RED, CP_YELLOW, CP_MAGENTA };

	if (phase < 0 || phase > 5)
		return A_NORMAL;
	if (!a->color)
		return phase == 3 ? A_REVERSE : phase >= 4 ? A_BOLD : A_NORMAL;
	return pair_attr(a, pairs[phase]) | (phase == 3 ? A_BOLD : A_NORMAL);
}

static void colors_init(tui_app *a)
{
	const char *nc = getenv("NO_COLOR");
	short bg = -1;

	a->color = 0;
	if ((nc && *nc) || !has_colors() || start_color() == ERR || COLORS < 8)
		return;
	if (use_default_colors() == ERR)
		bg = COLOR_BLACK;
	init_pair(CP_STATUS, COLOR_BLACK, COLOR_CYAN);
	init_pair(CP_GREEN, COLOR_GREEN, bg);
	init_pair(CP_YELLOW, COLOR_YELLOW, bg);
	init_pair(CP_RED, COLOR_RED, bg);
	init_pair(CP_CYAN, COLOR_CYAN, bg);
	init_pair(CP_MAGENTA, COLOR_MAGENTA, bg);
	init_pair(CP_BLUE, COLOR_BLUE, bg);
	init_pair(CP_KEY, COLOR_BLACK, COLOR_CYAN);
	a->color = 1;
}

/* ---- drawing ----------------------------------------------------------- */

/* Text at (y, x), cut to n columns. */
static void put(int y, int x, int n, attr_t attr, const char *s)
{
	if (n <= 0)
		return;
	attrset(attr);
	mvaddnstr(y, x, s, n);
	attrset(A_NORMAL);
}

static void putf(int y, int x, int n, attr_t attr, const char *fmt, ...) __attribute__((format(printf, 5, 6)));
static void putf(int y, int x, int n, attr_t attr, const char *fmt, ...)
{
	char buf[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	put(y, x, n, attr, buf);
}

/* v with about 2 significant digits, no padding (axis labels). */
static const char *num2(char *buf, size_t len, double v)
{
	const char *p = tui_fmt_sig(buf, len, v, 10, 2);

	while (*p == ' ')
		p++;
	return p;
}

static void draw_grid(const tui_app *a, const tui_grid *g, int y0, int x0)
{
	int x, y;

	for (y = 0; y < g->h; y++)
		for (x = 0; x < g->w; x++) {
			size_t i = (size_t)y * (size_t)g->w + (size_t)x;

			if (g->ch[i] != ' ')
				mvaddch(y0 + y, x0 + x, (chtype)(unsigned char)g->ch[i] | cell_attr(a, g->cls[i]));
		}
}

static void draw_bar(const tui_app *a, int y, int x, int w, double frac,
                     double lo, double hi, double mark)
{
	char b[512];
	unsigned char c[512];
	int i;

	if (w > (int)sizeof b - 1)
		w = (int)sizeof b - 1;
	tui_bar(b, c, w, frac, lo, hi, mark);
	mvaddch(y, x, '[');
	for (i = 0; i < w; i++)
		mvaddch(y, x + 1 + i, (chtype)(unsigned char)b[i] | cell_attr(a, c[i]));
	mvaddch(y, x + 1 + w, ']');
}

static const char *run_state(const tui_app *a)
{
	if (a->done)
		return a->st == SIM_STOPPED ? "STOP" : a->st == SIM_END ? "END" : "FAIL";
	return a->paused ? "PAUSE" : "RUN";
}

static void draw_status(const tui_app *a)
{
	const absim_params *p = sim_params(a->s);
	tui_status st;
	char line[512];
	attr_t at = a->color ? pair_attr(a, CP_STATUS) : A_REVERSE;

	st.preset = a->preset;
	st.t_s = a->cur.t_s;
	st.speed = tui_speed_label(a->speed_idx);
	st.state = run_state(a);
	st.mu = p->mu;
	st.pedal_kgf = p->maneuver.pedal_kgf;
	st.steer_deg = steer_now_deg(a->s);
	st.abs_mode = abs_mode_name(p->abs.mode);
	tui_status_line(line, sizeof line, a->L.cols, &st);
	attrset(at);
	mvhline(0, 0, ' ' | at, a->L.cols);
	mvaddnstr(0, 0, line, a->L.cols);
	attrset(A_NORMAL);
}

static void draw_vehicle(const tui_app *a)
{
	const sim_sample *c = &a->cur;
	tui_rect r = a->L.vehicle;

	putf(r.y, r.x, r.w, A_NORMAL,
	     "V %6.1f km/h   vy %+6.2f m/s   r %+7.3f rad/s   ax %+5.2f g   ay %+5.2f g",
	     c->V_mps * 3.6, c->vy_mps, c->r_radps, c->ax_mps2 / ABSIM_G, c->ay_mps2 / ABSIM_G);
	if (c->abs_mode == ABS_ADAPTIVE) {
		/* the adaptive ECU's own estimates (man absim(1) ADAPTIVE ABS) */
		putf(r.y + 1, r.x, r.w, A_NORMAL,
		     "ECU a_est %4.2f g  -a %4.2f g  lam1 front %5.3f rear %5.3f  pedal %5.1f kgf",
		     c->abs_decel_est_mps2 / ABSIM_G, c->abs_decel_thr_mps2 / ABSIM_G,
		     c->slip_thr_front, c->slip_thr_rear, c->pedal_N / ABSIM_G);
		return;
	}
	putf(r.y + 1, r.x, r.w, A_NORMAL,
	     "X %7.1f m  Y %+7.1f m  heading %+7.1f deg  delta %+5.2f deg  pedal %5.1f kgf",
	     c->X_m, c->Y_m, c->psi_rad * 180.0 / M_PI, c->delta_rad * 180.0 / M_PI,
	     c->pedal_N / ABSIM_G);
}

static void draw_wheel(const tui_app *a, int k)
{
	const sim_sample *c = &a->cur;
	const sim_wheel_sample *w = &c->w[k];
	const absim_params *p = sim_params(a->s);
	tui_rect r = a->L.wheel[k];
	int bw = a->L.bar_w, x = r.x + (k % 2 ? 1 : 0), iw = r.w - 1;
	double thr = k < 2 ? c->slip_thr_front : c->slip_thr_rear;
	char ph[32], num[32];
	int n;

	putf(r.y, x, 2, A_BOLD, "%s", absim_wheel_uc(k));
	putf(r.y, x + 3, 23, A_NORMAL, "%5.1f km/h (car %5.1f)",
	     w->omega_radps * p->vehicle.rw_m * 3.6, c->V_mps * 3.6);
	if (w->phase == 0)
		snprintf(ph, sizeof ph, "no ABS");
	else
		snprintf(ph, sizeof ph, "%d %s", w->phase, abs_phase_name((abs_phase)w->phase));
	n = (int)strlen(ph);
	put(r.y, x + iw - n, n, phase_attr(a, w->phase), ph);
	if (iw >= 46 && w->phase != 0)
		putf(r.y, x + 27, 10, A_NORMAL, "cycles %d", w->abs_cycles);

	put(r.y + 1, x, 5, A_NORMAL, "slip");
	draw_bar(a, r.y + 1, x + 5, bw, w->slip, thr, isnan(thr) ? NAN : p->abs.lam_hi, thr);
	put(r.y + 1, x + bw + 8, 6, A_NORMAL, tui_fmt(num, sizeof num, 100.0 * w->slip, 6, 1));
	put(r.y + 1, x + bw + 14, 1, A_NORMAL, "%");

	put(r.y + 2, x, 5, A_NORMAL, "pres");
	draw_bar(a, r.y + 2, x + 5, bw, w->p_Pa / a->p_scale_Pa, NAN, NAN,
	         w->p_line_Pa / a->p_scale_Pa);
	putf(r.y + 2, x + bw + 8, 9, A_NORMAL, "%s MPa", tui_fmt(num, sizeof num, w->p_Pa / 1e6, 5, 2));
	if (!isnan(w->p_mem_Pa) && iw >= bw + 28)   /* adaptive: pressure memory */
		putf(r.y + 2, x + bw + 18, iw - bw - 18, A_NORMAL, "mem %s",
		     tui_fmt(num, sizeof num, w->p_mem_Pa / 1e6, 5, 2));

	putf(r.y + 3, x, iw, A_NORMAL, "Fz %5.0f Fx %+6.0f Fy %+6.0f N", w->Fz_N, w->Fx_N,
	     w->Fy_N);
	if (iw >= 46)
		putf(r.y + 3, x + 30, iw - 30, A_NORMAL, " alpha %+5.1f deg",
		     w->alpha_rad * 180.0 / M_PI);
}

/* The body seen from above between the wheels, axles at the wheel rows:
 *   ^
 * =.--.=
 *  |  |
 * ...
 *  '--'        */
static void draw_car(const tui_app *a)
{
	tui_rect r = a->L.car;
	int y, bl = r.x + 1, br = r.x + r.w - 2, y_top = r.y + 1, y_bot = r.y + r.h - 1;
	int y_rear_axle = r.y + TUI_WHEEL_ROWS + 2;

	mvaddch(r.y, r.x + r.w / 2, '^' | A_BOLD);
	mvaddch(y_top, bl, '.');
	mvhline(y_top, bl + 1, '-', br - bl - 1);
	mvaddch(y_top, br, '.');
	for (y = y_top + 1; y < y_bot; y++) {
		mvaddch(y, bl, '|');
		mvaddch(y, br, '|');
	}
	mvaddch(y_bot, bl, '\'');
	mvhline(y_bot, bl + 1, '-', br - bl - 1);
	mvaddch(y_bot, br, '\'');
	mvaddch(y_top, r.x, '=');
	mvaddch(y_top, r.x + r.w - 1, '=');
	mvaddch(y_rear_axle, r.x, '=');
	mvaddch(y_rear_axle, r.x + r.w - 1, '=');
}

static void draw_eig(const tui_app *a)
{
	const stability_result *st = &a->cur.stab;
	tui_rect r = a->L.eig;
	tui_stab v = tui_stability(st);
	char e[64], z[32];
	int i, col = 22;
	attr_t va;

	putf(r.y, r.x, r.w, A_BOLD, "Eigenvalues [1/s]");
	if (!isnan(a->cur.t_stab_s))
		putf(r.y, r.x + col, r.w - col, A_NORMAL, "at t=%.2f s", a->cur.t_stab_s);
	for (i = 0; i < 3; i++) {
		int in_pair = !isnan(st->re[i]) && (st->pair[0] == i || st->pair[1] == i);

		tui_fmt_eig(e, sizeof e, st->re[i], st->im[i]);
		putf(r.y + 1 + i, r.x, col, in_pair ? A_BOLD : A_NORMAL, "%c %s", in_pair ? '*' : ' ', e);
	}
	va = v == TUI_STAB_STABLE ? pair_attr(a, CP_GREEN)
	   : v == TUI_STAB_SPIN ? pair_attr(a, CP_YELLOW) | A_BOLD
	   : v == TUI_STAB_UNSTABLE ? pair_attr(a, CP_RED) | A_BOLD | (a->color ? 0 : A_REVERSE)
	   : A_NORMAL;
	put(r.y + 1, r.x + col, r.w - col, va, tui_stab_label(v));
	putf(r.y + 2, r.x + col, r.w - col, A_NORMAL, "zeta_pair %s",
	     tui_fmt(z, sizeof z, st->zeta_pair, 6, 3));
	putf(r.y + 3, r.x + col, r.w - col, A_NORMAL, "spin %s  (* pair)",
	     isnan(st->pair_re_max) ? "--" : st->spin ? "yes" : "no");
}

/* Copy the kept samples with t >= t_min into the scratch arrays via get(). */
static size_t collect(const tui_app *a, double t_min, int nser,
                      void (*get)(const sim_sample *, double *x, double y[3]))
{
	size_t i = ring_find_time(a->rg, t_min), n = 0, cnt = ring_count(a->rg);

	for (; i < cnt; i++) {
		double y[3];
		int j;

		get(ring_at(a->rg, i), &a->xs[n], y);
		for (j = 0; j < nser; j++)
			a->ys[j][n] = y[j];
		n++;
	}
	return n;
}

/* Below this speed the eigenvalues grow like 1/V and would swamp the
 * eigenvalue plots; such instants are left out (as absim plot does). */
#define EIG_PLOT_V_MIN_MPS 2.0

static int eig_shown(const sim_sample *s)
{
	return !isnan(s->t_stab_s) && s->V_mps >= EIG_PLOT_V_MIN_MPS;
}

static void get_eig_re(const sim_sample *s, double *x, double y[3])
{
	int j;

	*x = s->t_s;
	for (j = 0; j < 3; j++)
		y[j] = eig_shown(s) ? s->stab.re[j] : NAN;
}

static void draw_eigplot(tui_app *a)
{
	tui_rect r = a->L.eigplot;
	tui_grid *g = a->g_eig;
	size_t n = ring_count(a->rg), i, m = 0;
	double x0, x1, y0, y1;
	char l0[32], l1[32], l2[32];
	int j;

	if (!g || r.h < 2)
		return;
	tui_grid_clear(g);
	if (!a->eig_history) {
		/* root locus: every analysed instant kept, the newest marked */
		double ymax = 1.0, lo, hi;

		for (i = 0; i < n; i++) {
			const sim_sample *s = ring_at(a->rg, i);

			if (!eig_shown(s))
				continue;
			for (j = 0; j < 3; j++) {
				a->xs[m] = s->stab.re[j];
				a->ys[0][m] = s->stab.im[j];
				if (isfinite(s->stab.im[j]) && fabs(s->stab.im[j]) > ymax)
					ymax = fabs(s->stab.im[j]);
				m++;
			}
		}
		{
			double mn = NAN, mx = NAN;

			for (i = 0; i < m; i++) {
				if (!isfinite(a->xs[i]))
					continue;
				mn = isnan(mn) ? a->xs[i] : fmin(mn, a->xs[i]);
				mx = isnan(mx) ? a->xs[i] : fmax(mx, a->xs[i]);
			}
			tui_real_window(mn, mx, &x0, &x1);
		}
		tui_nice_range(&ymax, 1, 0.0, &lo, &hi);
		y1 = hi > ymax ? hi : ymax * 1.1;
		y0 = -y1;
		tui_plot_hline(g, 0.0, y0, y1, '-', TUI_CELL_GUIDE);
		tui_plot_vline(g, 0.0, x0, x1, ':', TUI_CELL_GUIDE);
		tui_plot_zeta_rays(g, 0.5, x0, x1, y0, y1, '.', TUI_CELL_GUIDE);
		tui_plot_points(g, a->xs, a->ys[0], m, x0, x1, y0, y1, 'o', TUI_CELL_SERIES1);
		if (!isnan(a->cur.t_stab_s))
			tui_plot_points(g, a->cur.stab.re, a->cur.stab.im, 3, x0, x1, y0, y1, '@',
			                TUI_CELL_CURRENT);
		putf(r.y, r.x, r.w, A_BOLD, "root locus");
		putf(r.y, r.x + 11, r.w - 11, A_NORMAL, "Re %s..%s Im +/-%s (v)",
		     num2(l0, sizeof l0, x0), num2(l1, sizeof l1, x1), num2(l2, sizeof l2, y1));
	} else {
		/* Re of the three eigenvalues against time, the whole kept run */
		double t_end = a->cur.t_s;

		m = collect(a, -INFINITY, 3, get_eig_re);
		x0 = ring_count(a->rg) ? ring_at(a->rg, 0)->t_s : 0.0;
		x1 = t_end > x0 + 1.0 ? t_end : x0 + 1.0;
		{
			/* range over all three series */
			double *all = a->ys[0];
			double mn = INFINITY, mx = -INFINITY;

			for (j = 0; j < 3; j++)
				for (i = 0; i < m; i++) {
					double v = j == 0 ? all[i] : a->ys[j][i];

					if (isfinite(v)) {
						mn = fmin(mn, v);
						mx = fmax(mx, v);
					}
				}
			tui_real_window(isfinite(mn) ? mn : NAN, isfinite(mx) ? mx : NAN, &y0, &y1);
		}
		tui_plot_hline(g, 0.0, y0, y1, '-', TUI_CELL_GUIDE);
		tui_plot_line(g, a->xs, a->ys[2], m, x0, x1, y0, y1, '3', TUI_CELL_SERIES3);
		tui_plot_line(g, a->xs, a->ys[1], m, x0, x1, y0, y1, '2', TUI_CELL_SERIES2);
		tui_plot_line(g, a->xs, a->ys[0], m, x0, x1, y0, y1, '1', TUI_CELL_SERIES1);
		putf(r.y, r.x, r.w, A_BOLD, "Re(eig) history");
		putf(r.y, r.x + 16, r.w - 16, A_NORMAL, "%s..%s 1/s (v)",
		     num2(l0, sizeof l0, y0), num2(l1, sizeof l1, y1));
	}
	draw_grid(a, g, r.y + 1, r.x);
}

static void get_yaw(const sim_sample *s, double *x, double y[3])
{
	*x = s->t_s;
	y[0] = s->r_radps;
	y[1] = y[2] = NAN;
}

static void get_speed(const sim_sample *s, double *x, double y[3])
{
	int k;

	*x = s->t_s;
	y[0] = s->V_mps * 3.6;
	y[1] = INFINITY;
	for (k = 0; k < 4; k++)
		y[1] = fmin(y[1], s->w[k].V_mps * (1.0 - s->w[k].slip) * 3.6);
	y[2] = NAN;
}

/* The strip chart: channel 0 yaw rate, channel 1 speeds; the last
 * STRIP_S_PER_COL x width simulated seconds. */
static void draw_strip(tui_app *a, int ch)
{
	const int lab = 7;
	tui_rect r = a->L.strip[ch];
	tui_grid *g = a->g_strip[ch];
	double win, t1, t0, lo, hi, tb = sim_params(a->s)->maneuver.brake_start_s;
	char l0[32], l1[32], v[32];
	size_t n;

	if (!g || r.h < 2)
		return;
	win = STRIP_S_PER_COL * g->w;
	t1 = a->cur.t_s > win ? a->cur.t_s : win;
	t0 = t1 - win;
	n = collect(a, t0, 2, ch == 0 ? get_yaw : get_speed);
	tui_grid_clear(g);
	if (ch == 0) {
		tui_nice_range(a->ys[0], n, 0.02, &lo, &hi);
	} else {
		double v2[2] = { 0.0, 0.0 };
		size_t i;

		/* speeds from 0 up to the largest shown */
		for (i = 0; i < n; i++)
			if (isfinite(a->ys[0][i]) && a->ys[0][i] > v2[1])
				v2[1] = a->ys[0][i];
		tui_nice_range(v2, 2, 10.0, &lo, &hi);
	}
	tui_plot_vline(g, tb, t0, t1, ':', TUI_CELL_GUIDE);
	if (lo < 0 && hi > 0)
		tui_plot_hline(g, 0.0, lo, hi, '-', TUI_CELL_GUIDE);
	if (ch == 1)
		tui_plot_line(g, a->xs, a->ys[1], n, t0, t1, lo, hi, '.', TUI_CELL_SERIES2);
	tui_plot_line(g, a->xs, a->ys[0], n, t0, t1, lo, hi, '*', TUI_CELL_SERIES1);
	if (ch == 0)
		putf(r.y, r.x, r.w, A_BOLD, "yaw rate r [rad/s] %s",
		     tui_fmt(v, sizeof v, a->cur.r_radps, 7, 3));
	else
		putf(r.y, r.x, r.w, A_BOLD, "speed [km/h] %s  (* car . slowest wheel)",
		     tui_fmt(v, sizeof v, a->cur.V_mps * 3.6, 5, 1));
	put(r.y + 1, r.x, lab - 1, A_NORMAL, tui_fmt_sig(l1, sizeof l1, hi, lab - 1, 3));
	put(r.y + r.h - 1, r.x, lab - 1, A_NORMAL, tui_fmt_sig(l0, sizeof l0, lo, lab - 1, 3));
	draw_grid(a, g, r.y + 1, r.x + lab);
}

static void draw_msg(const tui_app *a)
{
	tui_rect r = a->L.msg;
	int running = 0, i;

	for (i = 0; i < MAX_PLOTS; i++)
		running += a->plots[i].pid > 0;
	if (a->msg[0] && now_s() < a->msg_until)
		put(r.y, r.x, r.w, pair_attr(a, a->msg_pair) | A_BOLD, a->msg);
	else if (a->done)
		putf(r.y, r.x, r.w, A_BOLD, "%s at t=%.3f s; r restarts",
		     a->st == SIM_STOPPED ? "stopped" : a->st == SIM_END ? "reached t_end" : "failed",
		     sim_time(a->s));
	if (running)
		putf(r.y, r.x + r.w - 12, 12, A_NORMAL, "plotting %d", running);
}

static void draw_help_line(const tui_app *a)
{
	/* the most needed first: what does not fit is left off the end */
	static const char *const items[][2] = {
		{ "?", "Help" }, { "q", "Quit" }, { "Spc", "Pause" }, { "n", "Step" },
		{ "+-", "Speed" }, { "Up/Dn", "Pedal" }, { "Lt/Rt", "Steer" }, { "a", "ABS" },
		{ "m/M", "Mu" }, { "r", "Restart" }, { "e", "CSV" }, { "p/l/t/j", "Plot" },
	};
	tui_rect r = a->L.help;
	int x = r.x, i, n = (int)(sizeof items / sizeof items[0]);
	attr_t key = a->color ? pair_attr(a, CP_KEY) : A_REVERSE;

	for (i = 0; i < n; i++) {
		int kw = (int)strlen(items[i][0]), lw = (int)strlen(items[i][1]);

		if (x + kw + lw + 1 > r.x + r.w)
			break;
		put(r.y, x, kw, key, items[i][0]);
		put(r.y, x + kw, lw, A_NORMAL, items[i][1]);
		x += kw + lw + 1;
	}
}

static void draw_help_overlay(const tui_app *a)
{
	const char *lines[] = {
		"absim tui - keys",
		"",
		"Space      pause / resume",
		"n          single step (one output interval)",
		"+ -        speed factor 0.01x .. 1x .. 50x, max",
		"Up Down    pedal force +/- 5 kgf",
		"Left Right steer angle -/+ 0.1 deg",
		"a          ABS off -> fixed -> variable -> adaptive",
		"m M        road friction mu -/+ 0.05",
		"r R        restart: preset as loaded / with current inputs",
		"e          export the run so far as CSV",
		"p l t j    plot phase plane, root locus, time, trajectory",
		"v          eigenvalue plot: root locus / history",
		"? F1       this help (any key closes it)",
		"q F10 ^C   quit",
		"",
		"slip: # slip  - ABS band  | threshold in force",
		"pres: # wheel cylinder    | line pressure",
	};
	int nl = (int)(sizeof lines / sizeof lines[0]), h = nl + 4, w = 62, y0, x0, i;
	char stats[160], rows[160];

	if (w > a->L.cols - 2)
		w = a->L.cols - 2;
	if (h > a->L.rows - 2)
		h = a->L.rows - 2;
	y0 = (a->L.rows - h) / 2;
	x0 = (a->L.cols - w) / 2;
	snprintf(stats, sizeof stats, "frame %.2f ms (sim %.2f draw %.2f, max %.1f) rate %.1fx",
	         a->frame_ms, a->sim_ms, a->draw_ms, a->frame_ms_max, a->rate);
	snprintf(rows, sizeof rows, "%zu samples kept, %zu dropped; dt_out %.3f s",
	         ring_count(a->rg), ring_dropped(a->rg), sim_params(a->s)->solver.dt_out_s);
	for (i = 0; i < h; i++)
		mvhline(y0 + i, x0, ' ', w);
	attrset(A_BOLD);
	mvaddch(y0, x0, ACS_ULCORNER);
	mvhline(y0, x0 + 1, ACS_HLINE, w - 2);
	mvaddch(y0, x0 + w - 1, ACS_URCORNER);
	mvvline(y0 + 1, x0, ACS_VLINE, h - 2);
	mvvline(y0 + 1, x0 + w - 1, ACS_VLINE, h - 2);
	mvaddch(y0 + h - 1, x0, ACS_LLCORNER);
	mvhline(y0 + h - 1, x0 + 1, ACS_HLINE, w - 2);
	mvaddch(y0 + h - 1, x0 + w - 1, ACS_LRCORNER);
	attrset(A_NORMAL);
	for (i = 0; i < nl && i < h - 4; i++)
		put(y0 + 1 + i, x0 + 2, w - 4, i == 0 ? A_BOLD : A_NORMAL, lines[i]);
	put(y0 + h - 3, x0 + 2, w - 4, A_NORMAL, stats);
	put(y0 + h - 2, x0 + 2, w - 4, A_NORMAL, rows);
}

static void draw_too_small(const tui_app *a)
{
	char l1[96], l2[96];
	int y = a->L.rows / 2 - 1;

	snprintf(l1, sizeof l1, "terminal too small: %dx%d", a->L.cols, a->L.rows);
	snprintf(l2, sizeof l2, "absim tui needs %dx%d; q quits", TUI_MIN_COLS, TUI_MIN_ROWS);
	if (y < 0)
		y = 0;
	put(y, 0, a->L.cols, A_BOLD, l1);
	if (y + 1 < a->L.rows)
		put(y + 1, 0, a->L.cols, A_NORMAL, l2);
}

static void draw(tui_app *a)
{
	double t0 = now_s();
	int k;

	erase();
	if (a->small) {
		draw_too_small(a);
	} else {
		draw_status(a);
		draw_vehicle(a);
		for (k = 0; k < 4; k++)
			draw_wheel(a, k);
		draw_car(a);
		draw_eig(a);
		draw_eigplot(a);
		draw_strip(a, 0);
		draw_strip(a, 1);
		draw_msg(a);
		draw_help_line(a);
		if (a->help)
			draw_help_overlay(a);
	}
	refresh();
	a->draw_ms += 0.1 * (1e3 * (now_s() - t0) - a->draw_ms);
	a->dirty = 0;
}

/* Lay out for the current terminal size and size the plot grids. */
static void relayout(tui_app *a)
{
	int rows, cols, k;

	getmaxyx(stdscr, rows, cols);
	a->small = tui_layout_compute(rows, cols, &a->L) != 0;
	tui_grid_free(a->g_eig);
	a->g_eig = NULL;
	for (k = 0; k < 2; k++) {
		tui_grid_free(a->g_strip[k]);
		a->g_strip[k] = NULL;
	}
	if (!a->small) {
		a->g_eig = tui_grid_new(a->L.eigplot.w, a->L.eigplot.h - 1);
		for (k = 0; k < 2; k++)
			a->g_strip[k] = tui_grid_new(a->L.strip[k].w - 7, a->L.strip[k].h - 1);
		if (!a->g_eig || !a->g_strip[0] || !a->g_strip[1])
			tui_die("out of memory");
	}
	a->dirty = 1;
}

/* ---- export and plots -------------------------------------------------- */

/* "absim-PRESET[-KIND]-YYYYmmdd-HHMMSS[-N].EXT", a name not yet taken. */
static void out_name(const tui_app *a, const char *kind, const char *ext, char *out, size_t len)
{
	char stamp[32], base[400];
	time_t now = time(NULL);
	struct tm tmv;
	int i;

	localtime_r(&now, &tmv);
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tmv);
	snprintf(base, sizeof base, "absim-%s%s%s-%s", a->preset, kind ? "-" : "", kind ? kind : "",
	         stamp);
	snprintf(out, len, "%s.%s", base, ext);
	for (i = 2; i < 100 && access(out, F_OK) == 0; i++)
		snprintf(out, len, "%s-%d.%s", base, i, ext);
}

static void export_csv(tui_app *a)
{
	char path[512], err[1024];
	size_t i, n = ring_count(a->rg);
	outfile *o;
	FILE *f;

	out_name(a, NULL, "csv", path, sizeof path);
	o = outfile_open(path, err, sizeof err);
	if (!o) {
		set_msg(a, CP_RED, "export: %s", err);
		return;
	}
	f = outfile_stream(o);
	record_csv_write_header(f);
	for (i = 0; i < n; i++) {
		if (record_csv_write_row(f, ring_at(a->rg, i)) != 0) {
			outfile_abort(o);
			set_msg(a, CP_RED, "export: a row did not fit");
			return;
		}
	}
	if (outfile_commit(o, err, sizeof err) != 0) {
		set_msg(a, CP_RED, "export: %s", err);
		return;
	}
	if (ring_dropped(a->rg))
		set_msg(a, CP_GREEN, "exported %zu rows (the first %zu were not kept) to %s", n,
		        ring_dropped(a->rg), path);
	else
		set_msg(a, CP_GREEN, "exported %zu rows to %s", n, path);
}

/* In the child: the run so far as a table, drawn by plot_render; reports
 * one line through wfd and ends with _exit (no atexit handler, no stdio
 * flush: the terminal stays the parent's). */
static void plot_child_main(tui_app *a, plot_kind kind, const char *path, int wfd)
	__attribute__((noreturn));
static void plot_child_main(tui_app *a, plot_kind kind, const char *path, int wfd)
{
	char err[1024], row[RECORD_CSV_ROW_BUFSZ], res[1200], term[64];
	size_t i, n = ring_count(a->rg);
	runtable *t;
	plot_request rq;
	plot_source src;
	int rc, devnull, window;

	signal(SIGINT, SIG_DFL);
	signal(SIGTERM, SIG_DFL);
	signal(SIGHUP, SIG_DFL);
	signal(SIGQUIT, SIG_DFL);
	setpgid(0, 0);              /* out of the terminal's foreground group */
	if (saved_stderr >= 0)
		close(saved_stderr);
	if (err_fd >= 0)
		close(err_fd);
	devnull = open("/dev/null", O_RDWR);
	if (devnull >= 0) {
		dup2(devnull, STDIN_FILENO);
		dup2(devnull, STDOUT_FILENO);
		dup2(devnull, STDERR_FILENO);
		if (devnull > STDERR_FILENO)
			close(devnull);
	}
	t = runtable_new(record_csv_header(), err, sizeof err);
	rc = t ? 0 : EXIT_IO;
	for (i = 0; t && i < n && rc == 0; i++) {
		if (record_csv_row(ring_at(a->rg, i), row, sizeof row) < 0 ||
		    runtable_append(t, row, err, sizeof err) != 0) {
			snprintf(err, sizeof err, "the run could not be tabled");
			rc = EXIT_IO;
		}
	}
	window = 0;
	if (rc == 0) {
		plot_request_init(&rq);
		src.table = t;
		src.params = sim_params(a->s);
		src.label = a->preset;
		rq.kind = kind;
		rq.src = &src;
		rq.nsrc = 1;
		rq.quiet = 1;
		window = plot_window_available(term, sizeof term);
		rq.out_path = window ? NULL : path;
		rc = plot_render(&rq, err, sizeof err);
	}
	if (rc == 0)
		snprintf(res, sizeof res, "%s%s", window ? "window " : "wrote ", window ? term : path);
	else
		snprintf(res, sizeof res, "failed: %s", err);
	if (write(wfd, res, strlen(res)) < 0)
		rc = EXIT_IO;
	close(wfd);
	runtable_free(t);
	_exit(rc);
}

static void start_plot(tui_app *a, plot_kind kind)
{
	char path[512];
	int fds[2], slot;
	pid_t pid;

	for (slot = 0; slot < MAX_PLOTS && a->plots[slot].pid > 0; slot++)
		;
	if (slot == MAX_PLOTS) {
		set_msg(a, CP_YELLOW, "plot: %d plots are still being drawn", MAX_PLOTS);
		return;
	}
	if (ring_count(a->rg) < 2) {
		set_msg(a, CP_YELLOW, "plot: nothing to plot yet");
		return;
	}
	out_name(a, plot_kind_name(kind), "png", path, sizeof path);
	if (pipe(fds) != 0) {
		set_msg(a, CP_RED, "plot: pipe: %s", strerror(errno));
		return;
	}
	fflush(NULL);
	pid = fork();
	if (pid < 0) {
		close(fds[0]);
		close(fds[1]);
		set_msg(a, CP_RED, "plot: fork: %s", strerror(errno));
		return;
	}
	if (pid == 0) {
		close(fds[0]);
		plot_child_main(a, kind, path, fds[1]);
	}
	close(fds[1]);
	fcntl(fds[0], F_SETFL, O_NONBLOCK);
	a->plots[slot].pid = pid;
	a->plots[slot].fd = fds[0];
	snprintf(a->plots[slot].kind, sizeof a->plots[slot].kind, "%s", plot_kind_name(kind));
	set_msg(a, CP_CYAN, "plot %s: drawing the run so far (t=%.2f s)...", plot_kind_name(kind),
	        a->cur.t_s);
}

static void reap_plots(tui_app *a)
{
	int i;

	for (i = 0; i < MAX_PLOTS; i++) {
		plot_child *c = &a->plots[i];
		char res[1200];
		ssize_t n;
		int status;

		if (c->pid <= 0 || waitpid(c->pid, &status, WNOHANG) != c->pid)
			continue;
		n = read(c->fd, res, sizeof res - 1);
		res[n > 0 ? n : 0] = '\0';
		close(c->fd);
		c->pid = 0;
		if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
			set_msg(a, CP_GREEN, "plot %s: %s", c->kind, res[0] ? res : "done");
		else
			set_msg(a, CP_RED, "plot %s: %s", c->kind, res[0] ? res : "failed");
	}
}

/* ---- keys -------------------------------------------------------------- */

static int live_ok(tui_app *a)
{
	if (a->done) {
		set_msg(a, CP_YELLOW, "the run is over; r restarts");
		return 0;
	}
	return 1;
}

static void restart(tui_app *a, int keep_inputs)
{
	absim_params p = a->params0;
	char err[1024];

	if (keep_inputs) {
		const absim_params *q = sim_params(a->s);

		p.mu = q->mu;
		p.maneuver.pedal_kgf = q->maneuver.pedal_kgf;
		p.abs.mode = q->abs.mode;
		p.maneuver.steer_deg = q->maneuver.steer_deg;
	}
	if (run_start(a, &p, err, sizeof err) != 0) {
		set_msg(a, CP_RED, "restart failed: %s", err);
		return;
	}
	set_msg(a, CP_GREEN, keep_inputs ? "restarted with the current inputs" : "restarted");
}

static void single_step(tui_app *a)
{
	sim_sample smp;
	sim_status st;

	if (!live_ok(a))
		return;
	a->paused = 1;
	st = sim_step(a->s, &smp);
	if (st >= 0)
		ring_push(a->rg, &smp);
	note_sample(a, &smp);
	if (st != SIM_RUNNING || sim_done(a->s))
		run_finished(a, st);
	a->goal_s = sim_time(a->s);
	a->dirty = 1;
}

static void handle_key(tui_app *a, int ch)
{
	const absim_params *p = sim_params(a->s);
	double v;

	if (a->help && ch != KEY_RESIZE && ch != 'q' && ch != KEY_F(10)) {
		a->help = 0;            /* any key closes the help */
		a->dirty = 1;
		return;
	}
	a->dirty = 1;
	switch (ch) {
	case 'q':
	case KEY_F(10):
	case 3:                     /* ^C, should the terminal pass it through */
		a->quit = 1;
		break;
	case ' ':
		if (a->done) {
			set_msg(a, CP_YELLOW, "the run is over; r restarts");
			break;
		}
		a->paused = !a->paused;
		if (!a->paused) {
			a->wall_prev = now_s();
			a->goal_s = sim_time(a->s);
		}
		break;
	case 'n':
		single_step(a);
		break;
	case '+':
	case '=':
		a->speed_idx = tui_speed_step(a->speed_idx, 1);
		set_msg(a, 0, "speed %s", tui_speed_label(a->speed_idx));
		break;
	case '-':
	case '_':
		a->speed_idx = tui_speed_step(a->speed_idx, -1);
		set_msg(a, 0, "speed %s", tui_speed_label(a->speed_idx));
		break;
	case KEY_UP:
	case KEY_DOWN:
		if (!live_ok(a))
			break;
		v = p->maneuver.pedal_kgf + (ch == KEY_UP ? PEDAL_STEP_KGF : -PEDAL_STEP_KGF);
		v = clamp_to_key(v, "maneuver", "pedal_kgf");
		sim_set_pedal_kgf(a->s, v);
		set_msg(a, 0, "pedal %.0f kgf", v);
		break;
	case KEY_LEFT:
	case KEY_RIGHT:
		if (!live_ok(a))
			break;
		v = steer_now_deg(a->s) + (ch == KEY_RIGHT ? STEER_STEP_DEG : -STEER_STEP_DEG);
		v = clamp_to_key(v, "maneuver", "steer_deg");
		sim_set_steer_deg(a->s, v);
		set_msg(a, 0, "steer %+.2f deg", v);
		break;
	case 'm':
	case 'M':
		if (!live_ok(a))
			break;
		v = p->mu + (ch == 'M' ? MU_STEP : -MU_STEP);
		v = clamp_to_key(v, "road", "mu");
		sim_set_mu(a->s, v);
		set_msg(a, 0, "mu %.2f", v);
		break;
	case 'a':
		if (!live_ok(a))
			break;
		sim_set_abs_mode(a->s, (abs_mode)(((int)p->abs.mode + 1) % ABS_NMODES));
		set_msg(a, 0, "ABS %s", abs_mode_name(sim_params(a->s)->abs.mode));
		break;
	case 'r':
		restart(a, 0);
		break;
	case 'R':
		restart(a, 1);
		break;
	case 'e':
		export_csv(a);
		break;
	case 'p':
		start_plot(a, PLOT_PHASE);
		break;
	case 'l':
		start_plot(a, PLOT_ROOTLOCUS);
		break;
	case 't':
		start_plot(a, PLOT_TIME);
		break;
	case 'j':
		start_plot(a, PLOT_PATH);
		break;
	case 'v':
		a->eig_history = !a->eig_history;
		break;
	case '?':
	case 'h':
	case KEY_F(1):
		a->help = 1;
		break;
	case KEY_RESIZE:
		relayout(a);
		break;
	case 12:                    /* ^L */
		clearok(curscr, TRUE);
		break;
	default:
		a->dirty = 0;
		break;
	}
}

/* ---- the loop ---------------------------------------------------------- */

/* getch() gives ERR on a timeout and also when read() returns 0 or fails
 * (EIO: the pty master closed without a SIGHUP).  Ask the terminal itself:
 * a hang-up or error on it, or input pending that read() cannot deliver,
 * means it is gone (issue 8 finding 8: no busy loop on a dead terminal). */
static int terminal_gone(void)
{
	struct pollfd pf = { .fd = STDIN_FILENO, .events = POLLIN };
	char c;

	if (poll(&pf, 1, 0) <= 0)
		return 0;
	if (pf.revents & (POLLHUP | POLLERR | POLLNVAL))
		return 1;
	if (pf.revents & POLLIN) {
		/* readable, yet getch() got nothing: EOF or an error if read()
		 * says so; curses reads through its own buffer, so only a read of
		 * 0 bytes or EIO counts (a real key is put back) */
		int fl = fcntl(STDIN_FILENO, F_GETFL);
		ssize_t n;

		if (fl < 0 || fcntl(STDIN_FILENO, F_SETFL, fl | O_NONBLOCK) < 0)
			return 0;
		n = read(STDIN_FILENO, &c, 1);
		int e = errno;
		fcntl(STDIN_FILENO, F_SETFL, fl);
		if (n == 1) {
			ungetch((unsigned char)c);
			return 0;
		}
		return n == 0 || (n < 0 && e != EAGAIN && e != EINTR);
	}
	return 0;
}

static void loop(tui_app *a)
{
	const double frame_s = TUI_FRAME_MS / 1000.0;
	double next = now_s();

	while (!a->quit && !a->term_lost && !sig_quit && !sig_fatal) {
		double t0 = now_s(), t1;
		int idle, ch, moved = 0;

		reap_plots(a);
		if (!a->paused && !a->done)
			moved = advance(a);
		idle = a->paused || a->done;
		if (a->msg_until < t0 && a->msg[0] && a->msg_until > 0) {
			a->msg[0] = '\0';
			a->dirty = 1;
		}
		if (!idle || a->dirty)
			draw(a);
		t1 = now_s();
		if (moved) {
			double f = 1e3 * (t1 - t0);

			a->frame_ms += 0.1 * (f - a->frame_ms);
			if (f > a->frame_ms_max)
				a->frame_ms_max = f;
			a->frames++;
		}
		while (next <= t1)
			next += frame_s;
		timeout(tui_frame_timeout_ms(t1, next, idle));
		ch = getch();
		if (ch != ERR)
			handle_key(a, ch);
		else if (terminal_gone())
			a->term_lost = 1;
	}
}

static size_t ring_size_for(const absim_params *p)
{
	double n = p->maneuver.t_end_s / p->solver.dt_out_s + 16.0;

	if (!(n >= RING_MIN))
		return RING_MIN;
	if (n > RING_MAX)
		return RING_MAX;
	return (size_t)n;
}

/* Parse: the preset (default "default") and the --set assignments; an
 * exit status, or -1 to go on. */
static int tui_parse(int argc, char **argv, const char **preset, const char **sets,
                     int *nsets)
{
	const char *val, *extra = NULL;
	opts_parser op;
	int c;

	*preset = NULL;
	opts_init(&op, &cli_tui_command, argc, argv);
	while ((c = opts_next(&op, &val)) != OPTS_DONE) {
		if (c == OPTS_HELP || c == OPTS_ERROR)
			return c == OPTS_HELP ? 0 : EXIT_USAGE;
		if (c == OPTS_POSITIONAL && *preset && !extra)
			extra = val;    /* reported after the scan: --help wins */
		else if (c == OPTS_POSITIONAL)
			*preset = val;
		else
			sets[(*nsets)++] = val;
	}
	if (extra) {
		cli_error("tui: more than one preset ('%s' and '%s')", *preset, extra);
		return EXIT_USAGE;
	}
	if (!*preset)
		*preset = "default";
	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
		cli_error("tui needs a terminal (%s is not a tty); use 'absim run PRESET' for "
		          "headless runs", !isatty(STDIN_FILENO) ? "stdin" : "stdout");
		return EXIT_USAGE;
	}
	return -1;
}

/* Load: the buffers sized for a->params0, the run started, the signal
 * handlers; 0 or an exit status with the message. */
static int tui_load(tui_app *a)
{
	char err[1024];
	int k;

	a->rg = ring_new(ring_size_for(&a->params0));
	if (a->rg) {
		/* the root locus takes three points a sample */
		size_t nscr = 3 * ring_capacity(a->rg) + 1;

		a->xs = malloc(nscr * sizeof *a->xs);
		for (k = 0; k < 3; k++)
			a->ys[k] = malloc(nscr * sizeof *a->ys[k]);
	}
	if (!a->rg || !a->xs || !a->ys[0] || !a->ys[1] || !a->ys[2]) {
		cli_error("out of memory");
		return EXIT_SIM;
	}
	a->speed_idx = TUI_SPEED_1X;
	a->slice = 4;
	if (run_start(a, &a->params0, err, sizeof err) != 0) {
		cli_error("%s: simulation failed: %s", a->preset, err);
		return EXIT_SIM;
	}
	if (install_signals() != 0) {
		cli_error("sigaction: %s", strerror(errno));
		return EXIT_SIM;
	}
	return 0;
}

/* Act: the dashboard on the terminal until the user quits. */
static int tui_act(tui_app *a)
{
	/* the terminal is ours from here to terminal_restore() */
	setlocale(LC_CTYPE, "");
	atexit(restore_at_exit);
	stderr_redirect();
	tui_screen = newterm(NULL, stdout, stdin);
	if (!tui_screen) {
		terminal_restore();
		cli_error("cannot start curses on terminal type '%s'",
		          getenv("TERM") ? getenv("TERM") : "(unset)");
		return EXIT_USAGE;
	}
	set_term(tui_screen);
	cbreak();
	noecho();
	nonl();
	intrflush(stdscr, FALSE);
	keypad(stdscr, TRUE);
	set_escdelay(25);
	curs_set(0);
	colors_init(a);
	relayout(a);
	loop(a);
	terminal_restore();
	if (a->term_lost) {
		cli_error("the terminal went away (end of input)");
		return EXIT_IO;
	}
	return 0;
}

static void tui_free(tui_app *a)
{
	int i, k;

	for (i = 0; i < MAX_PLOTS; i++)
		if (a->plots[i].pid > 0)
			close(a->plots[i].fd);   /* the children finish on their own */
	tui_grid_free(a->g_eig);
	for (k = 0; k < 2; k++)
		tui_grid_free(a->g_strip[k]);
	free(a->xs);
	for (k = 0; k < 3; k++)
		free(a->ys[k]);
	ring_free(a->rg);
	sim_free(a->s);
	free(a);
}

int cmd_tui(int argc, char **argv)
{
	const char *preset, **sets;
	int nsets = 0, rc;
	tui_app *a;

	sets = calloc((size_t)argc + 1, sizeof *sets);
	if (!sets) {
		cli_error("out of memory");
		return EXIT_SIM;
	}
	rc = tui_parse(argc, argv, &preset, sets, &nsets);
	if (rc >= 0) {
		free(sets);
		return rc;
	}
	a = calloc(1, sizeof *a);
	if (!a) {
		cli_error("out of memory");
		free(sets);
		return EXIT_SIM;
	}
	rc = cli_load_params(preset, sets, nsets, &a->params0, a->preset, sizeof a->preset);
	free(sets);
	if (rc) {
		free(a);
		return rc;
	}
	rc = tui_load(a);
	if (rc == 0)
		rc = tui_act(a);
	tui_free(a);
	if (sig_fatal) {
		int sig = sig_fatal;

		/* die of the signal, as the sender expects, terminal restored */
		signal(sig, SIG_DFL);
		raise(sig);
	}
	return rc;
}
