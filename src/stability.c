/*
 * stability.c - instantaneous stability of the body (doc/model.md section 9).
 *
 *   (9.1)  J[:, j] = (f(x_b + h_j e_j) - f(x_b - h_j e_j)) / (2 h_j),
 *          x_b = (vx, vy, r), h = (1e-4 m/s, 1e-4 m/s, 1e-5 rad/s), with the
 *          slips (or wheel speeds), steer, torques and loads frozen; with
 *          the slips frozen the same matrix is formed by the chain rule
 *          through the slip angles (vehicle_body_jacobian_slip_frozen),
 *          which 9.1 allows when it agrees to 1e-4 of max|J|;
 *   (9.2)  zeta_k = -Re(lambda_k)/|lambda_k|;
 *   (9.3)  the lateral-yaw pair: the complex pair, or else the two real
 *          roots left after dropping the one whose right eigenvector has the
 *          largest |e_vx|/||e||; zeta_pair = -(p+q)/(2 sqrt(pq)) for two
 *          real roots (-1 when pq <= 0); spin = max Re(pair) > -sigma_spin.
 *
 * The only file that includes <lapacke.h>.
 */
#include <math.h>
#include <string.h>
#include <lapacke.h>

#include "stability.h"

static const double jac_step[3] = { 1e-4, 1e-4, 1e-5 };

static double zeta_of(double re, double im)
{
	double mag = hypot(re, im);

	return mag < 1e-12 ? NAN : -re / mag;
}

static void set_nan(stability_result *o)
{
	for (int i = 0; i < 3; i++)
		o->re[i] = o->im[i] = o->zeta[i] = NAN;
	o->zeta_min = o->zeta_pair = o->pair_re_max = o->max_re = NAN;
	o->pair[0] = 1;
	o->pair[1] = 2;
	o->spin = 0;
	o->complex_pair = 0;
}

int stability_eigen(const double J[9], double sigma_spin, stability_result *o)
{
	double A[9], wr[3], wi[3], vr[9];
	int idx[3] = { 0, 1, 2 };

	memcpy(o->J, J, sizeof o->J);
	/* Column-major copy for LAPACK. */
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			A[j * 3 + i] = J[i * 3 + j];
	for (int i = 0; i < 9; i++)
		if (!isfinite(A[i])) {
			set_nan(o);
			return -100;
		}
	/* The _work form with a fixed workspace: LAPACKE_dgeev would query the
	 * size and allocate it at every call.  dgeev needs LWORK >= 4 N for
	 * JOBVR = 'V'; 64 covers its blocked optimum for N = 3. */
	double work[64];
	lapack_int info = LAPACKE_dgeev_work(LAPACK_COL_MAJOR, 'N', 'V', 3, A, 3, wr, wi,
	                                     NULL, 1, vr, 3, work, 64);
	if (info != 0) {
		set_nan(o);
		return (int)info;
	}

	/* Share of vx in each eigenvector (9.3).  For a complex pair the
	 * columns j, j+1 hold the real and imaginary parts. */
	double share[3];
	for (int j = 0; j < 3; j++) {
		double n2 = 0.0, ex2 = 0.0;
		if (wi[j] != 0.0) {
			int c = wi[j] > 0 ? j : j - 1;
			for (int i = 0; i < 3; i++) {
				double a = vr[c * 3 + i], b = vr[(c + 1) * 3 + i];
				n2 += a * a + b * b;
			}
			ex2 = vr[c * 3] * vr[c * 3] + vr[(c + 1) * 3] * vr[(c + 1) * 3];
		} else {
			for (int i = 0; i < 3; i++)
				n2 += vr[j * 3 + i] * vr[j * 3 + i];
			ex2 = vr[j * 3] * vr[j * 3];
		}
		share[j] = n2 > 0 ? sqrt(ex2 / n2) : 0.0;
	}

	/* Sort by real part, descending; a pair keeps +Im first. */
	for (int a = 0; a < 3; a++)
		for (int b = a + 1; b < 3; b++) {
			int ia = idx[a], ib = idx[b];
			int swap = wr[ib] > wr[ia] ||
			           (wr[ib] == wr[ia] && wi[ib] > wi[ia]);
			if (swap) {
				idx[a] = ib;
				idx[b] = ia;
			}
		}
	for (int i = 0; i < 3; i++) {
		o->re[i] = wr[idx[i]];
		o->im[i] = wi[idx[i]];
		o->zeta[i] = zeta_of(o->re[i], o->im[i]);
	}
	o->max_re = o->re[0];
	o->zeta_min = NAN;
	for (int i = 0; i < 3; i++)
		if (!isnan(o->zeta[i]) && (isnan(o->zeta_min) || o->zeta[i] < o->zeta_min))
			o->zeta_min = o->zeta[i];

	/* The lateral-yaw pair (9.3). */
	int pc = -1;
	for (int i = 0; i < 3; i++)
		if (fabs(o->im[i]) > 1e-9) {
			pc = i;
			break;
		}
	if (pc >= 0) {
		o->complex_pair = 1;
		o->pair[0] = pc;
		o->pair[1] = pc + 1;
		o->zeta_pair = o->zeta[pc];
		o->pair_re_max = o->re[pc];
	} else {
		int drop = 0;
		o->complex_pair = 0;
		for (int i = 1; i < 3; i++)
			if (share[idx[i]] > share[idx[drop]])
				drop = i;
		int n = 0;
		for (int i = 0; i < 3; i++)
			if (i != drop)
				o->pair[n++] = i;
		double p = o->re[o->pair[0]], q = o->re[o->pair[1]];
		if (p * q <= 0.0)
			o->zeta_pair = -1.0;
		else
			o->zeta_pair = -(p + q) / (2.0 * sqrt(p * q));
		o->pair_re_max = fmax(p, q);
	}
	/* p q <= 0 puts a root at or right of zero, so it sets spin too. */
	o->spin = o->pair_re_max > -sigma_spin;
	return 0;
}

void stability_jacobian_cd(const model_params *p, const vehicle_input *in,
                           const vehicle_motion *x, const double Fz_N[4],
                           const double slip[4], jac_freeze freeze, double J[9])
{
	double xb[3] = { x->vx_mps, x->vy_mps, x->r_radps };
	const double *s = freeze == JAC_FREEZE_SLIP ? slip : NULL;

	for (int j = 0; j < 3; j++) {
		double xp[3], xm[3], fp[3], fm[3];
		memcpy(xp, xb, sizeof xp);
		memcpy(xm, xb, sizeof xm);
		xp[j] += jac_step[j];
		xm[j] -= jac_step[j];
		vehicle_body_rates_frozen(p, in, xp, s, x->omega_radps, Fz_N, fp);
		vehicle_body_rates_frozen(p, in, xm, s, x->omega_radps, Fz_N, fm);
		for (int i = 0; i < 3; i++)
			J[i * 3 + j] = (fp[i] - fm[i]) / (2.0 * jac_step[j]);
	}
}

int stability_analyze(const model_params *p, const vehicle_input *in,
                      const vehicle_motion *x, const double Fz_N[4],
                      const double slip[4], jac_freeze freeze, double sigma_spin,
                      stability_result *out)
{
	double J[9];

	if (freeze == JAC_FREEZE_SLIP) {
		/* The chain-rule form: a third of the tire evaluations of (9.1),
		 * and the same matrix to 1e-4 of max|J| (tests/test_stability.c). */
		double xb[3] = { x->vx_mps, x->vy_mps, x->r_radps };
		vehicle_body_jacobian_slip_frozen(p, in, xb, slip, Fz_N, J);
	} else {
		stability_jacobian_cd(p, in, x, Fz_N, slip, freeze, J);
	}
	return stability_eigen(J, sigma_spin, out);
}
