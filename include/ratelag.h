/*
 * ratelag.h - the rate-limited first-order lag over one step, in closed
 * form:
 *
 *   dP/dtau = clamp((g(tau) - P) / T, -dn, up),   tau in [0, h],
 *
 * with the target g a quadratic in tau (through its values at 0, h/2 and
 * h) and P(0) = P0.  It is the wheel pressure's law (doc/model.md 6.4 and
 * 7.5): a modulator valve or the optional line lag, T the lag, up/dn the
 * build and dump rate limits (INFINITY: none).  The solution is exact for
 * a quadratic target: on a rate limit P is a line, between the limits it
 * is the particular solution of the quadratic plus a decaying
 * exponential; the instants where the rate leaves or reaches a limit (the
 * corners of dP/dtau) are found exactly, to rounding.  Units are those of
 * the caller (Pa, s, Pa/s); T > 0.
 */
#ifndef ABSIM_RATELAG_H
#define ABSIM_RATELAG_H

#define RATELAG_MAX_PIECES 6

typedef struct {
	double T, up, dn;        /* lag (s), rate limits (>= 0, INFINITY: none) */
	double a, b, c;          /* g(tau) = a + b tau + c tau^2                */
	double h;                /* the step: the solution holds on [0, h]       */
	double e_half;           /* exp(-h / (2 T))                              */
	double P_half, P_end;    /* P at h/2 and h, the instants RK4 reads most  */
	int n;                   /* pieces                                       */
	double tau0[RATELAG_MAX_PIECES];  /* start of each piece                 */
	double P[RATELAG_MAX_PIECES];     /* P at its start                      */
	int limit[RATELAG_MAX_PIECES];    /* +1 at up, -1 at -dn, 0 the lag      */
} ratelag;

/* The solution over [0, h] for the target's values g0, gm, g1 at 0, h/2
 * and h, from P0.  h >= 0. */
void ratelag_solve(ratelag *r, double T, double up, double dn, double g0, double gm,
                   double g1, double h, double P0);

/* P at tau in [0, h] (tau is clamped to that interval). */
double ratelag_at(const ratelag *r, double tau);

/* The first tau in (0, h] at which P reaches level from the side of P0
 * (P0 != level), found where P at the step's end lies across level (one
 * crossing a step: a lag or a ramp passes a level once); h + 1 if it does
 * not. */
double ratelag_crossing(const ratelag *r, double level);

#endif
