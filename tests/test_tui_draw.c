/*
 * test_tui_draw.c - the dashboard's curses-free parts: layout arithmetic,
 * bars, number formatting, the status line, the speed ladder, the frame
 * clock, stability at a glance, text plots, and the sample ring.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "testutil.h"
#include "ring.h"
#include "tui_draw.h"

/* ---- layout ------------------------------------------------------------ */

static int rect_inside(tui_rect r, int rows, int cols)
{
	return r.h >= 1 && r.w >= 1 && r.y >= 0 && r.x >= 0 && r.y + r.h <= rows &&
	       r.x + r.w <= cols;
}

static int rects_overlap(tui_rect a, tui_rect b)
{
	return a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;
}

static void check_layout(int rows, int cols)
{
	tui_layout L;
	tui_rect all[13];
	int i, j, n = 0;

	assert_int_equal(tui_layout_compute(rows, cols, &L), 0);
	assert_int_equal(L.rows, rows);
	assert_int_equal(L.cols, cols);
	all[n++] = L.status;
	all[n++] = L.vehicle;
	for (i = 0; i < 4; i++)
		all[n++] = L.wheel[i];
	all[n++] = L.car;
	all[n++] = L.eig;
	all[n++] = L.eigplot;
	all[n++] = L.strip[0];
	all[n++] = L.strip[1];
	all[n++] = L.msg;
	all[n++] = L.help;
	for (i = 0; i < n; i++) {
		if (!rect_inside(all[i], rows, cols))
			fail_msg("%dx%d: rect %d (y %d x %d h %d w %d) not inside", cols, rows, i,
			         all[i].y, all[i].x, all[i].h, all[i].w);
		for (j = i + 1; j < n; j++)
			if (rects_overlap(all[i], all[j]))
				fail_msg("%dx%d: rects %d and %d overlap", cols, rows, i, j);
	}
	/* the car seen from above: FL FR over RL RR, the body in between */
	assert_int_equal(L.wheel[0].y, L.wheel[1].y);
	assert_int_equal(L.wheel[2].y, L.wheel[3].y);
	assert_true(L.wheel[0].x < L.car.x && L.car.x + L.car.w <= L.wheel[1].x);
	assert_int_equal(L.wheel[0].x, L.wheel[2].x);
	assert_int_equal(L.wheel[1].x, L.wheel[3].x);
	assert_true(L.wheel[2].y >= L.wheel[0].y + L.wheel[0].h);
	assert_int_equal(L.wheel[0].h, TUI_WHEEL_ROWS);
	/* a wheel's bar line "slip [" bar "] " value(9), one free column,
	 * fits each wheel block */
	assert_true(L.bar_w >= 10);
	for (i = 0; i < 4; i++)
		assert_true(6 + L.bar_w + 2 + 9 + 1 <= L.wheel[i].w);
	/* one-row lines span the screen, the help line is the last row */
	assert_int_equal(L.status.w, cols);
	assert_int_equal(L.help.y, rows - 1);
	assert_int_equal(L.msg.y, rows - 2);
	assert_int_equal(L.eig.h, TUI_EIG_TEXT_ROWS);
	assert_true(L.eigplot.h >= 4);
	assert_true(L.strip[0].h >= 3 && L.strip[1].h >= 3);
	assert_true(L.strip[0].w >= 30);
}

static void test_layout_sizes(void **state)
{
	(void)state;
	check_layout(24, 80);
	check_layout(30, 100);
	check_layout(25, 81);
	check_layout(24, 99);
	check_layout(60, 200);
	check_layout(100, 300);
}

static void test_layout_too_small(void **state)
{
	tui_layout L;

	(void)state;
	assert_int_equal(tui_layout_compute(24, 79, &L), -1);
	assert_int_equal(tui_layout_compute(23, 80, &L), -1);
	assert_int_equal(tui_layout_compute(5, 20, &L), -1);
	assert_int_equal(tui_layout_compute(0, 0, &L), -1);
	assert_int_equal(L.rows, 0);
}

static void test_layout_uses_room(void **state)
{
	tui_layout a, b;

	(void)state;
	assert_int_equal(tui_layout_compute(24, 80, &a), 0);
	assert_int_equal(tui_layout_compute(30, 100, &b), 0);
	/* of six more rows, two space the wheels, four go to the plots */
	assert_int_equal(b.eigplot.h - a.eigplot.h, 4);
	assert_int_equal(b.strip[0].h + b.strip[1].h - a.strip[0].h - a.strip[1].h, 4);
	assert_int_equal(b.wheel[0].y - a.wheel[0].y, 1);
	assert_int_equal(b.eig.y - (b.wheel[2].y + b.wheel[2].h), 1);
	assert_int_equal(a.eig.y, a.wheel[2].y + a.wheel[2].h);
	/* at the minimum size the plots still get room */
	assert_true(a.eigplot.h >= 6);
	assert_true(a.strip[0].h >= 5 && a.strip[1].h >= 5);
	/* twenty more columns widen the wheel bars and the plots */
	assert_true(b.bar_w > a.bar_w);
	assert_true(b.strip[0].w > a.strip[0].w);
	assert_true(b.eigplot.w > a.eigplot.w);
}

/* ---- bars -------------------------------------------------------------- */

static int count_char(const char *s, char c)
{
	int n = 0;

	for (; *s; s++)
		n += *s == c;
	return n;
}

static void test_bar_fill(void **state)
{
	char b[64];

	(void)state;
	tui_bar(b, NULL, 10, 0.5, NAN, NAN, NAN);
	assert_string_equal(b, "#####.....");
	tui_bar(b, NULL, 10, 0.0, NAN, NAN, NAN);
	assert_string_equal(b, "..........");
	tui_bar(b, NULL, 10, 1.0, NAN, NAN, NAN);
	assert_string_equal(b, "##########");
	tui_bar(b, NULL, 10, 1.7, NAN, NAN, NAN);
	assert_string_equal(b, "##########");
	tui_bar(b, NULL, 10, -0.2, NAN, NAN, NAN);
	assert_string_equal(b, "..........");
	tui_bar(b, NULL, 10, NAN, NAN, NAN, NAN);
	assert_string_equal(b, "..........");
	/* rounding: 0.26 of 10 cells is 3 cells, 0.24 is 2 */
	tui_bar(b, NULL, 10, 0.26, NAN, NAN, NAN);
	assert_int_equal(count_char(b, '#'), 3);
	tui_bar(b, NULL, 10, 0.24, NAN, NAN, NAN);
	assert_int_equal(count_char(b, '#'), 2);
	tui_bar(b, NULL, 0, 0.5, NAN, NAN, NAN);
	assert_string_equal(b, "");
}

static void test_bar_band_and_mark(void **state)
{
	char b[64];
	unsigned char c[64];
	int i;

	(void)state;
	/* 50 cells of 2 %: the band 8..30 % holds the cells whose centres
	 * (1 %, 3 %, ...) lie in it: cells 4..14; fill 50 % = cells 0..24 */
	tui_bar(b, c, 50, 0.5, 0.08, 0.30, 0.08);
	assert_int_equal((int)strlen(b), 50);
	for (i = 0; i < 50; i++) {
		unsigned char want;

		if (i == 4)
			want = TUI_CELL_MARK;
		else if (i < 4)
			want = TUI_CELL_FILL;
		else if (i <= 14)
			want = TUI_CELL_FILL_BAND;
		else if (i <= 24)
			want = TUI_CELL_FILL_HIGH;
		else
			want = TUI_CELL_EMPTY;
		if (c[i] != want)
			fail_msg("cell %d: class %d, want %d (%s)", i, c[i], want, b);
	}
	assert_int_equal(b[4], '|');
	/* unfilled band cells read '-' */
	tui_bar(b, c, 50, 0.0, 0.08, 0.30, NAN);
	assert_int_equal(count_char(b, '-'), 11);
	assert_int_equal(b[4], '-');
	assert_int_equal(b[3], '.');
	assert_int_equal(b[15], '.');
	assert_int_equal(c[10], TUI_CELL_BAND);
	/* the marker at 1 sits in the last cell, outside [0, 1] it is absent */
	tui_bar(b, NULL, 20, 0.2, NAN, NAN, 1.0);
	assert_int_equal(b[19], '|');
	assert_int_equal(count_char(b, '|'), 1);
	tui_bar(b, NULL, 20, 0.2, NAN, NAN, 1.5);
	assert_int_equal(count_char(b, '|'), 0);
	/* the marker shows over the fill */
	tui_bar(b, NULL, 20, 1.0, NAN, NAN, 0.5);
	assert_int_equal(b[10], '|');
	assert_int_equal(count_char(b, '#'), 19);
}

/* ---- numbers ----------------------------------------------------------- */

static void test_fmt(void **state)
{
	char b[32];

	(void)state;
	assert_string_equal(tui_fmt(b, sizeof b, 3.14159, 8, 3), "   3.142");
	assert_string_equal(tui_fmt(b, sizeof b, -3.14159, 8, 1), "    -3.1");
	assert_string_equal(tui_fmt(b, sizeof b, NAN, 6, 2), "    --");
	assert_string_equal(tui_fmt(b, sizeof b, INFINITY, 5, 2), "  inf");
	assert_string_equal(tui_fmt(b, sizeof b, -INFINITY, 5, 2), " -inf");
	/* fewer decimals when it does not fit */
	assert_string_equal(tui_fmt(b, sizeof b, 123456.789, 6, 2), "123457");
	assert_string_equal(tui_fmt(b, sizeof b, 99.5, 4, 2), "99.5");
	/* then exponent notation, then stars */
	assert_string_equal(tui_fmt(b, sizeof b, 1.0e12, 6, 2), " 1e+12");
	assert_string_equal(tui_fmt(b, sizeof b, -1.0e12, 3, 2), "***");
	/* no negative zero */
	assert_string_equal(tui_fmt(b, sizeof b, -0.0004, 6, 3), " 0.000");
	assert_string_equal(tui_fmt(b, sizeof b, -0.0006, 6, 3), "-0.001");
	/* width is limited by the buffer */
	assert_string_equal(tui_fmt(b, 4, 1.0, 10, 1), "1.0");
	assert_int_equal((int)strlen(tui_fmt(b, sizeof b, 0.5, 12, 4)), 12);
}

static void test_fmt_sig(void **state)
{
	char b[32];

	(void)state;
	assert_string_equal(tui_fmt_sig(b, sizeof b, 0.00314159, 8, 4), "  0.0031");
	assert_string_equal(tui_fmt_sig(b, sizeof b, -5.53124, 8, 4), "  -5.531");
	assert_string_equal(tui_fmt_sig(b, sizeof b, -12.634, 8, 4), "  -12.63");
	assert_string_equal(tui_fmt_sig(b, sizeof b, 1234.6, 8, 4), "    1235");
	assert_string_equal(tui_fmt_sig(b, sizeof b, 98765.4, 8, 4), "   98765");
	assert_string_equal(tui_fmt_sig(b, sizeof b, 0.0, 8, 4), "   0.000");
}

static void test_fmt_eig(void **state)
{
	char b[40];

	(void)state;
	assert_string_equal(tui_fmt_eig(b, sizeof b, -5.53124, 2.73412), "-5.531 +2.734j");
	assert_string_equal(tui_fmt_eig(b, sizeof b, -5.53124, -2.73412), "-5.531 -2.734j");
	assert_string_equal(tui_fmt_eig(b, sizeof b, 0.00314, 0.0), "+0.0031");
	assert_string_equal(tui_fmt_eig(b, sizeof b, -12.634, 0.0), "-12.63");
	assert_string_equal(tui_fmt_eig(b, sizeof b, -0.013, 1e-12), "-0.0130");
	assert_string_equal(tui_fmt_eig(b, sizeof b, NAN, NAN), "--");
}

/* ---- speed ladder and frame clock ------------------------------------- */

static void test_speed_ladder(void **state)
{
	int i;

	(void)state;
	assert_close(tui_speed_factor(0), 0.01, 1e-15);
	assert_close(tui_speed_factor(TUI_SPEED_1X), 1.0, 0.0);
	assert_string_equal(tui_speed_label(TUI_SPEED_1X), "1x");
	assert_string_equal(tui_speed_label(0), "0.01x");
	assert_string_equal(tui_speed_label(TUI_SPEED_COUNT - 1), "max");
	assert_true(isinf(tui_speed_factor(TUI_SPEED_COUNT - 1)));
	for (i = 1; i < TUI_SPEED_COUNT; i++)
		assert_true(tui_speed_factor(i) > tui_speed_factor(i - 1));
	assert_int_equal(tui_speed_step(TUI_SPEED_COUNT - 1, 1), TUI_SPEED_COUNT - 1);
	assert_int_equal(tui_speed_step(0, -1), 0);
	assert_int_equal(tui_speed_step(TUI_SPEED_1X, 1), TUI_SPEED_1X + 1);
	assert_int_equal(tui_speed_step(TUI_SPEED_1X, -1), TUI_SPEED_1X - 1);
	assert_int_equal(tui_speed_step(-7, 0), 0);
	assert_true(isinf(tui_speed_factor(99)));
}

static void test_frame_clock(void **state)
{
	(void)state;
	assert_int_equal(tui_frame_timeout_ms(0.0, 0.033, 0), 33);
	assert_int_equal(tui_frame_timeout_ms(0.0, 0.0101, 0), 11);
	assert_int_equal(tui_frame_timeout_ms(1.0, 0.5, 0), 0);
	assert_int_equal(tui_frame_timeout_ms(0.0, 5.0, 0), TUI_FRAME_MS);
	assert_int_equal(tui_frame_timeout_ms(0.0, 0.01, 1), TUI_IDLE_MS);
	assert_true(TUI_IDLE_MS >= 250);

	/* 1x: the goal moves with the wall clock */
	assert_close(tui_sim_goal(2.0, 2.0, 0.033, 1.0, 1.0), 2.033, 1e-12);
	assert_close(tui_sim_goal(2.0, 2.0, 0.033, 0.01, 1.0), 2.00033, 1e-12);
	/* a stall of 3 s wall at 50x is not paid back later */
	assert_close(tui_sim_goal(2.0, 2.0, 3.0, 50.0, 0.5), 2.5, 1e-12);
	/* never behind the simulation (after a single step) */
	assert_close(tui_sim_goal(2.0, 2.01, 0.001, 1.0, 1.0), 2.01, 1e-12);
	assert_close(tui_sim_goal(2.0, 2.0, -1.0, 1.0, 1.0), 2.0, 0.0);

	/* whole output steps only */
	assert_close(tui_step_target(1.0, 1.035, 0.01), 1.03, 1e-7);
	assert_true(tui_step_target(1.0, 1.035, 0.01) < 1.03);
	assert_close(tui_step_target(1.0, 1.005, 0.01), 1.0, 0.0);
	assert_close(tui_step_target(1.0, 1.01, 0.01), 1.01, 1e-7);
	assert_close(tui_step_target(1.0, 0.5, 0.01), 1.0, 0.0);
	assert_close(tui_step_target(1.0, 2.0, 0.0), 1.0, 0.0);
}

/* ---- status line ------------------------------------------------------- */

static void test_status_line(void **state)
{
	char b[256];
	tui_status st = { "default", 3.45, "1x", "RUN", 0.3, 30.0, 1.7106, "variable", NAN };
	int n;

	(void)state;
	n = tui_status_line(b, sizeof b, 100, &st);
	assert_int_equal(n, (int)strlen(b));
	assert_true(n <= 100);
	assert_non_null(strstr(b, "default  t=  3.450 s"));
	assert_non_null(strstr(b, "mu 0.30"));
	assert_non_null(strstr(b, "pedal  30 kgf"));
	assert_non_null(strstr(b, "steer +1.71 deg"));
	assert_non_null(strstr(b, "ABS variable"));

	n = tui_status_line(b, sizeof b, 80, &st);
	assert_true(n <= 80);
	assert_int_equal(n, (int)strlen(b));
	assert_non_null(strstr(b, "default "));
	assert_non_null(strstr(b, "t= 3.450s"));
	assert_non_null(strstr(b, "mu=0.30"));
	assert_non_null(strstr(b, "pedal=30kgf"));
	assert_non_null(strstr(b, "ABS=variable"));

	/* split mu: both levels, left | right, in either form */
	st.mu = 0.8;
	st.mu_right = 0.3;
	tui_status_line(b, sizeof b, 100, &st);
	assert_non_null(strstr(b, "mu 0.80|0.30  pedal"));
	n = tui_status_line(b, sizeof b, 80, &st);
	assert_true(n <= 80);
	assert_non_null(strstr(b, "mu=0.80|0.30 pedal"));
	assert_non_null(strstr(b, "ABS=variable"));
	st.mu = 0.3;
	st.mu_right = NAN;

	/* a long preset name is shortened first, every other field stays */
	st.preset = "fig3-11c-variable-threshold-on-a-slippery-road";
	st.state = "PAUSE";
	st.speed = "0.01x";
	st.pedal_kgf = 100;
	st.steer_deg = -12.25;
	n = tui_status_line(b, sizeof b, 80, &st);
	assert_true(n <= 80);
	assert_non_null(strstr(b, "~ t="));
	assert_true(strncmp(b, "fig3-11", 7) == 0);
	assert_non_null(strstr(b, "PAUSE"));
	assert_non_null(strstr(b, "0.01x"));
	assert_non_null(strstr(b, "pedal=100kgf"));
	assert_non_null(strstr(b, "steer=-12.25deg"));
	assert_non_null(strstr(b, "ABS=variable"));

	/* narrower than the fields: cut, never longer than the width */
	n = tui_status_line(b, sizeof b, 40, &st);
	assert_true(n <= 40);
	assert_int_equal(n, (int)strlen(b));
	n = tui_status_line(b, 20, 200, &st);
	assert_true(n <= 19);
}

/* ---- stability --------------------------------------------------------- */

static void test_stability_glance(void **state)
{
	stability_result st;

	(void)state;
	memset(&st, 0, sizeof st);
	st.pair_re_max = NAN;
	assert_int_equal(tui_stability(&st), TUI_STAB_UNKNOWN);
	/* the speed mode slightly positive does not make the car unstable */
	st.max_re = 0.003;
	st.pair_re_max = -5.53;
	st.spin = 0;
	assert_int_equal(tui_stability(&st), TUI_STAB_STABLE);
	st.pair_re_max = -0.2;
	st.spin = 1;
	assert_int_equal(tui_stability(&st), TUI_STAB_SPIN);
	st.pair_re_max = 0.05;
	assert_int_equal(tui_stability(&st), TUI_STAB_UNSTABLE);
	/* "zero" is |Re| < 1e-3 (doc/model.md 9.2) */
	st.pair_re_max = 0.0009;
	assert_int_equal(tui_stability(&st), TUI_STAB_SPIN);
	assert_string_equal(tui_stab_label(TUI_STAB_UNSTABLE), "UNSTABLE");
	assert_string_equal(tui_stab_label(TUI_STAB_STABLE), "STABLE");
	assert_string_equal(tui_stab_label(TUI_STAB_UNKNOWN), "--");
}

/* ---- plots ------------------------------------------------------------- */

static void test_scale_and_range(void **state)
{
	double lo, hi;
	double yaw[] = { 0.13, 0.15, NAN };
	double wide[] = { -3.0, 7.0 };
	double none[] = { NAN, INFINITY };

	(void)state;
	assert_int_equal(tui_scale(0.0, 0.0, 1.0, 10), 0);
	assert_int_equal(tui_scale(1.0, 0.0, 1.0, 10), 9);
	assert_int_equal(tui_scale(0.55, 0.0, 1.0, 10), 5);
	assert_int_equal(tui_scale(0.0999, 0.0, 1.0, 10), 0);
	assert_int_equal(tui_scale(1.01, 0.0, 1.0, 10), -1);
	assert_int_equal(tui_scale(-0.01, 0.0, 1.0, 10), -1);
	assert_int_equal(tui_scale(NAN, 0.0, 1.0, 10), -1);
	assert_int_equal(tui_scale(0.5, 1.0, 1.0, 10), -1);
	assert_int_equal(tui_scale(0.5, 0.0, 1.0, 0), -1);

	tui_nice_range(yaw, 3, 0.1, &lo, &hi);
	assert_true(lo <= 0.13 && hi >= 0.15 && hi - lo >= 0.1 - 1e-12);
	assert_true(hi - lo <= 0.3);
	tui_nice_range(wide, 2, 0.0, &lo, &hi);
	assert_close(lo, -5.0, 1e-12);
	assert_close(hi, 10.0, 1e-12);
	tui_nice_range(none, 2, 1.0, &lo, &hi);
	assert_close(lo, 0.0, 0.0);
	assert_close(hi, 1.0, 0.0);
	tui_nice_range(wide, 1, 0.0, &lo, &hi);   /* one value: a span around it */
	assert_true(lo < -3.0 && hi > -3.0);
}

static void test_real_window(void **state)
{
	double lo, hi;

	(void)state;
	/* dry road near the stop: the pair far left, the speed mode at +3e-5 */
	tui_real_window(-55.0, 3e-5, &lo, &hi);
	assert_close(lo, -60.0, 1e-12);
	assert_close(hi, 3e-5 + 0.1 * (3e-5 + 60.0), 1e-12);
	tui_real_window(-5.5, 0.2, &lo, &hi);
	assert_close(lo, -6.0, 1e-12);
	assert_close(hi, 0.2 + 0.62, 1e-12);
	tui_real_window(-3.0, 2.0, &lo, &hi);
	assert_close(lo, -3.0, 1e-12);
	assert_close(hi, 2.5, 1e-12);
	/* nothing yet, or all near zero: at least [-1, 0] and a margin */
	tui_real_window(NAN, NAN, &lo, &hi);
	assert_close(lo, -1.0, 1e-12);
	assert_close(hi, 0.1, 1e-12);
	tui_real_window(-0.01, -0.001, &lo, &hi);
	assert_true(lo <= -1.0 && hi > 0.0);
}

/* rows of column x that are set, as [*lo, *hi]; 0 if none */
static int col_rows(const tui_grid *g, int x, int *lo, int *hi)
{
	int y, any = 0;

	for (y = 0; y < g->h; y++) {
		if (tui_grid_get(g, x, y) != ' ') {
			if (!any)
				*lo = y;
			*hi = y;
			any = 1;
		}
	}
	return any;
}

static void test_plot_line_connected(void **state)
{
	tui_grid *g = tui_grid_new(20, 5);
	double x[] = { 0.0, 1.0 }, y[] = { 0.0, 1.0 };
	int c, lo = 0, hi = 0, plo = 0, phi = 0;

	(void)state;
	assert_non_null(g);
	tui_plot_line(g, x, y, 2, 0.0, 1.0, 0.0, 1.0, '*', TUI_CELL_SERIES1);
	/* from the bottom-left to the top-right corner, no gaps */
	assert_int_equal(tui_grid_get(g, 0, 4), '*');
	assert_int_equal(tui_grid_get(g, 19, 0), '*');
	for (c = 0; c < 20; c++) {
		if (!col_rows(g, c, &lo, &hi))
			fail_msg("column %d empty", c);
		if (c > 0 && (lo > phi + 1 || hi < plo - 1))
			fail_msg("gap between columns %d and %d", c - 1, c);
		plo = lo;
		phi = hi;
	}
	assert_int_equal(g->cls[4 * 20 + 0], TUI_CELL_SERIES1);
	/* outside the grid: ignored */
	tui_grid_set(g, -1, 0, 'x', 0);
	tui_grid_set(g, 20, 0, 'x', 0);
	assert_int_equal(tui_grid_get(g, 20, 0), '\0');
	tui_grid_free(g);
}

static void test_plot_line_steep_and_breaks(void **state)
{
	tui_grid *g = tui_grid_new(20, 10);
	double x[] = { 0.0, 0.04 }, y[] = { 0.0, 1.0 };
	double x3[] = { 0.0, 0.5, 1.0 }, y3[] = { 0.5, NAN, 0.5 };
	double x4[] = { 0.0, 2.0, 1.0 }, y4[] = { 0.5, 0.5, 0.5 };
	int r, n = 0, lo, hi;

	(void)state;
	/* a jump within one column fills the whole column */
	tui_plot_line(g, x, y, 2, 0.0, 1.0, 0.0, 1.0, '*', TUI_CELL_SERIES1);
	for (r = 0; r < 10; r++)
		n += tui_grid_get(g, 0, r) == '*';
	assert_int_equal(n, 10);

	/* NaN breaks the line: two lone points */
	tui_grid_clear(g);
	tui_plot_line(g, x3, y3, 3, 0.0, 1.0, 0.0, 1.0, '*', TUI_CELL_SERIES1);
	n = 0;
	for (r = 0; r < 20; r++)
		n += col_rows(g, r, &lo, &hi);
	assert_int_equal(n, 2);

	/* a point outside the window drops its segments */
	tui_grid_clear(g);
	tui_plot_line(g, x4, y4, 3, 0.0, 1.0, 0.0, 1.0, '*', TUI_CELL_SERIES1);
	n = 0;
	for (r = 0; r < 20; r++)
		n += col_rows(g, r, &lo, &hi);
	assert_int_equal(n, 2);
	tui_grid_free(g);
}

static void test_plot_axes_and_points(void **state)
{
	tui_grid *g = tui_grid_new(11, 5);
	double px[] = { -1.0, 1.0, 5.0 }, py[] = { -1.0, 1.0, 0.0 };
	int x, y;

	(void)state;
	tui_plot_hline(g, 0.0, -1.0, 1.0, '-', TUI_CELL_GUIDE);
	for (x = 0; x < 11; x++)
		assert_int_equal(tui_grid_get(g, x, 2), '-');
	tui_plot_vline(g, 0.0, -1.0, 1.0, '|', TUI_CELL_GUIDE);
	for (y = 0; y < 5; y++)
		assert_int_equal(tui_grid_get(g, 5, y), '|');
	tui_plot_hline(g, 3.0, -1.0, 1.0, '=', TUI_CELL_GUIDE);   /* outside */
	for (y = 0; y < 5; y++)
		for (x = 0; x < 11; x++)
			assert_true(tui_grid_get(g, x, y) != '=');
	tui_plot_points(g, px, py, 3, -1.0, 1.0, -1.0, 1.0, 'o', TUI_CELL_CURRENT);
	assert_int_equal(tui_grid_get(g, 0, 4), 'o');
	assert_int_equal(tui_grid_get(g, 10, 0), 'o');
	tui_grid_free(g);
}

static void test_plot_zeta_rays(void **state)
{
	tui_grid *g = tui_grid_new(48, 20);
	double x0 = -10, x1 = 2, y0 = -5, y1 = 5, k = tan(acos(0.5));
	int x, y, up = 0, down = 0, found = 0, dx, dy;

	(void)state;
	tui_plot_zeta_rays(g, 0.5, x0, x1, y0, y1, '.', TUI_CELL_GUIDE);
	for (y = 0; y < g->h; y++) {
		for (x = 0; x < g->w; x++) {
			double re_lo = x0 + (double)x / g->w * (x1 - x0);

			if (tui_grid_get(g, x, y) != '.')
				continue;
			/* only in the left half plane */
			assert_true(re_lo < 0);
			if (y < g->h / 2)
				up++;
			else
				down++;
		}
	}
	assert_true(up > 5);
	assert_int_equal(up, down);   /* symmetric about the real axis */
	/* the point Re = -2, Im = 2 tan 60 deg lies on the ray */
	x = tui_scale(-2.0, x0, x1, g->w);
	y = g->h - 1 - tui_scale(2.0 * k, y0, y1, g->h);
	for (dx = -1; dx <= 1; dx++)
		for (dy = -1; dy <= 1; dy++)
			found |= tui_grid_get(g, x + dx, y + dy) == '.';
	assert_true(found);
	/* rays do not overwrite what is there */
	tui_grid_clear(g);
	tui_plot_hline(g, 0.0, y0, y1, '-', TUI_CELL_GUIDE);
	tui_grid_set(g, x, y, '@', TUI_CELL_CURRENT);
	tui_plot_zeta_rays(g, 0.5, x0, x1, y0, y1, '.', TUI_CELL_GUIDE);
	assert_int_equal(tui_grid_get(g, x, y), '@');
	tui_grid_free(g);
}

/* ---- ring -------------------------------------------------------------- */

static void test_ring(void **state)
{
	ring *r = ring_new(3);
	sim_sample smp;
	int i;

	(void)state;
	assert_non_null(r);
	memset(&smp, 0, sizeof smp);
	assert_int_equal(ring_count(r), 0);
	assert_null(ring_last(r));
	assert_null(ring_at(r, 0));
	assert_int_equal(ring_find_time(r, 0.0), 0);
	for (i = 0; i < 5; i++) {
		smp.t_s = i;
		smp.vx_mps = 10.0 * i;
		if (i % 2)
			ring_push(r, &smp);
		else
			ring_sink(r, &smp);
	}
	assert_int_equal(ring_capacity(r), 3);
	assert_int_equal(ring_count(r), 3);
	assert_int_equal(ring_dropped(r), 2);
	assert_close(ring_at(r, 0)->t_s, 2.0, 0.0);
	assert_close(ring_at(r, 1)->vx_mps, 30.0, 0.0);
	assert_close(ring_last(r)->t_s, 4.0, 0.0);
	assert_null(ring_at(r, 3));
	assert_int_equal(ring_find_time(r, 2.5), 1);
	assert_int_equal(ring_find_time(r, 3.0), 1);
	assert_int_equal(ring_find_time(r, -1.0), 0);
	assert_int_equal(ring_find_time(r, 10.0), 3);
	ring_clear(r);
	assert_int_equal(ring_count(r), 0);
	assert_int_equal(ring_dropped(r), 0);
	assert_null(ring_last(r));
	smp.t_s = 7.0;
	ring_push(r, &smp);
	assert_close(ring_at(r, 0)->t_s, 7.0, 0.0);
	ring_free(r);
	ring_free(NULL);

	r = ring_new(0);
	assert_non_null(r);
	assert_int_equal(ring_capacity(r), 1);
	ring_push(r, &smp);
	smp.t_s = 8.0;
	ring_push(r, &smp);
	assert_int_equal(ring_count(r), 1);
	assert_close(ring_last(r)->t_s, 8.0, 0.0);
	ring_free(r);
}

/* ---- slip scale, verdict, key line, columns, compare layout ----------- */

static void test_slip_frac(void **state)
{
	(void)state;
	assert_close(tui_slip_frac(0.0), 0.0, 0.0);
	assert_close(tui_slip_frac(0.30), 0.75, 1e-12);
	assert_close(tui_slip_frac(1.0), 1.0, 0.0);
	assert_close(tui_slip_frac(0.65), 0.875, 1e-12);
	assert_close(tui_slip_frac(-0.2), 0.0, 0.0);
	assert_close(tui_slip_frac(2.0), 1.0, 0.0);
	assert_true(isnan(tui_slip_frac(NAN)));
	/* on a 16-cell bar, 5 % and 10 % slip differ by two cells, not one */
	{
		char b1[32], b2[32];

		tui_bar(b1, NULL, 16, tui_slip_frac(0.05), NAN, NAN, NAN);
		tui_bar(b2, NULL, 16, tui_slip_frac(0.10), NAN, NAN, NAN);
		assert_int_equal((int)(strchr(b2, '.') - b2) - (int)(strchr(b1, '.') - b1), 2);
	}
	/* monotone */
	for (double x = 0; x < 1; x += 0.01)
		assert_true(tui_slip_frac(x + 0.01) > tui_slip_frac(x));
}

static void stab(stability_result *st, double pair_re, int spin)
{
	memset(st, 0, sizeof *st);
	st->pair_re_max = pair_re;
	st->spin = spin;
}

static void test_verdict_hysteresis(void **state)
{
	tui_verdict v;
	stability_result st;
	double t = 0;
	int i;

	(void)state;
	tui_verdict_reset(&v);
	stab(&st, -2.0, 0);
	assert_int_equal(tui_verdict_update(&v, &st, t += 0.01, 10.0), TUI_STAB_STABLE);
	/* one sample of SPIN does not flip it, nor TUI_STAB_HOLD - 1 */
	stab(&st, -0.1, 1);
	for (i = 0; i < TUI_STAB_HOLD - 1; i++)
		assert_int_equal(tui_verdict_update(&v, &st, t += 0.01, 10.0), TUI_STAB_STABLE);
	/* the same analysis again counts once */
	assert_int_equal(tui_verdict_update(&v, &st, t, 10.0), TUI_STAB_STABLE);
	assert_int_equal(tui_verdict_update(&v, &st, t += 0.01, 10.0), TUI_STAB_SPIN);
	/* alternating SPIN / UNSTABLE never shows UNSTABLE */
	for (i = 0; i < 20; i++) {
		stab(&st, i % 2 ? -0.1 : 0.5, i % 2);
		assert_int_equal(tui_verdict_update(&v, &st, t += 0.01, 10.0), TUI_STAB_SPIN);
	}
	/* low speed at once, then judged again above it */
	assert_int_equal(tui_verdict_update(&v, &st, t += 0.01, TUI_STAB_V_MIN_MPS - 0.1),
	                 TUI_STAB_LOW_SPEED);
	assert_string_equal(tui_stab_label(TUI_STAB_LOW_SPEED), "LOW SPEED");
	stab(&st, -2.0, 0);
	assert_int_equal(tui_verdict_update(&v, &st, t += 0.01, 10.0), TUI_STAB_STABLE);
	assert_int_equal(tui_verdict_update(&v, &st, NAN, 10.0), TUI_STAB_STABLE);
}

static void test_key_line(void **state)
{
	static const tui_key_item it[] = {
		{ "?", "Help" }, { "q", "Quit" }, { "Spc", "Pause" }, { "n", "Step" },
		{ "+-", "Speed" }, { "Up/Dn", "Pedal" }, { "c", "Compare" }, { "L", "Log" },
	};
	int ok[8], ol[8], len, i;

	(void)state;
	/* everything fits */
	len = tui_key_line(it, 8, 200, ok, ol);
	assert_int_equal(len, (int)strlen("?Help qQuit SpcPause nStep +-Speed Up/DnPedal cCompare LLog"));
	for (i = 0; i < 8; i++)
		assert_true(ok[i] >= 0 && ol[i] >= 0);
	/* labels go from the end first */
	len = tui_key_line(it, 8, 50, ok, ol);
	assert_true(len <= 50);
	assert_true(ol[7] < 0 && ol[0] >= 0 && ol[1] >= 0 && ol[2] >= 0);
	for (i = 0; i < 8; i++)
		assert_true(ok[i] >= 0);
	/* items go from the end; ?Help stays */
	len = tui_key_line(it, 8, 16, ok, ol);
	assert_true(len <= 16);
	assert_int_equal(ok[0], 0);
	assert_int_equal(ol[0], 1);
	assert_true(ok[7] < 0);
	len = tui_key_line(it, 8, 3, ok, ol);
	assert_int_equal(ok[0], 0);
	assert_true(len <= 3);
}

static void test_column_pick(void **state)
{
	int a[] = { 2, 3, 3, 4 }, b[] = { 5, 2, 2 }, c[] = { 1, 1 };

	(void)state;
	assert_int_equal(tui_column_pick(a, 4, "43521"), 4);
	assert_int_equal(tui_column_pick(a, 3, "43521"), 3);
	assert_int_equal(tui_column_pick(b, 3, "43521"), 5);
	assert_int_equal(tui_column_pick(c, 2, "43521"), 1);
	assert_int_equal(tui_column_pick(c, 2, "4"), 1);
	assert_int_equal(tui_column_pick(c, 0, "4"), -1);
}

static void test_clayout(void **state)
{
	static const int sizes[][2] = { { 24, 80 }, { 30, 100 }, { 50, 200 } };
	size_t s;

	(void)state;
	for (s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
		tui_clayout L;
		tui_rect all[16];
		int rows = sizes[s][0], cols = sizes[s][1], n = 0, i, j, k;

		assert_int_equal(tui_clayout_compute(rows, cols, &L), 0);
		all[n++] = L.status;
		for (j = 0; j < 2; j++) {
			all[n++] = L.head[j];
			for (k = 0; k < 4; k++)
				all[n++] = L.wheel[j][k];
		}
		all[n++] = L.left;
		all[n++] = L.right;
		all[n++] = L.msg;
		all[n++] = L.help;
		for (i = 0; i < n; i++) {
			assert_true(rect_inside(all[i], rows, cols));
			for (j = i + 1; j < n; j++)
				assert_false(rects_overlap(all[i], all[j]));
		}
		/* a slip bar that resolves the band; the result table's 10 rows */
		assert_true(L.bar_w >= 14);
		assert_true(L.left.h >= 11);
		assert_int_equal(L.show_p, cols >= 100);
		/* one row per wheel: "FL [" bar "] 100.0% 5 reapply" (+ pressure) */
		assert_true(3 + L.bar_w + 2 + 8 + 10 + (L.show_p ? 9 : 0) <= L.wheel[0][0].w + 1);
	}
	{
		tui_clayout L;

		assert_int_equal(tui_clayout_compute(23, 80, &L), -1);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_layout_sizes),
		cmocka_unit_test(test_layout_too_small),
		cmocka_unit_test(test_layout_uses_room),
		cmocka_unit_test(test_bar_fill),
		cmocka_unit_test(test_bar_band_and_mark),
		cmocka_unit_test(test_fmt),
		cmocka_unit_test(test_fmt_sig),
		cmocka_unit_test(test_fmt_eig),
		cmocka_unit_test(test_speed_ladder),
		cmocka_unit_test(test_frame_clock),
		cmocka_unit_test(test_status_line),
		cmocka_unit_test(test_stability_glance),
		cmocka_unit_test(test_scale_and_range),
		cmocka_unit_test(test_real_window),
		cmocka_unit_test(test_plot_line_connected),
		cmocka_unit_test(test_plot_line_steep_and_breaks),
		cmocka_unit_test(test_plot_axes_and_points),
		cmocka_unit_test(test_plot_zeta_rays),
		cmocka_unit_test(test_ring),
		cmocka_unit_test(test_slip_frac),
		cmocka_unit_test(test_verdict_hysteresis),
		cmocka_unit_test(test_key_line),
		cmocka_unit_test(test_column_pick),
		cmocka_unit_test(test_clayout),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
