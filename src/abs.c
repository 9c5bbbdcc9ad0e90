/*
 * abs.c - per-wheel phase-logic ABS controller (doc/model.md 7), modulator law
 * (7.5) and variable rear slip threshold (8.2).  Pure: no I/O, no globals.
 *
 * Signals at a tick t_j (7.2), for every wheel k:
 *   aw_k  = rw (omega_k(t_j) - omega_k(t_{j-1})) / Ts      (7.1), 0 at the first tick
 *   V_ref,k = V_k(t_j)                                     reference = true
 *   V_ref = max(max_k rw omega_k, V_ref,prev - a_ref Ts)   reference = estimated,
 *           starts at V_0, same for all wheels; a_ref = ref_decel_g g, or when
 *           ref_decel_g <= 0: mu_road g (see ref_decel below)
 *   lam_k = clamp((V_ref,k - rw omega_k) / max(V_ref,k, V_eps), -1, 1)   (7.2)
 *
 *   DUMP_TRIGGER = (aw <= -a_dec AND lam >= lam1) OR lam >= lam1 + dlam_s
 *                  OR lam >= lam_hi
 *   RECOVERED    = lam < rec_frac lam1
 * with lam1 = slip_threshold_front on k = 0, 1 and s->lam1_rear on k = 2, 3;
 * a_dec, a_acc are given in g (g = 9.80665 m/s^2).
 *
 * Passive condition, checked first: P_line,k < P_arm OR V_ref,k < V_min
 *   -> phase 1, APPLY, nothing else is evaluated for that wheel.
 *
 * State machine (7.4); at most one transition per tick, exits in this order:
 *
 *  phase        valve            leaves when
 *  1 build      APPLY            DUMP_TRIGGER                          -> 3
 *  3 dump       DUMP             aw > 0 (strictly) OR RECOVERED        -> 4
 *  4 reaccel    DUMP (HOLD with  (a) (aw >= +a_acc AND lam < lam1 + dlam_s)
 *               phase4_hold)         OR RECOVERED                      -> 5
 *                                (b) aw < 0 AND DUMP_TRIGGER           -> 3
 *                                (c) lam < lam1 AND aw < +a_acc        -> 2
 *  5 reapply    FAST             DUMP_TRIGGER                          -> 3
 *                                else aw < +a_acc OR Pw >= kappa5 P_dump -> 2
 *  2 slow       SLOW             DUMP_TRIGGER                          -> 3
 *
 * On every entry into phase 3: P_dump,k = Pw_k(t_j) and cycles[k] += 1.
 * Phase 0 ("none") is the phase with ABS off: abs_init() sets it when the
 * mode is ABS_OFF and abs_tick() then leaves phases, valves, slips and the
 * reference alone (it reads no truth then).  The previous wheel-speed
 * sample is stored at every tick, passive ticks and ABS_OFF included.
 *
 * Inputs: the wheel speeds, line and wheel-cylinder pressures of the
 * sensors record; the truth record for the true reference speeds and, for
 * the automatic a_ref, the road's nominal mu (abs_thesis_truth says when).
 *
 * Modulator (7.3): dPw/dt = clamp((P_tgt - Pw)/tau_h, -R_dn, R_up)
 *   APPLY, FAST: P_tgt = P_line, R_up = R_fast, R_dn = inf
 *   SLOW:        P_tgt = P_line, R_up = R_slow, R_dn = inf
 *   HOLD:        P_tgt = P_line, R_up = 0,      R_dn = inf (follows the line down)
 *   DUMP:        P_tgt = 0,      R_up = 0,      R_dn = R_dump
 *
 * Variable rear threshold (8.1)-(8.3), ABS_VARIABLE only:
 *   zeta_c = clamp(zeta_pair, 0, 1)
 *   zeta_f <- zeta_f + dt/(tau_zeta + dt) (zeta_c - zeta_f), zeta_f = zeta_c at
 *             the first update; held while spin; NaN zeta_pair is ignored
 *   g      = clamp((zeta_hi - zeta_f)/(zeta_hi - zeta_lo), 0, 1)
 *   lam1_r = lam_r,min if spin, else lam_r,min + (lam_r,max - lam_r,min) g
 *
 * Short names for a dashboard:
 *   phases: 0 "none", 1 "build", 2 "slow", 3 "dump", 4 "reaccel", 5 "reapply"
 *   valves: "apply", "fast", "slow", "hold", "dump"
 *   modes:  "off", "fixed", "variable"
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "abs.h"

#define ABS_G_MPS2 ABSIM_G_MPS2  /* g of doc/model.md 0.2, also for the G thresholds */

static double clampd(double x, double lo, double hi)
{
	if (x < lo)
		return lo;
	if (x > hi)
		return hi;
	return x;
}

static abs_valve phase_valve(const abs_params *p, abs_phase ph)
{
	switch (ph) {
	case ABS_PHASE_SLOW:
		return VALVE_SLOW;
	case ABS_PHASE_DUMP:
		return VALVE_DUMP;
	case ABS_PHASE_REACCEL:
		return p->phase4_hold ? VALVE_HOLD : VALVE_DUMP;
	case ABS_PHASE_REAPPLY:
		return VALVE_FAST;
	case ABS_PHASE_NONE:
	case ABS_PHASE_BUILD:
	default:
		return VALVE_APPLY;
	}
}

/*
 * a_ref of the estimated reference speed (7.2), m/s^2.  The automatic value
 * is mu_road g, the most the car can decelerate on that road.  doc/model.md 7.2
 * suggests 0.5 g below mu 0.5 and 1 g above; on mu 0.3 that is more than the
 * car achieves (about 0.31 g), so once all four wheels slip the estimate
 * falls below the true speed, the controller sees too little slip and the
 * wheels lock at about 6 m/s.  Its rule stays available through
 * abs.ref_decel_g.  Like doc/model.md's rule, this one assumes the road's
 * friction level is known (a real ECU would adapt a_ref).
 */
static double ref_decel(const abs_params *p, double mu_road)
{
	if (p->ref_decel_g > 0.0)
		return p->ref_decel_g * ABS_G_MPS2;
	return mu_road * ABS_G_MPS2;
}

void abs_init(const abs_params *p, abs_state *s, const double omega0[ABS_NWHEELS],
              double V0_mps)
{
	int k;

	for (k = 0; k < ABS_NWHEELS; k++) {
		s->phase[k] = p->mode == ABS_OFF ? ABS_PHASE_NONE : ABS_PHASE_BUILD;
		s->valve[k] = VALVE_APPLY;
		s->P_dump_Pa[k] = 0.0;
		s->omega_prev[k] = omega0[k];
		s->cycles[k] = 0;
		s->passive[k] = 0;
		s->aw_mps2[k] = 0.0;
		s->lam[k] = 0.0;
		s->V_ref_mps[k] = V0_mps;
	}
	s->have_prev = 0;
	s->V_ref_est_mps = V0_mps;
	s->lam1_rear = p->mode == ABS_VARIABLE ? p->slip_threshold_rear_min
	                                       : p->slip_threshold_rear;
	s->zeta_f = NAN;                /* no value before the first update */
	s->zeta_init = 0;
	abs_ecu_params c;
	abs_ecu_calibration(p, 0.0, &c);
	abs_ecu_init(&c, &s->ecu, omega0, V0_mps);
}

double abs_threshold(const abs_params *p, const abs_state *s, int k)
{
	return k < 2 ? p->slip_threshold_front : s->lam1_rear;
}

int abs_thesis_truth(const abs_params *p)
{
	return p->reference == ABS_REF_TRUE || !(p->ref_decel_g > 0.0);
}

/* Valves that let the pressure rise (EBD may turn them into HOLD). */
static int valve_raises(abs_valve v)
{
	return v == VALVE_APPLY || v == VALVE_FAST || v == VALVE_SLOW;
}

_Static_assert((int)VALVE_APPLY == ABS_ECU_APPLY && (int)VALVE_FAST == ABS_ECU_FAST &&
               (int)VALVE_SLOW == ABS_ECU_SLOW && (int)VALVE_HOLD == ABS_ECU_HOLD &&
               (int)VALVE_DUMP == ABS_ECU_DUMP, "valve numbers of abs.h and abs_ecu.h");
_Static_assert((int)ABS_PHASE_BUILD == ABS_ECU_PH_BUILD && (int)ABS_PHASE_SLOW == ABS_ECU_PH_STEP &&
               (int)ABS_PHASE_DUMP == ABS_ECU_PH_DUMP && (int)ABS_PHASE_REACCEL == ABS_ECU_PH_HOLD &&
               (int)ABS_PHASE_REAPPLY == ABS_ECU_PH_REAPPLY, "phase numbers of abs.h and abs_ecu.h");

void abs_calibration(const abs_params *p, absim_calibration *c)
{
	memset(c, 0, sizeof *c);
	c->period_s = p->period_s;
	c->rw_m = p->rw_m;
	c->g_mps2 = ABSIM_G_MPS2;
	c->V_eps_mps = p->V_eps_mps;
	c->V_min_mps = p->V_min_mps;
	c->P_arm_Pa = p->P_arm_Pa;
	c->a_dec_g = p->a_dec_g;
	c->a_acc_g = p->a_acc_g;
	c->slip_threshold_front = p->slip_threshold_front;
	c->slip_threshold_rear = p->slip_threshold_rear;
	c->slip_threshold_rear_min = p->slip_threshold_rear_min;
	c->slip_threshold_rear_max = p->slip_threshold_rear_max;
	c->slip_trigger_margin = p->dlam_trigger;
	c->lam_hi = p->lam_hi;
	c->kappa5 = p->kappa5;
	c->rec_frac = p->rec_frac;
	c->phase4_hold = p->phase4_hold;
	c->reference_true = p->reference == ABS_REF_TRUE;
	c->ref_decel_g = p->ref_decel_g;
	c->zeta_lo = p->zeta_lo;
	c->zeta_hi = p->zeta_hi;
	c->tau_zeta_s = p->tau_zeta_s;
	c->ebd = p->ebd;
	c->ebd_margin = p->ebd_margin;
	c->tau_h_s = p->tau_h_s;
	c->R_fast_Paps = p->R_fast_Paps;
	c->R_slow_Paps = p->R_slow_Paps;
	c->R_dump_Paps = p->R_dump_Paps;
	c->Pk_Pa = p->Pk_Pa;
	c->alpha_p = p->alpha_p;
	c->mass_kg = p->ecu.mass_kg;
	c->Iw_kgm2 = p->ecu.Iw_kgm2;
	c->kT_front = p->ecu.kT_front;
	c->kT_rear = p->ecu.kT_rear;
	c->Po_front_Pa = p->ecu.Po_front_Pa;
	c->Po_rear_Pa = p->ecu.Po_rear_Pa;
	c->wheel_teeth = p->wheel_teeth;
	c->analysis_period_s = p->analysis_dt_s;
}

/* The ECU's constants from the public record (what a plugin gets), its
 * own keys (p->ecu) kept. */
void abs_ecu_calibration(const abs_params *p, double rw_m, abs_ecu_params *c)
{
	absim_calibration k;

	abs_calibration(p, &k);
	*c = p->ecu;
	c->period_s = k.period_s;
	c->rw_m = rw_m;
	c->V_eps_mps = k.V_eps_mps;
	c->V_min_mps = k.V_min_mps;
	c->P_arm_Pa = k.P_arm_Pa;
	c->tau_h_s = k.tau_h_s;
	c->R_fast_Paps = k.R_fast_Paps;
	c->R_slow_Paps = k.R_slow_Paps;
	c->R_dump_Paps = k.R_dump_Paps;
	c->Pk_Pa = k.Pk_Pa;
	c->alpha_p = k.alpha_p;
	c->ebd = k.ebd;
	c->ebd_margin = k.ebd_margin;
	c->lam_front_lo = k.slip_threshold_front;
	c->lam_rear_lo = k.slip_threshold_rear;
	c->a_dec_g = k.a_dec_g;
	c->a_acc_g = k.a_acc_g;
	c->dlam_trigger = k.slip_trigger_margin;
	c->lam_hi = k.lam_hi;
	c->rec_frac = k.rec_frac;
}

/* One row of the table: the phase after this tick for an active wheel. */
static abs_phase next_phase(const abs_params *p, abs_phase ph, double aw, double lam,
                            double lam1, double Pw, double P_dump)
{
	double a_dec = p->a_dec_g * ABS_G_MPS2;
	double a_acc = p->a_acc_g * ABS_G_MPS2;
	int trigger = (aw <= -a_dec && lam >= lam1) || lam >= lam1 + p->dlam_trigger ||
	              lam >= p->lam_hi;
	int recovered = lam < p->rec_frac * lam1;

	switch (ph) {
	case ABS_PHASE_DUMP:
		return (aw > 0.0 || recovered) ? ABS_PHASE_REACCEL : ph;
	case ABS_PHASE_REACCEL:
		if ((aw >= a_acc && lam < lam1 + p->dlam_trigger) || recovered)
			return ABS_PHASE_REAPPLY;
		if (aw < 0.0 && trigger)
			return ABS_PHASE_DUMP;
		if (lam < lam1 && aw < a_acc)
			return ABS_PHASE_SLOW;
		return ph;
	case ABS_PHASE_REAPPLY:
		if (trigger)
			return ABS_PHASE_DUMP;
		if (aw < a_acc || Pw >= p->kappa5 * P_dump)
			return ABS_PHASE_SLOW;
		return ph;
	case ABS_PHASE_SLOW:
		return trigger ? ABS_PHASE_DUMP : ph;
	case ABS_PHASE_NONE:     /* not reached after abs_init with ABS on; */
	case ABS_PHASE_BUILD:    /* treated as phase 1                     */
	default:
		return trigger ? ABS_PHASE_DUMP : ABS_PHASE_BUILD;
	}
}

/* Reference speeds (7.2): the true ones from the truth record, or the
 * estimate from the circumferential speeds u. */
static void reference_speeds(const abs_params *p, abs_state *s, const absim_truth *tr,
                             const double u[ABS_NWHEELS])
{
	int k;

	if (p->reference == ABS_REF_ESTIMATED) {
		double v = s->V_ref_est_mps -
		           ref_decel(p, p->ref_decel_g > 0.0 ? 0.0 : tr->mu_nominal) * p->period_s;

		for (k = 0; k < ABS_NWHEELS; k++)
			if (u[k] > v)
				v = u[k];
		s->V_ref_est_mps = v;
		for (k = 0; k < ABS_NWHEELS; k++)
			s->V_ref_mps[k] = v;
	} else {
		for (k = 0; k < ABS_NWHEELS; k++)
			s->V_ref_mps[k] = tr->V_ref_mps[k];
	}
}

/* Steps 3 and 4 of a tick for wheel k: the phase and valve now in force;
 * 1 when the valve command changed. */
static int wheel_step(const abs_params *p, abs_state *s, const absim_sensors *in, int k)
{
	double V = s->V_ref_mps[k];
	abs_phase ph;
	abs_valve v;

	s->passive[k] = in->P_line_Pa[k] < p->P_arm_Pa || V < p->V_min_mps;
	if (s->passive[k])
		ph = ABS_PHASE_BUILD;
	else
		ph = next_phase(p, s->phase[k], s->aw_mps2[k], s->lam[k],
		                abs_threshold(p, s, k), in->Pw_Pa[k], s->P_dump_Pa[k]);

	/* entry into phase 3; the valve of the phase now in force */
	if (ph == ABS_PHASE_DUMP && s->phase[k] != ABS_PHASE_DUMP) {
		s->P_dump_Pa[k] = in->Pw_Pa[k];
		s->cycles[k]++;
	}
	s->phase[k] = ph;
	v = phase_valve(p, ph);
	/* EBD: the rear pressure may not rise while the rear slips more than
	 * the fronts (fronts are processed first) */
	if (p->ebd && k >= 2 && !s->passive[k] && valve_raises(v) &&
	    abs_ebd_hold(s->lam[k], s->lam[0], s->lam[1], p->ebd_margin))
		v = VALVE_HOLD;
	int changed = v != s->valve[k];
	s->valve[k] = v;
	return changed;
}

unsigned abs_tick(const abs_params *p, abs_state *s, const absim_sensors *in,
                  const absim_truth *tr)
{
	double Ts = p->period_s;
	double rw = p->rw_m;
	double u[ABS_NWHEELS];
	unsigned changed = 0;
	int k;

	/* 1. samples, wheel accelerations, previous samples */
	for (k = 0; k < ABS_NWHEELS; k++) {
		double om = in->omega_radps[k];

		u[k] = rw * om;
		s->aw_mps2[k] = s->have_prev ? rw * (om - s->omega_prev[k]) / Ts : 0.0;
		s->omega_prev[k] = om;
	}
	s->have_prev = 1;
	if (p->mode == ABS_OFF) {
		for (k = 0; k < ABS_NWHEELS; k++)
			s->passive[k] = 0;
		return 0;
	}

	reference_speeds(p, s, tr, u);
	for (k = 0; k < ABS_NWHEELS; k++) {
		double V = s->V_ref_mps[k];

		/* 2. controller slip */
		s->lam[k] = clampd((V - u[k]) / fmax(V, p->V_eps_mps), -1.0, 1.0);
		if (wheel_step(p, s, in, k))
			changed |= 1u << k;
	}
	return changed;
}

void abs_update_threshold(const abs_params *p, abs_state *s, double zeta_pair,
                          int spin, double dt_s)
{
	double lo = p->slip_threshold_rear_min;
	double hi = p->slip_threshold_rear_max;
	double g;

	if (p->mode != ABS_VARIABLE || isnan(zeta_pair))
		return;
	if (!spin) {
		double zeta_c = clampd(zeta_pair, 0.0, 1.0);

		if (!s->zeta_init) {
			s->zeta_f = zeta_c;
			s->zeta_init = 1;
		} else {
			s->zeta_f += dt_s / (p->tau_zeta_s + dt_s) * (zeta_c - s->zeta_f);
		}
	}
	if (spin || !s->zeta_init) {
		s->lam1_rear = lo;
		return;
	}
	if (p->zeta_hi > p->zeta_lo)
		g = clampd((p->zeta_hi - s->zeta_f) / (p->zeta_hi - p->zeta_lo), 0.0, 1.0);
	else                            /* degenerate band: a step at zeta_hi */
		g = s->zeta_f < p->zeta_hi ? 1.0 : 0.0;
	s->lam1_rear = lo + (hi - lo) * g;
}

void abs_modulator_law_of(const abs_params *p, abs_valve v, abs_modulator_law *law)
{
	law->to_line = 1;
	law->up = 0.0;
	law->dn = INFINITY;
	switch (v) {
	case VALVE_APPLY:
	case VALVE_FAST:
		law->up = p->R_fast_Paps;
		break;
	case VALVE_SLOW:
		law->up = p->R_slow_Paps;
		break;
	case VALVE_HOLD:
		break;
	case VALVE_DUMP:
		law->to_line = 0;
		law->dn = p->R_dump_Paps;
		break;
	default:
		law->dn = 0.0;   /* no valve: the pressure stays */
		break;
	}
}

double abs_modulator_rate(const abs_params *p, abs_valve v, double Pw_Pa,
                          double P_line_Pa)
{
	abs_modulator_law law;

	abs_modulator_law_of(p, v, &law);
	double tgt = law.to_line ? P_line_Pa : 0.0;
	return clampd((tgt - Pw_Pa) / p->tau_h_s, -law.dn, law.up);
}

const char *abs_phase_name(abs_phase ph)
{
	static const char *const names[] = {
		"none", "build", "slow", "dump", "reaccel", "reapply"
	};

	if ((unsigned)ph < sizeof names / sizeof names[0])
		return names[ph];
	return "?";
}

const char *abs_valve_name(abs_valve v)
{
	static const char *const names[] = { "apply", "fast", "slow", "hold", "dump" };

	if ((unsigned)v < sizeof names / sizeof names[0])
		return names[v];
	return "?";
}

void abs_tooth_init(const abs_params *p, abs_tooth_sensor *ts, double t0_s,
                    const double omega0[ABS_NWHEELS])
{
	double dphi = p->wheel_teeth > 0.0 ? 2.0 * M_PI / p->wheel_teeth : 0.0;

	for (int k = 0; k < ABS_NWHEELS; k++) {
		ts->phi_rad[k] = 0.0;
		ts->omega_prev[k] = omega0[k];
		ts->n_edge[k] = 0.0;
		/* as if the wheel had turned steadily: an edge one pitch ago */
		ts->t_edge[k] = omega0[k] > 0.0 ? t0_s - dphi / omega0[k] : t0_s;
		ts->omega_meas[k] = omega0[k];
	}
	ts->t_prev = t0_s;
}

void abs_tooth_sample(const abs_params *p, abs_tooth_sensor *ts, double t_s,
                      const double omega_true[ABS_NWHEELS], double omega_out[ABS_NWHEELS])
{
	double dt = t_s - ts->t_prev;

	if (!(p->wheel_teeth > 0.0) || !(dt > 0.0)) {
		for (int k = 0; k < ABS_NWHEELS; k++)
			omega_out[k] = p->wheel_teeth > 0.0 ? ts->omega_meas[k] : omega_true[k];
		return;
	}
	double dphi = 2.0 * M_PI / p->wheel_teeth;
	for (int k = 0; k < ABS_NWHEELS; k++) {
		double w0 = fmax(ts->omega_prev[k], 0.0), w1 = fmax(omega_true[k], 0.0);
		double phi0 = ts->phi_rad[k], phi1 = phi0 + 0.5 * (w0 + w1) * dt;
		double n1 = floor(phi1 / dphi);

		if (n1 > ts->n_edge[k] && phi1 > phi0) {
			/* the last edge in the interval, its time by linear interpolation */
			double te = ts->t_prev + dt * (n1 * dphi - phi0) / (phi1 - phi0);
			if (te > ts->t_edge[k])
				ts->omega_meas[k] = (n1 - ts->n_edge[k]) * dphi / (te - ts->t_edge[k]);
			ts->n_edge[k] = n1;
			ts->t_edge[k] = te;
		} else {
			double bound = dphi / (t_s - ts->t_edge[k]);
			if (bound < ts->omega_meas[k])
				ts->omega_meas[k] = bound;
		}
		ts->phi_rad[k] = phi1;
		ts->omega_prev[k] = omega_true[k];
		omega_out[k] = ts->omega_meas[k];
	}
	ts->t_prev = t_s;
}
