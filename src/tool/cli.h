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

typedef struct cli_base cli_base; /* the parsed command line (args.h) */

/* What an option's value is, and so how the parser reads it (numbers.h
 * does the reading and prints what is wrong with a value). */
typedef enum cli_type {
    CLI_FLAG = 0, /* no value: the int at .field becomes 1                */
    CLI_INT,      /* an integer in [lo, hi] into an int                   */
    CLI_REAL,     /* a finite double, at least the cli_bound lo           */
    CLI_RGB,      /* V or R,G,B into double[3], at least the cli_bound lo */
    CLI_REALS,    /* 1 to max doubles, at least the cli_bound lo          */
    CLI_INTS,     /* 1 to max integers, each in [lo, hi]                  */
    CLI_STRING,   /* the text as it is (may be empty) into a const char * */
    CLI_FILE,     /* a file name, not empty, into a const char *          */
    CLI_ENUM,     /* one of names: its index into an int                  */
    CLI_CALL      /* set() takes it (a check the types cannot say)        */
} cli_type;

/* One row of an option table: what the option is called, what its value
 * is, where the parser puts it in the command's options struct (which
 * starts with a cli_base, so offsets into the cli_base serve every
 * command) and its --help text. The same table drives the parser and
 * the help, so the help cannot list an option the parser lacks. A table
 * ends with CLI_OPT_END. */
typedef struct cli_opt {
    const char *name;  /* "--threads" or "-o"                          */
    const char *alias; /* another spelling ("--output"), or NULL       */
    cli_type type;
    const char *arg;   /* placeholder of its value ("N"); FLAG: NULL   */
    long lo, hi;       /* INT, INTS: the range; REAL, RGB, REALS: lo is
                          the cli_bound                                */
    int max;           /* REALS, INTS: the most values                 */
    size_t field;      /* offsetof the destination                     */
    size_t count;      /* offsetof an int that gets the number of values
                          (1 for a single value); 0: none (offset 0 is
                          the cli_base's self, never a count)          */
    const char *const *names; /* ENUM: the choices, ended by NULL      */
    /* CALL: takes value (opts is the command's options struct); 0, or
     * -1 after printing what is wrong (the parser adds the hint). */
    int (*set)(void *opts, const char *cmd, const struct cli_opt *o,
               const char *value);
    const char *help;  /* for --help; '\n' starts an indented line     */
} cli_opt;

/* The row that ends a table. */
#define CLI_OPT_END {.name = NULL}

/* The prose of a command's help, around its option tables. */
typedef struct cli_help {
    const char *usage;          /* "[OPTIONS] FILE ..." after the name  */
    const char *about;          /* what it does, one or more paragraphs */
    const char *exit_status;    /* what 0, 1 and 2 mean for it          */
    const char *verbose;        /* what -v prints, for its row of the
                                   help; NULL: nothing                  */
} cli_help;

#define CLI_MAX_TABLES 3 /* option tables of one command */

/* A command: its option tables and a run function; the driver
 * (driver.h) parses into a zeroed struct of size bytes that begins with
 * a cli_base, calls init (other defaults), run, and work under the
 * signal handlers and the progress bar.
 * A new command is a file with its options struct, its table, its
 * cli_help and a run function, and a line in main.c's list; a new option
 * is a row in a table (and its entry in man/tsbrdf.1), with a field for
 * it in the options struct, or a set() when no type says its check. */
typedef struct cli_command cli_command;
struct cli_command {
    const char *name;
    const char *summary;        /* its line in 'tsbrdf --help'         */
    const cli_help *help;
    const cli_opt *options[CLI_MAX_TABLES]; /* its own, in help order;
                                               NULL ends the list      */
    int material;               /* 1: takes the MATERIAL OPTIONS       */
    int words;                  /* the most arguments it takes, at most
                                   CLI_MAX_WORDS (args.h)              */
    size_t size;                /* sizeof its options struct           */
    void (*init)(cli_base *b);  /* defaults other than 0, or NULL      */
    /* After parsing: checks what was given and does the work, or
     * prepares it; returns the exit status (CLI_OK goes on to work). */
    int (*run)(cli_base *b);
    /* -v: what the work will make, or NULL (once the signal handlers are
     * in place, before the progress bar begins). */
    void (*describe)(cli_base *b);
    /* Long work, or NULL: runs with the signal handlers installed and
     * b->progress begun; the driver ends it (driver.h). */
    tsb_status (*work)(cli_base *b, tsb_diag *diag);
    /* A failed work that was not interrupted, or NULL: the default
     * "tsbrdf: CMD: OUTPUT: status" (cli_status) and exit status 1. */
    int (*failed)(cli_base *b, tsb_status st, const tsb_diag *diag);
};

/* The subcommands (one file each), in the order 'tsbrdf --help' lists. */
extern const cli_command cli_eval_command, cli_bake_command,
    cli_lookup_command, cli_lobes_command, cli_slice_command,
    cli_info_command, cli_albedo_command, cli_sample_command,
    cli_plot_command, cli_materials_command, cli_bench_command;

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

/* User text in a message: at most CLI_QUOTE_CUT bytes of it, then "..."
 * (CLI_QUOTE_SIZE holds that), with control characters, ', \ and bytes
 * that are not printable UTF-8 escaped (\n, \t, \\, \xHH), so that every
 * message is one line starting "tsbrdf: " and stays short. Every message
 * that quotes what the user gave ('%s' of a word, a value, a name) passes
 * it through here; returns buf. cli_verror escapes whatever else is left
 * and cuts a message at CLI_MESSAGE_MAX bytes. */
#define CLI_QUOTE_CUT 64
#define CLI_QUOTE_SIZE (CLI_QUOTE_CUT + 4)
#define CLI_MESSAGE_MAX 1000
const char *cli_quote(const char *text, char *buf, size_t size);

/* cli_quote() into a buffer of the enclosing block: an argument of a
 * message, cli_error(cmd, "unknown option '%s'", CLI_Q(word)). */
#define CLI_Q(text) cli_quote((text), (char[CLI_QUOTE_SIZE]){0}, CLI_QUOTE_SIZE)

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
