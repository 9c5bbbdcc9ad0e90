/*
 * bench.c - speed of the thesis presets (make bench).  Not a test: it prints
 * figures.  For each preset: runs it REPS times through the stepping API,
 * as absim run does (samples built at every output step), and reports the
 * wall time per simulated second, the real-time factor, the solver work and
 * the peak resident memory of the process.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "preset.h"
#include "sim.h"

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int bench_one(const char *name, const char *extra, int reps)
{
	char path[512], err[1024];
	absim_params p;

	snprintf(path, sizeof path, "presets/%s.ini", name);
	if (preset_load(path, &p, err, sizeof err) != 0 ||
	    (extra && preset_apply_set(&p, extra, err, sizeof err) != 0)) {
		fprintf(stderr, "bench: %s\n", err);
		return -1;
	}
	double best_total = INFINITY, best_run = INFINITY, sum_total = 0, tsim = 0;
	sim_stats st = { 0 };
	for (int i = 0; i < reps; i++) {
		double t0 = now_s();
		sim *s = sim_new(&p, err, sizeof err);
		if (!s) {
			fprintf(stderr, "bench: %s: %s\n", name, err);
			return -1;
		}
		double t1 = now_s();
		sim_sample smp;
		sim_status r;
		do
			r = sim_step(s, &smp);
		while (r == SIM_RUNNING);
		double t2 = now_s();
		if (r < 0) {
			fprintf(stderr, "bench: %s: %s\n", name, sim_error(s));
			sim_free(s);
			return -1;
		}
		tsim = smp.t_s;
		sim_get_stats(s, &st);
		sim_free(s);
		best_total = fmin(best_total, t2 - t0);
		best_run = fmin(best_run, t2 - t1);
		sum_total += t2 - t0;
	}
	printf("%-22s %6.2f %8.2f %8.2f %8.3f %8.0f %8ld %7ld %6ld %6ld %6ld %5ld %5ld\n",
	       extra ? extra + strlen("abs.mode=") : name, tsim, 1e3 * best_total,
	       1e3 * sum_total / reps, 1e3 * best_run / tsim, tsim / best_run,
	       st.steps, st.residual_evals, st.reinits, st.valve_restarts, st.newton_iters,
	       st.err_test_fails, st.conv_fails);
	return 0;
}

int main(int argc, char **argv)
{
	int reps = argc > 1 ? atoi(argv[1]) : 10;
	static const char *presets[] = {
		"fig3-2", "fig3-4", "fig3-7", "fig3-6-10kgf", "fig3-6-30kgf",
		"fig3-6-50kgf", "fig3-9",
	};
	int rc = 0;

	printf("absim bench: %d runs per preset, best-of and mean wall time\n", reps);
	printf("%-22s %6s %8s %8s %8s %8s %8s %7s %6s %6s %6s %5s %5s\n", "preset", "t_sim",
	       "best_ms", "mean_ms", "ms/s_sim", "x_real", "steps", "resid", "reinit", "valve",
	       "newton", "etf", "ncf");
	printf("%-22s %6s %8s %8s %8s %8s\n", "", "s", "(+trim)", "(+trim)", "(no trim)",
	       "(no trim)");
	for (size_t i = 0; i < sizeof presets / sizeof presets[0]; i++)
		rc |= bench_one(presets[i], NULL, reps);
	/* The thesis ABS manoeuvre (S3 with ABS) and S5 with each ABS mode. */
	printf("with ABS (S3 50 kgf, S5 30 kgf):\n");
	rc |= bench_one("fig3-4", "abs.mode=fixed", reps);
	rc |= bench_one("fig3-7", "abs.mode=fixed", reps);
	rc |= bench_one("fig3-7", "abs.mode=variable", reps);
	struct rusage ru;
	getrusage(RUSAGE_SELF, &ru);
	printf("peak resident memory %.1f MiB\n", (double)ru.ru_maxrss / 1024.0);
	return rc ? 1 : 0;
}
