/*
 * main.c - dispatch to the commands of cli.h; the top-level help is built
 * from the commands' option tables (opts.h), so it lists every option.
 */
#include <stdio.h>
#include <string.h>

#include "cleanup.h"
#include "cli.h"
#include "opts.h"
#include "outfile.h"

#ifndef ABSIM_VERSION
#define ABSIM_VERSION "dev"
#endif

static const struct {
	const opts_command *cmd;
	int (*run)(int argc, char **argv);
} commands[] = {
	{ &cli_run_command, cmd_run },
	{ &cli_tui_command, cmd_tui },
	{ &cli_plot_command, cmd_plot },
	{ &cli_sweep_command, cmd_sweep },
	{ &cli_show_command, cmd_show },
	{ &cli_presets_command, cmd_presets },
};
#define NCOMMANDS ((int)(sizeof commands / sizeof commands[0]))

/* The synopses; with all = 1 also every command's options. */
static void usage(FILE *f, int all)
{
	for (int i = 0; i < NCOMMANDS; i++) {
		const opts_command *c = commands[i].cmd;
		int indent = fprintf(f, "%s absim %-7s ", i ? "      " : "usage:", c->name);

		for (const char *s = c->synopsis; *s; s++) {
			fputc(*s, f);
			if (*s == '\n')
				fprintf(f, "%*s", indent, "");
		}
		fputc('\n', f);
	}
	fputs("       absim help [COMMAND] | --help | --version\n"
	      "Braking in a turn with and without ABS.  See absim(1) and absim-preset(5).\n", f);
	if (!all) {
		fputs("'absim --help' lists every option; 'absim COMMAND --help' one command's.\n", f);
		return;
	}
	for (int i = 0; i < NCOMMANDS; i++) {
		fputc('\n', f);
		opts_usage(f, commands[i].cmd);
	}
}

/* The command's exit status. */
static int dispatch(int argc, char **argv)
{
	if (argc < 2) {
		usage(stderr, 0);
		return EXIT_USAGE;
	}
	const char *cmd = argv[1];
	if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
		if (strcmp(cmd, "help") == 0 && argc > 2) {
			for (int i = 0; i < NCOMMANDS; i++)
				if (strcmp(argv[2], commands[i].cmd->name) == 0) {
					opts_usage(stdout, commands[i].cmd);
					return 0;
				}
			fprintf(stderr, "absim: help: unknown command '%s'\n", argv[2]);
			usage(stderr, 0);
			return EXIT_USAGE;
		}
		usage(stdout, 1);
		return 0;
	}
	if (strcmp(cmd, "--version") == 0) {
		printf("absim %s\n", ABSIM_VERSION);
		return 0;
	}
	for (int i = 0; i < NCOMMANDS; i++)
		if (strcmp(cmd, commands[i].cmd->name) == 0)
			return commands[i].run(argc - 1, argv + 1);
	if (cmd[0] == '-')
		fprintf(stderr, "absim: unknown option '%s' (give a command first)\n", cmd);
	else
		fprintf(stderr, "absim: unknown command '%s'\n", cmd);
	usage(stderr, 0);
	return EXIT_USAGE;
}

/* The headless commands clean up their temporary files on a signal (the
 * dashboard installs its own handlers); every command's output is checked
 * at exit, so a summary lost to a full disk is status 3. */
int main(int argc, char **argv)
{
	if (argc < 2 || strcmp(argv[1], "tui") != 0)
		cleanup_install();
	int rc = dispatch(argc, argv);
	if (outfile_close_stdio() != 0 && rc == 0)
		rc = EXIT_IO;

	return rc;
}
