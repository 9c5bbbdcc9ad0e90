/*
 * ctrl_off.c - abs.mode = off: no ABS.  The valves stay open (APPLY), the
 * phase is 0 ("none", role OFF) and the brake pressure follows the line;
 * the tick only keeps the wheel-speed samples (abs.c), so that a live
 * switch to a controller starts from a fresh state.
 */
#include <math.h>

#include "abs_ctrl.h"

static const char *const off_phases[] = { "none" };
static const int off_roles[] = { ABSIM_ROLE_OFF };

static const absim_controller off_desc = {
	.abi = ABSIM_CONTROLLER_ABI,
	.name = "off",
	.nphases = 1,
	.phase_names = off_phases,
	.phase_roles = off_roles,
};

static const absim_controller *off_describe(const abs_ctrl *c)
{
	(void)c;
	return &off_desc;
}

static int off_truth(const abs_params *p)
{
	(void)p;
	return 0;
}

/* The phases stay where they are (the sim reports phase 0 while off). */
static int off_switch_in(abs_ctrl *c, abs_mode from, const abs_switch *w)
{
	(void)c;
	(void)from;
	(void)w;
	return 0;
}

static double off_threshold(const abs_ctrl *c, int k)
{
	(void)c;
	(void)k;
	return NAN;
}

const abs_ctrl_type abs_ctrl_off = {
	.mode = ABS_OFF,
	.name = "off",
	.about = "no ABS: the wheel pressure follows the line",
	.desc = off_describe,
	.truth = off_truth,
	.init = abs_thesis_init,
	.tick = abs_thesis_tick,
	.switch_in = off_switch_in,
	.threshold = off_threshold,
};
