/*
 * ring.h - a fixed-capacity ring buffer of sim_sample: the dashboard's
 * record of the run (strip chart, eigenvalue history, CSV export, plots).
 *
 * Call order:
 *   ring *r = ring_new(capacity);          NULL when out of memory
 *   sim_advance(s, t, ring_sink, r);       ring_sink is a sim_sink_fn
 *   ring_at(r, 0) .. ring_at(r, ring_count(r) - 1), oldest first
 *   ring_clear(r);                         a new run
 *   ring_free(r);                          ring_free(NULL) is a no-op
 * When full, a push overwrites the oldest sample: the ring keeps the newest
 * ring_capacity() samples and ring_dropped() tells how many were lost.
 */
#ifndef ABSIM_RING_H
#define ABSIM_RING_H

#include <stddef.h>
#include "sim.h"

typedef struct ring ring;

/* A ring for capacity samples (capacity >= 1; 0 is taken as 1). */
ring *ring_new(size_t capacity);
void ring_free(ring *r);
void ring_clear(ring *r);

/* Copy one sample in (overwrites the oldest when full). */
void ring_push(ring *r, const sim_sample *smp);
/* The same as a sim_sink_fn: ctx is the ring. */
void ring_sink(void *ctx, const sim_sample *smp);

size_t ring_count(const ring *r);      /* samples held, <= capacity       */
size_t ring_capacity(const ring *r);
size_t ring_dropped(const ring *r);    /* overwritten since the last clear */
/* Sample i, 0 = oldest held; NULL when i >= ring_count(). */
const sim_sample *ring_at(const ring *r, size_t i);
/* The newest sample, NULL when empty. */
const sim_sample *ring_last(const ring *r);
/* Index (for ring_at) of the oldest sample with t_s >= t_s_min, or
 * ring_count() when there is none.  Samples are assumed in time order. */
size_t ring_find_time(const ring *r, double t_s_min);
/* Keep the oldest n samples (a replay that branches at sample n - 1 drops
 * the ones after it); n >= ring_count() changes nothing. */
void ring_truncate(ring *r, size_t n);

#endif
