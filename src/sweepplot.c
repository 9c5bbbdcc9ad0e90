/*
 * sweepplot.c - gnuplot bodies for the results of absim sweep; see
 * sweepplot.h.  Values are written as the table has them (the digits of the
 * run's JSON); only a --diff map computes, printed with numfmt_g.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design.h"
#include "numfmt.h"
#include "strbuf.h"
#include "sweepplot.h"

#define MAX_COLS 512


/* A gnuplot double-quoted string. */
static void b_quote(strbuf *b, const char *s)
{
	strbuf_add(b, "\"", 1);
	for (; *s; s++) {
		if (*s == '"' || *s == '\\')
			strbuf_add(b, "\\", 1);
		if ((unsigned char)*s >= 0x20)
			strbuf_add(b, s, 1);
	}
	strbuf_add(b, "\"", 1);
}

static void b_num(strbuf *b, double x)
{
	char n[NUMFMT_BUFSZ];
	numfmt_g(n, x, NUMFMT_CSV_SIG);
	strbuf_str(b, *n ? n : "NaN");
}

static void b_range(strbuf *b, const char *axis, double lo, double hi)
{
	if (isnan(lo) && isnan(hi))
		return;
	strbuf_str(b, "set ");
	strbuf_str(b, axis);
	strbuf_str(b, "range [");
	char n[NUMFMT_BUFSZ];  /* the ends exactly (9 digits made 1:1.000000000000001 empty) */
	if (!isnan(lo)) {
		numfmt_shortest(n, lo);
		strbuf_str(b, n);
	}
	strbuf_str(b, ":");
	if (!isnan(hi)) {
		numfmt_shortest(n, hi);
		strbuf_str(b, n);
	}
	strbuf_str(b, "]\n");
}

typedef struct {
	int group;              /* index of the by value              */
	double x, y;            /* y: the heatmap's second key        */
	const char *xtext, *ytext;
	const char *val;        /* the plotted column's text          */
	int ok;                 /* a number of an ok case             */
	double v;
	int line;
} entry;

static int cmp_entry(const void *pa, const void *pb)
{
	const entry *a = pa, *b = pb;
	if (a->group != b->group)
		return a->group < b->group ? -1 : 1;
	if (a->y != b->y)
		return a->y < b->y ? -1 : 1;
	if (a->x != b->x)
		return a->x < b->x ? -1 : 1;
	return a->line < b->line ? -1 : a->line > b->line;
}

static int number(const char *s, double *x)
{
	char *end;
	if (!*s)
		return -1;
	*x = strtod(s, &end);
	return *end == '\0' && isfinite(*x) ? 0 : -1;
}

typedef struct {
	const sweepplot_request *rq;
	char *err;
	size_t errlen;
	int ncols;
	char *names[MAX_COLS + 2];
	char *header;
	char **lines;           /* the rows, split in place */
	char ***cells;
	int *lineno;
	long nrows;
	int status_col;
} table;

static int fail(table *t, int rc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static int fail(table *t, int rc, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(t->err, t->errlen, fmt, ap);
	va_end(ap);
	return rc;
}

static void table_free(table *t)
{
	for (long i = 0; i < t->nrows; i++) {
		free(t->lines[i]);
		free(t->cells[i]);
	}
	free(t->lines);
	free(t->cells);
	free(t->lineno);
	free(t->header);
}

static int table_load(table *t)
{
	const char *path = t->rq->path;
	FILE *f = fopen(path, "r");
	char *line = NULL;
	size_t cap = 0;
	ssize_t n;
	int lineno = 0;
	long rcap = 0;

	if (!f)
		return fail(t, 3, "%s: %s", path, strerror(errno));
	while ((n = getline(&line, &cap, f)) >= 0) {
		lineno++;
		while (n > 0 && (line[n - 1] == '\n' || line[n - 1] == '\r'))
			line[--n] = '\0';
		if (line[0] == '#' || n == 0)
			continue;
		if (!t->header) {
			if (!(t->header = strdup(line)))
				goto nomem;
			t->ncols = design_csv_split(t->header, t->names, MAX_COLS);
			t->status_col = -1;
			for (int k = 0; k < t->ncols; k++)
				if (strcmp(t->names[k], "status") == 0 && t->status_col < 0)
					t->status_col = k;
			if (t->ncols < 3 || strcmp(t->names[0], "id") != 0 || t->status_col < 1) {
				fclose(f);
				free(line);
				return fail(t, 2, "%s:%d: not the results of absim sweep (the header "
				            "starts id, the varied keys, status, ...)", path, lineno);
			}
			continue;
		}
		if (t->nrows == rcap) {
			long nc = rcap ? 2 * rcap : 256;
			char **nl = realloc(t->lines, (size_t)nc * sizeof *nl);
			if (nl)
				t->lines = nl;
			char ***ncl = realloc(t->cells, (size_t)nc * sizeof *ncl);
			if (ncl)
				t->cells = ncl;
			int *nn = realloc(t->lineno, (size_t)nc * sizeof *nn);
			if (nn)
				t->lineno = nn;
			if (!nl || !ncl || !nn)
				goto nomem;
			rcap = nc;
		}
		char *copy = strdup(line);
		char **cells = malloc((size_t)(t->ncols + 1) * sizeof *cells);
		if (!copy || !cells) {
			free(copy);
			free(cells);
			goto nomem;
		}
		if (design_csv_split(copy, cells, t->ncols) != t->ncols) {
			free(copy);
			free(cells);
			fclose(f);
			free(line);
			return fail(t, 2, "%s:%d: not %d fields like the header", path, lineno,
			            t->ncols);
		}
		t->lines[t->nrows] = copy;
		t->cells[t->nrows] = cells;
		t->lineno[t->nrows] = lineno;
		t->nrows++;
	}
	free(line);
	if (ferror(f)) {
		fclose(f);
		return fail(t, 3, "%s: %s", path, strerror(errno ? errno : EIO));
	}
	fclose(f);
	if (!t->header)
		return fail(t, 2, "%s: no header row", path);
	if (t->nrows == 0)
		return fail(t, 2, "%s: no cases", path);
	return 0;
nomem:
	free(line);
	fclose(f);
	return fail(t, 3, "%s: %s", path, strerror(ENOMEM));
}

/* Column of name; varied: one of the keys between id and status. */
static int column(table *t, const char *opt, const char *name, int varied, int *col)
{
	for (int k = 0; k < t->ncols; k++)
		if (strcmp(t->names[k], name) == 0) {
			if (varied && !(k >= 1 && k < t->status_col))
				return fail(t, 2, "--%s %s: not a varied key of %s", opt, name,
				            t->rq->path);
			*col = k;
			return 0;
		}
	strbuf keys = { 0 };
	for (int k = 1; k < t->status_col; k++) {
		strbuf_str(&keys, k > 1 ? ", " : "");
		strbuf_str(&keys, t->names[k]);
	}
	int rc = fail(t, 2, "--%s %s: no such column in %s%s%s", opt, name, t->rq->path,
	              varied ? " (varied keys: " : "", varied ? (keys.s ? keys.s : "") : "");
	if (varied && strlen(t->err) + 2 < t->errlen)
		strcat(t->err, ")");
	free(keys.s);
	return rc;
}

/* The names of the varied keys not in use, for the duplicate message. */
static void others(table *t, const int *used, int nused, strbuf *b)
{
	for (int k = 1; k < t->status_col; k++) {
		int u = 0;
		for (int i = 0; i < nused; i++)
			u |= used[i] == k;
		if (!u) {
			strbuf_str(b, b->len ? ", " : "");
			strbuf_str(b, t->names[k]);
		}
	}
}

/* --kind iso7975 (sweepplot.h). */
static int iso_body(table *t, char **body)
{
	const sweepplot_request *rq = t->rq;
	const char *xname = rq->x ? rq->x : "mean_decel_mps2";
	static const char *const ynames[2] = { "yaw_rate_ratio_1s", "path_deviation_1s_m" };
	static const char *const ylabels[2] = { "yaw-rate ratio at 1 s", "path deviation at 1 s, m" };
	int cx = -1, cy[2] = { -1, -1 }, cabs = -1, cv = -1, cr = -1, cp = -1, rc;
	strbuf b = { 0 };
	char **groups = NULL;
	int *grp = NULL, ngroups = 0;
	long nok = 0;

	if ((rc = table_load(t)) != 0)
		return rc;
	if ((rc = column(t, "x", xname, 0, &cx)) || (rc = column(t, "y", ynames[0], 0, &cy[0])) ||
	    (rc = column(t, "y", ynames[1], 0, &cy[1])) ||
	    (rc = column(t, "by", "abs.mode", 1, &cabs)) ||
	    (rc = column(t, "by", "maneuver.speed_kph", 1, &cv)) ||
	    (rc = column(t, "by", "maneuver.radius_m", 1, &cr)) ||
	    (rc = column(t, "by", "maneuver.pedal_kgf", 1, &cp)))
		return rc;
	groups = calloc((size_t)t->nrows, sizeof *groups);
	grp = calloc((size_t)t->nrows, sizeof *grp);
	if (!groups || !grp) {
		rc = fail(t, 3, "%s", strerror(ENOMEM));
		goto out;
	}
	for (long i = 0; i < t->nrows; i++) {
		char **c = t->cells[i];
		strbuf g = { 0 };
		strbuf_str(&g, "ABS ");
		strbuf_str(&g, c[cabs]);
		strbuf_str(&g, ", ");
		strbuf_str(&g, c[cv]);
		strbuf_str(&g, " km/h, R ");
		strbuf_str(&g, c[cr]);
		strbuf_str(&g, " m");
		if (g.oom) {
			rc = fail(t, 3, "%s", strerror(ENOMEM));
			goto out;
		}
		int gi = 0;
		while (gi < ngroups && strcmp(groups[gi], g.s) != 0)
			gi++;
		if (gi == ngroups)
			groups[ngroups++] = g.s;
		else
			free(g.s);
		grp[i] = gi;
		double x;
		if (number(c[cp], &x) != 0) {
			rc = fail(t, 2, "%s:%d: maneuver.pedal_kgf = '%s' is not a number", rq->path,
			          t->lineno[i], c[cp]);
			goto out;
		}
		nok += strcmp(c[t->status_col], "ok") == 0 && number(c[cx], &x) == 0;
	}
	if (nok == 0) {
		/* gnuplot's "x range is invalid" (exit 3) otherwise */
		rc = fail(t, 2, "%s: no case to plot (no row with status ok and a number in %s)",
		          rq->path, xname);
		goto out;
	}
	strbuf_str(&b, "set grid\nset rmargin at screen 0.62\nset xlabel ");
	b_quote(&b, xname);
	strbuf_str(&b, "\n");
	b_range(&b, "x", rq->xmin, rq->xmax);
	for (int g = 0; g < ngroups; g++) {
		char name[32];
		snprintf(name, sizeof name, "$D%d", g + 1);
		strbuf_str(&b, name);
		strbuf_str(&b, " << EOD\n");
		/* rows of the group in pedal order (the file's order within a series) */
		for (long i = 0; i < t->nrows; i++) {
			if (grp[i] != g)
				continue;
			char **c = t->cells[i];
			double xv, y0, y1;
			int ok = strcmp(c[t->status_col], "ok") == 0 && number(c[cx], &xv) == 0;
			if (!ok) {
				strbuf_str(&b, "\n");
				continue;
			}
			strbuf_str(&b, c[cx]);
			strbuf_str(&b, " ");
			strbuf_str(&b, number(c[cy[0]], &y0) == 0 ? c[cy[0]] : "NaN");
			strbuf_str(&b, " ");
			strbuf_str(&b, number(c[cy[1]], &y1) == 0 ? c[cy[1]] : "NaN");
			strbuf_str(&b, "\n");
		}
		strbuf_str(&b, "EOD\n");
	}
	strbuf_str(&b, "set multiplot layout 2,1 title \"ISO 7975: braking in a turn\"\n");
	for (int panel = 0; panel < 2; panel++) {
		strbuf_str(&b, "set ylabel ");
		b_quote(&b, ylabels[panel]);
		strbuf_str(&b, "\n");
		/* one legend, beside the upper panel; both panels keep one width */
		if (panel == 0) {
			b_range(&b, "y", rq->ymin, rq->ymax);
			strbuf_str(&b, "set key outside right top\n");
		} else {
			strbuf_str(&b, "set autoscale y\nunset key\n");
		}
		strbuf_str(&b, "plot ");
		for (int g = 0; g < ngroups; g++) {
			char spec[128];
			snprintf(spec, sizeof spec, "%s$D%d using 1:%d with linespoints pt 7 ps 0.6 title ",
			         g ? ", \\\n     " : "", g + 1, 2 + panel);
			strbuf_str(&b, spec);
			b_quote(&b, groups[g]);
		}
		strbuf_str(&b, "\n");
	}
	strbuf_str(&b, "unset multiplot\n");
	if (b.oom) {
		rc = fail(t, 3, "%s", strerror(ENOMEM));
		goto out;
	}
	*body = b.s;
	b.s = NULL;
	rc = 0;
out:
	for (int g = 0; g < ngroups; g++)
		free(groups[g]);
	free(groups);
	free(grp);
	free(b.s);
	return rc;
}

int sweepplot_body(const sweepplot_request *rq, char **body, char *err, size_t errlen)
{
	table t;
	entry *e = NULL;
	char **groups = NULL;
	int ngroups = 0, rc, cx = -1, cy = -1, cv = -1, cby = -1;
	strbuf b = { 0 };
	const char *vname = rq->heatmap ? rq->z : rq->y;
	const char *vopt = rq->heatmap ? "z" : "y";

	memset(&t, 0, sizeof t);
	t.rq = rq;
	t.err = err;
	t.errlen = errlen;
	*body = NULL;
	if (rq->iso7975) {
		rc = iso_body(&t, body);
		table_free(&t);
		return rc;
	}
	if (!rq->x || !vname || (rq->heatmap && !rq->y)) {
		snprintf(err, errlen, rq->heatmap ? "--kind heatmap needs --x KEY, --y KEY and "
		         "--z METRIC" : "--kind sweep needs --x KEY and --y METRIC");
		return 2;
	}
	if (rq->diff && (!rq->heatmap || !rq->by)) {
		snprintf(err, errlen, "--diff A,B needs --kind heatmap and --by KEY");
		return 2;
	}
	if ((rc = table_load(&t)) != 0)
		goto out;
	if ((rc = column(&t, "x", rq->x, 1, &cx)) ||
	    (rq->heatmap && (rc = column(&t, "y", rq->y, 1, &cy))) ||
	    (rc = column(&t, vopt, vname, 0, &cv)) ||
	    (rq->by && (rc = column(&t, "by", rq->by, 1, &cby))))
		goto out;
	if (cx == cy || (cby >= 0 && (cby == cx || cby == cy))) {
		rc = fail(&t, 2, "--x, --y and --by must be different keys");
		goto out;
	}
	e = calloc((size_t)t.nrows, sizeof *e);
	groups = calloc((size_t)t.nrows, sizeof *groups);
	if (!e || !groups) {
		rc = fail(&t, 3, "%s", strerror(ENOMEM));
		goto out;
	}
	for (long i = 0; i < t.nrows; i++) {
		char **c = t.cells[i];
		entry *x = &e[i];
		x->line = t.lineno[i];
		x->xtext = c[cx];
		if (number(c[cx], &x->x) != 0) {
			rc = fail(&t, 2, "%s:%d: %s = '%s' is not a number", rq->path, x->line,
			          rq->x, c[cx]);
			goto out;
		}
		if (cy >= 0) {
			x->ytext = c[cy];
			if (number(c[cy], &x->y) != 0) {
				rc = fail(&t, 2, "%s:%d: %s = '%s' is not a number", rq->path, x->line,
				          rq->y, c[cy]);
				goto out;
			}
		}
		x->val = c[cv];
		x->ok = strcmp(c[t.status_col], "ok") == 0 && number(c[cv], &x->v) == 0;
		if (cv < t.status_col + 2 && number(c[cv], &x->v) != 0) {
			rc = fail(&t, 2, "--%s %s: a key or the status, not a metric", vopt, vname);
			goto out;
		}
		const char *g = cby >= 0 ? c[cby] : "";
		int gi = 0;
		while (gi < ngroups && strcmp(groups[gi], g) != 0)
			gi++;
		if (gi == ngroups)
			groups[ngroups++] = (char *)g;
		x->group = gi;
	}
	{
		long nok = 0;
		for (long i = 0; i < t.nrows; i++)
			nok += e[i].ok;
		if (nok == 0) {
			rc = fail(&t, 2, "--%s %s: no ok case of %s has a number there", vopt, vname,
			          rq->path);
			goto out;
		}
	}
	qsort(e, (size_t)t.nrows, sizeof *e, cmp_entry);
	for (long i = 1; i < t.nrows; i++)
		if (e[i].group == e[i - 1].group && e[i].x == e[i - 1].x && e[i].y == e[i - 1].y) {
			int used[3] = { cx, cy, cby };
			strbuf o = { 0 };
			others(&t, used, 3, &o);
			rc = fail(&t, 2, "%s:%d: a second case with %s = %s%s%s%s%s%s%s%s%s (first on "
			          "line %d): the table also varies %s; plot a sweep of only the keys "
			          "shown", rq->path, e[i].line, rq->x, e[i].xtext,
			          cy >= 0 ? ", " : "", cy >= 0 ? rq->y : "", cy >= 0 ? " = " : "",
			          cy >= 0 ? e[i].ytext : "", cby >= 0 ? ", " : "",
			          cby >= 0 ? rq->by : "", cby >= 0 ? " = " : "",
			          cby >= 0 ? groups[e[i].group] : "", e[i - 1].line,
			          o.s ? o.s : "no other key");
			free(o.s);
			goto out;
		}

	int ga = -1, gb = -1;
	if (rq->diff) {
		char a[256], bb[256];
		const char *comma = strchr(rq->diff, ',');
		if (!comma || comma == rq->diff || !comma[1] || strchr(comma + 1, ',')) {
			rc = fail(&t, 2, "--diff %s: expected A,B (two values of --by %s)", rq->diff,
			          rq->by);
			goto out;
		}
		snprintf(a, sizeof a, "%.*s", (int)(comma - rq->diff), rq->diff);
		snprintf(bb, sizeof bb, "%s", comma + 1);
		for (int g = 0; g < ngroups; g++) {
			if (strcmp(groups[g], a) == 0)
				ga = g;
			if (strcmp(groups[g], bb) == 0)
				gb = g;
		}
		if (ga < 0 || gb < 0 || ga == gb) {
			rc = fail(&t, 2, "--diff %s: %s takes no value '%s' in %s", rq->diff, rq->by,
			          ga < 0 ? a : bb, rq->path);
			goto out;
		}
	}

	strbuf_str(&b, "set grid\n");
	strbuf_str(&b, "set xlabel ");
	b_quote(&b, rq->x);
	strbuf_str(&b, "\n");
	b_range(&b, "x", rq->xmin, rq->xmax);
	b_range(&b, "y", rq->ymin, rq->ymax);
	if (!rq->heatmap) {
		strbuf_str(&b, "set ylabel ");
		b_quote(&b, rq->y);
		strbuf_str(&b, "\nset title ");
		strbuf tt = { 0 };
		strbuf_str(&tt, rq->y);
		strbuf_str(&tt, " against ");
		strbuf_str(&tt, rq->x);
		if (rq->by) {
			strbuf_str(&tt, ", by ");
			strbuf_str(&tt, rq->by);
		}
		b_quote(&b, tt.s ? tt.s : "");
		free(tt.s);
		strbuf_str(&b, "\nset key top right\n");
		for (int g = 0; g < ngroups; g++) {
			char name[32];
			snprintf(name, sizeof name, "$D%d", g + 1);
			strbuf_str(&b, name);
			strbuf_str(&b, " << EOD\n");
			for (long i = 0; i < t.nrows; i++) {
				if (e[i].group != g)
					continue;
				if (!e[i].ok) {
					strbuf_str(&b, "\n");        /* a gap: the line breaks here */
					continue;
				}
				strbuf_str(&b, e[i].xtext);
				strbuf_str(&b, " ");
				strbuf_str(&b, e[i].val);
				strbuf_str(&b, "\n");
			}
			strbuf_str(&b, "EOD\n");
		}
		strbuf_str(&b, "plot ");
		for (int g = 0; g < ngroups; g++) {
			char name[128];
			snprintf(name, sizeof name, "%s$D%d using 1:2 with linespoints pt 7 ps 0.5 title ",
			         g ? ", \\\n     " : "", g + 1);
			strbuf_str(&b, name);
			strbuf lt = { 0 };
			if (rq->by) {
				strbuf_str(&lt, rq->by);
				strbuf_str(&lt, " = ");
				strbuf_str(&lt, groups[g]);
			} else {
				strbuf_str(&lt, rq->y);
			}
			b_quote(&b, lt.s ? lt.s : "");
			free(lt.s);
		}
		strbuf_str(&b, "\n");
	} else {
		/* a grid: every x with every y, evenly spaced, in every map */
		long nx = 0, ny = 0;
		for (long i = 0; i < t.nrows && e[i].group == e[0].group && e[i].y == e[0].y; i++)
			nx++;
		for (long i = 0; i < t.nrows && e[i].group == e[0].group; i += nx)
			ny++;
		if (nx * ny * ngroups != t.nrows) {
			rc = fail(&t, 2, "--kind heatmap: %s is not a grid over %s and %s (every "
			          "value of one with every value of the other)", rq->path, rq->x, rq->y);
			goto out;
		}
		for (long i = 0; i < t.nrows; i++) {
			const entry *first = &e[(i / (nx * ny)) * nx * ny];
			if (e[i].x != first[i % nx].x || e[i].y != first[((i % (nx * ny)) / nx) * nx].y) {
				rc = fail(&t, 2, "--kind heatmap: %s is not a grid over %s and %s",
				          rq->path, rq->x, rq->y);
				goto out;
			}
		}
		for (int axis = 0; axis < 2; axis++) {
			long n = axis ? ny : nx, stride = axis ? nx : 1;
			if (n < 2)
				continue;
			double d0 = axis ? e[nx].y - e[0].y : e[1].x - e[0].x;
			for (long k = 1; k < n; k++) {
				double d = axis ? e[k * stride].y - e[(k - 1) * stride].y
				                : e[k].x - e[k - 1].x;
				if (fabs(d - d0) > 1e-6 * fabs(d0)) {
					rc = fail(&t, 2, "--kind heatmap: the values of %s are not evenly "
					          "spaced (a map's pixels are)", axis ? rq->y : rq->x);
					goto out;
				}
			}
		}
		int nmaps = rq->diff ? 1 : ngroups;
		strbuf_str(&b, "set ylabel ");
		b_quote(&b, rq->y);
		strbuf_str(&b, "\nset cblabel ");
		b_quote(&b, rq->z);
		strbuf_str(&b, "\nset palette rgbformulae 33,13,10\nset grid front\nset autoscale fix\n");
		strbuf_str(&b, "set key off\n");
		for (int m = 0; m < nmaps; m++) {
			char name[32];
			snprintf(name, sizeof name, "$D%d", m + 1);
			strbuf_str(&b, name);
			strbuf_str(&b, " << EOD\n");
			for (long k = 0; k < nx * ny; k++) {
				const entry *p = &e[(rq->diff ? ga : m) * nx * ny + k];
				strbuf_str(&b, p->xtext);
				strbuf_str(&b, " ");
				strbuf_str(&b, p->ytext);
				strbuf_str(&b, " ");
				if (rq->diff) {
					const entry *q = &e[gb * nx * ny + k];
					b_num(&b, p->ok && q->ok ? p->v - q->v : NAN);
				} else {
					strbuf_str(&b, p->ok ? p->val : "NaN");
				}
				strbuf_str(&b, "\n");
			}
			strbuf_str(&b, "EOD\n");
		}
		if (nmaps > 1) {
			char lay[64];
			snprintf(lay, sizeof lay, "set multiplot layout 1,%d title ", nmaps);
			strbuf_str(&b, lay);
			b_quote(&b, rq->z);
			strbuf_str(&b, "\n");
		}
		for (int m = 0; m < nmaps; m++) {
			strbuf tt = { 0 };
			if (rq->diff) {
				strbuf_str(&tt, rq->z);
				strbuf_str(&tt, ": ");
				strbuf_str(&tt, rq->by);
				strbuf_str(&tt, " = ");
				strbuf_str(&tt, groups[ga]);
				strbuf_str(&tt, " minus ");
				strbuf_str(&tt, groups[gb]);
			} else if (rq->by) {
				strbuf_str(&tt, rq->by);
				strbuf_str(&tt, " = ");
				strbuf_str(&tt, groups[m]);
			} else {
				strbuf_str(&tt, rq->z);
			}
			strbuf_str(&b, "set title ");
			b_quote(&b, tt.s ? tt.s : "");
			free(tt.s);
			char cmd[64];
			snprintf(cmd, sizeof cmd, "\nplot $D%d using 1:2:3 with image\n", m + 1);
			strbuf_str(&b, cmd);
		}
		if (nmaps > 1)
			strbuf_str(&b, "unset multiplot\n");
	}
	if (b.oom) {
		rc = fail(&t, 3, "%s", strerror(ENOMEM));
		goto out;
	}
	*body = b.s;
	b.s = NULL;
	rc = 0;
out:
	free(b.s);
	free(e);
	free(groups);
	table_free(&t);
	return rc;
}
