/*
 * monoclock.h - the one monotonic clock of absim: seconds since an
 * arbitrary fixed instant (CLOCK_MONOTONIC), for wall times, timeouts and
 * the dashboard's pacing; never the simulated time.
 */
#ifndef ABSIM_MONOCLOCK_H
#define ABSIM_MONOCLOCK_H

double monoclock_s(void);

#endif
