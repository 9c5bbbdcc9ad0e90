/*
 * test_abs.c - the ABS controller of doc/model.md 7 and 8.2 driven by scripted
 * wheel-speed sequences: no vehicle model, the test feeds omega, V_true,
 * P_line and Pw tick by tick and checks the phase path, the valve
 * commands, the stored P_dump, the cycle counts, the reference speed, the
 * modulator law (7.3) and the variable rear threshold (8.1)-(8.3).
 *
 * Speeds are scripted as circumferential speeds u = rw omega; with
 * Ts = 5 ms a step of du per tick is a wheel acceleration du/Ts
 * (-0.12 m/s per tick = -24 m/s^2 = -2.45 g).
 */
#include <math.h>
#include <string.h>

#include "abs.h"
#include "testutil.h"

#define RW 0.288
#define G 9.80665
#define TS 0.005

typedef struct {
	abs_params p;
	abs_state s;
	absim_sensors in;
	absim_truth tr;
} rig;

/* doc/model.md 7.3, 7.5, 8.2 defaults (params_default lives in another module). */
static void params_model(abs_params *p)
{
	memset(p, 0, sizeof *p);
	p->mode = ABS_FIXED;
	p->reference = ABS_REF_TRUE;
	p->period_s = TS;
	p->a_dec_g = 1.0;
	p->a_acc_g = 0.4;
	p->slip_threshold_front = 0.08;
	p->slip_threshold_rear = 0.08;
	p->slip_threshold_rear_min = 0.02;
	p->slip_threshold_rear_max = 0.05;
	p->dlam_trigger = 0.03;
	p->V_eps_mps = 0.1;
	p->lam_hi = 0.30;
	p->kappa5 = 0.8;
	p->rec_frac = 0.5;
	p->V_min_mps = 1.5;
	p->P_arm_Pa = 0.05e6;
	p->phase4_hold = 0;
	p->tau_h_s = 0.010;
	p->R_fast_Paps = 100e6;
	p->R_slow_Paps = 15e6;
	p->R_dump_Paps = 80e6;
	p->zeta_lo = 0.5;
	p->zeta_hi = 0.9;
	p->sigma_spin = 0.5;
	p->tau_zeta_s = 0.05;
	p->ref_decel_g = 0.0;
}

static void set_V(rig *r, double V)
{
	int k;

	for (k = 0; k < ABS_NWHEELS; k++)
		r->tr.V_ref_mps[k] = V;
}

/* Parameters already in r->p; every wheel rolls at V, line 5 MPa, Pw 2 MPa. */
static void rig_start(rig *r, double V)
{
	double omega0[ABS_NWHEELS];
	int k;

	for (k = 0; k < ABS_NWHEELS; k++) {
		omega0[k] = V / RW;
		r->in.omega_radps[k] = V / RW;
		r->in.P_line_Pa[k] = 5e6;
		r->in.Pw_Pa[k] = 2e6;
	}
	set_V(r, V);
	r->in.t_s = 0.0;
	r->p.rw_m = RW;
	r->tr.mu_nominal = 0.3;
	abs_init(&r->p, &r->s, omega0, V);
}

static void rig_new(rig *r, abs_mode mode, double V)
{
	params_model(&r->p);
	r->p.mode = mode;
	rig_start(r, V);
}

/* One tick with the circumferential speeds u[k] (m/s). */
static unsigned rig_tick(rig *r, const double u[ABS_NWHEELS])
{
	unsigned m;
	int k;

	for (k = 0; k < ABS_NWHEELS; k++)
		r->in.omega_radps[k] = u[k] / RW;
	m = abs_tick(&r->p, &r->s, &r->in, &r->tr);
	r->in.t_s += TS;
	return m;
}

/* One tick: wheel k at u, the other wheels rolling free at their V_true. */
static unsigned rig_tick1(rig *r, int k, double u)
{
	double uu[ABS_NWHEELS];
	int i;

	for (i = 0; i < ABS_NWHEELS; i++)
		uu[i] = r->tr.V_ref_mps[i];
	uu[k] = u;
	return rig_tick(r, uu);
}

/* From a fresh rig at V = 10 m/s: tick 0 rolling, then wheel k loses
 * 0.12 m/s per tick (-2.45 g) until it enters phase 3; returns its u. */
static double drive_to_dump(rig *r, int k)
{
	double u = r->tr.V_ref_mps[k];
	int i;

	rig_tick1(r, k, u);
	for (i = 0; i < 20 && r->s.phase[k] != ABS_PHASE_DUMP; i++) {
		u -= 0.12;
		rig_tick1(r, k, u);
	}
	assert_int_equal(r->s.phase[k], ABS_PHASE_DUMP);
	return u;
}

static void test_names(void **state)
{
	(void)state;
	assert_string_equal(abs_phase_name(ABS_PHASE_NONE), "none");
	assert_string_equal(abs_phase_name(ABS_PHASE_BUILD), "build");
	assert_string_equal(abs_phase_name(ABS_PHASE_SLOW), "slow");
	assert_string_equal(abs_phase_name(ABS_PHASE_DUMP), "dump");
	assert_string_equal(abs_phase_name(ABS_PHASE_REACCEL), "reaccel");
	assert_string_equal(abs_phase_name(ABS_PHASE_REAPPLY), "reapply");
	assert_string_equal(abs_phase_name((abs_phase)9), "?");
	assert_string_equal(abs_valve_name(VALVE_APPLY), "apply");
	assert_string_equal(abs_valve_name(VALVE_FAST), "fast");
	assert_string_equal(abs_valve_name(VALVE_SLOW), "slow");
	assert_string_equal(abs_valve_name(VALVE_HOLD), "hold");
	assert_string_equal(abs_valve_name(VALVE_DUMP), "dump");
	assert_string_equal(abs_valve_name((abs_valve)7), "?");
	assert_string_equal(abs_mode_name(ABS_OFF), "off");
	assert_string_equal(abs_mode_name(ABS_FIXED), "fixed");
	assert_string_equal(abs_mode_name(ABS_VARIABLE), "variable");
	assert_string_equal(abs_mode_name(ABS_ADAPTIVE), "adaptive");
	assert_string_equal(abs_mode_name(ABS_PLUGIN), "plugin");
	assert_string_equal(abs_mode_name((abs_mode)5), "?");
}

static void test_init(void **state)
{
	rig r;
	int k;

	(void)state;
	rig_new(&r, ABS_FIXED, 12.0);
	for (k = 0; k < ABS_NWHEELS; k++) {
		assert_int_equal(r.s.phase[k], ABS_PHASE_BUILD);
		assert_int_equal(r.s.valve[k], VALVE_APPLY);
		assert_int_equal(r.s.cycles[k], 0);
		assert_close(r.s.omega_prev[k], 12.0 / RW, 1e-12);
	}
	assert_int_equal(r.s.have_prev, 0);
	assert_close(r.s.V_ref_est_mps, 12.0, 0.0);
	assert_close(r.s.lam1_rear, 0.08, 0.0);
	assert_int_equal(r.s.zeta_init, 0);

	rig_new(&r, ABS_VARIABLE, 12.0);
	assert_close(r.s.lam1_rear, 0.02, 0.0);
	assert_close(abs_threshold(&r.p, &r.s, 0), 0.08, 0.0);
	assert_close(abs_threshold(&r.p, &r.s, 1), 0.08, 0.0);
	assert_close(abs_threshold(&r.p, &r.s, 2), 0.02, 0.0);
	assert_close(abs_threshold(&r.p, &r.s, 3), 0.02, 0.0);

	rig_new(&r, ABS_OFF, 12.0);
	for (k = 0; k < ABS_NWHEELS; k++) {
		assert_int_equal(r.s.phase[k], ABS_PHASE_NONE);
		assert_int_equal(r.s.valve[k], VALVE_APPLY);
	}
}

/* (7.1): aw = 0 at the first tick whatever the sample, then differences. */
static void test_wheel_acceleration(void **state)
{
	rig r;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	rig_tick1(&r, 0, 9.0);
	assert_close(r.s.aw_mps2[0], 0.0, 0.0);
	assert_int_equal(r.s.have_prev, 1);
	rig_tick1(&r, 0, 9.0);
	assert_close(r.s.aw_mps2[0], 0.0, 0.0);
	rig_tick1(&r, 0, 8.95);
	assert_close(r.s.aw_mps2[0], -10.0, 1e-9);
	rig_tick1(&r, 0, 9.0);
	assert_close(r.s.aw_mps2[0], 10.0, 1e-9);
	assert_close(r.s.aw_mps2[1], 0.0, 1e-12);
	assert_close(r.s.omega_prev[0], 9.0 / RW, 1e-12);
}

/* (7.2) with the true reference: per-wheel V_true, V_eps, clamp to [-1, 1]. */
static void test_slip_true_reference(void **state)
{
	rig r;
	double u[ABS_NWHEELS] = { 9.0, 20.0, 0.0, 0.0 };

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	r.tr.V_ref_mps[0] = 10.0;
	r.tr.V_ref_mps[1] = 8.0;
	r.tr.V_ref_mps[2] = 0.05;
	r.tr.V_ref_mps[3] = 12.0;
	rig_tick(&r, u);
	assert_close(r.s.V_ref_mps[0], 10.0, 0.0);
	assert_close(r.s.V_ref_mps[1], 8.0, 0.0);
	assert_close(r.s.V_ref_mps[2], 0.05, 0.0);
	assert_close(r.s.V_ref_mps[3], 12.0, 0.0);
	assert_close(r.s.lam[0], 0.1, 1e-12);
	assert_close(r.s.lam[1], -1.0, 0.0);           /* -1.5 clamped */
	assert_close(r.s.lam[2], 0.05 / 0.1, 1e-12);   /* denominator V_eps */
	assert_close(r.s.lam[3], 1.0, 1e-12);
}

/* The full cycle of 7.4 on the front-left wheel, V = 10 m/s throughout. */
static void test_cycle_sequence(void **state)
{
	static const struct { double u, Pw; } script[] = {
		{ 10.00, 2.0e6 },                        /* 0: rolling            */
		{ 9.88, 2.2e6 }, { 9.76, 2.4e6 },        /* -2.45 g, slip < lam1  */
		{ 9.64, 2.6e6 }, { 9.52, 2.8e6 },
		{ 9.40, 2.9e6 }, { 9.28, 2.95e6 },       /* 6: lam 0.072          */
		{ 9.16, 3.0e6 },                         /* 7: lam 0.084 -> 3     */
		{ 9.14, 2.8e6 },                         /* aw -4: stays 3        */
		{ 9.14, 2.6e6 },                         /* aw = 0: stays 3       */
		{ 9.145, 2.4e6 },                        /* aw +1 -> 4            */
		{ 9.175, 2.2e6 },                        /* aw +6 >= +a -> 5 FAST */
		{ 9.205, 1.5e6 },                        /* Pw < 0.8 P_dump: 5    */
		{ 9.235, 2.5e6 },                        /* Pw >= 2.4 MPa -> 2    */
		{ 9.25, 2.6e6 },                         /* lam 0.075: stays 2    */
		{ 9.13, 3.2e6 },                         /* -2.45 g, lam 0.087 -> 3 */
	};
	static const abs_phase want[] = {
		ABS_PHASE_BUILD, ABS_PHASE_BUILD, ABS_PHASE_BUILD, ABS_PHASE_BUILD,
		ABS_PHASE_BUILD, ABS_PHASE_BUILD, ABS_PHASE_BUILD, ABS_PHASE_DUMP,
		ABS_PHASE_DUMP, ABS_PHASE_DUMP, ABS_PHASE_REACCEL, ABS_PHASE_REAPPLY,
		ABS_PHASE_REAPPLY, ABS_PHASE_SLOW, ABS_PHASE_SLOW, ABS_PHASE_DUMP,
	};
	static const abs_phase path[] = {
		ABS_PHASE_BUILD, ABS_PHASE_DUMP, ABS_PHASE_REACCEL,
		ABS_PHASE_REAPPLY, ABS_PHASE_SLOW, ABS_PHASE_DUMP
	};
	static const abs_valve valve_of[] = {
		VALVE_APPLY, VALVE_APPLY, VALVE_SLOW, VALVE_DUMP, VALVE_DUMP, VALVE_FAST
	};
	abs_phase seen[16];
	int nseen = 0;
	size_t i;
	rig r;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	for (i = 0; i < sizeof script / sizeof script[0]; i++) {
		abs_phase before = r.s.phase[0];
		unsigned m;
		int k;

		r.in.Pw_Pa[0] = script[i].Pw;
		m = rig_tick1(&r, 0, script[i].u);
		assert_int_equal(r.s.phase[0], want[i]);
		assert_int_equal(r.s.valve[0], valve_of[want[i]]);
		/* valve-change mask: only wheel 0 moves, and only on a new valve */
		assert_int_equal(m, valve_of[before] != valve_of[want[i]] ? 1u : 0u);
		for (k = 1; k < ABS_NWHEELS; k++) {
			assert_int_equal(r.s.phase[k], ABS_PHASE_BUILD);
			assert_int_equal(r.s.valve[k], VALVE_APPLY);
		}
		if (nseen == 0 || seen[nseen - 1] != r.s.phase[0])
			seen[nseen++] = r.s.phase[0];
		if (i == 6) {
			/* decelerating beyond -a, but slip below lam1: no trigger */
			assert_true(r.s.aw_mps2[0] <= -1.0 * G);
			assert_close(r.s.lam[0], 0.072, 1e-9);
		}
		if (i == 7) {
			assert_close(r.s.aw_mps2[0], -24.0, 1e-6);
			assert_close(r.s.lam[0], 0.084, 1e-9);
			assert_close(r.s.P_dump_Pa[0], 3.0e6, 0.0);
			assert_int_equal(r.s.cycles[0], 1);
		}
		if (i == 9)
			assert_close(r.s.aw_mps2[0], 0.0, 0.0);
		if (i >= 7 && i < 15) {
			assert_int_equal(r.s.cycles[0], 1);
			assert_close(r.s.P_dump_Pa[0], 3.0e6, 0.0);
		}
	}
	assert_int_equal(nseen, (int)(sizeof path / sizeof path[0]));
	for (i = 0; i < sizeof path / sizeof path[0]; i++)
		assert_int_equal(seen[i], path[i]);
	assert_int_equal(r.s.cycles[0], 2);
	assert_close(r.s.P_dump_Pa[0], 3.2e6, 0.0);
	for (i = 1; i < ABS_NWHEELS; i++)
		assert_int_equal(r.s.cycles[i], 0);
}

/* Slip-only trigger: -0.47 g never reaches -a; dump exactly when lam >= lam1 + dlam_s. */
static void test_slip_only_trigger(void **state)
{
	rig r;
	double u = 10.0;
	int i, below = 0, done = 0;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	rig_tick1(&r, 0, u);
	for (i = 0; i < 100 && !done; i++) {
		u -= 0.023;
		rig_tick1(&r, 0, u);
		assert_close(r.s.aw_mps2[0], -4.6, 1e-6);
		if (r.s.lam[0] < 0.11 - 1e-12) {
			assert_int_equal(r.s.phase[0], ABS_PHASE_BUILD);
			if (r.s.lam[0] >= 0.08)
				below++;
		} else {
			assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
			assert_true(r.s.lam[0] < 0.11 + 0.0023 + 1e-9);
			done = 1;
		}
	}
	assert_true(done);
	assert_true(below >= 10);   /* lam in [lam1, lam1 + dlam_s): no dump */
	assert_int_equal(r.s.cycles[0], 1);
}

/* lam_hi: with the slip-only margin pushed out of the way, lam_hi triggers. */
static void test_lam_hi(void **state)
{
	rig r;
	double u = 10.0;
	int i, done = 0;

	(void)state;
	params_model(&r.p);
	r.p.dlam_trigger = 0.5;
	rig_start(&r, 10.0);
	rig_tick1(&r, 0, u);
	for (i = 0; i < 200 && !done; i++) {
		u -= 0.023;
		rig_tick1(&r, 0, u);
		if (r.s.lam[0] < 0.30 - 1e-12) {
			assert_int_equal(r.s.phase[0], ABS_PHASE_BUILD);
		} else {
			assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
			assert_true(r.s.lam[0] < 0.30 + 0.0023 + 1e-9);
			done = 1;
		}
	}
	assert_true(done);
}

/* aw exactly 0 (a locked or steady wheel) keeps phase 3 for ever. */
static void test_dump_needs_positive_aw(void **state)
{
	rig r;
	double u;
	int i;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	u = drive_to_dump(&r, 0);
	for (i = 0; i < 50; i++) {
		rig_tick1(&r, 0, u);
		assert_close(r.s.aw_mps2[0], 0.0, 0.0);
		assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
	}
	/* a locked wheel: the same */
	rig_tick1(&r, 0, 0.0);
	for (i = 0; i < 50; i++) {
		rig_tick1(&r, 0, 0.0);
		assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
	}
	assert_int_equal(r.s.cycles[0], 1);
	/* the smallest positive step leaves */
	rig_tick1(&r, 0, 1e-3);
	assert_true(r.s.aw_mps2[0] > 0.0);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
}

/* RECOVERED: 3 -> 4 and 4 -> 5 while the wheel still decelerates. */
static void test_recovered_exits(void **state)
{
	rig r;
	unsigned m;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	drive_to_dump(&r, 0);               /* u = 9.16 */
	/* the car slows under the wheel: lam 0.041 > rec_frac lam1, aw < 0 */
	set_V(&r, 9.159 / (1.0 - 0.041));
	rig_tick1(&r, 0, 9.159);
	assert_close(r.s.lam[0], 0.041, 1e-9);
	assert_true(r.s.aw_mps2[0] < 0.0);
	assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
	/* lam 0.039 < 0.04: recovered although aw < 0 */
	set_V(&r, 9.158 / (1.0 - 0.039));
	m = rig_tick1(&r, 0, 9.158);
	assert_true(r.s.aw_mps2[0] < 0.0);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	assert_int_equal(r.s.valve[0], VALVE_DUMP);
	assert_int_equal(m, 0u);
	/* still recovered, aw < +a: exit (a) before (c) -> 5 */
	m = rig_tick1(&r, 0, 9.157);
	assert_true(r.s.lam[0] < 0.04);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REAPPLY);
	assert_int_equal(r.s.valve[0], VALVE_FAST);
	assert_int_equal(m, 1u);
	/* phase 5, no trigger, aw < +a -> 2 even with Pw far below kappa5 P_dump */
	r.in.Pw_Pa[0] = 0.1e6;
	m = rig_tick1(&r, 0, 9.156);
	assert_int_equal(r.s.phase[0], ABS_PHASE_SLOW);
	assert_int_equal(r.s.valve[0], VALVE_SLOW);
	assert_int_equal(m, 1u);
	/* phase 2 has no exit but DUMP_TRIGGER: recovery, +a, low slip keep it */
	rig_tick1(&r, 0, 9.3);
	rig_tick1(&r, 0, 9.5);
	rig_tick1(&r, 0, 9.5);
	assert_int_equal(r.s.phase[0], ABS_PHASE_SLOW);
	assert_int_equal(r.s.cycles[0], 1);
}

/* Only one transition per tick: 3 -> 4 -> 5 takes two ticks. */
static void test_one_transition_per_tick(void **state)
{
	rig r;
	double u;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	u = drive_to_dump(&r, 0);           /* lam 0.084 */
	u += 0.03;                          /* aw +6 >= +a, lam 0.081 */
	rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	u += 0.03;
	rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REAPPLY);
}

/* Phase 4 exits (b) and (c), and a phase 4 that none of them leaves. */
static void test_phase4_exits(void **state)
{
	rig r;
	double u;
	unsigned m;

	(void)state;
	/* (c): lam < lam1 and 0 <= aw < +a -> 2 */
	rig_new(&r, ABS_FIXED, 10.0);
	u = drive_to_dump(&r, 0);
	u += 0.005;
	rig_tick1(&r, 0, u);                /* aw +1 -> 4 */
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	u += 0.005;
	set_V(&r, u / (1.0 - 0.06));        /* lam 0.06: neither recovered nor lam1 */
	m = rig_tick1(&r, 0, u);
	assert_close(r.s.lam[0], 0.06, 1e-9);
	assert_int_equal(r.s.phase[0], ABS_PHASE_SLOW);
	assert_int_equal(r.s.valve[0], VALVE_SLOW);
	assert_int_equal(m, 1u);

	/* no exit: lam in [lam1, lam1 + dlam_s) with 0 < aw < +a stays in 4 */
	rig_new(&r, ABS_FIXED, 10.0);
	u = drive_to_dump(&r, 0);
	u += 0.005;
	rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	u += 0.005;
	set_V(&r, u / (1.0 - 0.09));
	rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	/* (a) needs lam < lam1 + dlam_s: aw +6 at lam 0.12 stays in 4 ... */
	u += 0.03;
	set_V(&r, u / (1.0 - 0.12));
	rig_tick1(&r, 0, u);
	assert_true(r.s.aw_mps2[0] >= 0.4 * G);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	assert_int_equal(r.s.cycles[0], 1);
	/* ... (b): aw < 0 with DUMP_TRIGGER -> 3, a new cycle, P_dump = Pw now */
	r.in.Pw_Pa[0] = 0.7e6;
	u -= 0.001;
	set_V(&r, u / (1.0 - 0.12));
	m = rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
	assert_int_equal(r.s.cycles[0], 2);
	assert_close(r.s.P_dump_Pa[0], 0.7e6, 0.0);
	assert_int_equal(m, 0u);            /* DUMP -> DUMP: no valve change */
}

/* Phase 5: DUMP_TRIGGER is checked before the exits to 2. */
static void test_phase5_trigger_first(void **state)
{
	rig r;
	double u;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	u = drive_to_dump(&r, 0);
	u += 0.005;
	rig_tick1(&r, 0, u);                /* -> 4 */
	u += 0.03;
	rig_tick1(&r, 0, u);                /* -> 5 */
	assert_int_equal(r.s.phase[0], ABS_PHASE_REAPPLY);
	/* hard deceleration, lam >= lam1 and Pw above kappa5 P_dump: -> 3 */
	r.in.Pw_Pa[0] = 2.9e6;
	u -= 0.12;
	rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
	assert_int_equal(r.s.cycles[0], 2);
	assert_close(r.s.P_dump_Pa[0], 2.9e6, 0.0);
}

/* phase4_hold: phase 4 commands HOLD. */
static void test_phase4_hold(void **state)
{
	rig r;
	double u;
	unsigned m;

	(void)state;
	params_model(&r.p);
	r.p.phase4_hold = 1;
	rig_start(&r, 10.0);
	u = drive_to_dump(&r, 0);
	assert_int_equal(r.s.valve[0], VALVE_DUMP);
	u += 0.005;
	m = rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	assert_int_equal(r.s.valve[0], VALVE_HOLD);
	assert_int_equal(m, 1u);
	u += 0.03;
	m = rig_tick1(&r, 0, u);
	assert_int_equal(r.s.phase[0], ABS_PHASE_REAPPLY);
	assert_int_equal(r.s.valve[0], VALVE_FAST);
	assert_int_equal(m, 1u);
}

/* The returned mask names every wheel whose valve changed, by bit k. */
static void test_valve_mask(void **state)
{
	rig r;
	double u[ABS_NWHEELS] = { 10.0, 10.0, 10.0, 10.0 };
	unsigned m = 0;
	int i;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	assert_int_equal(rig_tick(&r, u), 0u);
	for (i = 0; i < 7; i++) {
		u[0] -= 0.12;
		u[2] -= 0.12;
		m = rig_tick(&r, u);
		if (i < 6)
			assert_int_equal(m, 0u);
	}
	assert_int_equal(m, 0x5u);
	assert_int_equal(r.s.valve[0], VALVE_DUMP);
	assert_int_equal(r.s.valve[2], VALVE_DUMP);
	assert_int_equal(r.s.valve[1], VALVE_APPLY);
	assert_int_equal(r.s.valve[3], VALVE_APPLY);
	/* RR now dumps alone; FL and RL keep DUMP */
	for (i = 0; i < 7; i++) {
		u[3] -= 0.12;
		m = rig_tick(&r, u);
		if (i < 6)
			assert_int_equal(m, 0u);
	}
	assert_int_equal(m, 0x8u);
	/* FR to 3, FL 3 -> 4 (DUMP -> DUMP, no bit) in the same tick */
	for (i = 0; i < 7; i++) {
		u[1] -= 0.12;
		if (i == 6)
			u[0] += 0.005;
		m = rig_tick(&r, u);
	}
	assert_int_equal(r.s.phase[0], ABS_PHASE_REACCEL);
	assert_int_equal(r.s.phase[1], ABS_PHASE_DUMP);
	assert_int_equal(m, 0x2u);
}

/* Rear wheels use the rear threshold (fixed mode: slip_threshold_rear). */
static void test_rear_threshold_fixed(void **state)
{
	rig r;
	double u[ABS_NWHEELS] = { 10.0, 10.0, 10.0, 10.0 };
	int i, front_at = -1, rear_at = -1;

	(void)state;
	params_model(&r.p);
	r.p.slip_threshold_rear = 0.15;
	rig_start(&r, 10.0);
	assert_close(abs_threshold(&r.p, &r.s, 0), 0.08, 0.0);
	assert_close(abs_threshold(&r.p, &r.s, 1), 0.08, 0.0);
	assert_close(abs_threshold(&r.p, &r.s, 2), 0.15, 0.0);
	assert_close(abs_threshold(&r.p, &r.s, 3), 0.15, 0.0);
	rig_tick(&r, u);
	for (i = 1; i <= 20; i++) {
		u[0] -= 0.12;
		u[2] -= 0.12;
		rig_tick(&r, u);
		if (front_at < 0 && r.s.phase[0] == ABS_PHASE_DUMP)
			front_at = i;
		if (rear_at < 0 && r.s.phase[2] == ABS_PHASE_DUMP)
			rear_at = i;
		if (rear_at < 0)
			assert_true(r.s.lam[2] < 0.15);
	}
	assert_int_equal(front_at, 7);      /* lam 0.084 >= 0.08 */
	assert_int_equal(rear_at, 13);      /* lam 0.156 >= 0.15 */
}

/* Variable mode: rear wheels follow s->lam1_rear in abs_tick. */
static void test_rear_threshold_variable(void **state)
{
	rig r;
	double u[ABS_NWHEELS] = { 10.0, 10.0, 10.0, 10.0 };
	int i, front_at = -1, rear_at = -1;

	(void)state;
	rig_new(&r, ABS_VARIABLE, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	assert_close(r.s.lam1_rear, 0.05, 1e-12);
	assert_close(abs_threshold(&r.p, &r.s, 3), 0.05, 1e-12);
	rig_tick(&r, u);
	for (i = 1; i <= 10; i++) {
		u[0] -= 0.12;
		u[3] -= 0.12;
		rig_tick(&r, u);
		if (front_at < 0 && r.s.phase[0] == ABS_PHASE_DUMP)
			front_at = i;
		if (rear_at < 0 && r.s.phase[3] == ABS_PHASE_DUMP)
			rear_at = i;
	}
	assert_int_equal(front_at, 7);      /* 0.084 >= 0.08 */
	assert_int_equal(rear_at, 5);       /* 0.060 >= 0.05, 0.048 below */
}

/* Passive: line pressure below P_arm (per circuit) or V_ref below V_min. */
static void test_passive(void **state)
{
	rig r;
	double u[ABS_NWHEELS] = { 10.0, 10.0, 10.0, 10.0 };
	unsigned m;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	rig_tick(&r, u);
	r.in.P_line_Pa[0] = r.in.P_line_Pa[1] = 0.049e6;   /* front circuit low */
	u[0] = u[2] = 0.0;                                  /* both lock */
	m = rig_tick(&r, u);
	assert_int_equal(r.s.passive[0], 1);
	assert_int_equal(r.s.passive[1], 1);
	assert_int_equal(r.s.passive[2], 0);
	assert_int_equal(r.s.phase[0], ABS_PHASE_BUILD);
	assert_int_equal(r.s.valve[0], VALVE_APPLY);
	assert_int_equal(r.s.cycles[0], 0);
	assert_int_equal(r.s.phase[2], ABS_PHASE_DUMP);
	assert_int_equal(m, 0x4u);
	/* signals are still formed and the sample stored on passive ticks */
	assert_close(r.s.lam[0], 1.0, 1e-12);
	assert_true(r.s.aw_mps2[0] < -1000.0);
	assert_close(r.s.omega_prev[0], 0.0, 0.0);
	/* P_line exactly P_arm is armed: the locked wheel dumps, aw = 0 now */
	r.in.P_line_Pa[0] = 0.05e6;
	m = rig_tick(&r, u);
	assert_int_equal(r.s.passive[0], 0);
	assert_close(r.s.aw_mps2[0], 0.0, 0.0);
	assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);     /* lam 1 >= lam_hi */
	assert_int_equal(r.s.cycles[0], 1);
	assert_int_equal(m, 0x1u);

	/* V_ref below V_min: phase 3 falls back to 1, APPLY, counted nowhere */
	set_V(&r, 1.49);
	u[1] = u[3] = 1.49;
	m = rig_tick(&r, u);
	assert_int_equal(r.s.passive[0], 1);
	assert_int_equal(r.s.passive[2], 1);
	assert_int_equal(r.s.phase[0], ABS_PHASE_BUILD);
	assert_int_equal(r.s.phase[2], ABS_PHASE_BUILD);
	assert_int_equal(r.s.valve[0], VALVE_APPLY);
	assert_int_equal(m, 0x5u);
	assert_int_equal(r.s.cycles[0], 1);
	assert_int_equal(r.s.cycles[2], 1);
	/* at 1.6 m/s the locked wheels are active again and dump */
	set_V(&r, 1.6);
	u[1] = u[3] = 1.6;
	rig_tick(&r, u);
	assert_int_equal(r.s.passive[0], 0);
	assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);
	assert_int_equal(r.s.cycles[0], 2);
}

/* The previous sample is stored on passive ticks too (order of work, step 1). */
static void test_passive_keeps_samples(void **state)
{
	static const double script[] = { 10.0, 8.0, 7.5 };
	rig r;
	size_t i;

	(void)state;
	rig_new(&r, ABS_FIXED, 10.0);
	r.in.P_line_Pa[0] = r.in.P_line_Pa[1] = 0.0;
	for (i = 0; i < sizeof script / sizeof script[0]; i++) {
		rig_tick1(&r, 0, script[i]);
		assert_int_equal(r.s.passive[0], 1);
		assert_int_equal(r.s.phase[0], ABS_PHASE_BUILD);
		assert_close(r.s.omega_prev[0], script[i] / RW, 1e-12);
	}
	assert_close(r.s.aw_mps2[0], -100.0, 1e-9);
	r.in.P_line_Pa[0] = r.in.P_line_Pa[1] = 1e6;
	rig_tick1(&r, 0, 7.5);
	assert_int_equal(r.s.passive[0], 0);
	assert_close(r.s.aw_mps2[0], 0.0, 0.0);
	assert_int_equal(r.s.phase[0], ABS_PHASE_DUMP);   /* lam 0.25 >= 0.11 */
	rig_tick1(&r, 0, 7.4);
	assert_close(r.s.aw_mps2[0], -20.0, 1e-9);
}

/* ABS off: phases stay 0, nothing changes, signals and samples still kept. */
static void test_abs_off(void **state)
{
	rig r;
	double u[ABS_NWHEELS] = { 10.0, 10.0, 10.0, 10.0 };
	int i, k;

	(void)state;
	rig_new(&r, ABS_OFF, 10.0);
	for (i = 0; i < 30; i++) {
		for (k = 0; k < ABS_NWHEELS; k++)
			u[k] = fmax(u[k] - 0.3 * (k + 1), 0.0);
		assert_int_equal(rig_tick(&r, u), 0u);
		for (k = 0; k < ABS_NWHEELS; k++) {
			assert_int_equal(r.s.phase[k], ABS_PHASE_NONE);
			assert_int_equal(r.s.valve[k], VALVE_APPLY);
			assert_int_equal(r.s.cycles[k], 0);
			assert_int_equal(r.s.passive[k], 0);
			assert_close(r.s.omega_prev[k], u[k] / RW, 1e-12);
		}
	}
	/* off reads no truth record: the controller slip stays as abs_init
	 * left it */
	assert_close(r.s.lam[3], 0.0, 0.0);
}

/* Estimated reference: falls at a_ref with locked wheels. */
static void test_reference_estimated_locked(void **state)
{
	static const struct { double mu, ref_g, a_g; } cases[] = {
		{ 0.3, 0.0, 0.3 }, { 0.49, 0.0, 0.49 }, { 0.5, 0.0, 0.5 }, { 0.8, 0.0, 0.8 },
		{ 0.3, 0.7, 0.7 }, { 0.8, 0.2, 0.2 }
	};
	double locked[ABS_NWHEELS] = { 0.0, 0.0, 0.0, 0.0 };
	size_t c;
	int i, k;

	(void)state;
	for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		rig r;

		params_model(&r.p);
		r.p.reference = ABS_REF_ESTIMATED;
		r.p.ref_decel_g = cases[c].ref_g;
		rig_start(&r, 20.0);
		r.tr.mu_nominal = cases[c].mu;
		set_V(&r, 100.0);               /* ignored by the estimate */
		for (i = 1; i <= 100; i++) {
			rig_tick(&r, locked);
			assert_close(r.s.V_ref_est_mps, 20.0 - i * cases[c].a_g * G * TS, 1e-9);
			for (k = 0; k < ABS_NWHEELS; k++) {
				assert_close(r.s.V_ref_mps[k], r.s.V_ref_est_mps, 0.0);
				assert_close(r.s.lam[k], 1.0, 1e-12);
			}
		}
	}
}

/* Estimated reference: follows the fastest wheel when it falls slower than a_ref;
 * V_ref below V_min makes every wheel passive. */
static void test_reference_estimated_follow(void **state)
{
	static const double off[ABS_NWHEELS] = { 0.5, 0.0, 0.2, 1.0 };
	double u[ABS_NWHEELS];
	rig r;
	int i, k;

	(void)state;
	params_model(&r.p);
	r.p.reference = ABS_REF_ESTIMATED;
	rig_start(&r, 10.0);
	for (i = 0; i < 200; i++) {
		double top = 10.0 - 0.2 * G * TS * i;   /* 0.2 g < a_ref = mu g = 0.3 g */

		for (k = 0; k < ABS_NWHEELS; k++)
			u[k] = top - off[k];
		rig_tick(&r, u);
		assert_close(r.s.V_ref_est_mps, top, 1e-9);
		assert_close(r.s.lam[1], 0.0, 1e-9);
		assert_close(r.s.lam[3], 1.0 / top, 1e-9);
	}
	/* a wheel spinning up above the estimate pulls it up at once */
	u[2] = 12.0;
	rig_tick(&r, u);
	assert_close(r.s.V_ref_est_mps, 12.0, 1e-9);
	assert_close(r.s.lam[2], 0.0, 1e-12);

	/* all wheels locked from 2 m/s: passive once V_ref < 1.5 m/s */
	rig_start(&r, 2.0);
	for (k = 0; k < ABS_NWHEELS; k++)
		u[k] = 0.0;
	for (i = 1; i <= 40; i++) {
		rig_tick(&r, u);
		for (k = 0; k < ABS_NWHEELS; k++) {
			int want = r.s.V_ref_est_mps < 1.5;

			assert_int_equal(r.s.passive[k], want);
			assert_int_equal(r.s.phase[k], want ? ABS_PHASE_BUILD : ABS_PHASE_DUMP);
		}
	}
	assert_true(r.s.V_ref_est_mps < 1.5);    /* 2 - 40 * 0.0147 = 1.41 (a_ref 0.3 g) */
}

/* Modulator law (7.3) for every valve, clamped and unclamped. */
static void test_modulator(void **state)
{
	abs_params p;
	const double line = 5e6;

	(void)state;
	params_model(&p);
	/* APPLY and FAST: up to R_fast, down unlimited */
	assert_close(abs_modulator_rate(&p, VALVE_APPLY, 0.0, line), 100e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_APPLY, 4.5e6, line), 50e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_APPLY, 6e6, line), -100e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_APPLY, 10e6, 0.0), -1e9, 1e-2);
	assert_close(abs_modulator_rate(&p, VALVE_APPLY, line, line), 0.0, 0.0);
	assert_close(abs_modulator_rate(&p, VALVE_FAST, 0.0, line), 100e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_FAST, 4.5e6, line), 50e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_FAST, 10e6, 0.0), -1e9, 1e-2);
	/* SLOW: up to R_slow */
	assert_close(abs_modulator_rate(&p, VALVE_SLOW, 0.0, line), 15e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_SLOW, 4.9e6, line), 10e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_SLOW, 10e6, 0.0), -1e9, 1e-2);
	/* HOLD: never up, follows the line down */
	assert_close(abs_modulator_rate(&p, VALVE_HOLD, 0.0, line), 0.0, 0.0);
	assert_close(abs_modulator_rate(&p, VALVE_HOLD, 4.9e6, line), 0.0, 0.0);
	assert_close(abs_modulator_rate(&p, VALVE_HOLD, 5.5e6, line), -50e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_HOLD, 10e6, 0.0), -1e9, 1e-2);
	/* DUMP: toward 0 at most R_dump, whatever the line */
	assert_close(abs_modulator_rate(&p, VALVE_DUMP, 5e6, line), -80e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_DUMP, 5e6, 0.0), -80e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_DUMP, 0.5e6, line), -50e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_DUMP, 0.0, line), 0.0, 0.0);
	assert_close(abs_modulator_rate(&p, VALVE_DUMP, -1e3, line), 0.0, 0.0);
	/* the rates follow the parameters */
	p.tau_h_s = 0.02;
	p.R_fast_Paps = 200e6;
	assert_close(abs_modulator_rate(&p, VALVE_FAST, 0.0, line), 200e6, 1e-3);
	assert_close(abs_modulator_rate(&p, VALVE_FAST, 2e6, line), 150e6, 1e-3);
}

/* Section 8.2 mapping. */
static void test_variable_mapping(void **state)
{
	rig r;

	(void)state;
	rig_new(&r, ABS_VARIABLE, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.9, 0, 0.01);
	assert_int_equal(r.s.zeta_init, 1);
	assert_close(r.s.zeta_f, 0.9, 0.0);            /* first update: no filter */
	assert_close(r.s.lam1_rear, 0.02, 1e-12);

	rig_new(&r, ABS_VARIABLE, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	assert_close(r.s.lam1_rear, 0.05, 1e-12);

	rig_new(&r, ABS_VARIABLE, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.7, 0, 0.01);
	assert_close(r.s.lam1_rear, 0.035, 1e-12);     /* g = 0.5 */

	rig_new(&r, ABS_VARIABLE, 10.0);                /* over-damped: clamp to 1 */
	abs_update_threshold(&r.p, &r.s, 1.7, 0, 0.01);
	assert_close(r.s.zeta_f, 1.0, 0.0);
	assert_close(r.s.lam1_rear, 0.02, 1e-12);

	rig_new(&r, ABS_VARIABLE, 10.0);                /* below 0: clamp to 0 */
	abs_update_threshold(&r.p, &r.s, -1.0, 0, 0.01);
	assert_close(r.s.zeta_f, 0.0, 0.0);
	assert_close(r.s.lam1_rear, 0.05, 1e-12);

	rig_new(&r, ABS_VARIABLE, 10.0);                /* spin: minimum */
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	abs_update_threshold(&r.p, &r.s, 0.3, 1, 0.01);
	assert_close(r.s.lam1_rear, 0.02, 1e-12);
	assert_close(r.s.zeta_f, 0.5, 0.0);            /* held */
}

/* (8.1): first-order filter with dt/(tau + dt), held while spinning. */
static void test_variable_filter(void **state)
{
	rig r;
	int i;
	double z;

	(void)state;
	rig_new(&r, ABS_VARIABLE, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.9, 0, 0.01);
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	/* 0.01/(0.05 + 0.01) = 1/6 of the way */
	assert_close(r.s.zeta_f, 0.9 - 0.4 / 6.0, 1e-12);
	assert_close(r.s.lam1_rear, 0.02 + 0.03 * (0.4 / 6.0) / 0.4, 1e-12);
	z = 0.9 - 0.4 / 6.0;
	for (i = 2; i <= 60; i++) {
		abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
		z += (0.5 - z) / 6.0;
		assert_close(r.s.zeta_f, z, 1e-12);
		assert_close(r.s.zeta_f, 0.5 + 0.4 * pow(5.0 / 6.0, i), 1e-12);
	}
	/* converged: 0.4 (5/6)^60 = 7e-6 left, lam1_r within 1e-6 below max */
	assert_true(r.s.lam1_rear < 0.05);
	assert_close(r.s.lam1_rear, 0.05, 1e-6);
	/* spin: zeta_f held, threshold at the minimum, back to the map after */
	z = r.s.zeta_f;
	for (i = 0; i < 10; i++) {
		abs_update_threshold(&r.p, &r.s, -1.0, 1, 0.01);
		assert_close(r.s.zeta_f, z, 0.0);
		assert_close(r.s.lam1_rear, 0.02, 0.0);
	}
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	assert_close(r.s.zeta_f, z + (0.5 - z) / 6.0, 1e-12);
	assert_close(r.s.lam1_rear,
	             0.02 + 0.03 * (0.9 - r.s.zeta_f) / 0.4, 1e-12);
	/* another interval: dt 0.05 gives half the way */
	z = r.s.zeta_f;
	abs_update_threshold(&r.p, &r.s, 0.9, 0, 0.05);
	assert_close(r.s.zeta_f, z + (0.9 - z) / 2.0, 1e-12);
}

/* Spin at the first update, NaN, and the modes that ignore the update. */
static void test_variable_ignored(void **state)
{
	rig r;

	(void)state;
	/* spin before any damping value: minimum, filter still uninitialised */
	rig_new(&r, ABS_VARIABLE, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.2, 1, 0.01);
	assert_int_equal(r.s.zeta_init, 0);
	assert_close(r.s.lam1_rear, 0.02, 0.0);
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	assert_close(r.s.zeta_f, 0.5, 0.0);            /* first real update */
	assert_close(r.s.lam1_rear, 0.05, 1e-12);

	/* NaN: nothing changes, spin or not */
	abs_update_threshold(&r.p, &r.s, NAN, 0, 0.01);
	abs_update_threshold(&r.p, &r.s, NAN, 1, 0.01);
	assert_close(r.s.zeta_f, 0.5, 0.0);
	assert_close(r.s.lam1_rear, 0.05, 1e-12);
	rig_new(&r, ABS_VARIABLE, 10.0);
	abs_update_threshold(&r.p, &r.s, NAN, 0, 0.01);
	assert_int_equal(r.s.zeta_init, 0);
	assert_close(r.s.lam1_rear, 0.02, 0.0);

	/* fixed and off: the rear threshold stays slip_threshold_rear */
	params_model(&r.p);
	r.p.slip_threshold_rear = 0.11;
	rig_start(&r, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	abs_update_threshold(&r.p, &r.s, 0.1, 1, 0.01);
	assert_close(r.s.lam1_rear, 0.11, 0.0);
	assert_int_equal(r.s.zeta_init, 0);
	r.p.mode = ABS_OFF;
	rig_start(&r, 10.0);
	abs_update_threshold(&r.p, &r.s, 0.5, 0, 0.01);
	assert_close(r.s.lam1_rear, 0.11, 0.0);
	assert_int_equal(r.s.zeta_init, 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_names),
		cmocka_unit_test(test_init),
		cmocka_unit_test(test_wheel_acceleration),
		cmocka_unit_test(test_slip_true_reference),
		cmocka_unit_test(test_cycle_sequence),
		cmocka_unit_test(test_slip_only_trigger),
		cmocka_unit_test(test_lam_hi),
		cmocka_unit_test(test_dump_needs_positive_aw),
		cmocka_unit_test(test_recovered_exits),
		cmocka_unit_test(test_one_transition_per_tick),
		cmocka_unit_test(test_phase4_exits),
		cmocka_unit_test(test_phase5_trigger_first),
		cmocka_unit_test(test_phase4_hold),
		cmocka_unit_test(test_valve_mask),
		cmocka_unit_test(test_rear_threshold_fixed),
		cmocka_unit_test(test_rear_threshold_variable),
		cmocka_unit_test(test_passive),
		cmocka_unit_test(test_passive_keeps_samples),
		cmocka_unit_test(test_abs_off),
		cmocka_unit_test(test_reference_estimated_locked),
		cmocka_unit_test(test_reference_estimated_follow),
		cmocka_unit_test(test_modulator),
		cmocka_unit_test(test_variable_mapping),
		cmocka_unit_test(test_variable_filter),
		cmocka_unit_test(test_variable_ignored),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
