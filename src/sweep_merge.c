/*
 * sweep_merge.c - absim sweep --merge (sweep_merge.h).
 *
 * The merge streams: a shard K/N holds the ids with id mod N = K in
 * increasing order (a sweep writes them sorted), so the merged file is
 * written by taking case id from shard id mod N, one row at a time.  What
 * it holds is one row per shard (each read by the bounded line reader),
 * whatever the number of rows.  Every row is checked as it is taken: a
 * complete line, the expected id, as many fields as the header.
 *
 * A shard's metadata (fingerprint, cases, K/N, command) is read from its
 * SHARD.meta.json, or, in a file of the previous format, from its leading
 * comment lines.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "absim.h"      /* EXIT_USAGE, EXIT_IO */
#include "design.h"
#include "linereader.h"
#include "outfile.h"
#include "report.h"
#include "sweep_merge.h"
#include "sweep_out.h"

typedef struct {
	const char *path;
	linereader r;
	sweep_meta m;
	char *header;           /* its header line, without the newline */
	int nfields;            /* of the header */
	long next;              /* the id its next row must have */
} shard_in;

/* Fields of a line (RFC 4180 quoting, no newline in a field). */
static int count_fields(const char *line)
{
	char *copy, *f[SWEEP_MAX_FIELDS];
	int n = sweep_split_row(line, &copy, f, SWEEP_MAX_FIELDS);
	free(copy);
	return n;
}

/* Open a shard and read its metadata and header. */
static int shard_open(shard_in *s, const char *path)
{
	char err[4400], *line;
	size_t n;
	int got, meta;
	memset(s, 0, sizeof *s);
	s->path = path;
	s->r.fd = -1;
	meta = sweep_meta_read(path, &s->m, err, sizeof err);
	if (meta < 0) {
		report_error("%s", err);
		return meta == -1 ? EXIT_IO : EXIT_USAGE;
	}
	if (!meta)
		s->m.cases = -1;
	if (lr_open(&s->r, path, LR_ROW_MAX, UINT64_MAX) != 0) {
		report_error("%s", s->r.err);
		return EXIT_IO;
	}
	while ((got = lr_next(&s->r, &line, &n)) > 0 && line[0] == '#')
		if (!meta)
			sweep_meta_comment(line, &s->m);   /* the previous format */
	if (got < 0) {
		report_error("%s", s->r.err);
		return s->r.io ? EXIT_IO : EXIT_USAGE;
	}
	if (got == 0) {
		report_error("%s: no header row", path);
		return EXIT_USAGE;
	}
	if (!*s->m.fingerprint || s->m.cases < 0 || s->m.shard_n < 1 || s->m.shard_k < 0 ||
	    s->m.shard_k >= s->m.shard_n) {
		report_error("%s:%ld: not a shard file of absim sweep --shard (no %s.meta.json "
		          "with its shard, nor '# fingerprint:', '# cases:' or '# shard: K/N' "
		          "lines)", path, s->r.lineno, path);
		return EXIT_USAGE;
	}
	if (!(s->header = strdup(line))) {
		report_error("%s", strerror(ENOMEM));
		return EXIT_IO;
	}
	s->nfields = count_fields(line);
	s->next = s->m.shard_k;
	return 0;
}

/* The shards of one sweep, each once, none missing; by[k] is shard k/N. */
static int shards_match(shard_in *sh, int n, shard_in **by)
{
	const sweep_meta *m0 = &sh[0].m;
	for (int s = 0; s < n; s++) {
		const sweep_meta *m = &sh[s].m;
		if (strcmp(m->fingerprint, m0->fingerprint) != 0) {
			report_error("%s: fingerprint %s differs from %s's %s: shards of different "
			          "sweeps cannot be merged", sh[s].path, m->fingerprint, sh[0].path,
			          m0->fingerprint);
			return EXIT_USAGE;
		}
		if (m->shard_n != m0->shard_n || m->cases != m0->cases ||
		    strcmp(sh[s].header, sh[0].header) != 0) {
			report_error("%s: shard %d/%d of %ld cases does not match %s (shards of %d)",
			          sh[s].path, m->shard_k, m->shard_n, m->cases, sh[0].path,
			          m0->shard_n);
			return EXIT_USAGE;
		}
		if (by[m->shard_k]) {
			report_error("%s: shard %d/%d given twice (also %s)", sh[s].path, m->shard_k,
			          m->shard_n, by[m->shard_k]->path);
			return EXIT_USAGE;
		}
		by[m->shard_k] = &sh[s];
	}
	for (int k = 0; k < m0->shard_n; k++)
		if (!by[k]) {
			report_error("sweep --merge: shard %d/%d is missing (cases %d, %d, ... of %ld)",
			          k, m0->shard_n, k, k + m0->shard_n, m0->cases);
			return EXIT_USAGE;
		}
	return 0;
}

/* The next row of shard s, which must be case id.  *bad counts a case
 * that did not end "ok" (status is field status_at). */
static int take_row(shard_in *s, long id, int status_at, char **row, long *bad)
{
	char *line, *end;
	size_t n;
	int got = lr_next(&s->r, &line, &n);
	if (got < 0) {
		report_error("%s", s->r.err);
		return s->r.io ? EXIT_IO : EXIT_USAGE;
	}
	if (got == 0) {
		report_error("sweep --merge: case %ld is in no shard file (%s ends at line %ld)", id,
		          s->path, s->r.lineno);
		return EXIT_USAGE;
	}
	if (!s->r.newline) {
		report_error("%s:%ld: incomplete last line", s->path, s->r.lineno);
		return EXIT_USAGE;
	}
	long got_id = strtol(line, &end, 10);
	if (end == line || *end != ',' || got_id != id) {
		report_error("%s:%ld: not the row of case %ld (shard %d/%d holds its ids in "
		          "increasing order, each once)", s->path, s->r.lineno, id, s->m.shard_k,
		          s->m.shard_n);
		return EXIT_USAGE;
	}
	char *copy, *f[SWEEP_MAX_FIELDS];
	int nf = sweep_split_row(line, &copy, f, SWEEP_MAX_FIELDS);
	if (nf != s->nfields) {
		free(copy);
		report_error("%s:%ld: %d fields, the header has %d", s->path, s->r.lineno,
		          nf < 0 ? 0 : nf, s->nfields);
		return EXIT_USAGE;
	}
	if (status_at > 0 && status_at < nf && strcmp(f[status_at], "ok") != 0)
		(*bad)++;
	free(copy);
	*row = line;            /* without its newline */
	return 0;
}

/* The merged rows, in id order, into o. */
static int write_rows(shard_in **by, const sweep_meta *m, FILE *o, int json_lines,
                      long *bad)
{
	char *hc = strdup(by[0]->header), *names[SWEEP_MAX_FIELDS], *row;
	int nn = hc ? design_csv_split(hc, names, SWEEP_MAX_FIELDS) : -1, status_at = -1;
	strbuf b = { 0 };
	int rc = 0;
	if (nn < 1 || nn > SWEEP_MAX_FIELDS) {
		free(hc);
		report_error("%s:%ld: bad header row", by[0]->path, by[0]->r.lineno);
		return hc ? EXIT_USAGE : EXIT_IO;
	}
	for (int i = 0; i < nn; i++)
		if (strcmp(names[i], "status") == 0)
			status_at = i;
	if (!json_lines)
		fprintf(o, "%s\n", by[0]->header);
	for (long id = 0; id < m->cases && rc == 0; id++) {
		rc = take_row(by[id % m->shard_n], id, status_at, &row, bad);
		if (rc)
			break;
		if (json_lines) {
			b.len = 0;
			sweep_json_row(&b, names, nn, row);
			if (b.oom) {
				report_error("%s", strerror(ENOMEM));
				rc = EXIT_IO;
			} else {
				fputs(b.s, o);
			}
		} else {
			fprintf(o, "%s\n", row);
		}
	}
	for (int k = 0; k < m->shard_n && rc == 0; k++) {
		char *line;
		size_t n;
		int got = lr_next(&by[k]->r, &line, &n);
		if (got != 0) {
			report_error("%s:%ld: %s", by[k]->path, by[k]->r.lineno + (got < 0),
			          got < 0 ? by[k]->r.err : "a row past the shard's last case");
			rc = got < 0 && by[k]->r.io ? EXIT_IO : EXIT_USAGE;
		}
	}
	free(b.s);
	free(hc);
	return rc;
}

int sweep_merge(const char *out, const char *version, char **shards, int nshards,
                int json_lines)
{
	shard_in *sh;
	shard_in **by = NULL;
	int rc = 0, opened = 0;
	long bad = 0;
	char err[4400];
	outfile *o = NULL;

	if (nshards < 1) {
		report_error("sweep --merge %s: no shard files given", out);
		return EXIT_USAGE;
	}
	sh = calloc((size_t)nshards, sizeof *sh);
	if (!sh) {
		report_error("%s", strerror(ENOMEM));
		return EXIT_IO;
	}
	for (; opened < nshards && rc == 0; opened++)
		rc = shard_open(&sh[opened], shards[opened]);
	if (rc == 0 && !(by = calloc((size_t)sh[0].m.shard_n, sizeof *by))) {
		report_error("%s", strerror(ENOMEM));
		rc = EXIT_IO;
	}
	if (rc == 0)
		rc = shards_match(sh, nshards, by);
	if (rc == 0 && !(o = outfile_open(out, err, sizeof err))) {
		report_error("%s", err);
		rc = EXIT_IO;
	}
	if (rc == 0)
		rc = write_rows(by, &sh[0].m, outfile_stream(o), json_lines, &bad);
	if (o && rc != 0)
		outfile_abort(o);
	if (rc == 0 && outfile_commit(o, err, sizeof err) != 0) {
		report_error("%s", err);
		rc = EXIT_IO;
	}
	if (rc == 0) {
		sweep_meta m = sh[0].m;
		snprintf(m.version, sizeof m.version, "%s", version);
		m.shard_k = m.shard_n = 0;
		m.json_lines = json_lines;
		if (sweep_meta_write(out, &m, err, sizeof err) != 0) {
			report_error("%s", err);
			rc = EXIT_IO;
		}
	}
	for (int s = 0; s < opened; s++) {
		lr_close(&sh[s].r);
		sweep_meta_free(&sh[s].m);
		free(sh[s].header);
	}
	free(sh);
	free(by);
	return rc ? rc : bad ? 1 : 0;
}
