/*
 * lowerbound.c - the one binary search (lowerbound.h).  Invariant: every
 * index below lo has a key < x, every index from hi on a key >= x.
 */
#include "lowerbound.h"

size_t lower_bound(size_t n, double x, double (*key)(const void *set, size_t i),
                   const void *set)
{
	size_t lo = 0, hi = n;

	while (lo < hi) {
		size_t mid = lo + (hi - lo) / 2;

		if (key(set, mid) < x)
			lo = mid + 1;
		else
			hi = mid;
	}
	return lo;
}
