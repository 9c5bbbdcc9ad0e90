/*
 * thesis-fixed.c - the thesis' phase-logic ABS controller (doc/model.md
 * 7.2-7.5, built into absim as abs.mode = fixed) written against the public
 * controller interface alone.  With abs.plugin_truth = on it gives a CSV
 * byte-identical to abs.mode = fixed, with the true reference and with the
 * estimated one (tests/plugin.sh): the interface carries everything the
 * thesis' controller reads.  Built with THESIS_VARIABLE defined
 * (thesis-variable.c) it is abs.mode = variable: the rear threshold follows
 * the lateral-yaw damping ratio of the stability analysis (doc/model.md 8).
 *
 * What it reads: wheel speeds, line and wheel-cylinder pressures (sensors);
 * the true reference speeds (abs.reference = true), the road's nominal mu
 * (the automatic reference slope, abs.ref_decel_g = 0) and, for the
 * variable threshold, the damping ratio and spin flag (truth).
 *
 *   cc -shared -fPIC -O2 -Iinclude -o thesis-fixed.so examples/controllers/thesis-fixed.c
 *   absim run fig3-4-abs --set abs.mode=plugin --set abs.plugin=./thesis-fixed.so \
 *         --set abs.plugin_truth=on
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "absim/controller.h"

#ifdef THESIS_VARIABLE
#define NAME "thesis-variable"
#else
#define NAME "thesis-fixed"
#endif

enum { BUILD = 1, SLOW = 2, DUMP = 3, REACCEL = 4, REAPPLY = 5 };

typedef struct {
	absim_calibration c;
	double omega_prev[4];
	int have_prev;
	int phase[4];
	double P_dump[4];
	double V_est;           /* estimated reference; 0 before the first tick */
	double lam1_rear;
	double zeta_f;          /* the variable threshold's filtered damping */
	int zeta_init;
	double t_seen;          /* the last analysis instant applied */
} thesis;

static double clampd(double x, double lo, double hi)
{
	return x < lo ? lo : x > hi ? hi : x;
}

static void *thesis_create(const absim_calibration *cal, const char *args,
                           char *err, size_t errlen)
{
	thesis *s = calloc(1, sizeof *s);

	(void)args;
	if (!s) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	s->c = *cal;
	for (int k = 0; k < 4; k++)
		s->phase[k] = BUILD;
#ifdef THESIS_VARIABLE
	s->lam1_rear = cal->slip_threshold_rear_min;
#else
	s->lam1_rear = cal->slip_threshold_rear;
#endif
	s->zeta_f = NAN;
	s->t_seen = NAN;
	return s;
}

static void thesis_free(void *state)
{
	free(state);
}

#ifdef THESIS_VARIABLE
/* The improved rear threshold (doc/model.md 8.1-8.3), once per analysis
 * from brake onset on: the analysis at t_analysis acts from the next tick,
 * as in absim's variable controller. */
static void update_threshold(thesis *s, const absim_truth *tr)
{
	const absim_calibration *c = &s->c;
	double lo = c->slip_threshold_rear_min, hi = c->slip_threshold_rear_max, dt;

	if (!tr || isnan(tr->t_analysis_s) || tr->t_analysis_s == s->t_seen)
		return;
	s->t_seen = tr->t_analysis_s;
	if (tr->t_analysis_s < tr->t_brake_s - 1e-12 || isnan(tr->zeta_pair))
		return;
	dt = c->analysis_period_s;
	if (!tr->spin) {
		double zc = clampd(tr->zeta_pair, 0.0, 1.0);
		if (!s->zeta_init) {
			s->zeta_f = zc;
			s->zeta_init = 1;
		} else {
			s->zeta_f += dt / (c->tau_zeta_s + dt) * (zc - s->zeta_f);
		}
	}
	if (tr->spin || !s->zeta_init) {
		s->lam1_rear = lo;
		return;
	}
	double g = c->zeta_hi > c->zeta_lo
	           ? clampd((c->zeta_hi - s->zeta_f) / (c->zeta_hi - c->zeta_lo), 0.0, 1.0)
	           : (s->zeta_f < c->zeta_hi ? 1.0 : 0.0);
	s->lam1_rear = lo + (hi - lo) * g;
}
#endif

/* One row of the phase table (doc/model.md 7.4). */
static int next_phase(const absim_calibration *c, int ph, double aw, double lam,
                      double lam1, double Pw, double P_dump)
{
	double a_dec = c->a_dec_g * c->g_mps2, a_acc = c->a_acc_g * c->g_mps2;
	int trigger = (aw <= -a_dec && lam >= lam1) || lam >= lam1 + c->slip_trigger_margin ||
	              lam >= c->lam_hi;
	int recovered = lam < c->rec_frac * lam1;

	switch (ph) {
	case DUMP:
		return (aw > 0.0 || recovered) ? REACCEL : ph;
	case REACCEL:
		if ((aw >= a_acc && lam < lam1 + c->slip_trigger_margin) || recovered)
			return REAPPLY;
		if (aw < 0.0 && trigger)
			return DUMP;
		if (lam < lam1 && aw < a_acc)
			return SLOW;
		return ph;
	case REAPPLY:
		if (trigger)
			return DUMP;
		if (aw < a_acc || Pw >= c->kappa5 * P_dump)
			return SLOW;
		return ph;
	case SLOW:
		return trigger ? DUMP : ph;
	default:
		return trigger ? DUMP : BUILD;
	}
}

static int phase_valve(const absim_calibration *c, int ph)
{
	switch (ph) {
	case SLOW: return ABSIM_VALVE_SLOW;
	case DUMP: return ABSIM_VALVE_DUMP;
	case REACCEL: return c->phase4_hold ? ABSIM_VALVE_HOLD : ABSIM_VALVE_DUMP;
	case REAPPLY: return ABSIM_VALVE_FAST;
	default: return ABSIM_VALVE_APPLY;
	}
}

/* The reference speeds (7.2): true, or estimated from the fastest wheel. */
static void reference(thesis *s, const absim_truth *tr, const double u[4], double V[4])
{
	const absim_calibration *c = &s->c;

	if (c->reference_true) {
		for (int k = 0; k < 4; k++)
			V[k] = tr->V_ref_mps[k];
		return;
	}
	double a = c->ref_decel_g > 0.0 ? c->ref_decel_g * c->g_mps2
	                                : tr->mu_nominal * c->g_mps2;
	double v = s->V_est - a * c->period_s;
	for (int k = 0; k < 4; k++)
		if (u[k] > v)
			v = u[k];
	s->V_est = v;
	for (int k = 0; k < 4; k++)
		V[k] = v;
}

static int thesis_tick(void *state, const absim_sensors *in, const absim_truth *tr,
                       absim_ctrl_output *out, char *err, size_t errlen)
{
	thesis *s = state;
	const absim_calibration *c = &s->c;
	double u[4], aw[4], V[4], lam[4];

	if (!tr && (c->reference_true || !(c->ref_decel_g > 0.0))) {
		snprintf(err, errlen, "needs abs.plugin_truth = on (the true reference or "
		         "the road's mu)");
		return 1;
	}
#ifdef THESIS_VARIABLE
	if (!tr) {
		snprintf(err, errlen, "needs abs.plugin_truth = on (the damping ratio)");
		return 1;
	}
	update_threshold(s, tr);
#endif
	for (int k = 0; k < 4; k++) {
		double om = in->omega_radps[k];
		u[k] = c->rw_m * om;
		aw[k] = s->have_prev ? c->rw_m * (om - s->omega_prev[k]) / c->period_s : 0.0;
		s->omega_prev[k] = om;
	}
	s->have_prev = 1;
	reference(s, tr, u, V);
	for (int k = 0; k < 4; k++) {
		double lam1 = k < 2 ? c->slip_threshold_front : s->lam1_rear;
		int ph;

		lam[k] = clampd((V[k] - u[k]) / fmax(V[k], c->V_eps_mps), -1.0, 1.0);
		int passive = in->P_line_Pa[k] < c->P_arm_Pa || V[k] < c->V_min_mps;
		ph = passive ? BUILD : next_phase(c, s->phase[k], aw[k], lam[k], lam1,
		                                  in->Pw_Pa[k], s->P_dump[k]);
		if (ph == DUMP && s->phase[k] != DUMP)
			s->P_dump[k] = in->Pw_Pa[k];
		s->phase[k] = ph;
		int v = phase_valve(c, ph);
		/* EBD: a rear pressure may not rise while that wheel slips more
		 * than the mean front slip by the margin (fronts come first) */
		if (c->ebd && k >= 2 && !passive && v != ABSIM_VALVE_HOLD && v != ABSIM_VALVE_DUMP &&
		    lam[k] > 0.5 * (lam[0] + lam[1]) + c->ebd_margin)
			v = ABSIM_VALVE_HOLD;
		out->valve[k] = v;
		out->phase[k] = ph;
		out->signal[k][0] = lam1;
	}
	return 0;
}

static const char *const phase_names[] = {
	"none", "build", "slow", "dump", "reaccel", "reapply"
};
static const int phase_roles[] = {
	ABSIM_ROLE_OFF, ABSIM_ROLE_PASSIVE, ABSIM_ROLE_APPLY, ABSIM_ROLE_DUMP,
	ABSIM_ROLE_REACCEL, ABSIM_ROLE_REAPPLY
};
static const char *const signal_names[] = { "threshold" };

static const absim_controller desc = {
	.abi = ABSIM_CONTROLLER_ABI,
	.name = NAME,
	.nphases = 6,
	.phase_names = phase_names,
	.phase_roles = phase_roles,
	.nsignals = 1,
	.signal_names = signal_names,
	.state_bytes = sizeof(thesis),
	.create = thesis_create,
	.tick = thesis_tick,
	.free = thesis_free,
};

const absim_controller *absim_controller_entry(int abi)
{
	(void)abi;
	return &desc;
}
