/* cmd_bench.c - "tsbrdf bench": a benchmark, not a test. Times the full
 * RGB MERL bake (default material, all effects on) per thread count and
 * supersampling, and for comparison the write of the same 34,992,012
 * bytes, which is the floor a bake should sit near (design note, sec. 4). */
#include "cli.h"

#include "args.h"
#include "numbers.h"
#include "options.h"
#include "signals.h"

#include <tsbrdf.h>

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

enum { BENCH_THREADS = 1, BENCH_SUPERSAMPLE, BENCH_REPEAT };

#define BENCH_LIST_MAX 16
#define BENCH_REPEAT_MAX 1000

static const cli_option bench_options[] = {
    {"--threads-list", NULL, "LIST", BENCH_THREADS,
     "thread counts to time, comma-separated, each 1 to\n"
     "1024 (default 1,2)"},
    {"--supersample-list", NULL, "LIST", BENCH_SUPERSAMPLE,
     "supersampling levels N to time, each 1 to 16\n"
     "(default 1,2,4)"},
    {"--repeat", NULL, "N", BENCH_REPEAT,
     "runs per measurement, 1 to 1000, of which the median\n"
     "is printed (default 5)"},
    {NULL, NULL, NULL, 0, NULL}};

const cli_help cli_bench_help = {
    "[--threads-list LIST] [--supersample-list LIST]\n"
    "                    [--repeat N]",
    "Times the full RGB MERL bake in memory (the default material "
    TSB_DEFAULT_PRESET "\n"
    "with every effect on) for each thread count and supersampling level,\n"
    "and the write of the same 34,992,012 bytes (tsb_merl_write of a zero\n"
    "table) into a temporary directory under $TMPDIR (else /tmp), removed after.\n"
    "Prints a table of median wall-clock seconds (CLOCK_MONOTONIC). It\n"
    "measures and checks nothing; SIGINT or SIGTERM stop it cleanly.",
    bench_options, 0,
    "  0  the table was printed\n"
    "  1  memory, the temporary directory or the write failed, or it was\n"
    "     interrupted by SIGINT or SIGTERM\n"
    "  2  a usage error: an unknown or bad option, an argument"};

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

/* The exit status of a failed library call, "interrupted" if a signal
 * caused it. */
static int failed(const char *cmd, const char *what, tsb_status st,
                  const tsb_diag *diag)
{
    if (st == TSB_ERR_CANCELLED || cli_interrupted()) {
        cli_error(cmd, "interrupted");
        return CLI_FAIL;
    }
    return cli_status(cmd, what, st, diag);
}

typedef struct bench_plan {
    int threads[BENCH_LIST_MAX], nthreads;
    int supersample[BENCH_LIST_MAX], nsupersample;
    int repeat;
} bench_plan;

/* The bake rows of the table. */
static int time_bakes(const char *cmd, const bench_plan *p, double *times)
{
    cli_material_args mat;
    tsb_bake_options bo;
    tsb_model model;
    double *table;
    int t, n, r, rc;

    /* The default material with every effect on, through the same
     * resolution as --effects fresnel,masking,diffuse would take. */
    cli_material_init(&mat);
    mat.has_effects = 1;
    mat.effects = TSB_EFFECTS_ALL;
    rc = cli_material_build(&mat, cmd, TSB_PATH_VECTOR, &model);
    if (rc != CLI_OK)
        return rc;
    table = malloc(sizeof(double) * TSB_MERL_VALUES);
    if (!table)
        return failed(cmd, "bake", TSB_ERR_NOMEM, NULL);
    printf("MERL bake of %s (RGB, all effects on), in memory: median "
           "seconds of %d runs\n"
           "threads  supersample  seconds\n",
           TSB_DEFAULT_PRESET, p->repeat);
    memset(&bo, 0, sizeof bo);
    bo.progress = cli_progress_cancel;
    for (t = 0; t < p->nthreads; t++) {
        for (n = 0; n < p->nsupersample; n++) {
            bo.threads = p->threads[t];
            bo.supersample = p->supersample[n];
            for (r = 0; r < p->repeat; r++) {
                double t0 = now();
                tsb_status st = tsb_merl_bake(&model, &bo, table);
                times[r] = now() - t0;
                if (st != TSB_OK) {
                    free(table);
                    return failed(cmd, "bake", st, NULL);
                }
            }
            printf("%7d  %11d  %.6f\n", bo.threads, bo.supersample,
                   median(times, p->repeat));
            fflush(stdout); /* rows appear as they are measured */
        }
    }
    free(table);
    return CLI_OK;
}

/* The write row: a private directory under $TMPDIR, so nothing of ours
 * can collide with another file, removed with its content at the end. */
static int time_write(const char *cmd, const bench_plan *p, double *times)
{
    const char *base = getenv("TMPDIR");
    char *dir = NULL, *path = NULL;
    double *zero = NULL;
    size_t len;
    int r, rc = CLI_OK;

    if (!base || !base[0])
        base = "/tmp";
    len = strlen(base) + 64;
    dir = malloc(len);
    path = malloc(len);
    zero = calloc(TSB_MERL_VALUES, sizeof(double));
    if (!dir || !path || !zero) {
        rc = failed(cmd, "write", TSB_ERR_NOMEM, NULL);
        goto done;
    }
    snprintf(dir, len, "%s/tsbrdf-bench.XXXXXX", base);
    if (!mkdtemp(dir)) {
        cli_error(cmd, "cannot create a directory in '%s': %s", base,
                  strerror(errno));
        rc = CLI_FAIL;
        goto done;
    }
    snprintf(path, len, "%s/table.binary", dir);
    for (r = 0; r < p->repeat && rc == CLI_OK; r++) {
        tsb_diag diag;
        double t0 = now();
        tsb_status st;

        diag.message[0] = '\0';
        st = tsb_merl_write(path, zero, cli_progress_cancel, NULL, &diag);
        times[r] = now() - t0;
        if (st != TSB_OK)
            rc = failed(cmd, "write", st, &diag);
    }
    if (rc == CLI_OK)
        printf("write %d bytes (tsb_merl_write under %s): %.6f s\n",
               TSB_MERL_FILE_SIZE, base, median(times, p->repeat));
    remove(path); /* absent after a failed write: that is fine */
    if (rmdir(dir) != 0) {
        cli_error(cmd, "cannot remove '%s': %s", dir, strerror(errno));
        rc = CLI_FAIL;
    }
done:
    free(zero);
    free(path);
    free(dir);
    return rc;
}

int cli_bench(const cli_command *self, int argc, char **argv)
{
    const char *cmd = self->name, *value;
    const cli_option *opt;
    cli_arg_kind kind;
    cli_args args;
    bench_plan plan = {{1, 2}, 2, {1, 2, 4}, 3, 5};
    double *times;
    int rc;

    cli_args_init(&args, self, argc, argv, bench_options, NULL, 0);
    while ((kind = cli_args_next(&args, &opt, &value)) == CLI_ARG_OPTION) {
        int bad = 0;
        switch (opt->id) {
        case BENCH_THREADS:
            bad = cli_int_list(cmd, opt->name, value, 1, TSB_MAX_THREADS,
                               plan.threads, BENCH_LIST_MAX, &plan.nthreads);
            break;
        case BENCH_SUPERSAMPLE:
            bad = cli_int_list(cmd, opt->name, value, 1, TSB_MAX_SUPERSAMPLE,
                               plan.supersample, BENCH_LIST_MAX,
                               &plan.nsupersample);
            break;
        case BENCH_REPEAT:
            bad = cli_int(cmd, opt->name, value, 1, BENCH_REPEAT_MAX,
                          &plan.repeat);
            break;
        }
        if (bad)
            return cli_hint(cmd);
    }
    if (kind != CLI_ARG_END)
        return kind == CLI_ARG_HELP ? CLI_OK : CLI_USAGE;
    if (cli_signals_install() != 0) {
        cli_error(cmd, "cannot install signal handlers: %s",
                  strerror(errno));
        return CLI_FAIL;
    }
    times = malloc(sizeof(double) * (size_t)plan.repeat);
    if (!times)
        return failed(cmd, "bench", TSB_ERR_NOMEM, NULL);
    rc = time_bakes(cmd, &plan, times);
    if (rc == CLI_OK)
        rc = time_write(cmd, &plan, times);
    free(times);
    return rc;
}
