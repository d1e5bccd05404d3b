/* args.h - the one command-line parser every subcommand uses, and what
 * it fills: the cli_base at the start of each command's options struct.
 *
 * Rules (stated in every --help by help.c):
 *   --opt VALUE and --opt=VALUE are the same; a value is taken as it is,
 *   even if it starts with '-' (so "--c -1" is a range error, not a
 *   missing value). A flag given "=VALUE" is an error.
 *   A word that starts with '-' but reads as a number ("-30", "-inf") is
 *   an argument, so negative angles need no "--".
 *   "--" ends the options; -h and --help print the help and stop.
 *   Options may come before, between or after the arguments; the parser
 *   keeps the arguments in order, up to the number the command takes.
 * Each value is read by its row's type (cli_opt, cli.h) into the field the
 * row names, so a command has no loop of its own. The rows every command
 * shares are here: -q and -v (cli_report_options), the -o, --threads and
 * --progress rows for the tables of the commands that take them, and the
 * material options (options.h) for those whose cli_command says so. */
#ifndef TSB_CLI_ARGS_H
#define TSB_CLI_ARGS_H

#include "cli.h"
#include "options.h"
#include "progress.h"

#include <stddef.h>

#define CLI_MAX_WORDS 4 /* the most arguments any command takes */

/* The start of every command's options struct: what the shared rows
 * fill, and what the driver keeps for the run. */
struct cli_base {
    const cli_command *self;
    const char *cmd;             /* self->name, for messages           */
    cli_material_args mat;       /* the material options               */
    const char *output;          /* -o FILE, NULL: not given           */
    int threads;                 /* --threads N, 0: OpenMP's default   */
    int quiet, verbose, progress_forced; /* -q, -v, --progress         */
    int nwords;                  /* the arguments, in order            */
    const char *words[CLI_MAX_WORDS];
    cli_progress progress;       /* the bar of the command's work      */
};

/* The -o row, with the placeholder and text of the command's file. */
#define CLI_OPT_OUTPUT(arg_, help_)                                          \
    {.name = "-o", .alias = "--output", .type = CLI_STRING, .arg = arg_,     \
     .field = offsetof(cli_base, output), .help = help_}

/* The --threads row: 1 to TSB_MAX_THREADS, 0 (not given): the default. */
#define CLI_OPT_THREADS(help_)                                               \
    {.name = "--threads", .type = CLI_INT, .arg = "N", .lo = 1,              \
     .hi = TSB_MAX_THREADS, .field = offsetof(cli_base, threads),            \
     .help = help_}

/* The row of --progress, for the option table of a command with long
 * work: only those list it and accept it (progress.h). */
#define CLI_OPT_PROGRESS                                                     \
    {.name = "--progress", .type = CLI_FLAG,                                 \
     .field = offsetof(cli_base, progress_forced),                           \
     .help = "show the progress bar even when standard error is\n"                   \
     "not a terminal, as lines 'tsbrdf: CMD: N% (T s)' at\n"                 \
     "each 10%; as on a terminal, nothing is shown before\n"                 \
     "the work has taken 0.3 s ($TSB_PROGRESS_DELAY\n"                       \
     "seconds if set); -q wins"}

/* -q and -v, which every command takes (help.c lists them, -v with the
 * command's own text). */
extern const cli_opt cli_report_options[];

/* Parses argv[1..] of b->self into b (a zeroed options struct, defaults
 * set). Returns CLI_OK, CLI_USAGE after printing the usage error and the
 * hint, or -1 after printing the help (then exit with CLI_OK). */
int cli_parse(cli_base *b, int argc, char **argv);

/* Looks name up in a table ended by {NULL} (name or alias). */
const cli_opt *cli_option_find(const cli_opt *table, const char *name,
                               size_t len);

/* The -o FILE of a command that writes one: CLI_OK, or after printing
 * the usage error CLI_USAGE when it is missing ("give -o FILE.EXT", ext
 * may be "") or empty. */
int cli_output_check(const char *cmd, const char *output, const char *ext);

/* Finds text in a NULL-terminated list of names; prints "WHAT: 'text' is
 * not one of a, b" and returns -1 if it is not there. */
int cli_choice(const char *cmd, const char *what, const char *text,
               const char *const *names, int *index);

#endif
