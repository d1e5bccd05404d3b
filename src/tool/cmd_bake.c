/* cmd_bake.c - "tsbrdf bake": the material as a MERL .binary table or an
 * RGL .bsdf file, in one library call that writes a temporary and renames
 * it at the end, so a failed or interrupted bake leaves neither a partial
 * file nor its temporary, and an existing file survives unchanged. */
#include "cli.h"

#include "driver.h"

#include <tsbrdf.h>

#include <string.h>

typedef struct bake_opts {
    cli_base base;
    int format, format_given; /* --format: an index of formats[]      */
    int sample, sample_given; /* --sample: an index of samples[]      */
    int horizon, horizon_given; /* --horizon: an index of horizons[]  */
    int supersample_given, theta_given, grid_given;
    tsb_bake_options bo;
    tsb_rgl_options ro;
    tsb_model model;
} bake_opts;

enum { FORMAT_MERL, FORMAT_RGL };
static const char *const formats[] = {"merl", "rgl", NULL};

/* In the order of tsb_sample and tsb_horizon. */
static const char *const samples[] = {"centre", "edge", NULL};
static const char *const horizons[] = {"above", "points", NULL};

static const cli_opt bake_options[] = {
    CLI_OPT_OUTPUT("FILE", "write the table to FILE (required); FILE is\n"
                           "replaced only once the whole table is written"),
    {.name = "--format", .type = CLI_ENUM, .arg = "merl|rgl", .names = formats,
     .field = offsetof(bake_opts, format),
     .count = offsetof(bake_opts, format_given),
     .help = "merl: a MERL .binary table; rgl: an RGL .bsdf file\n"
             "(Mitsuba 3's 'measured'). Default: from FILE's name,\n"
             ".binary or .bsdf; any other name needs --format"},
    {.name = "--theta-count", .type = CLI_INT, .arg = "T", .lo = 2,
     .hi = TSB_RGL_MAX_THETA, .field = offsetof(bake_opts, ro.theta_count),
     .count = offsetof(bake_opts, theta_given),
     .help = "rgl: T incidence angles theta_i, 2 <= T <= 256\n"
             "(default 64), denser toward grazing"},
    {.name = "--grid", .type = CLI_INT, .arg = "N", .lo = 2,
     .hi = TSB_RGL_MAX_GRID, .field = offsetof(bake_opts, ro.grid),
     .count = offsetof(bake_opts, grid_given),
     .help = "rgl: an N x N half-vector grid per theta_i,\n"
             "2 <= N <= 1024 (default 160; 26 MB with T = 64)"},
    {.name = "--sample", .type = CLI_ENUM, .arg = "centre|edge",
     .names = samples, .field = offsetof(bake_opts, sample),
     .count = offsetof(bake_opts, sample_given),
     .help = "where each bin is sampled: its centre in index\n"
             "space (default) or its exact lower edge"},
    {.name = "--supersample", .type = CLI_INT, .arg = "N", .lo = 1,
     .hi = TSB_MAX_SUPERSAMPLE, .field = offsetof(bake_opts, bo.supersample),
     .count = offsetof(bake_opts, supersample_given),
     .help = "average N^3 stratified points per bin, 1 <= N <= 16\n"
             "(default 1: one point)"},
    {.name = "--horizon", .type = CLI_ENUM, .arg = "above|points",
     .names = horizons, .field = offsetof(bake_opts, horizon),
     .count = offsetof(bake_opts, horizon_given),
     .help = "what a bin that straddles the horizon holds: the\n"
             "mean over its part above the horizon (default), or\n"
             "its sample points with those below counting as 0\n"
             "(tsbrdf 0.1's rule)"},
    CLI_OPT_THREADS("use N threads, 1 <= N <= 1024 (default: OpenMP's,\n"
                    "OMP_NUM_THREADS or one per core)"),
    CLI_OPT_PROGRESS,
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] -o FILE [--format merl|rgl]\n"
    "                   [--sample centre|edge] [--supersample N]\n"
    "                   [--horizon above|points] [--theta-count T] [--grid N]\n"
    "                   [--threads N] [--progress]",
    "Bakes the material into a file renderers read: with --format rgl (or\n"
    "a FILE ending in .bsdf) an RGL .bsdf file, the format of Mitsuba 3's\n"
    "'measured' material (formats/rgl-bsdf.md: T x N x N values, 26 MB by\n"
    "default; --theta-count and --grid set the resolution); with --format\n"
    "merl (or a FILE ending in .binary) a MERL .binary table (90 x 90 x 180 bins of\n"
    "theta_h, theta_d, phi_d, planar R, G, B; 34,992,012 bytes) as MERL's\n"
    "reader, pbrt-v2 'measured' and BRDF Explorer read it. Bins below the\n"
    "horizon hold 0; a bin that straddles it holds the mean over its part\n"
    "above it (--horizon), so that no pair above the horizon reads 0.\n"
    "The file is written to a temporary file beside FILE and renamed over\n"
    "FILE at the end: on any failure, or on SIGINT, SIGTERM, SIGHUP or\n"
    "another signal that ends a process, no partial FILE and no temporary\n"
    "is left, and a FILE that existed is unchanged (a signal that was\n"
    "ignored when tsbrdf started, as under nohup, stays ignored).\n\n"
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

/* 1 if name ends in suffix. */
static int ends_in(const char *name, const char *suffix)
{
    size_t n = strlen(name), k = strlen(suffix);
    return n > k && strcmp(name + n - k, suffix) == 0;
}

static int run(cli_base *b)
{
    bake_opts *o = (bake_opts *)b;
    int rc = cli_output_check(b->cmd, b->output, "");

    if (rc != CLI_OK)
        return rc;
    if (!o->format_given) {
        if (ends_in(b->output, ".bsdf"))
            o->format = FORMAT_RGL;
        else if (ends_in(b->output, ".binary"))
            o->format = FORMAT_MERL;
        else
            return cli_usage(b->cmd, "cannot tell the format from the name of "
                             "-o FILE: end it in .binary (MERL) or .bsdf "
                             "(RGL), or give --format merl|rgl");
    }
    if (o->format == FORMAT_MERL && (o->theta_given || o->grid_given))
        return cli_usage(b->cmd, "%s is for --format rgl",
                         o->theta_given ? "--theta-count" : "--grid");
    if (o->format == FORMAT_RGL &&
        (o->sample_given || o->supersample_given || o->horizon_given))
        return cli_usage(b->cmd, "%s is for --format merl",
                         o->sample_given ? "--sample"
                         : o->supersample_given ? "--supersample" : "--horizon");
    return cli_model(b, TSB_PATH_VECTOR, &o->model);
}

static void describe(cli_base *b)
{
    const bake_opts *o = (const bake_opts *)b;
    int n = o->bo.supersample;

    if (o->format == FORMAT_RGL) {
        int t = o->ro.theta_count ? o->ro.theta_count : TSB_RGL_DEFAULT_THETA;
        int g = o->ro.grid ? o->ro.grid : TSB_RGL_DEFAULT_GRID;
        cli_detail(b->cmd, "output %s: RGL .bsdf, %d theta_i x %d x %d grid "
                           "(the material is in its description)",
                   b->output, t, g, g);
        cli_detail_threads(b->cmd, b->threads);
        return;
    }

    cli_detail(b->cmd, "output %s: MERL table %d x %d x %d bins x 3 "
                       "channels, %ld bytes, no metadata (the effects are "
                       "not recorded)",
               b->output, TSB_MERL_THETA_H, TSB_MERL_THETA_D, TSB_MERL_PHI_D,
               (long)TSB_MERL_FILE_SIZE);
    cli_detail(b->cmd, "sample %s, %d point%s per bin, horizon %s",
               samples[o->sample], n > 1 ? n * n * n : 1, n > 1 ? "s" : "",
               horizons[o->horizon]);
    cli_detail_threads(b->cmd, b->threads);
}

static tsb_status work(cli_base *b, tsb_diag *diag)
{
    bake_opts *o = (bake_opts *)b;

    if (o->format == FORMAT_RGL) {
        o->ro.threads = b->threads;
        o->ro.progress = cli_progress_report;
        o->ro.progress_user = &b->progress;
        return tsb_rgl_bake_file(&o->model, &o->ro, b->output, diag);
    }
    o->bo.sample = (tsb_sample)o->sample;
    o->bo.horizon = (tsb_horizon)o->horizon;
    o->bo.threads = b->threads;
    o->bo.progress = cli_progress_report;
    o->bo.progress_user = &b->progress;
    return tsb_merl_bake_file(&o->model, &o->bo, b->output, diag);
}

const cli_command cli_bake_command = {
    .name = "bake", .summary = "bake a MERL .binary table or an RGL .bsdf file",
    .help = &help,
    .options = {bake_options}, .material = 1, .size = sizeof(bake_opts),
    .run = run, .describe = describe, .work = work};
