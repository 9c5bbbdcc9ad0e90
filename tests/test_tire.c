/*
 * test_tire.c - the STI tire model against doc/model.md 5.5, 5.6 and 5.8.
 *
 * The sanity values of doc/model.md 5.8 are printed to 6-7 significant digits
 * (forces to 0.01 N): they are tested at 1e-5 relative or 0.01 N.  The
 * peaks of 5.6 are printed to 3 digits: +/-0.001.
 */
#include <math.h>
#include <string.h>

#include "testutil.h"
#include "tire.h"

#define LBF 4.4482216152605
#define DEG (3.14159265358979323846 / 180.0)

static tire_params tire(const char *name)
{
	tire_params p;
	memset(&p, 0, sizeof p);
	assert_int_equal(tire_params_by_name(name, &p), 0);
	return p;
}

static tire_output eval(const tire_params *p, double Fz, double alpha_deg,
                        double s, double mu)
{
	tire_input in = { .Fz_N = Fz, .alpha_rad = alpha_deg * DEG, .slip = s,
	                  .mu_road = mu };
	tire_output out = { NAN, NAN };
	tire_forces(p, &in, &out);
	return out;
}

/* Peak of F_B/Fz over s = 0, 0.001, ..., 1 at a given slip angle: the scan
 * that doc/model.md 5.6 / 5.8 describe, done here independently of
 * tire_peak_brake_coeff(). */
static double scan_peak_brake(const tire_params *p, double Fz, double alpha_deg,
                              double mu, double *s_at)
{
	double best = -1.0;
	for (int i = 0; i <= 1000; i++) {
		tire_output o = eval(p, Fz, alpha_deg, i * 0.001, mu);
		if (o.FB_N / Fz > best) {
			best = o.FB_N / Fz;
			*s_at = i * 0.001;
		}
	}
	return best;
}

/* ---- parameter sets ---------------------------------------------------- */

static void test_types(void **state)
{
	(void)state;
	assert_int_equal(tire_type_count(), 3);
	assert_string_equal(tire_type_at(0)->name, "P185/70R13");
	assert_null(tire_type_at(-1));
	assert_null(tire_type_at(3));
	const char *names[] = { "P185/70R13", "155SR13", "P155/80D13" };
	int found[3] = { 0, 0, 0 };
	for (int i = 0; i < tire_type_count(); i++) {
		const tire_params *t = tire_type_at(i);
		assert_non_null(t);
		for (int j = 0; j < 3; j++)
			if (strcmp(t->name, names[j]) == 0)
				found[j]++;
		assert_int_equal(t->peak_mode, TIRE_PEAK_LOAD);
		assert_close(t->mu_nom, 0.85, 0.0);
		assert_close(t->K_mu, 0.234, 0.0);
		assert_close(t->Tp_psi, 24.0, 0.0);
	}
	for (int j = 0; j < 3; j++)
		assert_int_equal(found[j], 1);

	/* Table 5.5, column by column. */
	tire_params a = tire("P185/70R13");
	assert_close(a.Tw_in, 7.3, 0.0);
	assert_close(a.FzT_lbf, 980.0, 0.0);
	assert_close(a.A0, 1068.0, 0.0);
	assert_close(a.A1, 11.3, 0.0);
	assert_close(a.A2, 2442.73, 0.0);
	assert_close(a.Ka, 0.05, 0.0);
	assert_close(a.B1, -1.69e-4, 0.0);
	assert_close(a.B3, 1.04, 0.0);
	assert_close(a.B4, 1.69e-8, 0.0);
	assert_close(a.CS_FZ, 17.91, 0.0);
	tire_params b = tire("155SR13");
	assert_close(b.Tw_in, 6.0, 0.0);
	assert_close(b.FzT_lbf, 810.0, 0.0);
	assert_close(b.A0, 914.02, 0.0);
	assert_close(b.A1, 12.9, 0.0);
	assert_close(b.A2, 2028.24, 0.0);
	assert_close(b.Ka, 0.05, 0.0);
	assert_close(b.B1, -3.396e-4, 0.0);
	assert_close(b.B3, 1.19, 0.0);
	assert_close(b.B4, 4.98e-8, 0.0);
	assert_close(b.CS_FZ, 18.7, 0.0);
	tire_params c = tire("P155/80D13");
	assert_close(c.Tw_in, 6.0, 0.0);
	assert_close(c.FzT_lbf, 900.0, 0.0);
	assert_close(c.A0, 817.0, 0.0);
	assert_close(c.A1, 7.48, 0.0);
	assert_close(c.A2, 2455.0, 0.0);
	assert_close(c.Ka, 0.2, 0.0);
	assert_close(c.B1, -2.57e-4, 0.0);
	assert_close(c.B3, 1.19, 0.0);
	assert_close(c.B4, 2.64e-8, 0.0);
	assert_close(c.CS_FZ, 15.22, 0.0);

	/* SI design loads of 5.5: 3603 N, 4003 N, 4359 N. */
	assert_close(b.FzT_lbf * LBF, 3603.0, 0.5);
	assert_close(c.FzT_lbf * LBF, 4003.0, 0.5);
	assert_close(a.FzT_lbf * LBF, 4359.0, 0.5);
}

static void test_names(void **state)
{
	(void)state;
	tire_params p;
	assert_int_equal(tire_params_by_name("p185/70r13", &p), 0);
	assert_string_equal(p.name, "P185/70R13");
	assert_int_equal(tire_params_by_name("P185/70 R13", &p), 0);
	assert_string_equal(p.name, "P185/70R13");
	assert_int_equal(tire_params_by_name(" 155 SR 13 ", &p), 0);
	assert_string_equal(p.name, "155SR13");
	assert_int_equal(tire_params_by_name("155sr13", &p), 0);
	assert_string_equal(p.name, "155SR13");
	assert_int_equal(tire_params_by_name("P155/80 D13", &p), 0);
	assert_string_equal(p.name, "P155/80D13");
	assert_int_equal(tire_params_by_name("p155/80d13", &p), 0);
	assert_string_equal(p.name, "P155/80D13");

	memcpy(&p, tire_type_at(1), sizeof p);
	assert_int_equal(tire_params_by_name("P185/70R14", &p), -1);
	assert_string_equal(p.name, "155SR13");   /* untouched on failure */
	assert_int_equal(tire_params_by_name("P185/70R1", &p), -1);
	assert_int_equal(tire_params_by_name("P185/70R133", &p), -1);
	assert_int_equal(tire_params_by_name("", &p), -1);
	assert_int_equal(tire_params_by_name("   ", &p), -1);
	assert_int_equal(tire_params_by_name(NULL, &p), -1);
}

/* ---- f(sigma), 5.11 and 5.8 -------------------------------------------- */

static void test_saturation(void **state)
{
	(void)state;
	assert_rel(tire_saturation(0.1), 0.126816, 1e-5);
	assert_rel(tire_saturation(0.5), 0.593079, 1e-5);
	assert_rel(tire_saturation(1.0), 0.904235, 1e-5);
	assert_rel(tire_saturation(2.0), 0.998866, 1e-5);
	assert_rel(tire_saturation(5.0), 0.986015, 1e-5);
	assert_close(tire_saturation(0.0), 0.0, 0.0);
	/* Slope 4/pi at 0. */
	assert_rel(tire_saturation(1e-8) / 1e-8, 4.0 / 3.14159265358979323846, 1e-7);
	/* f < 1 everywhere; maximum 0.99907 near 2.1, minimum 0.98504 near 7;
	 * f -> 1. */
	double fmax = 0.0, smax = 0.0, fmin = 2.0, smin = 0.0;
	for (int i = 1; i <= 200000; i++) {
		double sg = i * 1e-4;
		double f = tire_saturation(sg);
		assert_true(f < 1.0);
		assert_true(f > 0.0);
		if (f > fmax) {
			fmax = f;
			smax = sg;
		}
		if (sg > 3.0 && f < fmin) {
			fmin = f;
			smin = sg;
		}
	}
	assert_close(fmax, 0.99907, 5e-6);
	assert_close(smax, 2.1, 0.05);
	/* doc/model.md 5.4 says "a minimum of 0.98504 near sigma = 7": 0.98504 is
	 * f(7); the minimum itself is 0.985013 at sigma = 6.644 (recomputed
	 * from (5.11)). */
	assert_close(tire_saturation(7.0), 0.98504, 5e-6);
	assert_close(fmin, 0.985013, 1e-6);
	assert_close(smin, 6.644, 0.001);
	assert_close(tire_saturation(1e6), 1.0, 1e-6);
}

/* ---- the full intermediate case of 5.8 --------------------------------- */

static void test_intermediate_case(void **state)
{
	(void)state;
	tire_params p = tire("P185/70R13");
	const double Fz = 4000.0, s = 0.10, mu_road = 0.85;

	/* mu_p = mu_0 (mu_road = mu_nom). */
	assert_rel(tire_mu0(&p, Fz, mu_road), 0.901695, 1e-5);
	/* C_alpha, C_s in SI from their lbf values. */
	assert_rel(tire_cornering_stiffness(&p, Fz), 7488.6879 * LBF, 1e-5);
	assert_rel(tire_longitudinal_stiffness(&p, Fz), 16105.3127 * LBF, 1e-5);
	/* Ks/Kc = C_alpha/C_s (both divided by ap0^2/2). */
	assert_rel(tire_cornering_stiffness(&p, Fz) / tire_longitudinal_stiffness(&p, Fz),
	           129138.386 / 277727.434, 1e-5);
	/* f of the two passes. */
	assert_rel(tire_saturation(1.845862), 0.997545, 1e-5);
	assert_rel(tire_saturation(1.701420), 0.994587, 1e-5);

	/* Pass 1 alone: with Ka = 0 the patch does not shorten and pass 2
	 * repeats pass 1. */
	tire_params p1 = p;
	p1.Ka = 0.0;
	tire_output o1 = eval(&p1, Fz, 5.0, s, mu_road);
	assert_close(o1.FB_N, 3193.806, 0.01);
	assert_close(o1.FL_N, 1398.285, 0.01);
	/* |F| = mu Fz f(sigma) with mu = 0.873767. */
	assert_rel(hypot(o1.FB_N, o1.FL_N), 0.873767 * Fz * 0.997545, 1e-5);
	/* Pass-2 patch: ap/ap0 = 1 - Ka F_B(1)/Fz = 0.326961/0.340557. */
	assert_rel(1.0 - p.Ka * o1.FB_N / Fz, 0.326961 / 0.340557, 1e-5);

	/* Result (pass 2). */
	tire_output o = eval(&p, Fz, 5.0, s, mu_road);
	assert_close(o.FB_N, 3184.335, 0.01);
	assert_close(o.FL_N, 1394.138, 0.01);
	assert_rel(hypot(o.FB_N, o.FL_N), 0.873767 * Fz * 0.994587, 1e-5);
	/* Direction: F_L/F_B = Ks tan(alpha) / (Kc' s), Kc' = 258059.631 (lam). */
	assert_rel(o.FL_N / o.FB_N, 129138.386 * tan(5.0 * DEG) / (258059.631 * s), 1e-5);
}

/* ---- "Further cases" of 5.8 -------------------------------------------- */

static void test_further_cases(void **state)
{
	(void)state;
	static const struct {
		const char *tire;
		double Fz, alpha_deg, s, mu, FB, FL;
	} rows[] = {
		{ "P185/70 R13", 4000, 0, 0.05, 0.85, 2843.80, 0 },
		{ "P185/70 R13", 4000, 0, 0.10, 0.85, 3488.28, 0 },
		{ "P185/70 R13", 4000, 0, 0.20, 0.85, 3404.81, 0 },
		{ "P185/70 R13", 4000, 0, 1.00, 0.85, 2762.75, 0 },
		{ "P185/70 R13", 4000, 2, 0, 0.85, 0, 1137.63 },
		{ "P185/70 R13", 4000, 5, 0, 0.85, 0, 2512.57 },
		{ "P185/70 R13", 4000, 5, 1.00, 0.85, 2752.24, 240.79 },
		{ "P185/70 R13", 4000, -3, 0, 0.85, 0, -1664.20 },
		{ "P185/70 R13", 4000, 0, -0.05, 0.85, -2913.72, 0 },
		{ "P185/70 R13", 4000, 0, 0.05, 0.3, 1256.53, 0 },
		{ "P185/70 R13", 4000, 5, 0, 0.3, 0, 1243.02 },
		{ "P185/70 R13", 4000, 5, 0.10, 0.3, 1114.06, 487.75 },
		{ "P185/70 R13", 2500, 2, 0.02, 0.9, 825.83, 867.68 },
		{ "155 SR 13", 3600, 0, 0.10, 0.85, 3297.06, 0 },
		{ "155 SR 13", 3600, 4, 0, 0.85, 0, 2038.05 },
		{ "P155/80 D13", 3600, 0, 0.10, 0.85, 3006.82, 0 },
		{ "P155/80 D13", 3600, 4, 0, 0.85, 0, 1454.22 },
	};
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		tire_params p = tire(rows[i].tire);
		tire_output o = eval(&p, rows[i].Fz, rows[i].alpha_deg, rows[i].s, rows[i].mu);
		print_message("  %-12s Fz %4.0f alpha %3.0f s %5.2f mu %.2f: F_B %9.4f F_L %9.4f\n",
		              rows[i].tire, rows[i].Fz, rows[i].alpha_deg, rows[i].s, rows[i].mu,
		              o.FB_N, o.FL_N);
		assert_close(o.FB_N, rows[i].FB, 0.01);
		assert_close(o.FL_N, rows[i].FL, 0.01);
	}
}

/* ---- peaks of 5.6 and the qualitative checks of 5.8 -------------------- */

static void test_peaks_table(void **state)
{
	(void)state;
	tire_params p = tire("P185/70R13");
	static const struct {
		double Fz, mu, peak, s_peak, locked, lat;
	} rows[] = {
		{ 2500, 0.3, 0.331, 0.046, 0.257, 0.329 },
		{ 3826, 0.3, 0.316, 0.045, 0.245, 0.313 },
		{ 3826, 0.85, 0.881, 0.116, 0.695, 0.855 },
		{ 3826, 0.9, 0.931, 0.122, 0.736, 0.903 },
		{ 4500, 0.9, 0.910, 0.119, 0.719, 0.878 },
	};
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		double s_peak = -1.0;
		double c = tire_peak_brake_coeff(&p, rows[i].Fz, rows[i].mu, &s_peak);
		tire_output lock = eval(&p, rows[i].Fz, 0.0, 1.0, rows[i].mu);
		double lat = tire_peak_lateral_coeff(&p, rows[i].Fz, rows[i].mu);
		print_message("  Fz %4.0f mu %.2f: peak %.5f at s %.5f, locked %.5f, lateral %.5f\n",
		              rows[i].Fz, rows[i].mu, c, s_peak, lock.FB_N / rows[i].Fz, lat);
		assert_close(c, rows[i].peak, 0.001);
		assert_close(s_peak, rows[i].s_peak, 0.001);
		assert_close(lock.FB_N / rows[i].Fz, rows[i].locked, 0.001);
		assert_close(lat, rows[i].lat, 0.001);

		/* The refined peak is a maximum: not below the 0.001 grid, not
		 * below its neighbours. */
		double s_grid = 0.0;
		double grid = scan_peak_brake(&p, rows[i].Fz, 0.0, rows[i].mu, &s_grid);
		assert_true(c >= grid);
		assert_true(c - grid < 1e-4);
		assert_close(s_peak, s_grid, 0.001);
		double left = eval(&p, rows[i].Fz, 0.0, s_peak - 1e-4, rows[i].mu).FB_N / rows[i].Fz;
		double right = eval(&p, rows[i].Fz, 0.0, s_peak + 1e-4, rows[i].mu).FB_N / rows[i].Fz;
		assert_true(c >= left && c >= right);
		double at = eval(&p, rows[i].Fz, 0.0, s_peak, rows[i].mu).FB_N / rows[i].Fz;
		assert_close(at, c, 1e-12);
		/* The lateral peak is not below any point of a 0.01 rad scan. */
		for (int k = 0; k <= 140; k++) {
			tire_output o = eval(&p, rows[i].Fz, k * 0.01 / DEG, 0.0, rows[i].mu);
			assert_true(fabs(o.FL_N) / rows[i].Fz <= lat);
		}
	}
	/* Null s_peak is allowed; no load, no force. */
	assert_close(tire_peak_brake_coeff(&p, 3826, 0.85, NULL), 0.881, 0.001);
	double sp = -1.0;
	assert_close(tire_peak_brake_coeff(&p, 0.0, 0.85, &sp), 0.0, 0.0);
	assert_close(tire_peak_lateral_coeff(&p, -10.0, 0.85), 0.0, 0.0);
}

static void test_qualitative(void **state)
{
	(void)state;
	tire_params p = tire("P185/70R13");
	/* alpha = 0, 5, 20 deg at 3825 N, mu 0.85: 0.881 at s 0.116, 0.831 at
	 * 0.172, 0.696 at 0.575. */
	static const struct { double alpha_deg, peak, s; } rows[] = {
		{ 0, 0.881, 0.116 }, { 5, 0.831, 0.172 }, { 20, 0.696, 0.575 },
	};
	double prev = 2.0, prev_s = -1.0;
	for (size_t i = 0; i < 3; i++) {
		double s = 0.0;
		double c = scan_peak_brake(&p, 3825, rows[i].alpha_deg, 0.85, &s);
		print_message("  alpha %2.0f deg: peak %.5f at s %.3f\n", rows[i].alpha_deg, c, s);
		assert_close(c, rows[i].peak, 0.001);
		assert_close(s, rows[i].s, 0.001);
		/* A slip angle lowers the peak and moves it to larger slip. */
		assert_true(c < prev);
		assert_true(s > prev_s);
		prev = c;
		prev_s = s;
	}
	/* Peak slip about 0.12 dry and 0.045 on mu 0.3 (alpha 0). */
	double s_dry, s_wet;
	tire_peak_brake_coeff(&p, 3825, 0.85, &s_dry);
	tire_peak_brake_coeff(&p, 3825, 0.3, &s_wet);
	assert_close(s_dry, 0.116, 0.001);
	assert_close(s_wet, 0.045, 0.001);

	/* 5.9 item 9: at 4150 N on mu 0.3 the peak moves to s = 0.087, 0.141,
	 * 0.209 for alpha = 2, 3, 5 deg. */
	static const struct { double alpha_deg, s; } combined[] = {
		{ 2, 0.087 }, { 3, 0.141 }, { 5, 0.209 },
	};
	for (size_t i = 0; i < 3; i++) {
		double s = 0.0;
		scan_peak_brake(&p, 4150, combined[i].alpha_deg, 0.3, &s);
		assert_close(s, combined[i].s, 0.001);
	}

	/* F_B rises to its peak and falls toward lock; F_L is largest at s = 0
	 * and falls as s grows (static loads, both roads, small to large
	 * angles). */
	const double loads[] = { 2550, 3825 }, mus[] = { 0.3, 0.85 };
	const double alphas[] = { 0, 2, 5, 10 };
	for (int il = 0; il < 2; il++)
		for (int im = 0; im < 2; im++)
			for (int ia = 0; ia < 4; ia++) {
				double Fz = loads[il], mu = mus[im], a = alphas[ia];
				double s_pk = 0.0;
				scan_peak_brake(&p, Fz, a, mu, &s_pk);
				tire_output o0 = eval(&p, Fz, a, 0.0, mu);
				for (int k = 1; k <= 1000; k++) {
					tire_output o = eval(&p, Fz, a, k * 0.001, mu);
					if (k * 0.001 <= s_pk + 1e-12)
						assert_true(o.FB_N > o0.FB_N);
					else
						assert_true(o.FB_N < o0.FB_N);
					if (a > 0)
						assert_true(o.FL_N < o0.FL_N);
					o0 = o;
				}
			}
	/* At lock the force is near the sliding friction mu_0 (1 - K_mu) Fz. */
	tire_output lk = eval(&p, 3825, 0.0, 1.0, 0.85);
	double mu0 = tire_mu0(&p, 3825, 0.85);
	assert_true(lk.FB_N < mu0 * (1.0 - p.K_mu) * 3825);
	assert_true(lk.FB_N > 0.98 * mu0 * (1.0 - p.K_mu) * 3825);
}

/* ---- stiffnesses of 5.5 ------------------------------------------------ */

static void test_stiffness(void **state)
{
	(void)state;
	tire_params p = tire("P185/70R13");
	/* Static loads of section 11 from (4.1): m g b / (2 L), m g a / (2 L)
	 * with m = 1300 kg, a = 1.0 m, b = 1.5 m; 5.5 rounds them to 3825 N,
	 * 2550 N and gives them as 859.8 lbf, 573.2 lbf. */
	const double Fzf = 1300.0 * 9.80665 * 1.5 / 5.0, Fzr = 1300.0 * 9.80665 * 1.0 / 5.0;
	assert_close(Fzf, 3825.0, 0.5);
	assert_close(Fzr, 2550.0, 0.5);
	assert_close(Fzf / LBF, 859.8, 0.05);
	assert_close(Fzr / LBF, 573.2, 0.05);
	/* 32.76 / 26.80 kN/rad and 68.5 / 45.7 kN, as printed; at the exact
	 * loads and at the rounded ones. */
	const double front[] = { Fzf, 3825.0 }, rear[] = { Fzr, 2550.0 };
	for (int i = 0; i < 2; i++) {
		assert_close(tire_cornering_stiffness(&p, front[i]) / 1000.0, 32.76, 0.005);
		assert_close(tire_cornering_stiffness(&p, rear[i]) / 1000.0, 26.80, 0.005);
		assert_close(tire_longitudinal_stiffness(&p, front[i]) / 1000.0, 68.5, 0.05);
		assert_close(tire_longitudinal_stiffness(&p, rear[i]) / 1000.0, 45.7, 0.05);
	}
	/* 5.9 item 8: 68,499 N per unit slip at 3824.6 N. */
	assert_close(tire_longitudinal_stiffness(&p, 3824.6), 68499.0, 0.5);

	/* They are the slopes of the forces at zero slip (small-slip limit). */
	const double loads[] = { 1500, 2550, 3825, 5000 };
	for (int t = 0; t < tire_type_count(); t++) {
		const tire_params *q = tire_type_at(t);
		for (int i = 0; i < 4; i++) {
			double Fz = loads[i];
			tire_input in = { .Fz_N = Fz, .alpha_rad = 1e-7, .slip = 0.0, .mu_road = 0.85 };
			tire_output o;
			tire_forces(q, &in, &o);
			assert_rel(o.FL_N / 1e-7, tire_cornering_stiffness(q, Fz), 1e-5);
			in.alpha_rad = 0.0;
			in.slip = 1e-7;
			tire_forces(q, &in, &o);
			assert_rel(o.FB_N / 1e-7, tire_longitudinal_stiffness(q, Fz), 1e-5);
			/* The stiffness does not depend on the road. */
			in.mu_road = 0.3;
			tire_forces(q, &in, &o);
			assert_rel(o.FB_N / 1e-7, tire_longitudinal_stiffness(q, Fz), 1e-5);
		}
	}
	assert_close(tire_cornering_stiffness(&p, 0.0), 0.0, 0.0);
	assert_close(tire_longitudinal_stiffness(&p, -1.0), 0.0, 0.0);
}

/* ---- symmetries, saturation, guards ------------------------------------ */

static void test_symmetry(void **state)
{
	(void)state;
	for (int t = 0; t < tire_type_count(); t++) {
		const tire_params *p = tire_type_at(t);
		for (double a = 0.5; a <= 80.0; a *= 2.0)
			for (double s = -1.0; s <= 1.0 + 1e-9; s += 0.125) {
				tire_output op = eval(p, 3500, a, s, 0.7);
				tire_output om = eval(p, 3500, -a, s, 0.7);
				assert_close(om.FL_N, -op.FL_N, 1e-9 * fabs(op.FL_N));
				assert_close(om.FB_N, op.FB_N, 1e-9 * fabs(op.FB_N) + 1e-12);
				assert_true(op.FL_N > 0.0);
			}
		/* F_B(s = 0) = 0 and F_L(alpha = 0) = 0 exactly. */
		for (double a = -60.0; a <= 60.0; a += 7.5) {
			tire_output o = eval(p, 3500, a, 0.0, 0.85);
			assert_close(o.FB_N, 0.0, 0.0);
		}
		for (double s = -1.0; s <= 1.0 + 1e-9; s += 0.05) {
			tire_output o = eval(p, 3500, 0.0, s, 0.85);
			assert_close(o.FL_N, 0.0, 0.0);
		}
		tire_output z = eval(p, 3500, 0.0, 0.0, 0.85);
		assert_close(z.FB_N, 0.0, 0.0);
		assert_close(z.FL_N, 0.0, 0.0);
		/* F_B odd in s for small |s|: s/(1 - s) in (5.10) and the patch
		 * length (5.3) break the symmetry only at first order in s, by
		 * (F_B(s) + F_B(-s))/F_B(s) = 2 s (1 - 2 Ka CS/FZ) + O(s^2). */
		for (double s = 1e-5; s < 2e-3; s *= 10.0) {
			tire_output op = eval(p, 3500, 0.0, s, 0.85);
			tire_output om = eval(p, 3500, 0.0, -s, 0.85);
			assert_true(op.FB_N > 0.0 && om.FB_N < 0.0);
			double asym = (op.FB_N + om.FB_N) / op.FB_N;
			double first = 2.0 * s * (1.0 - 2.0 * p->Ka * p->CS_FZ);
			assert_close(asym / first, 1.0, 5.0 * s);
		}
	}
}

static void test_saturation_bound(void **state)
{
	(void)state;
	const double loads[] = { 100, 1000, 2500, 3825, 5000, 8000 };
	const double mus[] = { 0.1, 0.3, 0.85, 0.9, 1.2 };
	for (int t = 0; t < tire_type_count(); t++) {
		tire_params p = *tire_type_at(t);
		for (int mode = 0; mode < 2; mode++) {
			p.peak_mode = mode ? TIRE_PEAK_CONSTANT : TIRE_PEAK_LOAD;
			for (int il = 0; il < 6; il++)
				for (int im = 0; im < 5; im++) {
					double Fz = loads[il], mu = mus[im];
					double limit = tire_mu0(&p, Fz, mu) * Fz * 1.0;
					for (int ia = -45; ia <= 45; ia++)
						for (int is = -40; is <= 40; is++) {
							double a = ia * 2.0;        /* beyond the clamp */
							double s = is * 0.025;
							tire_output o = eval(&p, Fz, a, s, mu);
							assert_true(isfinite(o.FB_N) && isfinite(o.FL_N));
							assert_true(hypot(o.FB_N, o.FL_N) <= limit);
							/* Signs (5.2). */
							assert_true(s > 0 ? o.FB_N > 0 : s < 0 ? o.FB_N < 0 : o.FB_N == 0);
							assert_true(a > 0 ? o.FL_N > 0 : a < 0 ? o.FL_N < 0 : o.FL_N == 0);
						}
				}
		}
	}
}

static void test_guards(void **state)
{
	(void)state;
	tire_params p = tire("P185/70R13");
	const double bad_loads[] = { 0.0, -1.0, -4000.0 };
	for (int i = 0; i < 3; i++) {
		tire_output o = eval(&p, bad_loads[i], 5.0, 0.1, 0.85);
		assert_close(o.FB_N, 0.0, 0.0);
		assert_close(o.FL_N, 0.0, 0.0);
	}
	/* No friction, no force. */
	tire_output o = eval(&p, 4000, 5.0, 0.1, 0.0);
	assert_close(o.FB_N, 0.0, 0.0);
	assert_close(o.FL_N, 0.0, 0.0);

	/* s clamped to [-1, 1]. */
	tire_output a = eval(&p, 4000, 5.0, 1.0, 0.85);
	tire_output b = eval(&p, 4000, 5.0, 1.7, 0.85);
	assert_close(b.FB_N, a.FB_N, 0.0);
	assert_close(b.FL_N, a.FL_N, 0.0);
	a = eval(&p, 4000, 5.0, -1.0, 0.85);
	b = eval(&p, 4000, 5.0, -3.0, 0.85);
	assert_close(b.FB_N, a.FB_N, 0.0);
	assert_close(b.FL_N, a.FL_N, 0.0);

	/* alpha clamped to [-1.4, 1.4] rad, in tan() and in lam (5.9 item 10):
	 * the forces beyond are those at the clamp, also with longitudinal slip
	 * (where lam matters). */
	const double slips[] = { 0.0, 0.1, 0.5, 1.0, -0.2 };
	for (int i = 0; i < 5; i++) {
		tire_input in = { .Fz_N = 4000, .alpha_rad = 1.4, .slip = slips[i], .mu_road = 0.85 };
		tire_output at, beyond;
		tire_forces(&p, &in, &at);
		in.alpha_rad = 1.5707963267948966;  /* tan() would blow up here */
		tire_forces(&p, &in, &beyond);
		assert_close(beyond.FB_N, at.FB_N, 0.0);
		assert_close(beyond.FL_N, at.FL_N, 0.0);
		in.alpha_rad = 3.0;
		tire_forces(&p, &in, &beyond);
		assert_close(beyond.FB_N, at.FB_N, 0.0);
		assert_close(beyond.FL_N, at.FL_N, 0.0);
		in.alpha_rad = -1.4;
		tire_forces(&p, &in, &at);
		in.alpha_rad = -2.5;
		tire_forces(&p, &in, &beyond);
		assert_close(beyond.FB_N, at.FB_N, 0.0);
		assert_close(beyond.FL_N, at.FL_N, 0.0);
		/* Just inside the clamp the forces differ: the clamp is not wider. */
		in.alpha_rad = 1.39;
		tire_forces(&p, &in, &beyond);
		in.alpha_rad = 1.4;
		tire_forces(&p, &in, &at);
		assert_true(beyond.FL_N != at.FL_N);
	}
	/* Clamped lam: with the clamp at 1.4 rad, lam = sqrt(sin^2 1.4 +
	 * s^2 cos^2 1.4); the force direction follows Kc' of that lam.
	 * |F| = mu_0 (1 - K_mu lam) Fz f(sigma) < mu_0 (1 - K_mu lam) Fz. */
	{
		double s = 0.5, al = 1.4;
		tire_input in = { .Fz_N = 4000, .alpha_rad = 2.0, .slip = s, .mu_road = 0.85 };
		tire_output r;
		tire_forces(&p, &in, &r);
		double lam = sqrt(sin(al) * sin(al) + s * s * cos(al) * cos(al));
		double mu = tire_mu0(&p, 4000, 0.85) * (1.0 - p.K_mu * lam);
		double ratio = hypot(r.FB_N, r.FL_N) / (mu * 4000);
		assert_true(ratio < 1.0 && ratio > 0.98);
		double Ks = tire_cornering_stiffness(&p, 4000);
		double Kc = tire_longitudinal_stiffness(&p, 4000);
		double Kcp = Kc + (Ks - Kc) * lam;
		assert_rel(r.FB_N / r.FL_N, Kcp * s / (Ks * tan(al)), 1e-12);
	}
}

/* ---- peak_mode = constant [X] ------------------------------------------ */

static void test_peak_mode(void **state)
{
	(void)state;
	tire_params load = tire("P185/70R13");
	tire_params cst = load;
	cst.peak_mode = TIRE_PEAK_CONSTANT;
	const double loads[] = { 1000, 2500, 3826, 6000 };
	for (int i = 0; i < 4; i++) {
		double Fz = loads[i];
		/* mu_0 = mu_road for every load; the load mode scales mu_p. */
		assert_close(tire_mu0(&cst, Fz, 0.3), 0.3, 0.0);
		assert_close(tire_mu0(&cst, Fz, 0.9), 0.9, 0.0);
		double Fl = Fz / LBF;
		double mu_p = -1.69e-4 * Fl + 1.04 + 1.69e-8 * Fl * Fl;
		assert_rel(tire_mu0(&load, Fz, 0.9), mu_p * 0.9 / 0.85, 1e-12);
		/* The constant mode at mu_road equals the load mode on the road
		 * whose mu_0 is the same. */
		double mu_eq = 0.9 * load.mu_nom / mu_p;
		for (double a = -8.0; a <= 8.0; a += 4.0)
			for (double s = -0.3; s <= 1.0 + 1e-9; s += 0.1) {
				tire_output oc = eval(&cst, Fz, a, s, 0.9);
				tire_output ol = eval(&load, Fz, a, s, mu_eq);
				assert_close(oc.FB_N, ol.FB_N, 1e-9 * fabs(ol.FB_N) + 1e-9);
				assert_close(oc.FL_N, ol.FL_N, 1e-9 * fabs(ol.FL_N) + 1e-9);
			}
		/* At alpha = 0 sigma is pi/(8 mu_0) (CS/FZ) 2 (ap/ap0)^2 s/(1 - s):
		 * with mu_0 = mu_road the peak coefficient does not depend on the
		 * load at all; it is 0.970848 mu_road for this tire (recomputed
		 * by hand from 5.4, peak over s). */
		double c = tire_peak_brake_coeff(&cst, Fz, 0.9, NULL);
		assert_close(c, 0.970848 * 0.9, 1e-6);
		assert_close(c, tire_peak_brake_coeff(&cst, 3826, 0.9, NULL), 1e-12);
	}
	/* At 3826 N mu_p = 0.89 > mu_nom: the load mode grips more there. */
	assert_true(tire_peak_brake_coeff(&load, 3826, 0.9, NULL)
	            > tire_peak_brake_coeff(&cst, 3826, 0.9, NULL));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_types),
		cmocka_unit_test(test_names),
		cmocka_unit_test(test_saturation),
		cmocka_unit_test(test_intermediate_case),
		cmocka_unit_test(test_further_cases),
		cmocka_unit_test(test_peaks_table),
		cmocka_unit_test(test_qualitative),
		cmocka_unit_test(test_stiffness),
		cmocka_unit_test(test_symmetry),
		cmocka_unit_test(test_saturation_bound),
		cmocka_unit_test(test_guards),
		cmocka_unit_test(test_peak_mode),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
