/* cli.h - what the tsbrdf program's files share: exit codes, the shape of
 * a subcommand and its help, and the diagnostics every message goes
 * through. The program uses only the public <tsbrdf.h>. */
#ifndef TSB_CLI_H
#define TSB_CLI_H

#include <tsbrdf.h>

#include <stdarg.h>
#include <stdio.h>

/* Exit status of the program (documented in every --help). */
enum {
    CLI_OK = 0,    /* success                                         */
    CLI_FAIL = 1,  /* runtime failure: a file, bad input data, signal */
    CLI_USAGE = 2  /* the command line itself is wrong                */
};

/* One option a command accepts. The same table drives the parser and the
 * --help text, so the help cannot list an option the parser lacks. */
typedef struct cli_option {
    const char *name;  /* "--threads" or "-o"                        */
    const char *alias; /* another spelling ("--output"), or NULL     */
    const char *arg;   /* placeholder of its value ("N"), NULL: flag */
    int id;            /* what the command switches on               */
    const char *help;  /* for --help; '\n' starts an indented line   */
} cli_option;

/* The help of a command: printed by cli_help_print(). */
typedef struct cli_help {
    const char *usage;          /* "[OPTIONS] FILE ..." after the name  */
    const char *about;          /* what it does, one or more paragraphs */
    const cli_option *options;  /* its own options, ended by {NULL}     */
    int material;               /* 1: takes the MATERIAL OPTIONS        */
    const char *exit_status;    /* what 0, 1 and 2 mean for it          */
    const char *verbose;        /* what -v prints, for its row of the
                                   help; NULL: nothing                  */
} cli_help;

typedef struct cli_command cli_command;
struct cli_command {
    const char *name;
    /* argv[0] is the command's name; returns the exit status. */
    int (*run)(const cli_command *self, int argc, char **argv);
    const char *summary;
    const cli_help *help;
};

/* The subcommands (one file each). */
int cli_eval(const cli_command *self, int argc, char **argv);
int cli_bake(const cli_command *self, int argc, char **argv);
int cli_lookup(const cli_command *self, int argc, char **argv);
int cli_materials(const cli_command *self, int argc, char **argv);
int cli_bench(const cli_command *self, int argc, char **argv);
int cli_lobes(const cli_command *self, int argc, char **argv);
int cli_slice(const cli_command *self, int argc, char **argv);
int cli_info(const cli_command *self, int argc, char **argv);
int cli_albedo(const cli_command *self, int argc, char **argv);
int cli_plot(const cli_command *self, int argc, char **argv);
extern const cli_help cli_eval_help, cli_bake_help, cli_lookup_help,
    cli_materials_help, cli_bench_help, cli_lobes_help, cli_slice_help,
    cli_info_help, cli_albedo_help, cli_plot_help;

/* Prints the full help of a command (help.c). */
void cli_help_print(const cli_command *cmd, FILE *out);

#if defined(__GNUC__)
#define CLI_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define CLI_PRINTF(f, a)
#endif

/* "tsbrdf: CMD: message" on stderr (just "tsbrdf: message" when cmd is
 * NULL). Every diagnostic of the program goes through here (diag.c). */
void cli_error(const char *cmd, const char *fmt, ...) CLI_PRINTF(2, 3);

/* cli_error() for a va_list (cli_detail() prints through it too). */
void cli_verror(const char *cmd, const char *fmt, va_list ap);

/* fn runs before each diagnostic is printed (NULL: nothing): the progress
 * bar takes its line off the terminal, so a message starts a line. */
void cli_diag_before(void (*fn)(void));

/* The hint that follows a usage error ("tsbrdf: try 'tsbrdf CMD
 * --help'"); returns CLI_USAGE so callers can write return cli_hint(..). */
int cli_hint(const char *cmd);

/* cli_error() followed by cli_hint(): returns CLI_USAGE. */
int cli_usage(const char *cmd, const char *fmt, ...) CLI_PRINTF(2, 3);

/* A failed library call: "tsbrdf: CMD: WHAT: status text: detail" (the
 * detail from diag when the library gave one). Returns CLI_FAIL. */
int cli_status(const char *cmd, const char *what, tsb_status st,
               const tsb_diag *diag);

#endif
