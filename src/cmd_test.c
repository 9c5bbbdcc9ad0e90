/*
 * cmd_test.c - absim test PROCEDURE [PRESET]: a test procedure (r13h,
 * iso7975; procedure.h) over the preset's vehicle, one line per check.
 *
 * The --set assignments go to the preset as for `absim run`, except those
 * of the procedure's own section, test.KEY=VALUE (test.pedal_full_kgf,
 * test.mu_high, test.mu_low, test.stops), which set the procedure.
 * Exit status: 0 every check passes, 4 (EXIT_FAIL) one fails; 1-3 as for
 * run (a run that failed, a usage or preset error, an output error) win
 * over 4.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "opts.h"
#include "outfile.h"
#include "procedure.h"
#include "strbuf.h"
#include "params_load.h"
#include "report.h"

enum { OPT_SET = 1, OPT_JSON, OPT_VERBOSE, OPT_JOBS, OPT_OUT };

static const opts_spec test_opts[] = {
	{ "set", 0, OPTS_VALUE, OPT_SET, "SECTION.KEY=VALUE",
	  "override a preset key of every run, or set a procedure key test.KEY" },
	{ "json", 0, OPTS_VALUE, OPT_JSON, "FILE|-", "write every figure as JSON (- = stdout)" },
	{ "verbose", 'v', OPTS_FLAG, OPT_VERBOSE, NULL,
	  "print every run as the absim run command line that reproduces it" },
	{ "jobs", 'j', OPTS_VALUE, OPT_JOBS, "N",
	  "worker processes (default: the CPUs this process may use)" },
	{ "out", 'o', OPTS_VALUE, OPT_OUT, "FILE.csv",
	  "iso7975: the series as a results table (absim plot --kind iso7975)" },
	OPTS_END_TABLE
};

const opts_command cli_test_command = {
	"test", "r13h|iso7975 [PRESET] [--set SECTION.KEY=VALUE]... [--json FILE|-]\n"
	"[--verbose] [-j N] [--out FILE.csv]",
	"Run a test procedure on PRESET (default: default) and print a verdict per check; "
	"procedure keys: --set test.pedal_full_kgf=KGF (100), test.mu_high=MU (0.8), "
	"test.mu_low=MU (0.3), test.stops=N (iso7975, 8).  Exit 4 when a check fails.",
	test_opts
};

int cmd_test(int argc, char **argv)
{
	opts_parser op;
	const char *val, *proc = NULL, *preset = NULL, *extra = NULL;
	const char **sets = calloc((size_t)argc + 1, sizeof *sets);
	const char **user = calloc((size_t)argc + 1, sizeof *user);
	proc_setup *ps = malloc(sizeof *ps);
	int nsets = 0, nuser = 0, c, rc = EXIT_USAGE;
	char err[1024], name[256];
	strbuf cmdline = { 0 };

	if (!sets || !user || !ps) {
		report_error("out of memory");
		rc = EXIT_SIM;
		goto out;
	}
	proc_setup_init(ps);
	opts_init(&op, &cli_test_command, argc, argv);
	while ((c = opts_next(&op, &val)) != OPTS_DONE) {
		switch (c) {
		case OPTS_HELP:
			rc = 0;
			goto out;
		case OPTS_ERROR:
			goto out;
		case OPTS_POSITIONAL:
			if (!proc)
				proc = val;
			else if (!preset)
				preset = val;
			else if (!extra)
				extra = val;
			break;
		case OPT_SET:
			sets[nsets++] = val;
			break;
		case OPT_JSON:
			ps->json_path = val;
			break;
		case OPT_VERBOSE:
			ps->verbose = 1;
			break;
		case OPT_OUT:
			ps->csv_path = val;
			break;
		case OPT_JOBS: {
			char *end;
			errno = 0;
			long j = strtol(val, &end, 10);
			if (end == val || *end || errno || j < 1 || j > 1024) {
				report_error("test: -j %s: a number of workers from 1 to 1024", val);
				goto out;
			}
			ps->jobs = (int)j;
			break;
		}
		default:
			goto out;
		}
	}
	if (!proc) {
		report_error("test: no procedure given (r13h or iso7975)");
		opts_usage(stderr, &cli_test_command);
		goto out;
	}
	int known = 0;
	for (int i = 0; proc_names[i]; i++)
		known |= strcmp(proc, proc_names[i]) == 0;
	if (!known) {
		report_error("test: unknown procedure '%s' (r13h or iso7975)", proc);
		goto out;
	}
	if (extra) {
		report_error("test: more than one preset ('%s' and '%s')", preset, extra);
		goto out;
	}
	if (!preset)
		preset = "default";
	if (ps->csv_path && strcmp(proc, "iso7975") != 0) {
		report_error("test: --out belongs to iso7975 (r13h writes its figures with --json)");
		goto out;
	}
	if (ps->csv_path && outfile_is_stdout(ps->csv_path)) {
		report_error("test: --out -: the series goes to a file");
		goto out;
	}
	if (ps->csv_path && ps->json_path && outfile_same(ps->csv_path, ps->json_path)) {
		report_error("test: --out %s and --json %s name the same file", ps->csv_path,
		          ps->json_path);
		goto out;
	}
	for (int i = 0; i < nsets; i++) {
		if (strncmp(sets[i], "test.", 5) == 0) {
			if (proc_setup_key(ps, sets[i], err, sizeof err) != 0) {
				report_error("%s", err);
				goto out;
			}
		} else {
			user[nuser++] = sets[i];
		}
	}
	rc = params_load(preset, user, nuser, &ps->base, name, sizeof name);
	if (rc != 0)
		goto out;
	strbuf_str(&cmdline, "absim test ");
	strbuf_str(&cmdline, proc);
	strbuf_str(&cmdline, " ");
	strbuf_shell_word(&cmdline, preset, 0);
	for (int i = 0; i < nsets; i++) {
		strbuf_str(&cmdline, " --set ");
		strbuf_shell_word(&cmdline, sets[i], 0);
	}
	ps->preset_arg = preset;
	ps->preset_name = name;
	ps->user_sets = user;
	ps->nuser = nuser;
	ps->command_line = cmdline.s;
	/* the check lines go to stderr when the JSON takes standard output */
	FILE *human = ps->json_path && outfile_is_stdout(ps->json_path) ? stderr : stdout;
	if (strcmp(proc, "r13h") == 0)
		rc = proc_run_r13h(ps, human);
	else
		rc = proc_run_iso7975(ps, human);
out:
	free(cmdline.s);
	free(sets);
	free(user);
	free(ps);
	return rc;
}
