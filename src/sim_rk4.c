/*
 * sim_rk4.c - the classic fourth-order Runge-Kutta step shared by the
 * explicit wheel integrators ("analytic" and "fixed_step").  They differ
 * in what they integrate and how each stage is evaluated (sim_rate_fn):
 * the analytic variant holds the slips and integrates the body only, then
 * updates the slips in closed form; fixed_step integrates the whole coupled
 * state, wheel speeds included.
 */
#include <string.h>

#include "sim_impl.h"

void sim_rk4_step(sim *s, double t0, const double *y0, double h, const int *ix, int ni,
                  sim_rate_fn f, void *ctx, double *y1)
{
	double k1[NX_MAX], k2[NX_MAX], k3[NX_MAX], k4[NX_MAX], yt[NX_MAX];

	f(s, 0, t0, y0, k1, ctx);
	memcpy(yt, y0, sizeof yt);
	for (int c = 0; c < ni; c++)
		yt[ix[c]] = y0[ix[c]] + 0.5 * h * k1[ix[c]];
	f(s, 1, t0 + 0.5 * h, yt, k2, ctx);
	for (int c = 0; c < ni; c++)
		yt[ix[c]] = y0[ix[c]] + 0.5 * h * k2[ix[c]];
	f(s, 2, t0 + 0.5 * h, yt, k3, ctx);
	for (int c = 0; c < ni; c++)
		yt[ix[c]] = y0[ix[c]] + h * k3[ix[c]];
	f(s, 3, t0 + h, yt, k4, ctx);
	for (int c = 0; c < ni; c++) {
		int i = ix[c];
		y1[i] = y0[i] + (h / 6.0) * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
	}
}
