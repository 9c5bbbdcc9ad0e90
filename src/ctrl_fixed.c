/*
 * ctrl_fixed.c - abs.mode = fixed: the thesis' phase-logic controller
 * (doc/model.md 7; abs.c) with the fixed rear slip threshold lam1_r.  Its
 * phases are shared with the variable controller (ctrl_variable.c), which
 * differs only in the rear threshold: a live switch between the two keeps
 * the phases, valves and dump pressures.
 */
#include <math.h>

#include "abs_ctrl.h"

static const char *const thesis_phases[] = {
	"none", "build", "slow", "dump", "reaccel", "reapply"
};
static const int thesis_roles[] = {
	ABSIM_ROLE_OFF, ABSIM_ROLE_PASSIVE, ABSIM_ROLE_APPLY, ABSIM_ROLE_DUMP,
	ABSIM_ROLE_REACCEL, ABSIM_ROLE_REAPPLY
};
static const char *const thesis_signals[] = { "threshold" };

/* The descriptor of the thesis' logic, fixed and variable alike (the
 * functions are the table row's; a built-in needs no create/tick/free). */
const absim_controller abs_thesis_desc = {
	.abi = ABSIM_CONTROLLER_ABI,
	.name = "thesis",
	.nphases = 6,
	.phase_names = thesis_phases,
	.phase_roles = thesis_roles,
	.nsignals = 1,
	.signal_names = thesis_signals,
};

const absim_controller *abs_thesis_describe(const abs_ctrl *c)
{
	(void)c;
	return &abs_thesis_desc;
}

int abs_thesis_init(abs_ctrl *c, const double omega0[ABS_NWHEELS], double V0_mps)
{
	abs_init(c->p, c->s, omega0, V0_mps);
	return 0;
}

int abs_thesis_tick(abs_ctrl *c, const absim_sensors *in, const absim_truth *tr,
                    unsigned *changed)
{
	*changed = abs_tick(c->p, c->s, in, tr);
	return 0;
}

double abs_thesis_threshold(const abs_ctrl *c, int k)
{
	return abs_threshold(c->p, c->s, k);
}

static int fixed_truth(const abs_params *p)
{
	return abs_thesis_truth(p);
}

/* From the variable or the adaptive controller the phases carry over (the
 * state is the common one); the rear threshold becomes lam1_r.  From off
 * or a plugin the unit starts over. */
static int fixed_switch_in(abs_ctrl *c, abs_mode from, const abs_switch *w)
{
	if (from == ABS_OFF || from == ABS_PLUGIN)
		abs_ctrl_restart(c, w->omega_radps, w->V0_mps);
	else
		c->s->lam1_rear = c->p->slip_threshold_rear;
	return 0;
}

const abs_ctrl_type abs_ctrl_fixed = {
	.mode = ABS_FIXED,
	.name = "fixed",
	.about = "the thesis' phase logic, fixed rear slip threshold",
	.desc = abs_thesis_describe,
	.truth = fixed_truth,
	.init = abs_thesis_init,
	.tick = abs_thesis_tick,
	.switch_in = fixed_switch_in,
	.threshold = abs_thesis_threshold,
};
