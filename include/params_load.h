/*
 * params_load.h - a run's parameters from a preset and its assignments,
 * the set-up every front end shares (run, show, plot, sweep, test, the
 * dashboard): resolve the preset by name or path, load it, apply the
 * "section.key=value" assignments in order, validate.
 */
#ifndef ABSIM_PARAMS_LOAD_H
#define ABSIM_PARAMS_LOAD_H

#include <stddef.h>
#include "params.h"

/* Resolve and load PRESET, apply the --set assignments in order, validate.
 * On error prints the message (report_error) and returns EXIT_USAGE, for
 * bad preset content, a bad --set and a preset file that cannot be read
 * alike (doc/interface.md: exit 2 is "usage or preset error"); 0 on
 * success.  name_out (may be NULL) gets the preset's name (file name
 * without .ini). */
int params_load(const char *preset, const char *const *sets, int nsets,
                absim_params *p, char *name_out, size_t namelen);
/* The same, then the overrides of named options (opt_sets[i], an assignment
 * "section.key=value" given as option opt_names[i], e.g. --dt-out), whose
 * errors name the option.  Every error names FILE:LINE of the key it
 * blames, or the --set / option that set it. */
int params_load_opts(const char *preset, const char *const *sets, int nsets,
                     const char *const *opt_sets, const char *const *opt_names,
                     int nopts, absim_params *p, char *name_out, size_t namelen);
/* The same without printing: the message goes into err (libabsim);
 * EXIT_USAGE, or EXIT_SIM when out of memory. */
int params_load_msg(const char *preset, const char *const *sets, int nsets,
                    const char *const *opt_sets, const char *const *opt_names, int nopts,
                    absim_params *p, char *name_out, size_t namelen, char *err, size_t errlen);

#endif
