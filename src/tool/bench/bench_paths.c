/* bench_paths.c - "tsbrdf bench": the G and rho rows: the two double paths vs the long double paper path. */
#include "bench.h"
#include "reference.h"

#include "args.h"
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
/* G and rho: the two double paths vs the long double paper path.     */
/* ------------------------------------------------------------------ */


/* The pairs of every random-pair row: the first `count` of the stream. */
paper_pair *bench_draw_pairs(long count, tsb_vec3 *wi, tsb_vec3 *wo,
                             long nvec)
{
    paper_pair *p = malloc(sizeof *p * (size_t)count);
    rng r;
    long i;

    if (!p)
        return NULL;
    r.s = BENCH_SEED;
    for (i = 0; i < count; i++) {
        tsb_vec3 a = bench_rng_hemisphere(&r), c = bench_rng_hemisphere(&r);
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
        double t0 = bench_now(), acc = 0.0;
        for (i = 0; i < n; i++) {
            double v[TSB_CHANNELS];
            if (rho)
                tsb_eval_deg(m, p[i].psi, p[i].theta, p[i].phi, v);
            else
                tsb_g_over_cos_deg(path, p[i].psi, p[i].theta, p[i].phi, v);
            acc += v[0];
            if (i % (BENCH_CHECK_EVERY * 16) == 0 && bench_stopped())
                return -1;
        }
        b->times[r] = bench_now() - t0;
        sink += acc;
    }
    (void)sink;
    *per_million = bench_median(b->times, b->plan->repeat) * 1e6 / (double)n;
    return 0;
}

/* The G rows (rho = 0) or the rho rows (rho = 1): paper, then vector. */
int bench_task_paths(bench *b, const paper_pair *p, int rho)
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
            return bench_failed(b, task, TSB_ERR_CANCELLED, NULL);
    for (i = 0; i < n; i++) {
        if (i % BENCH_CHECK_EVERY == 0 && bench_stopped())
            return bench_failed(b, task, TSB_ERR_CANCELLED, NULL);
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
                    bench_err_add(&e[k], v[k][c], ref[c]);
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
                bench_err_add(&e[k], v[k], ref);
        }
    }
    for (k = 0; k < 2; k++)
        bench_put_row(b, task, k == 0 ? "paper" : "vector", sec[k], -1, &e[k]);
    return CLI_OK;
}

