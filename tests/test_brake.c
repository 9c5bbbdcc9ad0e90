/*
 * test_brake.c - the brake chain and the pedal input against doc/model.md
 * section 6 and 14.4.
 *
 * The table of 6.3 prints pressures to 0.001 MPa, torques to 1 N m and
 * 0.1 kgf m, pedal forces to 0.01 N: each is tested at half a unit of its
 * last printed digit.
 */
#include <math.h>

#include "brake.h"
#include "testutil.h"

#define KGF 9.80665
#define MPA 1e6

static brake_params defaults(void)
{
	brake_params p;
	brake_params_default(&p);
	return p;
}

static brake_line chain(const brake_params *p, double Fp_N)
{
	brake_line l = { NAN, NAN, NAN, NAN, NAN };
	brake_chain(p, Fp_N, &l);
	return l;
}

/* Pedal force at which Pmc reaches P on the boosted branch (6.3), (6.5). */
static double pedal_for_pressure(const brake_params *p, double P_Pa)
{
	double Fbo = P_Pa * p->Amc_m2 / p->eta_m;
	double Fbi = (Fbo - p->Fbj_N) / p->alpha_b + p->Fbd_N;
	return Fbi / (p->lp * p->eta_p);
}

static void test_defaults(void **state)
{
	(void)state;
	brake_params p = defaults();
	assert_close(p.lp, 4.0, 0.0);
	assert_close(p.eta_p, 0.90, 0.0);
	assert_close(p.Fbd_N, 50.0, 0.0);
	assert_close(p.Fbj_N, 350.0, 0.0);
	assert_close(p.alpha_b, 4.0, 0.0);
	assert_close(p.Fbr_N, 1000.0, 0.0);
	assert_close(p.Amc_m2, 3.879e-4, 0.0);
	assert_close(p.eta_m, 0.95, 0.0);
	assert_close(p.Pk_Pa, 3.0e6, 0.0);
	assert_close(p.alpha_p, 0.33, 0.0);
	assert_close(p.Awf_m2, 2.290e-3, 0.0);
	assert_close(p.BFf, 0.76, 0.0);
	assert_close(p.rdf_m, 0.105, 0.0);
	assert_close(p.Pof_Pa, 0.05e6, 1e-9);
	assert_close(p.Awr_m2, 2.394e-4, 0.0);
	assert_close(p.BFr, 2.0, 0.0);
	assert_close(p.rdr_m, 0.100, 0.0);
	assert_close(p.Por_Pa, 0.10e6, 1e-9);

	/* Notes of the table: Fbu = 4150 N (6.4); output starts at 1.42 kgf;
	 * run-out at 28.3 kgf; knee at 7.6 kgf; bores 22.2 mm and 17.46 mm,
	 * front piston 54 mm. */
	assert_close(brake_booster_runout_output(&p), 4150.0, 1e-9);
	assert_close(brake_pedal_jump_in_N(&p) / KGF, 1.42, 0.005);
	assert_close(p.Fbr_N / (p.lp * p.eta_p) / KGF, 28.3, 0.05);
	assert_close(pedal_for_pressure(&p, p.Pk_Pa) / KGF, 7.6, 0.05);
	assert_close(2.0 * sqrt(p.Amc_m2 / 3.14159265358979323846) * 1000.0, 22.2, 0.05);
	assert_close(2.0 * sqrt(p.Awr_m2 / 3.14159265358979323846) * 1000.0, 17.46, 0.005);
	assert_close(2.0 * sqrt(p.Awf_m2 / 3.14159265358979323846) * 1000.0, 54.0, 0.05);
}

/* The static characteristic of doc/model.md 6.3 (per wheel). */
static void test_table(void **state)
{
	(void)state;
	brake_params p = defaults();
	static const struct {
		double kgf, N, Plf, Plr, Tf, Tf_kgfm, Tr, Tr_kgfm;
	} rows[] = {
		{ 1, 9.81, 0, 0, 0, 0, 0, 0 },
		{ 2, 19.61, 1.059, 1.059, 184, 18.8, 46, 4.7 },
		{ 5, 49.03, 2.097, 2.097, 374, 38.1, 96, 9.7 },
		{ 10, 98.07, 3.826, 3.273, 690, 70.4, 152, 15.5 },
		{ 20, 196.13, 7.284, 4.414, 1322, 134.8, 207, 21.1 },
		{ 30, 294.20, 10.308, 5.412, 1875, 191.2, 254, 25.9 },
		{ 50, 490.33, 12.038, 5.982, 2191, 223.4, 282, 28.7 },
		{ 80, 784.53, 14.632, 6.838, 2665, 271.7, 323, 32.9 },
		{ 100, 980.66, 16.361, 7.409, 2981, 303.9, 350, 35.7 },
	};
	for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
		double Fp = rows[i].kgf * KGF;
		brake_line l = chain(&p, Fp);
		double Tf = brake_torque(&p, 1, l.Plf_Pa);
		double Tr = brake_torque(&p, 0, l.Plr_Pa);
		print_message("  %5.1f kgf: Plf %.6f Plr %.6f MPa, Tf %8.3f Tr %7.3f N m\n",
		              rows[i].kgf, l.Plf_Pa / MPA, l.Plr_Pa / MPA, Tf, Tr);
		assert_close(Fp, rows[i].N, 0.005);
		assert_close(l.Plf_Pa / MPA, rows[i].Plf, 0.0005);
		assert_close(l.Plr_Pa / MPA, rows[i].Plr, 0.0005);
		assert_close(Tf, rows[i].Tf, 0.5);
		assert_close(Tr, rows[i].Tr, 0.5);
		assert_close(Tf / KGF, rows[i].Tf_kgfm, 0.05);
		assert_close(Tr / KGF, rows[i].Tr_kgfm, 0.05);
		/* The chain's intermediate values agree with (6.2)-(6.5). */
		assert_close(l.Fbi_N, p.lp * p.eta_p * Fp, 1e-9);
		assert_close(l.Pmc_Pa, p.eta_m * l.Fbo_N / p.Amc_m2, 1e-6);
		assert_close(l.Plf_Pa, l.Pmc_Pa, 0.0);
		assert_true(l.Plr_Pa <= l.Plf_Pa);
	}
	/* Rear torque much smaller than front; both rise with the pedal. */
	double prev_f = -1.0, prev_r = -1.0;
	for (int kgf = 2; kgf <= 100; kgf++) {
		brake_line l = chain(&p, kgf * KGF);
		double Tf = brake_torque(&p, 1, l.Plf_Pa), Tr = brake_torque(&p, 0, l.Plr_Pa);
		assert_true(Tf > prev_f && Tr > prev_r);
		assert_true(Tr < 0.3 * Tf);
		prev_f = Tf;
		prev_r = Tr;
	}
}

static void test_booster_knee(void **state)
{
	(void)state;
	brake_params p = defaults();
	double Fj = brake_pedal_jump_in_N(&p);
	assert_close(Fj, p.Fbd_N / (p.lp * p.eta_p), 1e-12);
	assert_close(Fj, 13.888889, 1e-6);

	/* Just below and at the knee: no output (Fbi <= Fbd). */
	brake_line below = chain(&p, Fj * (1.0 - 1e-9));
	assert_close(below.Fbo_N, 0.0, 0.0);
	assert_close(below.Plf_Pa, 0.0, 0.0);
	assert_close(below.Plr_Pa, 0.0, 0.0);
	brake_line at = chain(&p, p.Fbd_N / (p.lp * p.eta_p));
	assert_true(at.Fbi_N <= p.Fbd_N ? at.Fbo_N == 0.0 : at.Fbo_N >= p.Fbj_N);
	/* Just above: the output jumps to Fbj, the pressure to
	 * eta_m Fbj / Amc = 0.857 MPa (14.4), the front torque by 147 N m. */
	brake_line above = chain(&p, Fj * (1.0 + 1e-9));
	assert_close(above.Fbo_N, p.Fbj_N, 1e-5);
	assert_close(above.Plf_Pa / MPA, 0.857, 0.0005);
	assert_close(above.Plr_Pa / MPA, 0.857, 0.0005);
	assert_close(above.Plf_Pa, p.eta_m * p.Fbj_N / p.Amc_m2, 0.1);
	assert_close(brake_torque(&p, 1, above.Plf_Pa), 147.0, 1.0);
	/* Above the knee the booster slope is alpha_b. */
	brake_line a1 = chain(&p, 30.0), a2 = chain(&p, 40.0);
	assert_rel((a2.Fbo_N - a1.Fbo_N) / (a2.Fbi_N - a1.Fbi_N), p.alpha_b, 1e-12);
	/* No pedal, or a negative one: nothing. */
	brake_line z = chain(&p, 0.0);
	assert_close(z.Fbi_N, 0.0, 0.0);
	assert_close(z.Fbo_N, 0.0, 0.0);
	z = chain(&p, -50.0);
	assert_close(z.Fbo_N, 0.0, 0.0);
	assert_close(z.Plf_Pa, 0.0, 0.0);
	assert_close(z.Plr_Pa, 0.0, 0.0);
}

static void test_runout(void **state)
{
	(void)state;
	brake_params p = defaults();
	double Fr = p.Fbr_N / (p.lp * p.eta_p);   /* pedal force at run-out */
	double Fbu = brake_booster_runout_output(&p);
	assert_close(Fbu, p.alpha_b * (p.Fbr_N - p.Fbd_N) + p.Fbj_N, 0.0);
	brake_line lo = chain(&p, Fr * (1.0 - 1e-10));
	brake_line hi = chain(&p, Fr * (1.0 + 1e-10));
	brake_line at = chain(&p, Fr);
	/* Continuous at Fbr: both sides and the point itself give Fbu. */
	assert_close(lo.Fbo_N, Fbu, 1e-5);
	assert_close(hi.Fbo_N, Fbu, 1e-5);
	assert_close(at.Fbo_N, Fbu, 1e-6);
	/* Slope alpha_b below, 1 above. */
	brake_line b1 = chain(&p, Fr - 20.0), b2 = chain(&p, Fr - 10.0);
	brake_line c1 = chain(&p, Fr + 10.0), c2 = chain(&p, Fr + 20.0);
	assert_rel((b2.Fbo_N - b1.Fbo_N) / (b2.Fbi_N - b1.Fbi_N), p.alpha_b, 1e-9);
	assert_rel((c2.Fbo_N - c1.Fbo_N) / (c2.Fbi_N - c1.Fbi_N), 1.0, 1e-9);
	assert_close(c1.Fbo_N, c1.Fbi_N + Fbu - p.Fbr_N, 1e-9);
	/* Continuity for another parameter set as well (6.4 is general). */
	brake_params q = p;
	q.alpha_b = 6.0;
	q.Fbr_N = 700.0;
	q.Fbj_N = 100.0;
	double Fq = q.Fbr_N / (q.lp * q.eta_p);
	assert_close(chain(&q, Fq * (1.0 - 1e-10)).Fbo_N, chain(&q, Fq * (1.0 + 1e-10)).Fbo_N, 1e-5);
	assert_close(brake_booster_runout_output(&q), 6.0 * 650.0 + 100.0, 1e-9);
}

static void test_proportioning(void **state)
{
	(void)state;
	brake_params p = defaults();
	double Fk = pedal_for_pressure(&p, p.Pk_Pa);
	assert_close(Fk / KGF, 7.612, 0.0005);
	brake_line lo = chain(&p, Fk * (1.0 - 1e-10));
	brake_line hi = chain(&p, Fk * (1.0 + 1e-10));
	/* Continuous at the knee. */
	assert_close(lo.Plr_Pa, p.Pk_Pa, 1.0);
	assert_close(hi.Plr_Pa, p.Pk_Pa, 1.0);
	assert_close(lo.Plr_Pa, lo.Plf_Pa, 0.0);
	/* Rear = front below the knee; slope alpha_p above it. */
	brake_line b1 = chain(&p, 0.5 * Fk), b2 = chain(&p, 0.9 * Fk);
	assert_close(b1.Plr_Pa, b1.Plf_Pa, 0.0);
	assert_close(b2.Plr_Pa, b2.Plf_Pa, 0.0);
	brake_line c1 = chain(&p, 1.1 * Fk), c2 = chain(&p, 2.0 * Fk), c3 = chain(&p, 20.0 * Fk);
	assert_rel((c2.Plr_Pa - c1.Plr_Pa) / (c2.Plf_Pa - c1.Plf_Pa), p.alpha_p, 1e-9);
	assert_rel((c3.Plr_Pa - c2.Plr_Pa) / (c3.Plf_Pa - c2.Plf_Pa), p.alpha_p, 1e-9);
	assert_close(c2.Plr_Pa, p.Pk_Pa + p.alpha_p * (c2.Pmc_Pa - p.Pk_Pa), 1e-6);
}

static void test_pushout(void **state)
{
	(void)state;
	brake_params p = defaults();
	/* Nothing up to the push-out pressure. */
	const double Pw[] = { -1e6, 0.0, 0.01e6, 0.05e6 };
	for (int i = 0; i < 4; i++)
		assert_close(brake_torque(&p, 1, Pw[i]), 0.0, 0.0);
	const double Pr[] = { -1e6, 0.0, 0.05e6, 0.10e6 };
	for (int i = 0; i < 4; i++)
		assert_close(brake_torque(&p, 0, Pr[i]), 0.0, 0.0);
	/* Linear above it (6.7): 1 MPa above push-out gives Aw BF rd x 1 MPa. */
	assert_close(brake_torque(&p, 1, p.Pof_Pa + 1e6), 2.290e-3 * 1e6 * 0.76 * 0.105, 1e-9);
	assert_close(brake_torque(&p, 0, p.Por_Pa + 1e6), 2.394e-4 * 1e6 * 2.0 * 0.100, 1e-9);
	assert_close(brake_torque(&p, 1, p.Pof_Pa + 1e6), 182.742, 0.0005);
	assert_close(brake_torque(&p, 0, p.Por_Pa + 1e6), 47.88, 0.0005);
	/* Continuous at push-out. */
	assert_close(brake_torque(&p, 1, p.Pof_Pa + 1.0), 2.290e-3 * 0.76 * 0.105, 1e-9);
	assert_close(brake_torque(&p, 0, p.Por_Pa + 1.0), 2.394e-4 * 2.0 * 0.100, 1e-9);
	/* Any nonzero value of front selects the front constants. */
	assert_close(brake_torque(&p, 7, 5e6), brake_torque(&p, 1, 5e6), 0.0);
}

/* (6.1): Fp = Fp_max (1 - exp(-(t - t_b)/Tc)) from t_b, 0 before. */
static void test_pedal_force(void **state)
{
	(void)state;
	const double tb = 2.5, Tc = 0.13;
	for (int kgf = 10; kgf <= 50; kgf += 20) {
		double Fmax = kgf * KGF;
		pedal_profile pp = { .t_change_s = tb, .F_start_N = 0.0, .F_target_N = Fmax,
		                     .tau_s = Tc };
		assert_close(pedal_force(&pp, 0.0), 0.0, 0.0);
		assert_close(pedal_force(&pp, tb - 1e-9), 0.0, 0.0);
		assert_close(pedal_force(&pp, tb), 0.0, 1e-12);
		for (double t = tb; t < tb + 1.5; t += 0.01) {
			double want = Fmax * (1.0 - exp(-(t - tb) / Tc));
			assert_close(pedal_force(&pp, t), want, 1e-9 * Fmax);
		}
		assert_close(pedal_force(&pp, tb + Tc), Fmax * (1.0 - exp(-1.0)), 1e-9);
		assert_close(pedal_force(&pp, tb + 100.0), Fmax, 1e-9);
	}
	/* tau = 0: a step at t_change. */
	pedal_profile step = { .t_change_s = 1.0, .F_start_N = 0.0, .F_target_N = 300.0,
	                       .tau_s = 0.0 };
	assert_close(pedal_force(&step, 0.999), 0.0, 0.0);
	assert_close(pedal_force(&step, 1.0), 300.0, 0.0);
	assert_close(pedal_force(&step, 5.0), 300.0, 0.0);
}

/* Jump-in instants of doc/model.md 14.4: t_b - Tc ln(1 - Fbd/(lp eta_p Fp_max)),
 * 19.9 ms, 6.3 ms and 3.7 ms after t_b for 10, 30, 50 kgf. */
static void test_jump_in_instants(void **state)
{
	(void)state;
	brake_params p = defaults();
	const double tb = 2.5, Tc = 0.13;
	static const struct { double kgf, ms; } rows[] = {
		{ 10, 19.9 }, { 30, 6.3 }, { 50, 3.7 },
	};
	double Fj = brake_pedal_jump_in_N(&p);
	for (int i = 0; i < 3; i++) {
		double Fmax = rows[i].kgf * KGF;
		pedal_profile pp = { .t_change_s = tb, .F_start_N = 0.0, .F_target_N = Fmax,
		                     .tau_s = Tc };
		double tc = pedal_crossing_time(&pp, 0.0, Fj);
		print_message("  %2.0f kgf: jump-in %.4f ms after t_b\n", rows[i].kgf, (tc - tb) * 1e3);
		assert_close((tc - tb) * 1e3, rows[i].ms, 0.05);
		assert_close(tc, tb - Tc * log(1.0 - p.Fbd_N / (p.lp * p.eta_p * Fmax)), 1e-12);
		/* The same from any t0 before the crossing, e.g. t_b itself. */
		assert_close(pedal_crossing_time(&pp, tb, Fj), tc, 1e-12);
		assert_close(pedal_crossing_time(&pp, tc - 1e-6, Fj), tc, 1e-12);
		/* The force is the level there; the chain is dead just before
		 * and at 0.857 MPa just after. */
		assert_close(pedal_force(&pp, tc), Fj, 1e-9);
		brake_line before = chain(&p, pedal_force(&pp, tc - 1e-7));
		brake_line after = chain(&p, pedal_force(&pp, tc + 1e-7));
		assert_close(before.Plf_Pa, 0.0, 0.0);
		assert_close(after.Plf_Pa / MPA, 0.857, 0.0005);
		/* After the crossing, or for a level never reached: none. */
		assert_true(isinf(pedal_crossing_time(&pp, tc + 1e-6, Fj)));
		assert_true(isinf(pedal_crossing_time(&pp, 0.0, Fmax)));
		assert_true(isinf(pedal_crossing_time(&pp, 0.0, Fmax + 1.0)));
		assert_true(isinf(pedal_crossing_time(&pp, 0.0, 0.0)));
		assert_true(isinf(pedal_crossing_time(&pp, 0.0, -5.0)));
	}
	/* A level a hair's breadth from the current force: the crossing is
	 * still strictly after t0 and finite (rounding must not put it at or
	 * before t0). */
	{
		pedal_profile pp = { .t_change_s = tb, .F_start_N = 0.0, .F_target_N = 30 * KGF,
		                     .tau_s = Tc };
		for (int k = 0; k < 2000; k++) {
			double t0 = tb + k * 0.37e-3;
			double F0 = pedal_force(&pp, t0);
			double lv = nextafter(F0, INFINITY);
			double tc = pedal_crossing_time(&pp, t0, lv);
			assert_true(isfinite(tc));
			assert_true(tc > t0);
			assert_true(tc - t0 < 1e-9);
		}
	}
	/* A step reaches every level in between at t_change at once. */
	pedal_profile step = { .t_change_s = tb, .F_start_N = 0.0, .F_target_N = 30 * KGF,
	                       .tau_s = 0.0 };
	assert_close(pedal_crossing_time(&step, 0.0, Fj), tb, 0.0);
	assert_true(isinf(pedal_crossing_time(&step, tb, Fj)));
}

/* A live change of the driver's force: a new rise from the current force. */
static void test_live_change(void **state)
{
	(void)state;
	brake_params p = defaults();
	const double tb = 2.5, Tc = 0.13;
	pedal_profile first = { .t_change_s = tb, .F_start_N = 0.0, .F_target_N = 30 * KGF,
	                        .tau_s = Tc };
	/* At t = 3.0 s the driver eases to 10 kgf. */
	const double t1 = 3.0;
	double F1 = pedal_force(&first, t1);
	assert_close(F1, 30 * KGF * (1.0 - exp(-0.5 / Tc)), 1e-9);
	pedal_profile ease = { .t_change_s = t1, .F_start_N = F1, .F_target_N = 10 * KGF,
	                       .tau_s = Tc };
	/* Continuous at the change; the old force holds before it. */
	assert_close(pedal_force(&ease, t1), F1, 1e-12);
	assert_close(pedal_force(&ease, t1 - 0.2), F1, 0.0);
	/* Exponential decay toward the new target. */
	for (double t = t1; t < t1 + 1.0; t += 0.01) {
		double want = 10 * KGF + (F1 - 10 * KGF) * exp(-(t - t1) / Tc);
		assert_close(pedal_force(&ease, t), want, 1e-9);
		assert_true(pedal_force(&ease, t) >= 10 * KGF);
	}
	assert_close(pedal_force(&ease, t1 + Tc), 10 * KGF + (F1 - 10 * KGF) / exp(1.0), 1e-9);
	/* A level between current force and target is crossed once, downward. */
	double level = 20 * KGF;
	double tc = pedal_crossing_time(&ease, t1, level);
	assert_close(tc, t1 + Tc * log((F1 - 10 * KGF) / (level - 10 * KGF)), 1e-12);
	assert_close(pedal_force(&ease, tc), level, 1e-9);
	assert_true(pedal_force(&ease, tc - 1e-6) > level);
	assert_true(pedal_force(&ease, tc + 1e-6) < level);
	/* From before the change the answer is the same. */
	assert_close(pedal_crossing_time(&ease, 2.9, level), tc, 1e-12);
	/* Levels above the current force, at or beyond the target: never. */
	assert_true(isinf(pedal_crossing_time(&ease, t1, F1 + 1.0)));
	assert_true(isinf(pedal_crossing_time(&ease, t1, 10 * KGF)));
	assert_true(isinf(pedal_crossing_time(&ease, t1, 5 * KGF)));
	assert_true(isinf(pedal_crossing_time(&ease, tc + 1e-6, level)));
	/* The booster's knee is not crossed (the force stays above it). */
	assert_true(isinf(pedal_crossing_time(&ease, t1, brake_pedal_jump_in_N(&p))));

	/* Release to 0 at t = 4 s: the booster drops out when the force falls
	 * through Fbd/(lp eta_p). */
	const double t2 = 4.0;
	double F2 = pedal_force(&ease, t2);
	pedal_profile rel = { .t_change_s = t2, .F_start_N = F2, .F_target_N = 0.0,
	                      .tau_s = Tc };
	double Fj = brake_pedal_jump_in_N(&p);
	double tj = pedal_crossing_time(&rel, t2, Fj);
	assert_close(tj, t2 + Tc * log(F2 / Fj), 1e-12);
	assert_true(chain(&p, pedal_force(&rel, tj - 1e-7)).Plf_Pa > 0.85e6);
	assert_close(chain(&p, pedal_force(&rel, tj + 1e-7)).Plf_Pa, 0.0, 0.0);
	assert_true(isinf(pedal_crossing_time(&rel, t2, 0.0)));

	/* Pressing harder from a nonzero force: a rise from F_start. */
	pedal_profile harder = { .t_change_s = t2, .F_start_N = F2, .F_target_N = 50 * KGF,
	                         .tau_s = Tc };
	double l2 = 40 * KGF;
	double th = pedal_crossing_time(&harder, t2, l2);
	assert_close(pedal_force(&harder, th), l2, 1e-9);
	assert_close(th, t2 + Tc * log((F2 - 50 * KGF) / (l2 - 50 * KGF)), 1e-12);
	assert_true(isinf(pedal_crossing_time(&harder, t2, F2 - 1.0)));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_defaults),
		cmocka_unit_test(test_table),
		cmocka_unit_test(test_booster_knee),
		cmocka_unit_test(test_runout),
		cmocka_unit_test(test_proportioning),
		cmocka_unit_test(test_pushout),
		cmocka_unit_test(test_pedal_force),
		cmocka_unit_test(test_jump_in_instants),
		cmocka_unit_test(test_live_change),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
