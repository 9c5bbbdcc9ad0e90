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
#include "opts.h"
#include "outfile.h"
#include "params.h"
#include "plot.h"
#include "preset.h"
#include "record.h"
#include "runtable.h"
#include "sim.h"
#include "sweepplot.h"

enum {
	OPT_FROM = 1, OPT_KIND, OPT_LABEL, OPT_OUT, OPT_SIZE, OPT_TERM, OPT_SCRIPT, OPT_SET,
	OPT_XRANGE, OPT_YRANGE, OPT_SWX, OPT_SWY, OPT_SWZ, OPT_SWBY, OPT_SWDIFF
};

static const opts_spec plot_opts[] = {
	{ "from", 0, OPTS_VALUE, OPT_FROM, "RUN.csv",
	  "a source: a CSV written by absim run" },
	{ "kind", 0, OPTS_VALUE, OPT_KIND, "KIND",
	  "what to draw, one of the kinds above (required)" },
	{ "label", 0, OPTS_VALUE, OPT_LABEL, "TEXT",
	  "the n-th --label names the n-th source" },
	{ "out", 0, OPTS_VALUE, OPT_OUT, "FILE",
	  "write a .png, .svg or .txt file, not a window" },
	{ "size", 0, OPTS_VALUE, OPT_SIZE, "WxH", "image size in pixels, or characters for text" },
	{ "term", 0, OPTS_VALUE, OPT_TERM, "TERMINAL", "gnuplot terminal, overriding the choice by --out" },
	{ "script", 0, OPTS_VALUE, OPT_SCRIPT, "FILE.gp",
	  "keep the gnuplot script (alone: draw nothing)" },
	{ "set", 0, OPTS_VALUE, OPT_SET, "SECTION.KEY=VALUE",
	  "override a preset key of every source; repeatable" },
	{ "xrange", 0, OPTS_VALUE, OPT_XRANGE, "LO:HI", "x axis range; either end may be empty" },
	{ "yrange", 0, OPTS_VALUE, OPT_YRANGE, "LO:HI", "y axis range; either end may be empty" },
	/* --kind sweep|heatmap of absim sweep results (sweepplot.h) */
	{ "x", 0, OPTS_VALUE, OPT_SWX, "KEY", "sweep, heatmap: the varied key along x" },
	{ "y", 0, OPTS_VALUE, OPT_SWY, "METRIC|KEY",
	  "sweep: the column along y; heatmap: the varied key along y" },
	{ "z", 0, OPTS_VALUE, OPT_SWZ, "METRIC", "heatmap: the column coloured" },
	{ "by", 0, OPTS_VALUE, OPT_SWBY, "KEY",
	  "sweep: a line per value of KEY; heatmap: a map per value" },
	{ "diff", 0, OPTS_VALUE, OPT_SWDIFF, "A,B", "heatmap: one map of z(by = A) - z(by = B)" },
	OPTS_END_TABLE
};

const opts_command cli_plot_command = {
	"plot", "(PRESET | --from RUN.csv)... --kind phase|rootlocus|time|slip|path|tire|brake\n"
	"[--label TEXT]... [--out FILE.png|FILE.svg|FILE.txt] [--size WxH]\n"
	"[--term TERMINAL] [--script FILE.gp] [--set SECTION.KEY=VALUE]...\n"
	"[--xrange LO:HI] [--yrange LO:HI]\n"
	"(or) --from RESULTS.csv --kind sweep --x KEY --y METRIC [--by KEY] [--out FILE]...\n"
	"(or) --from RESULTS.csv --kind heatmap --x KEY --y KEY --z METRIC [--by KEY]\n"
	"[--diff A,B] [--out FILE]...",
	"Plot one or more presets (run here) or CSV runs with gnuplot.", plot_opts
};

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
	char row[RECORD_CSV_ROW_BUFSZ], msg[1024];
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
			         sim_strerror(st), sim_error(sm));
			rc = EXIT_SIM;
			break;
		}
	}
	sim_free(sm);
	return rc;
}

/* The road.mu the --set assignments give (the last one wins), or NaN if
 * none sets it: the preset layer applies them to a copy of the defaults
 * whose mu is NaN.  The sets have been applied to every source already, so
 * they all parse here. */
static double sets_road_mu(const char *const *sets, int nsets)
{
	absim_params p;
	char err[1024];
	int i;

	params_default(&p);
	p.mu = NAN;
	for (i = 0; i < nsets; i++)
		if (preset_apply_set(&p, sets[i], err, sizeof err) != 0)
			return NAN;
	return p.mu;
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
	sweepplot_request sp;
	int sweep_kind = 0, sweep_opts = 0;
	char *body = NULL;

	plot_request_init(&rq);
	memset(&sp, 0, sizeof sp);
	src = calloc((size_t)argc + 1, sizeof *src);
	sets = calloc((size_t)argc + 1, sizeof *sets);
	labels = calloc((size_t)argc + 1, sizeof *labels);
	if (!src || !sets || !labels) {
		cli_error("out of memory");
		rc = EXIT_IO;
		goto out;
	}

	opts_parser op;
	const char *val;
	int c;

	opts_init(&op, &cli_plot_command, argc, argv);
	while ((c = opts_next(&op, &val)) != OPTS_DONE) {
		switch (c) {
		case OPTS_HELP:
			goto out;
		case OPTS_ERROR:
			rc = EXIT_USAGE;
			goto out;
		case OPTS_POSITIONAL:
		case OPT_FROM:
			src[nsrc].arg = val;
			src[nsrc].is_csv = c == OPT_FROM;
			nsrc++;
			break;
		case OPT_KIND:
			if (strcmp(val, "sweep") == 0 || strcmp(val, "heatmap") == 0) {
				sweep_kind = 1;
				sp.heatmap = val[0] == 'h';
				have_kind = 1;
				break;
			}
			sweep_kind = 0;
			if (plot_kind_parse(val, &rq.kind) != 0) {
				cli_error("--kind %s: unknown (phase, rootlocus, time, slip, path, "
				          "tire, brake, sweep or heatmap)", val);
				rc = EXIT_USAGE;
				goto out;
			}
			have_kind = 1;
			break;
		case OPT_LABEL:
			labels[nlabels++] = val;
			break;
		case OPT_OUT:
			rq.out_path = val;
			break;
		case OPT_SIZE:
			if (parse_size(val, &rq.width, &rq.height) != 0) {
				cli_error("--size %s: expected WxH, e.g. 1000x700", val);
				rc = EXIT_USAGE;
				goto out;
			}
			break;
		case OPT_TERM:
			rq.term = val;
			break;
		case OPT_SCRIPT:
			rq.script_path = val;
			break;
		case OPT_SET:
			sets[nsets++] = val;
			break;
		case OPT_XRANGE:
		case OPT_YRANGE: {
			int x = c == OPT_XRANGE;
			if (parse_range(val, x ? &rq.xmin : &rq.ymin, x ? &rq.xmax : &rq.ymax) != 0) {
				cli_error("--%s %s: expected LO:HI (either may be empty)",
				          x ? "xrange" : "yrange", val);
				rc = EXIT_USAGE;
				goto out;
			}
			break;
		}
		case OPT_SWX: sp.x = val; sweep_opts = 1; break;
		case OPT_SWY: sp.y = val; sweep_opts = 1; break;
		case OPT_SWZ: sp.z = val; sweep_opts = 1; break;
		case OPT_SWBY: sp.by = val; sweep_opts = 1; break;
		case OPT_SWDIFF: sp.diff = val; sweep_opts = 1; break;
		}
	}
	if (sweep_opts && !sweep_kind) {
		cli_error("plot: --x, --y, --z, --by and --diff belong to --kind sweep and heatmap");
		rc = EXIT_USAGE;
		goto out;
	}
	if (!have_kind) {
		cli_error("plot: --kind is required");
		opts_usage(stderr, &cli_plot_command);
		rc = EXIT_USAGE;
		goto out;
	}
	if (nsrc == 0) {
		cli_error("plot: nothing to plot: give a PRESET or --from RUN.csv");
		opts_usage(stderr, &cli_plot_command);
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

	if (sweep_kind) {
		/* absim sweep results: one --from, drawn from its table */
		if (nsrc != 1 || !src[0].is_csv || nsets || nlabels) {
			cli_error("plot --kind %s: one --from RESULTS.csv of absim sweep (no preset, "
			          "--set or --label)", sp.heatmap ? "heatmap" : "sweep");
			rc = EXIT_USAGE;
			goto out;
		}
		sp.path = src[0].arg;
		sp.xmin = rq.xmin;
		sp.xmax = rq.xmax;
		sp.ymin = rq.ymin;
		sp.ymax = rq.ymax;
		rq.xmin = rq.xmax = rq.ymin = rq.ymax = NAN;
		rc = sweepplot_body(&sp, &body, err, sizeof err);
		if (rc) {
			cli_error("%s", err);
			goto out;
		}
		rq.body = body;
		rq.body_name = sp.heatmap ? "heatmap" : "sweep";
		goto draw;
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
	if (rq.kind == PLOT_TIRE)
		rq.tire_mu = sets_road_mu(sets, nsets);

draw:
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
	free(body);
	free(src);
	free(sets);
	free(labels);
	return rc;
}
