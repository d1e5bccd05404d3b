/* cmd_bake.c - "tsbrdf bake": the material as a MERL .binary table, in
 * one library call that writes a temporary and renames it at the end, so
 * a failed or interrupted bake leaves neither a partial file nor its
 * temporary, and an existing file survives unchanged. */
#include "cli.h"

#include "driver.h"

#include <tsbrdf.h>

typedef struct bake_opts {
    cli_base base;
    int sample;             /* --sample: an index of samples[] */
    tsb_bake_options bo;
    tsb_model model;
} bake_opts;

/* In the order of tsb_sample. */
static const char *const samples[] = {"centre", "edge", NULL};

static const cli_opt bake_options[] = {
    CLI_OPT_OUTPUT("FILE", "write the table to FILE (required); FILE is\n"
                           "replaced only once the whole table is written"),
    {.name = "--sample", .type = CLI_ENUM, .arg = "centre|edge",
     .names = samples, .field = offsetof(bake_opts, sample),
     .help = "where each bin is sampled: its centre in index\n"
             "space (default) or its exact lower edge"},
    {.name = "--supersample", .type = CLI_INT, .arg = "N", .lo = 1,
     .hi = TSB_MAX_SUPERSAMPLE, .field = offsetof(bake_opts, bo.supersample),
     .help = "average N^3 stratified points per bin, 1 <= N <= 16\n"
             "(default 1: one point)"},
    CLI_OPT_THREADS("use N threads, 1 <= N <= 1024 (default: OpenMP's,\n"
                    "OMP_NUM_THREADS or one per core)"),
    CLI_OPT_PROGRESS,
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] -o FILE [--sample centre|edge]\n"
    "                   [--supersample N] [--threads N] [--progress]",
    "Bakes the material into a MERL .binary table (90 x 90 x 180 bins of\n"
    "theta_h, theta_d, phi_d, planar R, G, B; 34,992,012 bytes) as MERL's\n"
    "reader, pbrt-v2 'measured' and BRDF Explorer read it. Bins below the\n"
    "horizon hold 0. The table is written to a temporary file beside FILE\n"
    "and renamed over FILE at the end: on any failure, or on SIGINT,\n"
    "SIGTERM, SIGHUP or another signal that ends a process, no partial\n"
    "FILE and no temporary is left, and a FILE that existed is unchanged\n"
    "(a signal that was ignored when tsbrdf started, as under nohup, stays\n"
    "ignored).\n\n"
    "A MERL file holds the values and nothing else: it cannot record the\n"
    "material, nor which effects were on; -v prints them. On success\n"
    "nothing is printed but the progress bar, on standard error when it is\n"
    "a terminal (or with --progress) and the bake takes longer than a\n"
    "moment, and what -v adds.",
    "  0  FILE holds the complete table\n"
    "  1  the table could not be written (FILE's directory missing or not\n"
    "     writable, disk full, ...), or standard error or output could not\n"
    "     be written (no table is left then)\n"
    "  2  a usage error: an unknown or bad option, -o missing, an "
    "argument\n"
    "  On SIGINT, SIGTERM or another signal that ends a process, once the\n"
    "  temporary is removed, tsbrdf ends by that same signal (status 128+N\n"
    "  in a shell; 'tsbrdf: bake: interrupted')",
    CLI_VERBOSE_MATERIAL("bake") ";\n"
    "then FILE, the table's size, the sampling and the\n"
    "threads; at the end the time and the bytes written.\n"
    "The effects are printed here because FILE cannot\n"
    "record them"};

static int run(cli_base *b)
{
    bake_opts *o = (bake_opts *)b;
    int rc = cli_output_check(b->cmd, b->output, "");

    if (rc != CLI_OK)
        return rc;
    return cli_model(b, TSB_PATH_VECTOR, &o->model);
}

static void describe(cli_base *b)
{
    const bake_opts *o = (const bake_opts *)b;
    int n = o->bo.supersample;

    cli_detail(b->cmd, "output %s: MERL table %d x %d x %d bins x 3 "
                       "channels, %ld bytes, no metadata (the effects are "
                       "not recorded)",
               b->output, TSB_MERL_THETA_H, TSB_MERL_THETA_D, TSB_MERL_PHI_D,
               (long)TSB_MERL_FILE_SIZE);
    cli_detail(b->cmd, "sample %s, %d point%s per bin", samples[o->sample],
               n > 1 ? n * n * n : 1, n > 1 ? "s" : "");
    cli_detail_threads(b->cmd, b->threads);
}

static tsb_status work(cli_base *b, tsb_diag *diag)
{
    bake_opts *o = (bake_opts *)b;

    o->bo.sample = (tsb_sample)o->sample;
    o->bo.threads = b->threads;
    o->bo.progress = cli_progress_report;
    o->bo.progress_user = &b->progress;
    return tsb_merl_bake_file(&o->model, &o->bo, b->output, diag);
}

const cli_command cli_bake_command = {
    .name = "bake", .summary = "bake a MERL .binary table", .help = &help,
    .options = {bake_options}, .material = 1, .size = sizeof(bake_opts),
    .run = run, .describe = describe, .work = work};
