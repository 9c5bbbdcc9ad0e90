/*
 * cli.h - shared pieces of the command-line front ends (absim run, show,
 * presets, plot, tui).  Each cmd_* returns the process exit status:
 * 0 success, 1 simulation failed, 2 usage or preset error, 3 I/O error,
 * 4 a check of `absim test` failed (absim.h's EXIT_*).
 */
#ifndef ABSIM_CLI_H
#define ABSIM_CLI_H

#include <stddef.h>
#include "opts.h"
#include "params.h"

#include "absim.h"      /* EXIT_SIM, EXIT_USAGE, EXIT_IO */

/* The option tables of the commands (opts.h), for their parsers and the
 * top-level help. */
extern const opts_command cli_run_command, cli_show_command, cli_presets_command,
                          cli_plot_command, cli_tui_command;
extern const opts_command cli_sweep_command;      /* cmd_sweep.c */
extern const opts_command cli_test_command;       /* cmd_test.c */

int cmd_run(int argc, char **argv);
int cmd_show(int argc, char **argv);
int cmd_presets(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_tui(int argc, char **argv);
int cmd_sweep(int argc, char **argv);   /* cmd_sweep.c */
int cmd_test(int argc, char **argv);    /* cmd_test.c: exit 4 when a check fails */

#endif
