/*
 * design.c - sweep designs: --vary specs, grid, Latin hypercube, --cases
 * files.  See design.h for the rules and the case order.
 *
 * Every value is checked by applying it to a copy of the base parameters
 * through preset_apply_set, the code path of `absim run --set`, so a value
 * the sweep accepts is one `absim run` accepts, with the same message.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design.h"
#include "linereader.h"
#include "numfmt.h"
#include "preset.h"

#define HARD_CAP 1000000000L    /* even with force: ids stay well inside long */
#define KEY_MAX 128
/* Values of a --cases column already checked: short values repeat (a
 * column of two-byte values has at most a hundred), and checking one is
 * the costly part of reading a row. */
#define VC_SLOTS 1024
#define VC_LEN 24

typedef struct {
	char key[KEY_MAX];          /* "section.key"                          */
	char *arg;                  /* the --vary argument, for messages      */
	int is_range;
	double a, b;                /* range bounds                           */
	long nvals;
	char **vals;                /* the grid values, as text               */
} vary;

struct design {
	absim_params base;
	vary v[DESIGN_MAX_VARIES];
	int nv;
	int expanded;
	design_kind kind;
	long count;
	long samples;
	uint64_t seed;
	/* lhs */
	int nrange;
	int range_of[DESIGN_MAX_VARIES];   /* vary -> column in lhs, or -1 */
	long ncombo;
	double *lhs;                       /* samples x nrange              */
	/* cases file */
	int have_cases;                    /* a --cases file was given      */
	char cases_path[ABS_PLUGIN_PATH_MAX];  /* its path: the origin of a
	                                      plugin it names (--allow-plugins) */
	char *cases_text;                  /* its bytes, for the fingerprint */
	size_t cases_len, cases_cap;
	int ncols;
	char (*cols)[KEY_MAX];
	long nrows;
	char *arena;                       /* nrows x ncols cells (cell())  */
	size_t arena_len, arena_cap;
	uint32_t *row_at;                  /* see ROW_STRIDE                */
	size_t row_at_cap;                 /* entries allocated in row_at   */
	char (*vcache)[VC_LEN];            /* ncols x VC_SLOTS checked values */
};

static void set_err(char *err, size_t len, const char *fmt, ...)
	__attribute__((format(printf, 3, 4)));

static void set_err(char *err, size_t len, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(err, len, fmt, ap);
	va_end(ap);
}

/* ---- generator: splitmix64 seeding xoshiro256** (Blackman, Vigna 2018) */

static uint64_t splitmix64(uint64_t *x)
{
	uint64_t z = (*x += UINT64_C(0x9e3779b97f4a7c15));
	z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
	z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
	return z ^ (z >> 31);
}

void design_rng_seed(design_rng *r, uint64_t seed)
{
	uint64_t x = seed;
	for (int i = 0; i < 4; i++)
		r->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k)
{
	return (x << k) | (x >> (64 - k));
}

uint64_t design_rng_next(design_rng *r)
{
	uint64_t *s = r->s;
	uint64_t result = rotl(s[1] * 5, 7) * 9;
	uint64_t t = s[1] << 17;
	s[2] ^= s[0];
	s[3] ^= s[1];
	s[1] ^= s[2];
	s[0] ^= s[3];
	s[2] ^= t;
	s[3] = rotl(s[3], 45);
	return result;
}

double design_rng_unit(design_rng *r)
{
	return (double)(design_rng_next(r) >> 11) * 0x1.0p-53;
}

uint64_t design_rng_below(design_rng *r, uint64_t n)
{
	uint64_t threshold, x;
	if (n <= 1)
		return 0;
	threshold = (0 - n) % n;        /* 2^64 mod n: reject below it */
	do
		x = design_rng_next(r);
	while (x < threshold);
	return x % n;
}

/* ---- hashing ---------------------------------------------------------- */

uint64_t design_fnv1a(uint64_t h, const void *data, size_t len)
{
	const unsigned char *p = data;
	for (size_t i = 0; i < len; i++) {
		h ^= p[i];
		h *= UINT64_C(0x100000001b3);
	}
	return h;
}

static uint64_t hash_str(uint64_t h, const char *s)
{
	return design_fnv1a(h, s, strlen(s) + 1);     /* the NUL separates */
}

uint64_t design_hash(const design *d, uint64_t h)
{
	char buf[64];
	static const char *const kinds[] = { "grid", "lhs", "cases" };

	h = hash_str(h, kinds[d->kind]);
	for (int k = 0; k < d->nv; k++)
		h = hash_str(h, d->v[k].arg);
	if (d->kind == DESIGN_LHS) {
		snprintf(buf, sizeof buf, "%ld %llu", d->samples, (unsigned long long)d->seed);
		h = hash_str(h, buf);
	}
	if (d->have_cases)
		h = design_fnv1a(h, d->cases_text, d->cases_len);
	return h;
}

/* ---- life ------------------------------------------------------------- */

design *design_new(const absim_params *base)
{
	design *d = calloc(1, sizeof *d);
	if (d)
		d->base = *base;
	return d;
}

void design_free(design *d)
{
	if (!d)
		return;
	for (int k = 0; k < d->nv; k++) {
		for (long i = 0; i < d->v[k].nvals; i++)
			free(d->v[k].vals[i]);
		free(d->v[k].vals);
		free(d->v[k].arg);
	}
	free(d->arena);
	free(d->row_at);
	free(d->vcache);
	free(d->cols);
	free(d->cases_text);
	free(d->lhs);
	free(d);
}

/* ---- checking values through the preset layer ------------------------ */

/* Apply key=value to a copy of the base.  On failure msg gets the preset
 * layer's reason without its "--set " prefix. */
static int check_value(const design *d, const char *key, const char *value,
                       char *msg, size_t len)
{
	absim_params p = d->base;
	char as[KEY_MAX + 512], e[1024];
	if ((size_t)snprintf(as, sizeof as, "%s=%s", key, value) >= sizeof as) {
		set_err(msg, len, "%s=%s: value too long", key, value);
		return -1;
	}
	if (preset_apply_set(&p, as, e, sizeof e) != 0) {
		const char *m = strncmp(e, "--set ", 6) == 0 ? e + 6 : e;
		size_t pl = strlen(as);
		if (*value == '\0' && strncmp(m, as, pl) == 0 && strncmp(m + pl, ": ", 2) == 0)
			m += pl + 2;        /* a key check: the reason alone */
		set_err(msg, len, "%s", m);
		return -1;
	}
	return 0;
}

static char *trim(char *s)
{
	size_t n;
	while (*s == ' ' || *s == '\t')
		s++;
	n = strlen(s);
	while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\r'))
		s[--n] = '\0';
	return s;
}

static int parse_num(const char *s, double *x)
{
	char *end;
	errno = 0;
	*x = strtod(s, &end);
	return end != s && *end == '\0' && isfinite(*x) ? 0 : -1;
}

static int parse_count(const char *s, long *n)
{
	char *end;
	long v;
	if (*s < '0' || *s > '9')
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (*end || errno || v < 1 || v > HARD_CAP)
		return -1;
	*n = v;
	return 0;
}

static int push_value(vary *v, long *cap, const char *text)
{
	if (v->nvals == *cap) {
		long nc = *cap ? 2 * *cap : 8;
		char **nv = realloc(v->vals, (size_t)nc * sizeof *nv);
		if (!nv)
			return -1;
		v->vals = nv;
		*cap = nc;
	}
	if (!(v->vals[v->nvals] = strdup(text)))
		return -1;
	v->nvals++;
	return 0;
}

/* A range A:B:N or A:B:step=D into v's values: 0, -1 (err), -2 (no memory). */
static int vary_range(vary *v, char *spec, long *cap, const char *arg, char *err,
                      size_t errlen)
{
	char num[NUMFMT_BUFSZ];
	char *p1 = strchr(spec, ':'), *p2;
	long n = 0;
	double step = 0;
	*p1 = '\0';
	p2 = strchr(p1 + 1, ':');
	if (!p2) {
		set_err(err, errlen, "--vary %s: a range is A:B:N or A:B:step=D", arg);
		return -1;
	}
	*p2 = '\0';
	if (parse_num(trim(spec), &v->a) || parse_num(trim(p1 + 1), &v->b)) {
		set_err(err, errlen, "--vary %s: range bounds must be numbers", arg);
		return -1;
	}
	char *third = trim(p2 + 1);
	if (strncmp(third, "step=", 5) == 0) {
		if (parse_num(trim(third + 5), &step) || !(step > 0)) {
			set_err(err, errlen, "--vary %s: step=D needs a number D > 0", arg);
			return -1;
		}
		if (v->b < v->a) {
			set_err(err, errlen, "--vary %s: A:B:step=D needs B >= A", arg);
			return -1;
		}
		double q = (v->b - v->a) / step;
		if (!(q < (double)HARD_CAP)) {
			set_err(err, errlen, "--vary %s: more than %ld values", arg, HARD_CAP);
			return -1;
		}
		n = (long)floor(q + 1e-9) + 1;
	} else if (parse_count(third, &n) != 0) {
		set_err(err, errlen, "--vary %s: N in A:B:N must be a whole number "
		        "from 1 to %ld", arg, HARD_CAP);
		return -1;
	} else if (n == 1 && v->a != v->b) {
		set_err(err, errlen, "--vary %s: one value (N = 1) needs A = B", arg);
		return -1;
	}
	if (n > DESIGN_CASE_CAP) {
		set_err(err, errlen, "--vary %s: %ld values, more than the cap of %ld",
		        arg, n, DESIGN_CASE_CAP);
		return -1;
	}
	v->is_range = 1;
	for (long i = 0; i < n; i++) {
		double x;
		if (step > 0)
			x = v->a + (double)i * step;
		else
			x = i == n - 1 ? v->b : v->a + (v->b - v->a) * (double)i / (double)(n - 1);
		numfmt_g(num, x, NUMFMT_CSV_SIG);
		if (push_value(v, cap, num) != 0)
			return -2;
	}
	return 0;
}

/* A list V1,V2,... into v's values: 0, -1 (err), -2 (no memory). */
static int vary_list(vary *v, char *spec, long *cap, const char *arg, char *err,
                     size_t errlen)
{
	char *save = NULL, *tok;
	size_t sl = strlen(spec);
	if (spec[0] == ',' || spec[sl - 1] == ',' || strstr(spec, ",,")) {
		set_err(err, errlen, "--vary %s: empty value in the list", arg);
		return -1;
	}
	for (tok = strtok_r(spec, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
		tok = trim(tok);
		if (*tok == '\0') {
			set_err(err, errlen, "--vary %s: empty value in the list", arg);
			return -1;
		}
		for (long i = 0; i < v->nvals; i++)
			if (strcmp(v->vals[i], tok) == 0) {
				set_err(err, errlen, "--vary %s: '%s' listed twice", arg, tok);
				return -1;
			}
		if (push_value(v, cap, tok) != 0)
			return -2;
	}
	return 0;
}

int design_add_vary(design *d, const char *arg, char *err, size_t errlen)
{
	char *copy = NULL, *key, *spec, *eq;
	vary *v;
	long cap = 0;
	char msg[1024];

	if (d->nv == DESIGN_MAX_VARIES) {
		set_err(err, errlen, "--vary %s: more than %d varies", arg, DESIGN_MAX_VARIES);
		return -2;
	}
	v = &d->v[d->nv];
	memset(v, 0, sizeof *v);
	if (!(copy = strdup(arg)) || !(v->arg = strdup(arg)))
		goto nomem;
	eq = strchr(copy, '=');
	if (!eq) {
		set_err(err, errlen, "--vary %s: expected SECTION.KEY=SPEC", arg);
		goto fail;
	}
	*eq = '\0';
	key = trim(copy);
	spec = trim(eq + 1);
	if (!strchr(key, '.') || strlen(key) >= KEY_MAX) {
		set_err(err, errlen, "--vary %s: expected SECTION.KEY=SPEC", arg);
		goto fail;
	}
	snprintf(v->key, sizeof v->key, "%s", key);
	for (int k = 0; k < d->nv; k++)
		if (strcmp(d->v[k].key, key) == 0) {
			set_err(err, errlen, "--vary %s: %s is already varied (--vary %s)", arg,
			        key, d->v[k].arg);
			goto fail;
		}
	/* the key itself: an empty value restores the default, so it only
	 * checks that the key exists */
	if (check_value(d, key, "", msg, sizeof msg) != 0) {
		set_err(err, errlen, "--vary %s: %s", arg, msg);
		goto fail;
	}
	if (*spec == '\0') {
		set_err(err, errlen, "--vary %s: empty SPEC (A:B:N, A:B:step=D or V1,V2,...)",
		        arg);
		goto fail;
	}
	int vr = strchr(spec, ':') ? vary_range(v, spec, &cap, arg, err, errlen)
	                           : vary_list(v, spec, &cap, arg, err, errlen);
	if (vr == -2)
		goto nomem;
	if (vr != 0)
		goto fail;
	for (long i = 0; i < v->nvals; i++)
		if (check_value(d, v->key, v->vals[i], msg, sizeof msg) != 0) {
			set_err(err, errlen, "--vary %s: %s", arg, msg);
			goto fail;
		}
	free(copy);
	d->nv++;
	return 0;
nomem:
	set_err(err, errlen, "--vary %s: %s", arg, strerror(ENOMEM));
fail:
	for (long i = 0; i < v->nvals; i++)
		free(v->vals[i]);
	free(v->vals);
	free(v->arg);
	memset(v, 0, sizeof *v);
	free(copy);
	return -2;
}

/* ---- --cases files ---------------------------------------------------- */

int design_csv_split(char *line, char **f, int max)
{
	int n = 0;
	char *r = line, *w;
	for (;;) {
		if (n == max)
			return max + 1;
		f[n] = w = r;
		if (*r == '"') {
			r++;
			for (;;) {
				if (*r == '\0')
					return DESIGN_CSV_OPEN_QUOTE;
				if (*r == '"') {
					if (r[1] == '"') {
						*w++ = '"';
						r += 2;
						continue;
					}
					r++;
					break;
				}
				*w++ = *r++;
			}
			if (*r != ',' && *r != '\0')
				return -1;
		} else {
			while (*r && *r != ',') {
				if (*r == '"')
					return -1;
				*w++ = *r++;
			}
		}
		n++;
		if (*r == '\0') {
			*w = '\0';
			return n;
		}
		*w = '\0';
		r++;
	}
}

/* The cells are kept NUL-terminated in one arena, row after row; every
 * ROW_STRIDE-th row's offset is indexed, so the index stays small
 * whatever the row count (at most LR_CASES_FILE / 2 rows). */
#define ROW_STRIDE 16

static int arena_add(design *d, const char *s)
{
	size_t n = strlen(s) + 1;
	if (d->arena_len + n > d->arena_cap) {
		size_t nc = 2 * (d->arena_cap + n);
		char *a = realloc(d->arena, nc);
		if (!a)
			return -1;
		d->arena = a;
		d->arena_cap = nc;
	}
	memcpy(d->arena + d->arena_len, s, n);
	d->arena_len += n;
	return 0;
}

static const char *cell(const design *d, long row, int k)
{
	const char *p = d->arena + d->row_at[row / ROW_STRIDE];
	for (long skip = (row % ROW_STRIDE) * d->ncols + k; skip > 0; skip--)
		p += strlen(p) + 1;
	return p;
}

/* The header: section.key names, each a key of the preset, none twice. */
static int cases_header(design *d, char **fields, int nf, const char *path, long lineno,
                        char *err, size_t errlen)
{
	char msg[1024];
	if (nf > DESIGN_MAX_VARIES) {
		set_err(err, errlen, "%s:%ld: more than %d columns", path, lineno, DESIGN_MAX_VARIES);
		return -2;
	}
	d->cols = calloc((size_t)nf, sizeof *d->cols);
	if (!d->cols) {
		set_err(err, errlen, "%s: %s", path, strerror(ENOMEM));
		return -1;
	}
	for (int k = 0; k < nf; k++) {
		char *name = trim(fields[k]);
		if (!strchr(name, '.') || strlen(name) >= KEY_MAX) {
			set_err(err, errlen, "%s:%ld: column %d: '%s' is not a section.key name", path,
			        lineno, k + 1, name);
			return -2;
		}
		if (check_value(d, name, "", msg, sizeof msg) != 0) {
			set_err(err, errlen, "%s:%ld: column %d: %s", path, lineno, k + 1, msg);
			return -2;
		}
		for (int j = 0; j < k; j++)
			if (strcmp(d->cols[j], name) == 0) {
				set_err(err, errlen, "%s:%ld: column %d: %s repeats column %d", path,
				        lineno, k + 1, name, j + 1);
				return -2;
			}
		snprintf(d->cols[k], KEY_MAX, "%s", name);
	}
	d->ncols = nf;
	d->vcache = calloc((size_t)nf * VC_SLOTS, sizeof *d->vcache);  /* none: no cache */
	return 0;
}

/* A case row: every value checked, then kept in the arena. */
static int cases_row(design *d, char **fields, int nf, const char *path, long lineno,
                     char *err, size_t errlen)
{
	char msg[1024];
	if (nf != d->ncols) {
		set_err(err, errlen, "%s:%ld: %d fields, the header has %d", path, lineno, nf,
		        d->ncols);
		return -2;
	}
	if (d->nrows >= HARD_CAP) {
		set_err(err, errlen, "%s:%ld: more than %ld cases", path, lineno, HARD_CAP);
		return -2;
	}
	for (int k = 0; k < nf; k++) {
		fields[k] = trim(fields[k]);
		char *slot = NULL;
		size_t vl = strlen(fields[k]);
		if (d->vcache && vl < VC_LEN) {
			uint64_t h = design_fnv1a(1469598103934665603ULL, fields[k], vl);
			slot = d->vcache[(size_t)k * VC_SLOTS + h % VC_SLOTS];
			if (slot[0] == '\1' && strcmp(slot + 1, fields[k]) == 0)
				continue;
		}
		if (check_value(d, d->cols[k], fields[k], msg, sizeof msg) != 0) {
			set_err(err, errlen, "%s:%ld: %s", path, lineno, msg);
			return -2;
		}
		if (slot && vl + 1 < VC_LEN) {
			slot[0] = '\1';
			memcpy(slot + 1, fields[k], vl + 1);
		}
	}
	if (d->nrows % ROW_STRIDE == 0) {
		size_t need = (size_t)(d->nrows / ROW_STRIDE) + 1;
		if (need > d->row_at_cap) {
			/* geometric growth: linear steps made loading n rows
			 * quadratic where realloc copies (ASan's always does) */
			size_t nc = 2 * need;
			uint32_t *ix = realloc(d->row_at, nc * sizeof *ix);
			if (!ix)
				goto nomem;
			d->row_at = ix;
			d->row_at_cap = nc;
		}
		d->row_at[d->nrows / ROW_STRIDE] = (uint32_t)d->arena_len;
	}
	for (int k = 0; k < nf; k++)
		if (arena_add(d, fields[k]) != 0)
			goto nomem;
	d->nrows++;
	return 0;
nomem:
	set_err(err, errlen, "%s: %s", path, strerror(ENOMEM));
	return -1;
}

/* Keep a line's bytes as they were in the file, for the fingerprint. */
static int keep_text(design *d, const linereader *r, const char *line, size_t n)
{
	size_t add = n + (size_t)r->cr + (size_t)r->newline;
	if (d->cases_len + add > d->cases_cap) {
		size_t nc = 2 * (d->cases_cap + add);
		char *t = realloc(d->cases_text, nc);
		if (!t)
			return -1;
		d->cases_text = t;
		d->cases_cap = nc;
	}
	memcpy(d->cases_text + d->cases_len, line, n);
	d->cases_len += n;
	if (r->cr)
		d->cases_text[d->cases_len++] = '\r';
	if (r->newline)
		d->cases_text[d->cases_len++] = '\n';
	return 0;
}

int design_load_cases(design *d, const char *path, char *err, size_t errlen)
{
	linereader r;
	char *line, *fields[DESIGN_MAX_VARIES + 2];
	size_t n;
	int got, rc = 0;

	if (d->have_cases) {
		set_err(err, errlen, "%s: only one --cases file", path);
		return -2;
	}
	d->have_cases = 1;
	snprintf(d->cases_path, sizeof d->cases_path, "%.*s", (int)sizeof d->cases_path - 1, path);
	if (lr_open(&r, path, LR_ROW_MAX, LR_CASES_FILE) != 0) {
		set_err(err, errlen, "%s", r.err);
		return -1;
	}
	while (rc == 0 && (got = lr_next(&r, &line, &n)) > 0) {
		if (keep_text(d, &r, line, n) != 0) {
			set_err(err, errlen, "%s: %s", path, strerror(ENOMEM));
			rc = -1;
			break;
		}
		/* a UTF-8 byte-order mark (a spreadsheet's "CSV UTF-8") is skipped */
		if (r.lineno == 1 && strncmp(line, "\xEF\xBB\xBF", 3) == 0)
			line += 3;
		char *s = trim(line);
		if (*s == '\0' || *s == '#')
			continue;
		int nf = design_csv_split(s, fields, DESIGN_MAX_VARIES);
		if (nf == DESIGN_CSV_OPEN_QUOTE) {
			set_err(err, errlen, "%s:%ld: a quoted field runs past the end of the line "
			        "(fields with newlines are not read: no key's value holds one)",
			        path, r.lineno);
			rc = -2;
		} else if (nf < 0) {
			set_err(err, errlen, "%s:%ld: bad quoting", path, r.lineno);
			rc = -2;
		} else if (!d->cols) {
			rc = cases_header(d, fields, nf, path, r.lineno, err, errlen);
		} else {
			rc = cases_row(d, fields, nf, path, r.lineno, err, errlen);
		}
	}
	if (rc == 0 && got < 0) {
		set_err(err, errlen, "%s", r.err);
		rc = r.io ? -1 : -2;
	}
	if (rc == 0 && !d->cols) {
		set_err(err, errlen, "%s:%ld: no header line (section.key names)", path,
		        r.lineno ? r.lineno : 1);
		rc = -2;
	}
	if (rc == 0 && d->nrows == 0) {
		set_err(err, errlen, "%s:%ld: no cases after the header", path, r.lineno);
		rc = -2;
	}
	lr_close(&r);
	/* a message quoting the file shows its control characters as '?' */
	for (unsigned char *p = (unsigned char *)err; rc != 0 && *p; p++)
		if (*p < 0x20 || *p == 0x7f)
			*p = '?';
	return rc;
}

/* ---- expansion -------------------------------------------------------- */

static int product(long a, long b, long limit, long *out)
{
	if (a > 0 && b > limit / a)
		return -1;
	*out = a * b;
	return 0;
}

/* The hypercube's points: each range's strata shuffled (Fisher-Yates),
 * a uniform draw within each.  0, or -2 with err. */
static int lhs_points(design *d, long samples, uint64_t seed, char *err, size_t errlen)
{
	long *perm = malloc((size_t)samples * sizeof *perm);
	design_rng r;
	if (!perm) {
		set_err(err, errlen, "--samples %ld: %s", samples, strerror(ENOMEM));
		return -2;
	}
	design_rng_seed(&r, seed);
	for (int k = 0; k < d->nv; k++) {
		int c = d->range_of[k];
		if (c < 0)
			continue;
		for (long i = 0; i < samples; i++)
			perm[i] = i;
		for (long i = samples - 1; i > 0; i--) {     /* Fisher-Yates */
			long j = (long)design_rng_below(&r, (uint64_t)i + 1);
			long t = perm[i];
			perm[i] = perm[j];
			perm[j] = t;
		}
		for (long s = 0; s < samples; s++) {
			double u = ((double)perm[s] + design_rng_unit(&r)) / (double)samples;
			d->lhs[s * d->nrange + c] = d->v[k].a + u * (d->v[k].b - d->v[k].a);
		}
	}
	free(perm);
	return 0;
}

int design_expand(design *d, design_kind kind, long samples, uint64_t seed, int force,
                  char *err, size_t errlen)
{
	long count = 1;
	long cap = force ? HARD_CAP : DESIGN_CASE_CAP;
	const char *why = force ? "the hard limit" : "the cap (--force to go past it)";

	d->kind = kind;
	d->samples = samples;
	d->seed = seed;
	if (d->have_cases && d->nv > 0) {
		set_err(err, errlen, "--cases and --vary cannot be combined (put the varied "
		        "keys in the file's columns)");
		return -2;
	}
	if (kind == DESIGN_CASES) {
		if (!d->cols) {
			set_err(err, errlen, "no --cases file");
			return -2;
		}
		d->count = d->nrows;
		if (d->count > cap) {
			set_err(err, errlen, "%ld cases: more than %ld, %s", d->count, cap, why);
			return -2;
		}
		d->expanded = 1;
		return 0;
	}
	if (d->nv == 0) {
		set_err(err, errlen, "nothing to vary: give --vary SECTION.KEY=SPEC or --cases FILE");
		return -2;
	}
	if (kind == DESIGN_GRID) {
		for (int k = 0; k < d->nv; k++)
			if (product(count, d->v[k].nvals, cap, &count) != 0) {
				set_err(err, errlen, "the grid has more than %ld cases, %s", cap, why);
				return -2;
			}
		d->count = count;
		d->expanded = 1;
		return 0;
	}
	/* lhs */
	if (samples < 1) {
		set_err(err, errlen, "--design lhs needs --samples N (N >= 1)");
		return -2;
	}
	d->nrange = 0;
	d->ncombo = 1;
	for (int k = 0; k < d->nv; k++) {
		if (d->v[k].is_range) {
			d->range_of[k] = d->nrange++;
		} else {
			d->range_of[k] = -1;
			if (product(d->ncombo, d->v[k].nvals, cap, &d->ncombo) != 0)
				goto too_many;
		}
	}
	if (d->nrange == 0) {
		set_err(err, errlen, "--design lhs needs at least one range vary (A:B:N)");
		return -2;
	}
	if (product(d->ncombo, samples, cap, &count) != 0)
		goto too_many;
	if ((size_t)samples > SIZE_MAX / sizeof(double) / (size_t)d->nrange ||
	    !(d->lhs = malloc((size_t)samples * (size_t)d->nrange * sizeof(double)))) {
		set_err(err, errlen, "--samples %ld: %s", samples, strerror(ENOMEM));
		return -2;
	}
	if (lhs_points(d, samples, seed, err, errlen) != 0)
		return -2;
	d->count = count;
	d->expanded = 1;
	return 0;
too_many:
	set_err(err, errlen, "the design has more than %ld cases, %s", cap, why);
	return -2;
}

/* ---- access ----------------------------------------------------------- */

long design_count(const design *d)
{
	return d->expanded ? d->count : 0;
}

long design_samples(const design *d)
{
	return d->kind == DESIGN_LHS ? d->samples : 0;
}

int design_nkeys(const design *d)
{
	return d->kind == DESIGN_CASES ? d->ncols : d->nv;
}

const char *design_key(const design *d, int k)
{
	if (k < 0 || k >= design_nkeys(d))
		return NULL;
	return d->kind == DESIGN_CASES ? d->cols[k] : d->v[k].key;
}

/* The value index of list/grid vary k in case id. */
static long digit(const design *d, long id, int k)
{
	long rest = d->kind == DESIGN_LHS ? id / d->samples : id;
	for (int j = d->nv - 1; j >= 0; j--) {
		if (d->kind == DESIGN_LHS && d->range_of[j] >= 0)
			continue;
		long q = rest % d->v[j].nvals;
		if (j == k)
			return q;
		rest /= d->v[j].nvals;
	}
	return 0;
}

double design_lhs_number(const design *d, long id, int k)
{
	if (d->kind != DESIGN_LHS || k < 0 || k >= d->nv || d->range_of[k] < 0 ||
	    id < 0 || id >= d->count)
		return NAN;
	return d->lhs[(id % d->samples) * d->nrange + d->range_of[k]];
}

int design_range(const design *d, int k, double *a, double *b)
{
	if (d->kind == DESIGN_CASES || k < 0 || k >= d->nv || !d->v[k].is_range)
		return 0;
	*a = d->v[k].a;
	*b = d->v[k].b;
	return 1;
}

const char *design_value(const design *d, long id, int k, char *buf, size_t len)
{
	char num[NUMFMT_BUFSZ];
	buf[0] = '\0';
	if (id < 0 || id >= design_count(d) || k < 0 || k >= design_nkeys(d))
		return buf;
	if (d->kind == DESIGN_CASES) {
		snprintf(buf, len, "%s", cell(d, id, k));
	} else if (d->kind == DESIGN_LHS && d->range_of[k] >= 0) {
		numfmt_g(num, design_lhs_number(d, id, k), NUMFMT_CSV_SIG);
		snprintf(buf, len, "%s", num);
	} else {
		snprintf(buf, len, "%s", d->v[k].vals[digit(d, id, k)]);
	}
	return buf;
}

int design_apply(const design *d, long id, absim_params *p, char *err, size_t errlen)
{
	char val[1024], as[KEY_MAX + 1100], e[1200];
	for (int k = 0; k < design_nkeys(d); k++) {
		snprintf(as, sizeof as, "%s=%s", design_key(d, k),
		         design_value(d, id, k, val, sizeof val));
		if (preset_apply_set(p, as, e, sizeof e) != 0) {
			set_err(err, errlen, "%s", e);
			return -2;
		}
	}
	/* a plugin a cases file names comes from that file, not the command line */
	if (d->have_cases && p->abs.plugin[0] && !p->abs.plugin_from[0])
		for (int k = 0; k < design_nkeys(d); k++)
			if (strcmp(design_key(d, k), "abs.plugin") == 0)
				snprintf(p->abs.plugin_from, sizeof p->abs.plugin_from, "%s",
				         d->cases_path);
	return 0;
}
