/*
 * abs_adaptive.c - the adaptive ABS controller (abs.mode = adaptive; man
 * absim(1) ADAPTIVE ABS).  Pure, and on purpose includes only its own
 * interface header: it can use nothing but abs_ecu_input (what an ECU
 * measures), its calibration and its own state.
 *
 * At a tick t_j (Ts apart), in this order:
 *
 * 1. Hydraulic model of its own.  The estimated wheel pressure is advanced
 *    over [t_{j-1}, t_j] with the valve command of that interval and the
 *    line pressure the ECU assumed at t_{j-1}, by the modulator law it is
 *    calibrated with (ten Euler sub-steps):
 *      dP_est/dt = clamp((P_tgt - P_est)/tau_h, -R_dn, R_up)     (doc/model.md 7.5)
 *    Line model: front P_lf = P_mc (pressure sensor) or, without it,
 *    P_line_assumed while the brake switch is closed (0 otherwise); rear
 *    P_lr = P_lf with EBD, else the proportioning law Pk + alpha_p (P_lf - Pk)
 *    above the knee.
 * 2. Wheel accelerations aw_k = rw (omega_k - omega_k,prev)/Ts (7.1).
 * 3. Reference speed.  With the ground-speed sensor (abs.reference = true):
 *    V_ref,k = its reading at wheel k.  Otherwise
 *      V_ref = max(max_k rw omega_k, V_ref,prev - a_ref Ts),
 *      a_ref = clamp(a_est + a_ref_margin, a_ref_min, a_ref_max)
 *    and a tick is a support point when a wheel set V_ref.
 * 4. Estimated deceleration a_est (m/s^2, > 0 braking), every tick:
 *      a_est <- max(a_est + min(1, Ts/tau_a) (a_meas - a_est), 0)
 *    with a_meas = -ax from the accelerometer; without it the braking
 *    force its own pressure estimates imply (brake_model_decel),
 *      a_meas = sum_k (kT_k max(P_est,k - Po_k, 0) + Iw aw_k/rw) / (rw m).
 * 5. Adaptation (use_adapt): with G = clamp((a_est/g - a_lo)/(a_hi - a_lo), 0, 1)
 *      lam1_f = lam_front_lo + (lam_front_hi - lam_front_lo) G   (rear alike)
 *      R_step = R_step_lo + (R_step_hi - R_step_lo) G
 *      a_dec  = a_est + a_dec_margin
 *    Without adaptation: the _lo values and a_dec = a_dec_g.
 * 6. Per wheel, lam_k = clamp((V_ref,k - rw omega_k)/max(V_ref,k, V_eps), -1, 1);
 *      TRIG = (aw <= -a_dec AND lam >= lam1) OR lam >= lam1 + dlam OR lam >= lam_hi
 *      RECOVERED = lam < rec_frac lam1
 *    passive (brake switch open, P_mc < P_arm with the sensor, or
 *    V_ref,k < V_min): phase 1, APPLY.  Otherwise at most one transition:
 *
 *  phase      valve           leaves when (in this order)
 *  1 build    APPLY           TRIG -> 3
 *  3 dump     DUMP            aw > 0 OR RECOVERED
 *                             OR (memory: P_est <= dump_floor P_mem AND lam < lam_hi) -> 4
 *  4 hold     HOLD            aw < 0 AND TRIG -> 3 (the same cycle)
 *                             RECOVERED OR lam < lam1 OR (aw has reached
 *                             +a since the dump AND aw < +a) -> 5
 *  5 reapply  FAST            TRIG -> 3
 *                             memory: P_est >= kappa P_mem; else aw < +a_acc -> 2
 *  2 step     FAST if P_est < P_goal, else HOLD (P_goal = P_est on entry,
 *             then + (1 + t_step/t_step_ramp) R_step Ts every tick, t_step
 *             the time in the phase; SLOW instead of FAST when
 *             R_step <= R_slow): TRIG -> 3
 *
 *    Entry into 3 from 1, 2 or 5 counts a cycle and stores the pressure
 *    memory P_mem = P_est (use_memory).
 * 7. Overrides of the valve command, in this order:
 *    EBD (ebd), rear wheels: HOLD while lam_r > (lam_fl + lam_fr)/2 + ebd_margin;
 *    while split mu is detected (front memories apart by more than
 *    split_ratio, or one front cycling for t_split and the other not):
 *    yaw-moment build-up delay (gma), front wheel k, other front j with a
 *    memory, P_cap = P_mem,j + gma_margin + R_gma (t - t_mem,j): HOLD at
 *    P_cap, DUMP above P_cap + R_fast Ts;
 *    select-low (select_low on, or split while split mu is detected): the
 *    rear wheel with the larger slip governs, the other follows its
 *    estimated pressure (DUMP above, FAST below, else the same command)
 *    unless it dumps for itself.
 */
#include <math.h>

#include "abs_ecu.h"

#define ECU_G 9.80665  /* standard gravity, m/s^2 */
#define HYD_SUBSTEPS 10
/* the unsupported time before a support pulse shrinks in proportion to the
 * reference speed below this (a speed error weighs more in the slip there) */
#define V_PULSE_MPS 12.0

static double clampd(double x, double lo, double hi)
{
	if (x < lo)
		return lo;
	if (x > hi)
		return hi;
	return x;
}

void abs_ecu_params_default(abs_ecu_params *p)
{
	p->period_s = 0.005;
	p->rw_m = 0.288;
	p->V_eps_mps = 0.1;
	p->V_min_mps = 1.5;
	p->P_arm_Pa = 0.05e6;
	p->tau_h_s = 0.010;
	p->R_fast_Paps = 100e6;
	p->R_slow_Paps = 15e6;
	p->R_dump_Paps = 80e6;
	p->P_line_assumed_Pa = 12e6;
	p->Pk_Pa = 3e6;
	p->alpha_p = 0.33;
	p->ebd = 0;
	p->ebd_margin = 0.01;
	p->a_lo_g = 0.3;
	p->a_hi_g = 0.9;
	p->lam_front_lo = 0.08;
	p->lam_front_hi = 0.14;
	p->lam_rear_lo = 0.08;
	p->lam_rear_hi = 0.12;
	p->R_step_lo_Paps = 3e6;
	p->R_step_hi_Paps = 10e6;
	p->a_dec_margin_g = 0.5;
	p->a_dec_g = 1.0;
	p->a_acc_g = 0.4;
	p->dlam_trigger = 0.03;
	p->lam_hi = 0.30;
	p->rec_frac = 0.5;
	p->kappa = 0.85;
	p->dump_floor = 0.8;
	p->a_ref_margin_g = 0.05;
	p->a_ref_min_g = 0.1;
	p->a_ref_max_g = 1.3;
	p->tau_a_s = 0.05;
	p->t_step_ramp_s = 0.2;
	p->t_unsupported_s = 1.0;
	p->t_pulse_max_s = 0.15;
	p->kT_front = 2.290e-3 * 0.76 * 0.105;   /* doc/model.md 6.3, (6.7) */
	p->kT_rear = 2.394e-4 * 2.0 * 0.100;
	p->Po_front_Pa = 0.05e6;
	p->Po_rear_Pa = 0.10e6;
	p->Iw_kgm2 = 4.07;
	p->mass_kg = 1300.0;
	p->select_low = ABS_ECU_SL_SPLIT;
	p->split_ratio = 1.6;
	p->t_split_s = 0.2;
	p->gma = 1;
	p->gma_margin_Pa = 0.5e6;
	p->R_gma_Paps = 0.5e6;
	p->use_memory = 1;
	p->use_adapt = 1;
}

void abs_ecu_init(const abs_ecu_params *p, abs_ecu_state *s,
                  const double omega0[ABS_ECU_NWHEELS], double V0_mps)
{
	for (int k = 0; k < ABS_ECU_NWHEELS; k++) {
		s->phase[k] = ABS_ECU_PH_BUILD;
		s->valve[k] = ABS_ECU_APPLY;
		s->cycles[k] = 0;
		s->passive[k] = 0;
		s->omega_prev[k] = omega0[k];
		s->aw_mps2[k] = 0.0;
		s->lam[k] = 0.0;
		s->V_ref_mps[k] = V0_mps;
		s->P_est_Pa[k] = 0.0;
		s->P_mem_Pa[k] = 0.0;
		s->t_mem_s[k] = 0.0;
		s->P_goal_Pa[k] = 0.0;
		s->reacc[k] = 0;
		s->t_step_s[k] = 0.0;
		s->lam1[k] = k < 2 ? p->lam_front_lo : p->lam_rear_lo;
	}
	s->have_prev = 0;
	s->V_ref_est_mps = V0_mps;
	s->P_line_Pa[0] = s->P_line_Pa[1] = 0.0;
	s->a_est_mps2 = 0.0;
	s->a_ref_mps2 = p->a_ref_max_g * ECU_G;
	s->t_last_sup_s = 0.0;
	s->support = -1;
	s->split = 0;
	s->t_pulse_s = 0.0;
	s->pulse_rose = 0;
	s->a_dec_mps2 = p->a_dec_g * ECU_G;
	s->R_step_Paps = p->R_step_lo_Paps;
	s->t_prev_s = 0.0;
}

/* The modulator law the ECU is calibrated with. */
static double hyd_rate(const abs_ecu_params *p, int v, double P, double Pl)
{
	double tgt = Pl, up, dn = INFINITY;

	switch (v) {
	case ABS_ECU_APPLY:
	case ABS_ECU_FAST:
		up = p->R_fast_Paps;
		break;
	case ABS_ECU_SLOW:
		up = p->R_slow_Paps;
		break;
	case ABS_ECU_HOLD:
		up = 0.0;
		break;
	default:                /* DUMP */
		tgt = 0.0;
		up = 0.0;
		dn = p->R_dump_Paps;
		break;
	}
	return clampd((tgt - P) / p->tau_h_s, -dn, up);
}

static void line_model(const abs_ecu_params *p, const abs_ecu_input *in, double Pl[2])
{
	double Pf = in->have_pmc ? fmax(in->P_mc_Pa, 0.0)
	                         : (in->brake_switch ? p->P_line_assumed_Pa : 0.0);

	Pl[0] = Pf;
	if (p->ebd || Pf <= p->Pk_Pa)
		Pl[1] = Pf;
	else
		Pl[1] = p->Pk_Pa + p->alpha_p * (Pf - p->Pk_Pa);
}

static int raises(int v)
{
	return v == ABS_ECU_APPLY || v == ABS_ECU_FAST || v == ABS_ECU_SLOW;
}

static int phase_valve(const abs_ecu_params *p, const abs_ecu_state *s, int k)
{
	switch (s->phase[k]) {
	case ABS_ECU_PH_DUMP:
		return ABS_ECU_DUMP;
	case ABS_ECU_PH_HOLD:
		return ABS_ECU_HOLD;
	case ABS_ECU_PH_REAPPLY:
		return ABS_ECU_FAST;
	case ABS_ECU_PH_STEP:
		if (!(s->P_est_Pa[k] < s->P_goal_Pa[k]))
			return ABS_ECU_HOLD;
		return s->R_step_Paps > p->R_slow_Paps ? ABS_ECU_FAST : ABS_ECU_SLOW;
	default:
		return ABS_ECU_APPLY;
	}
}

static void advance_pressures(const abs_ecu_params *p, abs_ecu_state *s, double dt)
{
	double h = dt / HYD_SUBSTEPS;

	for (int k = 0; k < ABS_ECU_NWHEELS; k++) {
		double P = s->P_est_Pa[k], Pl = s->P_line_Pa[k < 2 ? 0 : 1];

		for (int i = 0; i < HYD_SUBSTEPS; i++)
			P += h * hyd_rate(p, s->valve[k], P, Pl);
		s->P_est_Pa[k] = fmax(P, 0.0);
	}
}

/* Braking force from the ECU's pressure estimates, per unit mass: each
 * wheel's road force is (Tb_k + Iw aw_k/rw)/rw (its spin equation with the
 * wheel acceleration it measures). */
static double brake_model_decel(const abs_ecu_params *p, const abs_ecu_state *s)
{
	double F = 0.0;

	for (int k = 0; k < ABS_ECU_NWHEELS; k++) {
		double kT = k < 2 ? p->kT_front : p->kT_rear;
		double Po = k < 2 ? p->Po_front_Pa : p->Po_rear_Pa;
		double Tb = kT * fmax(s->P_est_Pa[k] - Po, 0.0);

		F += (Tb + p->Iw_kgm2 * s->aw_mps2[k] / p->rw_m) / p->rw_m;
	}
	return p->mass_kg > 0.0 ? F / p->mass_kg : 0.0;
}

static void reference(const abs_ecu_params *p, abs_ecu_state *s, const abs_ecu_input *in,
                      const double u[ABS_ECU_NWHEELS])
{
	double Ts = p->period_s;

	/* the estimated deceleration: accelerometer, else the brake model */
	double a_meas = in->have_ax ? -in->ax_mps2 : brake_model_decel(p, s);
	s->a_est_mps2 += fmin(1.0, Ts / p->tau_a_s) * (a_meas - s->a_est_mps2);
	s->a_est_mps2 = fmax(s->a_est_mps2, 0.0);

	if (in->have_ground) {
		double m = 0.0;

		for (int k = 0; k < ABS_ECU_NWHEELS; k++) {
			s->V_ref_mps[k] = in->V_ground_mps[k];
			m += 0.25 * in->V_ground_mps[k];
		}
		s->V_ref_est_mps = m;
		return;
	}
	int cycled = 0;
	for (int k = 0; k < ABS_ECU_NWHEELS; k++)
		cycled |= s->cycles[k] > 0;
	/* before the first cycle the wheels roll: follow the fastest within the
	 * largest plausible slope; then the estimated deceleration + margin */
	double a_ref = !cycled ? p->a_ref_max_g * ECU_G
	               : clampd(s->a_est_mps2 + p->a_ref_margin_g * ECU_G,
	                        p->a_ref_min_g * ECU_G, p->a_ref_max_g * ECU_G);
	double v = s->V_ref_est_mps - a_ref * Ts;

	for (int k = 0; k < ABS_ECU_NWHEELS; k++)
		if (u[k] >= v) {
			v = u[k];
			s->t_last_sup_s = in->t_s;
		}
	s->V_ref_est_mps = v;
	s->a_ref_mps2 = a_ref;
	for (int k = 0; k < ABS_ECU_NWHEELS; k++)
		s->V_ref_mps[k] = v;
}

static int next_phase(const abs_ecu_params *p, const abs_ecu_state *s, int k, double lam1)
{
	double aw = s->aw_mps2[k], lam = s->lam[k];
	double P = s->P_est_Pa[k], Pm = s->P_mem_Pa[k];
	int trig = (aw <= -s->a_dec_mps2 && lam >= lam1) || lam >= lam1 + p->dlam_trigger ||
	           lam >= p->lam_hi;
	int recovered = lam < p->rec_frac * lam1;

	switch (s->phase[k]) {
	case ABS_ECU_PH_DUMP:
		if (aw > 0.0 || recovered ||
		    (p->use_memory && P <= p->dump_floor * Pm && lam < lam1 + p->dlam_trigger &&
		     aw > -s->a_dec_mps2))
			return ABS_ECU_PH_HOLD;
		return ABS_ECU_PH_DUMP;
	case ABS_ECU_PH_HOLD:
		if (aw < 0.0 && trig)
			return ABS_ECU_PH_DUMP;
		if (recovered || lam < lam1 || (s->reacc[k] && aw < p->a_acc_g * ECU_G))
			return ABS_ECU_PH_REAPPLY;
		return ABS_ECU_PH_HOLD;
	case ABS_ECU_PH_REAPPLY:
		if (trig)
			return ABS_ECU_PH_DUMP;
		if (p->use_memory ? P >= p->kappa * Pm : aw < p->a_acc_g * ECU_G)
			return ABS_ECU_PH_STEP;
		return ABS_ECU_PH_REAPPLY;
	case ABS_ECU_PH_STEP:
		return trig ? ABS_ECU_PH_DUMP : ABS_ECU_PH_STEP;
	default:
		return trig ? ABS_ECU_PH_DUMP : ABS_ECU_PH_BUILD;
	}
}

/* Step 5: the thresholds, the step rate and -a in force. */
static void adapt(const abs_ecu_params *p, abs_ecu_state *s)
{
	int k;

	if (p->use_adapt) {
		double G = p->a_hi_g > p->a_lo_g
		           ? clampd((s->a_est_mps2 / ECU_G - p->a_lo_g) / (p->a_hi_g - p->a_lo_g), 0, 1)
		           : (s->a_est_mps2 / ECU_G >= p->a_hi_g ? 1.0 : 0.0);

		for (k = 0; k < ABS_ECU_NWHEELS; k++)
			s->lam1[k] = k < 2 ? p->lam_front_lo + (p->lam_front_hi - p->lam_front_lo) * G
			                   : p->lam_rear_lo + (p->lam_rear_hi - p->lam_rear_lo) * G;
		s->R_step_Paps = p->R_step_lo_Paps + (p->R_step_hi_Paps - p->R_step_lo_Paps) * G;
		s->a_dec_mps2 = s->a_est_mps2 + p->a_dec_margin_g * ECU_G;
	} else {
		for (k = 0; k < ABS_ECU_NWHEELS; k++)
			s->lam1[k] = k < 2 ? p->lam_front_lo : p->lam_rear_lo;
		s->R_step_Paps = p->R_step_lo_Paps;
		s->a_dec_mps2 = p->a_dec_g * ECU_G;
	}
}

/* Step 6 for wheel k: slip, passive condition, phase, memory and valve. */
static void wheel_phase(const abs_ecu_params *p, abs_ecu_state *s, const abs_ecu_input *in,
                        int k, double u, int brake_off)
{
	double Ts = p->period_s;
	double V = s->V_ref_mps[k];
	int ph;

	s->lam[k] = clampd((V - u) / fmax(V, p->V_eps_mps), -1.0, 1.0);
	s->passive[k] = brake_off || V < p->V_min_mps;
	ph = s->passive[k] ? ABS_ECU_PH_BUILD : next_phase(p, s, k, s->lam1[k]);
	if (ph == ABS_ECU_PH_DUMP && s->phase[k] != ABS_ECU_PH_DUMP &&
	    s->phase[k] != ABS_ECU_PH_HOLD) {
		s->cycles[k]++;
		if (p->use_memory) {
			if (!(s->P_mem_Pa[k] > 0.0))
				s->t_mem_s[k] = in->t_s;
			s->P_mem_Pa[k] = s->P_est_Pa[k];
		}
	}
	if (ph == ABS_ECU_PH_DUMP && s->phase[k] != ABS_ECU_PH_DUMP)
		s->reacc[k] = 0;
	else if ((ph == ABS_ECU_PH_DUMP || ph == ABS_ECU_PH_HOLD) &&
	         s->aw_mps2[k] >= p->a_acc_g * ECU_G)
		s->reacc[k] = 1;
	if (ph == ABS_ECU_PH_STEP && s->phase[k] != ABS_ECU_PH_STEP) {
		s->P_goal_Pa[k] = s->P_est_Pa[k];
		s->t_step_s[k] = in->t_s;
	} else if (ph == ABS_ECU_PH_STEP) {
		/* the longer the wheel takes the steps without locking, the
		 * faster they come (the road may have become better) */
		double f = p->t_step_ramp_s > 0.0
		           ? 1.0 + (in->t_s - s->t_step_s[k]) / p->t_step_ramp_s : 1.0;
		s->P_goal_Pa[k] += f * s->R_step_Paps * Ts;
	}
	s->phase[k] = ph;
	s->valve[k] = phase_valve(p, s, k);
}

/* Step 7: the overrides of the valve commands, EBD, the yaw-moment
 * build-up delay, select-low. */
static void overrides(const abs_ecu_params *p, abs_ecu_state *s, const abs_ecu_input *in)
{
	double Ts = p->period_s;
	int k;

	for (k = 2; k < ABS_ECU_NWHEELS; k++)
		if (p->ebd && !s->passive[k] && raises(s->valve[k]) &&
		    abs_ebd_hold(s->lam[k], s->lam[0], s->lam[1], p->ebd_margin))
			s->valve[k] = ABS_ECU_HOLD;
	/* split mu: the front memories far apart, or one front cycling for
	 * t_split while the other never has */
	int split = 0;
	{
		double m0 = s->P_mem_Pa[0], m1 = s->P_mem_Pa[1];
		if (m0 > 0.0 && m1 > 0.0)
			split = fmax(m0, m1) > p->split_ratio * fmin(m0, m1);
		else if (m0 > 0.0 || m1 > 0.0)
			split = in->t_s - (m0 > 0.0 ? s->t_mem_s[0] : s->t_mem_s[1]) >= p->t_split_s;
	}
	s->split = split;
	if (p->gma && split)
		for (k = 0; k < 2; k++) {
			int j = 1 - k;
			if (s->passive[k] || s->valve[k] == ABS_ECU_DUMP || !(s->P_mem_Pa[j] > 0.0))
				continue;
			double cap = s->P_mem_Pa[j] + p->gma_margin_Pa +
			             p->R_gma_Paps * (in->t_s - s->t_mem_s[j]);
			/* above the allowance by more than a fast step: lower it */
			if (s->P_est_Pa[k] >= cap + p->R_fast_Paps * Ts)
				s->valve[k] = ABS_ECU_DUMP;
			else if (s->P_est_Pa[k] >= cap && raises(s->valve[k]))
				s->valve[k] = ABS_ECU_HOLD;
		}
	if ((p->select_low == ABS_ECU_SL_ON || (p->select_low == ABS_ECU_SL_SPLIT && split)) &&
	    !s->passive[2] && !s->passive[3]) {
		/* the rear wheel that slips more governs; the other follows its
		 * estimated pressure (DUMP above it, FAST below, else its command)
		 * unless it must dump for itself */
		int m = s->lam[2] >= s->lam[3] ? 2 : 3, o = 5 - m;
		double dP = 0.5 * p->R_fast_Paps * Ts;
		if (s->valve[o] != ABS_ECU_DUMP) {
			if (s->P_est_Pa[o] > s->P_est_Pa[m] + dP)
				s->valve[o] = ABS_ECU_DUMP;
			else if (s->P_est_Pa[o] < s->P_est_Pa[m] - dP)
				s->valve[o] = s->valve[m] == ABS_ECU_DUMP ? ABS_ECU_HOLD : ABS_ECU_FAST;
			else
				s->valve[o] = s->valve[m];
		}
	}

}

/* Step 8: the support pulse of the estimated reference. */
static void support_pulse(const abs_ecu_params *p, abs_ecu_state *s, const abs_ecu_input *in,
                          const double u[ABS_ECU_NWHEELS], int brake_off)
{
	/* 8. support pulse (estimated reference): when no wheel has set the
	 * reference for t_unsupported, the faster rear wheel is released until
	 * it has spun up to the car's speed (its acceleration peaked, or it set
	 * the reference), at most t_pulse_max; then it re-applies (phase 5); after select-low, which the pulse (a
	 * measurement, not a lock) does not pass to the other rear */
	if (!in->have_ground) {
		if (s->support >= 0) {
			int w = s->support;
			if (s->aw_mps2[w] > 0.0)
				s->pulse_rose = 1;
			if (s->passive[w] || s->t_last_sup_s >= in->t_s ||
			    (s->pulse_rose && s->aw_mps2[w] <= 0.0) ||
			    in->t_s - s->t_pulse_s >= p->t_pulse_max_s) {
				s->support = -1;
	s->split = 0;
				if (!s->passive[w]) {
					s->phase[w] = ABS_ECU_PH_REAPPLY;
					s->valve[w] = ABS_ECU_FAST;
				}
			} else {
				s->phase[w] = ABS_ECU_PH_HOLD;
				s->valve[w] = ABS_ECU_DUMP;
			}
		} else if (!brake_off && in->t_s - s->t_last_sup_s >=
		           p->t_unsupported_s * fmin(1.0, s->V_ref_est_mps / V_PULSE_MPS)) {
			int w = u[3] > u[2] ? 3 : 2;
			if (!s->passive[w]) {
				s->support = w;
				s->t_pulse_s = in->t_s;
				if (p->use_memory && !(s->P_mem_Pa[w] > 0.0))
					s->P_mem_Pa[w] = s->P_est_Pa[w];
				s->pulse_rose = 0;
				s->phase[w] = ABS_ECU_PH_HOLD;
				s->valve[w] = ABS_ECU_DUMP;
			}
		}
	}
}

unsigned abs_ecu_tick(const abs_ecu_params *p, abs_ecu_state *s, const abs_ecu_input *in)
{
	double Ts = p->period_s, u[ABS_ECU_NWHEELS];
	int old[ABS_ECU_NWHEELS];
	unsigned changed = 0;
	int k;

	/* 1. the hydraulic model over the last interval */
	if (s->have_prev)
		advance_pressures(p, s, Ts);
	line_model(p, in, s->P_line_Pa);

	/* 2. wheel accelerations */
	for (k = 0; k < ABS_ECU_NWHEELS; k++) {
		double om = in->omega_radps[k];

		u[k] = p->rw_m * om;
		s->aw_mps2[k] = s->have_prev ? p->rw_m * (om - s->omega_prev[k]) / Ts : 0.0;
		s->omega_prev[k] = om;
		old[k] = s->valve[k];
	}
	s->have_prev = 1;

	/* 3, 4. reference speed and estimated deceleration */
	reference(p, s, in, u);

	/* 5. adaptation */
	adapt(p, s);

	/* 6. slips and the phase table */
	int brake_off = !in->brake_switch || (in->have_pmc && in->P_mc_Pa < p->P_arm_Pa);
	for (k = 0; k < ABS_ECU_NWHEELS; k++)
		wheel_phase(p, s, in, k, u[k], brake_off);

	/* 7. overrides: EBD, yaw-moment build-up delay, select-low */
	overrides(p, s, in);

	/* 8. support pulse (estimated reference) */
	support_pulse(p, s, in, u, brake_off);

	for (k = 0; k < ABS_ECU_NWHEELS; k++)
		if (s->valve[k] != old[k])
			changed |= 1u << k;
	s->t_prev_s = in->t_s;
	return changed;
}
