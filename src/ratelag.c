/*
 * ratelag.c - the rate-limited first-order lag in closed form (ratelag.h).
 *
 * With g(tau) = a + b tau + c tau^2 the lag dP/dtau = (g - P)/T has the
 * particular solution p(tau) = c tau^2 + b1 tau + a1, b1 = b - 2 c T,
 * a1 = a - b1 T (then g - p = T p'), so from P_s at tau_s
 *   P(tau) = p(tau) + (P_s - p(tau_s)) E,   E = exp(-(tau - tau_s)/T),
 * and its rate u = (g - P)/T = p'(tau) - (P_s - p(tau_s)) E / T, a line
 * minus an exponential: convex or concave, so u has at most one extremum
 * and each monotone part crosses a rate limit at most once.  On a limit r
 * the solution is the line P_s + r (tau - tau_s), left where
 * q(tau) = g(tau) - P(tau) - r T, a quadratic, changes sign in the
 * direction that returns u inside the limits.
 */
#include <math.h>

#include "ratelag.h"

#define ROOT_ITERS 60

/* The lag's particular solution and its slope. */
static double p_at(const ratelag *r, double t)
{
	double b1 = r->b - 2.0 * r->c * r->T;
	return r->c * t * t + b1 * t + (r->a - b1 * r->T);
}

static double dp_at(const ratelag *r, double t)
{
	return 2.0 * r->c * t + r->b - 2.0 * r->c * r->T;
}

static double rate_of(const ratelag *r, int limit)
{
	return limit > 0 ? r->up : -r->dn;
}

/* exp(-(t - ts)/T); at the instants RK4 asks for in a piece that starts
 * the step (h/2 and h) from the one exponential the solve computes. */
static double decay(const ratelag *r, double ts, double t)
{
	if (ts == 0.0 && t == r->h)
		return r->e_half * r->e_half;
	if (ts == 0.0 && t == 0.5 * r->h)
		return r->e_half;
	return exp(-(t - ts) / r->T);
}

static double value_at(const ratelag *r, double tau);

/* Rate u of the lag piece from (ts, Ps) at t. */
static double lag_u(const ratelag *r, double ts, double Ps, double t)
{
	return dp_at(r, t) - (Ps - p_at(r, ts)) * decay(r, ts, t) / r->T;
}

/* The first tau in (ts, h] where the ramp at limit lim leaves it, or h
 * (with *left = 0) if it holds to the step's end.  q(tau) = c tau^2 +
 * (b - rate) tau + q0 is >= 0 on the upper limit and <= 0 on the lower;
 * the ramp leaves where q crosses 0 towards the other sign. */
static double ramp_exit(const ratelag *r, double ts, double Ps, int lim, int *left)
{
	double rt = rate_of(r, lim);
	double A = r->c, B = r->b - rt, C = r->a - Ps + rt * ts - rt * r->T;
	double roots[2];
	int nr = 0;

	if (fabs(A) * r->h <= 1e-12 * fabs(B)) {
		if (B != 0.0)
			roots[nr++] = -C / B;
	} else {
		double disc = B * B - 4.0 * A * C;
		if (disc >= 0.0) {
			double sq = sqrt(disc);
			double qq = -0.5 * (B + copysign(sq, B));
			roots[nr++] = qq / A;
			if (qq != 0.0)
				roots[nr++] = C / qq;
		}
	}
	double best = r->h;
	*left = 0;
	for (int i = 0; i < nr; i++) {
		double t = roots[i];
		double slope = 2.0 * A * t + B;          /* dq/dtau at the root */
		int exits = lim > 0 ? slope < 0.0 : slope > 0.0;
		if (exits && t >= ts && t < best) {
			best = t;
			*left = 1;
		}
	}
	return best;
}

/* Where u(t) - level changes sign on [lo, hi] (u monotone there). */
static double lag_root(const ratelag *r, double ts, double Ps, double level, double lo,
                       double hi)
{
	double flo = lag_u(r, ts, Ps, lo) - level;

	for (int i = 0; i < ROOT_ITERS && hi - lo > 0.0; i++) {
		double mid = 0.5 * (lo + hi);
		if (mid <= lo || mid >= hi)
			break;
		double fm = lag_u(r, ts, Ps, mid) - level;
		if ((fm > 0.0) == (flo > 0.0)) {
			lo = mid;
			flo = fm;
		} else {
			hi = mid;
		}
	}
	return hi;
}

/* The first tau in (ts, h] where the lag piece's rate passes a limit (to
 * *lim = +1 or -1), or h (*lim = 0). */
static double lag_exit(const ratelag *r, double ts, double Ps, int *lim)
{
	double K = Ps - p_at(r, ts);
	double cuts[3] = { ts, r->h, r->h };
	int nc = 2;

	*lim = 0;
	if (K != 0.0) {
		double e = -2.0 * r->c * r->T * r->T / K;   /* u' = 0 at E = e */
		if (e > 0.0 && e < 1.0) {
			double te = ts - r->T * log(e);
			if (te > ts && te < r->h) {
				cuts[1] = te;
				nc = 3;
			}
		}
	}
	for (int i = 0; i + 1 < nc; i++) {
		double lo = cuts[i], hi = cuts[i + 1];
		double u1 = lag_u(r, ts, Ps, hi);
		if (u1 > r->up) {
			*lim = 1;
			return lag_root(r, ts, Ps, r->up, lo, hi);
		}
		if (u1 < -r->dn) {
			*lim = -1;
			return lag_root(r, ts, Ps, -r->dn, lo, hi);
		}
	}
	return r->h;
}

void ratelag_solve(ratelag *r, double T, double up, double dn, double g0, double gm,
                   double g1, double h, double P0)
{
	r->T = T;
	r->up = up;
	r->dn = dn;
	r->h = h;
	r->a = g0;
	r->b = h > 0.0 ? (-3.0 * g0 + 4.0 * gm - g1) / h : 0.0;
	r->c = h > 0.0 ? (2.0 * g0 - 4.0 * gm + 2.0 * g1) / (h * h) : 0.0;
	r->e_half = exp(-0.5 * h / T);

	double u0 = (g0 - P0) / T;
	int lim = u0 > up ? 1 : u0 < -dn ? -1 : 0;
	double ts = 0.0, Ps = P0;

	r->n = 0;
	for (;;) {
		int i = r->n++;
		r->tau0[i] = ts;
		r->P[i] = Ps;
		r->limit[i] = lim;
		if (r->n == RATELAG_MAX_PIECES)
			break;
		double te;
		int next;
		if (lim != 0) {
			int left;
			te = ramp_exit(r, ts, Ps, lim, &left);
			if (!left)
				break;
			Ps += rate_of(r, lim) * (te - ts);
			next = 0;
		} else {
			te = lag_exit(r, ts, Ps, &next);
			if (next == 0)
				break;
			Ps = p_at(r, te) + (Ps - p_at(r, ts)) * decay(r, ts, te);
		}
		ts = te;
		lim = next;
	}
	r->P_half = value_at(r, 0.5 * h);
	r->P_end = value_at(r, h);
}

static double value_at(const ratelag *r, double tau)
{
	tau = fmin(fmax(tau, 0.0), r->h);
	int i = r->n - 1;
	while (i > 0 && r->tau0[i] > tau)
		i--;
	double ts = r->tau0[i], Ps = r->P[i];
	if (tau == ts)
		return Ps;
	if (r->limit[i] != 0)
		return Ps + rate_of(r, r->limit[i]) * (tau - ts);
	return p_at(r, tau) + (Ps - p_at(r, ts)) * decay(r, ts, tau);
}

double ratelag_at(const ratelag *r, double tau)
{
	if (tau == 0.5 * r->h)
		return r->P_half;
	if (tau == r->h)
		return r->P_end;
	return value_at(r, tau);
}

double ratelag_crossing(const ratelag *r, double level)
{
	double P0 = r->P[0];
	if (P0 == level || (r->P_end - level > 0.0) == (P0 - level > 0.0))
		return r->h + 1.0;
	double lo = 0.0, hi = r->h;
	for (int i = 0; i < ROOT_ITERS; i++) {
		double mid = 0.5 * (lo + hi);
		if (mid <= lo || mid >= hi)
			break;
		if ((value_at(r, mid) - level > 0.0) == (P0 - level > 0.0))
			lo = mid;
		else
			hi = mid;
	}
	return hi;
}
