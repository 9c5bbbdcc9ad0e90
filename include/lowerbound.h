/*
 * lowerbound.h - the one binary search of absim: in a sequence of n items
 * whose keys ascend (the recorded samples of a run, the dashboard's event
 * log), the first index whose key is >= x, or n when there is none.
 * key(set, i) is the key of item i.
 */
#ifndef ABSIM_LOWERBOUND_H
#define ABSIM_LOWERBOUND_H

#include <stddef.h>

size_t lower_bound(size_t n, double x, double (*key)(const void *set, size_t i),
                   const void *set);

#endif
