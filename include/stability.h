/*
 * stability.h - instantaneous stability of the body (doc/model.md section 9):
 * the 3x3 Jacobian of (dvx, dvy, dr) by central differences with slips (or
 * wheel speeds) and loads frozen, eigenvalues by LAPACKE_dgeev, damping
 * ratios, and the lateral-yaw pair with its spin flag.
 */
#ifndef ABSIM_STABILITY_H
#define ABSIM_STABILITY_H

#include "params.h"
#include "vehicle.h"

typedef struct {
	double J[9];            /* row-major: J[3*i + j] = d f_i / d x_j        */
	double re[3], im[3];    /* eigenvalues, sorted by real part descending;
	                           a pair with the positive imaginary part first */
	double zeta[3];         /* -Re/|lambda| (NaN when |lambda| < 1e-12)     */
	double zeta_min;        /* smallest non-NaN zeta                        */
	double zeta_pair;       /* lateral-yaw pair damping (9.3)               */
	double pair_re_max;     /* largest real part of the pair                */
	int pair[2];            /* indices of the pair in re/im                 */
	int spin;               /* spin flag (9.3)                              */
	int complex_pair;       /* 1 if the pair is complex                     */
	double max_re;          /* largest real part of all three               */
} stability_result;

/* Analyse the body at motion x with inputs in, loads Fz and slips frozen
 * (freeze = JAC_FREEZE_SLIP: slip[] used; JAC_FREEZE_OMEGA: x->omega used).
 * sigma_spin is the spin margin (1/s).  Returns 0; the LAPACKE info
 * (nonzero) when dgeev failed; or -100 when the Jacobian is not finite
 * (dgeev is then not called).  On failure *out holds NaN eigenvalues. */
int stability_analyze(const model_params *p, const vehicle_input *in,
                      const vehicle_motion *x, const double Fz_N[4],
                      const double slip[4], jac_freeze freeze, double sigma_spin,
                      stability_result *out);

/* The Jacobian by the central differences of doc/model.md (9.1), row-major.
 * stability_analyze uses it with jac_freeze = omega; with slips frozen it
 * uses the chain-rule form of vehicle.h, checked against this one. */
void stability_jacobian_cd(const model_params *p, const vehicle_input *in,
                           const vehicle_motion *x, const double Fz_N[4],
                           const double slip[4], jac_freeze freeze, double J[9]);

/* Eigenvalues and pair analysis of a given 3x3 row-major matrix. */
int stability_eigen(const double J[9], double sigma_spin, stability_result *out);

#endif
