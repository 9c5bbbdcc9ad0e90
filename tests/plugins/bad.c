/*
 * bad.c - misbehaving controller plugins for tests/plugin.sh, one per
 * -DBAD_* flag: a crash (SIGSEGV, SIGFPE, abort), an endless loop, a NaN
 * turned into a valve command, a wrong ABI number, a failing create.  Each
 * behaves like a passive controller (valves open) until t = 0.6 s.
 */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>

#include "absim/controller.h"

static const char *const names[] = { "none", "build" };
static const int roles[] = { ABSIM_ROLE_OFF, ABSIM_ROLE_PASSIVE };
static int dummy;
static volatile int zero;

static void *create(const absim_calibration *cal, const char *args, char *err, size_t n)
{
	(void)cal;
	(void)args;
#ifdef BAD_CREATE
	snprintf(err, n, "refused: '%s'", args);
	return dummy ? &dummy : NULL;
#else
	(void)err;
	(void)n;
	return &dummy;
#endif
}

static void nofree(void *s)
{
	(void)s;
}

static int tick(void *st, const absim_sensors *in, const absim_truth *tr,
                absim_ctrl_output *out, char *err, size_t n)
{
	(void)st;
	(void)tr;
	(void)err;
	(void)n;
	for (int k = 0; k < 4; k++) {
		out->phase[k] = 1;
		out->valve[k] = ABSIM_VALVE_APPLY;
	}
	if (in->t_s < 0.6)
		return 0;
#if defined BAD_SEGV
	*(volatile int *)(size_t)zero = 1;
#elif defined BAD_FPE
	out->valve[0] = 1 / zero;
	raise(SIGFPE);          /* where integer division does not trap */
#elif defined BAD_ABORT
	abort();
#elif defined BAD_LOOP
	for (;;)
		dummy++;
#elif defined BAD_NAN
	volatile double x = sqrt(-1.0 - zero);   /* a NaN as a command */
	out->valve[2] = (int)x;
#endif
	return 0;
}

static const absim_controller desc = {
#ifdef BAD_ABI
	.abi = ABSIM_CONTROLLER_ABI + 1,
#else
	.abi = ABSIM_CONTROLLER_ABI,
#endif
	.name = "bad",
	.nphases = 2, .phase_names = names, .phase_roles = roles,
	.create = create, .tick = tick, .free = nofree,
};

#ifndef BAD_NOENTRY
const absim_controller *absim_controller_entry(int abi)
{
	(void)abi;
	return &desc;
}
#else
const absim_controller *not_the_entry(int abi);
const absim_controller *not_the_entry(int abi)
{
	(void)abi;
	return &desc;
}
#endif
