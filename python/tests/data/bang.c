/*
 * bang.c - a slip-threshold bang-bang ABS controller as a C plugin
 * (absim/controller.h): per wheel, dump above 20 % slip, hold above 10 %,
 * else apply; the reference speed is the fastest wheel's.  Its Python twin
 * is python/tests/test_controller.py's Bang: the two runs are equal, and
 * their cost is compared there.
 */
#include <stdlib.h>
#include "absim/controller.h"

typedef struct {
	double rw;
} bang;

static const char *const names[] = { "off", "apply", "hold", "dump" };
static const int roles[] = { ABSIM_ROLE_OFF, ABSIM_ROLE_PASSIVE, ABSIM_ROLE_HOLD,
                             ABSIM_ROLE_DUMP };

static void *create(const absim_calibration *cal, const char *args, char *err, size_t errlen)
{
	bang *b = malloc(sizeof *b);

	(void)args, (void)err, (void)errlen;
	if (b)
		b->rw = cal->rw_m;
	return b;
}

static int tick(void *state, const absim_sensors *s, const absim_truth *truth,
                absim_ctrl_output *out, char *err, size_t errlen)
{
	const bang *b = state;
	double m = s->omega_radps[0];

	(void)truth, (void)err, (void)errlen;
	for (int k = 1; k < 4; k++)
		if (s->omega_radps[k] > m)
			m = s->omega_radps[k];
	double v = m * b->rw;
	for (int k = 0; k < 4; k++) {
		double slip = v > 1 ? 1 - s->omega_radps[k] * b->rw / v : 0.0;
		int valve = slip > 0.2 ? ABSIM_VALVE_DUMP : slip > 0.1 ? ABSIM_VALVE_HOLD
		                                                     : ABSIM_VALVE_APPLY;
		out->valve[k] = valve;
		out->phase[k] = valve == ABSIM_VALVE_DUMP ? 3 : valve == ABSIM_VALVE_HOLD ? 2 : 1;
	}
	return 0;
}

static const absim_controller desc = {
	ABSIM_CONTROLLER_ABI, "bang", 4, names, roles, 0, NULL, 0, create, tick, free
};

const absim_controller *absim_controller_entry(int abi)
{
	return abi == ABSIM_CONTROLLER_ABI ? &desc : NULL;
}
