/*
 * ring.c - ring buffer of sim_sample (see ring.h).  Invariant: the samples
 * held are buf[(head + i) % cap] for i in [0, count), oldest first.
 */
#include <stdlib.h>
#include "ring.h"
#include "lowerbound.h"

struct ring {
	sim_sample *buf;
	size_t cap;
	size_t head;      /* index of the oldest sample */
	size_t count;
	size_t dropped;
};

ring *ring_new(size_t capacity)
{
	ring *r;

	if (capacity == 0)
		capacity = 1;
	r = calloc(1, sizeof *r);
	if (!r)
		return NULL;
	r->buf = malloc(capacity * sizeof *r->buf);
	if (!r->buf) {
		free(r);
		return NULL;
	}
	r->cap = capacity;
	return r;
}

void ring_free(ring *r)
{
	if (!r)
		return;
	free(r->buf);
	free(r);
}

void ring_clear(ring *r)
{
	r->head = 0;
	r->count = 0;
	r->dropped = 0;
}

void ring_push(ring *r, const sim_sample *smp)
{
	if (r->count < r->cap) {
		r->buf[(r->head + r->count) % r->cap] = *smp;
		r->count++;
	} else {
		r->buf[r->head] = *smp;
		r->head = (r->head + 1) % r->cap;
		r->dropped++;
	}
}

void ring_sink(void *ctx, const sim_sample *smp)
{
	ring_push(ctx, smp);
}

size_t ring_count(const ring *r)
{
	return r->count;
}

size_t ring_capacity(const ring *r)
{
	return r->cap;
}

size_t ring_dropped(const ring *r)
{
	return r->dropped;
}

const sim_sample *ring_at(const ring *r, size_t i)
{
	if (i >= r->count)
		return NULL;
	return &r->buf[(r->head + i) % r->cap];
}

const sim_sample *ring_last(const ring *r)
{
	return r->count ? ring_at(r, r->count - 1) : NULL;
}

static double ring_time(const void *r, size_t i)
{
	return ring_at(r, i)->t_s;
}

size_t ring_find_time(const ring *r, double t_s_min)
{
	return lower_bound(r->count, t_s_min, ring_time, r);
}

void ring_truncate(ring *r, size_t n)
{
	if (n < r->count)
		r->count = n;
}
