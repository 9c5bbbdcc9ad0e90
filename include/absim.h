/*
 * absim.h - the facts that the whole program shares, each defined once:
 * the wheel count, order and names, g, pi, the instability threshold of the
 * stability verdicts and the exit statuses.  Header-only, no dependencies.
 */
#ifndef ABSIM_ABSIM_H
#define ABSIM_ABSIM_H

/* Wheels in the order FL, FR, RL, RR (doc/model.md 0.4). */
#define ABSIM_NWHEELS 4

/* Standard gravity, m/s^2 (doc/model.md 0.2); also 1 kgf = 9.80665 N. */
#define ABSIM_G_MPS2 9.80665

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* A real part above this (1/s) counts as unstable in every verdict: the
 * unstable times of the summary and the dashboard's stability line. */
#define ABSIM_UNSTABLE_RE_PER_S 1e-3

/* Process exit statuses (doc/interface.md). */
enum { EXIT_SIM = 1, EXIT_USAGE = 2, EXIT_IO = 3,
       EXIT_FAIL = 4 /* absim test: a check failed (1-3 win over it) */ };

/* "fl", "fr", "rl", "rr" (CSV and JSON names) and "FL", ... (text). */
static inline const char *absim_wheel_lc(int k)
{
	static const char *const nm[ABSIM_NWHEELS] = { "fl", "fr", "rl", "rr" };
	return (k >= 0 && k < ABSIM_NWHEELS) ? nm[k] : "?";
}

static inline const char *absim_wheel_uc(int k)
{
	static const char *const nm[ABSIM_NWHEELS] = { "FL", "FR", "RL", "RR" };
	return (k >= 0 && k < ABSIM_NWHEELS) ? nm[k] : "?";
}

#endif
