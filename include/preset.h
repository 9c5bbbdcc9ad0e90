/*
 * preset.h - preset files (INI, read with libinih) and --set overrides.
 *
 * Every key is in one strict table (preset.c): section, key, type, unit,
 * default, valid range, and where it lives in absim_params.  Unknown
 * sections or keys, unparsable or out-of-range values are errors, reported as
 *   FILE:LINE: message         (preset file)
 *   --set SECTION.KEY=VALUE: message   (override)
 * without the "absim: " prefix, which the front end adds.
 */
#ifndef ABSIM_PRESET_H
#define ABSIM_PRESET_H

#include <stddef.h>
#include <stdio.h>
#include "params.h"

/* Resolve a preset argument: an existing path is used as is; otherwise a
 * bundled or user preset's name is looked up as NAME.ini in the
 * directories of presetdir.h (./presets, the user's, the installed one).  Writes the
 * path into out; returns 0, or -1 (message in err) when not found. */
int preset_resolve(const char *arg, char *out, size_t outlen, char *err, size_t errlen);

/* Load defaults then the file at path into *p.  Returns 0; -1 when the file
 * cannot be read ("FILE: No such file or directory"), or -2 for a content
 * error ("FILE:LINE: unknown key 'mu_peek' in section [road]").  err gets the
 * message. */
int preset_load(const char *path, absim_params *p, char *err, size_t errlen);

/* Apply one override "section.key=value".  Returns 0 or -2 with err. */
int preset_apply_set(absim_params *p, const char *assignment, char *err, size_t errlen);

/* Cross-field checks after all overrides (dt_out a multiple of the ABS
 * period, lam_r,min <= lam_r,max, ...).  Returns 0 or -2 with err. */
int preset_validate(const absim_params *p, char *err, size_t errlen);

/* `absim show`: every parameter, "section.key = value  ; unit", in INI
 * form so the output is itself a valid preset. */
void preset_show(FILE *f, const absim_params *p);

/* `absim presets`: one line per preset found, "name  description  [origin]"
 * with origin local, user or installed (presetdir.h); a name found in an
 * earlier directory hides the later ones. */
int preset_list(FILE *f, char *err, size_t errlen);

/* Key table access, for the documentation test and the man page check. */
int preset_key_count(void);
const char *preset_key_name(int i, const char **section);

/* The names key i takes (an enumeration, a boolean's canonical on/off, the
 * tire types), space separated into buf; returns how many, 0 for a key of
 * numbers or free text. */
int preset_key_words(int i, char *buf, size_t len);

#endif
