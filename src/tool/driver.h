/* driver.h - the one command driver: every subcommand is its option
 * tables and a run function (cli_command, cli.h), and this runs it: a
 * zeroed options struct, the command's defaults, the parser (args.c), -q
 * -v --progress for the whole run, the command's run(), and for long work
 * the signal handlers, the progress bar and the interrupted-or-failed
 * ending, written here once:
 *   success              -v: "wrote OUTPUT: N bytes in T s", exit 0;
 *   a signal (signals.h) "tsbrdf: CMD: interrupted", CLI_FAIL, and main()
 *                        then ends the process by that signal (also when
 *                        the library failed for another reason after the
 *                        signal came);
 *   stdout or stderr     a write to either failed (closed, EPIPE): the
 *   failed               work is cancelled, "tsbrdf: CMD: cannot write to
 *                        standard output" if stderr works, exit 1; a run
 *                        that finished first has its OUTPUT removed;
 *   any other failure    the command's failed(), else "tsbrdf: CMD:
 *                        OUTPUT: status: detail", exit 1.
 * Before the work, OpenMP's threads are made (threads.h). */
#ifndef TSB_CLI_DRIVER_H
#define TSB_CLI_DRIVER_H

#include "args.h"

/* Runs cmd on argv (argv[0] is its name); returns the exit status. */
int cli_drive(const cli_command *cmd, int argc, char **argv);

/* The model of b's material options on path (cli_material_build), and
 * with -v what it is (cli_material_detail): CLI_OK or CLI_USAGE. */
int cli_model(cli_base *b, tsb_path path, tsb_model *model);

/* Installs the signal handlers and begins b->progress: CLI_OK, or
 * CLI_FAIL after the message. The driver calls it before work(); a
 * command whose work is many library calls (bench) calls it itself. */
int cli_work_start(cli_base *b);

/* The ending of a run whose stdout or stderr failed: the message if one
 * is possible; CLI_FAIL. */
int cli_streams_fail(const char *cmd);

#endif
