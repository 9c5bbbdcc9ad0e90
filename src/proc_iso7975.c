/*
 * proc_iso7975.c - absim test iso7975: braking in a turn after ISO 7975, a
 * series of stops at rising pedal force with the ABS off and on (man
 * absim(1), PROCEDURES).  The framework it is written on: proc_impl.h.
 */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "absim.h"
#include "json.h"
#include "numfmt.h"
#include "outfile.h"
#include "proc_impl.h"
#include "sweep_out.h"

#ifndef ABSIM_VERSION
#define ABSIM_VERSION "dev"
#endif

#define ISO_RADIUS_M 100.0
#define ISO_AY_FRACTION 0.8         /* a test point needs ay <= 0.8 mu g   */
#define ISO_PEDAL_SPAN 64.0         /* pedal series: full / 64 .. full     */

static int run_iso7975(const proc_setup *ps, FILE *out);

static const char *const iso_owned[] = {
	"maneuver.pedal_kgf", "test.pedal_full_kgf and test.stops (the pedal series)",
	NULL
};

const proc_type proc_type_iso7975 = {
	.name = "iso7975",
	.title = "braking in a turn (ISO 7975)",
	.keys = "test.pedal_full_kgf, test.stops",
	.flags = PROC_SERIES,
	.run = run_iso7975,
	.owned = iso_owned,
};

static int task_iso(proc_ctx *c, const task_def *t, task_out *o, strbuf *lines)
{
	run_spec rs = { .n = 0 };
	run_result rr;
	const absim_params *b = &c->ps->base;
	memset(&rr, 0, sizeof rr);
	proc_trace_clear(&rr.tr);
	if (t->radius_m > 0) {
		spec_num(&rs, "maneuver.radius_m", t->radius_m);
		spec_num(&rs, "maneuver.speed_kph", t->v_kph);
		if (!isnan(b->maneuver.steer_deg))
			spec_add(&rs, "maneuver.steer_deg=");
		if (!isnan(b->maneuver.lat_accel_mps2))
			spec_add(&rs, "maneuver.lat_accel_mps2=");
	}
	if (b->driver.mode != DRIVER_OPEN)
		spec_add(&rs, "driver.mode=open");
	spec_add(&rs, "abs.mode=%s", t->abs_on ? c->abs_on : "off");
	spec_num(&rs, "maneuver.pedal_kgf", t->pedal_kgf);
	spec_num(&rs, "maneuver.t_end_s", b->maneuver.brake_start_s + PROC_T_END_S);
	if (proc_do_run(c, &rs, &rr, o, lines) != 0) {
		proc_trace_clear(&rr.tr);
		return -1;
	}
	o->sv = rr.sv;
	o->pedal_kgf = t->pedal_kgf;
	proc_trace_clear(&rr.tr);
	return 0;
}

/* The JSON names of the summary metrics written per stop (the sweep's
 * columns of the same names). */
typedef struct {
	const char *name;
	size_t off;
} metric;

#define SV(f) { #f, offsetof(summary_values, f) }
static const metric iso_metrics[] = {
	SV(stop_time_s), SV(stopping_distance_m), SV(mean_decel_mps2), SV(mfdd_mps2),
	SV(ideal_decel_mps2), SV(decel_ratio), SV(yaw_rate_at_brake_radps),
	SV(yaw_rate_0p5s_radps), SV(yaw_rate_ratio_1s), SV(yaw_rate_diff_1s_radps),
	SV(ay_at_brake_mps2), SV(lat_accel_ratio_1s), SV(lat_accel_diff_1s_mps2),
	SV(heading_deviation_1s_rad), SV(mean_decel_1s_mps2), SV(min_zeta_pair),
	SV(mean_zeta_pair_3s), SV(max_eig_re), SV(unstable_time_s), SV(unstable_time_pair_s),
	SV(path_deviation_1s_m), SV(path_deviation_m),
};
#define NMETRICS ((int)(sizeof iso_metrics / sizeof iso_metrics[0]))

static double sv_get(const summary_values *v, int i)
{
	return *(const double *)((const char *)v + iso_metrics[i].off);
}

static void csv_key(FILE *f, double x)
{
	char b[40];
	proc_num_text(b, sizeof b, x);
	fputs(b, f);
}

static void csv_num(FILE *f, double x)
{
	char b[NUMFMT_BUFSZ];
	numfmt_shortest(b, x);
	fputs(isfinite(x) ? b : "", f);
}

/* The sidecar OUT.meta.json beside the series (as a sweep's, sweep_out.h):
 * one JSON object on one line, what defines the series, so the CSV itself
 * is only its header line and rows. */
static int write_iso_meta(const proc_ctx *c, char *err, size_t errlen)
{
	const proc_setup *ps = c->ps;
	char path[4200];
	if (!sweep_meta_has_sidecar(ps->csv_path))
		return 0;
	snprintf(path, sizeof path, "%s.meta.json", ps->csv_path);
	outfile *o = outfile_open(path, err, errlen);
	if (!o)
		return -1;
	FILE *f = outfile_stream(o);
	fputs("{\"absim\": ", f);
	json_fstr(f, ABSIM_VERSION);
	fputs(", \"procedure\": \"iso7975\", \"command\": ", f);
	json_fstr(f, ps->command_line ? ps->command_line : "absim test iso7975");
	fprintf(f, ", \"cases\": %ld, \"format\": \"csv\", \"abs_mode\": ", c->ntasks);
	json_fstr(f, c->abs_on);
	proc_json_truth(f, c, ", ");
	fputs("}\n", f);
	return outfile_commit(o, err, errlen);
}

/* The series as a results table in the sweep's format: one header line,
 * then a row per stop; nothing else in the file, so csv.DictReader,
 * pandas.read_csv and gnuplot read it as it is. */
static int write_iso_csv(const proc_ctx *c)
{
	char err[1200];
	const proc_setup *ps = c->ps;
	outfile *o = outfile_open(ps->csv_path, err, sizeof err);
	if (!o) {
		fprintf(stderr, "absim: %s\n", err);
		return EXIT_IO;
	}
	FILE *f = outfile_stream(o);
	fputs("id,maneuver.radius_m,maneuver.speed_kph,abs.mode,maneuver.pedal_kgf,status,"
	      "message,stopped", f);
	for (int i = 0; i < NMETRICS; i++)
		fprintf(f, ",%s", iso_metrics[i].name);
	fputs(",lock_time_s.fl,lock_time_s.fr,lock_time_s.rl,lock_time_s.rr,wall_s\n", f);
	for (long id = 0; id < c->ntasks; id++) {
		const task_def *t = &c->tasks[id];
		const task_out *r = &c->out[id];
		const absim_params *b = &ps->base;
		fprintf(f, "%ld,", id);
		csv_key(f, t->radius_m > 0 ? t->radius_m : b->maneuver.radius_m);
		fputc(',', f);
		csv_key(f, t->radius_m > 0 ? t->v_kph : b->maneuver.speed_kph);
		fprintf(f, ",%s,", t->abs_on ? c->abs_on : "off");
		csv_key(f, t->pedal_kgf);
		int failed = r->status == EXIT_SIM;     /* a failed run: no figures */
		if (failed) {
			fputs(",failed,\"", f);
			for (const char *m = r->msg; *m; m++) {
				if (*m == '"')
					fputc('"', f);
				fputc(*m == '\n' ? ' ' : *m, f);
			}
			fputs("\",false", f);
		} else {
			fprintf(f, ",ok,\"\",%s", r->sv.stopped ? "true" : "false");
		}
		for (int i = 0; i < NMETRICS; i++) {
			fputc(',', f);
			csv_num(f, failed ? NAN : sv_get(&r->sv, i));
		}
		for (int k = 0; k < 4; k++) {
			fputc(',', f);
			csv_num(f, failed ? NAN : r->sv.lock_time_s[k]);
		}
		fputc(',', f);
		char w[NUMFMT_BUFSZ];
		numfmt_g(w, r->wall_s, 6);
		fputs(w, f);
		fputc('\n', f);
	}
	if (outfile_commit(o, err, sizeof err) != 0 || write_iso_meta(c, err, sizeof err) != 0) {
		fprintf(stderr, "absim: %s\n", err);
		return EXIT_IO;
	}
	return 0;
}

static void iso_json(const proc_ctx *c, FILE *f)
{
	fputs("[", f);
	for (long id = 0; id < c->ntasks; id++) {
		const task_def *t = &c->tasks[id];
		const task_out *r = &c->out[id];
		fputs(id ? ",\n    {" : "\n    {", f);
		fputs("\"radius_m\": ", f);
		proc_jnum(f, t->radius_m > 0 ? t->radius_m : c->ps->base.maneuver.radius_m);
		fputs(", \"speed_kph\": ", f);
		proc_jnum(f, t->radius_m > 0 ? t->v_kph : c->ps->base.maneuver.speed_kph);
		fputs(", \"abs_mode\": ", f);
		proc_jstr(f, t->abs_on ? c->abs_on : "off");
		fputs(", \"pedal_kgf\": ", f);
		proc_jnum(f, t->pedal_kgf);
		int failed = r->status == EXIT_SIM;     /* a failed run: null figures */
		fprintf(f, ", \"stopped\": %s", !failed && r->sv.stopped ? "true" : "false");
		if (failed) {
			fputs(", \"failed\": ", f);
			proc_jstr(f, r->msg);
		}
		for (int i = 0; i < NMETRICS; i++) {
			fprintf(f, ", \"%s\": ", iso_metrics[i].name);
			proc_jnum(f, failed ? NAN : sv_get(&r->sv, i));
		}
		fputs(", \"run\": ", f);
		strbuf b = { 0 };
		proc_run_line(c, id, 0, &b);
		proc_jstr(f, b.s ? b.s : "");
		free(b.s);
		fputs("}", f);
	}
	fputs("\n  ]", f);
}

/* The series as JUnit testcases: a stop is an informational line (the
 * procedure has no limits), <skipped> with its figures. */
static int iso_junit(const proc_ctx *c)
{
	checklist l = { 0 };
	const absim_params *b = &c->ps->base;
	for (long id = 0; id < c->ntasks; id++) {
		const task_def *t = &c->tasks[id];
		const task_out *r = &c->out[id];
		check *k = proc_add_check(&l, "-", "laden", t->abs_on ? "on" : "off");
		if (!k)
			break;
		snprintf(k->what, sizeof k->what, "R %.1f m, %.1f km/h, ABS %s, pedal %.2f kgf: "
		         "decel %.3f m/s^2, yaw-rate ratio %.3f, deviation %.3f m at 1 s",
		         t->radius_m > 0 ? t->radius_m : b->maneuver.radius_m,
		         t->radius_m > 0 ? t->v_kph : b->maneuver.speed_kph,
		         t->abs_on ? c->abs_on : "off", t->pedal_kgf, r->sv.mean_decel_mps2,
		         r->sv.yaw_rate_ratio_1s, r->sv.path_deviation_1s_m);
		k->verdict = V_INFO;
		k->value = r->sv.mean_decel_mps2;
		proc_check_run(k, c, id);
	}
	proc_mark_failed(c, &l);
	int rc = l.oom ? EXIT_SIM : proc_write_junit(c, &l);
	if (l.oom)
		fprintf(stderr, "absim: test: out of memory\n");
	free(l.c);
	return rc;
}

/* Stop i of 1..stops: a geometric series from pedal_full / 64 up to
 * pedal_full (one stop: pedal_full), rounded to 0.01 kgf. */
static double iso_pedal(const proc_setup *ps, int i)
{
	if (ps->stops == 1)
		return ps->pedal_full_kgf;
	double f = pow(ISO_PEDAL_SPAN, (double)(i - ps->stops) / (ps->stops - 1));
	return i == ps->stops ? ps->pedal_full_kgf : round(100.0 * ps->pedal_full_kgf * f) / 100.0;
}

static int run_iso7975(const proc_setup *ps, FILE *out)
{
	proc_ctx c;
	const absim_params *b = &ps->base;
	static const double ay_points[] = { 5.0, 6.0 };
	double radius[2], speed[2];
	int npoints = 0;

	for (int i = 0; i < 2; i++)
		if (ay_points[i] <= ISO_AY_FRACTION * b->mu * ABSIM_G) {
			radius[npoints] = ISO_RADIUS_M;
			speed[npoints] = round(10.0 * sqrt(ay_points[i] * ISO_RADIUS_M) / KPH) / 10.0;
			npoints++;
		}
	if (npoints == 0) {
		radius[0] = 0.0;        /* the preset's own turn */
		speed[0] = b->maneuver.speed_kph;
		npoints = 1;
	}
	long n = (long)npoints * 2 * ps->stops;
	task_def *tasks = calloc((size_t)n, sizeof *tasks);
	if (!tasks) {
		fprintf(stderr, "absim: test: out of memory\n");
		return EXIT_SIM;
	}
	long id = 0;
	for (int pt = 0; pt < npoints; pt++)
		for (int abs_on = 0; abs_on < 2; abs_on++)
			for (int i = 1; i <= ps->stops; i++)
				tasks[id++] = (task_def){ .fn = task_iso, .abs_on = abs_on, .point = pt,
				                          .radius_m = radius[pt], .v_kph = speed[pt],
				                          .pedal_kgf = iso_pedal(ps, i) };
	memset(&c, 0, sizeof c);
	c.type = &proc_type_iso7975;
	c.ps = ps;
	c.tasks = tasks;
	c.ntasks = n;
	int rc = proc_run_tasks(&c);
	if (rc == 0) {
		if (ps->verbose)
			proc_print_runs(&c, out);
		fprintf(out, "iso7975 on %s: braking in a turn, ABS off and %s (truth %s), %d stops per point "
		        "up to %g kgf\n", ps->preset_name, c.abs_on, c.truth, ps->stops,
		        ps->pedal_full_kgf);
		proc_print_truth_note(&c, out);
		fprintf(out, "%-7s %-8s %-8s %-8s %-9s %-9s %-10s %-10s %-9s %s\n", "R_m", "V_kph",
		        "ay_mps2", "ABS", "pedal", "decel", "yaw_ratio", "dev_1s_m", "stop_m",
		        "locks");
		for (long i = 0; i < n; i++) {
			const task_def *t = &tasks[i];
			const task_out *r = &c.out[i];
			char locks[16] = "";
			for (int k = 0; k < 4; k++)
				if (!isnan(r->sv.lock_time_s[k])) {
					if (locks[0])
						strcat(locks, ",");
					strcat(locks, absim_wheel_uc(k));
				}
			if (r->status == EXIT_SIM) {
				fprintf(out, "%-7.1f %-8.1f %-8s %-8s %-9.1f run failed: %s\n",
				        t->radius_m > 0 ? t->radius_m : b->maneuver.radius_m,
				        t->radius_m > 0 ? t->v_kph : b->maneuver.speed_kph, "-",
				        t->abs_on ? c.abs_on : "off", t->pedal_kgf, r->msg);
				continue;
			}
			fprintf(out, "%-7.1f %-8.1f %-8.2f %-8s %-9.1f %-9.3f %-10.3f %-10.3f %-9.2f %s\n",
			        t->radius_m > 0 ? t->radius_m : b->maneuver.radius_m,
			        t->radius_m > 0 ? t->v_kph : b->maneuver.speed_kph,
			        r->sv.ay_at_brake_mps2, t->abs_on ? c.abs_on : "off", t->pedal_kgf,
			        r->sv.mean_decel_mps2, r->sv.yaw_rate_ratio_1s, r->sv.path_deviation_1s_m,
			        r->sv.stopping_distance_m, locks[0] ? locks : "-");
		}
		if (ps->json_path) {
			checklist l = { 0 };
			rc = proc_write_json(&c, &l, V_INFO, "stops", iso_json);
		}
		if (rc == 0 && ps->junit_path)
			rc = iso_junit(&c);
		if (rc == 0 && ps->csv_path)
			rc = write_iso_csv(&c);
	}
	proc_free_tasks(&c);
	free(tasks);
	return proc_status(&c, rc);
}
