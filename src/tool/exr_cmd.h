/* exr_cmd.h - what "tsbrdf lobes" and "tsbrdf slice" share: their options
 * struct, the option table of an EXR output (-o, --half, --compression,
 * --threads, --progress), and the run, -v and work of the driver
 * (driver.h) around the one library call. */
#ifndef TSB_CLI_EXR_CMD_H
#define TSB_CLI_EXR_CMD_H

#include "cli.h"
#include "driver.h"
#include "numbers.h"

#include <tsbrdf.h>

/* The paragraph of both helps about the file and signals. */
#define CLI_EXR_FILE_HELP                                                    \
    "The file is written to a temporary beside FILE.exr and renamed over\n"  \
    "it at the end: on any failure, or on SIGINT, SIGTERM or another\n"     \
    "signal that ends a process, no partial\n"                              \
    "file and no temporary is left, and a FILE.exr that existed is\n"        \
    "unchanged. The layout is formats/exr-lobes.md. On success nothing is\n"\
    "printed but the progress bar, on standard error when it is a terminal\n"\
    "(or with --progress) and the run takes longer than a moment, and what\n"\
    "-v adds."

/* The -v row of both helps. */
#define CLI_EXR_VERBOSE(cmd)                                                 \
    CLI_VERBOSE_MATERIAL(cmd) ";\n"                                          \
    "then FILE.exr, its parts, their size, the pixel\n"                      \
    "type, compression and threads; at the end the time\n"                  \
    "and the bytes written"

#define CLI_EXR_EXIT_STATUS                                                  \
    "  0  FILE.exr holds the complete file\n"                                \
    "  1  the file could not be written (its directory missing or not\n"     \
    "     writable, disk full, ...), or standard error or output could not\n"\
    "     be written (no file is left then)\n"                              \
    "  2  a usage error: an unknown or bad option or value, -o missing\n"    \
    "  On SIGINT, SIGTERM or another signal that ends a process, once the\n"\
    "  temporary is removed, tsbrdf ends by that same signal (status 128+N\n"\
    "  in a shell; 'tsbrdf: CMD: interrupted')"

/* The options struct of both commands. */
typedef struct cli_exr_opts {
    cli_base base;
    int slice;                   /* 1: slices, 0: lobes                */
    tsb_exr_options opt;         /* what the table fills directly      */
    int half;                    /* --half                             */
    int compression;             /* --compression: an index of names   */
    const char *angle_option;    /* "--psi" or "--phi-d", for messages */
    double angles[TSB_EXR_MAX_PARTS];
    int count;
    tsb_model model;
} cli_exr_opts;

/* -o, --half, --compression, --threads and --progress: the first table of
 * both commands. */
extern const cli_opt cli_exr_options[];

/* The row of the angle list, given to angle_option (--psi, --phi-d):
 * range, repeats and part names are the library's to check, so that it
 * says which value is wrong, before any file is made. */
#define CLI_EXR_ANGLES(name_, help_)                                         \
    {.name = name_, .type = CLI_REALS, .arg = "LIST", .lo = CLI_ANY,         \
     .max = TSB_EXR_MAX_PARTS, .field = offsetof(cli_exr_opts, angles),      \
     .count = offsetof(cli_exr_opts, count), .help = help_}

/* Defaults: the library's, and the given angles. */
void cli_exr_init(cli_exr_opts *a, int slice, const char *angle_option,
                  const double *angles, int count);

/* The cli_command of lobes or slice: the EXR options, then its own. */
#define CLI_EXR_COMMAND(name_, summary_, help_, own_, init_)                 \
    {.name = name_, .summary = summary_, .help = help_,                      \
     .options = {cli_exr_options, own_}, .material = 1,                      \
     .size = sizeof(cli_exr_opts), .init = init_, .run = cli_exr_run,        \
     .describe = cli_exr_describe, .work = cli_exr_work,                     \
     .failed = cli_exr_failed}

/* The driver's hooks of both commands (cli_command). */
int cli_exr_run(cli_base *b);
void cli_exr_describe(cli_base *b);
tsb_status cli_exr_work(cli_base *b, tsb_diag *diag);
int cli_exr_failed(cli_base *b, tsb_status st, const tsb_diag *diag);

#endif
