/*
 * test_design.c - sweep designs: --vary parsing and checking, grid order,
 * Latin hypercube strata and seeds, --cases files, the case cap.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "testutil.h"
#include "design.h"
#include "params.h"
#include "preset.h"

static absim_params base;

static int setup(void **state)
{
	(void)state;
	test_load("default", NULL, &base);
	return 0;
}

static design *mk(const char *const *varies)
{
	char err[1024];
	design *d = design_new(&base);
	assert_non_null(d);
	for (int i = 0; varies[i]; i++) {
		int rc = design_add_vary(d, varies[i], err, sizeof err);
		if (rc != 0)
			fail_msg("%s: %s", varies[i], err);
	}
	return d;
}

static void assert_value(const design *d, long id, int k, const char *want)
{
	char buf[256];
	assert_string_equal(design_value(d, id, k, buf, sizeof buf), want);
}

static void test_grid_order(void **state)
{
	const char *v[] = { "road.mu=0.2:1:5", "abs.mode=off,fixed,variable", NULL };
	char err[256];
	design *d = mk(v);
	(void)state;
	assert_int_equal(design_expand(d, DESIGN_GRID, 0, 0, 0, err, sizeof err), 0);
	assert_int_equal(design_count(d), 15);
	assert_int_equal(design_nkeys(d), 2);
	assert_string_equal(design_key(d, 0), "road.mu");
	assert_string_equal(design_key(d, 1), "abs.mode");
	/* the first --vary slowest */
	assert_value(d, 0, 0, "0.2");
	assert_value(d, 0, 1, "off");
	assert_value(d, 1, 0, "0.2");
	assert_value(d, 1, 1, "fixed");
	assert_value(d, 2, 1, "variable");
	assert_value(d, 3, 0, "0.4");
	assert_value(d, 3, 1, "off");
	assert_value(d, 7, 0, "0.6");
	assert_value(d, 14, 0, "1");
	assert_value(d, 14, 1, "variable");
	/* a case is the --set of its values */
	absim_params p = base, q = base;
	char e[256];
	assert_int_equal(design_apply(d, 7, &p, e, sizeof e), 0);
	assert_int_equal(preset_apply_set(&q, "road.mu=0.6", e, sizeof e), 0);
	assert_int_equal(preset_apply_set(&q, "abs.mode=fixed", e, sizeof e), 0);
	assert_memory_equal(&p, &q, sizeof p);
	design_free(d);
}

static void test_three_keys(void **state)
{
	const char *v[] = { "road.mu=0.3,0.9", "maneuver.pedal_kgf=10:30:3",
	                    "abs.mode=off,fixed", NULL };
	char err[256];
	design *d = mk(v);
	(void)state;
	assert_int_equal(design_expand(d, DESIGN_GRID, 0, 0, 0, err, sizeof err), 0);
	assert_int_equal(design_count(d), 12);
	for (long id = 0; id < 12; id++) {
		char a[64], b[64], c[64];
		char want[200], got[200];
		static const char *const pedals[] = { "10", "20", "30" };
		snprintf(want, sizeof want, "%s %s %s", (id / 6) ? "0.9" : "0.3",
		         pedals[(id / 2) % 3], (id % 2) ? "fixed" : "off");
		snprintf(got, sizeof got, "%s %s %s", design_value(d, id, 0, a, sizeof a),
		         design_value(d, id, 1, b, sizeof b), design_value(d, id, 2, c, sizeof c));
		assert_string_equal(got, want);
	}
	design_free(d);
}

static void test_ranges(void **state)
{
	const char *v[] = { "maneuver.pedal_kgf=10:80:step=10", "road.mu=0:1:step=0.3",
	                    NULL };
	const char *w[] = { "road.mu=0.2:1:20", "maneuver.speed_kph= 40 , 60.5 ", NULL };
	char err[256];
	design *d;
	(void)state;
	/* 0 is out of road.mu's range: the step form is checked value by value */
	d = design_new(&base);
	assert_int_equal(design_add_vary(d, v[0], err, sizeof err), 0);
	assert_int_equal(design_add_vary(d, v[1], err, sizeof err), -2);
	assert_non_null(strstr(err, "--vary road.mu=0:1:step=0.3: road.mu=0:"));
	assert_int_equal(design_add_vary(d, "road.mu=0.1:1:step=0.3", err, sizeof err), 0);
	assert_int_equal(design_expand(d, DESIGN_GRID, 0, 0, 0, err, sizeof err), 0);
	assert_int_equal(design_count(d), 8 * 4);
	assert_value(d, 0, 0, "10");
	assert_value(d, 4 * 7, 0, "80");
	assert_value(d, 3, 1, "1");          /* 0.1 + 3 x 0.3 = 1, B included */
	assert_value(d, 2, 1, "0.7");
	design_free(d);

	d = mk(w);
	assert_int_equal(design_expand(d, DESIGN_GRID, 0, 0, 0, err, sizeof err), 0);
	assert_int_equal(design_count(d), 40);
	assert_value(d, 0, 0, "0.2");
	assert_value(d, 2, 0, "0.242105263");  /* 0.2 + 0.8/19, 9 digits */
	assert_value(d, 38, 0, "1");
	assert_value(d, 1, 1, "60.5");          /* list values as given, trimmed */
	design_free(d);
}

static void expect_error(const char *arg, const char *want)
{
	char err[1024];
	design *d = design_new(&base);
	assert_int_equal(design_add_vary(d, "maneuver.pedal_kgf=10,20", err, sizeof err), 0);
	assert_int_equal(design_add_vary(d, arg, err, sizeof err), -2);
	if (!strstr(err, want))
		fail_msg("--vary %s: got '%s', want '%s'", arg, err, want);
	char prefix[300];
	snprintf(prefix, sizeof prefix, "--vary %s: ", arg);
	assert_int_equal(strncmp(err, prefix, strlen(prefix)), 0);
	design_free(d);
}

static void test_errors(void **state)
{
	(void)state;
	expect_error("road.mu_peek=0.1,0.2", "unknown key 'mu_peek' in section [road]");
	expect_error("rood.mu=0.1,0.2", "unknown section [rood]");
	expect_error("road.mu", "expected SECTION.KEY=SPEC");
	expect_error("mu=0.1", "expected SECTION.KEY=SPEC");
	expect_error("road.mu=", "empty SPEC");
	expect_error("road.mu=0.1:1", "A:B:N or A:B:step=D");
	expect_error("road.mu=0.1:1:0", "whole number");
	expect_error("road.mu=0.1:1:2.5", "whole number");
	expect_error("road.mu=0.1:1:1", "N = 1");
	expect_error("road.mu=a:1:3", "must be numbers");
	expect_error("road.mu=0.1:1:step=-1", "D > 0");
	expect_error("road.mu=1:0.1:step=0.1", "B >= A");
	expect_error("road.mu=0:1:3", "road.mu=0:");
	expect_error("road.mu=0.5:2.5:5", "road.mu=2.5:");
	expect_error("road.mu=0.3,,0.5", "empty value in the list");
	expect_error("road.mu=0.3,0.3", "listed twice");
	expect_error("road.mu=0.3,x", "road.mu=x:");
	expect_error("abs.mode=off,fast", "abs.mode=fast:");
	expect_error("maneuver.pedal_kgf=30", "already varied");
	expect_error("maneuver.steer_deg=0:10:2000001", "more than the cap");
}

static void test_lhs(void **state)
{
	const char *v[] = { "road.mu=0.2:1:3", "abs.mode=off,fixed,variable",
	                    "maneuver.pedal_kgf=10:80:2", NULL };
	const long N = 50;
	char err[256];
	design *d = mk(v), *e = mk(v), *f = mk(v);
	(void)state;
	assert_int_equal(design_expand(d, DESIGN_LHS, N, 42, 0, err, sizeof err), 0);
	assert_int_equal(design_expand(e, DESIGN_LHS, N, 42, 0, err, sizeof err), 0);
	assert_int_equal(design_expand(f, DESIGN_LHS, N, 43, 0, err, sizeof err), 0);
	assert_int_equal(design_count(d), 3 * N);
	assert_int_equal(design_samples(d), N);
	for (int k = 0; k < 3; k += 2) {
		double a, b;
		int *hits = calloc((size_t)N, sizeof *hits);
		assert_int_equal(design_range(d, k, &a, &b), 1);
		for (long s = 0; s < N; s++) {
			double x = design_lhs_number(d, s, k);
			long stratum = (long)floor((x - a) / (b - a) * (double)N);
			assert_true(x >= a && x < b);
			assert_true(stratum >= 0 && stratum < N);
			hits[stratum]++;
		}
		for (long i = 0; i < N; i++)
			assert_int_equal(hits[i], 1);      /* one sample per stratum */
		free(hits);
	}
	{
		double a, b;
		assert_int_equal(design_range(d, 1, &a, &b), 0);
	}
	int differ = 0;
	for (long id = 0; id < 3 * N; id++) {
		char x[64], y[64];
		for (int k = 0; k < 3; k++)
			assert_string_equal(design_value(d, id, k, x, sizeof x),
			                    design_value(e, id, k, y, sizeof y));
		if (strcmp(design_value(d, id, 0, x, sizeof x), design_value(f, id, 0, y, sizeof y)))
			differ++;
		/* the list key is slowest; every combination has the same points */
		static const char *const modes[] = { "off", "fixed", "variable" };
		assert_string_equal(design_value(d, id, 1, x, sizeof x), modes[id / N]);
		assert_string_equal(design_value(d, id, 0, x, sizeof x),
		                    design_value(d, id % N, 0, y, sizeof y));
	}
	assert_true(differ > N);
	assert_true(design_hash(d, DESIGN_FNV_INIT) == design_hash(e, DESIGN_FNV_INIT));
	assert_true(design_hash(d, DESIGN_FNV_INIT) != design_hash(f, DESIGN_FNV_INIT));
	design_free(d);
	design_free(e);
	design_free(f);

	const char *lists[] = { "abs.mode=off,fixed", NULL };
	d = mk(lists);
	assert_int_equal(design_expand(d, DESIGN_LHS, 10, 1, 0, err, sizeof err), -2);
	assert_non_null(strstr(err, "range vary"));
	design_free(d);
}

static void test_rng(void **state)
{
	design_rng r, q;
	(void)state;
	/* splitmix64 from 0: its published first outputs */
	design_rng_seed(&r, 0);
	assert_true(r.s[0] == UINT64_C(0xe220a8397b1dcdaf));
	assert_true(r.s[1] == UINT64_C(0x6e789e6aa1b965f4));
	assert_true(r.s[2] == UINT64_C(0x06c45d188009454f));
	/* xoshiro256** from a hand-worked state: s = {1, 2, 3, 4} gives
	 * rotl(2 * 5, 7) * 9 = 11520 first */
	q.s[0] = 1; q.s[1] = 2; q.s[2] = 3; q.s[3] = 4;
	assert_true(design_rng_next(&q) == UINT64_C(11520));
	for (int i = 0; i < 1000; i++) {
		double u = design_rng_unit(&r);
		assert_true(u >= 0.0 && u < 1.0);
		assert_true(design_rng_below(&r, 7) < 7);
	}
}

static void test_cap(void **state)
{
	const char *v[] = { "road.mu=0.1:1:1001", "maneuver.pedal_kgf=0:100:1000", NULL };
	char err[256];
	design *d = mk(v);
	(void)state;
	assert_int_equal(design_expand(d, DESIGN_GRID, 0, 0, 0, err, sizeof err), -2);
	assert_non_null(strstr(err, "--force"));
	assert_int_equal(design_expand(d, DESIGN_GRID, 0, 0, 1, err, sizeof err), 0);
	assert_int_equal(design_count(d), 1001000);
	design_free(d);
}

static char *write_file(const char *content)
{
	static char path[256];
	const char *t = getenv("TMPDIR");
	snprintf(path, sizeof path, "%s/absim-design-%ld.csv", t ? t : "/tmp", (long)getpid());
	FILE *f = fopen(path, "w");
	assert_non_null(f);
	fputs(content, f);
	assert_int_equal(fclose(f), 0);
	return path;
}

/* err starts with FILE:want_tail. */
static void cases_error(const char *content, const char *want_tail)
{
	char err[1024], want[1200];
	char *path = write_file(content);
	design *d = design_new(&base);
	assert_int_equal(design_load_cases(d, path, err, sizeof err), -2);
	snprintf(want, sizeof want, "%s:%s", path, want_tail);
	if (strncmp(err, want, strlen(want)) != 0)
		fail_msg("got '%s', want '%s'", err, want);
	design_free(d);
	unlink(path);
}

static void test_cases(void **state)
{
	char err[1024];
	char *path;
	design *d;
	(void)state;
	path = write_file("# a comment\nroad.mu,abs.mode,preset.description\n"
	                  "0.3,off,\"dry, then wet\"\n\n0.9 , variable,\"say \"\"hi\"\"\"\n");
	d = design_new(&base);
	assert_int_equal(design_load_cases(d, path, err, sizeof err), 0);
	assert_int_equal(design_expand(d, DESIGN_CASES, 0, 0, 0, err, sizeof err), 0);
	assert_int_equal(design_count(d), 2);
	assert_int_equal(design_nkeys(d), 3);
	assert_string_equal(design_key(d, 1), "abs.mode");
	assert_value(d, 0, 2, "dry, then wet");
	assert_value(d, 1, 0, "0.9");
	assert_value(d, 1, 1, "variable");
	assert_value(d, 1, 2, "say \"hi\"");
	/* --cases and --vary do not mix */
	assert_int_equal(design_add_vary(d, "maneuver.pedal_kgf=10,20", err, sizeof err), 0);
	assert_int_equal(design_expand(d, DESIGN_CASES, 0, 0, 0, err, sizeof err), -2);
	design_free(d);
	unlink(path);

	cases_error("road.mu,road.mu_peek\n0.3,0.4\n",
	            "1: column 2: unknown key 'mu_peek' in section [road]");
	cases_error("\n# c\nroad.mu,mode\n0.3,off\n",
	            "3: column 2: 'mode' is not a section.key name");
	cases_error("road.mu,road.mu\n", "1: column 2: road.mu repeats column 1");
	cases_error("road.mu,abs.mode\n0.3,off\n0.4\n", "3: 1 fields, the header has 2");
	cases_error("road.mu,abs.mode\n0.3,off\n# x\n0.4,fast\n",
	            "4: abs.mode=fast: ");  /* the preset layer's reason follows */
	cases_error("road.mu\n\"0.3\n", "2: a quoted field runs past the end of the line");
	cases_error("road.mu\n\"0.3\"x\n", "2: bad quoting");
	cases_error("road.mu\n0\"3\n", "2: bad quoting");
	cases_error("road.mu,abs.mode\n0.3\n", "2: 1 fields, the header has 2");
	cases_error("road.mu\n", "1: no cases after the header");
	cases_error("# only\n", "1: no header line (section.key names)");

	d = design_new(&base);
	assert_int_equal(design_load_cases(d, "/nonexistent/x.csv", err, sizeof err), -1);
	assert_string_equal(err, "/nonexistent/x.csv: No such file or directory");
	design_free(d);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_grid_order),
		cmocka_unit_test(test_three_keys),
		cmocka_unit_test(test_ranges),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_lhs),
		cmocka_unit_test(test_rng),
		cmocka_unit_test(test_cap),
		cmocka_unit_test(test_cases),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
