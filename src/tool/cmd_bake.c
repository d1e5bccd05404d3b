/* cmd_bake.c - "tsbrdf bake": the material as a MERL .binary table, in
 * one library call that writes a temporary and renames it at the end, so
 * a failed or interrupted bake leaves neither a partial file nor its
 * temporary, and an existing file survives unchanged. */
#include "cli.h"

#include "args.h"
#include "numbers.h"
#include "options.h"
#include "progress.h"
#include "signals.h"

#include <tsbrdf.h>

#include <errno.h>
#include <string.h>

enum { BAKE_OUTPUT = 1, BAKE_SAMPLE, BAKE_SUPERSAMPLE, BAKE_THREADS };

static const cli_option bake_options[] = {
    {"-o", "--output", "FILE", BAKE_OUTPUT,
     "write the table to FILE (required); FILE is\n"
     "replaced only once the whole table is written"},
    {"--sample", NULL, "centre|edge", BAKE_SAMPLE,
     "where each bin is sampled: its centre in index\n"
     "space (default) or its exact lower edge"},
    {"--supersample", NULL, "N", BAKE_SUPERSAMPLE,
     "average N^3 stratified points per bin, 1 <= N <= 16\n"
     "(default 1: one point)"},
    {"--threads", NULL, "N", BAKE_THREADS,
     "use N threads, 1 <= N <= 1024 (default: OpenMP's,\n"
     "OMP_NUM_THREADS or one per core)"},
    CLI_PROGRESS_OPTION,
    {NULL, NULL, NULL, 0, NULL}};

const cli_help cli_bake_help = {
    "[MATERIAL OPTIONS] -o FILE [--sample centre|edge]\n"
    "                   [--supersample N] [--threads N] [--progress]",
    "Bakes the material into a MERL .binary table (90 x 90 x 180 bins of\n"
    "theta_h, theta_d, phi_d, planar R, G, B; 34,992,012 bytes) as MERL's\n"
    "reader, pbrt-v2 'measured' and BRDF Explorer read it. Bins below the\n"
    "horizon hold 0. The table is written to a temporary file beside FILE\n"
    "and renamed over FILE at the end: on any failure, or on SIGINT or\n"
    "SIGTERM, no partial FILE and no temporary is left, and a FILE that\n"
    "existed is unchanged (a signal that was ignored when tsbrdf started,\n"
    "as under nohup, stays ignored).\n\n"
    "A MERL file holds the values and nothing else: it cannot record the\n"
    "material, nor which effects were on; -v prints them. On success\n"
    "nothing is printed but the progress bar, on standard error when it is\n"
    "a terminal (or with --progress) and the bake takes longer than a\n"
    "moment, and what -v adds.",
    bake_options, 1,
    "  0  FILE holds the complete table\n"
    "  1  the table could not be written (FILE's directory missing or not\n"
    "     writable, disk full, ...), or the bake was interrupted by SIGINT\n"
    "     or SIGTERM ('tsbrdf: bake: interrupted')\n"
    "  2  a usage error: an unknown or bad option, -o missing, an "
    "argument",
    CLI_VERBOSE_MATERIAL("bake") ";\n"
    "then FILE, the table's size, the sampling and the\n"
    "threads; at the end the time and the bytes written.\n"
    "The effects are printed here because FILE cannot\n"
    "record them"};

int cli_bake(const cli_command *self, int argc, char **argv)
{
    static const char *const samples[] = {"centre", "edge", NULL};
    const char *cmd = self->name, *value, *output = NULL;
    const cli_option *opt;
    cli_material_args mat;
    tsb_bake_options bo;
    cli_arg_kind kind;
    cli_args args;
    tsb_model model;
    cli_progress progress;
    tsb_diag diag;
    tsb_status st;
    int sample = TSB_SAMPLE_CENTRE, rc;

    memset(&bo, 0, sizeof bo);
    cli_material_init(&mat);
    cli_args_init(&args, self, argc, argv, bake_options, &mat, 0);
    while ((kind = cli_args_next(&args, &opt, &value)) == CLI_ARG_OPTION) {
        int bad = 0;
        switch (opt->id) {
        case BAKE_OUTPUT:
            output = value;
            break;
        case BAKE_SAMPLE:
            bad = cli_choice(cmd, opt->name, value, samples, &sample);
            break;
        case BAKE_SUPERSAMPLE:
            bad = cli_int(cmd, opt->name, value, 1, TSB_MAX_SUPERSAMPLE,
                          &bo.supersample);
            break;
        case BAKE_THREADS:
            bad = cli_int(cmd, opt->name, value, 1, TSB_MAX_THREADS,
                          &bo.threads);
            break;
        }
        if (bad)
            return cli_hint(cmd);
    }
    if (kind != CLI_ARG_END)
        return kind == CLI_ARG_HELP ? CLI_OK : CLI_USAGE;
    if ((rc = cli_output_check(cmd, output, "")) != CLI_OK)
        return rc;
    rc = cli_material_build(&mat, cmd, TSB_PATH_VECTOR, &model);
    if (rc != CLI_OK)
        return rc;
    cli_material_detail(&mat, cmd, &model);

    if (cli_signals_install() != 0) {
        cli_error(cmd, "cannot install signal handlers: %s",
                  strerror(errno));
        return CLI_FAIL;
    }
    bo.sample = (tsb_sample)sample;
    cli_detail(cmd, "output %s: MERL table %d x %d x %d bins x 3 channels, "
                    "%ld bytes, no metadata (the effects are not recorded)",
               output, TSB_MERL_THETA_H, TSB_MERL_THETA_D, TSB_MERL_PHI_D,
               (long)TSB_MERL_FILE_SIZE);
    cli_detail(cmd, "sample %s, %d point%s per bin", samples[sample],
               bo.supersample > 1 ? bo.supersample * bo.supersample *
                                        bo.supersample
                                  : 1,
               bo.supersample > 1 ? "s" : "");
    cli_detail_threads(cmd, bo.threads);
    cli_progress_begin(&progress, cmd);
    bo.progress = cli_progress_report;
    bo.progress_user = &progress;
    diag.message[0] = '\0';
    st = tsb_merl_bake_file(&model, &bo, output, &diag);
    cli_progress_end(&progress, st == TSB_OK);
    /* A signal that came after the last progress call finds the table
     * complete and renamed: then the bake has succeeded and stays. */
    if (st == TSB_OK) {
        cli_detail_written(cmd, output, cli_progress_elapsed(&progress));
        return CLI_OK;
    }
    if (st == TSB_ERR_CANCELLED || cli_interrupted()) {
        cli_error(cmd, "interrupted");
        return CLI_FAIL;
    }
    return cli_status(cmd, output, st, &diag);
}
