/*
 * params_load.c - params_load (params_load.h).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "absim.h"
#include "params_load.h"
#include "preset.h"
#include "report.h"

static void preset_name_of(const char *path, char *out, size_t len)
{
	const char *b = strrchr(path, '/');
	b = b ? b + 1 : path;
	snprintf(out, len, "%s", b);
	size_t n = strlen(out);
	if (n > 4 && strcmp(out + n - 4, ".ini") == 0)
		out[n - 4] = 0;
}

int params_load_opts(const char *preset, const char *const *sets, int nsets,
                     const char *const *opt_sets, const char *const *opt_names,
                     int nopts, absim_params *p, char *name_out, size_t namelen)
{
	char path[4096], err[1024];
	preset_origin *o = malloc(sizeof *o);
	int rc = EXIT_USAGE;

	if (!o) {
		report_error("out of memory");
		return EXIT_SIM;
	}
	if (preset_resolve(preset, path, sizeof path, err, sizeof err) != 0)
		goto fail;
	if (preset_load_origin(path, p, o, err, sizeof err) != 0)
		goto fail;
	for (int i = 0; i < nsets; i++)
		if (preset_apply_override(p, sets[i], NULL, o, err, sizeof err) != 0)
			goto fail;
	for (int i = 0; i < nopts; i++)
		if (preset_apply_override(p, opt_sets[i], opt_names[i], o, err, sizeof err) != 0)
			goto fail;
	if (preset_validate_origin(p, o, err, sizeof err) != 0)
		goto fail;
	if (name_out)
		preset_name_of(path, name_out, namelen);
	free(o);
	return 0;
fail:
	report_error("%s", err);
	free(o);
	return rc;
}

int params_load(const char *preset, const char *const *sets, int nsets,
                absim_params *p, char *name_out, size_t namelen)
{
	return params_load_opts(preset, sets, nsets, NULL, NULL, 0, p, name_out, namelen);
}
