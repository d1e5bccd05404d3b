/* args.h - the one command-line scanner every subcommand uses.
 *
 * Rules (stated in every --help by help.c):
 *   --opt VALUE and --opt=VALUE are the same; a value is taken as it is,
 *   even if it starts with '-' (so "--c -1" is a range error, not a
 *   missing value). A flag given "=VALUE" is an error.
 *   A word that starts with '-' but reads as a number ("-30", "-inf") is
 *   an argument, so negative angles need no "--".
 *   "--" ends the options; -h and --help print the help and stop.
 *   Options may come before, between or after the arguments; the scanner
 *   keeps the arguments in order, up to the number the command takes.
 * The material options are handled here for the commands that take them,
 * so that every command reads them with the same code (options.c); so are
 * -q and -v for every command, and --progress for those whose table lists
 * it (progress.h), which are never returned either. */
#ifndef TSB_CLI_ARGS_H
#define TSB_CLI_ARGS_H

#include "cli.h"
#include "options.h"

#define CLI_MAX_WORDS 4 /* the most arguments any command takes */

typedef struct cli_args {
    const cli_command *cmd;
    int argc;
    char **argv;
    int next;                   /* index of the next word             */
    int options_done;           /* "--" seen                          */
    const cli_option *options;  /* the command's own, ended by {NULL} */
    cli_material_args *material;/* NULL: no material options          */
    int max_words;              /* arguments the command takes        */
    int nwords;                 /* arguments seen so far              */
    const char *words[CLI_MAX_WORDS];
} cli_args;

typedef enum cli_arg_kind {
    CLI_ARG_END = 0,     /* no more words                               */
    CLI_ARG_OPTION,      /* *opt is one of the command's own options     */
    CLI_ARG_HELP,        /* the help was printed: exit with CLI_OK       */
    CLI_ARG_ERROR        /* a usage error was printed: exit CLI_USAGE    */
} cli_arg_kind;

/* Starts scanning argv[1..] of cmd, which takes up to max_words
 * (<= CLI_MAX_WORDS) arguments. material may be NULL. */
void cli_args_init(cli_args *a, const cli_command *cmd, int argc, char **argv,
                   const cli_option *options, cli_material_args *material,
                   int max_words);

/* The next option. For CLI_ARG_OPTION, *value is its value (NULL for a
 * flag). Material options, -q, -v, --progress and arguments are consumed
 * here and never returned; an argument past max_words is a usage error. */
cli_arg_kind cli_args_next(cli_args *a, const cli_option **opt,
                           const char **value);

/* Looks name up in a table ended by {NULL} (name or alias). */
const cli_option *cli_option_find(const cli_option *table, const char *name,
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
