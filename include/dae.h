/*
 * dae.h - the SUNDIALS IDA adapter (the only module that includes IDA).
 *
 * A semi-explicit index-1 DAE F(t, y, y') = 0 of dimension n, with
 * differential (id 1) and algebraic (id 0) components, dense direct linear
 * solver, scalar rtol and per-component atol, and optional root functions.
 *
 * Call order: dae_new, dae_restart (at t0 and after every discontinuity),
 * dae_solve repeatedly, dae_free.  dae_restart may change the id vector.
 * Contract of dae_solve: it integrates toward tout and never past tstop;
 * it returns DAE_TSTOP at tout (or tstop), DAE_ROOT at a root (roots[] says which),
 * or DAE_FAIL; t, y and yp hold the point reached (the last good point on
 * failure) and dae_error() the IDA flag name and the time.
 */
#ifndef ABSIM_DAE_H
#define ABSIM_DAE_H

#include <stddef.h>

typedef struct dae dae;

/* Residual: return 0, > 0 for a recoverable failure (IDA retries with a
 * smaller step), < 0 to stop. */
typedef int (*dae_res_fn)(double t, const double *y, const double *yp, double *res,
                          void *user);
/* Root functions g[0..nroots-1]; same return convention. */
typedef int (*dae_root_fn)(double t, const double *y, const double *yp, double *g,
                           void *user);

/* Optional Jacobian J = dF/dy + cj dF/dy' into J (column-major, n x n,
 * zeroed on entry); r is F(t, y, y').  Same return convention. */
typedef int (*dae_jac_fn)(double t, double cj, const double *y, const double *yp,
                          const double *r, double *J, void *user);

enum { DAE_TSTOP = 0, DAE_ROOT = 1, DAE_FAIL = -1 };

typedef struct {
	long steps, residual_evals, jacobian_evals, restarts, ic_calls;
	long newton_iters, err_test_fails, conv_fails;
} dae_stats;

/* rootdir[i]: -1 only decreasing crossings, +1 increasing, 0 both. */
dae *dae_new(int n, dae_res_fn res, void *user, int nroots, dae_root_fn root,
             const int *rootdir, double rtol, const double *atol, double max_step,
             char *err, size_t errlen);
void dae_free(dae *d);
/* How far the step coefficient cj may drift before the Jacobian is formed
 * again (IDASetDeltaCjLSetup; IDA's default 0.25).  Returns 0/-1. */
int dae_set_jacobian_reuse(dae *d, double dcj);

/* Use jac instead of IDA's difference-quotient Jacobian.  Returns 0/-1. */
int dae_set_jacobian(dae *d, dae_jac_fn jac);

/* (Re)start at t0 from y0, yp0 with the given id vector.  If calc_ic, the
 * algebraic components and the derivatives of the differential ones are made
 * consistent by IDACalcIC (IDA_YA_YDP_INIT) with t_next as the direction;
 * y0/yp0 are updated.  warm: start from a fraction of the last step (for
 * restarts where the dynamics keep their time scale).  Returns 0 or -1. */
int dae_restart(dae *d, double t0, double *y0, double *yp0, const double *id,
                int calc_ic, int warm, double t_next);

/* Advance toward tout without passing tstop (>= tout).  With tstop > tout
 * IDA may step past tout and y, yp are interpolated there (dense output);
 * with tstop == tout it stops exactly at tout. */
int dae_solve(dae *d, double tout, double tstop, double *t, double *y, double *yp,
              int *roots);

/* The last accepted step (0 before the first); a snapshot keeps it
 * (sim.h), and dae_set_last_step(d, h) makes the next warm restart start
 * from h as if it had been the last step (once; 0 clears it). */
double dae_last_step(const dae *d);
void dae_set_last_step(dae *d, double h);
/* Set the counters dae_get_stats reports to st (a restored snapshot's);
 * later work adds to them. */
void dae_set_stats(dae *d, const dae_stats *st);

const char *dae_error(const dae *d);
void dae_get_stats(const dae *d, dae_stats *out);

#endif
