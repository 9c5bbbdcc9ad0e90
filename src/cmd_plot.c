/*
 * cmd_plot.c - `absim plot`: gather the sources (presets run here, or CSV
 * files written by `absim run`), then hand one plot_request to plot.c.
 *
 * A preset is run exactly as `absim run` does (sim_current_sample, then
 * sim_step until the run ends), each sample formatted by record_csv_row and
 * parsed by the same runtable parser as --from, so a preset and the CSV of
 * `absim run PRESET --csv F` give the same plot.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include "cli.h"
#include "outfile.h"
#include "params.h"
#include "plot.h"
#include "preset.h"
#include "record.h"
#include "runtable.h"
#include "sim.h"

static const char plot_usage[] =
	"usage: absim plot (PRESET | --from RUN.csv)... "
	"--kind phase|rootlocus|time|slip|path|tire|brake\n"
	"                  [--label TEXT]... [--out FILE.png|FILE.svg|FILE.txt] [--size WxH]\n"
	"                  [--term TERMINAL] [--script FILE.gp] [--set SECTION.KEY=VALUE]...\n"
	"                  [--xrange LO:HI] [--yrange LO:HI]";

typedef struct {
	const char *arg;        /* preset name/path or CSV path          */
	int is_csv;             /* 1: --from                             */
	char name[256];         /* default label                         */
	absim_params params;
	int have_params;
	runtable *table;
} source;

/* "WxH" with two positive integers. */
static int parse_size(const char *s, int *w, int *h)
{
	char *end;
	long a, b;
	errno = 0;
	a = strtol(s, &end, 10);
	if (end == s || (*end != 'x' && *end != 'X') || a <= 0 || a > 100000 || errno)
		return -1;
	s = end + 1;
	b = strtol(s, &end, 10);
	if (end == s || *end != '\0' || b <= 0 || b > 100000 || errno)
		return -1;
	*w = (int)a;
	*h = (int)b;
	return 0;
}

/* "LO:HI", either end may be empty (automatic). */
static int parse_range(const char *s, double *lo, double *hi)
{
	const char *colon = strchr(s, ':');
	char buf[64];
	char *end;
	size_t n;
	if (!colon)
		return -1;
	n = (size_t)(colon - s);
	if (n >= sizeof buf)
		return -1;
	memcpy(buf, s, n);
	buf[n] = '\0';
	*lo = NAN;
	*hi = NAN;
	if (n > 0) {
		*lo = strtod(buf, &end);
		if (*end || !isfinite(*lo))
			return -1;
	}
	if (colon[1]) {
		*hi = strtod(colon + 1, &end);
		if (*end || !isfinite(*hi))
			return -1;
	}
	return 0;
}

static void basename_of(const char *path, char *out, size_t len)
{
	const char *b = strrchr(path, '/');
	snprintf(out, len, "%s", b ? b + 1 : path);
}

/* Run a preset to its end, recording every sample into a runtable. */
static int run_preset(source *s, char *err, size_t errlen)
{
	char row[8192], msg[1024];
	sim_sample smp;
	sim_status st;
	sim *sm;
	int rc = 0;

	s->table = runtable_new(record_csv_header(), msg, sizeof msg);
	if (!s->table) {
		snprintf(err, errlen, "%s: %s", s->name, msg);
		return EXIT_IO;
	}
	sm = sim_new(&s->params, msg, sizeof msg);
	if (!sm) {
		snprintf(err, errlen, "%s: simulation failed: %s", s->name, msg);
		return EXIT_SIM;
	}
	sim_current_sample(sm, &smp);
	st = SIM_RUNNING;
	for (;;) {
		if (record_csv_row(&smp, row, sizeof row) < 0) {
			snprintf(err, errlen, "%s: a CSV row did not fit its buffer", s->name);
			rc = EXIT_IO;
			break;
		}
		if (runtable_append(s->table, row, msg, sizeof msg) != 0) {
			snprintf(err, errlen, "%s: %s", s->name, msg);
			rc = EXIT_IO;
			break;
		}
		if (st != SIM_RUNNING)
			break;
		st = sim_step(sm, &smp);
		if (st < 0) {
			snprintf(err, errlen, "%s: simulation failed: %s: %s", s->name,
			         sim_strstatus(st), sim_error(sm));
			rc = EXIT_SIM;
			break;
		}
	}
	sim_free(sm);
	return rc;
}

/* Is one of the --set assignments for road.mu? */
static int sets_road_mu(const char *const *sets, int nsets)
{
	int i;
	for (i = 0; i < nsets; i++) {
		const char *a = sets[i];
		while (*a == ' ')
			a++;
		if (strncmp(a, "road.mu", 7) == 0) {
			const char *e = a + 7;
			while (*e == ' ')
				e++;
			if (*e == '=')
				return 1;
		}
	}
	return 0;
}

int cmd_plot(int argc, char **argv)
{
	source *src = NULL;
	plot_source *ps = NULL;
	const char **sets = NULL, **labels = NULL;
	int nsrc = 0, nsets = 0, nlabels = 0, rc = 0, i, have_kind = 0;
	char win[32];            /* the window terminal; rq.term may point here */
	plot_request rq;
	absim_params defaults;
	int have_defaults = 0;
	char err[2048];

	plot_request_init(&rq);
	src = calloc((size_t)argc + 1, sizeof *src);
	sets = calloc((size_t)argc + 1, sizeof *sets);
	labels = calloc((size_t)argc + 1, sizeof *labels);
	if (!src || !sets || !labels) {
		cli_error("out of memory");
		rc = EXIT_IO;
		goto out;
	}

	for (i = 1; i < argc; i++) {
		const char *a = argv[i], *val = NULL;
		const char *opt = a;
		char optbuf[32];
		const char *eq = NULL;
		static const char *const with_arg[] = {
			"--from", "--kind", "--label", "--out", "--size", "--term", "--script",
			"--set", "--xrange", "--yrange", NULL
		};
		int j, takes = 0;

		if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
			puts(plot_usage);
			goto out;
		}
		if (a[0] == '-' && a[1] == '-' && (eq = strchr(a, '=')) != NULL &&
		    (size_t)(eq - a) < sizeof optbuf) {
			memcpy(optbuf, a, (size_t)(eq - a));
			optbuf[eq - a] = '\0';
			opt = optbuf;
		}
		for (j = 0; with_arg[j]; j++)
			if (strcmp(opt, with_arg[j]) == 0)
				takes = 1;
		if (takes) {
			if (opt == optbuf) {
				val = eq + 1;
			} else if (i + 1 < argc) {
				val = argv[++i];
			} else {
				cli_error("%s needs an argument\n%s", a, plot_usage);
				rc = EXIT_USAGE;
				goto out;
			}
		} else if (a[0] == '-' && a[1] != '\0') {
			cli_error("plot: unknown option '%s'\n%s", a, plot_usage);
			rc = EXIT_USAGE;
			goto out;
		}

		if (!takes) {
			src[nsrc].arg = a;
			src[nsrc].is_csv = 0;
			nsrc++;
		} else if (strcmp(opt, "--from") == 0) {
			src[nsrc].arg = val;
			src[nsrc].is_csv = 1;
			nsrc++;
		} else if (strcmp(opt, "--kind") == 0) {
			if (plot_kind_parse(val, &rq.kind) != 0) {
				cli_error("--kind %s: unknown (phase, rootlocus, time, slip, path, "
				          "tire or brake)", val);
				rc = EXIT_USAGE;
				goto out;
			}
			have_kind = 1;
		} else if (strcmp(opt, "--label") == 0) {
			labels[nlabels++] = val;
		} else if (strcmp(opt, "--out") == 0) {
			rq.out_path = val;
		} else if (strcmp(opt, "--size") == 0) {
			if (parse_size(val, &rq.width, &rq.height) != 0) {
				cli_error("--size %s: expected WxH, e.g. 1000x700", val);
				rc = EXIT_USAGE;
				goto out;
			}
		} else if (strcmp(opt, "--term") == 0) {
			rq.term = val;
		} else if (strcmp(opt, "--script") == 0) {
			rq.script_path = val;
		} else if (strcmp(opt, "--set") == 0) {
			sets[nsets++] = val;
		} else if (strcmp(opt, "--xrange") == 0 || strcmp(opt, "--yrange") == 0) {
			int x = opt[2] == 'x';
			if (parse_range(val, x ? &rq.xmin : &rq.ymin, x ? &rq.xmax : &rq.ymax) != 0) {
				cli_error("%s %s: expected LO:HI (either may be empty)", opt, val);
				rc = EXIT_USAGE;
				goto out;
			}
		}
	}
	if (!have_kind) {
		cli_error("plot: --kind is required\n%s", plot_usage);
		rc = EXIT_USAGE;
		goto out;
	}
	if (nsrc == 0) {
		cli_error("plot: nothing to plot: give a PRESET or --from RUN.csv\n%s", plot_usage);
		rc = EXIT_USAGE;
		goto out;
	}
	if (nlabels > nsrc) {
		cli_error("plot: %d --label for %d source%s (one label per source, in order)",
		          nlabels, nsrc, nsrc == 1 ? "" : "s");
		rc = EXIT_USAGE;
		goto out;
	}
	if (rq.out_path && rq.script_path && outfile_same(rq.out_path, rq.script_path)) {
		cli_error("plot: --out %s and --script %s name the same file", rq.out_path,
		          rq.script_path);
		rc = EXIT_USAGE;
		goto out;
	}
	if (rq.out_path && strcmp(rq.out_path, "-") == 0) {
		cli_error("--out -: give a file name; without --out a dumb-terminal plot goes "
		          "to standard output");
		rc = EXIT_USAGE;
		goto out;
	}

	/* Parameters and runs. */
	for (i = 0; i < nsrc; i++) {
		source *s = &src[i];
		if (s->is_csv) {
			int io = 0;
			if (!plot_kind_needs_run(rq.kind)) {
				cli_error("--kind %s draws a preset's parameters; --from %s has none",
				          plot_kind_name(rq.kind), s->arg);
				rc = EXIT_USAGE;
				goto out;
			}
			basename_of(s->arg, s->name, sizeof s->name);
			if (!have_defaults) {
				int k;
				params_default(&defaults);
				for (k = 0; k < nsets; k++) {
					if (preset_apply_set(&defaults, sets[k], err, sizeof err) != 0) {
						cli_error("%s", err);
						rc = EXIT_USAGE;
						goto out;
					}
				}
				have_defaults = 1;
			}
			s->params = defaults;
			s->have_params = 1;
			s->table = runtable_load(s->arg, &io, err, sizeof err);
			if (!s->table) {
				cli_error("%s", err);
				rc = io ? EXIT_IO : EXIT_USAGE;
				goto out;
			}
		} else {
			rc = cli_load_params(s->arg, sets, nsets, &s->params, s->name, sizeof s->name);
			if (rc)
				goto out;
			s->have_params = 1;
			if (plot_kind_needs_run(rq.kind)) {
				rc = run_preset(s, err, sizeof err);
				if (rc) {
					cli_error("%s", err);
					goto out;
				}
			}
		}
	}

	ps = calloc(nsrc > 0 ? (size_t)nsrc : 1, sizeof *ps);
	if (!ps) {
		cli_error("out of memory");
		rc = EXIT_IO;
		goto out;
	}
	for (i = 0; i < nsrc; i++) {
		ps[i].table = src[i].table;
		ps[i].params = src[i].have_params ? &src[i].params : NULL;
		ps[i].label = i < nlabels ? labels[i] : src[i].name;
	}
	rq.src = ps;
	rq.nsrc = nsrc;
	if (rq.kind == PLOT_TIRE && sets_road_mu(sets, nsets))
		rq.tire_mu = src[0].params.mu;

	if (!rq.out_path && !rq.term) {
		if (rq.script_path) {
			/* --script alone: write the script, draw nothing. */
			rq.script_only = 1;
		} else {
			if (plot_window_available(win, sizeof win)) {
				rq.term = win;
			} else {
				struct winsize ws;
				rq.term = "dumb";
				if (rq.width == 0 && isatty(STDOUT_FILENO) &&
				    ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 &&
				    ws.ws_col >= 40 && ws.ws_row >= 15) {
					rq.width = ws.ws_col;
					rq.height = ws.ws_row - 1;
				}
			}
		}
	}
	rc = plot_render(&rq, err, sizeof err);
	if (rc)
		cli_error("%s", err);
	else if (rq.out_path && fflush(stdout) != 0) {
		cli_error("standard output: %s", strerror(errno));
		rc = EXIT_IO;
	}
out:
	if (src)
		for (i = 0; i < nsrc; i++)
			runtable_free(src[i].table);
	free(ps);
	free(src);
	free(sets);
	free(labels);
	return rc;
}
