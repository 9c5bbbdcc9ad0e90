/*
 * dae.c - SUNDIALS IDA 6.4 adapter (see dae.h).  Version differences from
 * SUNDIALS 7 stay here: SUNContext_Create(NULL, ...), realtype,
 * IDASetErrHandlerFn.  Every IDA call is checked; objects are freed in
 * reverse order of creation.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

/* Steps IDA may take within one dae_solve call before IDA_TOO_MUCH_WORK;
 * sim calls dae_solve at least every output or ABS tick, so this bounds
 * the work between two ticks, not the run. */
#define DAE_MAX_STEPS 20000

#include "dae.h"

/* A warm restart starts from this fraction of the last accepted step. */
#define HSTART_FRAC 0.25

struct dae {
	int n, nroots;
	SUNContext ctx;
	void *mem;
	N_Vector y, yp, id, atol;
	SUNMatrix A;
	SUNLinearSolver LS;
	dae_res_fn res;
	dae_root_fn root;
	dae_jac_fn jac;
	void *user;
	int initialised;
	double h_hint;          /* dae_set_last_step: the next warm restart's
	                         * last step, instead of IDA's (0: none)       */
	long restarts, ic_calls;
	/* Counters of earlier IDA lives are kept across IDAReInit, which resets
	 * IDA's own. */
	long base_steps, base_res, base_jac, base_nni, base_netf, base_ncfn;
	char ida_msg[256];
	char err[320];
};

static int res_tramp(realtype t, N_Vector y, N_Vector yp, N_Vector r, void *user)
{
	dae *d = user;

	return d->res(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
	              N_VGetArrayPointer(r), d->user);
}

static int root_tramp(realtype t, N_Vector y, N_Vector yp, realtype *g, void *user)
{
	dae *d = user;

	return d->root(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yp), g, d->user);
}

static int check(dae *d, int flag, const char *call);

static int jac_tramp(realtype t, realtype cj, N_Vector y, N_Vector yp, N_Vector r,
                     SUNMatrix J, void *user, N_Vector t1, N_Vector t2, N_Vector t3)
{
	dae *d = user;
	(void)t1;
	(void)t2;
	(void)t3;
	double *Jd = SUNDenseMatrix_Data(J);

	memset(Jd, 0, (size_t)d->n * (size_t)d->n * sizeof(double));
	return d->jac(t, cj, N_VGetArrayPointer(y), N_VGetArrayPointer(yp),
	              N_VGetArrayPointer(r), Jd, d->user);
}

int dae_set_jacobian(dae *d, dae_jac_fn jac)
{
	d->jac = jac;
	return check(d, IDASetJacFn(d->mem, jac ? jac_tramp : NULL), "IDASetJacFn");
}

static void err_handler(int code, const char *module, const char *function,
                        char *msg, void *user)
{
	dae *d = user;

	(void)code;
	snprintf(d->ida_msg, sizeof d->ida_msg, "%s/%s: %s", module, function, msg);
}

static void set_err(dae *d, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(d->err, sizeof d->err, fmt, ap);
	va_end(ap);
}

/* IDAGetReturnFlagName returns a string the caller must free. */
static void flag_name(int flag, char *buf, size_t len)
{
	char *n = IDAGetReturnFlagName(flag);

	snprintf(buf, len, "%s", n ? n : "IDA_UNKNOWN_FLAG");
	free(n);
}

static int check(dae *d, int flag, const char *call)
{
	char name[64];

	if (flag >= 0)
		return 0;
	flag_name(flag, name, sizeof name);
	set_err(d, "%s failed: %s%s%s", call, name, d->ida_msg[0] ? " - " : "", d->ida_msg);
	return -1;
}

dae *dae_new(int n, dae_res_fn res, void *user, int nroots, dae_root_fn root,
             const int *rootdir, double rtol, const double *atol, double max_step,
             char *err, size_t errlen)
{
	dae *d = calloc(1, sizeof *d);
	int ok = 1;

	if (!d) {
		snprintf(err, errlen, "out of memory");
		return NULL;
	}
	d->n = n;
	d->nroots = nroots;
	d->res = res;
	d->root = root;
	d->user = user;
	if (SUNContext_Create(NULL, &d->ctx) != 0) {
		snprintf(err, errlen, "SUNContext_Create failed");
		free(d);
		return NULL;
	}
	d->y = N_VNew_Serial(n, d->ctx);
	d->yp = N_VNew_Serial(n, d->ctx);
	d->id = N_VNew_Serial(n, d->ctx);
	d->atol = N_VNew_Serial(n, d->ctx);
	d->mem = IDACreate(d->ctx);
	if (!d->y || !d->yp || !d->id || !d->atol || !d->mem) {
		snprintf(err, errlen, "cannot create the IDA solver");
		dae_free(d);
		return NULL;
	}
	N_VConst(0.0, d->y);
	N_VConst(0.0, d->yp);
	N_VConst(1.0, d->id);
	memcpy(N_VGetArrayPointer(d->atol), atol, (size_t)n * sizeof(double));
	ok = ok && !check(d, IDASetErrHandlerFn(d->mem, err_handler, d), "IDASetErrHandlerFn");
	ok = ok && !check(d, IDAInit(d->mem, res_tramp, 0.0, d->y, d->yp), "IDAInit");
	ok = ok && !check(d, IDASetUserData(d->mem, d), "IDASetUserData");
	ok = ok && !check(d, IDASVtolerances(d->mem, rtol, d->atol), "IDASVtolerances");
	if (ok) {
		d->A = SUNDenseMatrix(n, n, d->ctx);
		d->LS = d->A ? SUNLinSol_Dense(d->y, d->A, d->ctx) : NULL;
		if (!d->A || !d->LS) {
			set_err(d, "cannot create the dense linear solver");
			ok = 0;
		}
	}
	ok = ok && !check(d, IDASetLinearSolver(d->mem, d->LS, d->A), "IDASetLinearSolver");
	ok = ok && !check(d, IDASetMaxNumSteps(d->mem, DAE_MAX_STEPS), "IDASetMaxNumSteps");
	if (ok && max_step > 0)
		ok = !check(d, IDASetMaxStep(d->mem, max_step), "IDASetMaxStep");
	if (ok && nroots > 0) {
		ok = !check(d, IDARootInit(d->mem, nroots, root_tramp), "IDARootInit");
		if (ok && rootdir) {
			/* IDA wants a non-const array of every root's direction. */
			int *dir = malloc((size_t)nroots * sizeof *dir);
			if (!dir) {
				set_err(d, "out of memory");
				ok = 0;
			} else {
				memcpy(dir, rootdir, (size_t)nroots * sizeof *dir);
				ok = !check(d, IDASetRootDirection(d->mem, dir), "IDASetRootDirection");
				free(dir);
			}
		}
	}
	if (!ok) {
		snprintf(err, errlen, "%s", d->err);
		dae_free(d);
		return NULL;
	}
	return d;
}

void dae_free(dae *d)
{
	if (!d)
		return;
	if (d->mem)
		IDAFree(&d->mem);
	if (d->LS)
		SUNLinSolFree(d->LS);
	if (d->A)
		SUNMatDestroy(d->A);
	if (d->atol)
		N_VDestroy(d->atol);
	if (d->id)
		N_VDestroy(d->id);
	if (d->yp)
		N_VDestroy(d->yp);
	if (d->y)
		N_VDestroy(d->y);
	if (d->ctx)
		SUNContext_Free(&d->ctx);
	free(d);
}

/* IDA's counters of its current life (since the last IDAReInit). */
static void life_counters(const dae *d, long c[6])
{
	long v;

	for (int i = 0; i < 6; i++)
		c[i] = 0;
	if (IDAGetNumSteps(d->mem, &v) == IDA_SUCCESS)
		c[0] = v;
	if (IDAGetNumResEvals(d->mem, &v) == IDA_SUCCESS)
		c[1] = v;
	if (IDAGetNumJacEvals(d->mem, &v) == IDA_SUCCESS)
		c[2] = v;
	if (IDAGetNumNonlinSolvIters(d->mem, &v) == IDA_SUCCESS)
		c[3] = v;
	if (IDAGetNumErrTestFails(d->mem, &v) == IDA_SUCCESS)
		c[4] = v;
	if (IDAGetNumNonlinSolvConvFails(d->mem, &v) == IDA_SUCCESS)
		c[5] = v;
}

static void fold_counters(dae *d)
{
	long c[6];

	life_counters(d, c);
	d->base_steps += c[0];
	d->base_res += c[1];
	d->base_jac += c[2];
	d->base_nni += c[3];
	d->base_netf += c[4];
	d->base_ncfn += c[5];
}

int dae_restart(dae *d, double t0, double *y0, double *yp0, const double *id,
                int calc_ic, int warm, double t_next)
{
	size_t bytes = (size_t)d->n * sizeof(double);

	d->ida_msg[0] = 0;
	memcpy(N_VGetArrayPointer(d->y), y0, bytes);
	memcpy(N_VGetArrayPointer(d->yp), yp0, bytes);
	memcpy(N_VGetArrayPointer(d->id), id, bytes);
	/* A restart begins at order 1.  A warm restart starts from a fraction
	 * of the last accepted step (instead of IDA's own estimate), which saves
	 * the doubling steps and Jacobians of a cold start when the dynamics do
	 * not change character, as at an ABS valve change.  At an input corner
	 * (brake onset, steer ramp end) the step before may be far too long:
	 * there IDA picks the first step itself. */
	realtype hlast = 0.0;
	if (d->h_hint > 0.0)
		hlast = d->h_hint;
	else if (d->initialised && IDAGetLastStep(d->mem, &hlast) != IDA_SUCCESS)
		hlast = 0.0;
	d->h_hint = 0.0;
	fold_counters(d);
	if (check(d, IDAReInit(d->mem, t0, d->y, d->yp), "IDAReInit"))
		return -1;
	if (check(d, IDASetInitStep(d->mem, warm && d->initialised ? HSTART_FRAC * hlast : 0.0),
	          "IDASetInitStep"))
		return -1;
	if (check(d, IDASetId(d->mem, d->id), "IDASetId"))
		return -1;
	d->restarts++;
	if (calc_ic) {
		d->ic_calls++;
		if (check(d, IDACalcIC(d->mem, IDA_YA_YDP_INIT, t_next), "IDACalcIC"))
			return -1;
		if (check(d, IDAGetConsistentIC(d->mem, d->y, d->yp), "IDAGetConsistentIC"))
			return -1;
		memcpy(y0, N_VGetArrayPointer(d->y), bytes);
		memcpy(yp0, N_VGetArrayPointer(d->yp), bytes);
	}
	d->initialised = 1;
	return 0;
}

int dae_solve(dae *d, double tout, double tstop, double *t, double *y, double *yp,
              int *roots)
{
	realtype tret = *t;
	size_t bytes = (size_t)d->n * sizeof(double);

	d->ida_msg[0] = 0;
	/* SUNDIALS 6.4 has no IDAClearStopTime: set it before every solve. */
	if (check(d, IDASetStopTime(d->mem, tstop), "IDASetStopTime"))
		return DAE_FAIL;
	int flag = IDASolve(d->mem, tout, &tret, d->y, d->yp, IDA_NORMAL);
	*t = tret;
	memcpy(y, N_VGetArrayPointer(d->y), bytes);
	memcpy(yp, N_VGetArrayPointer(d->yp), bytes);
	if (flag == IDA_ROOT_RETURN) {
		if (roots && check(d, IDAGetRootInfo(d->mem, roots), "IDAGetRootInfo"))
			return DAE_FAIL;
		return DAE_ROOT;
	}
	if (flag == IDA_SUCCESS || flag == IDA_TSTOP_RETURN)
		return DAE_TSTOP;
	char name[64];
	flag_name(flag, name, sizeof name);
	set_err(d, "IDASolve failed at t = %.6f s: %s%s%s", (double)tret, name,
	        d->ida_msg[0] ? " - " : "", d->ida_msg);
	return DAE_FAIL;
}

int dae_set_jacobian_reuse(dae *d, double dcj)
{
	return check(d, IDASetDeltaCjLSetup(d->mem, dcj), "IDASetDeltaCjLSetup");
}

double dae_last_step(const dae *d)
{
	realtype h = 0.0;

	if (d->h_hint > 0.0)
		return d->h_hint;
	if (!d->initialised || IDAGetLastStep(d->mem, &h) != IDA_SUCCESS)
		return 0.0;
	return (double)h;
}

void dae_set_last_step(dae *d, double h)
{
	d->h_hint = h > 0.0 && isfinite(h) ? h : 0.0;
}

void dae_set_stats(dae *d, const dae_stats *st)
{
	long c[6];

	/* dae_get_stats adds the current life's counters to the bases. */
	life_counters(d, c);
	d->base_steps = st->steps - c[0];
	d->base_res = st->residual_evals - c[1];
	d->base_jac = st->jacobian_evals - c[2];
	d->base_nni = st->newton_iters - c[3];
	d->base_netf = st->err_test_fails - c[4];
	d->base_ncfn = st->conv_fails - c[5];
	d->restarts = st->restarts;
	d->ic_calls = st->ic_calls;
}

const char *dae_error(const dae *d)
{
	return d->err;
}

void dae_get_stats(const dae *d, dae_stats *out)
{
	long c[6];

	life_counters(d, c);
	out->steps = d->base_steps + c[0];
	out->residual_evals = d->base_res + c[1];
	out->jacobian_evals = d->base_jac + c[2];
	out->newton_iters = d->base_nni + c[3];
	out->err_test_fails = d->base_netf + c[4];
	out->conv_fails = d->base_ncfn + c[5];
	out->restarts = d->restarts;
	out->ic_calls = d->ic_calls;
}
