/*
 * vehicle.c - the 7-DOF model function (doc/model.md sections 1-4, 2.2, 10).
 *
 * Body axes at the CG, x forward, y right, z down; r > 0 turns right.
 * Wheels FL, FR, RL, RR at (x_k, y_k) = (+a, -Tf/2), (+a, +Tf/2),
 * (-b, -Tr/2), (-b, +Tr/2).
 *
 *   (3.1)  u_k = vx - r y_k,  v_k = vy + r x_k
 *   (3.2)  V_k = u_k cos(delta_k) + v_k sin(delta_k)
 *   (3.3)  beta_k = atan2(v_k, max(u_k, V_eps)) - delta_k,  alpha_k = -beta_k
 *   (3.5)  s_k = clamp((V_k - rw omega_k) / max(V_k, V_eps), -1, 1)
 *   (4.1)  Fz_front = (m g b - m ax h)/(2L), Fz_rear = (m g a + m ax h)/(2L)
 *   (5.1)  Fc_k = -F_B,k,  Fs_k = +F_L,k
 *   (1.4)  Fx_k = Fc cos(delta) - Fs sin(delta)
 *   (1.5)  Fy_k = Fc sin(delta) + Fs cos(delta)
 *   (1.7)  MZ = sum x_k Fy_k - y_k Fx_k
 *   (1.1)-(1.3)  dvx = FX/m + vy r,  dvy = FY/m - vx r,  dr = MZ/Iz
 *   (2.1)  Iw domega_k = rw F_B,k - Tb_k + Td_k, with the DAE's lock
 *          regularisation Tb_k min(1, omega_k/omega_eps) when omega_eps > 0
 *
 * Pure: no globals, no I/O.
 */
#include <math.h>
#include <stddef.h>

#include "vehicle.h"

static double clamp(double v, double lo, double hi)
{
	return v < lo ? lo : (v > hi ? hi : v);
}

void vehicle_wheel_position(const vehicle_params *p, int k, double *x_m, double *y_m)
{
	int front = k < 2;
	int right = (k == W_FR || k == W_RR);
	double half = 0.5 * (front ? p->track_front_m : p->track_rear_m);

	*x_m = front ? p->a_m : -p->b_m;
	*y_m = right ? half : -half;
}

void vehicle_loads(const vehicle_params *p, double ax_mps2, double ay_mps2,
                   double Fz_N[NWHEELS])
{
	double m = p->mass_kg, h = p->cg_height_m;
	double L = p->a_m + p->b_m;
	double front = (m * ABSIM_G * p->b_m - m * ax_mps2 * h) / (2.0 * L);
	double rear = (m * ABSIM_G * p->a_m + m * ax_mps2 * h) / (2.0 * L);

	Fz_N[W_FL] = Fz_N[W_FR] = front;
	Fz_N[W_RL] = Fz_N[W_RR] = rear;
	if (p->lat_load_transfer) {
		/* (4.3): ay > 0 (right turn) loads the left, outer wheels. */
		double dff = p->roll_share_front * m * ay_mps2 * h / p->track_front_m;
		double dfr = (1.0 - p->roll_share_front) * m * ay_mps2 * h / p->track_rear_m;
		Fz_N[W_FL] += dff;
		Fz_N[W_FR] -= dff;
		Fz_N[W_RL] += dfr;
		Fz_N[W_RR] -= dfr;
	}
	for (int k = 0; k < NWHEELS; k++)
		if (Fz_N[k] < p->Fz_min_N)
			Fz_N[k] = p->Fz_min_N;
}

double vehicle_heading_speed(const vehicle_params *p, int k, double vx,
                             double vy, double r, double delta_rad)
{
	double xk, yk;
	double d = k < 2 ? delta_rad : 0.0;

	vehicle_wheel_position(p, k, &xk, &yk);
	return (vx - r * yk) * cos(d) + (vy + r * xk) * sin(d);
}

/*
 * Tire forces and their sums for body velocities (vx, vy, r), with the slip
 * ratios either given (slip != NULL) or computed from omega, at loads Fz.
 * Fills everything in *o except the wheel derivatives and accelerations.
 */
/* The contact-point kinematics (3.1)-(3.5) of every wheel into o: what an
 * evaluation computes that the loads do not change. */
static void kinematics(const model_params *p, double delta, double vx, double vy,
                       double r, const double *slip, const double *omega,
                       vehicle_eval_out *o)
{
	const vehicle_params *v = &p->veh;
	double Veps = p->V_eps_mps;

	o->cos_delta = cos(delta);  /* fronts; the rears are not steered */
	o->sin_delta = sin(delta);
	for (int k = 0; k < NWHEELS; k++) {
		double xk, yk;
		double d = k < 2 ? delta : 0.0;
		double cd = k < 2 ? o->cos_delta : 1.0, sd = k < 2 ? o->sin_delta : 0.0;

		vehicle_wheel_position(v, k, &xk, &yk);
		o->u_mps[k] = vx - r * yk;
		o->v_mps[k] = vy + r * xk;
		o->V_mps[k] = o->u_mps[k] * cd + o->v_mps[k] * sd;
		o->alpha_rad[k] = -(atan2(o->v_mps[k], fmax(o->u_mps[k], Veps)) - d);
		if (slip) {
			o->slip[k] = slip[k];
		} else {
			double Vk = o->V_mps[k];
			o->slip[k] = clamp((Vk - v->rw_m * omega[k]) / fmax(Vk, Veps), -1.0, 1.0);
		}
	}
}

/* The tire forces at the loads Fz and their sums (1.4)-(1.7), from the
 * kinematics already in o. */
static void tire_sums(const model_params *p, double vx, const double Fz[NWHEELS],
                      vehicle_eval_out *o)
{
	const vehicle_params *v = &p->veh;

	o->FX_N = o->FY_N = o->MZ_Nm = 0.0;
	for (int k = 0; k < NWHEELS; k++) {
		double xk, yk;
		double cd = k < 2 ? o->cos_delta : 1.0, sd = k < 2 ? o->sin_delta : 0.0;

		vehicle_wheel_position(v, k, &xk, &yk);
		o->Fz_N[k] = Fz[k];

		tire_input ti = { Fz[k], o->alpha_rad[k], o->slip[k], vehicle_wheel_mu(p, k) };
		tire_output to;
		p->tire_model->forces(&p->tire, &ti, &to);
		o->FB_N[k] = to.FB_N;
		o->FL_N[k] = to.FL_N;

		double Fc = -to.FB_N, Fs = to.FL_N;
		o->Fx_N[k] = Fc * cd - Fs * sd;
		o->Fy_N[k] = Fc * sd + Fs * cd;
		o->FX_N += o->Fx_N[k];
		o->FY_N += o->Fy_N[k];
		o->MZ_Nm += xk * o->Fy_N[k] - yk * o->Fx_N[k];
	}
	if (v->c_rr != 0.0 || v->CdA_m2 != 0.0)
		o->FX_N -= v->c_rr * v->mass_kg * ABSIM_G
		         + 0.5 * v->rho_air_kgm3 * v->CdA_m2 * vx * fabs(vx);
}

static void forces(const model_params *p, double delta, double vx, double vy,
                   double r, const double *slip, const double *omega,
                   const double Fz[NWHEELS], vehicle_eval_out *o)
{
	kinematics(p, delta, vx, vy, r, slip, omega, o);
	tire_sums(p, vx, Fz, o);
}

double vehicle_wheel_mu(const model_params *p, int k)
{
	return p->mu_per_wheel ? p->mu_wheel[k] : p->mu_road;
}

void vehicle_wheel_forces_at(const model_params *p, double delta_rad,
                             const vehicle_eval_out *base, int k, double omega_radps,
                             double *Fx_N, double *Fy_N, double *FB_N)
{
	double d = k < 2 ? delta_rad : 0.0;
	double Vk = base->V_mps[k];
	double s = clamp((Vk - p->veh.rw_m * omega_radps) / fmax(Vk, p->V_eps_mps), -1.0, 1.0);
	tire_input ti = { base->Fz_N[k], base->alpha_rad[k], s, vehicle_wheel_mu(p, k) };
	tire_output to;

	p->tire_model->forces(&p->tire, &ti, &to);
	*Fx_N = -to.FB_N * cos(d) - to.FL_N * sin(d);
	*Fy_N = -to.FB_N * sin(d) + to.FL_N * cos(d);
	*FB_N = to.FB_N;
}

/* The evaluation at the loads of (ax, ay) from the kinematics in o. */
static void eval_loaded(const model_params *p, const vehicle_input *in,
                        const vehicle_motion *x, double ax, double ay, vehicle_eval_out *o)
{
	const vehicle_params *v = &p->veh;
	double Fz[NWHEELS];

	vehicle_loads(v, ax, ay, Fz);
	tire_sums(p, x->vx_mps, Fz, o);
	o->ax_mps2 = o->FX_N / v->mass_kg;
	o->ay_mps2 = o->FY_N / v->mass_kg;
	o->dvx = o->ax_mps2 + x->vy_mps * x->r_radps;
	o->dvy = o->ay_mps2 - x->vx_mps * x->r_radps;
	o->dr = o->MZ_Nm / v->Iz_kgm2;
	for (int k = 0; k < NWHEELS; k++) {
		double Tb = in->Tb_Nm[k];
		if (p->omega_eps_radps > 0.0)
			Tb *= clamp(x->omega_radps[k] / p->omega_eps_radps, -1.0, 1.0);
		o->Tb_eff_Nm[k] = Tb;
		o->domega[k] = (v->rw_m * o->FB_N[k] - Tb + in->Td_Nm[k]) / v->Iw_kgm2;
	}
}

static void eval_common(const model_params *p, const vehicle_input *in,
                        const vehicle_motion *x, const double *slip,
                        double ax, double ay, vehicle_eval_out *o)
{
	kinematics(p, in->delta_rad, x->vx_mps, x->vy_mps, x->r_radps, slip,
	           x->omega_radps, o);
	eval_loaded(p, in, x, ax, ay, o);
}

void vehicle_eval_reload(const model_params *p, const vehicle_input *in,
                         const vehicle_motion *x, double ax_mps2, double ay_mps2,
                         vehicle_eval_out *out)
{
	eval_loaded(p, in, x, ax_mps2, ay_mps2, out);
}

void vehicle_eval(const model_params *p, const vehicle_input *in,
                  const vehicle_motion *x, double ax_mps2, double ay_mps2,
                  vehicle_eval_out *out)
{
	eval_common(p, in, x, NULL, ax_mps2, ay_mps2, out);
}

/* Fixed point of (4.2): ax <- FX(Fz(ax))/m (and ay with lateral transfer). */
static int consistent(const model_params *p, const vehicle_input *in,
                      const vehicle_motion *x, const double *slip, double ax,
                      double ay, vehicle_eval_out *o)
{
	int it;

	kinematics(p, in->delta_rad, x->vx_mps, x->vy_mps, x->r_radps, slip,
	           x->omega_radps, o);
	for (it = 1; it <= 30; it++) {
		eval_loaded(p, in, x, ax, ay, o);
		double dax = o->ax_mps2 - ax;
		double day = p->veh.lat_load_transfer ? o->ay_mps2 - ay : 0.0;
		ax = o->ax_mps2;
		ay = o->ay_mps2;
		if (fabs(dax) < 1e-10 && fabs(day) < 1e-10)
			break;
	}
	/* The last evaluation used the previous iterate; with |change| below
	 * 1e-10 m/s^2 the loads differ by less than 1e-7 N. */
	return it > 30 ? 30 : it;
}

int vehicle_eval_consistent(const model_params *p, const vehicle_input *in,
                            const vehicle_motion *x, double ax0_mps2,
                            double ay0_mps2, vehicle_eval_out *out)
{
	return consistent(p, in, x, NULL, ax0_mps2, ay0_mps2, out);
}

int vehicle_eval_slip_consistent(const model_params *p, const vehicle_input *in,
                                 const vehicle_motion *x, const double slip[NWHEELS],
                                 double ax0_mps2, double ay0_mps2,
                                 vehicle_eval_out *out)
{
	return consistent(p, in, x, slip, ax0_mps2, ay0_mps2, out);
}

void vehicle_body_rates_frozen(const model_params *p, const vehicle_input *in,
                               const double xb[3], const double *slip,
                               const double *omega, const double Fz_N[NWHEELS],
                               double f[3])
{
	vehicle_eval_out o;
	const vehicle_params *v = &p->veh;

	forces(p, in->delta_rad, xb[0], xb[1], xb[2], slip, omega, Fz_N, &o);
	f[0] = o.FX_N / v->mass_kg + xb[1] * xb[2];
	f[1] = o.FY_N / v->mass_kg - xb[0] * xb[2];
	f[2] = o.MZ_Nm / v->Iz_kgm2;
}

void vehicle_body_jacobian_slip_frozen(const model_params *p, const vehicle_input *in,
                                       const double xb[3], const double slip[NWHEELS],
                                       const double Fz_N[NWHEELS], double J[9])
{
	const vehicle_params *v = &p->veh;
	const double ha = 1e-6;
	double vx = xb[0], vy = xb[1], r = xb[2];
	double cdf = cos(in->delta_rad), sdf = sin(in->delta_rad);
	double dFX[3] = { 0, 0, 0 }, dFY[3] = { 0, 0, 0 }, dMZ[3] = { 0, 0, 0 };

	for (int k = 0; k < NWHEELS; k++) {
		double xk, yk;
		double cd = k < 2 ? cdf : 1.0, sd = k < 2 ? sdf : 0.0;
		double d = k < 2 ? in->delta_rad : 0.0;

		vehicle_wheel_position(v, k, &xk, &yk);
		double u = vx - r * yk, w = vy + r * xk;
		double ue = fmax(u, p->V_eps_mps);
		double q = ue * ue + w * w;
		/* alpha = d - atan2(w, ue): partials in (u, w), then (vx, vy, r). */
		double da_du = u > p->V_eps_mps ? w / q : 0.0;
		double da_dw = -ue / q;
		double da[3] = { da_du, da_dw, -yk * da_du + xk * da_dw };
		double alpha = d - atan2(w, ue);
		tire_input tp = { Fz_N[k], alpha + ha, slip[k], vehicle_wheel_mu(p, k) };
		tire_input tm = { Fz_N[k], alpha - ha, slip[k], vehicle_wheel_mu(p, k) };
		tire_output op, om;
		p->tire_model->forces(&p->tire, &tp, &op);
		p->tire_model->forces(&p->tire, &tm, &om);
		/* Fx = -F_B cos d - F_L sin d, Fy = -F_B sin d + F_L cos d (1.4, 1.5, 5.1) */
		double dFB = (op.FB_N - om.FB_N) / (2 * ha), dFL = (op.FL_N - om.FL_N) / (2 * ha);
		double dFx = -dFB * cd - dFL * sd, dFy = -dFB * sd + dFL * cd;
		for (int j = 0; j < 3; j++) {
			dFX[j] += dFx * da[j];
			dFY[j] += dFy * da[j];
			dMZ[j] += (xk * dFy - yk * dFx) * da[j];
		}
	}
	if (v->CdA_m2 != 0.0)
		dFX[0] -= v->rho_air_kgm3 * v->CdA_m2 * fabs(vx);
	double m = v->mass_kg, Iz = v->Iz_kgm2;
	/* f = (FX/m + vy r, FY/m - vx r, MZ/Iz) */
	J[0] = dFX[0] / m;
	J[1] = dFX[1] / m + r;
	J[2] = dFX[2] / m + vy;
	J[3] = dFY[0] / m - r;
	J[4] = dFY[1] / m;
	J[5] = dFY[2] / m - vx;
	J[6] = dMZ[0] / Iz;
	J[7] = dMZ[1] / Iz;
	J[8] = dMZ[2] / Iz;
}

/* mu_x(s) = F_B(s)/Fz at the given slip angle and load (2.4). */
static double mu_x(const model_params *p, double s, double Fz, double alpha)
{
	tire_input ti = { Fz, alpha, s, p->mu_road };
	tire_output to;

	p->tire_model->forces(&p->tire, &ti, &to);
	return to.FB_N / Fz;
}

double vehicle_slip_update(const model_params *p, double s0, double Fz_N,
                           double alpha_rad, double Tb_Nm, double Td_Nm,
                           double V_mps, double dVdt, double dt_s)
{
	const vehicle_params *v = &p->veh;
	const double ds = 1e-4;
	double V = fmax(V_mps, p->V_eps_mps);
	double rw = v->rw_m, Iw = v->Iw_kgm2;
	double m0 = mu_x(p, s0, Fz_N, alpha_rad);
	double dmu;

	/* Central difference, one-sided at the ends of [-1, 1]. */
	if (s0 + ds > 1.0)
		dmu = (m0 - mu_x(p, s0 - ds, Fz_N, alpha_rad)) / ds;
	else if (s0 - ds < -1.0)
		dmu = (mu_x(p, s0 + ds, Fz_N, alpha_rad) - m0) / ds;
	else
		dmu = (mu_x(p, s0 + ds, Fz_N, alpha_rad) - mu_x(p, s0 - ds, Fz_N, alpha_rad))
		      / (2.0 * ds);

	double lambda = rw * rw * Fz_N * dmu / (Iw * V) + dVdt / V;
	double c = rw * (Tb_Nm - Td_Nm - rw * Fz_N * m0) / (Iw * V) + (1.0 - s0) * dVdt / V;
	double s;

	if (fabs(lambda * dt_s) > 1e-9)
		s = s0 + (c / lambda) * (1.0 - exp(-lambda * dt_s));
	else
		s = s0 + c * dt_s;
	return clamp(s, -1.0, 1.0);
}

double vehicle_kinetic_energy(const vehicle_params *p, const vehicle_motion *x)
{
	double e = 0.5 * p->mass_kg * (x->vx_mps * x->vx_mps + x->vy_mps * x->vy_mps)
	         + 0.5 * p->Iz_kgm2 * x->r_radps * x->r_radps;

	for (int k = 0; k < NWHEELS; k++)
		e += 0.5 * p->Iw_kgm2 * x->omega_radps[k] * x->omega_radps[k];
	return e;
}

void vehicle_position_rates(double vx, double vy, double r, double psi,
                            double *dX, double *dY, double *dpsi)
{
	*dX = vx * cos(psi) - vy * sin(psi);
	*dY = vx * sin(psi) + vy * cos(psi);
	*dpsi = r;
}
