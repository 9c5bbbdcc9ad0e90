/*
 * design.h - the cases of a sweep (absim sweep): which preset keys vary,
 * and to what values, case by case.  Pure: no I/O except reading a --cases
 * file, no globals.
 *
 * A case is a list of assignments "section.key=value" applied, in the
 * order of the varies, after the preset and its --set overrides, through
 * the same preset layer as `absim run --set` (preset_apply_set): case i of
 * a sweep is exactly `absim run PRESET --set FIXED... --set ASSIGNMENT...`.
 * Values are kept as the text applied, so the value column of a results
 * row re-reads to exactly the value used.
 *
 * SPEC of --vary SECTION.KEY=SPEC:
 *   A:B:N        N values from A to B inclusive, equally spaced (N >= 1;
 *                N = 1 needs A = B)
 *   A:B:step=D   A, A+D, A+2D, ... up to B (D > 0, B >= A; B itself is
 *                included when it is within 1e-9 D of a step)
 *   V1,V2,...    the values as given (numbers or the words of an
 *                enumerated key: abs.mode=off,fixed,variable)
 * Generated numbers are printed with 9 significant digits (numfmt_g).
 * Every value is checked against the key table (range, words) before any
 * case runs; cross-field checks are per case (a rejected case).
 *
 * Designs, with case ids 0..count-1:
 *   grid   the Cartesian product of every vary's values; the first --vary
 *          varies slowest, the last fastest (the order of nested loops
 *          written in the order of the options).
 *   lhs    a Latin hypercube of `samples` points over the A:B ranges of the
 *          range varies (their N or step ignored), crossed with the list
 *          varies: id = combo * samples + s, where combo is the grid index
 *          of the list varies (first slowest) and s the sample.  Every list
 *          combination gets the same points.  The generator is xoshiro256**
 *          seeded through splitmix64 (Blackman and Vigna), so a seed gives
 *          the same design on every machine.
 *   cases  the rows of a CSV file: a header of section.key names, one case
 *          per row (case id = row number - 1, not counting comment lines
 *          starting with '#' or blank lines).
 * A design of more than DESIGN_CASE_CAP cases is refused unless forced.
 */
#ifndef ABSIM_DESIGN_H
#define ABSIM_DESIGN_H

#include <stddef.h>
#include <stdint.h>
#include "params.h"

#define DESIGN_CASE_CAP 1000000L     /* largest design without --force */
#define DESIGN_MAX_VARIES 64

typedef enum { DESIGN_GRID, DESIGN_LHS, DESIGN_CASES } design_kind;

typedef struct design design;

/* base: the preset with its --set overrides, against which every value is
 * checked (copied). */
design *design_new(const absim_params *base);
void design_free(design *d);                    /* NULL is a no-op */

/* Add "--vary SECTION.KEY=SPEC" (arg without the option name).  Returns 0,
 * or -2 with "--vary ARG: reason" in err. */
int design_add_vary(design *d, const char *arg, char *err, size_t errlen);

/* Read a --cases file.  Returns 0, -1 when it cannot be read ("FILE:
 * reason"), -2 for bad content ("FILE:LINE: reason"). */
int design_load_cases(design *d, const char *path, char *err, size_t errlen);

/* Fix the design: kind, and for lhs the sample count (>= 1) and seed.
 * Refuses (-2, err) a design over DESIGN_CASE_CAP unless force, an lhs
 * without a range vary, varies mixed with a cases file, or nothing to
 * vary. */
int design_expand(design *d, design_kind kind, long samples, uint64_t seed, int force,
                  char *err, size_t errlen);

long design_count(const design *d);
int design_nkeys(const design *d);
const char *design_key(const design *d, int k);   /* "section.key" */
/* The text of key k's value in case id, into buf (returns buf). */
const char *design_value(const design *d, long id, int k, char *buf, size_t len);
/* lhs: the sampled number of range vary k in case id (NaN otherwise). */
double design_lhs_number(const design *d, long id, int k);
/* The bounds of range vary k (lhs strata); 0 if k is not a range. */
int design_range(const design *d, int k, double *a, double *b);
long design_samples(const design *d);

/* Apply case id's assignments to *p.  Returns 0, or -2 with err. */
int design_apply(const design *d, long id, absim_params *p, char *err, size_t errlen);

/* FNV-1a, 64 bits, continued from h (start with DESIGN_FNV_INIT). */
#define DESIGN_FNV_INIT UINT64_C(0xcbf29ce484222325)
uint64_t design_fnv1a(uint64_t h, const void *data, size_t len);
/* The design's part of a sweep fingerprint: kind, varies, samples, seed,
 * the cases file contents; continued from h. */
uint64_t design_hash(const design *d, uint64_t h);

/* Split one CSV line (RFC 4180 quoting, no embedded newline) in place
 * into at most max fields.  Returns the field count, max + 1 when there
 * are more, DESIGN_CSV_OPEN_QUOTE when a quoted field is still open at
 * the end of the line (a field with a newline in it), or -1 for other
 * bad quoting. */
#define DESIGN_CSV_OPEN_QUOTE (-3)
int design_csv_split(char *line, char **fields, int max);

/* The generator, exposed for the tests. */
typedef struct { uint64_t s[4]; } design_rng;
void design_rng_seed(design_rng *r, uint64_t seed);   /* via splitmix64 */
uint64_t design_rng_next(design_rng *r);               /* xoshiro256**   */
double design_rng_unit(design_rng *r);                 /* [0, 1), 53 bits */
uint64_t design_rng_below(design_rng *r, uint64_t n);  /* [0, n), unbiased */

#endif
