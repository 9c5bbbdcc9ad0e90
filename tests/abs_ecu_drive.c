/*
 * abs_ecu_drive.c - drives the adaptive controller with nothing but its own
 * header (tests/abs_ecu.sh builds this file and src/abs_adaptive.c with
 * include/abs_ecu.h alone on the include path).  A straight stop of one
 * quarter car per wheel with a simple tire curve of its own (peak 0.8 at
 * slip 0.12, 0.7 at lock), the pressure lagged and rate-limited like the
 * modulator: the ECU sees only the wheel speeds, the brake switch and the
 * master-cylinder pressure.  Exit 0 when it stops the car without a lock
 * while the car is above 3 m/s, with the slip below 0.3 after the first
 * cycle above 5 m/s, and at least a few cycles per wheel (the physics
 * tests are in test_abs_adaptive.c; this plant only runs the interface).
 */
#include <math.h>
#include <stdio.h>

#include "abs_ecu.h"

static double mu_of(double s)
{
	return s < 0.12 ? 0.8 * s / 0.12 : 0.8 - 0.1 * (s - 0.12) / 0.88;
}

int main(void)
{
	abs_ecu_params p;
	abs_ecu_state s;
	abs_ecu_input in = { 0 };
	const double Ts = 0.005, rw = 0.3, Iw = 1.0, m = 350.0, g = 9.80665;
	const double kT = 2.0e-4, Pmc = 12e6;   /* N m per Pa: 2400 N m at 12 MPa */
	double V = 20.0, om[4], P[4] = { 0 }, om0[4];
	int fail = 0;

	abs_ecu_params_default(&p);
	p.period_s = Ts;
	p.rw_m = rw;
	p.kT_front = p.kT_rear = kT;
	p.Po_front_Pa = p.Po_rear_Pa = 0.0;
	p.Iw_kgm2 = Iw;
	p.mass_kg = 4 * m;
	p.ebd = 1;
	for (int k = 0; k < 4; k++)
		om[k] = om0[k] = V / rw;
	abs_ecu_init(&p, &s, om0, V);

	double t = 0.0, max_slip = 0.0, V_max_slip = 0.0;
	while (V > 0.5 && t < 10.0) {
		in.t_s = t;
		in.brake_switch = 1;
		in.have_pmc = 1;
		in.P_mc_Pa = Pmc;
		for (int k = 0; k < 4; k++)
			in.omega_radps[k] = om[k];
		abs_ecu_tick(&p, &s, &in);
		/* plant over one tick, 50 sub-steps */
		for (int i = 0; i < 50; i++) {
			double h = Ts / 50, F = 0.0;
			for (int k = 0; k < 4; k++) {
				double sl = fmin(fmax((V - rw * om[k]) / fmax(V, 0.1), 0.0), 1.0);
				double Fx = mu_of(sl) * m * g;
				double up = 100e6, dn = 80e6, tgt = Pmc, r;
				switch (s.valve[k]) {
				case ABS_ECU_SLOW: up = 15e6; break;
				case ABS_ECU_HOLD: up = 0.0; break;
				case ABS_ECU_DUMP: tgt = 0.0; up = 0.0; break;
				default: break;
				}
				r = (tgt - P[k]) / 0.01;
				r = r > up ? up : (r < -dn ? -dn : r);
				P[k] += h * r;
				om[k] += h * (rw * Fx - kT * P[k]) / Iw;
				if (om[k] < 0.0)
					om[k] = 0.0;
				F += Fx;
				if (V > 5.0 && s.cycles[k] > 0 && sl > max_slip) {
					max_slip = sl;
					V_max_slip = V;
				}
				if (V > 3.0 && om[k] <= 0.0)
					fail |= 1;
			}
			V -= h * F / (4 * m);
		}
		t += Ts;
	}
	printf("stopped after %.2f s, max slip %.3f at %.1f m/s, cycles %d %d %d %d\n", t, max_slip, V_max_slip,
	       s.cycles[0], s.cycles[1], s.cycles[2], s.cycles[3]);
	if (V > 0.5 || max_slip >= 0.3)
		fail |= 2;
	for (int k = 0; k < 4; k++)
		if (s.cycles[k] < 3)
			fail |= 4;
	return fail;
}
