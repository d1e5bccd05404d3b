/* cmd_bench.c - "tsbrdf bench": what each accuracy setting costs on this
 * machine, in one run. Every row is a task and a setting with its median
 * wall-clock time, the bytes of the file it makes, and its error against
 * an independent, more accurate reference that the output names:
 *   G, rho          the paper and vector paths vs the long double paper
 *                   path (tsb_*_reference_deg), at seeded random pairs;
 *   merl-*          the bake at the bin centre and supersampled, read back
 *                   as MERL's reader does vs the analytic BRDF, and vs the
 *                   bin mean; the write; the bake per thread count;
 *   lobes-*         EXR lobes per resolution, pixel type and compression,
 *                   bilinear reconstruction vs the BRDF at the exact h;
 *   albedo          the quadrature per sample count vs a converged one;
 *   effects-*       the bake and lobes with one effect off vs all on.
 * It is a benchmark, not a test: nothing is checked. Files go to a private
 * directory under $TMPDIR, removed at the end, also after a signal. */
#include "bench.h"
#include "cli.h"

#include "driver.h"
#include "signals.h"

#include <tsbrdf.h>

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct bench_opts {
    cli_base base;
    bench_plan plan; /* the table fills it; 0: not given */
    bench b;
} bench_opts;

/* A list of up to BENCH_LIST_MAX integers in [1, hi] into plan.FIELD. */
#define BENCH_LIST(name_, hi_, field_, help_)                                \
    {.name = name_, .type = CLI_INTS, .arg = "LIST", .lo = 1, .hi = hi_,     \
     .max = BENCH_LIST_MAX, .field = offsetof(bench_opts, plan.field_),      \
     .count = offsetof(bench_opts, plan.n##field_), .help = help_}

static const cli_opt bench_options[] = {
    {.name = "--csv", .type = CLI_FLAG, .field = offsetof(bench_opts, plan.csv),
     .help = "print the table as CSV: the header\n"
             "task,setting,seconds,bytes,max_rel_err,rms_rel_err\n"
             "then one line per row, empty where a column does not\n"
             "apply (no 'references:' section)"},
    {.name = "--plot", .type = CLI_FILE, .arg = "FILE.svg",
     .field = offsetof(bench_opts, plan.plot),
     .help = "also draw max_rel_err against seconds (log-log), one\n"
             "series per task that has errors, points labelled by\n"
             "setting, dashed lines at DBL_EPSILON and 2^-11 (half);\n"
             "rows without errors (all on) are not drawn. Written\n"
             "beside FILE.svg and renamed over it at the end"},
    {.name = "--quick", .type = CLI_FLAG,
     .field = offsetof(bench_opts, plan.quick),
     .help = "much smaller sizes and counts (a second or two, for\n"
             "tests): 10^4 pairs, 200 bins, lobes at N = 64, 128\n"
             "(N = 128 for the other lobes rows, 2500 points per\n"
             "psi), albedo to 256 vs 1024, supersample list 1,2,\n"
             "--repeat 1, unless given"},
    {.name = "--repeat", .type = CLI_INT, .arg = "N", .lo = 1,
     .hi = BENCH_REPEAT_MAX, .field = offsetof(bench_opts, plan.repeat),
     .help = "runs per timing, 1 to 1000, of which the median\n"
             "is printed (default 3)"},
    BENCH_LIST("--threads-list", TSB_MAX_THREADS, threads,
               "thread counts of the merl-threads rows, comma-\n"
               "separated, each 1 to 1024, at most 16 (default 1,2)"),
    BENCH_LIST("--supersample-list", TSB_MAX_SUPERSAMPLE, supersample,
               "supersampling levels N of the merl-* rows, each 1\n"
               "to 16, at most 16 of them; 1 is the bin centre\n"
               "(default 1,2,3,4)"),
    CLI_OPT_PROGRESS,
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] [--csv] [--plot FILE.svg] [--quick]\n"
    "                    [--repeat N] [--threads-list LIST]\n"
    "                    [--supersample-list LIST] [--progress]",
    "Measures, in one run on this machine, what each accuracy setting costs\n"
    "and how accurate it is, for the material (default " TSB_DEFAULT_PRESET
    "), and\n"
    "prints a table: task, setting, seconds (median wall clock of --repeat\n"
    "runs, CLOCK_MONOTONIC), bytes (size of the file made), max_rel_err and\n"
    "rms_rel_err (|value - reference| / reference over the points and\n"
    "channels where the reference is > 0), then a 'references:' section\n"
    "naming each task's reference and how its points were drawn. Random\n"
    "sets come from splitmix64 with fixed seeds (printed), so every run\n"
    "uses the same points. Rows:\n"
    "  G             G/cos(theta) along the paper path and the vector path,\n"
    "                seconds per 10^6 calls on one thread; error vs the\n"
    "                long double paper path at 10^6 random pairs (w_i, w_o\n"
    "                independently uniform in solid angle over the upper\n"
    "                hemisphere)\n"
    "  rho           the whole BRDF (tsb_eval_deg) along each path, likewise\n"
    "  merl-lookup   the RGB MERL bake in memory at the bin centre and at\n"
    "                each --supersample N (N^3 points per bin), default\n"
    "                threads: seconds; bytes of the file; error of the value\n"
    "                MERL's nearest-bin reader returns vs the analytic BRDF\n"
    "                at the first 10^5 of those pairs; beside each, the\n"
    "                same with --horizon points (the rule before)\n"
    "  merl-binmean  the same bakes: the stored value vs the bin mean from\n"
    "                16^3 stratified points, at 2000 random bins\n"
    "  merl-write    tsb_merl_write of one table (not in the bake times)\n"
    "  merl-threads  the bake per thread count and supersampling level\n"
    "  lobes-size    tsb_lobes_write of psi = 10,45,60,75 at N = 64, 128,\n"
    "                256, 512 (float, no compression): seconds, bytes, error\n"
    "                of bilinear interpolation between pixel centres vs the\n"
    "                BRDF at the exact half vector, at random points in the\n"
    "                disk whose 4 neighbouring pixels are all inside (A = 1)\n"
    "  lobes-pixel   N = 256 with float or half pixels, likewise\n"
    "  lobes-compression  N = 256 with none, zip, piz: seconds, bytes\n"
    "  albedo        tsb_albedo_deg at psi = 45 with 16 to 2048 points per\n"
    "                axis vs 8192 points (the converged value)\n"
    "  effects-merl  the centre bake with every effect on (whatever the\n"
    "                material's --effects), then with one off: error vs\n"
    "                the all-on table\n"
    "  effects-lobes the lobes write (N = 256) likewise, error vs the\n"
    "                all-on image\n"
    "  rgl-bake      tsb_rgl_bake_file at 64x160 (the default): seconds, bytes\n"
    "  batch         tsb_eval, tsb_eval_n, tsb_eval_soa, tsb_sample_dir and\n"
    "                tsb_sample_dir_n at the lookup pairs, seconds per 10^6\n"
    "                on one thread, beside the careful path alone (tsb_eval\n"
    "                before its fast path); the error of tsb_eval,\n"
    "                tsb_eval_n and tsb_eval_soa vs that path\n"
    "The G, rho, lookup and albedo loops run on one thread; bakes and lobes\n"
    "use OpenMP's default threads. A default run takes about a minute on\n"
    "two idle cores (44 s measured; longer when they are busy) and --quick\n"
    "a few seconds (the albedo reference alone about 20 s); SIGINT,\n"
    "SIGTERM or another signal that ends a process stops it at the next\n"
    "check (an albedo call is not\n"
    "interrupted) and remove the temporary directory, made with mkdtemp\n"
    "under $TMPDIR (else /tmp). The progress bar (standard error a\n"
    "terminal, or --progress) counts the rows; within a bake or a lobes\n"
    "write it follows the library, elsewhere it moves when a row is done\n"
    "(the albedo reference is one long step).",
    "  0  the table was printed (and the plot written)\n"
    "  1  memory, the temporary directory, a write or the plot failed\n"
    "  2  a usage error: an unknown or bad option, an argument\n"
    "  On SIGINT, SIGTERM or another signal that ends a process, once the\n"
    "  directory is removed, tsbrdf ends by that same signal (status 128+N\n"
    "  in a shell; 'tsbrdf: bench: interrupted')",
    CLI_VERBOSE_MATERIAL("bench") ";\n"
    "then the temporary directory, the sizes and counts\n"
    "of the run, and at the end its time"};

/* What the options left at 0 (not given) and what --quick decides. */
static void plan_defaults(bench_plan *p)
{
    if (p->nthreads == 0) {
        p->threads[0] = 1;
        p->threads[1] = 2;
        p->nthreads = 2;
    }
    if (p->nsupersample == 0) {
        int i, n = p->quick ? 2 : 4;
        for (i = 0; i < n; i++)
            p->supersample[i] = i + 1;
        p->nsupersample = n;
    }
    if (p->repeat == 0)
        p->repeat = p->quick ? 1 : 3;
    p->eval_pairs = p->quick ? 10000 : 1000000;
    p->merl_pairs = p->quick ? 10000 : 100000;
    p->merl_bins = p->quick ? 200 : 2000;
    p->lobe_sizes[0] = 64;
    p->lobe_sizes[1] = 128;
    p->lobe_sizes[2] = 256;
    p->lobe_sizes[3] = 512;
    p->nlobe_sizes = p->quick ? 2 : 4;
    p->lobe_size = p->quick ? 128 : 256;
    p->lobe_points = p->quick ? 2500 : 25000;
    p->albedo_max = p->quick ? 256 : 2048;
    p->albedo_ref = p->quick ? 1024 : TSB_ALBEDO_MAX_SAMPLES;
}

/* The rows the run prints, as the tasks below make them (the progress
 * counts them). */
static int count_rows(const bench_plan *p)
{
    int n = 2 + 2, k;                    /* G, rho: paper and vector     */

    n += 3 * p->nsupersample + 1;        /* merl-lookup x 2, -binmean, -write */
    n += p->nthreads * p->nsupersample;  /* merl-threads                 */
    n += p->nlobe_sizes + 2 + 3;         /* lobes-size, -pixel, -compr.  */
    for (k = 16; k <= p->albedo_max; k *= 2)
        n++;                             /* albedo                       */
    return n + 4 + 4 + 1 + 3;            /* effects-merl, -lobes; rgl-bake;
                                            batch                        */
}

/* -v: what this run will measure. */
static void describe_plan(const bench *b)
{
    const bench_plan *p = b->plan;
    char sizes[64] = "";
    size_t used = 0;
    int i;

    if (!cli_verbose())
        return;
    for (i = 0; i < p->nlobe_sizes; i++)
        used += (size_t)snprintf(sizes + used, sizeof sizes - used, "%s%d",
                                 i ? "," : "", p->lobe_sizes[i]);
    cli_detail(b->cmd, "temporary directory %s", b->dir);
    cli_detail(b->cmd, "%ld pairs (the first %ld for merl-lookup), %d bins, "
                       "lobes at N = %s and %d, %ld points per psi, albedo "
                       "16 to %d vs %d, %d run%s per timing, %d rows",
               p->eval_pairs, p->merl_pairs, p->merl_bins, sizes,
               p->lobe_size, p->lobe_points, p->albedo_max, p->albedo_ref,
               p->repeat, p->repeat == 1 ? "" : "s", b->rows_total);
}

static int run(bench *b, const char *material)
{
    const bench_plan *p = b->plan;
    tsb_vec3 *wi = malloc(sizeof *wi * (size_t)p->merl_pairs);
    tsb_vec3 *wo = malloc(sizeof *wo * (size_t)p->merl_pairs);
    paper_pair *pairs = NULL;
    char effects[64];
    int rc = CLI_OK;

    if (!wi || !wo ||
        !(pairs = bench_draw_pairs(p->eval_pairs, wi, wo, p->merl_pairs))) {
        rc = bench_failed(b, "bench", TSB_ERR_NOMEM, NULL);
        goto done;
    }
    tsb_effects_format(b->model.mat.effects, effects, sizeof effects);
    if (p->csv) {
        printf("task,setting,seconds,bytes,max_rel_err,rms_rel_err\n");
    } else {
        printf("tsbrdf bench: material %s (effects %s), median of %d run%s"
               "%s\n\n",
               material, effects, p->repeat, p->repeat == 1 ? "" : "s",
               p->quick ? ", --quick sizes" : "");
        printf("%-18s %-16s %10s %10s %11s %11s\n", "task", "setting",
               "seconds", "bytes", "max_rel_err", "rms_rel_err");
    }
    bench_flush_stdout(b);
    if ((rc = bench_task_paths(b, pairs, 0)) != CLI_OK ||
        (rc = bench_task_paths(b, pairs, 1)) != CLI_OK ||
        (rc = bench_task_merl(b, wi, wo)) != CLI_OK ||
        (rc = bench_task_lobes(b)) != CLI_OK ||
        (rc = bench_task_albedo(b)) != CLI_OK ||
        (rc = bench_task_effects_merl(b)) != CLI_OK ||
        (rc = bench_task_effects_lobes(b)) != CLI_OK ||
        (rc = bench_task_rgl(b)) != CLI_OK ||
        (rc = bench_task_batch(b, wi, wo)) != CLI_OK)
        goto done;
    cli_progress_end(b->progress, 1); /* before the references, on stdout */
    if (!p->csv)
        bench_put_references(b);
    if (p->plot)
        rc = bench_write_plot(b, material);
    bench_flush_stdout(b);
    if (rc == CLI_OK && (b->out_errno != 0 || ferror(stdout))) {
        /* One message, with the errno of the write that failed; the
         * error flag is cleared (the failed flush dropped what it held)
         * so that the program's last check of stdout does not say it a
         * second time with whatever errno is left by then. */
        cli_error(b->cmd, "cannot write to standard output: %s",
                  cli_stdout_why());
        rc = CLI_FAIL;
    }
    if (b->out_errno != 0)
        clearerr(stdout);
done:
    free(pairs);
    free(wo);
    free(wi);
    return rc;
}

static int run_bench(cli_base *base)
{
    bench_opts *o = (bench_opts *)base;
    const char *cmd = base->cmd;
    bench_plan *plan = &o->plan;
    bench *b = &o->b;
    char material[96];
    int rc, rc2;

    plan_defaults(plan);
    b->cmd = cmd;
    b->plan = plan;
    if ((rc = cli_material_build(&base->mat, cmd, TSB_PATH_VECTOR,
                                 &b->model)) != CLI_OK ||
        (rc = cli_material_build(&base->mat, cmd, TSB_PATH_PAPER,
                                 &b->paper)) != CLI_OK)
        return rc;
    cli_material_detail(&base->mat, cmd, &b->model);
    cli_detail(cmd, "path paper too, for the G and rho rows");
    snprintf(material, sizeof material, "%s%s",
             base->mat.preset ? base->mat.preset : TSB_DEFAULT_PRESET,
             cli_material_changed(&base->mat) ? " as changed by the options"
                                              : "");
    if (plan->plot && !bench_plot_target_ok(cmd, plan->plot))
        return CLI_FAIL;
    b->times = malloc(sizeof(double) * (size_t)plan->repeat);
    b->rows = malloc(sizeof *b->rows * BENCH_MAX_ROWS);
    if (!b->times || !b->rows) {
        free(b->times);
        free(b->rows);
        return bench_failed(b, "bench", TSB_ERR_NOMEM, NULL);
    }
    b->rows_total = count_rows(plan);
    b->progress = &base->progress;
    if ((rc = cli_work_start(base)) != CLI_OK) {
        free(b->times);
        free(b->rows);
        return rc;
    }
    rc = bench_make_dir(b);
    if (rc == CLI_OK) {
        describe_plan(b);
        rc = run(b, material);
    }
    cli_progress_end(&base->progress, rc == CLI_OK); /* if run() did not */
    rc2 = bench_remove_dir(b);
    if (rc == CLI_OK && rc2 == CLI_OK)
        cli_detail(cmd, "done in %.1f s",
                   cli_progress_elapsed(&base->progress));
    if (rc == CLI_OK)
        rc = rc2;
    free(b->merl_path);
    free(b->lobes_path);
    free(b->times);
    free(b->rows);
    return rc;
}

/* Its work is many library calls, each with its own ending (bench.h):
 * run_bench() starts the signal handlers and the bar itself. */
const cli_command cli_bench_command = {
    .name = "bench",
    .summary = "what each accuracy setting costs, and how accurate it is",
    .help = &help, .options = {bench_options}, .material = 1,
    .size = sizeof(bench_opts), .run = run_bench};
