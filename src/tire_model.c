/*
 * tire_model.c - the tire-model table (tire.h): one row a model, each in a
 * file of its own (tire_sti.c), and what the table gives every row: the
 * lookups and the peak searches, which call only the row's forces.
 * Adding a model is its file and one line of tire_models below; tire.model's
 * values (preset_keys.c), its man-page list and the completion follow.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "tire.h"

/* The rows: each defined in its model's file (tire.h declares the STI
 * model's, which the tests also call); a new model declares its row here. */

/* In tire.model order; the first is the default. */
static const tire_model *const tire_models[] = {
	&tire_model_sti,
};

#define TIRE_MODEL_COUNT ((int)(sizeof tire_models / sizeof tire_models[0]))

int tire_model_count(void)
{
	return TIRE_MODEL_COUNT;
}

const tire_model *tire_model_at(int i)
{
	if (i < 0 || i >= TIRE_MODEL_COUNT)
		return NULL;
	return tire_models[i];
}

const tire_model *tire_model_find(const char *name)
{
	if (name == NULL)
		return NULL;
	for (int i = 0; i < TIRE_MODEL_COUNT; i++)
		if (strcmp(name, tire_models[i]->name) == 0)
			return tire_models[i];
	return NULL;
}

/* --- Peaks (5.6): a grid scan, then a golden-section refinement -------- */

typedef double (*tire_coeff_fn)(const tire_model *m, const tire_params *p,
                                double Fz_N, double mu_road, double x);

/* F_B/Fz at alpha = 0, slip x. */
static double coeff_brake(const tire_model *m, const tire_params *p, double Fz_N,
                          double mu_road, double x)
{
	tire_input in = { .Fz_N = Fz_N, .alpha_rad = 0.0, .slip = x, .mu_road = mu_road };
	tire_output out;
	m->forces(p, &in, &out);
	return out.FB_N / Fz_N;
}

/* |F_L|/Fz at s = 0, slip angle x. */
static double coeff_lateral(const tire_model *m, const tire_params *p, double Fz_N,
                            double mu_road, double x)
{
	tire_input in = { .Fz_N = Fz_N, .alpha_rad = x, .slip = 0.0, .mu_road = mu_road };
	tire_output out;
	m->forces(p, &in, &out);
	return fabs(out.FL_N) / Fz_N;
}

/*
 * Maximum of fn over x = 0, step, ..., n step, then golden-section search in
 * the two grid cells around the best grid point.  The result is never below
 * the best grid value.  *x_best gets the argument.
 *
 * The grid is scanned coarse first (every COARSE-th point), then fine
 * within a coarse cell of the coarse maximum: the same best point as the
 * full scan wherever fn rises to one peak and falls after it (a tire's
 * force against slip or slip angle), at a sixth of the evaluations.
 */
#define COARSE 10

static double peak_search(tire_coeff_fn fn, const tire_model *m, const tire_params *p,
                          double Fz_N, double mu_road, double step, int n,
                          double *x_best)
{
	int ibest = 0;
	double best = fn(m, p, Fz_N, mu_road, 0.0);
	for (int i = COARSE; i <= n; i += COARSE) {
		double v = fn(m, p, Fz_N, mu_road, i * step);
		if (v > best) {
			best = v;
			ibest = i;
		}
	}
	int from = ibest > COARSE ? ibest - COARSE + 1 : 1;
	int to = ibest + COARSE - 1 < n ? ibest + COARSE - 1 : n;
	for (int i = from; i <= to; i++) {
		if (i % COARSE == 0)
			continue;
		double v = fn(m, p, Fz_N, mu_road, i * step);
		if (v > best || (v == best && i < ibest)) {
			best = v;
			ibest = i;
		}
	}
	double xb = ibest * step;
	double lo = ibest > 0 ? (ibest - 1) * step : 0.0;
	double hi = ibest < n ? (ibest + 1) * step : n * step;
	const double g = 0.5 * (sqrt(5.0) - 1.0);
	double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
	double f1 = fn(m, p, Fz_N, mu_road, x1), f2 = fn(m, p, Fz_N, mu_road, x2);
	while (hi - lo > 1e-10) {
		if (f1 > f2) {
			hi = x2;
			x2 = x1;
			f2 = f1;
			x1 = hi - g * (hi - lo);
			f1 = fn(m, p, Fz_N, mu_road, x1);
		} else {
			lo = x1;
			x1 = x2;
			f1 = f2;
			x2 = lo + g * (hi - lo);
			f2 = fn(m, p, Fz_N, mu_road, x2);
		}
	}
	double xm = 0.5 * (lo + hi);
	double fm = fn(m, p, Fz_N, mu_road, xm);
	if (fm > best) {
		best = fm;
		xb = xm;
	}
	*x_best = xb;
	return best;
}

double tire_model_peak_brake(const tire_model *m, const tire_params *p, double Fz_N,
                             double mu_road, double *s_peak)
{
	double s = 0.0, c = 0.0;
	if (Fz_N > 0.0)
		c = peak_search(coeff_brake, m, p, Fz_N, mu_road, 0.001, 1000, &s);
	if (s_peak != NULL)
		*s_peak = s;
	return c;
}

double tire_model_peak_lateral(const tire_model *m, const tire_params *p, double Fz_N,
                               double mu_road)
{
	double a = 0.0;
	if (Fz_N <= 0.0)
		return 0.0;
	return peak_search(coeff_lateral, m, p, Fz_N, mu_road, 0.001, 1400, &a);
}
