/*
 * monoclock.c - the one monotonic clock (monoclock.h).
 */
#include <time.h>

#include "monoclock.h"

double monoclock_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
