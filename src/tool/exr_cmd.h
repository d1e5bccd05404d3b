/* exr_cmd.h - what "tsbrdf lobes" and "tsbrdf slice" share: the options
 * of an EXR output (-o, --half, --compression, --threads), the list of
 * angles, and the one library call with its signals and messages. */
#ifndef TSB_CLI_EXR_CMD_H
#define TSB_CLI_EXR_CMD_H

#include "cli.h"
#include "progress.h"

#include <tsbrdf.h>

/* Option ids, apart from the commands' own and the material options. */
enum {
    EXR_OUTPUT = 500,
    EXR_HALF,
    EXR_COMPRESSION,
    EXR_THREADS
};

/* The rows of the common options, for a command's option table (with
 * --progress). */
#define CLI_EXR_OPTIONS                                                      \
    {"-o", "--output", "FILE.exr", EXR_OUTPUT,                               \
     "write the EXR file FILE.exr (required); it is\n"                       \
     "replaced only once the whole file is written"},                        \
    {"--half", NULL, NULL, EXR_HALF,                                         \
     "16-bit half channels (default: 32-bit float);\n"                       \
     "values above 65504 become +inf"},                                      \
    {"--compression", NULL, "NAME", EXR_COMPRESSION,                         \
     "none (default), zip, piz, rle or zips: all\n"                          \
     "lossless; the chunks are compressed in parallel"},                     \
    {"--threads", NULL, "N", EXR_THREADS,                                    \
     "use N threads, 1 <= N <= 1024 (default: OpenMP's,\n"                   \
     "OMP_NUM_THREADS or one per core); the file is the\n"                   \
     "same byte for byte whatever N"},                                       \
    CLI_PROGRESS_OPTION

/* The paragraph of both helps about the file and signals. */
#define CLI_EXR_FILE_HELP                                                    \
    "The file is written to a temporary beside FILE.exr and renamed over\n"  \
    "it at the end: on any failure, or on SIGINT or SIGTERM, no partial\n"   \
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
    "     writable, disk full, ...), or the run was interrupted by SIGINT\n" \
    "     or SIGTERM ('tsbrdf: CMD: interrupted')\n"                         \
    "  2  a usage error: an unknown or bad option or value, -o missing"

typedef struct cli_exr_args {
    const char *output;
    tsb_exr_options opt;
    const char *angle_option;    /* "--psi" or "--phi-d", for messages */
    double angles[TSB_EXR_MAX_PARTS];
    int count;
} cli_exr_args;

/* Defaults: no output yet, the library's defaults, the given angles. */
void cli_exr_init(cli_exr_args *a, const char *angle_option,
                  const double *angles, int count);

/* A command's own options (--psi, --size, ...): 0 if taken, -1 after
 * printing what is wrong with the value. */
typedef int (*cli_exr_option_fn)(cli_exr_args *a, const char *cmd,
                                 const cli_option *opt, const char *value);

/* The whole command: scans argv with options (the command's table, which
 * holds CLI_EXR_OPTIONS), the material options and own() for the rest,
 * builds the model and writes the file (slices: nonzero slice). Returns
 * the exit status. */
int cli_exr_main(const cli_command *self, int argc, char **argv,
                 const cli_option *options, cli_exr_option_fn own,
                 cli_exr_args *a, int slice);

/* The angle list given to a->angle_option (-1 and a message if
 * malformed). */
int cli_exr_angles(cli_exr_args *a, const char *cmd, const char *value);

#endif
