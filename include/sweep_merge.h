/*
 * sweep_merge.h - absim sweep --merge: shard files into one results file.
 */
#ifndef ABSIM_SWEEP_MERGE_H
#define ABSIM_SWEEP_MERGE_H

/* Merge the shards (any order) into out, as CSV or JSON lines.  Returns
 * 0, 1 (a case failed or was rejected), EXIT_USAGE (shards that do not
 * add up, a bad row: FILE:LINE), EXIT_IO. */
int sweep_merge(const char *out, const char *version, char **shards, int nshards,
                int json_lines);

#endif
