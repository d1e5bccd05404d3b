/* bench_batch.c - "tsbrdf bench": what a renderer calls per sample, side
 * by side on the same random pairs (batch): the careful path alone (what
 * tsb_eval was before its fast path, src/core/fast.h), tsb_eval one pair at
 * a time, tsb_eval_n over all of them, tsb_eval_soa over all of them as
 * structure of arrays, tsb_sample_dir one sample at a time and
 * tsb_sample_dir_n over all of them. */
#include "bench.h"
#include "core.h" /* tsb_eval_careful */

#include <stdlib.h>
#include <string.h>

/* batch: seconds per 10^6 calls on one thread at the merl-lookup pairs
 * (w_i, w_o independently uniform in solid angle); the errors of tsb_eval
 * tsb_eval_n and tsb_eval_soa are against the careful path at each pair; the samplers'
 * u from splitmix64, drawn before the timing, the same for both. */
int bench_task_batch(bench *b, const tsb_vec3 *wi, const tsb_vec3 *wo)
{
    const bench_plan *p = b->plan;
    const long n = p->merl_pairs;
    double *one = malloc(sizeof *one * 3 * (size_t)n);
    double *all = malloc(sizeof *all * 3 * (size_t)n);
    double *ref = malloc(sizeof *ref * 3 * (size_t)n);
    double *u = malloc(sizeof *u * 3 * (size_t)n);
    double *pdf = malloc(sizeof *pdf * (size_t)n);
    tsb_vec3 *w = malloc(sizeof *w * (size_t)n);
    double *soa = malloc(sizeof *soa * 9 * (size_t)n); /* w_i, w_o, rho */
    const double per = 1e6 / (double)n;
    rng g;
    volatile double sink = 0.0; /* the calls are not elided */
    err_acc e;
    int r;
    long i;

    if (!one || !all || !ref || !u || !pdf || !w || !soa) {
        free(soa);
        free(one);
        free(all);
        free(ref);
        free(u);
        free(pdf);
        free(w);
        return bench_failed(b, "batch", TSB_ERR_NOMEM, NULL);
    }
    g.s = BENCH_SEED + 2u;
    for (i = 0; i < 3 * n; i++)
        u[i] = cli_rng_unit(&g);
    for (r = 0; r < p->repeat; r++) {
        double t0 = bench_now();
        for (i = 0; i < n; i++)
            tsb_eval_careful(&b->model, wi[i], wo[i], ref + 3 * i);
        b->times[r] = bench_now() - t0;
    }
    bench_put_row(b, "batch", "careful path", bench_median(b->times, p->repeat) * per,
                  -1, NULL);
    for (r = 0; r < p->repeat; r++) {
        double t0 = bench_now();
        for (i = 0; i < n; i++)
            tsb_eval(&b->model, wi[i], wo[i], one + 3 * i);
        b->times[r] = bench_now() - t0;
    }
    memset(&e, 0, sizeof e);
    for (i = 0; i < 3 * n; i++)
        bench_err_add(&e, one[i], ref[i]);
    bench_put_row(b, "batch", "tsb_eval", bench_median(b->times, p->repeat) * per,
                  -1, &e);
    for (r = 0; r < p->repeat; r++) {
        double t0 = bench_now();
        tsb_eval_n(&b->model, (size_t)n, wi, wo, all);
        b->times[r] = bench_now() - t0;
    }
    memset(&e, 0, sizeof e);
    for (i = 0; i < 3 * n; i++)
        bench_err_add(&e, all[i], ref[i]);
    bench_put_row(b, "batch", "tsb_eval_n", bench_median(b->times, p->repeat) * per,
                  -1, &e);
    {
        const double *i3[3] = { soa, soa + n, soa + 2 * n };
        const double *o3[3] = { soa + 3 * n, soa + 4 * n, soa + 5 * n };
        double *const r3[3] = { soa + 6 * n, soa + 7 * n, soa + 8 * n };
        for (i = 0; i < n; i++) {
            soa[i] = wi[i].x, soa[n + i] = wi[i].y, soa[2 * n + i] = wi[i].z;
            soa[3 * n + i] = wo[i].x, soa[4 * n + i] = wo[i].y, soa[5 * n + i] = wo[i].z;
        }
        for (r = 0; r < p->repeat; r++) {
            double t0 = bench_now();
            tsb_eval_soa(&b->model, (size_t)n, i3, o3, r3);
            b->times[r] = bench_now() - t0;
        }
        memset(&e, 0, sizeof e);
        for (i = 0; i < n; i++)
            for (int c = 0; c < 3; c++)
                bench_err_add(&e, r3[c][i], ref[3 * i + c]);
        bench_put_row(b, "batch", "tsb_eval_soa",
                      bench_median(b->times, p->repeat) * per, -1, &e);
    }
    for (r = 0; r < p->repeat; r++) {
        double t0 = bench_now();
        for (i = 0; i < n; i++)
            if (tsb_sample_dir(&b->model, wi[i], u[3 * i], u[3 * i + 1], u[3 * i + 2],
                               w + i, pdf + i, one + 3 * i) == TSB_OK)
                sink += pdf[i];
        b->times[r] = bench_now() - t0;
    }
    bench_put_row(b, "batch", "tsb_sample_dir",
                  bench_median(b->times, p->repeat) * per, -1, NULL);
    for (r = 0; r < p->repeat; r++) {
        double t0 = bench_now();
        tsb_sample_dir_n(&b->model, (size_t)n, wi, u, w, pdf, all);
        b->times[r] = bench_now() - t0;
        sink += pdf[0];
    }
    bench_put_row(b, "batch", "tsb_sample_dir_n",
                  bench_median(b->times, p->repeat) * per, -1, NULL);
    free(soa);
    free(one);
    free(all);
    free(ref);
    free(u);
    free(pdf);
    free(w);
    return CLI_OK;
}
