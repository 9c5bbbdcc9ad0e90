/*
 * ctrl_plugin.c - abs.mode = plugin: a controller brought as a shared
 * object (plugin.c loads it; man absim-controller(3)).  Its outputs are
 * checked by plugin_tick and mirrored into the common state: phases,
 * valves, the cycle count by role, and its named signals (the "threshold"
 * one feeds the slip_thr_* columns).  It gets the truth record only with
 * abs.plugin_truth = on.
 */
#include <math.h>
#include <string.h>

#include "abs_ctrl.h"
#include "plugin.h"

static const char *const none_phases[] = { "none" };
static const int none_roles[] = { ABSIM_ROLE_OFF };

/* What a front end sees of abs.mode = plugin before a plugin is loaded. */
static const absim_controller unloaded_desc = {
	.abi = ABSIM_CONTROLLER_ABI,
	.name = "plugin",
	.nphases = 1,
	.phase_names = none_phases,
	.phase_roles = none_roles,
};

static const absim_controller *plugin_describe(const abs_ctrl *c)
{
	return c->plug ? plugin_desc(c->plug) : &unloaded_desc;
}

static int plugin_truth_on(const abs_params *p)
{
	return p->plugin_truth;
}

/* The common state starts as the thesis' (phase 1, valves open) and the
 * signals as none. */
static int plugin_init(abs_ctrl *c, const double omega0[ABS_NWHEELS], double V0_mps)
{
	const absim_controller *d = plugin_describe(c);

	abs_init(c->p, c->s, omega0, V0_mps);
	c->s->sig_threshold = -1;
	for (int i = 0; i < d->nsignals; i++)
		if (strcmp(d->signal_names[i], "threshold") == 0) {
			c->s->sig_threshold = i;
			break;
		}
	for (int k = 0; k < ABS_NWHEELS; k++)
		for (int i = 0; i < ABSIM_CTRL_MAX_SIGNALS; i++)
			c->s->sig[k][i] = NAN;
	return 0;
}

static int plugin_row_tick(abs_ctrl *c, const absim_sensors *in, const absim_truth *tr,
                           unsigned *changed)
{
	const absim_controller *d = plugin_desc(c->plug);
	absim_ctrl_output out;
	abs_state *s = c->s;

	if (plugin_tick(c->plug, in, tr, &out, c->err, c->errlen) != 0)
		return -1;
	*changed = 0;
	for (int k = 0; k < ABS_NWHEELS; k++) {
		if (abs_ctrl_cycle_starts(d, (int)s->phase[k], out.phase[k]))
			s->cycles[k]++;
		if ((int)s->valve[k] != out.valve[k])
			*changed |= 1u << k;
		s->phase[k] = (abs_phase)out.phase[k];
		s->valve[k] = (abs_valve)out.valve[k];
		s->passive[k] = abs_ctrl_role(d, out.phase[k]) == ABSIM_ROLE_PASSIVE;
		for (int i = 0; i < ABSIM_CTRL_MAX_SIGNALS; i++)
			s->sig[k][i] = i < d->nsignals ? out.signal[k][i] : NAN;
	}
	return 0;
}

/* A switch to the plugin starts its instance over. */
static int plugin_switch_in(abs_ctrl *c, abs_mode from, const abs_switch *w)
{
	(void)from;
	if (!c->plug || plugin_restart(c->plug, c->p, c->err, c->errlen) != 0)
		return -1;
	return plugin_init(c, w->omega_radps, w->V0_mps);
}

static double plugin_threshold(const abs_ctrl *c, int k)
{
	int i = c->s->sig_threshold;

	return i >= 0 ? c->s->sig[k][i] : NAN;
}

const abs_ctrl_type abs_ctrl_plugin = {
	.mode = ABS_PLUGIN,
	.name = "plugin",
	.about = "a controller brought as a shared object (abs.plugin)",
	.needs_plugin = 1,
	.desc = plugin_describe,
	.truth = plugin_truth_on,
	.init = plugin_init,
	.tick = plugin_row_tick,
	.switch_in = plugin_switch_in,
	.threshold = plugin_threshold,
};
