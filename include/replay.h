/*
 * replay.h - going back to an instant of a recorded run and running on
 * from there (the dashboard's branch key).  No curses.
 *
 * A run keeps a snapshot ring (sim.h: sim_snapring, attached with
 * sim_set_snapring, a snapshot pushed after every live input change) and
 * its samples (the dashboard's ring.h record).  To branch at the recorded
 * instant t:
 *   replay_branch(s, snaps, t, sink, ctx, err, sizeof err);
 * restores into s the latest snapshot at or before t and steps s forward
 * to t with the inputs the run had (no live change lies between the
 * snapshot and t, as one was pushed at each), every sample produced going
 * to sink (the caller re-records them: they equal the recorded ones, bit
 * for bit from an exact snapshot, else to the solver's tolerance; see
 * sim.h).  Then live changes act from t on.  s must be the run the ring
 * belongs to (or a run of the same preset: sim_snapshot_restore's rule);
 * its recorder stays attached and sees the re-run part of the recording
 * grid again, so a summary rebuilt up to the snapshot's time
 * (replay_summary_upto) ends up fed exactly as the original was.
 */
#ifndef ABSIM_REPLAY_H
#define ABSIM_REPLAY_H

#include <stddef.h>
#include "ring.h"
#include "sim.h"
#include "summary.h"

/* 0, or -1 with the message in err (no snapshot at or before t, a restore
 * or solver failure, the run ending before t). *t_snap_s (may be NULL)
 * gets the time of the snapshot used. */
int replay_branch(sim *s, sim_snapring *snaps, double t_s, sim_sink_fn sink, void *ctx,
                  double *t_snap_s, char *err, size_t errlen);

/* The time of the snapshot replay_branch(.., t_s, ..) would use, NaN if
 * none. */
double replay_snapshot_time(const sim_snapring *snaps, double t_s);

/* A new summary fed with the recorded samples of rg that lie on the
 * recording grid of p (every solver.stab_dt_s from t = 0, the t = 0 sample
 * included) and at or before t_s: what the run's recorder had given it by
 * then (the final sample of an ended run, off the grid, is not among them).
 * NULL when out of memory. */
summary *replay_summary_upto(const ring *rg, const absim_params *p, double t_s);

#endif
