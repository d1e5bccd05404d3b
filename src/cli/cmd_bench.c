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
 * directory under $TMPDIR, removed at the end, also after SIGINT/SIGTERM. */
#include "cli.h"

#include "args.h"
#include "numbers.h"
#include "options.h"
#include "progress.h"
#include "signals.h"
#include "svg.h"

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

enum {
    BENCH_THREADS = 1,
    BENCH_SUPERSAMPLE,
    BENCH_REPEAT,
    BENCH_CSV,
    BENCH_PLOT,
    BENCH_QUICK
};

#define BENCH_LIST_MAX 16
#define BENCH_REPEAT_MAX 1000
#define BENCH_SEED 1967u         /* the paper's year; pairs use it, bins */
#define BENCH_BIN_SUB 16         /* +1, lobe points +2                    */
#define BENCH_ALBEDO_PSI 45.0
#define BENCH_LOBE_PSI_COUNT 4

/* The lobes' incidence angles: tsbrdf lobes' default (the paper's Fig. 2). */
static const double lobe_psi[BENCH_LOBE_PSI_COUNT] = {10.0, 45.0, 60.0, 75.0};

static const cli_option bench_options[] = {
    {"--csv", NULL, NULL, BENCH_CSV,
     "print the table as CSV: the header\n"
     "task,setting,seconds,bytes,max_rel_err,rms_rel_err\n"
     "then one line per row, empty where a column does not\n"
     "apply (no 'references:' section)"},
    {"--plot", NULL, "FILE.svg", BENCH_PLOT,
     "also draw max_rel_err against seconds (log-log), one\n"
     "series per task that has errors, points labelled by\n"
     "setting, dashed lines at DBL_EPSILON and 2^-11 (half);\n"
     "rows without errors (all on) are not drawn. Written\n"
     "beside FILE.svg and renamed over it at the end"},
    {"--quick", NULL, NULL, BENCH_QUICK,
     "much smaller sizes and counts (a second or two, for\n"
     "tests): 10^4 pairs, 200 bins, lobes at N = 64, 128\n"
     "(N = 128 for the other lobes rows, 2500 points per\n"
     "psi), albedo to 256 vs 1024, supersample list 1,2,\n"
     "--repeat 1, unless given"},
    {"--repeat", NULL, "N", BENCH_REPEAT,
     "runs per timing, 1 to 1000, of which the median\n"
     "is printed (default 3)"},
    {"--threads-list", NULL, "LIST", BENCH_THREADS,
     "thread counts of the merl-threads rows, comma-\n"
     "separated, each 1 to 1024, at most 16 (default 1,2)"},
    {"--supersample-list", NULL, "LIST", BENCH_SUPERSAMPLE,
     "supersampling levels N of the merl-* rows, each 1\n"
     "to 16, at most 16 of them; 1 is the bin centre\n"
     "(default 1,2,3,4)"},
    CLI_PROGRESS_OPTION,
    {NULL, NULL, NULL, 0, NULL}};

const cli_help cli_bench_help = {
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
    "                at the first 10^5 of those pairs\n"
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
    "The G, rho, lookup and albedo loops run on one thread; bakes and lobes\n"
    "use OpenMP's default threads. A default run takes about half a minute\n"
    "on two cores (the albedo reference alone about 20 s); SIGINT or\n"
    "SIGTERM stop it at the next check (an albedo call is not\n"
    "interrupted) and remove the temporary directory, made with mkdtemp\n"
    "under $TMPDIR (else /tmp). The progress bar (standard error a\n"
    "terminal, or --progress) counts the rows; within a bake or a lobes\n"
    "write it follows the library, elsewhere it moves when a row is done\n"
    "(the albedo reference is one long step).",
    bench_options, 1,
    "  0  the table was printed (and the plot written)\n"
    "  1  memory, the temporary directory, a write or the plot failed, or\n"
    "     it was interrupted by SIGINT or SIGTERM\n"
    "  2  a usage error: an unknown or bad option, an argument",
    CLI_VERBOSE_MATERIAL("bench") ";\n"
    "then the temporary directory, the sizes and counts\n"
    "of the run, and at the end its time"};

/* ------------------------------------------------------------------ */
/* Time, random numbers, errors.                                       */
/* ------------------------------------------------------------------ */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* splitmix64 (as tests/tsb_test.h): the same points on every machine. */
typedef struct rng {
    uint64_t s;
} rng;

static uint64_t rng_u64(rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static double rng_unit(rng *r)
{
    return (double)(rng_u64(r) >> 11) * (1.0 / 9007199254740992.0);
}

/* Uniform in solid angle over the upper hemisphere: cos theta uniform in
 * [0, 1), phi uniform in [0, 2 pi). */
static tsb_vec3 rng_hemisphere(rng *r)
{
    double c = rng_unit(r), ph = 2.0 * M_PI * rng_unit(r);
    double s = sqrt(fmax(0.0, 1.0 - c * c));
    tsb_vec3 w;
    w.x = s * cos(ph);
    w.y = s * sin(ph);
    w.z = c;
    return w;
}

/* Relative errors |value - ref| / ref where ref > 0: max and RMS. */
typedef struct err_acc {
    double max, sum2;
    long long n;
} err_acc;

static void err_add(err_acc *e, double value, long double ref)
{
    double d;
    if (!(ref > 0))
        return;
    d = (double)(fabsl((long double)value - ref) / ref);
    if (isnan(d) || d > e->max) /* a NaN stays, as a value no one can read */
        e->max = d;
    e->sum2 += d * d;
    e->n++;
}

/* ------------------------------------------------------------------ */
/* The run: its settings, its rows, its temporary directory.           */
/* ------------------------------------------------------------------ */

typedef struct bench_plan {
    int threads[BENCH_LIST_MAX], nthreads;
    int supersample[BENCH_LIST_MAX], nsupersample;
    int repeat, csv, quick;
    const char *plot;
    long eval_pairs;     /* G and rho                                */
    long merl_pairs;     /* the first of them, for merl-lookup       */
    int merl_bins;       /* merl-binmean                             */
    int lobe_sizes[4], nlobe_sizes;
    int lobe_size;       /* lobes-pixel, -compression, effects-lobes  */
    long lobe_points;    /* bilinear error points per psi            */
    int albedo_max, albedo_ref;
} bench_plan;

typedef struct bench_row {
    const char *task;
    char setting[32];
    double seconds;          /* NaN: empty */
    long long bytes;         /* < 0: empty */
    double max_err, rms_err; /* NaN: empty */
} bench_row;

typedef struct bench {
    const char *cmd;
    const bench_plan *plan;
    tsb_model model;  /* the material, vector path */
    tsb_model paper;  /* the same, paper path      */
    char *dir;        /* the temporary directory, NULL until made */
    char *merl_path, *lobes_path;
    double *times;    /* plan->repeat timings      */
    bench_row *rows;
    size_t nrows, printed;
    int bins_used;    /* merl-binmean bins with a mean > 0 */
    const char *tmp_base;
    cli_progress *progress;  /* by rows: rows_done of rows_total        */
    int rows_done, rows_total;
} bench;

#define BENCH_MAX_ROWS 512 /* 16 x 16 merl-threads rows and all the others */

static bench_row *add_row(bench *b, const char *task, const char *setting)
{
    bench_row *r;
    if (b->nrows >= BENCH_MAX_ROWS)
        return NULL;
    r = &b->rows[b->nrows++];
    r->task = task;
    snprintf(r->setting, sizeof r->setting, "%s", setting);
    r->seconds = NAN;
    r->bytes = -1;
    r->max_err = r->rms_err = NAN;
    return r;
}

static void set_errors(bench_row *r, const err_acc *e)
{
    if (!r || e->n == 0)
        return;
    r->max_err = e->max;
    r->rms_err = sqrt(e->sum2 / (double)e->n);
}

/* n more rows are measured: the progress moves on to the next. */
static void advance(bench *b, int n)
{
    b->rows_done += n;
    cli_progress_span(b->progress, (double)b->rows_done / b->rows_total,
                      (double)(b->rows_done + 1) / b->rows_total);
}

/* Prints the rows measured since the last call, as they come. */
static void flush_rows(bench *b)
{
    if (b->printed < b->nrows)
        cli_progress_hide(b->progress); /* stdout may be its terminal */
    for (; b->printed < b->nrows; b->printed++) {
        const bench_row *r = &b->rows[b->printed];
        char sec[32] = "", bytes[32] = "", mx[32] = "", rms[32] = "";
        const char *none = b->plan->csv ? "" : "-";
        if (isnan(r->seconds))
            snprintf(sec, sizeof sec, "%s", none);
        else
            snprintf(sec, sizeof sec, b->plan->csv ? "%.6g" : "%.4g",
                     r->seconds);
        if (r->bytes < 0)
            snprintf(bytes, sizeof bytes, "%s", none);
        else
            snprintf(bytes, sizeof bytes, "%lld", r->bytes);
        if (isnan(r->max_err)) {
            snprintf(mx, sizeof mx, "%s", none);
            snprintf(rms, sizeof rms, "%s", none);
        } else {
            snprintf(mx, sizeof mx, b->plan->csv ? "%.6g" : "%.3g",
                     r->max_err);
            snprintf(rms, sizeof rms, b->plan->csv ? "%.6g" : "%.3g",
                     r->rms_err);
        }
        if (b->plan->csv)
            printf("%s,%s,%s,%s,%s,%s\n", r->task, r->setting, sec, bytes,
                   mx, rms);
        else
            printf("%-18s %-13s %10s %10s %11s %11s\n", r->task, r->setting,
                   sec, bytes, mx, rms);
    }
    fflush(stdout);
}

/* Adds and prints a row of seconds, bytes and errors (e may be NULL). */
static void put_row(bench *b, const char *task, const char *setting,
                    double seconds, long long bytes, const err_acc *e)
{
    bench_row *row = add_row(b, task, setting);
    if (row) {
        row->seconds = seconds;
        row->bytes = bytes;
        if (e)
            set_errors(row, e);
    }
    flush_rows(b);
    advance(b, 1);
}

/* The exit status of a failed step, "interrupted" if a signal caused it. */
static int failed(const bench *b, const char *what, tsb_status st,
                  const tsb_diag *diag)
{
    if (st == TSB_ERR_CANCELLED || cli_interrupted()) {
        cli_error(b->cmd, "interrupted");
        return CLI_FAIL;
    }
    return cli_status(b->cmd, what, st, diag);
}

/* Nonzero once a signal has arrived: the caller returns through failed(). */
static int stopped(void)
{
    return cli_interrupted() != 0;
}

#define CHECK_EVERY 4096 /* points between two looks at the signal flag */

static long long file_bytes(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long long)st.st_size : -1;
}

static int make_dir(bench *b)
{
    const char *base = getenv("TMPDIR");
    size_t len;

    if (!base || !base[0])
        base = "/tmp";
    b->tmp_base = base;
    len = strlen(base) + 64;
    b->dir = malloc(len);
    b->merl_path = malloc(len);
    b->lobes_path = malloc(len);
    if (!b->dir || !b->merl_path || !b->lobes_path) {
        free(b->dir);
        b->dir = NULL;
        return failed(b, "bench", TSB_ERR_NOMEM, NULL);
    }
    snprintf(b->dir, len, "%s/tsbrdf-bench.XXXXXX", base);
    if (!mkdtemp(b->dir)) {
        cli_error(b->cmd, "cannot create a directory in '%s': %s", base,
                  strerror(errno));
        free(b->dir);
        b->dir = NULL;
        return CLI_FAIL;
    }
    snprintf(b->merl_path, len, "%s/table.binary", b->dir);
    snprintf(b->lobes_path, len, "%s/lobes.exr", b->dir);
    return CLI_OK;
}

/* Removes our two files (absent is fine) and the directory. */
static int remove_dir(bench *b)
{
    int rc = CLI_OK;
    if (!b->dir)
        return CLI_OK;
    remove(b->merl_path);
    remove(b->lobes_path);
    if (rmdir(b->dir) != 0) {
        cli_error(b->cmd, "cannot remove '%s': %s", b->dir, strerror(errno));
        rc = CLI_FAIL;
    }
    free(b->dir);
    b->dir = NULL;
    return rc;
}

/* ------------------------------------------------------------------ */
/* G and rho: the two double paths vs the long double paper path.     */
/* ------------------------------------------------------------------ */

typedef struct paper_pair {
    double psi, theta, phi; /* degrees */
} paper_pair;

/* The pairs of every random-pair row: the first `count` of the stream. */
static paper_pair *draw_pairs(long count, tsb_vec3 *wi, tsb_vec3 *wo,
                              long nvec)
{
    paper_pair *p = malloc(sizeof *p * (size_t)count);
    rng r;
    long i;

    if (!p)
        return NULL;
    r.s = BENCH_SEED;
    for (i = 0; i < count; i++) {
        tsb_vec3 a = rng_hemisphere(&r), c = rng_hemisphere(&r);
        tsb_angles_from_vectors(a, c, &p[i].psi, &p[i].theta, &p[i].phi);
        if (i < nvec) {
            wi[i] = a;
            wo[i] = c;
        }
    }
    return p;
}

/* Median seconds per 10^6 calls of one path over the pairs. */
static int time_path(bench *b, const paper_pair *p, long n, int rho,
                     const tsb_model *m, tsb_path path, double *per_million)
{
    volatile double sink = 0.0;
    int r;
    long i;

    for (r = 0; r < b->plan->repeat; r++) {
        double t0 = now(), acc = 0.0;
        for (i = 0; i < n; i++) {
            double v[TSB_CHANNELS];
            if (rho)
                tsb_eval_deg(m, p[i].psi, p[i].theta, p[i].phi, v);
            else
                tsb_g_over_cos_deg(path, p[i].psi, p[i].theta, p[i].phi, v);
            acc += v[0];
            if (i % (CHECK_EVERY * 16) == 0 && stopped())
                return -1;
        }
        b->times[r] = now() - t0;
        sink += acc;
    }
    (void)sink;
    *per_million = median(b->times, b->plan->repeat) * 1e6 / (double)n;
    return 0;
}

/* The G rows (rho = 0) or the rho rows (rho = 1): paper, then vector. */
static int task_paths(bench *b, const paper_pair *p, int rho)
{
    const char *task = rho ? "rho" : "G";
    long n = b->plan->eval_pairs, i;
    err_acc e[2];
    double sec[2];
    int k, c;

    memset(e, 0, sizeof e);
    for (k = 0; k < 2; k++)
        if (time_path(b, p, n, rho, k == 0 ? &b->paper : &b->model,
                      k == 0 ? TSB_PATH_PAPER : TSB_PATH_VECTOR,
                      &sec[k]) != 0)
            return failed(b, task, TSB_ERR_CANCELLED, NULL);
    for (i = 0; i < n; i++) {
        if (i % CHECK_EVERY == 0 && stopped())
            return failed(b, task, TSB_ERR_CANCELLED, NULL);
        if (rho) {
            long double ref[TSB_CHANNELS];
            double v[2][TSB_CHANNELS];
            if (tsb_eval_reference_deg(&b->model, p[i].psi, p[i].theta,
                                       p[i].phi, ref) != TSB_OK ||
                tsb_eval_deg(&b->paper, p[i].psi, p[i].theta, p[i].phi,
                             v[0]) != TSB_OK ||
                tsb_eval_deg(&b->model, p[i].psi, p[i].theta, p[i].phi,
                             v[1]) != TSB_OK)
                continue; /* no finite value (masking off, grazing) */
            for (k = 0; k < 2; k++)
                for (c = 0; c < TSB_CHANNELS; c++)
                    err_add(&e[k], v[k][c], ref[c]);
        } else {
            long double ref;
            double v[2];
            if (tsb_g_over_cos_reference_deg(p[i].psi, p[i].theta, p[i].phi,
                                             &ref) != TSB_OK ||
                tsb_g_over_cos_deg(TSB_PATH_PAPER, p[i].psi, p[i].theta,
                                   p[i].phi, &v[0]) != TSB_OK ||
                tsb_g_over_cos_deg(TSB_PATH_VECTOR, p[i].psi, p[i].theta,
                                   p[i].phi, &v[1]) != TSB_OK)
                continue;
            for (k = 0; k < 2; k++)
                err_add(&e[k], v[k], ref);
        }
    }
    for (k = 0; k < 2; k++)
        put_row(b, task, k == 0 ? "paper" : "vector", sec[k], -1, &e[k]);
    return CLI_OK;
}

/* ------------------------------------------------------------------ */
/* MERL.                                                               */
/* ------------------------------------------------------------------ */

static const double merl_scale[TSB_CHANNELS] = {
    TSB_MERL_SCALE_R, TSB_MERL_SCALE_G, TSB_MERL_SCALE_B};

/* Median seconds of --repeat bakes into table. */
static int time_bake(bench *b, const tsb_model *m, int threads, int n,
                     double *table, double *seconds)
{
    tsb_bake_options bo;
    int r;

    memset(&bo, 0, sizeof bo);
    bo.threads = threads;
    bo.supersample = n;
    bo.progress = cli_progress_report;
    bo.progress_user = b->progress;
    for (r = 0; r < b->plan->repeat; r++) {
        double t0 = now();
        tsb_status st = tsb_merl_bake(m, &bo, table);
        b->times[r] = now() - t0;
        if (st != TSB_OK)
            return failed(b, "bake", st, NULL);
    }
    *seconds = median(b->times, b->plan->repeat);
    return CLI_OK;
}

/* Writes table to the directory (timed; file left for the caller). */
static int write_table(bench *b, const double *table, double *seconds,
                       long long *bytes)
{
    tsb_diag diag;
    tsb_status st;
    double t0 = now();

    diag.message[0] = '\0';
    st = tsb_merl_write(b->merl_path, table, cli_progress_report, b->progress,
                        &diag);
    *seconds = now() - t0;
    if (st != TSB_OK)
        return failed(b, "write", st, &diag);
    *bytes = file_bytes(b->merl_path);
    return CLI_OK;
}

/* The bins of merl-binmean and their means over 16^3 stratified points
 * (tsb_merl_sample_dirs at the sub-bin centres; rho 0 below the horizon,
 * as the bake counts it). */
typedef struct merl_bin {
    size_t cell;                /* phi_d + 180 (theta_d + 90 theta_h) */
    double mean[TSB_CHANNELS];
} merl_bin;

static int bin_means(bench *b, merl_bin *bins)
{
    const int n = BENCH_BIN_SUB;
    rng r;
    int q;

    r.s = BENCH_SEED + 1u;
    b->bins_used = 0;
    for (q = 0; q < b->plan->merl_bins; q++) {
        merl_bin *bin = &bins[q];
        double acc[TSB_CHANNELS] = {0.0, 0.0, 0.0};
        int i = (int)(rng_u64(&r) % TSB_MERL_THETA_H);
        int j = (int)(rng_u64(&r) % TSB_MERL_THETA_D);
        int k = (int)(rng_u64(&r) % TSB_MERL_PHI_D);
        int sa, sb, sc, c;

        if (stopped())
            return failed(b, "merl", TSB_ERR_CANCELLED, NULL);
        bin->cell = (size_t)k +
                    (size_t)TSB_MERL_PHI_D * ((size_t)j + TSB_MERL_THETA_D * (size_t)i);
        for (sa = 0; sa < n; sa++)
            for (sb = 0; sb < n; sb++)
                for (sc = 0; sc < n; sc++) {
                    tsb_vec3 wi, wo;
                    double rho[TSB_CHANNELS];
                    if (tsb_merl_sample_dirs(i, j, k, TSB_SAMPLE_CENTRE, n, sa,
                                             sb, sc, &wi, &wo) != TSB_OK ||
                        !(wi.z > 0.0) || !(wo.z >= 0.0) ||
                        tsb_eval(&b->model, wi, wo, rho) != TSB_OK)
                        continue;
                    for (c = 0; c < TSB_CHANNELS; c++)
                        acc[c] += rho[c];
                }
        for (c = 0; c < TSB_CHANNELS; c++)
            bin->mean[c] = acc[c] / ((double)n * n * n);
        if (bin->mean[0] > 0 || bin->mean[1] > 0 || bin->mean[2] > 0)
            b->bins_used++;
    }
    return CLI_OK;
}

/* Std coordinates of a direction, as a MERL reader takes them. */
static void std_coords(tsb_vec3 w, double *theta, double *phi)
{
    *theta = acos(fmax(-1.0, fmin(1.0, w.z)));
    *phi = atan2(w.y, w.x);
}

static void lookup_errors(const bench *b, const double *table,
                          const tsb_vec3 *wi, const tsb_vec3 *wo,
                          err_acc *e)
{
    long i;
    int c;

    for (i = 0; i < b->plan->merl_pairs; i++) {
        double rho[TSB_CHANNELS], rgb[3], ti, pi, to, po;
        if (tsb_eval(&b->model, wi[i], wo[i], rho) != TSB_OK)
            continue;
        std_coords(wi[i], &ti, &pi);
        std_coords(wo[i], &to, &po);
        tsb_merl_lookup(table, ti, pi, to, po, rgb);
        for (c = 0; c < TSB_CHANNELS; c++)
            err_add(e, rgb[c], rho[c]);
    }
}

static void binmean_errors(const bench *b, const double *table,
                           const merl_bin *bins, err_acc *e)
{
    int q, c;
    for (q = 0; q < b->plan->merl_bins; q++)
        for (c = 0; c < TSB_CHANNELS; c++)
            err_add(e, table[(size_t)c * TSB_MERL_CELLS + bins[q].cell] *
                           merl_scale[c],
                    bins[q].mean[c]);
}

static void setting_ss(char *buf, size_t len, int n)
{
    if (n <= 1)
        snprintf(buf, len, "centre");
    else
        snprintf(buf, len, "ss%d", n);
}

/* merl-lookup, merl-binmean, merl-write, merl-threads. */
static int task_merl(bench *b, const tsb_vec3 *wi, const tsb_vec3 *wo)
{
    const bench_plan *p = b->plan;
    double *table = malloc(sizeof(double) * TSB_MERL_VALUES);
    merl_bin *bins = malloc(sizeof *bins * (size_t)p->merl_bins);
    bench_row look[BENCH_LIST_MAX], mean[BENCH_LIST_MAX];
    long long bytes = -1;
    int s, t, rc = CLI_OK;

    if (!table || !bins) {
        rc = failed(b, "merl", TSB_ERR_NOMEM, NULL);
        goto done;
    }
    /* Touch every page once, and start OpenMP's threads with one untimed
     * bake, so that no timing pays for a first use. */
    memset(table, 0, sizeof(double) * TSB_MERL_VALUES);
    {
        tsb_bake_options bo;
        tsb_status st;
        memset(&bo, 0, sizeof bo);
        bo.progress = cli_progress_report;
        bo.progress_user = b->progress;
        if ((st = tsb_merl_bake(&b->model, &bo, table)) != TSB_OK) {
            rc = failed(b, "bake", st, NULL);
            goto done;
        }
    }
    if ((rc = bin_means(b, bins)) != CLI_OK)
        goto done;
    for (s = 0; s < p->nsupersample; s++) {
        err_acc el, eb;
        double sec, wsec;
        memset(&el, 0, sizeof el);
        memset(&eb, 0, sizeof eb);
        if ((rc = time_bake(b, &b->model, 0, p->supersample[s], table,
                            &sec)) != CLI_OK ||
            (rc = write_table(b, table, &wsec, &bytes)) != CLI_OK)
            goto done;
        remove(b->merl_path);
        if (stopped()) {
            rc = failed(b, "merl", TSB_ERR_CANCELLED, NULL);
            goto done;
        }
        lookup_errors(b, table, wi, wo, &el);
        binmean_errors(b, table, bins, &eb);
        memset(&look[s], 0, sizeof look[s]);
        look[s].task = "merl-lookup";
        setting_ss(look[s].setting, sizeof look[s].setting, p->supersample[s]);
        look[s].seconds = sec;
        look[s].bytes = bytes;
        look[s].max_err = look[s].rms_err = NAN;
        mean[s] = look[s];
        mean[s].task = "merl-binmean";
        set_errors(&look[s], &el);
        set_errors(&mean[s], &eb);
        advance(b, 2); /* its merl-lookup and merl-binmean rows */
    }
    for (s = 0; s < p->nsupersample; s++)
        if (b->nrows < BENCH_MAX_ROWS)
            b->rows[b->nrows++] = look[s];
    for (s = 0; s < p->nsupersample; s++)
        if (b->nrows < BENCH_MAX_ROWS)
            b->rows[b->nrows++] = mean[s];
    flush_rows(b);

    /* The write of the last table, --repeat times. */
    for (s = 0; s < p->repeat; s++) {
        double sec;
        if ((rc = write_table(b, table, &sec, &bytes)) != CLI_OK)
            goto done;
        remove(b->merl_path);
        b->times[s] = sec;
    }
    put_row(b, "merl-write", "write", median(b->times, p->repeat), bytes,
            NULL);

    /* The bake per thread count and level (issue 2's benchmark). */
    for (t = 0; t < p->nthreads; t++) {
        for (s = 0; s < p->nsupersample; s++) {
            char setting[32];
            double sec;
            size_t w;
            if ((rc = time_bake(b, &b->model, p->threads[t],
                                p->supersample[s], table, &sec)) != CLI_OK)
                goto done;
            w = (size_t)snprintf(setting, sizeof setting, "t%d ",
                                 p->threads[t]);
            setting_ss(setting + w, sizeof setting - w, p->supersample[s]);
            put_row(b, "merl-threads", setting, sec, -1, NULL);
        }
    }
done:
    free(bins);
    free(table);
    return rc;
}

/* ------------------------------------------------------------------ */
/* Lobes.                                                              */
/* ------------------------------------------------------------------ */

/* What a file stores: a float, or a half (round to nearest even, 11
 * significant bits, subnormals below 2^-14, +-inf from 65520 on). */
static double as_float(double x)
{
    return (double)(float)x;
}

static double as_half(double x)
{
    double a = fabs(x);
    int e;
    if (!(a < 65520.0))
        return a == a ? copysign(INFINITY, x) : x;
    if (a < 0x1p-14)
        return nearbyint(x * 0x1p24) * 0x1p-24;
    frexp(a, &e);
    return ldexp(nearbyint(ldexp(x, 11 - e)), e - 11);
}

/* The N x N image of one psi, rgba per pixel, RGB rounded by store. */
static int lobe_image(const tsb_model *m, double psi, int size,
                      double (*store)(double), double *img)
{
    int x, y, c;
    for (y = 0; y < size; y++) {
        if (stopped())
            return -1;
        for (x = 0; x < size; x++) {
            double *px = img + 4 * ((size_t)y * size + x);
            if (tsb_lobe_pixel(m, psi, size, x, y, px) != TSB_OK)
                px[0] = px[1] = px[2] = px[3] = 0.0;
            for (c = 0; store && c < 3; c++)
                px[c] = store(px[c]);
        }
    }
    return 0;
}

/* Bilinear reconstruction error of images of every psi at size N, pixels
 * as store rounds them: plan->lobe_points points per psi, (u, v) uniform
 * in the unit disk, redrawn until the 4 pixel centres around it are all
 * inside the image with A = 1; vs tsb_eval at h = (u, v, sqrt(1 - u^2 -
 * v^2)), w_o = 2 (w_i . h) h - w_i. */
static int lobe_errors(bench *b, int size, double (*store)(double),
                       err_acc *e)
{
    double *img = malloc(sizeof(double) * 4 * (size_t)size * (size_t)size);
    rng r;
    int q, c;

    if (!img)
        return failed(b, "lobes", TSB_ERR_NOMEM, NULL);
    r.s = BENCH_SEED + 2u;
    for (q = 0; q < BENCH_LOBE_PSI_COUNT; q++) {
        double sp = sin(lobe_psi[q] * M_PI / 180.0);
        double cp = cos(lobe_psi[q] * M_PI / 180.0);
        long i;
        if (lobe_image(&b->model, lobe_psi[q], size, store, img) != 0) {
            free(img);
            return failed(b, "lobes", TSB_ERR_CANCELLED, NULL);
        }
        for (i = 0; i < b->plan->lobe_points; i++) {
            int tries;
            for (tries = 0; tries < 10000; tries++) {
                double rad = sqrt(rng_unit(&r)), ang = 2.0 * M_PI * rng_unit(&r);
                double u = rad * cos(ang), v = rad * sin(ang);
                double fx = (u + 1.0) * size / 2.0 - 0.5;
                double fy = (1.0 - v) * size / 2.0 - 0.5;
                double x0 = floor(fx), y0 = floor(fy), tx = fx - x0,
                       ty = fy - y0, rho[TSB_CHANNELS], cd;
                const double *p00, *p10, *p01, *p11;
                tsb_vec3 wi, wo, h;
                if (x0 < 0 || y0 < 0 || x0 > size - 2 || y0 > size - 2)
                    continue;
                p00 = img + 4 * ((size_t)y0 * size + (size_t)x0);
                p10 = p00 + 4;
                p01 = p00 + 4 * (size_t)size;
                p11 = p01 + 4;
                if (p00[3] != 1.0 || p10[3] != 1.0 || p01[3] != 1.0 ||
                    p11[3] != 1.0)
                    continue;
                h.x = u;
                h.y = v;
                h.z = sqrt(fmax(0.0, 1.0 - u * u - v * v));
                wi.x = -sp;
                wi.y = 0.0;
                wi.z = cp;
                cd = wi.x * h.x + wi.z * h.z;
                wo.x = 2.0 * cd * h.x - wi.x;
                wo.y = 2.0 * cd * h.y;
                wo.z = 2.0 * cd * h.z - wi.z;
                if (tsb_eval(&b->model, wi, wo, rho) == TSB_OK)
                    for (c = 0; c < TSB_CHANNELS; c++)
                        err_add(e,
                                (1 - ty) * ((1 - tx) * p00[c] + tx * p10[c]) +
                                    ty * ((1 - tx) * p01[c] + tx * p11[c]),
                                rho[c]);
                break;
            }
        }
    }
    free(img);
    return CLI_OK;
}

/* The write of every psi at size N: median seconds of --repeat, and the
 * bytes of the file (removed after each write). */
static int lobes_measure(bench *b, const tsb_model *m, int size,
                         tsb_exr_pixel pixel, tsb_exr_compression compression,
                         double *seconds, long long *bytes)
{
    tsb_exr_options eo;
    int r;

    memset(&eo, 0, sizeof eo);
    eo.width = size;
    eo.pixel = pixel;
    eo.compression = compression;
    eo.progress = cli_progress_report;
    eo.progress_user = b->progress;
    for (r = 0; r < b->plan->repeat; r++) {
        tsb_diag diag;
        tsb_status st;
        double t0 = now();
        diag.message[0] = '\0';
        st = tsb_lobes_write(m, lobe_psi, BENCH_LOBE_PSI_COUNT, &eo,
                             b->lobes_path, &diag);
        b->times[r] = now() - t0;
        if (st != TSB_OK)
            return failed(b, "lobes", st, &diag);
        *bytes = file_bytes(b->lobes_path);
        remove(b->lobes_path);
    }
    *seconds = median(b->times, b->plan->repeat);
    return CLI_OK;
}

/* One lobes row of the material; with store, the bilinear error. */
static int lobes_row(bench *b, const char *task, const char *setting,
                     int size, tsb_exr_pixel pixel,
                     tsb_exr_compression compression,
                     double (*store)(double))
{
    long long bytes = -1;
    double sec;
    err_acc e;
    int rc;

    memset(&e, 0, sizeof e);
    if ((rc = lobes_measure(b, &b->model, size, pixel, compression, &sec,
                            &bytes)) != CLI_OK ||
        (store && (rc = lobe_errors(b, size, store, &e)) != CLI_OK))
        return rc;
    put_row(b, task, setting, sec, bytes, store ? &e : NULL);
    return CLI_OK;
}

static int task_lobes(bench *b)
{
    static const tsb_exr_compression comp[3] = {TSB_EXR_NONE, TSB_EXR_ZIP,
                                                TSB_EXR_PIZ};
    static const char *const comp_name[3] = {"none", "zip", "piz"};
    const bench_plan *p = b->plan;
    char setting[32];
    long long bytes;
    double sec;
    int i, rc;

    /* One untimed write first: OpenEXR's and OpenMP's first use. */
    if ((rc = lobes_measure(b, &b->model, 64, TSB_EXR_FLOAT, TSB_EXR_NONE,
                            &sec, &bytes)) != CLI_OK)
        return rc;
    for (i = 0; i < p->nlobe_sizes; i++) {
        snprintf(setting, sizeof setting, "%d", p->lobe_sizes[i]);
        if ((rc = lobes_row(b, "lobes-size", setting,
                            p->lobe_sizes[i], TSB_EXR_FLOAT, TSB_EXR_NONE,
                            as_float)) != CLI_OK)
            return rc;
    }
    if ((rc = lobes_row(b, "lobes-pixel", "float", p->lobe_size,
                        TSB_EXR_FLOAT, TSB_EXR_NONE, as_float)) != CLI_OK ||
        (rc = lobes_row(b, "lobes-pixel", "half", p->lobe_size,
                        TSB_EXR_HALF, TSB_EXR_NONE, as_half)) != CLI_OK)
        return rc;
    for (i = 0; i < 3; i++)
        if ((rc = lobes_row(b, "lobes-compression", comp_name[i],
                            p->lobe_size, TSB_EXR_FLOAT, comp[i], NULL)) !=
            CLI_OK)
            return rc;
    return CLI_OK;
}

/* ------------------------------------------------------------------ */
/* Albedo.                                                             */
/* ------------------------------------------------------------------ */

static int task_albedo(bench *b)
{
    const bench_plan *p = b->plan;
    double ref[TSB_CHANNELS], err[TSB_CHANNELS];
    tsb_status st;
    int n, r, c;

    st = tsb_albedo_deg(&b->model, BENCH_ALBEDO_PSI, p->albedo_ref, ref, err);
    if (st != TSB_OK)
        return failed(b, "albedo", st, NULL);
    for (n = 16; n <= p->albedo_max; n *= 2) {
        double a[TSB_CHANNELS];
        char setting[32];
        err_acc e;
        for (r = 0; r < p->repeat; r++) {
            double t0 = now();
            if (stopped())
                return failed(b, "albedo", TSB_ERR_CANCELLED, NULL);
            st = tsb_albedo_deg(&b->model, BENCH_ALBEDO_PSI, n, a, err);
            b->times[r] = now() - t0;
            if (st != TSB_OK)
                return failed(b, "albedo", st, NULL);
        }
        memset(&e, 0, sizeof e);
        for (c = 0; c < TSB_CHANNELS; c++)
            err_add(&e, a[c], ref[c]);
        snprintf(setting, sizeof setting, "%d", n);
        put_row(b, "albedo", setting, median(b->times, p->repeat), -1, &e);
    }
    return CLI_OK;
}

/* ------------------------------------------------------------------ */
/* Effects: one off at a time, against all on.                         */
/* ------------------------------------------------------------------ */

static const char *const effect_setting[4] = {"all on", "fresnel off",
                                              "masking off", "diffuse off"};
static const unsigned effect_off[4] = {0u, TSB_EFFECT_FRESNEL,
                                       TSB_EFFECT_MASKING, TSB_EFFECT_DIFFUSE};

static int effects_model(bench *b, int which, tsb_model *m)
{
    tsb_material mat = b->model.mat;
    tsb_status st;
    mat.effects = TSB_EFFECTS_ALL & ~effect_off[which];
    st = tsb_model_init(m, &mat, TSB_PATH_VECTOR);
    return st == TSB_OK ? CLI_OK : failed(b, "effects", st, NULL);
}

static int task_effects_merl(bench *b)
{
    double *all = malloc(sizeof(double) * TSB_MERL_VALUES);
    double *one = malloc(sizeof(double) * TSB_MERL_VALUES);
    int which, rc = CLI_OK;

    if (!all || !one) {
        rc = failed(b, "effects", TSB_ERR_NOMEM, NULL);
        goto done;
    }
    memset(all, 0, sizeof(double) * TSB_MERL_VALUES);
    memset(one, 0, sizeof(double) * TSB_MERL_VALUES);
    for (which = 0; which < 4; which++) {
        tsb_model m;
        double sec;
        err_acc e;
        size_t i;
        if ((rc = effects_model(b, which, &m)) != CLI_OK ||
            (rc = time_bake(b, &m, 0, 1, which ? one : all, &sec)) != CLI_OK)
            goto done;
        memset(&e, 0, sizeof e);
        for (i = 0; which && i < (size_t)TSB_MERL_VALUES; i++)
            err_add(&e, one[i], all[i]);
        put_row(b, "effects-merl", effect_setting[which], sec, -1,
                which ? &e : NULL);
    }
done:
    free(one);
    free(all);
    return rc;
}

static int task_effects_lobes(bench *b)
{
    const int size = b->plan->lobe_size;
    const size_t pixels = (size_t)size * (size_t)size;
    double *all = malloc(sizeof(double) * 4 * pixels * BENCH_LOBE_PSI_COUNT);
    double *one = malloc(sizeof(double) * 4 * pixels);
    int which, q, rc = CLI_OK;

    if (!all || !one) {
        rc = failed(b, "effects", TSB_ERR_NOMEM, NULL);
        goto done;
    }
    for (which = 0; which < 4; which++) {
        long long bytes = -1;
        tsb_model m;
        double sec;
        err_acc e;
        if ((rc = effects_model(b, which, &m)) != CLI_OK ||
            (rc = lobes_measure(b, &m, size, TSB_EXR_FLOAT, TSB_EXR_NONE,
                                &sec, &bytes)) != CLI_OK)
            goto done;
        memset(&e, 0, sizeof e);
        for (q = 0; q < BENCH_LOBE_PSI_COUNT; q++) {
            double *ref = all + 4 * pixels * (size_t)q;
            size_t i;
            int c;
            if (lobe_image(&m, lobe_psi[q], size, NULL,
                           which ? one : ref) != 0) {
                rc = failed(b, "effects", TSB_ERR_CANCELLED, NULL);
                goto done;
            }
            for (i = 0; which && i < pixels; i++)
                for (c = 0; c < 3; c++)
                    err_add(&e, one[4 * i + c], ref[4 * i + c]);
        }
        put_row(b, "effects-lobes", effect_setting[which], sec, bytes,
                which ? &e : NULL);
    }
done:
    free(one);
    free(all);
    return rc;
}

/* ------------------------------------------------------------------ */
/* References, plot, command.                                          */
/* ------------------------------------------------------------------ */

/* "  head: text", wrapped at 78 columns, the lines after the first
 * indented by 4. */
static void put_wrapped(const char *head, const char *text)
{
    const int width = 78, indent = 4;
    int col = printf("  %s:", head);

    while (*text) {
        size_t len;
        while (*text == ' ')
            text++;
        len = strcspn(text, " ");
        if (len == 0)
            break;
        if (col + 1 + (int)len > width && col > indent) {
            printf("\n%*s", indent, "");
            col = indent;
        } else {
            putchar(' ');
            col++;
        }
        col += printf("%.*s", (int)len, text);
        text += len;
    }
    putchar('\n');
}

static int has_task(const bench *b, const char *task)
{
    size_t i;
    for (i = 0; i < b->nrows; i++)
        if (strcmp(b->rows[i].task, task) == 0)
            return 1;
    return 0;
}

static void put_references(const bench *b)
{
    const bench_plan *p = b->plan;
    char t[1024];

    printf("\nreferences:\n");
    snprintf(t, sizeof t,
             "%ld direction pairs: w_i and w_o independently uniform in solid "
             "angle over the upper hemisphere (cos theta uniform in [0, 1), "
             "phi uniform in [0, 2 pi)), splitmix64 seed %u, turned into paper "
             "angles by tsb_angles_from_vectors. Every error is |value - "
             "reference| / reference over the points and channels where the "
             "reference is > 0: max and root mean square.",
             p->eval_pairs, BENCH_SEED);
    put_wrapped("pairs", t);
    if (has_task(b, "G"))
        put_wrapped("G", "tsb_g_over_cos_deg (G / cos theta) along the paper "
                         "and the vector path, one thread, seconds per 10^6 "
                         "calls; reference: the long double paper path "
                         "(tsb_g_over_cos_reference_deg) at the same pairs.");
    if (has_task(b, "rho"))
        put_wrapped("rho", "tsb_eval_deg with the model's path set to paper "
                           "or vector, one thread, seconds per 10^6 calls; "
                           "reference: the long double paper path "
                           "(tsb_eval_reference_deg), per channel, at the "
                           "same pairs.");
    snprintf(t, sizeof t,
             "tsb_merl_bake in memory at the bin centre or with ssN (N^3 "
             "stratified points per bin), OpenMP's default threads, seconds "
             "of the bake alone; bytes: the file tsb_merl_write made of it "
             "(stat). Reference: the analytic BRDF tsb_eval(w_i, w_o) at the "
             "first %ld pairs, against what MERL's nearest-bin reader returns "
             "(tsb_merl_lookup, std coordinates theta = acos(z), phi = "
             "atan2(y, x), radians). A max of 1 is a reader getting 0 where "
             "the BRDF is not: a pair just above the horizon in a bin whose "
             "sample points all lie below it.",
             p->merl_pairs);
    put_wrapped("merl-lookup", t);
    snprintf(t, sizeof t,
             "the same bakes; reference: the bin mean, 16^3 stratified "
             "(tsb_merl_sample_dirs with n = 16 at every sub-bin centre: "
             "4096 tsb_eval per bin, 0 below the horizon as the bake counts "
             "it), vs stored value times scale, at %d bins drawn uniformly "
             "from all %d (splitmix64 seed %u); %d of them have a mean > 0.",
             p->merl_bins, TSB_MERL_CELLS, BENCH_SEED + 1u, b->bins_used);
    put_wrapped("merl-binmean", t);
    snprintf(t, sizeof t,
             "tsb_merl_write of the last table to %s (temporary, then "
             "rename, as the library writes), not included in the bake rows; "
             "merl-threads: the bake per thread count tN and level, times "
             "only.",
             b->tmp_base);
    put_wrapped("merl-write", t);
    snprintf(t, sizeof t,
             "tsb_lobes_write of psi = 10, 45, 60, 75 deg (4 parts), N x N, "
             "OpenMP's default threads; bytes: the file. Reference: tsb_eval "
             "at the exact half vector h = (u, v, sqrt(1 - u^2 - v^2)), "
             "w_o = 2 (w_i . h) h - w_i, vs bilinear interpolation between "
             "the pixel centres of the image (tsb_lobe_pixel, values rounded "
             "to float, or to half for lobes-pixel half), at %ld points per "
             "psi: (u, v) uniform in the unit disk (r = sqrt(U), angle 2 pi "
             "V, splitmix64 seed %u), drawn again unless the 4 pixels around "
             "it are all in the disk with A = 1. lobes-pixel and "
             "lobes-compression use N = %d; compression is lossless, so it "
             "has no error.",
             p->lobe_points, BENCH_SEED + 2u, p->lobe_size);
    put_wrapped("lobes-*", t);
    snprintf(t, sizeof t,
             "tsb_albedo_deg at psi = %g deg with N Gauss-Legendre points per "
             "axis, one thread; reference: the same with N = %d (the "
             "converged value), total albedo per channel.",
             BENCH_ALBEDO_PSI, p->albedo_ref);
    put_wrapped("albedo", t);
    snprintf(t, sizeof t,
             "the material with every effect on (the reference), then with "
             "fresnel, masking or diffuse off: effects-merl the centre bake, "
             "error per cell and channel vs the all-on table; effects-lobes "
             "the lobes write at N = %d, error per pixel and channel vs the "
             "all-on image (tsb_lobe_pixel). The error is what leaving the "
             "effect out changes.",
             p->lobe_size);
    put_wrapped("effects-*", t);
}

/* The tasks that have errors, in table order, each one series. */
static int write_plot(bench *b, const char *material)
{
    const char *tasks[BENCH_MAX_ROWS];
    double x[BENCH_MAX_ROWS], y[BENCH_MAX_ROWS];
    const char *labels[BENCH_MAX_ROWS];
    char title[160], why[600];
    size_t nt = 0, i, j;
    svg_plot *plot;
    int bad = 0;

    snprintf(title, sizeof title,
             "tsbrdf bench: error against time (%s)", material);
    plot = svg_plot_begin(title, "seconds", SVG_LOG, "max relative error",
                          SVG_LOG);
    if (!plot)
        return failed(b, "--plot", TSB_ERR_NOMEM, NULL);
    for (i = 0; i < b->nrows; i++) {
        for (j = 0; j < nt && strcmp(tasks[j], b->rows[i].task) != 0; j++)
            ;
        if (j == nt && !isnan(b->rows[i].max_err))
            tasks[nt++] = b->rows[i].task;
    }
    for (j = 0; j < nt && !bad; j++) {
        char name[64];
        size_t n = 0;
        for (i = 0; i < b->nrows; i++) {
            if (strcmp(b->rows[i].task, tasks[j]) != 0 ||
                isnan(b->rows[i].max_err))
                continue;
            x[n] = b->rows[i].seconds;
            y[n] = b->rows[i].max_err;
            labels[n++] = b->rows[i].setting;
        }
        snprintf(name, sizeof name, "%s%s", tasks[j],
                 strcmp(tasks[j], "G") == 0 || strcmp(tasks[j], "rho") == 0
                     ? " (s per 10^6 calls)"
                     : "");
        bad = svg_plot_add_series(plot, name, n, x, y, labels) != 0;
    }
    if (!bad)
        bad = svg_plot_add_hline(plot, DBL_EPSILON, "DBL_EPSILON") != 0 ||
              svg_plot_add_hline(plot, 0x1p-11, "half: 2^-11") != 0;
    if (bad) {
        svg_plot_free(plot);
        return failed(b, "--plot", TSB_ERR_NOMEM, NULL);
    }
    bad = svg_plot_save(plot, b->plan->plot, why, sizeof why);
    svg_plot_free(plot);
    if (bad) {
        cli_error(b->cmd, "--plot: %s", why);
        return CLI_FAIL;
    }
    return CLI_OK;
}

/* Before a long run: can --plot's file be made where it is asked for?
 * (The save itself still reports any failure at the end.) */
static int plot_target_ok(const char *cmd, const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir;
    struct stat st;
    int ok;

    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        cli_error(cmd, "--plot: cannot replace '%s': %s", path,
                  S_ISDIR(st.st_mode) ? strerror(EISDIR)
                                      : "not a regular file");
        return 0;
    }
    if (!slash) {
        dir = malloc(2);
        if (dir)
            strcpy(dir, ".");
    } else {
        size_t n = slash == path ? 1 : (size_t)(slash - path);
        dir = malloc(n + 1);
        if (dir) {
            memcpy(dir, path, n);
            dir[n] = '\0';
        }
    }
    if (!dir) {
        cli_error(cmd, "--plot: out of memory");
        return 0;
    }
    errno = 0;
    ok = stat(dir, &st) == 0 && S_ISDIR(st.st_mode) &&
         access(dir, W_OK | X_OK) == 0;
    if (!ok)
        cli_error(cmd, "--plot: cannot write in '%s': %s", dir,
                  strerror(errno ? errno : ENOTDIR));
    free(dir);
    return ok;
}

static void plan_defaults(bench_plan *p, int threads_given, int ss_given,
                          int repeat_given)
{
    if (!threads_given) {
        p->threads[0] = 1;
        p->threads[1] = 2;
        p->nthreads = 2;
    }
    if (!ss_given) {
        int i, n = p->quick ? 2 : 4;
        for (i = 0; i < n; i++)
            p->supersample[i] = i + 1;
        p->nsupersample = n;
    }
    if (!repeat_given)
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

    n += 2 * p->nsupersample + 1;        /* merl-lookup, -binmean, -write */
    n += p->nthreads * p->nsupersample;  /* merl-threads                 */
    n += p->nlobe_sizes + 2 + 3;         /* lobes-size, -pixel, -compr.  */
    for (k = 16; k <= p->albedo_max; k *= 2)
        n++;                             /* albedo                       */
    return n + 4 + 4;                    /* effects-merl, effects-lobes  */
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
        !(pairs = draw_pairs(p->eval_pairs, wi, wo, p->merl_pairs))) {
        rc = failed(b, "bench", TSB_ERR_NOMEM, NULL);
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
        printf("%-18s %-13s %10s %10s %11s %11s\n", "task", "setting",
               "seconds", "bytes", "max_rel_err", "rms_rel_err");
    }
    fflush(stdout);
    if ((rc = task_paths(b, pairs, 0)) != CLI_OK ||
        (rc = task_paths(b, pairs, 1)) != CLI_OK ||
        (rc = task_merl(b, wi, wo)) != CLI_OK ||
        (rc = task_lobes(b)) != CLI_OK ||
        (rc = task_albedo(b)) != CLI_OK ||
        (rc = task_effects_merl(b)) != CLI_OK ||
        (rc = task_effects_lobes(b)) != CLI_OK)
        goto done;
    cli_progress_end(b->progress, 1); /* before the references, on stdout */
    if (!p->csv)
        put_references(b);
    if (p->plot)
        rc = write_plot(b, material);
    if (rc == CLI_OK && (fflush(stdout) != 0 || ferror(stdout))) {
        cli_error(b->cmd, "standard output: %s", strerror(errno));
        rc = CLI_FAIL;
    }
done:
    free(pairs);
    free(wo);
    free(wi);
    return rc;
}

int cli_bench(const cli_command *self, int argc, char **argv)
{
    const char *cmd = self->name, *value;
    const cli_option *opt;
    cli_material_args mat;
    cli_arg_kind kind;
    cli_args args;
    cli_progress progress;
    bench_plan plan;
    bench b;
    char material[96];
    int rc, rc2, threads_given = 0, ss_given = 0, repeat_given = 0;

    memset(&plan, 0, sizeof plan);
    memset(&b, 0, sizeof b);
    cli_material_init(&mat);
    cli_args_init(&args, self, argc, argv, bench_options, &mat, 0);
    while ((kind = cli_args_next(&args, &opt, &value)) == CLI_ARG_OPTION) {
        int bad = 0;
        switch (opt->id) {
        case BENCH_THREADS:
            bad = cli_int_list(cmd, opt->name, value, 1, TSB_MAX_THREADS,
                               plan.threads, BENCH_LIST_MAX, &plan.nthreads);
            threads_given = 1;
            break;
        case BENCH_SUPERSAMPLE:
            bad = cli_int_list(cmd, opt->name, value, 1, TSB_MAX_SUPERSAMPLE,
                               plan.supersample, BENCH_LIST_MAX,
                               &plan.nsupersample);
            ss_given = 1;
            break;
        case BENCH_REPEAT:
            bad = cli_int(cmd, opt->name, value, 1, BENCH_REPEAT_MAX,
                          &plan.repeat);
            repeat_given = 1;
            break;
        case BENCH_CSV:
            plan.csv = 1;
            break;
        case BENCH_PLOT:
            if (value[0] == '\0')
                return cli_usage(cmd, "--plot: the file name is empty");
            plan.plot = value;
            break;
        case BENCH_QUICK:
            plan.quick = 1;
            break;
        }
        if (bad)
            return cli_hint(cmd);
    }
    if (kind != CLI_ARG_END)
        return kind == CLI_ARG_HELP ? CLI_OK : CLI_USAGE;
    plan_defaults(&plan, threads_given, ss_given, repeat_given);
    b.cmd = cmd;
    b.plan = &plan;
    if ((rc = cli_material_build(&mat, cmd, TSB_PATH_VECTOR, &b.model)) !=
            CLI_OK ||
        (rc = cli_material_build(&mat, cmd, TSB_PATH_PAPER, &b.paper)) !=
            CLI_OK)
        return rc;
    cli_material_detail(&mat, cmd, &b.model);
    cli_detail(cmd, "path paper too, for the G and rho rows");
    snprintf(material, sizeof material, "%s%s",
             mat.preset ? mat.preset : TSB_DEFAULT_PRESET,
             mat.has_c || mat.has_n || mat.has_k || mat.has_diffuse ||
                     mat.has_effects || mat.spec_option
                 ? " as changed by the options"
                 : "");
    if (plan.plot && !plot_target_ok(cmd, plan.plot))
        return CLI_FAIL;
    if (cli_signals_install() != 0) {
        cli_error(cmd, "cannot install signal handlers: %s",
                  strerror(errno));
        return CLI_FAIL;
    }
    b.times = malloc(sizeof(double) * (size_t)plan.repeat);
    b.rows = malloc(sizeof *b.rows * BENCH_MAX_ROWS);
    if (!b.times || !b.rows) {
        free(b.times);
        free(b.rows);
        return failed(&b, "bench", TSB_ERR_NOMEM, NULL);
    }
    b.rows_total = count_rows(&plan);
    b.progress = &progress;
    cli_progress_begin(&progress, cmd);
    rc = make_dir(&b);
    if (rc == CLI_OK) {
        describe_plan(&b);
        rc = run(&b, material);
    }
    cli_progress_end(&progress, rc == CLI_OK); /* if run() did not */
    rc2 = remove_dir(&b);
    if (rc == CLI_OK && rc2 == CLI_OK)
        cli_detail(cmd, "done in %.1f s", cli_progress_elapsed(&progress));
    if (rc == CLI_OK)
        rc = rc2;
    free(b.merl_path);
    free(b.lobes_path);
    free(b.times);
    free(b.rows);
    return rc;
}
