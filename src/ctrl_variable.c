/*
 * ctrl_variable.c - abs.mode = variable: the thesis' phase logic (abs.c,
 * shared with ctrl_fixed.c) with the improved rear slip threshold of
 * doc/model.md 8, set after each stability analysis from brake onset on
 * from the lateral-yaw damping ratio and the spin flag of the truth record.
 */
#include <math.h>

#include "abs_ctrl.h"

/* The damping ratio is the simulation's: truth, always. */
static int variable_truth(const abs_params *p)
{
	(void)p;
	return 1;
}

static void variable_analysed(abs_ctrl *c, const absim_truth *tr)
{
	abs_update_threshold(c->p, c->s, tr->zeta_pair, tr->spin, c->p->analysis_dt_s);
}

/* From the fixed or the adaptive controller the phases carry over; the
 * rear threshold starts at lam_r,min and its damping filter afresh.  From
 * off or a plugin the unit starts over. */
static int variable_switch_in(abs_ctrl *c, abs_mode from, const abs_switch *w)
{
	if (from == ABS_OFF || from == ABS_PLUGIN) {
		abs_ctrl_restart(c, w->omega_radps, w->V0_mps);
		return 0;
	}
	c->s->lam1_rear = c->p->slip_threshold_rear_min;
	c->s->zeta_init = 0;
	return 0;
}

const abs_ctrl_type abs_ctrl_variable = {
	.mode = ABS_VARIABLE,
	.name = "variable",
	.about = "the thesis' phase logic, rear threshold from the lateral-yaw damping",
	.desc = abs_thesis_describe,
	.truth = variable_truth,
	.init = abs_thesis_init,
	.tick = abs_thesis_tick,
	.analysed = variable_analysed,
	.switch_in = variable_switch_in,
	.threshold = abs_thesis_threshold,
};
