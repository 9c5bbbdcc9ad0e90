/*
 * test_procedure.c - the pure parts of absim test (procedure.h): the R13-H
 * formulas against a hand computation, the speed crossings interpolated on
 * the recording grid, the lock rule, the procedure keys, and brake.axles.
 */
#include <math.h>
#include <string.h>

#include "brake.h"
#include "params.h"
#include "procedure.h"
#include "testutil.h"

/* A vehicle with round numbers: P = 1000 kg, g = 10, E = 2.5 m, h = 0.5 m
 * (h/E = 0.2), F_f = 6000 N, F_r = 4000 N. */
static r13h_vehicle round_car(void)
{
	r13h_vehicle v = { .P_kg = 1000, .g = 10, .E_m = 2.5, .h_m = 0.5,
	                   .Ff_N = 6000, .Fr_N = 4000 };
	return v;
}

static void test_k_formulas(void **state)
{
	(void)state;
	r13h_vehicle v = round_car();
	/* z = 0.5: z P g = 5000 N; (h/E) z P g = 1000 N.
	 * k_f = (5000 - 0.015 * 4000) / (6000 + 1000) = 4940 / 7000
	 * k_r = (5000 - 0.010 * 6000) / (4000 - 1000) = 4940 / 3000 */
	assert_close(r13h_k_front(&v, 0.5), 4940.0 / 7000.0, 1e-15);
	assert_close(r13h_k_rear(&v, 0.5), 4940.0 / 3000.0, 1e-15);
	/* z = 0.3: 3000 N, 600 N: k_f = 2940 / 6600, k_r = 2940 / 3400 */
	assert_close(r13h_k_front(&v, 0.3), 2940.0 / 6600.0, 1e-15);
	assert_close(r13h_k_rear(&v, 0.3), 2940.0 / 3400.0, 1e-15);
	/* k_M with k_f 0.7, k_r 0.5, z_AL 0.4: (h/E) z_AL P g = 800 N,
	 * F_fdyn = 6800, F_rdyn = 3200: (0.7 * 6800 + 0.5 * 3200) / 10000 = 0.636 */
	assert_close(r13h_k_M(&v, 0.7, 0.5, 0.4), 0.636, 1e-15);
	/* epsilon of check 2 is z_AL / k_M: 0.4 / 0.636 */
	assert_close(0.4 / r13h_k_M(&v, 0.7, 0.5, 0.4), 0.4 / 0.636, 1e-15);
	/* z from the measured times (Annex 6): 0.566 / t and 0.849 / t */
	assert_close(R13H_C_40_20 / 1.0, 0.566, 0);
	assert_close(R13H_C_45_15 / 2.0, 0.4245, 1e-15);
}

static void test_vehicle_of(void **state)
{
	(void)state;
	absim_params p;
	params_default(&p);
	r13h_vehicle v;
	r13h_vehicle_of(&p.vehicle, &v);
	double E = p.vehicle.a_m + p.vehicle.b_m;
	assert_close(v.E_m, E, 1e-15);
	assert_close(v.Ff_N, p.vehicle.mass_kg * 9.80665 * p.vehicle.b_m / E, 1e-9);
	assert_close(v.Ff_N + v.Fr_N, p.vehicle.mass_kg * 9.80665, 1e-9);
	assert_close(v.h_m, p.vehicle.cg_height_m, 0);
}

/* A straight stop at a constant 5 m/s^2 from 15 m/s, on a 10 ms grid,
 * braking from t = 0.5 s. */
static void constant_stop(proc_trace *tr, double decel, int lock_wheel, double lock_from,
                          double lock_to)
{
	proc_trace_clear(tr);
	for (int i = 0; i <= 400; i++) {
		proc_point pt;
		memset(&pt, 0, sizeof pt);
		pt.t = 0.01 * i;
		pt.braking = pt.t >= 0.5 - 1e-12;
		double tb = pt.braking ? pt.t - 0.5 : 0.0;
		pt.V = fmax(15.0 - decel * tb, 0.0);
		pt.ax = pt.braking ? -decel : 0.0;
		for (int k = 0; k < 4; k++)
			pt.omega[k] = pt.V / 0.3;
		if (lock_wheel >= 0 && pt.t >= lock_from - 1e-12 && pt.t < lock_to - 1e-12)
			pt.omega[lock_wheel] = 0.0;
		assert_int_equal(proc_trace_push(tr, &pt), 0);
	}
}

static void test_crossings(void **state)
{
	(void)state;
	proc_trace tr;
	memset(&tr, 0, sizeof tr);
	constant_stop(&tr, 5.0, -1, 0, 0);
	assert_close(tr.t_b, 0.5, 1e-12);
	/* V = 15 - 5 (t - 0.5): 40 km/h at t = 0.5 + (15 - 40/3.6)/5 */
	double t40 = 0.5 + (15.0 - 40.0 / 3.6) / 5.0, t20 = 0.5 + (15.0 - 20.0 / 3.6) / 5.0;
	assert_close(proc_time_at_speed(&tr, 40.0 / 3.6), t40, 1e-9);
	assert_close(proc_time_between_kph(&tr, 40.0, 20.0), t20 - t40, 1e-9);
	/* z_m of check 1 from it: 0.566 / t_m; (40 - 20)/3.6 m/s in t_m at 5 m/s^2 */
	assert_close(R13H_C_40_20 / proc_time_between_kph(&tr, 40.0, 20.0),
	             0.566 * 5.0 / (20.0 / 3.6), 1e-9);
	/* arc length: V0 tau - d tau^2 / 2 (the trapezoid is exact here) */
	double tau = t40 - 0.5;
	assert_close(proc_dist_at_speed(&tr, 40.0 / 3.6), 15.0 * tau - 2.5 * tau * tau, 1e-9);
	/* a speed above the onset speed is never crossed */
	assert_true(isnan(proc_time_at_speed(&tr, 16.0)));
	proc_trace_clear(&tr);

	/* between samples the crossing is interpolated linearly, not snapped */
	proc_point a, b;
	memset(&a, 0, sizeof a);
	memset(&b, 0, sizeof b);
	a.t = 1.0, a.V = 10.0, a.braking = 1;
	b.t = 1.01, b.V = 9.0, b.braking = 1;
	proc_trace_push(&tr, &a);
	proc_trace_push(&tr, &b);
	assert_close(proc_time_at_speed(&tr, 9.75), 1.0025, 1e-12);
	proc_trace_clear(&tr);
}

static void test_lock_rule(void **state)
{
	(void)state;
	proc_trace tr;
	proc_locks lk;
	memset(&tr, 0, sizeof tr);
	/* a 50 ms lock of FL at about 14 m/s: short, allowed */
	constant_stop(&tr, 5.0, 0, 0.7, 0.75);
	proc_lock_scan(&tr, 0.1, 15.0 / 3.6, 0.1, 0xF, &lk);
	assert_int_equal(lk.n_long, 0);
	assert_int_equal(lk.n_short, 1);
	assert_close(lk.longest_s, 0.05, 1e-9);
	/* 200 ms of RR at 1.0 s (12.5 m/s = 45 km/h): a long lock */
	constant_stop(&tr, 5.0, 3, 1.0, 1.2);
	proc_lock_scan(&tr, 0.1, 15.0 / 3.6, 0.1, 0xF, &lk);
	assert_int_equal(lk.n_long, 1);
	assert_int_equal(lk.long_wheel, 3);
	assert_close(lk.long_v_kph, 45.0, 1e-9);
	assert_close(lk.long_t_s, 0.5, 1e-9);
	assert_close(lk.long_dur_s, 0.2, 1e-9);
	/* the same lock on a wheel left out of the mask does not count */
	proc_lock_scan(&tr, 0.1, 15.0 / 3.6, 0.1, 0x3, &lk);
	assert_int_equal(lk.n_long + lk.n_short, 0);
	/* a lock that starts below 15 km/h is never judged: V < 4.17 m/s after
	 * t = 0.5 + (15 - 4.1667)/5 = 2.667 s */
	constant_stop(&tr, 5.0, 1, 2.8, 3.5);
	proc_lock_scan(&tr, 0.1, 15.0 / 3.6, 0.1, 0xF, &lk);
	assert_int_equal(lk.n_long + lk.n_short, 0);
	/* the k runs' rule: any lock above 20 km/h, however short */
	constant_stop(&tr, 5.0, 0, 0.7, 0.71);
	proc_lock_scan(&tr, 0.1, 20.0 / 3.6, 0.0, 0x3, &lk);
	assert_int_equal(lk.n_long, 1);
	proc_trace_clear(&tr);
}

static void test_keys(void **state)
{
	(void)state;
	proc_setup ps;
	char err[256];
	proc_setup_init(&ps);
	assert_close(ps.pedal_full_kgf, 100.0, 0);
	assert_close(ps.mu_high, 0.8, 0);
	assert_close(ps.mu_low, 0.3, 0);
	assert_int_equal(proc_setup_key(&ps, "test.pedal_full_kgf=150", err, sizeof err), 0);
	assert_close(ps.pedal_full_kgf, 150.0, 0);
	assert_int_equal(proc_setup_key(&ps, "test.mu_low=0.2", err, sizeof err), 0);
	assert_close(ps.mu_low, 0.2, 0);
	assert_int_equal(proc_setup_key(&ps, "test.stops=4", err, sizeof err), 0);
	assert_int_equal(ps.stops, 4);
	assert_int_equal(proc_setup_key(&ps, "test.pedal_full_kgf=500", err, sizeof err), -1);
	assert_non_null(strstr(err, "test.pedal_full_kgf"));
	assert_int_equal(proc_setup_key(&ps, "test.stops=2.5", err, sizeof err), -1);
	assert_int_equal(proc_setup_key(&ps, "test.pedal=1", err, sizeof err), -1);
	assert_non_null(strstr(err, "unknown procedure key"));
	assert_int_equal(proc_setup_key(&ps, "test.mu_high", err, sizeof err), -1);
}

/* brake.axles: the brakes of the other axle give no torque. */
static void test_axles(void **state)
{
	(void)state;
	brake_params b;
	brake_params_default(&b);
	double P = 5e6;
	double Tf = brake_torque(&b, 1, P), Tr = brake_torque(&b, 0, P);
	assert_true(Tf > 0 && Tr > 0);
	b.axles = BRAKE_AXLES_FRONT;
	assert_close(brake_torque(&b, 1, P), Tf, 0);
	assert_close(brake_torque(&b, 0, P), 0.0, 0);
	b.axles = BRAKE_AXLES_REAR;
	assert_close(brake_torque(&b, 1, P), 0.0, 0);
	assert_close(brake_torque(&b, 0, P), Tr, 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_k_formulas),
		cmocka_unit_test(test_vehicle_of),
		cmocka_unit_test(test_crossings),
		cmocka_unit_test(test_lock_rule),
		cmocka_unit_test(test_keys),
		cmocka_unit_test(test_axles),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
