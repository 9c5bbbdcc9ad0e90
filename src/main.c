/*
 * main.c - option parsing and dispatch to the commands of cli.h.
 */
#include <stdio.h>
#include <string.h>

#include "cli.h"

#ifndef ABSIM_VERSION
#define ABSIM_VERSION "dev"
#endif

static const char usage[] =
	"usage: absim run  PRESET [--set SECTION.KEY=VALUE]... [--csv FILE|-] [--json FILE|-]\n"
	"                  [--dt-out SECONDS] [--quiet]\n"
	"       absim tui  [PRESET] [--set SECTION.KEY=VALUE]...\n"
	"       absim plot (PRESET | --from RUN.csv)... --kind phase|rootlocus|time|slip|path|tire|brake\n"
	"                  [--label TEXT]... [--out FILE.png|FILE.svg|FILE.txt] [--size WxH]\n"
	"                  [--term TERMINAL] [--script FILE.gp] [--set SECTION.KEY=VALUE]...\n"
	"       absim sweep PRESET [--vary SECTION.KEY=SPEC]... --out RESULTS.csv [-j N] ...\n"
	"       absim sweep --merge RESULTS.csv SHARD.csv...\n"
	"       absim show PRESET [--set ...]\n"
	"       absim presets\n"
	"       absim --help | --version\n"
	"Braking in a turn with and without ABS.  See absim(1) and absim-preset(5).\n";

int main(int argc, char **argv)
{
	if (argc < 2) {
		fputs(usage, stderr);
		return EXIT_USAGE;
	}
	const char *cmd = argv[1];
	if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
		fputs(usage, stdout);
		return 0;
	}
	if (strcmp(cmd, "--version") == 0) {
		printf("absim %s\n", ABSIM_VERSION);
		return 0;
	}
	if (strcmp(cmd, "run") == 0)
		return cmd_run(argc - 1, argv + 1);
	if (strcmp(cmd, "tui") == 0)
		return cmd_tui(argc - 1, argv + 1);
	if (strcmp(cmd, "plot") == 0)
		return cmd_plot(argc - 1, argv + 1);
	if (strcmp(cmd, "show") == 0)
		return cmd_show(argc - 1, argv + 1);
	if (strcmp(cmd, "sweep") == 0)
		return cmd_sweep(argc - 1, argv + 1);
	if (strcmp(cmd, "presets") == 0)
		return cmd_presets(argc - 1, argv + 1);
	fprintf(stderr, "absim: unknown command '%s'\n%s", cmd, usage);
	return EXIT_USAGE;
}
