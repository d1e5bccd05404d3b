/* bench_run.c - "tsbrdf bench": the run: timing, random numbers, errors, rows, the temporary directory. */
#include "bench.h"

#include "args.h"
#include "driver.h"
#include "numbers.h"
#include "options.h"
#include "signals.h"
#include "svg.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ------------------------------------------------------------------ */
/* Time, random numbers, errors.                                       */
/* ------------------------------------------------------------------ */

double bench_now(void)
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

double bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Uniform in solid angle over the upper hemisphere: cos theta uniform in
 * [0, 1), phi uniform in [0, 2 pi). */
tsb_vec3 bench_rng_hemisphere(rng *r)
{
    double c = cli_rng_unit(r), ph = 2.0 * M_PI * cli_rng_unit(r);
    double s = sqrt(fmax(0.0, 1.0 - c * c));
    tsb_vec3 w;
    w.x = s * cos(ph);
    w.y = s * sin(ph);
    w.z = c;
    return w;
}

/* Relative errors |value - ref| / ref where ref > 0: max and RMS. */

void bench_err_add(err_acc *e, double value, long double ref)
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

void bench_set_errors(bench_row *r, const err_acc *e)
{
    if (!r || e->n == 0)
        return;
    r->max_err = e->max;
    r->rms_err = sqrt(e->sum2 / (double)e->n);
}

/* n more rows are measured: the progress moves on to the next. */
void bench_advance(bench *b, int n)
{
    b->rows_done += n;
    cli_progress_span(b->progress, (double)b->rows_done / b->rows_total,
                      (double)(b->rows_done + 1) / b->rows_total);
}

/* Prints the rows measured since the last call, as they come. */
void bench_flush_rows(bench *b)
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
            printf("%-18s %-16s %10s %10s %11s %11s\n", r->task, r->setting,
                   sec, bytes, mx, rms);
    }
    bench_flush_stdout(b);
}

void bench_flush_stdout(bench *b)
{
    /* The errno of the write that failed, kept: by the end of the run it
     * is long overwritten, and the message must name this one. */
    if (cli_stdout_flush() != 0 && b->out_errno == 0)
        b->out_errno = EIO; /* the reason: cli_stdout_why() */
}

/* Adds and prints a row of seconds, bytes and errors (e may be NULL). */
void bench_put_row(bench *b, const char *task, const char *setting,
                   double seconds, long long bytes, const err_acc *e)
{
    bench_row *row = add_row(b, task, setting);
    if (row) {
        row->seconds = seconds;
        row->bytes = bytes;
        if (e)
            bench_set_errors(row, e);
    }
    bench_flush_rows(b);
    bench_advance(b, 1);
}

/* The exit status of a failed step, "interrupted" if a signal caused it. */
int bench_failed(const bench *b, const char *what, tsb_status st,
                 const tsb_diag *diag)
{
    if (cli_interrupted()) {
        cli_error(b->cmd, "interrupted");
        return CLI_FAIL;
    }
    if (st == TSB_ERR_CANCELLED) /* by a failed write to stdout, stderr */
        return cli_streams_fail(b->cmd);
    return cli_status(b->cmd, what, st, diag);
}

/* Nonzero once a signal has arrived: the caller returns through
 * bench_failed(). */
int bench_stopped(void)
{
    return cli_interrupted() != 0;
}


long long bench_file_bytes(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long long)st.st_size : -1;
}

int bench_make_dir(bench *b)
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
        return bench_failed(b, "bench", TSB_ERR_NOMEM, NULL);
    }
    snprintf(b->dir, len, "%s/tsbrdf-bench.XXXXXX", base);
    if (!mkdtemp(b->dir)) {
        cli_error(b->cmd, "cannot create a directory in '%s': %s", CLI_Q(base),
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
int bench_remove_dir(bench *b)
{
    int rc = CLI_OK;
    if (!b->dir)
        return CLI_OK;
    remove(b->merl_path);
    remove(b->lobes_path);
    if (rmdir(b->dir) != 0) {
        cli_error(b->cmd, "cannot remove '%s': %s", CLI_Q(b->dir), strerror(errno));
        rc = CLI_FAIL;
    }
    free(b->dir);
    b->dir = NULL;
    return rc;
}

