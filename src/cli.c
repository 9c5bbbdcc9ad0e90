/*
 * cli.c - the headless front end: absim run, show, presets, and the
 * parameter loading shared by every command.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "outfile.h"
#include "preset.h"
#include "record.h"
#include "sim.h"
#include "summary.h"

void cli_error(const char *fmt, ...)
{
	va_list ap;

	fputs("absim: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
}

static void preset_name_of(const char *path, char *out, size_t len)
{
	const char *b = strrchr(path, '/');
	b = b ? b + 1 : path;
	snprintf(out, len, "%s", b);
	size_t n = strlen(out);
	if (n > 4 && strcmp(out + n - 4, ".ini") == 0)
		out[n - 4] = 0;
}

int cli_load_params_opts(const char *preset, const char *const *sets, int nsets,
                         const char *const *opt_sets, const char *const *opt_names,
                         int nopts, absim_params *p, char *name_out, size_t namelen)
{
	char path[4096], err[1024];
	preset_origin *o = malloc(sizeof *o);
	int rc = EXIT_USAGE;

	if (!o) {
		cli_error("out of memory");
		return EXIT_SIM;
	}
	if (preset_resolve(preset, path, sizeof path, err, sizeof err) != 0)
		goto fail;
	if (preset_load_origin(path, p, o, err, sizeof err) != 0)
		goto fail;
	for (int i = 0; i < nsets; i++)
		if (preset_apply_override(p, sets[i], NULL, o, err, sizeof err) != 0)
			goto fail;
	for (int i = 0; i < nopts; i++)
		if (preset_apply_override(p, opt_sets[i], opt_names[i], o, err, sizeof err) != 0)
			goto fail;
	if (preset_validate_origin(p, o, err, sizeof err) != 0)
		goto fail;
	if (name_out)
		preset_name_of(path, name_out, namelen);
	free(o);
	return 0;
fail:
	cli_error("%s", err);
	free(o);
	return rc;
}

int cli_load_params(const char *preset, const char *const *sets, int nsets,
                    absim_params *p, char *name_out, size_t namelen)
{
	return cli_load_params_opts(preset, sets, nsets, NULL, NULL, 0, p, name_out, namelen);
}

/* PRESET and the repeated --set of a command line. */
typedef struct {
	const char *preset;
	const char **sets;
	int nsets;
} common_args;

int cli_take_set(int argc, char **argv, int *i, const char **assignment)
{
	const char *a = argv[*i];

	if (strncmp(a, "--set=", 6) == 0) {
		*assignment = a + 6;
		return 1;
	}
	if (strcmp(a, "--set") == 0) {
		if (*i + 1 >= argc) {
			cli_error("--set needs SECTION.KEY=VALUE");
			return -1;
		}
		*assignment = argv[++*i];
		return 1;
	}
	return 0;
}

static int take_set(common_args *c, int argc, char **argv, int *i)
{
	int t = cli_take_set(argc, argv, i, &c->sets[c->nsets]);

	if (t == 1)
		c->nsets++;
	return t;
}

static const char run_usage[] =
	"usage: absim run PRESET [--set SECTION.KEY=VALUE]... [--csv FILE|-] "
	"[--json FILE|-] [--dt-out SECONDS] [--quiet]";

typedef struct {
	outfile *csv;
	summary *sum;
	char *row;
	size_t rowlen;
	int io_error;
	int write_failed;       /* the CSV stream has an error: stop, commit says why */
} run_ctx;

/* The metrics come from the run's recording grid (sim_set_recorder), not
 * from the rows --dt-out prints (issue 8 finding 6). */
static void run_record(void *ctx, const sim_sample *s)
{
	run_ctx *c = ctx;

	if (summary_add(c->sum, s) != 0)
		c->io_error = 1;
}

static void run_sample(run_ctx *c, const sim_sample *s)
{
	if (c->csv) {
		if (record_csv_row(s, c->row, c->rowlen) < 0)
			c->io_error = 1;
		else
			fprintf(outfile_stream(c->csv), "%s\r\n", c->row);
		if (ferror(outfile_stream(c->csv)))
			c->write_failed = 1;
	}
}

int cmd_run(int argc, char **argv)
{
	common_args ca = { NULL, NULL, 0 };
	const char *csv = NULL, *json = NULL, *dtout = NULL;
	int quiet = 0, rc = 0;
	char err[1024], name[256], dtset[96];

	ca.sets = calloc((size_t)argc + 2, sizeof *ca.sets);
	if (!ca.sets)
		return EXIT_SIM;
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		int t = take_set(&ca, argc, argv, &i);
		if (t < 0) {
			rc = EXIT_USAGE;
			goto out;
		}
		if (t)
			continue;
		if ((strcmp(a, "--csv") == 0 || strcmp(a, "--json") == 0 ||
		     strcmp(a, "--dt-out") == 0) && i + 1 >= argc) {
			cli_error("%s needs an argument\n%s", a, run_usage);
			rc = EXIT_USAGE;
			goto out;
		}
		if (strcmp(a, "--csv") == 0)
			csv = argv[++i];
		else if (strcmp(a, "--json") == 0)
			json = argv[++i];
		else if (strcmp(a, "--dt-out") == 0)
			dtout = argv[++i];
		else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0)
			quiet = 1;
		else if (a[0] == '-' && a[1] != 0) {
			cli_error("run: unknown option '%s'\n%s", a, run_usage);
			rc = EXIT_USAGE;
			goto out;
		} else if (!ca.preset)
			ca.preset = a;
		else {
			cli_error("run: more than one preset ('%s' and '%s')\n%s", ca.preset, a,
			          run_usage);
			rc = EXIT_USAGE;
			goto out;
		}
	}
	if (!ca.preset) {
		cli_error("run: no preset given\n%s", run_usage);
		rc = EXIT_USAGE;
		goto out;
	}
	if (csv && json && outfile_same(csv, json)) {
		if (outfile_is_stdout(csv) && outfile_is_stdout(json))
			cli_error("run: --csv %s and --json %s cannot both write to standard output",
			          csv, json);
		else
			cli_error("run: --csv %s and --json %s name the same file", csv, json);
		rc = EXIT_USAGE;
		goto out;
	}
	if (dtout) {
		char *end;
		double v = strtod(dtout, &end);
		if (end == dtout || *end || !(v > 0) || !isfinite(v)) {
			cli_error("--dt-out %s: not a positive number of seconds", dtout);
			rc = EXIT_USAGE;
			goto out;
		}
		snprintf(dtset, sizeof dtset, "solver.dt_out_s=%s", dtout);
	}

	absim_params p;
	const char *opt_sets[] = { dtset }, *opt_names[] = { "--dt-out" };
	rc = cli_load_params_opts(ca.preset, ca.sets, ca.nsets, opt_sets, opt_names,
	                          dtout ? 1 : 0, &p, name, sizeof name);
	if (rc)
		goto out;

	int to_stdout = outfile_is_stdout(csv) || outfile_is_stdout(json);
	FILE *human = to_stdout ? stderr : stdout;
	run_ctx c = { NULL, summary_new(), NULL, 8192, 0, 0 };
	outfile *jf = NULL;
	c.row = malloc(c.rowlen);
	if (!c.sum || !c.row) {
		cli_error("out of memory");
		rc = EXIT_SIM;
		goto run_out;
	}
	sim *s = sim_new(&p, err, sizeof err);
	if (!s) {
		cli_error("%s: simulation failed: %s", name, err);
		rc = EXIT_SIM;
		goto run_out;
	}
	if (csv) {
		c.csv = outfile_open(csv, err, sizeof err);
		if (!c.csv) {
			cli_error("%s", err);
			rc = EXIT_IO;
			goto sim_out;
		}
		fprintf(outfile_stream(c.csv), "%s\r\n", record_csv_header());
	}
	if (json) {
		jf = outfile_open(json, err, sizeof err);
		if (!jf) {
			cli_error("%s", err);
			rc = EXIT_IO;
			goto sim_out;
		}
	}

	sim_sample smp;
	sim_current_sample(s, &smp);
	run_record(&c, &smp);
	run_sample(&c, &smp);
	sim_set_recorder(s, run_record, &c);
	sim_status st;
	do {
		st = sim_step(s, &smp);
		if (st >= 0)
			run_sample(&c, &smp);
	} while (st == SIM_RUNNING && !c.io_error && !c.write_failed);
	if (c.write_failed) {
		outfile *o = c.csv;
		c.csv = NULL;
		if (outfile_commit(o, err, sizeof err) != 0)
			cli_error("%s", err);
		rc = EXIT_IO;
		goto sim_out;
	}
	if (c.io_error) {
		cli_error("%s: cannot record the run (out of memory)", name);
		rc = EXIT_IO;
		goto sim_out;
	}
	if (st < 0) {
		cli_error("%s: simulation failed: %s: %s", name, sim_strstatus(st), sim_error(s));
		rc = EXIT_SIM;
		goto sim_out;
	}
	absim_params given = p;
	sim_stats stats;
	sim_get_stats(s, &stats);
	summary_finish(c.sum, sim_params(s), name, st, &stats, &given);
	if (jf)
		summary_write_json(c.sum, outfile_stream(jf));
	if (c.csv) {
		outfile *o = c.csv;
		c.csv = NULL;
		if (outfile_commit(o, err, sizeof err) != 0) {
			cli_error("%s", err);
			rc = EXIT_IO;
			goto sim_out;
		}
	}
	if (jf) {
		outfile *o = jf;
		jf = NULL;
		if (outfile_commit(o, err, sizeof err) != 0) {
			cli_error("%s", err);
			rc = EXIT_IO;
			goto sim_out;
		}
	}
	if (!quiet)
		summary_write_text(c.sum, human);
sim_out:
	sim_free(s);
run_out:
	outfile_abort(c.csv);
	outfile_abort(jf);
	summary_free(c.sum);
	free(c.row);
out:
	free(ca.sets);
	return rc;
}

int cmd_show(int argc, char **argv)
{
	common_args ca = { NULL, NULL, 0 };
	int rc = 0;

	ca.sets = calloc((size_t)argc + 1, sizeof *ca.sets);
	if (!ca.sets)
		return EXIT_SIM;
	for (int i = 1; i < argc; i++) {
		int t = take_set(&ca, argc, argv, &i);
		if (t < 0) {
			rc = EXIT_USAGE;
			goto out;
		}
		if (t)
			continue;
		if (argv[i][0] == '-' || ca.preset) {
			cli_error("usage: absim show PRESET [--set SECTION.KEY=VALUE]...");
			rc = EXIT_USAGE;
			goto out;
		}
		ca.preset = argv[i];
	}
	if (!ca.preset) {
		cli_error("usage: absim show PRESET [--set SECTION.KEY=VALUE]...");
		rc = EXIT_USAGE;
		goto out;
	}
	absim_params p;
	rc = cli_load_params(ca.preset, ca.sets, ca.nsets, &p, NULL, 0);
	if (rc == 0) {
		preset_show(stdout, &p);        /* checked at exit (outfile_close_stdio) */
	}
out:
	free(ca.sets);
	return rc;
}

int cmd_presets(int argc, char **argv)
{
	char err[1024];

	(void)argv;
	if (argc > 1) {
		cli_error("usage: absim presets");
		return EXIT_USAGE;
	}
	if (preset_list(stdout, err, sizeof err) != 0) {
		cli_error("%s", err);
		return EXIT_IO;
	}
	return 0;
}
