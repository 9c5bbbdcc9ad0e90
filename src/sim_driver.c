/*
 * sim_driver.c - the path driver (driver.mode = path, man absim-preset.5
 * [driver]): from brake onset it steers, once per ABS tick, toward the
 * path the car was on at onset.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_impl.h"

/* ---- the path driver ---------------------------------------------------- */

#define DRV_KAPPA_LINE 1e-6  /* 1/m: a straight line below this curvature */
#define DRV_LOCK_DEG 40.0    /* largest road-wheel angle the driver asks for */

/* Lateral offset of the preview point (X, Y) + L (cos psi, sin psi) from
 * where it would be on the path with the car on it and headed along it,
 * > 0 to the right (man absim-preset.5 [driver]). */
static double driver_offset(const sim *s, double L)
{
	double X = s->y[IX_X], Y = s->y[IX_Y], psi = s->y[IX_PSI];
	double px = X + L * cos(psi), py = Y + L * sin(psi);

	if (fabs(s->drv_kappa) < DRV_KAPPA_LINE)
		return (px - s->drv_X0) * -sin(s->drv_chi0) + (py - s->drv_Y0) * cos(s->drv_chi0);
	double R = 1.0 / fabs(s->drv_kappa);
	double dist = hypot(px - s->drv_cx, py - s->drv_cy);
	double on = sqrt(R * R + L * L);
	return s->drv_kappa > 0.0 ? on - dist : dist - on;
}

/* The driver's work at a tick, from onset.  The hand wheel is continuous
 * (linear within a tick, its slope changing at the tick), so no
 * integrator restarts for it: IDA stops at the tick (ida_advance) and
 * steps on over the kink with its history (a restart per tick cost
 * split-mu-abs 59 M of 192 M instructions; results within the solver's
 * tolerance). */
void sim_driver_tick(sim *s)
{
	const driver_params *d = &s->p.driver;
	const double deg = 180.0 / M_PI;

	if (d->mode != DRIVER_PATH || s->steer_live || s->t < s->t_b - T_SAME_S)
		return;
	double hw_now = sim_steer_at(s, &s->mode, s->t) * d->steering_ratio * deg;
	if (!s->drv_on) {
		/* the path the car is on at onset */
		double V = hypot(s->y[IX_VX], s->y[IX_VY]);
		s->drv_delta0 = sim_steer_at(s, &s->mode, s->t);
		s->drv_X0 = s->y[IX_X];
		s->drv_Y0 = s->y[IX_Y];
		s->drv_chi0 = s->y[IX_PSI] + atan2(s->y[IX_VY], s->y[IX_VX]);
		s->drv_kappa = V > 0.0 ? s->y[IX_R] / V : 0.0;
		if (fabs(s->drv_kappa) >= DRV_KAPPA_LINE) {
			s->drv_cx = s->drv_X0 - sin(s->drv_chi0) / s->drv_kappa;
			s->drv_cy = s->drv_Y0 + cos(s->drv_chi0) / s->drv_kappa;
		}
		s->drv_on = 1;
	}
	double V = hypot(s->y[IX_VX], s->y[IX_VY]);
	double L = fmax(V * d->preview_s, d->preview_min_m);
	double e = driver_offset(s, L);
	double wb = s->p.vehicle.a_m + s->p.vehicle.b_m;
	double hw_d = (s->drv_delta0 - 2.0 * wb * e / (L * L)) * d->steering_ratio * deg;
	double hw_next = d->lag_s > 0.0 ? hw_d + (hw_now - hw_d) * exp(-s->Ts / d->lag_s) : hw_d;
	double step = d->hw_rate_degps * s->Ts;
	hw_next = fmin(fmax(hw_next, hw_now - step), hw_now + step);
	/* the steering lock: a road-wheel angle of at most 40 deg */
	double lock = DRV_LOCK_DEG * d->steering_ratio;
	hw_next = fmin(fmax(hw_next, -lock), lock);
	s->drv_t0 = s->t;
	s->drv_hw0 = hw_now;
	s->drv_hw1 = hw_next;
	s->eval_cached = 0;
}
