/*
 * brake.c - the hydraulic brake chain (doc/model.md section 6).
 *
 * Equations implemented (all SI):
 *   (6.1) Fp(t)  = Fp_max (1 - exp(-(t - t_b)/Tc)) for t >= t_b, 0 before;
 *                  generalised (brake.h) to a rise from F_start to F_target
 *                  that begins at t_change:
 *                  Fp(t) = F_target + (F_start - F_target) exp(-(t - t_change)/tau)
 *   (6.2) Fbi    = lp eta_p Fp
 *   (6.3) Fbo    = 0                              Fbi <= Fbd
 *         Fbo    = alpha_b (Fbi - Fbd) + Fbj      Fbd < Fbi < Fbr
 *         Fbo    = Fbi + Fbu - Fbr                Fbi >= Fbr
 *   (6.4) Fbu    = alpha_b (Fbr - Fbd) + Fbj
 *   (6.5) Pmc    = eta_m Fbo / Amc
 *   (6.6) Plf    = Pmc;  Plr = Pmc (Pmc <= Pk),  Pk + alpha_p (Pmc - Pk) above
 *   (6.7) Tb     = Aw max(Pw - Po, 0) BF rd       (front or rear constants)
 *
 * Signs: every force, pressure and torque is >= 0 for a pedal force >= 0;
 * the brake torque opposes the wheel spin (that sign is applied by the
 * wheel equation, doc/model.md 2.1, not here).  The booster output jumps from 0
 * to Fbj when Fbi passes Fbd, i.e. at Fp = Fbd/(lp eta_p): the only
 * discontinuity of the static chain.
 */
#include <math.h>

#include "brake.h"

#define MPA 1e6

/* doc/model.md 6.3. */
void brake_params_default(brake_params *p)
{
	p->lp = 4.0;
	p->eta_p = 0.90;
	p->Fbd_N = 50.0;
	p->Fbj_N = 350.0;
	p->alpha_b = 4.0;
	p->Fbr_N = 1000.0;
	p->Amc_m2 = 3.879e-4;
	p->eta_m = 0.95;
	p->Pk_Pa = 3.0 * MPA;
	p->alpha_p = 0.33;
	p->Awf_m2 = 2.290e-3;
	p->BFf = 0.76;
	p->rdf_m = 0.105;
	p->Pof_Pa = 0.05 * MPA;
	p->Awr_m2 = 2.394e-4;
	p->BFr = 2.0;
	p->rdr_m = 0.100;
	p->Por_Pa = 0.10 * MPA;
	p->tau_line_s = 0.0;            /* [X] 6.4: off */
	p->proportioning = BRAKE_PROP_VALVE;
	p->axles = BRAKE_AXLES_BOTH;
}

double brake_booster_runout_output(const brake_params *p)
{
	return p->alpha_b * (p->Fbr_N - p->Fbd_N) + p->Fbj_N;      /* (6.4) */
}

/* (6.3) */
static double brake_booster_output(const brake_params *p, double Fbi_N)
{
	if (Fbi_N <= p->Fbd_N)
		return 0.0;
	if (Fbi_N < p->Fbr_N)
		return p->alpha_b * (Fbi_N - p->Fbd_N) + p->Fbj_N;
	return Fbi_N + brake_booster_runout_output(p) - p->Fbr_N;
}

void brake_chain(const brake_params *p, double Fp_N, brake_line *out)
{
	out->Fbi_N = p->lp * p->eta_p * Fp_N;                       /* (6.2) */
	out->Fbo_N = brake_booster_output(p, out->Fbi_N);           /* (6.3) */
	out->Pmc_Pa = p->eta_m * out->Fbo_N / p->Amc_m2;            /* (6.5) */
	out->Plf_Pa = out->Pmc_Pa;                                  /* (6.6) */
	if (out->Pmc_Pa <= p->Pk_Pa)
		out->Plr_Pa = out->Pmc_Pa;
	else
		out->Plr_Pa = p->Pk_Pa + p->alpha_p * (out->Pmc_Pa - p->Pk_Pa);
}

double brake_pushout_Pa(const brake_params *p, int front)
{
	return front ? p->Pof_Pa : p->Por_Pa;
}

double brake_torque(const brake_params *p, int front, double Pw_Pa)
{
	double A, Po, BF, rd;
	if ((front && p->axles == BRAKE_AXLES_REAR) || (!front && p->axles == BRAKE_AXLES_FRONT))
		return 0.0;
	Po = brake_pushout_Pa(p, front);
	if (front) {
		A = p->Awf_m2;
		BF = p->BFf;
		rd = p->rdf_m;
	} else {
		A = p->Awr_m2;
		BF = p->BFr;
		rd = p->rdr_m;
	}
	double dp = Pw_Pa - Po;
	if (!(dp > 0.0))
		return 0.0;
	return A * dp * BF * rd;                                     /* (6.7) */
}

double brake_pedal_jump_in_N(const brake_params *p)
{
	return p->Fbd_N / (p->lp * p->eta_p);
}

double pedal_force(const pedal_profile *pp, double t_s)
{
	if (t_s < pp->t_change_s)
		return pp->F_start_N;
	if (pp->tau_s <= 0.0)
		return pp->F_target_N;
	return pp->F_target_N + (pp->F_start_N - pp->F_target_N)
	       * exp(-(t_s - pp->t_change_s) / pp->tau_s);
}

/*
 * The force moves monotonically from F_start (at t_change) toward F_target
 * and never reaches it (tau > 0), so a level is crossed at most once after
 * t0, and only when it lies strictly between the force at t0 and the
 * target.  Then level = T + (S - T) exp(-(t - t_change)/tau) gives
 * t = t_change + tau ln((S - T)/(level - T)).  A step (tau <= 0) crosses at
 * t_change when that is still ahead of t0.
 */
double pedal_crossing_time(const pedal_profile *pp, double t0_s, double level_N)
{
	double S = pp->F_start_N, T = pp->F_target_N;
	double F0 = pedal_force(pp, t0_s);
	int between = (F0 < level_N && level_N < T) || (T < level_N && level_N < F0);
	if (!between)
		return INFINITY;
	if (pp->tau_s <= 0.0)
		return pp->t_change_s;      /* F0 != T, so t0 < t_change */
	double t = pp->t_change_s + pp->tau_s * log((S - T) / (level_N - T));
	if (!(t > t0_s))                /* rounding when level is next to F0 */
		t = nextafter(t0_s, INFINITY);
	return t;
}
