/*
 * tui_view.c - drawing the dashboard (see tui_app.h): one run or two in
 * compare mode, the wheel-focus traces, the event log, the result panel
 * and table, the help pages.  Every function shows tui_run_view() of a
 * run and its record up to that sample's time, never the sim's state, so
 * that a replay can show any recorded sample.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "abs.h"
#include "tui_app.h"
#include "tui_replay.h"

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

void tui_colors_init(tui_app *a)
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

/* ---- primitives -------------------------------------------------------- */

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

/* A grid of w x h in *g (kept when the size is right); NULL if w or h < 1. */
static tui_grid *grid_fit(tui_grid **g, int w, int h)
{
	if (w < 1 || h < 1)
		return NULL;
	if (!*g || (*g)->w != w || (*g)->h != h) {
		tui_grid_free(*g);
		*g = tui_grid_new(w, h);
	}
	if (*g)
		tui_grid_clear(*g);
	return *g;
}

static void draw_bar(const tui_app *a, int y, int x, int w, double frac,
                     double lo, double hi, double mark)
{
	char b[512];
	unsigned char c[512];
	int i;

	if (w < 1)
		return;
	if (w > (int)sizeof b - 1)
		w = (int)sizeof b - 1;
	tui_bar(b, c, w, frac, lo, hi, mark);
	mvaddch(y, x, '[');
	for (i = 0; i < w; i++)
		mvaddch(y, x + 1 + i, (chtype)(unsigned char)b[i] | cell_attr(a, c[i]));
	mvaddch(y, x + 1 + w, ']');
}

/* The slip bar: 0-30 % on three quarters of it, the band from the
 * threshold in force to lam_hi, the threshold marked. */
static void draw_slip_bar(const tui_app *a, int y, int x, int w, double slip, double thr,
                          double lam_hi)
{
	double ft = tui_slip_frac(thr);

	draw_bar(a, y, x, w, tui_slip_frac(slip), ft, isnan(thr) ? NAN : tui_slip_frac(lam_hi),
	         ft);
}

static const char *run_state(const tui_app *a, const tui_run *r)
{
	if (r->done)
		return r->st == SIM_STOPPED ? "STOP" : r->st == SIM_END ? "END" : "FAIL";
	return a->paused ? "PAUSE" : "RUN";
}

/* Samples shown with run r: up to the time of its view sample. */
static double view_t(const tui_run *r)
{
	return tui_run_view(r)->t_s;
}

/* The wheel's state in words: "no ABS", "3 dump", "1 passive", "LOCKED". */
static int wheel_state(const tui_run *r, const sim_sample *c, int k, char *buf, size_t len)
{
	const sim_wheel_sample *w = &c->w[k];
	const absim_params *p = sim_params(r->s);

	if (w->omega_radps <= TUI_EV_LOCK_RADPS && c->V_mps > 0.5) {
		snprintf(buf, len, "LOCKED");
		return -1;
	}
	if (w->phase == 0) {
		snprintf(buf, len, "no ABS");
		return 0;
	}
	if (!c->braking || w->p_line_Pa < p->abs.P_arm_Pa || w->V_mps < p->abs.V_min_mps)
		snprintf(buf, len, "%d passive", w->phase);
	else
		snprintf(buf, len, "%d %s", w->phase, sim_phase_name(r->s, w->phase));
	return w->phase;
}

/* ---- one run: status, vehicle, wheels, car, eigenvalues ---------------- */

static void draw_status(tui_app *a)
{
	const tui_run *r = &a->run[0];
	const absim_params *p = sim_params(r->s);
	tui_status st;
	char line[512];
	attr_t at = a->color ? pair_attr(a, CP_STATUS) : A_REVERSE;

	st.preset = r->preset;
	st.t_s = view_t(r);
	st.speed = tui_speed_label(a->speed_idx);
	st.state = tui_replay_state(a) ? tui_replay_state(a) : run_state(a, r);
	st.mu = p->mu;
	st.pedal_kgf = p->maneuver.pedal_kgf;
	st.steer_deg = tui_steer_now_deg(r->s);
	st.abs_mode = sim_abs_label(r->s);
	tui_status_line(line, sizeof line, a->L.cols, &st);
	attrset(at);
	mvhline(0, 0, ' ' | at, a->L.cols);
	mvaddnstr(0, 0, line, a->L.cols);
	attrset(A_NORMAL);
}

static void draw_vehicle(const tui_app *a)
{
	const sim_sample *c = tui_run_view(&a->run[0]);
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
	const tui_run *run = &a->run[0];
	const sim_sample *c = tui_run_view(run);
	const sim_wheel_sample *w = &c->w[k];
	const absim_params *p = sim_params(run->s);
	tui_rect r = a->L.wheel[k];
	int bw = a->L.bar_w, x = r.x + (k % 2 ? 1 : 0), iw = r.w - 1, ph_n;
	double thr = k < 2 ? c->slip_thr_front : c->slip_thr_rear;
	char ph[32], num[32];
	int n;
	attr_t ha = a->focus == k ? A_BOLD | A_REVERSE : A_BOLD;

	putf(r.y, x, 2, ha, "%s", absim_wheel_uc(k));
	putf(r.y, x + 3, 23, A_NORMAL, "%5.1f km/h (car %5.1f)",
	     w->omega_radps * p->vehicle.rw_m * 3.6, c->V_mps * 3.6);
	ph_n = wheel_state(run, c, k, ph, sizeof ph);
	n = (int)strlen(ph);
	put(r.y, x + iw - n, n, ph_n < 0 ? A_BOLD | A_REVERSE : phase_attr(a, ph_n), ph);
	if (iw >= 46 && w->phase != 0)
		putf(r.y, x + 27, 10, A_NORMAL, "cycles %d", w->abs_cycles);

	put(r.y + 1, x, 5, A_NORMAL, "slip");
	draw_slip_bar(a, r.y + 1, x + 5, bw, w->slip, thr, p->abs.lam_hi);
	put(r.y + 1, x + bw + 8, 6, A_NORMAL, tui_fmt(num, sizeof num, 100.0 * w->slip, 6, 1));
	put(r.y + 1, x + bw + 14, 1, A_NORMAL, "%");
	if (!isnan(thr))
		putf(r.y + 1, x + bw + 15, 5, A_BOLD, " |%s",
		     tui_fmt(num, sizeof num, 100.0 * thr, 3, 1));

	put(r.y + 2, x, 5, A_NORMAL, "pres");
	draw_bar(a, r.y + 2, x + 5, bw, w->p_Pa / run->p_scale_Pa, NAN, NAN,
	         w->p_line_Pa / run->p_scale_Pa);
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

/* The body seen from above between the wheels, axles at the wheel rows. */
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

static attr_t verdict_attr(const tui_app *a, tui_stab v)
{
	return v == TUI_STAB_STABLE ? pair_attr(a, CP_GREEN)
	     : v == TUI_STAB_SPIN ? pair_attr(a, CP_YELLOW) | A_BOLD
	     : v == TUI_STAB_UNSTABLE ? pair_attr(a, CP_RED) | A_BOLD | (a->color ? 0 : A_REVERSE)
	     : A_NORMAL;
}

static tui_stab verdict_of(tui_app *a, int j)
{
	return tui_run_verdict(&a->run[j]);
}

static void draw_eig(tui_app *a)
{
	const sim_sample *c = tui_run_view(&a->run[0]);
	const stability_result *st = &c->stab;
	tui_rect r = a->L.eig;
	tui_stab v = verdict_of(a, 0);
	char e[64], z[32];
	int i, col = 22;

	putf(r.y, r.x, r.w, A_BOLD, "Eigenvalues [1/s]");
	if (!isnan(c->t_stab_s))
		putf(r.y, r.x + col, r.w - col, A_NORMAL, "at t=%.2f s", c->t_stab_s);
	for (i = 0; i < 3; i++) {
		int in_pair = !isnan(st->re[i]) && (st->pair[0] == i || st->pair[1] == i);

		tui_fmt_eig(e, sizeof e, st->re[i], st->im[i]);
		putf(r.y + 1 + i, r.x, col, in_pair ? A_BOLD : A_NORMAL, "%c %s", in_pair ? '*' : ' ', e);
	}
	put(r.y + 1, r.x + col, r.w - col, verdict_attr(a, v), tui_stab_label(v));
	if (v == TUI_STAB_LOW_SPEED)
		put(r.y + 1, r.x + col + 10, r.w - col - 10, A_NORMAL, "(< 7.2 km/h)");
	putf(r.y + 2, r.x + col, r.w - col, A_NORMAL, "zeta_pair %s",
	     tui_fmt(z, sizeof z, st->zeta_pair, 6, 3));
	putf(r.y + 3, r.x + col, r.w - col, A_NORMAL, "spin %s  (* pair)",
	     isnan(st->pair_re_max) ? "--" : st->spin ? "yes" : "no");
}

/* Copy the kept samples of run r with t_min <= t <= its view time into the
 * scratch arrays via get() (nser series). */
static size_t collect(tui_app *a, const tui_run *r, double t_min, int nser,
                      void (*get)(const sim_sample *, double *x, double y[3]))
{
	size_t i = ring_find_time(r->rg, t_min), n = 0, cnt = ring_count(r->rg);
	double t_max = view_t(r);

	for (; i < cnt && n < a->nscr; i++) {
		const sim_sample *s = ring_at(r->rg, i);
		double y[3];
		int j;

		if (s->t_s > t_max)
			break;
		get(s, &a->xs[n], y);
		for (j = 0; j < nser; j++)
			a->ys[j][n] = y[j];
		n++;
	}
	return n;
}

/* Below this speed the eigenvalues grow like 1/V and would swamp the
 * eigenvalue plots; such instants are left out (as absim plot does). */
static int eig_shown(const sim_sample *s)
{
	return !isnan(s->t_stab_s) && s->V_mps >= TUI_STAB_V_MIN_MPS;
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
	const tui_run *run = &a->run[0];
	const sim_sample *cur = tui_run_view(run);
	tui_rect r = a->L.eigplot;
	tui_grid *g = grid_fit(&a->g_eig, r.w, r.h - 1);
	size_t n = ring_count(run->rg), i, m = 0;
	double x0, x1, y0, y1, t_max = cur->t_s;
	char l0[32], l1[32], l2[32];
	int j;

	if (!g)
		return;
	if (!a->eig_history) {
		/* root locus: every analysed instant kept, the newest marked */
		double ymax = 1.0, lo, hi, mn = NAN, mx = NAN;

		for (i = 0; i < n && m + 3 <= a->nscr; i++) {
			const sim_sample *s = ring_at(run->rg, i);

			if (s->t_s > t_max)
				break;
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
		for (i = 0; i < m; i++) {
			if (!isfinite(a->xs[i]))
				continue;
			mn = isnan(mn) ? a->xs[i] : fmin(mn, a->xs[i]);
			mx = isnan(mx) ? a->xs[i] : fmax(mx, a->xs[i]);
		}
		tui_real_window(mn, mx, &x0, &x1);
		tui_nice_range(&ymax, 1, 0.0, &lo, &hi);
		y1 = hi > ymax ? hi : ymax * 1.1;
		y0 = -y1;
		tui_plot_hline(g, 0.0, y0, y1, '-', TUI_CELL_GUIDE);
		tui_plot_vline(g, 0.0, x0, x1, ':', TUI_CELL_GUIDE);
		tui_plot_zeta_rays(g, 0.5, x0, x1, y0, y1, '.', TUI_CELL_GUIDE);
		tui_plot_points(g, a->xs, a->ys[0], m, x0, x1, y0, y1, 'o', TUI_CELL_SERIES1);
		if (!isnan(cur->t_stab_s))
			tui_plot_points(g, cur->stab.re, cur->stab.im, 3, x0, x1, y0, y1, '@',
			                TUI_CELL_CURRENT);
		putf(r.y, r.x, r.w, A_BOLD, "root locus");
		putf(r.y, r.x + 11, r.w - 11, A_NORMAL, "Re %s..%s Im +/-%s (v)",
		     num2(l0, sizeof l0, x0), num2(l1, sizeof l1, x1), num2(l2, sizeof l2, y1));
	} else {
		/* Re of the three eigenvalues against time, the whole kept run */
		double mn = INFINITY, mx = -INFINITY;

		m = collect(a, run, -INFINITY, 3, get_eig_re);
		x0 = ring_count(run->rg) ? ring_at(run->rg, 0)->t_s : 0.0;
		x1 = t_max > x0 + 1.0 ? t_max : x0 + 1.0;
		for (j = 0; j < 3; j++)
			for (i = 0; i < m; i++) {
				double v = a->ys[j][i];

				if (isfinite(v)) {
					mn = fmin(mn, v);
					mx = fmax(mx, v);
				}
			}
		tui_real_window(isfinite(mn) ? mn : NAN, isfinite(mx) ? mx : NAN, &y0, &y1);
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

/* ---- strip charts (one run, or A and B overlaid) ----------------------- */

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

/* Markers at live input changes ('!') of run r in the window. */
static void mark_inputs(tui_grid *g, const tui_run *r, double t0, double t1)
{
	size_t i = tui_events_find_time(&r->ev, t0), n = tui_events_count(&r->ev);

	for (; i < n; i++) {
		const tui_event *e = tui_events_at(&r->ev, i);

		if (e->t_s > t1)
			break;
		if (e->kind == TUI_EV_INPUT) {
			int x = tui_scale(e->t_s, t0, t1, g->w), y;

			for (y = 0; x >= 0 && y < g->h; y += 2)
				tui_grid_set(g, x, y, '!', TUI_CELL_GUIDE);
		}
	}
}

/* Channel 0 yaw rate, channel 1 speeds, in rect r with grid *gp; the last
 * STRIP_S_PER_COL x width simulated seconds. */
static void draw_strip(tui_app *a, int ch, tui_rect r, tui_grid **gp)
{
	static const char mark[2] = { '*', 'o' };
	const int lab = 7;
	const tui_run *r0 = &a->run[0];
	tui_grid *g = grid_fit(gp, r.w - lab, r.h - 1);
	double win, t1 = 0, t0, lo = INFINITY, hi = -INFINITY,
	       tb = sim_params(r0->s)->maneuver.brake_start_s;
	char l0[32], l1[32], v[2][32], title[160];
	size_t n[2];
	int j;

	if (!g)
		return;
	win = STRIP_S_PER_COL * g->w;
	for (j = 0; j < a->nrun; j++)
		t1 = fmax(t1, view_t(&a->run[j]));
	t1 = t1 > win ? t1 : win;
	t0 = t1 - win;
	/* ranges over both runs; the data of run j is collected again to plot */
	for (j = 0; j < a->nrun; j++) {
		double l, h;
		size_t i;

		n[j] = collect(a, &a->run[j], t0, 2, ch == 0 ? get_yaw : get_speed);
		if (ch == 0) {
			tui_nice_range(a->ys[0], n[j], 0.02, &l, &h);
		} else {
			double v2[2] = { 0.0, 0.0 };

			for (i = 0; i < n[j]; i++)
				if (isfinite(a->ys[0][i]) && a->ys[0][i] > v2[1])
					v2[1] = a->ys[0][i];
			tui_nice_range(v2, 2, 10.0, &l, &h);
		}
		lo = fmin(lo, l);
		hi = fmax(hi, h);
	}
	tui_plot_vline(g, tb, t0, t1, ':', TUI_CELL_GUIDE);
	if (lo < 0 && hi > 0)
		tui_plot_hline(g, 0.0, lo, hi, '-', TUI_CELL_GUIDE);
	for (j = a->nrun - 1; j >= 0; j--) {
		const tui_run *rr = &a->run[j];

		mark_inputs(g, rr, t0, t1);
		n[j] = collect(a, rr, t0, 2, ch == 0 ? get_yaw : get_speed);
		if (ch == 1 && a->nrun == 1)
			tui_plot_line(g, a->xs, a->ys[1], n[j], t0, t1, lo, hi, '.', TUI_CELL_SERIES2);
		tui_plot_line(g, a->xs, a->ys[0], n[j], t0, t1, lo, hi, mark[j],
		              j ? TUI_CELL_SERIES2 : TUI_CELL_SERIES1);
		if (ch == 0)
			tui_fmt(v[j], sizeof v[j], tui_run_view(rr)->r_radps, 7, 3);
		else
			tui_fmt(v[j], sizeof v[j], tui_run_view(rr)->V_mps * 3.6, 5, 1);
	}
	if (a->nrun == 1)
		snprintf(title, sizeof title, ch == 0 ? "yaw rate r [rad/s] %s"
		         : "speed [km/h] %s  (* car . slowest wheel)", v[0]);
	else
		snprintf(title, sizeof title, "%s A* %s  Bo %s", ch == 0 ? "yaw rate [rad/s]"
		         : "speed [km/h]", v[0], v[1]);
	put(r.y, r.x, r.w, A_BOLD, title);
	put(r.y + 1, r.x, lab - 1, A_NORMAL, tui_fmt_sig(l1, sizeof l1, hi, lab - 1, 3));
	put(r.y + r.h - 1, r.x, lab - 1, A_NORMAL, tui_fmt_sig(l0, sizeof l0, lo, lab - 1, 3));
	draw_grid(a, g, r.y + 1, r.x + lab);
}

/* ---- results ----------------------------------------------------------- */

typedef struct {
	const char *label;      /* padded to 15 */
	int prec;
	double (*get)(const summary_values *v, int k);
	int k;
} result_row;

static double rv_stop_time(const summary_values *v, int k) { (void)k; return v->stop_time_s; }
static double rv_dist(const summary_values *v, int k) { (void)k; return v->stopping_distance_m; }
static double rv_mfdd(const summary_values *v, int k) { (void)k; return v->mfdd_mps2; }
static double rv_ratio(const summary_values *v, int k) { (void)k; return v->decel_ratio; }
static double rv_yaw(const summary_values *v, int k) { (void)k; return v->yaw_rate_ratio_1s; }
static double rv_path(const summary_values *v, int k) { (void)k; return v->path_deviation_m; }
static double rv_lock(const summary_values *v, int k) { return v->lock_time_s[k]; }

static const result_row result_rows[] = {
	{ "stop time s", 3, rv_stop_time, 0 },
	{ "stop dist m", 2, rv_dist, 0 },
	{ "MFDD m/s2", 2, rv_mfdd, 0 },
	{ "decel ratio", 3, rv_ratio, 0 },
	{ "yaw ratio 1s", 3, rv_yaw, 0 },
	{ "path dev m", 2, rv_path, 0 },
	{ "lock FL s", 3, rv_lock, 0 },
	{ "lock FR s", 3, rv_lock, 1 },
	{ "lock RL s", 3, rv_lock, 2 },
	{ "lock RR s", 3, rv_lock, 3 },
};
#define N_RESULT_ROWS ((int)(sizeof result_rows / sizeof result_rows[0]))

static const char *end_word(const tui_run *r)
{
	return r->st == SIM_STOPPED ? "stopped" : r->st == SIM_END ? "reached t_end" : "failed";
}

/* The result panel of one run (rect r): the metrics of absim run --json. */
static void draw_result(const tui_app *a, tui_rect r)
{
	const tui_run *run = &a->run[0];
	const summary_values *v = tui_run_result(run);
	char num[32], line[160];
	int i, y = r.y + 1, k;

	putf(r.y, r.x, r.w, A_BOLD, "result (= absim run --json)");
	if (!v) {
		put(y, r.x, r.w, A_NORMAL, run->sum_oom ? "no metrics: out of memory"
		                                        : "no metrics: the run failed");
		return;
	}
	for (i = 0; i < 6 && y < r.y + r.h; i++, y++)
		putf(y, r.x, r.w, A_NORMAL, "%-14s %s", result_rows[i].label,
		     tui_fmt(num, sizeof num, result_rows[i].get(v, 0), 9, result_rows[i].prec));
	if (y < r.y + r.h) {
		int n = snprintf(line, sizeof line, "lock s");

		for (k = 0; k < 4; k++)
			n += snprintf(line + n, sizeof line - (size_t)n, " %s %s", absim_wheel_uc(k),
			              isnan(v->lock_time_s[k]) ? "--"
			              : tui_fmt(num, sizeof num, v->lock_time_s[k], 5, 3));
		put(y++, r.x, r.w, A_NORMAL, line);
	}
	if (y < r.y + r.h)
		putf(y++, r.x, r.w, A_NORMAL, "ABS cycles %d %d %d %d", v->abs_cycles[0],
		     v->abs_cycles[1], v->abs_cycles[2], v->abs_cycles[3]);
}

/* The result table of A and B and A - B (rect r). */
static void draw_result_table(const tui_app *a, tui_rect r)
{
	const summary_values *va = tui_run_result(&a->run[0]), *vb = tui_run_result(&a->run[1]);
	char n1[32], n2[32], n3[32];
	int i, y = r.y + 1;

	putf(r.y, r.x, r.w, A_BOLD, "%-14s %9s %9s %9s", "result", "A", "B", "A - B");
	for (i = 0; i < N_RESULT_ROWS && y < r.y + r.h; i++, y++) {
		const result_row *rw = &result_rows[i];
		double x = va ? rw->get(va, rw->k) : NAN, z = vb ? rw->get(vb, rw->k) : NAN;

		tui_fmt(n1, sizeof n1, x, 9, rw->prec);
		tui_fmt(n2, sizeof n2, z, 9, rw->prec);
		tui_fmt(n3, sizeof n3, x - z, 9, rw->prec);
		putf(y, r.x, r.w, A_NORMAL, "%-14s %s %s %s", rw->label, n1, n2, n3);
	}
}

/* ---- the wheel in focus ------------------------------------------------ */

/* Wheel acceleration (m/s^2) at ring index i of r: the ABS's (7.1) rw
 * (omega_i - omega_i-1) / dt from consecutive kept samples. */
static double wheel_accel(const tui_run *r, size_t i, int k)
{
	const sim_sample *s1, *s0;
	double dt;

	if (i == 0)
		return NAN;
	s1 = ring_at(r->rg, i);
	s0 = ring_at(r->rg, i - 1);
	dt = s1->t_s - s0->t_s;
	if (!(dt > 0))
		return NAN;
	return sim_params(r->s)->vehicle.rw_m * (s1->w[k].omega_radps - s0->w[k].omega_radps) / dt;
}

static double clampd(double v, double lo, double hi)
{
	return isnan(v) ? v : v < lo ? lo : v > hi ? hi : v;
}

/* Index of the view sample of r in its ring. */
static size_t view_index(const tui_run *r)
{
	size_t n = ring_count(r->rg);

	if (r->view >= 0 && (size_t)r->view < n)
		return (size_t)r->view;
	return n ? n - 1 : 0;
}

/* The label column of a trace: its name and top value on the first row,
 * the bottom value on the last. */
static void trace_labels(int y, int x, int h, const char *name, double hi, double lo)
{
	char b[32];

	putf(y, x, 4, A_BOLD, "%-4.4s", name);
	snprintf(b, sizeof b, "%3.2g", hi);
	put(y, x + 4, 3, A_NORMAL, b);
	if (h >= 2)
		put(y + h - 1, x, 7, A_NORMAL, tui_fmt_sig(b, sizeof b, lo, 7, 2));
}

/* Seconds a focus column covers: a whole number of controller ticks, at
 * least FOCUS_S_PER_COL (2 ticks), and enough for the w columns to show at
 * least FOCUS_MIN_S of the wheel's history (1.08 s at 80 columns, 1.38 s
 * at 100, 3 ticks a column; 2 ticks from 200 columns on). */
static double focus_s_per_col(double tick_s, int w)
{
	double n = fmax(round(FOCUS_S_PER_COL / tick_s), ceil(FOCUS_MIN_S / (w * tick_s)));

	return fmax(n, 1.0) * tick_s;
}

/* Stacked traces of wheel k of run j over the last focus_s_per_col x width
 * seconds: slip with its threshold, wheel acceleration with -a / +a,
 * pressures, valve command and phase, one column per 2 or 3 ticks. */
static void draw_focus(tui_app *a, int j, int k, tui_rect r)
{
	static const char valve_ch[5] = { 'A', 'F', 'S', 'H', 'D' };
	const int lab = 8;
	const tui_run *run = &a->run[j];
	const absim_params *p = sim_params(run->s);
	size_t iv = view_index(run), i0, i, m;
	const sim_sample *c = tui_run_view(run);
	int w = r.w - lab, avail = r.h - 3, hs, ha, hp, col, y;
	double t1, t0, g = ABSIM_G, adec = p->abs.a_dec_g, aacc = p->abs.a_acc_g;
	double alo = -2.0 * adec, ahi = 2.0 * aacc, plo = 0, phi = run->p_scale_Pa / 1e6;
	double aw, thr = k < 2 ? c->slip_thr_front : c->slip_thr_rear;
	double shi = 100 * (isnan(thr) ? 0.1 : 1.5 * thr), slo = isnan(thr) ? 0 : 100 * thr;
	double pmax = 0.5, spc;
	char b1[32], b2[32], b3[32], b4[32], ph[32];
	tui_grid *gs, *ga, *gp;

	if (w < 10 || avail < 6)
		return;
	hp = avail >= 14 ? 3 : 2;
	ha = (avail - hp) / 2;
	hs = avail - hp - ha;
	aw = wheel_accel(run, iv, k) / g;
	wheel_state(run, c, k, ph, sizeof ph);
	putf(r.y, r.x, r.w, A_BOLD,
	     "%s%s%s  slip %s%% thr %s  aw %s g (-a %.1f +a %.1f)  p %s MPa  %s",
	     a->nrun > 1 ? run->label : "", a->nrun > 1 ? " " : "", absim_wheel_uc(k),
	     tui_fmt(b1, sizeof b1, 100 * c->w[k].slip, 5, 1),
	     tui_fmt(b2, sizeof b2, 100 * thr, 4, 1), tui_fmt(b3, sizeof b3, aw, 5, 2), adec,
	     aacc, tui_fmt(b4, sizeof b4, c->w[k].p_Pa / 1e6, 4, 2), ph);
	spc = focus_s_per_col(p->solver.dt_out_s, w);
	t1 = c->t_s;
	t0 = t1 - spc * w;
	i0 = ring_find_time(run->rg, t0);
	gs = grid_fit(&a->g_focus[0], w, hs);
	ga = grid_fit(&a->g_focus[1], w, ha);
	gp = grid_fit(&a->g_focus[2], w, hp);
	if (!gs || !ga || !gp)
		return;
	/* the ranges: slip from 0 to what the window holds (at least 1.5 x
	 * the threshold, at most 30 %), aw at least -2a .. +2a (at most 5 a) */
	for (i = i0; i <= iv && i < ring_count(run->rg); i++) {
		double sl = 100 * ring_at(run->rg, i)->w[k].slip, av = wheel_accel(run, i, k) / g;

		shi = fmax(shi, fmin(sl, 30));
		slo = fmin(slo, sl);
		pmax = fmax(pmax, ring_at(run->rg, i)->w[k].p_Pa / 1e6);
		if (isfinite(av)) {
			alo = fmin(alo, fmax(av, -5 * adec));
			ahi = fmax(ahi, fmin(av, 5 * aacc));
		}
	}
	/* the wheel-cylinder pressure fills its trace (the line pressure,
	 * higher while the ABS works, is clipped at the top) */
	phi = 0.5 * ceil(1.2 * pmax / 0.5);
	/* zoomed on the band: from the lowest slip (or threshold) shown */
	shi = 5 * ceil(shi / 5);
	slo = fmax(0, 5 * floor(slo / 5));
	if (slo >= shi)
		slo = shi - 5;
	/* slip and its threshold */
	m = 0;
	for (i = i0; i <= iv && i < ring_count(run->rg) && m < a->nscr; i++, m++) {
		const sim_sample *s = ring_at(run->rg, i);

		a->xs[m] = s->t_s;
		a->ys[0][m] = clampd(100 * s->w[k].slip, slo, shi);
		a->ys[1][m] = clampd(100 * (k < 2 ? s->slip_thr_front : s->slip_thr_rear), slo, shi);
		a->ys[2][m] = clampd(wheel_accel(run, i, k) / g, alo, ahi);
		a->ys[3][m] = clampd(s->w[k].p_line_Pa / 1e6, plo, phi);
	}
	tui_plot_line(gs, a->xs, a->ys[1], m, t0, t1, slo, shi, '-', TUI_CELL_GUIDE);
	tui_plot_line(gs, a->xs, a->ys[0], m, t0, t1, slo, shi, '*', TUI_CELL_SERIES1);
	tui_plot_hline(ga, 0.0, alo, ahi, '.', TUI_CELL_GUIDE);
	tui_plot_hline(ga, -adec, alo, ahi, '-', TUI_CELL_GUIDE);
	tui_plot_hline(ga, aacc, alo, ahi, '-', TUI_CELL_GUIDE);
	tui_plot_line(ga, a->xs, a->ys[2], m, t0, t1, alo, ahi, '*', TUI_CELL_SERIES1);
	tui_plot_line(gp, a->xs, a->ys[3], m, t0, t1, plo, phi, '.', TUI_CELL_SERIES2);
	for (i = 0; i < m; i++)
		a->ys[3][i] = clampd(ring_at(run->rg, i0 + i)->w[k].p_Pa / 1e6, plo, phi);
	tui_plot_line(gp, a->xs, a->ys[3], m, t0, t1, plo, phi, '*', TUI_CELL_SERIES1);
	y = r.y + 1;
	trace_labels(y, r.x, hs, "sl%", shi, slo);
	draw_grid(a, gs, y, r.x + lab);
	y += hs;
	trace_labels(y, r.x, ha, "aw", ahi, alo);
	draw_grid(a, ga, y, r.x + lab);
	y += ha;
	trace_labels(y, r.x, hp, "MPa", phi, plo);
	draw_grid(a, gp, y, r.x + lab);
	y += hp;
	put(y, r.x, lab, A_BOLD, "valve");
	put(y + 1, r.x, lab, A_BOLD, "phase");
	/* one column per spc seconds: the valve and phase that matter */
	i = i0;
	for (col = 0; col < w; col++) {
		double ce = t0 + (col + 1) * spc;
		int vals[64], phs[64];
		size_t n = 0;

		while (i <= iv && i < ring_count(run->rg) && ring_at(run->rg, i)->t_s < ce) {
			const sim_sample *s = ring_at(run->rg, i);

			if (n < 64) {
				vals[n] = s->w[k].valve;
				phs[n] = s->w[k].phase;
				n++;
			}
			i++;
		}
		if (n) {
			int v = tui_column_pick(vals, n, "43210"), ph_c = tui_column_pick(phs, n, "43521");

			if (phs[n - 1] != 0 && v >= 0 && v < 5)
				mvaddch(y, r.x + lab + col, (chtype)valve_ch[v]);
			if (ph_c > 0)
				mvaddch(y + 1, r.x + lab + col,
				        (chtype)('0' + ph_c) | phase_attr(a, ph_c));
		}
	}
}

/* ---- the event log ----------------------------------------------------- */

static void draw_log(const tui_app *a, int j, tui_rect r)
{
	const tui_run *run = &a->run[j];
	const tui_events *ev = &run->ev;
	double tv = view_t(run);
	size_t n = tui_events_find_time(ev, tv + 1e-9), i;
	char line[160], b[32];
	int k, y, rows;

	putf(r.y, r.x, r.w, A_BOLD, "events%s%s  dump/hold/reapply/lock  (L closes)",
	     a->nrun > 1 ? " " : "", a->nrun > 1 ? run->label : "");
	/* per wheel: dumps/holds/reapplies/locks and the first dump; two
	 * wheels a row when they fit */
	y = r.y + 1;
	for (k = 0; k < 4; k++) {
		const tui_event *e = tui_events_first(ev, k, TUI_EV_DUMP);
		int wide = r.w >= 2 * 40 + 2;

		snprintf(line, sizeof line, "%s %3d/%3d/%3d/%d 1st dump %s", absim_wheel_uc(k),
		         ev->count[k + 1][TUI_EV_DUMP], ev->count[k + 1][TUI_EV_HOLD],
		         ev->count[k + 1][TUI_EV_REAPPLY], ev->count[k + 1][TUI_EV_LOCK],
		         e && e->t_s <= tv ? tui_fmt(b, sizeof b, e->t_s, 5, 3) : "--");
		if (wide)
			put(r.y + 1 + k / 2, r.x + (k % 2) * 41, 40, A_NORMAL, line);
		else
			put(r.y + 1 + k, r.x, r.w, A_NORMAL, line);
		y = wide ? r.y + 3 : r.y + 5;
	}
	rows = r.y + r.h - y;
	if (rows <= 0)
		return;
	i = n > (size_t)rows ? n - (size_t)rows : 0;
	for (; i < n; i++, y++) {
		const tui_event *e = tui_events_at(ev, i);

		putf(y, r.x, r.w, e->kind == TUI_EV_INPUT ? A_BOLD : A_NORMAL, "%8.3f %s %s",
		     e->t_s, e->wheel >= 0 ? absim_wheel_uc(e->wheel) : "--", e->text);
	}
}

/* ---- compare mode ------------------------------------------------------ */

static void draw_cstatus(const tui_app *a)
{
	const tui_run *r = &a->run[a->target == 1 ? 1 : 0];
	const absim_params *p = sim_params(r->s);
	attr_t at = a->color ? pair_attr(a, CP_STATUS) : A_REVERSE;
	const char *keys = a->target < 0 ? "A+B" : a->target == 0 ? "A" : "B";
	char line[256];
	double t = fmax(view_t(&a->run[0]), view_t(&a->run[1]));
	int state_run = !a->run[0].done || !a->run[1].done;

	if (a->C.cols >= 100)
		snprintf(line, sizeof line, "compare  t=%7.3f s  %-5s  %-5s  mu %.2f  pedal %3.0f kgf  "
		         "steer %+.2f deg  keys: %s (Tab)", t, tui_speed_label(a->speed_idx),
		         tui_replay_state(a) ? tui_replay_state(a)
		         : state_run ? (a->paused ? "PAUSE" : "RUN") : "STOP", p->mu,
		         p->maneuver.pedal_kgf, tui_steer_now_deg(r->s), keys);
	else
		snprintf(line, sizeof line, "compare t=%6.3fs %-5s %-5s mu=%.2f pedal=%.0fkgf "
		         "steer=%+.2fdeg keys=%s", t, tui_speed_label(a->speed_idx),
		         tui_replay_state(a) ? tui_replay_state(a)
		         : state_run ? (a->paused ? "PAUSE" : "RUN") : "STOP", p->mu,
		         p->maneuver.pedal_kgf, tui_steer_now_deg(r->s), keys);
	attrset(at);
	mvhline(0, 0, ' ' | at, a->C.cols);
	mvaddnstr(0, 0, line, a->C.cols);
	attrset(A_NORMAL);
}

static void draw_chead(tui_app *a, int j)
{
	const tui_run *r = &a->run[j];
	const sim_sample *c = tui_run_view(r);
	tui_rect h = a->C.head[j];
	tui_stab v = verdict_of(a, j);
	char pre[16];
	int x;

	snprintf(pre, sizeof pre, "%-12.12s", r->preset);
	putf(h.y, h.x, h.w, A_BOLD | (a->target == j ? A_REVERSE : A_NORMAL), "%s", r->label);
	x = h.x + 2;
	putf(h.y, x, h.w - 2, A_NORMAL,
	     "%s ABS %-8s t=%6.3fs V %5.1f km/h r %+6.3f", pre,
	     sim_abs_label(r->s), c->t_s, c->V_mps * 3.6, c->r_radps);
	x += 61;
	put(h.y, x, h.w - x, verdict_attr(a, v), tui_stab_label(v));
	x += 10;
	put(h.y, x, h.w - x, A_BOLD, run_state(a, r));
}

/* One wheel in one row: "FL [bar] 10.9% 3 dump    2.87MPa". */
static void draw_cwheel(const tui_app *a, int j, int k)
{
	const tui_run *r = &a->run[j];
	const sim_sample *c = tui_run_view(r);
	const sim_wheel_sample *w = &c->w[k];
	tui_rect rc = a->C.wheel[j][k];
	int bw = a->C.bar_w, x = rc.x, ph_n;
	double thr = k < 2 ? c->slip_thr_front : c->slip_thr_rear;
	char ph[32], num[32], pn[32];

	put(rc.y, x, 2, a->focus == k ? A_BOLD | A_REVERSE : A_BOLD, absim_wheel_uc(k));
	draw_slip_bar(a, rc.y, x + 3, bw, w->slip, thr, sim_params(r->s)->abs.lam_hi);
	x += 3 + bw + 2;
	putf(rc.y, x, 7, A_NORMAL, "%s%%", tui_fmt(num, sizeof num, 100 * w->slip, 6, 1));
	x += 8;
	ph_n = wheel_state(r, c, k, ph, sizeof ph);
	putf(rc.y, x, 9, ph_n < 0 ? A_BOLD | A_REVERSE : phase_attr(a, ph_n), "%-9s", ph);
	x += 10;
	if (a->C.show_p)
		putf(rc.y, x, rc.x + rc.w - x, A_NORMAL, "%sMPa",
		     tui_fmt(pn, sizeof pn, w->p_Pa / 1e6, 5, 2));
}

static void draw_compare(tui_app *a)
{
	/* replaying: the panels of the scrubbed instant, not the result */
	int j, k, done = a->run[0].done && a->run[1].done && !tui_replay_state(a);
	tui_rect left = a->C.left, right = a->C.right;

	draw_cstatus(a);
	for (j = 0; j < 2; j++) {
		draw_chead(a, j);
		for (k = 0; k < 4; k++)
			draw_cwheel(a, j, k);
	}
	if (a->focus >= 0) {
		draw_focus(a, a->target == 1 ? 1 : 0, a->focus, a->C.bottom);
		return;
	}
	if (done) {
		/* the table needs 42 columns; the speed strip takes the rest */
		left.w = 44 > left.w ? 44 : left.w;
		right.x = left.x + left.w + 1;
		right.w = a->C.cols - right.x;
		draw_result_table(a, left);
	} else {
		draw_strip(a, 0, left, &a->g_strip[0]);
	}
	if (a->show_log)
		draw_log(a, a->target == 1 ? 1 : 0, right);
	else
		draw_strip(a, 1, right, &a->g_strip[1]);
}

/* ---- the common rows ----------------------------------------------------- */

/* On a non-uniform road (split mu, segments), the friction under each wheel of run
 * A and the road ahead of its front wheels; 0 on a uniform road. */
static int draw_road(const tui_app *a, tui_rect r)
{
	const tui_run *run = &a->run[0];
	const sim_sample *c = tui_run_view(run);
	const absim_params *p = sim_params(run->s);
	double mu[4];
	char line[256];
	road rd;

	road_init(&rd, p);
	if (road_is_uniform(&rd) && rd.side[ROAD_LEFT].base == p->mu)
		return 0;
	for (int k = 0; k < 4; k++)
		mu[k] = c->w[k].mu;
	tui_road_line(line, sizeof line, r.w, mu, &rd, c->road_s_m + p->vehicle.a_m);
	put(r.y, r.x, r.w, A_NORMAL, line);
	return 1;
}

static void draw_msg(const tui_app *a, tui_rect r)
{
	int running = tui_replay_plots_running();
	if (a->msg[0] && tui_now_s() < a->msg_until)
		put(r.y, r.x, r.w, pair_attr(a, a->msg_pair) | A_BOLD, a->msg);
	else if (!a->run[0].done && draw_road(a, r))
		;                       /* the road row */
	else if (a->nrun == 1 && a->run[0].done)
		putf(r.y, r.x, r.w, A_BOLD, "%s at t=%.3f s; r restarts", end_word(&a->run[0]),
		     sim_time(a->run[0].s));
	else if (a->nrun == 2 && a->run[0].done && a->run[1].done)
		putf(r.y, r.x, r.w, A_BOLD, "A %s at t=%.3f s, B %s at t=%.3f s; r restarts both",
		     end_word(&a->run[0]), sim_time(a->run[0].s), end_word(&a->run[1]),
		     sim_time(a->run[1].s));
	if (running)
		putf(r.y, r.x + r.w - 12, 12, A_NORMAL, "plotting %d", running);
}

static void draw_help_line(const tui_app *a, tui_rect r)
{
	/* the most needed first: what does not fit is condensed, then left off */
	static const tui_key_item items[] = {
		{ "?", "Help" }, { "q", "Quit" }, { "Spc", "Pause" }, { "n", "Step" },
		{ "+-", "Speed" }, { "Up/Dn", "Pedal" }, { "Lt/Rt", "Steer" }, { "a", "ABS" },
		{ "m/M", "Mu" }, { "r", "Restart" }, { "c", "Compare" }, { "Tab", "Keys" },
		{ "1-4/w", "Focus" }, { "L", "Log" }, { "e", "CSV" }, { "p/l/t/j/s", "Plot" },
		{ ",.[]", "Replay" }, { "b", "Branch" },
	};
	int n = (int)(sizeof items / sizeof items[0]), ok[32], ol[32], i;
	attr_t key = a->color ? pair_attr(a, CP_KEY) : A_REVERSE;

	tui_key_line(items, n, r.w, ok, ol);
	for (i = 0; i < n; i++) {
		if (ok[i] < 0)
			continue;
		put(r.y, r.x + ok[i], (int)strlen(items[i].key), key, items[i].key);
		if (ol[i] >= 0)
			put(r.y, r.x + ol[i], (int)strlen(items[i].label), A_NORMAL, items[i].label);
	}
}

static const char *const help_keys[] = {
	"absim tui - keys (? again: reading the screen)",
	"Space      pause / resume",
	"n          single step: one controller tick (abs.period_s)",
	"+ -        speed factor 0.01x .. 1x .. 50x, max",
	"Up Down    pedal force +/- 5 kgf",
	"Left Right steer angle -/+ 0.1 deg",
	"a          ABS off -> fixed -> variable -> adaptive",
	"m M        road friction mu -/+ 0.05",
	"r R        restart: preset as loaded / with current inputs",
	"c          compare with ABS off (or fixed) / back to one run",
	"Tab        compare: keys act on A+B -> A -> B",
	"1-4 w 0    wheel focus FL FR RL RR, w next wheel, 0 off",
	"L          event log (dump, hold, reapply, lock, inputs)",
	"e          export the run(s) so far as CSV",
	"p l t j s  plot phase, root locus, time, path, slip on screen (Esc)",
	", . < > [ ] Home End  replay; b branches there (arrows m M a: inputs)",
	"v          eigenvalue plot: root locus / history",
	"? F1 h     help (another key closes it)     ^L  redraw",
	"q F10 ^C   quit",
};

static const char *const help_screen[] = {
	"absim tui - reading the screen",
	"slip: 0-30 % fills 3/4 of the bar; |8.0 = threshold in force,",
	"  '-' the ABS band up to lam_hi; '1 passive': ABS not armed",
	"  (line pressure < P_arm or V < V_min); LOCKED: omega <= 0.1 rad/s",
	"pres: # wheel cylinder, | line pressure",
	"STABLE    lateral-yaw pair (marked *) damped, left half plane",
	"SPIN      spin flag: pair's real part above -0.5 1/s (sigma_spin)",
	"UNSTABLE  pair's real part > 0.001 1/s: the yaw motion grows",
	"LOW SPEED below 7.2 km/h (2 m/s) the analysis is not judged",
	"  a new verdict shows once it held 5 analyses (50 ms) in a row",
	"zeta_pair damping ratio of the pair (-1: a real root > 0)",
	"focus: slip * with threshold -, wheel accel aw with -a/+a,",
	"  p * wheel . line; valve A apply F fast S slow H hold D dump",
	"  phase 1 build 2 slow 3 dump 4 reaccel 5 reapply (2 ticks/col)",
	"compare: A* and Bo overlaid; results = absim run --json",
	"strips: ':' brake onset, '!' a live input change",
};

static void draw_help_overlay(const tui_app *a)
{
	const char *const *lines = a->help == 2 ? help_screen : help_keys;
	int nl = a->help == 2 ? (int)(sizeof help_screen / sizeof help_screen[0])
	                      : (int)(sizeof help_keys / sizeof help_keys[0]);
	int rows = a->L.rows, cols = a->L.cols, h = nl + 4, w = 72, y0, x0, i;
	const tui_run *r = &a->run[0];
	char stats[160], kept[160];

	if (w > cols - 2)
		w = cols - 2;
	if (h > rows - 2)
		h = rows - 2;
	y0 = (rows - h) / 2;
	x0 = (cols - w) / 2;
	snprintf(stats, sizeof stats, "frame %.2f ms (sim %.2f draw %.2f, max %.1f) rate %.1fx",
	         a->frame_ms, a->sim_ms, a->draw_ms, a->frame_ms_max, a->rate);
	snprintf(kept, sizeof kept, "%zu samples kept (at most %zu, %.0f MiB), %zu dropped; dt %.3f s",
	         ring_count(r->rg), ring_capacity(r->rg),
	         (double)ring_capacity(r->rg) * sizeof(sim_sample) / 1048576.0, ring_dropped(r->rg),
	         sim_params(r->s)->solver.dt_out_s);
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
	put(y0 + h - 2, x0 + 2, w - 4, A_NORMAL, kept);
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

static void draw_single(tui_app *a)
{
	int k;
	tui_rect left;

	draw_status(a);
	draw_vehicle(a);
	for (k = 0; k < 4; k++)
		draw_wheel(a, k);
	draw_car(a);
	if (a->focus >= 0) {
		draw_focus(a, 0, a->focus, a->L.bottom);
		return;
	}
	left = a->L.eig;
	left.h += a->L.eigplot.h;
	if (a->run[0].done && !tui_replay_state(a)) {
		draw_result(a, left);
	} else {
		draw_eig(a);
		draw_eigplot(a);
	}
	if (a->show_log) {
		tui_rect r = a->L.strip[0];

		r.h += a->L.strip[1].h;
		draw_log(a, 0, r);
	} else {
		draw_strip(a, 0, a->L.strip[0], &a->g_strip[0]);
		draw_strip(a, 1, a->L.strip[1], &a->g_strip[1]);
	}
}

void tui_draw(tui_app *a)
{
	double t0 = tui_now_s();

	erase();
	if (a->small) {
		draw_too_small(a);
	} else {
		if (a->nrun == 2)
			draw_compare(a);
		else
			draw_single(a);
		draw_msg(a, a->L.msg);
		draw_help_line(a, a->L.help);
		tui_replay_draw(a);
		if (a->help)
			draw_help_overlay(a);
	}
	refresh();
	tui_replay_after_refresh(a);
	a->draw_ms += 0.1 * (1e3 * (tui_now_s() - t0) - a->draw_ms);
	a->dirty = 0;
}

/* Lay out for the current terminal size. */
void tui_relayout(tui_app *a)
{
	int rows, cols;

	getmaxyx(stdscr, rows, cols);
	a->small = tui_layout_compute(rows, cols, &a->L) != 0;
	tui_clayout_compute(rows, cols, &a->C);
	a->dirty = 1;
}
