/*
 * abs.c - per-wheel phase-logic ABS controller (MODEL.md 7), modulator law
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
 * mode is ABS_OFF and abs_tick() then leaves phases and valves alone.
 * The previous wheel-speed sample is stored at every tick, passive ticks
 * and ABS_OFF included.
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

#include "abs.h"

#define ABS_G_MPS2 ABSIM_G_MPS2  /* g of MODEL.md 0.2, also for the G thresholds */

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
 * is mu_road g, the most the car can decelerate on that road.  MODEL.md 7.2
 * suggests 0.5 g below mu 0.5 and 1 g above; on mu 0.3 that is more than the
 * car achieves (about 0.31 g), so once all four wheels slip the estimate
 * falls below the true speed, the controller sees too little slip and the
 * wheels lock at about 6 m/s.  Its rule stays available through
 * abs.ref_decel_g.  Like MODEL.md's rule, this one assumes the road's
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
}

double abs_threshold(const abs_params *p, const abs_state *s, int k)
{
	return k < 2 ? p->slip_threshold_front : s->lam1_rear;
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

unsigned abs_tick(const abs_params *p, abs_state *s, const abs_sense *in)
{
	double Ts = p->period_s;
	double rw = in->rw_m;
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

	/* reference speeds */
	if (p->reference == ABS_REF_ESTIMATED) {
		double v = s->V_ref_est_mps - ref_decel(p, in->mu_road) * Ts;

		for (k = 0; k < ABS_NWHEELS; k++)
			if (u[k] > v)
				v = u[k];
		s->V_ref_est_mps = v;
		for (k = 0; k < ABS_NWHEELS; k++)
			s->V_ref_mps[k] = v;
	} else {
		for (k = 0; k < ABS_NWHEELS; k++)
			s->V_ref_mps[k] = in->V_true_mps[k];
	}

	for (k = 0; k < ABS_NWHEELS; k++) {
		double V = s->V_ref_mps[k];
		double lam1 = abs_threshold(p, s, k);
		abs_phase ph;
		abs_valve v;

		/* 2. controller slip */
		s->lam[k] = clampd((V - u[k]) / fmax(V, p->V_eps_mps), -1.0, 1.0);

		if (p->mode == ABS_OFF) {
			s->passive[k] = 0;
			continue;
		}

		/* 3. passive condition, then the row of the current phase */
		s->passive[k] = in->P_line_Pa[k] < p->P_arm_Pa || V < p->V_min_mps;
		if (s->passive[k])
			ph = ABS_PHASE_BUILD;
		else
			ph = next_phase(p, s->phase[k], s->aw_mps2[k], s->lam[k], lam1,
			                in->Pw_Pa[k], s->P_dump_Pa[k]);

		/* 4. entry into phase 3; the valve of the phase now in force */
		if (ph == ABS_PHASE_DUMP && s->phase[k] != ABS_PHASE_DUMP) {
			s->P_dump_Pa[k] = in->Pw_Pa[k];
			s->cycles[k]++;
		}
		s->phase[k] = ph;
		v = phase_valve(p, ph);
		if (v != s->valve[k])
			changed |= 1u << k;
		s->valve[k] = v;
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

double abs_modulator_rate(const abs_params *p, abs_valve v, double Pw_Pa,
                          double P_line_Pa)
{
	double tgt = P_line_Pa, up, dn = INFINITY;

	switch (v) {
	case VALVE_APPLY:
	case VALVE_FAST:
		up = p->R_fast_Paps;
		break;
	case VALVE_SLOW:
		up = p->R_slow_Paps;
		break;
	case VALVE_HOLD:
		up = 0.0;
		break;
	case VALVE_DUMP:
		tgt = 0.0;
		up = 0.0;
		dn = p->R_dump_Paps;
		break;
	default:
		return 0.0;
	}
	return clampd((tgt - Pw_Pa) / p->tau_h_s, -dn, up);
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

const char *abs_mode_name(abs_mode m)
{
	static const char *const names[] = { "off", "fixed", "variable" };

	if ((unsigned)m < sizeof names / sizeof names[0])
		return names[m];
	return "?";
}
