/*
 * test_plot.c - the run table parser (runtable.h) and the plot scripts and
 * rendering of plot.h, on a real run of the bundled preset fig3-7
 * (doc/model.md S5) and on the tire and brake models.
 *
 * The data blocks of the scripts are read back and checked against the
 * formulas they draw: the initial circle of doc/model.md 13.2, the zeta = 0.5
 * lines of 9.4, the tire peaks of 5.8 (S0) and the brake chain of 6.2 (S1).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"
#include "brake.h"
#include "cli.h"
#include "plot.h"
#include "record.h"
#include "runtable.h"
#include "sim.h"
#include "tire.h"
#include "vehicle.h"
#include "params_load.h"

#define PRESET TEST_PRESET_DIR "/fig3-7.ini"

/* ---------------------------------------------------------------- */
/* runtable                                                           */

static void test_parse_basic(void **state)
{
	static const char text[] =
		"\xEF\xBB\xBFt_s,a,b\r\n"
		"0,1.5,\r\n"
		"0.01,\"-2e-3\",7\r\n"
		"\r\n";
	char err[256] = "";
	runtable *t = runtable_parse(text, sizeof text - 1, "mem", err, sizeof err);
	(void)state;
	if (!t)
		fail_msg("%s", err);
	assert_int_equal(runtable_cols(t), 3);
	assert_int_equal((int)runtable_rows(t), 2);
	assert_int_equal(runtable_col(t, "t_s"), 0);
	assert_int_equal(runtable_col(t, "b"), 2);
	assert_int_equal(runtable_col(t, "c"), -1);
	assert_string_equal(runtable_col_name(t, 1), "a");
	assert_close(runtable_get(t, 0, 1), 1.5, 0);
	assert_true(isnan(runtable_get(t, 0, 2)));      /* empty field */
	assert_close(runtable_get(t, 1, 1), -2e-3, 0);   /* quoted field */
	assert_close(runtable_get(t, 1, 2), 7, 0);
	assert_true(isnan(runtable_get(t, 2, 0)));      /* out of range */
	assert_true(isnan(runtable_get(t, 0, 3)));
	runtable_free(t);
	runtable_free(NULL);
}

static void expect_parse_error(const char *text, const char *want)
{
	char err[256] = "";
	runtable *t = runtable_parse(text, strlen(text), "run.csv", err, sizeof err);
	if (t) {
		runtable_free(t);
		fail_msg("parsed '%s' without error", text);
	}
	if (strcmp(err, want) != 0)
		fail_msg("error '%s', expected '%s'", err, want);
}

static void test_parse_errors(void **state)
{
	(void)state;
	expect_parse_error("a,b\n1,2\n3\n", "run.csv:3: 1 fields, the header has 2");
	expect_parse_error("a,b\n1,2,3\n", "run.csv:2: 3 fields, the header has 2");
	expect_parse_error("a,b\n1,x1\n", "run.csv:2: column b: not a number: 'x1'");
	expect_parse_error("a,b\n1, 2\n", "run.csv:2: column b: not a number: ' 2'");
	expect_parse_error("a,a\n1,2\n", "run.csv:1: header: duplicate column 'a'");
	expect_parse_error("a,,c\n", "run.csv:1: header: column 2 has no name");
	expect_parse_error("a,b\n1,2\n\n3,4\n", "run.csv:3: empty line");
	expect_parse_error("a,b\n\"1,2\n", "run.csv:2: 1 fields, the header has 2");
	expect_parse_error("", "run.csv:1: empty file (no header row)");
}

static void test_append_and_load(void **state)
{
	char err[256] = "", path[] = "/tmp/absim-test-plot-XXXXXX";
	runtable *t = runtable_new("x,y", err, sizeof err);
	int fd, io = -1;
	FILE *f;
	(void)state;
	assert_non_null(t);
	assert_int_equal(runtable_append(t, "1,2\n", err, sizeof err), 0);
	assert_int_equal(runtable_append(t, "1", err, sizeof err), -1);
	assert_string_equal(err, "1 fields, the header has 2");
	assert_int_equal((int)runtable_rows(t), 1);    /* unchanged on failure */
	runtable_free(t);

	t = runtable_load("/nonexistent/run.csv", &io, err, sizeof err);
	assert_null(t);
	assert_int_equal(io, 1);
	assert_string_equal(err, "/nonexistent/run.csv: No such file or directory");

	fd = mkstemp(path);
	assert_true(fd >= 0);
	f = fdopen(fd, "w");
	assert_non_null(f);
	fputs("t_s,v\n0,1\n1,2\n2,x\n", f);
	fclose(f);
	t = runtable_load(path, &io, err, sizeof err);
	assert_null(t);
	assert_int_equal(io, 0);
	{
		char want[300];
		snprintf(want, sizeof want, "%s:4: column v: not a number: 'x'", path);
		assert_string_equal(err, want);
	}
	unlink(path);
}

/* ---------------------------------------------------------------- */
/* A real run, recorded as cmd_plot does.                             */

static runtable *run_table(const char *preset, absim_params *p)
{
	char err[1024], row[RECORD_CSV_ROW_BUFSZ];
	sim_sample smp;
	sim_status st = SIM_RUNNING;
	runtable *t;
	sim *s;

	assert_int_equal(params_load(preset, NULL, 0, p, NULL, 0), 0);
	t = runtable_new(record_csv_header(), err, sizeof err);
	assert_non_null(t);
	s = sim_new(p, err, sizeof err);
	if (!s)
		fail_msg("sim_new: %s", err);
	sim_current_sample(s, &smp);
	for (;;) {
		assert_true(record_csv_row(&smp, row, sizeof row) > 0);
		if (runtable_append(t, row, err, sizeof err) != 0)
			fail_msg("%s", err);
		if (st != SIM_RUNNING)
			break;
		st = sim_step(s, &smp);
		assert_true(st >= 0);
	}
	sim_free(s);
	assert_int_equal(runtable_cols(t), record_csv_columns());
	return t;
}

typedef struct {
	absim_params p;
	runtable *t;
} fixture;

static int setup_run(void **state)
{
	fixture *fx = calloc(1, sizeof *fx);
	if (!fx)
		return -1;
	fx->t = run_table(PRESET, &fx->p);
	*state = fx;
	return 0;
}

static int teardown_run(void **state)
{
	fixture *fx = *state;
	runtable_free(fx->t);
	free(fx);
	return 0;
}

/* The script of a request as a string (caller frees). */
static char *script_of(const plot_request *rq)
{
	char err[512] = "";
	FILE *f = tmpfile();
	long n;
	char *s;
	assert_non_null(f);
	if (plot_write_script(rq, f, err, sizeof err) != 0)
		fail_msg("plot_write_script: %s", err);
	n = ftell(f);
	assert_true(n > 0);
	s = malloc((size_t)n + 1);
	assert_non_null(s);
	rewind(f);
	assert_int_equal((long)fread(s, 1, (size_t)n, f), n);
	s[n] = '\0';
	fclose(f);
	return s;
}

/* Rows of the data block NAME (numbers only, '#' lines skipped) into
 * v[row][col], at most maxrows rows of 3 columns; returns the row count,
 * -1 if the block is absent. */
static int read_block(const char *script, const char *name, double (*v)[3], int maxrows)
{
	char head[64];
	const char *p;
	int n = 0;
	snprintf(head, sizeof head, "%s << EOD\n", name);
	p = strstr(script, head);
	if (!p)
		return -1;
	p += strlen(head);
	while (*p && strncmp(p, "EOD\n", 4) != 0) {
		const char *e = strchr(p, '\n');
		if (!e)
			break;
		if (*p != '#' && e > p && n < maxrows) {
			char *end;
			int j;
			const char *q = p;
			for (j = 0; j < 3; j++) {
				v[n][j] = strtod(q, &end);
				if (end == q)
					v[n][j] = NAN;
				q = end;
			}
			n++;
		}
		p = e + 1;
	}
	return n;
}

static long first_pedal_row(const runtable *t)
{
	int c = runtable_col(t, "pedal_N");
	size_t i;
	for (i = 0; i < runtable_rows(t); i++)
		if (runtable_get(t, i, c) > 0)
			return (long)i;
	return -1;
}

static void request(plot_request *rq, plot_source *src, plot_kind k, const fixture *fx,
                    const char *label)
{
	plot_request_init(rq);
	src->table = fx ? fx->t : NULL;
	src->params = fx ? &fx->p : NULL;
	src->label = label;
	rq->kind = k;
	rq->src = src;
	rq->nsrc = 1;
}

/* ---------------------------------------------------------------- */

static void test_path_circle(void **state)
{
	const fixture *fx = *state;
	const runtable *t = fx->t;
	plot_request rq;
	plot_source src;
	static double v[2000][3];
	char *s;
	long on = first_pedal_row(t);
	double X0, Y0, vx, vy, r0, psi, V0, chi, Rb, Cx, Cy;
	int n, i;

	request(&rq, &src, PLOT_PATH, fx, "S5");
	s = script_of(&rq);
	assert_true(on > 0);
	/* The onset is the first row with pedal force; the one before has none. */
	assert_close(runtable_get(t, (size_t)on - 1, runtable_col(t, "pedal_N")), 0, 0);
	X0 = runtable_get(t, (size_t)on, runtable_col(t, "X_m"));
	Y0 = runtable_get(t, (size_t)on, runtable_col(t, "Y_m"));
	vx = runtable_get(t, (size_t)on, runtable_col(t, "vx_mps"));
	vy = runtable_get(t, (size_t)on, runtable_col(t, "vy_mps"));
	r0 = runtable_get(t, (size_t)on, runtable_col(t, "r_radps"));
	psi = runtable_get(t, (size_t)on, runtable_col(t, "psi_rad"));
	/* doc/model.md 13.2. */
	V0 = hypot(vx, vy);
	chi = psi + atan2(vy, vx);
	Rb = V0 / r0;
	Cx = X0 - Rb * sin(chi);
	Cy = Y0 + Rb * cos(chi);
	/* S5 turns right on a 100 m circle: the centre lies to the right (+Y). */
	assert_rel(Rb, 100.0, 0.01);
	assert_true(Cy > Y0);

	n = read_block(s, "$S1_onset", v, 2000);
	assert_int_equal(n, 1);
	assert_rel(v[0][0], X0, 1e-8);
	assert_rel(v[0][1], Y0, 1e-8);

	n = read_block(s, "$S1_circle", v, 2000);
	assert_true(n > 100);
	for (i = 0; i < n; i++)
		assert_rel(hypot(v[i][0] - Cx, v[i][1] - Cy), fabs(Rb), 1e-7);
	/* The whole path is there, row for row. */
	n = read_block(s, "$S1_path", v, 2000);
	assert_int_equal(n, (int)runtable_rows(t));
	assert_rel(v[n - 1][0], runtable_get(t, runtable_rows(t) - 1, runtable_col(t, "X_m")), 1e-8);
	assert_non_null(strstr(s, "title 'initial circle'"));
	assert_non_null(strstr(s, "set title 'Trajectory and the initial circle at brake onset: S5'"));
	free(s);
}

static void test_phase_data(void **state)
{
	const fixture *fx = *state;
	const runtable *t = fx->t;
	plot_request rq;
	plot_source src;
	static double v[2000][3];
	char *s;
	long on = first_pedal_row(t);
	int n, cr = runtable_col(t, "r_radps"), cd = runtable_col(t, "rdot_radps2");
	size_t i;

	request(&rq, &src, PLOT_PHASE, fx, "S5");
	s = script_of(&rq);
	n = read_block(s, "$S1_phase", v, 2000);
	assert_int_equal(n, (int)runtable_rows(t));
	/* Columns: r, dr/dt up to the onset row, dr/dt from it on. */
	assert_true(on > 0);
	for (i = 0; i < runtable_rows(t); i++) {
		assert_rel(v[i][0], runtable_get(t, i, cr), 1e-9);
		if ((long)i <= on)
			assert_rel(v[i][1], runtable_get(t, i, cd), 1e-9);
		else
			assert_true(isnan(v[i][1]));
		if ((long)i >= on)
			assert_rel(v[i][2], runtable_get(t, i, cd), 1e-9);
		else
			assert_true(isnan(v[i][2]));
	}
	n = read_block(s, "$S1_onset", v, 2000);
	assert_int_equal(n, 1);
	assert_rel(v[0][0], runtable_get(t, (size_t)on, cr), 1e-9);
	/* r is on x (doc/model.md 9.4). */
	assert_non_null(strstr(s, "set xlabel 'yaw rate r (rad/s)'"));
	assert_non_null(strstr(s, "$S1_phase using 1:3 with lines lw 1.5 lc rgb '#1f77b4' title 'S5'"));
	assert_non_null(strstr(s, "title 'before brake onset'"));
	free(s);
}

static void test_rootlocus_window(void **state)
{
	const fixture *fx = *state;
	plot_request rq;
	plot_source src;
	static double v[8000][3];
	char *s, *xr;
	double lo, hi;
	int n;

	request(&rq, &src, PLOT_ROOTLOCUS, fx, "S5");
	s = script_of(&rq);
	/* zeta = 0.5: Im = +/- tan(60 deg) |Re|, Re < 0. */
	n = read_block(s, "$zeta", v, 8000);
	assert_int_equal(n, 4);
	assert_close(v[0][0], 0, 0);
	assert_true(v[1][0] < 0);
	assert_rel(v[1][1], tan(M_PI / 3) * fabs(v[1][0]), 1e-9);
	assert_rel(v[3][1], -tan(M_PI / 3) * fabs(v[3][0]), 1e-9);
	/* Three eigenvalues per row. */
	n = read_block(s, "$S1_eig", v, 8000);
	assert_int_equal(n, 3 * (int)runtable_rows(fx->t));
	/* The thesis window (Re -45..5, Im -5..5) at least. */
	xr = strstr(s, "set xrange [");
	assert_non_null(xr);
	assert_int_equal(sscanf(xr, "set xrange [%lf:%lf]", &lo, &hi), 2);
	assert_true(lo <= -45 && hi >= 5);
	free(s);

	/* The user's range wins. */
	rq.xmin = -10;
	rq.xmax = 1;
	s = script_of(&rq);
	assert_non_null(strstr(s, "set xrange [-10:1]"));
	free(s);
}

static void test_time_rw(void **state)
{
	const fixture *fx = *state;
	const runtable *t = fx->t;
	plot_request rq;
	plot_source src;
	static double v[2000][3];
	char *s;
	int n;

	request(&rq, &src, PLOT_TIME, fx, "S5");
	s = script_of(&rq);
	/* Columns 1 t, 2 V, 3 rw omega_fl: read the first three. */
	n = read_block(s, "$S1_time", v, 2000);
	assert_int_equal(n, (int)runtable_rows(t));
	assert_rel(v[0][1], 50 / 3.6, 1e-6);
	assert_rel(v[0][2], fx->p.vehicle.rw_m * runtable_get(t, 0, runtable_col(t, "omega_fl_radps")),
	           1e-9);
	/* Free rolling at the start: rw omega = V. */
	assert_rel(v[0][2], v[0][1], 1e-3);
	free(s);

	/* Without parameters (a CSV): rw = 0.288 m (doc/model.md 11). */
	src.params = NULL;
	s = script_of(&rq);
	read_block(s, "$S1_time", v, 2000);
	assert_rel(v[0][2], 0.288 * runtable_get(t, 0, runtable_col(t, "omega_fl_radps")), 1e-9);
	free(s);
}

static void test_tire_peaks(void **state)
{
	/* doc/model.md 5.8: alpha 0, 5, 20 deg at 3825 N, mu 0.85: peak F_B/Fz
	 * 0.881 at s 0.116, 0.831 at 0.172, 0.696 at 0.575. */
	static const struct { int block; double peak, s; } want[] = {
		{ 1, 0.881, 0.116 }, { 3, 0.831, 0.172 }, { 5, 0.696, 0.575 }
	};
	absim_params p;
	plot_request rq;
	plot_source src;
	static double v[500][3];
	char *s, name[32];
	double mu0;
	int i, j, n;
	(void)state;

	params_default(&p);
	plot_request_init(&rq);
	src.table = NULL;
	src.params = &p;
	src.label = "default";
	rq.kind = PLOT_TIRE;
	rq.src = &src;
	rq.nsrc = 1;
	s = script_of(&rq);
	mu0 = tire_mu0(&p.tire, 3825, 0.85);
	for (i = 0; i < 3; i++) {
		double best = -1, s_best = NAN;
		snprintf(name, sizeof name, "$S1_tire%d", want[i].block);
		n = read_block(s, name, v, 500);
		assert_int_equal(n, 401);
		assert_close(v[0][0], -1, 1e-12);
		assert_close(v[400][0], 1, 1e-12);
		for (j = 0; j < n; j++) {
			if (v[j][1] > best) {
				best = v[j][1];
				s_best = v[j][0];
			}
		}
		/* Grid of 0.005 in s: the peak is flat, the value within 0.002. */
		assert_close(best * mu0, want[i].peak, 0.002);
		assert_close(s_best, want[i].s, want[i].block == 5 ? 0.02 : 0.005);
	}
	/* F_L is zero at alpha 0 and odd in nothing else: at s = 0, alpha 5 deg
	 * it is the peak of the lateral curve. */
	n = read_block(s, "$S1_tire1", v, 500);
	assert_close(v[200][2], 0, 1e-12);
	free(s);
}

static void test_brake_chain(void **state)
{
	absim_params p;
	plot_request rq;
	plot_source src;
	static double v[1100][3];
	brake_line bl;
	char *s;
	int n, i, steps = 0;
	(void)state;

	params_default(&p);
	plot_request_init(&rq);
	src.table = NULL;
	src.params = &p;
	src.label = "default";
	rq.kind = PLOT_BRAKE;
	rq.src = &src;
	rq.nsrc = 1;
	s = script_of(&rq);
	n = read_block(s, "$S1_brake", v, 1100);
	assert_true(n >= 1001);
	assert_close(v[0][0], 0, 0);
	assert_close(v[0][1], 0, 0);
	assert_close(v[0][2], 0, 0);
	assert_close(v[n - 1][0], 100, 1e-9);
	brake_chain(&p.brake, 100 * ABSIM_G, &bl);
	assert_rel(v[n - 1][1], brake_torque(&p.brake, 1, bl.Plf_Pa), 1e-9);
	assert_rel(v[n - 1][2], brake_torque(&p.brake, 0, bl.Plr_Pa), 1e-9);
	/* Rear much smaller than front (thesis Fig. 3-1). */
	assert_true(v[n - 1][2] < 0.3 * v[n - 1][1]);
	/* Monotonic in pedal force; the jump-in is one vertical step. */
	for (i = 1; i < n; i++) {
		assert_true(v[i][0] >= v[i - 1][0]);
		assert_true(v[i][1] >= v[i - 1][1]);
		if (v[i][0] == v[i - 1][0])
			steps++;
	}
	assert_int_equal(steps, 1);
	assert_non_null(strstr(s, "set y2range [0:"));
	free(s);
}

static void test_request_errors(void **state)
{
	const fixture *fx = *state;
	plot_request rq;
	plot_source src;
	char err[512];
	runtable *t;
	FILE *f = tmpfile();
	(void)state;
	assert_non_null(f);

	/* A table without the columns of the kind. */
	t = runtable_parse("t_s,x\n0,1\n", strlen("t_s,x\n0,1\n"), "mem", err, sizeof err);
	assert_non_null(t);
	request(&rq, &src, PLOT_PHASE, NULL, "tiny");
	src.table = t;
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 2);
	assert_string_equal(err, "tiny: no column 'r_radps' (needed by --kind phase)");
	runtable_free(t);

	/* A run without rows. */
	t = runtable_new(record_csv_header(), err, sizeof err);
	src.table = t;
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 2);
	assert_string_equal(err, "tiny: the run has no rows");
	runtable_free(t);

	/* Tire curves need parameters. */
	request(&rq, &src, PLOT_TIRE, NULL, "csv");
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 2);
	assert_string_equal(err, "csv: --kind tire needs a preset");

	/* Unknown extension, bad size, an empty --yrange (--yrange applies to
	 * every kind). */
	request(&rq, &src, PLOT_PHASE, fx, "S5");
	rq.out_path = "/tmp/x.bmp";
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 2);
	rq.out_path = "/tmp/x.png";
	rq.width = 10;
	rq.height = 10;
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 2);
	request(&rq, &src, PLOT_TIME, fx, "S5");
	rq.ymin = 0;
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 0);
	rq.ymax = -1;
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 2);
	assert_string_equal(err, "--yrange 0:-1: the low end must be below the high end");
	/* a span past DBL_MAX: gnuplot only warned ("y axis range undefined") */
	rq.ymin = -1e308;
	rq.ymax = 1e308;
	assert_int_equal(plot_write_script(&rq, f, err, sizeof err), 2);
	assert_string_equal(err, "--yrange -1e+308:1e+308: the span overflows");
	/* the ends as given: "%.10g" printed 1:1.000000000000001 as [1:1] */
	rq.ymin = 1;
	rq.ymax = 1.000000000000001;
	{
		char *buf = NULL;
		size_t len = 0;
		FILE *g = open_memstream(&buf, &len);
		assert_non_null(g);
		assert_int_equal(plot_write_script(&rq, g, err, sizeof err), 0);
		fclose(g);
		assert_non_null(strstr(buf, "set yrange [1:1.000000000000001]"));
		free(buf);
	}
	assert_int_equal(plot_kind_needs_run(PLOT_BRAKE), 0);
	fclose(f);
}

static void test_kind_names(void **state)
{
	int k;
	plot_kind out;
	(void)state;
	for (k = 0; k < plot_kind_count(); k++) {
		const plot_kind_class *kc = plot_kind_class_of((plot_kind)k);
		assert_non_null(kc);
		assert_int_equal(plot_kind_parse(plot_kind_name((plot_kind)k), &out), 0);
		assert_int_equal((int)out, k);
		/* a kind has exactly one builder, of the kind its sources need */
		assert_true((kc->build != NULL) != (kc->build_table != NULL));
		assert_int_equal(kc->build != NULL,
		                 kc->from == PLOT_FROM_RUNS || kc->from == PLOT_FROM_PARAMS);
	}
	assert_null(plot_kinds[plot_kind_count()]);
	assert_null(plot_kind_class_of((plot_kind)plot_kind_count()));
	/* plot.h's constants name their rows */
	assert_string_equal(plot_kind_name(PLOT_PHASE), "phase");
	assert_string_equal(plot_kind_name(PLOT_ROOTLOCUS), "rootlocus");
	assert_string_equal(plot_kind_name(PLOT_TIME), "time");
	assert_string_equal(plot_kind_name(PLOT_SLIP), "slip");
	assert_string_equal(plot_kind_name(PLOT_PATH), "path");
	assert_string_equal(plot_kind_name(PLOT_TIRE), "tire");
	assert_string_equal(plot_kind_name(PLOT_BRAKE), "brake");
	assert_int_equal(plot_kind_parse("bode", &out), -1);
}

/* Big-endian 32-bit integer. */
static unsigned be32(const unsigned char *p)
{
	return ((unsigned)p[0] << 24) | ((unsigned)p[1] << 16) | ((unsigned)p[2] << 8) | p[3];
}

/* plot_render's --script (script_only, as `absim plot --script F`) and
 * plot_write_script build and write the same bytes, every kind. */
static void test_render_script_same(void **state)
{
	const fixture *fx = *state;
	plot_request rq;
	plot_source src;
	char err[512] = "", dir[] = "/tmp/absim-test-plot-XXXXXX", gp[128];

	assert_non_null(mkdtemp(dir));
	snprintf(gp, sizeof gp, "%s/s.gp", dir);
	for (int k = 0; k < plot_kind_count(); k++) {
		char *want, *got;
		long n;
		FILE *f;

		if (!plot_kinds[k]->build)
			continue;       /* a results table's kind: sweepplot.h */

		request(&rq, &src, (plot_kind)k, fx, "same");
		want = script_of(&rq);
		rq.script_path = gp;
		rq.script_only = 1;
		if (plot_render(&rq, err, sizeof err) != 0)
			fail_msg("plot_render %s: %s", plot_kind_name((plot_kind)k), err);
		f = fopen(gp, "rb");
		assert_non_null(f);
		assert_int_equal(fseek(f, 0, SEEK_END), 0);
		n = ftell(f);
		rewind(f);
		got = malloc((size_t)n + 1);
		assert_non_null(got);
		assert_int_equal((long)fread(got, 1, (size_t)n, f), n);
		got[n] = '\0';
		fclose(f);
		assert_string_equal(got, want);
		free(got);
		free(want);
	}
	unlink(gp);
	rmdir(dir);
}

/* The dashboard's use: plot the run so far, quiet, into a file. */
static void test_render_png_and_txt(void **state)
{
	const fixture *fx = *state;
	plot_request rq;
	plot_source src;
	char err[512] = "", dir[] = "/tmp/absim-test-plot-XXXXXX", png[128], txt[128];
	unsigned char head[24];
	FILE *f;
	char gp[4096];

	if (plot_find_gnuplot(gp, sizeof gp) != 0)
		fail_msg("gnuplot is not installed (Debian: gnuplot-nox)");
	assert_non_null(mkdtemp(dir));
	snprintf(png, sizeof png, "%s/so-far.png", dir);
	snprintf(txt, sizeof txt, "%s/so-far.txt", dir);

	request(&rq, &src, PLOT_PHASE, fx, "so far");
	rq.out_path = png;
	rq.width = 500;
	rq.height = 300;
	rq.quiet = 1;
	if (plot_render(&rq, err, sizeof err) != 0)
		fail_msg("plot_render: %s", err);
	f = fopen(png, "rb");
	assert_non_null(f);
	assert_int_equal((int)fread(head, 1, sizeof head, f), 24);
	fclose(f);
	assert_memory_equal(head, "\x89PNG\r\n\x1a\n", 8);
	assert_memory_equal(head + 12, "IHDR", 4);
	assert_int_equal(be32(head + 16), 500);
	assert_int_equal(be32(head + 20), 300);

	rq.out_path = txt;
	rq.width = 0;
	rq.height = 0;
	if (plot_render(&rq, err, sizeof err) != 0)
		fail_msg("plot_render: %s", err);
	f = fopen(txt, "r");
	assert_non_null(f);
	{
		char line[512];
		int lines = 0, title = 0;
		while (fgets(line, sizeof line, f)) {
			lines++;
			if (strstr(line, "Phase plane: yaw acceleration against yaw rate: so far"))
				title = 1;
		}
		assert_int_equal(lines, 35);   /* default dumb size 100x35 */
		assert_true(title);
	}
	fclose(f);

	/* A gnuplot error: exit 3, gnuplot's message in err, no file left. */
	rq.term = "nosuchterminal";
	rq.out_path = png;
	unlink(png);
	assert_int_equal(plot_render(&rq, err, sizeof err), 3);
	assert_true(strncmp(err, "gnuplot: ", 9) == 0);
	assert_int_equal(access(png, F_OK), -1);
	unlink(txt);
	assert_int_equal(rmdir(dir), 0);
}

/* In memory for the dashboard: the dumb terminal's text at a given size
 * (rows lines of cols characters, no form feed), the sixel bytes. */
static void test_render_text_and_sixel(void **state)
{
	const fixture *fx = *state;
	plot_request rq;
	plot_source src;
	char err[512] = "", *text = NULL, *six = NULL;
	size_t len = 0, slen = 0;
	char gp[4096];

	if (plot_find_gnuplot(gp, sizeof gp) != 0)
		fail_msg("gnuplot is not installed (Debian: gnuplot-nox)");
	request(&rq, &src, PLOT_SLIP, fx, "overlay");
	rq.quiet = 1;
	if (plot_render_text(&rq, 78, 20, &text, &len, err, sizeof err) != 0)
		fail_msg("plot_render_text: %s", err);
	assert_int_equal(strlen(text), len);
	assert_null(strchr(text, '\f'));
	assert_non_null(strstr(text, "Wheel slips in the ABS band"));
	{
		int lines = 0;
		const char *p = text;
		while (*p) {
			const char *e = strchr(p, '\n');
			assert_non_null(e);
			assert_int_equal((int)(e - p), 78);
			lines++;
			p = e + 1;
		}
		assert_int_equal(lines, 20);
	}
	free(text);

	/* Debian's gnuplot-nox 5.4 has sixelgd: DCS ... ST. */
	if (plot_render_sixel(&rq, 640, 400, &six, &slen, err, sizeof err) != 0)
		fail_msg("plot_render_sixel: %s", err);
	assert_true(slen > 1000);
	assert_true(six[0] == '\033' && six[1] == 'P');
	assert_non_null(memchr(six, 'q', 16));            /* the sixel introducer */
	assert_true(six[slen - 2] == '\033' && six[slen - 1] == '\\');
	free(six);

	/* plot_render_mem wants a terminal and no file. */
	rq.out_path = "/tmp/x.png";
	assert_int_equal(plot_render_mem(&rq, &text, &len, err, sizeof err), 2);
	assert_null(text);
}

/* The reply to ESC [ c. */
static void test_da1_sixel(void **state)
{
	(void)state;
	/* xterm -ti vt340, mlterm, foot: 4 among the attributes */
	assert_int_equal(plot_da1_has_sixel("\033[?63;1;2;4;6;9;15;22c", 22), 1);
	assert_int_equal(plot_da1_has_sixel("\033[?4c", 5), 1);
	assert_int_equal(plot_da1_has_sixel("\x9b?62;4c", 7), 1);
	/* tmux 3.3a, xterm default, the Linux console: no 4 */
	assert_int_equal(plot_da1_has_sixel("\033[?1;2c", 7), 0);
	assert_int_equal(plot_da1_has_sixel("\033[?62;22c", 9), 0);
	assert_int_equal(plot_da1_has_sixel("\033[?6c", 5), 0);
	assert_int_equal(plot_da1_has_sixel("\033[?14;44c", 9), 0);   /* 14, 44: not 4 */
	/* keys typed before the reply, and the last of two replies */
	assert_int_equal(plot_da1_has_sixel("ab\033[A\033[?62;4c", 14), 1);
	assert_int_equal(plot_da1_has_sixel("\033[?62;4c\033[?1;2c", 15), 0);
	/* nothing, a cut reply, not a DA1 reply */
	assert_int_equal(plot_da1_has_sixel("", 0), -1);
	assert_int_equal(plot_da1_has_sixel("\033[?62;4", 7), -1);
	assert_int_equal(plot_da1_has_sixel("\033[62;4c", 7), -1);
	assert_int_equal(plot_da1_has_sixel("\033[?6x2;4c", 9), -1);
	/* the length bounds the reply (no NUL needed) */
	assert_int_equal(plot_da1_has_sixel("\033[?4c", 4), -1);
}

/* Output names: absolute, and two within one second differ. */
static void test_unique_path(void **state)
{
	char a[512], b[512], cwd[4096], pid[32];
	(void)state;

	assert_int_equal(plot_unique_path(a, sizeof a, NULL, "fig3-7-slip", "png"), 0);
	assert_int_equal(plot_unique_path(b, sizeof b, NULL, "fig3-7-slip", "png"), 0);
	assert_true(a[0] == '/' && b[0] == '/');
	assert_string_not_equal(a, b);
	assert_non_null(getcwd(cwd, sizeof cwd));
	assert_int_equal(strncmp(a, cwd, strlen(cwd)), 0);
	snprintf(pid, sizeof pid, "-%ld-", (long)getpid());
	assert_non_null(strstr(a, pid));
	assert_non_null(strstr(a, "/absim-fig3-7-slip-"));
	assert_string_equal(a + strlen(a) - 4, ".png");
	assert_int_equal(plot_unique_path(a, sizeof a, "/tmp/", "x", "txt"), 0);
	assert_int_equal(strncmp(a, "/tmp/absim-x-", 13), 0);
	assert_int_equal(plot_unique_path(a, sizeof a, "sub", "x", "txt"), 0);
	assert_non_null(strstr(a, "/sub/absim-x-"));
	assert_int_equal(plot_unique_path(a, 20, NULL, "x", "png"), -1);   /* too long */
}

static void test_render_without_gnuplot(void **state)
{
	const fixture *fx = *state;
	plot_request rq;
	plot_source src;
	char err[512] = "", *old = getenv("PATH"), *saved = old ? strdup(old) : NULL;
	char gp[64];

	request(&rq, &src, PLOT_PHASE, fx, "S5");
	rq.out_path = "/tmp/absim-test-never.png";
	setenv("PATH", "/nonexistent", 1);
	assert_int_equal(plot_find_gnuplot(gp, sizeof gp), -1);
	assert_int_equal(plot_window_available(NULL, 0), 0);
	assert_int_equal(plot_render(&rq, err, sizeof err), 3);
	if (saved) {
		setenv("PATH", saved, 1);
		free(saved);
	}
	assert_string_equal(err, "gnuplot not found on PATH; install gnuplot (Debian: gnuplot-nox)");
	assert_int_equal(access(rq.out_path, F_OK), -1);
}

/* A stand-in gnuplot (a shell script first on PATH) that exits at once:
 * the pipe breaks while the data is written.  SIGPIPE must not kill us:
 * exit 3 with the write error; and a nonzero exit with a message gives
 * that message. */
static void write_fake(const char *path, const char *body)
{
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fprintf(f, "#!/bin/sh\n%s\n", body);
	assert_int_equal(fclose(f), 0);
	assert_int_equal(chmod(path, 0755), 0);
}

static void test_render_broken_pipe(void **state)
{
	const fixture *fx = *state;
	plot_request rq;
	plot_source src;
	char err[512] = "", dir[] = "/tmp/absim-test-plot-XXXXXX", gp[128], out[128];
	char *old = getenv("PATH"), *saved = old ? strdup(old) : NULL;
	int rc1, rc2;
	char err2[512] = "";

	assert_non_null(mkdtemp(dir));
	snprintf(gp, sizeof gp, "%s/gnuplot", dir);
	snprintf(out, sizeof out, "%s/x.png", dir);
	request(&rq, &src, PLOT_TIME, fx, "S5");   /* the largest script */
	rq.out_path = out;
	rq.quiet = 1;
	setenv("PATH", dir, 1);

	write_fake(gp, "exec 0<&-; exit 0");
	rc1 = plot_render(&rq, err, sizeof err);
	write_fake(gp, "cat >/dev/null; echo '         line 7: no such thing' >&2; exit 1");
	rc2 = plot_render(&rq, err2, sizeof err2);

	if (saved) {
		setenv("PATH", saved, 1);
		free(saved);
	}
	assert_int_equal(rc1, 3);
	assert_string_equal(err, "writing to gnuplot: Broken pipe");
	assert_int_equal(rc2, 3);
	assert_string_equal(err2, "gnuplot: line 7: no such thing");
	assert_int_equal(access(out, F_OK), -1);
	unlink(gp);
	assert_int_equal(rmdir(dir), 0);    /* no temporary file left */
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_parse_basic),
		cmocka_unit_test(test_parse_errors),
		cmocka_unit_test(test_append_and_load),
		cmocka_unit_test(test_kind_names),
		cmocka_unit_test(test_tire_peaks),
		cmocka_unit_test(test_brake_chain),
		cmocka_unit_test_setup_teardown(test_path_circle, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_phase_data, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_rootlocus_window, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_time_rw, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_request_errors, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_render_script_same, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_render_png_and_txt, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_render_text_and_sixel, setup_run, teardown_run),
		cmocka_unit_test(test_da1_sixel),
		cmocka_unit_test(test_unique_path),
		cmocka_unit_test_setup_teardown(test_render_without_gnuplot, setup_run, teardown_run),
		cmocka_unit_test_setup_teardown(test_render_broken_pipe, setup_run, teardown_run),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
