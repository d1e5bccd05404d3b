/* bench_merl.c - "tsbrdf bench": the MERL rows: bakes, the write, lookups and bin means. */
#include "bench.h"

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
/* MERL.                                                               */
/* ------------------------------------------------------------------ */

static const double merl_scale[TSB_CHANNELS] = {
    TSB_MERL_SCALE_R, TSB_MERL_SCALE_G, TSB_MERL_SCALE_B};

/* Median seconds of --repeat bakes into table, with the horizon rule. */
int bench_time_bake(bench *b, const tsb_model *m, int threads, int n,
                    tsb_horizon horizon, double *table, double *seconds)
{
    tsb_bake_options bo;
    int r;

    memset(&bo, 0, sizeof bo);
    bo.threads = threads;
    bo.supersample = n;
    bo.horizon = horizon;
    bo.progress = cli_progress_report;
    bo.progress_user = b->progress;
    for (r = 0; r < b->plan->repeat; r++) {
        double t0 = bench_now();
        tsb_status st = tsb_merl_bake(m, &bo, table);
        b->times[r] = bench_now() - t0;
        if (st != TSB_OK)
            return bench_failed(b, "bake", st, NULL);
    }
    *seconds = bench_median(b->times, b->plan->repeat);
    return CLI_OK;
}

/* Writes table to the directory (timed; file left for the caller). */
static int write_table(bench *b, const double *table, double *seconds,
                       long long *bytes)
{
    tsb_diag diag;
    tsb_status st;
    double t0 = bench_now();

    diag.message[0] = '\0';
    st = tsb_merl_write(b->merl_path, table, cli_progress_report, b->progress,
                        &diag);
    *seconds = bench_now() - t0;
    if (st != TSB_OK)
        return bench_failed(b, "write", st, &diag);
    *bytes = bench_file_bytes(b->merl_path);
    return CLI_OK;
}

/* The bins of merl-binmean and their means over 16^3 stratified points
 * (tsb_merl_sample_dirs at the sub-bin centres): the mean over the points
 * above the horizon, as the bake's default rule (TSB_HORIZON_ABOVE)
 * defines a bin's value. */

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
        long above = 0;
        int i = (int)(cli_rng_u64(&r) % TSB_MERL_THETA_H);
        int j = (int)(cli_rng_u64(&r) % TSB_MERL_THETA_D);
        int k = (int)(cli_rng_u64(&r) % TSB_MERL_PHI_D);
        int sa, sb, sc, c;

        if (bench_stopped())
            return bench_failed(b, "merl", TSB_ERR_CANCELLED, NULL);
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
                    above++;
                    for (c = 0; c < TSB_CHANNELS; c++)
                        acc[c] += rho[c];
                }
        for (c = 0; c < TSB_CHANNELS; c++)
            bin->mean[c] = above > 0 ? acc[c] / (double)above : 0.0;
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
            bench_err_add(e, rgb[c], rho[c]);
    }
}

static void binmean_errors(const bench *b, const double *table,
                           const merl_bin *bins, err_acc *e)
{
    int q, c;
    for (q = 0; q < b->plan->merl_bins; q++)
        for (c = 0; c < TSB_CHANNELS; c++)
            bench_err_add(e,
                          table[(size_t)c * TSB_MERL_CELLS + bins[q].cell] *
                              merl_scale[c],
                          bins[q].mean[c]);
}

static void setting_ss(char *buf, size_t len, int n, tsb_horizon horizon)
{
    const char *rule = horizon == TSB_HORIZON_POINTS ? " points" : "";
    if (n <= 1)
        snprintf(buf, len, "centre%s", rule);
    else
        snprintf(buf, len, "ss%d%s", n, rule);
}

/* merl-lookup, merl-binmean, merl-write, merl-threads. */
int bench_task_merl(bench *b, const tsb_vec3 *wi, const tsb_vec3 *wo)
{
    const bench_plan *p = b->plan;
    double *table = malloc(sizeof(double) * TSB_MERL_VALUES);
    merl_bin *bins = malloc(sizeof *bins * (size_t)p->merl_bins);
    bench_row look[BENCH_LIST_MAX], mean[BENCH_LIST_MAX], old[BENCH_LIST_MAX];
    long long bytes = -1;
    int s, t, rc = CLI_OK;

    if (!table || !bins) {
        rc = bench_failed(b, "merl", TSB_ERR_NOMEM, NULL);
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
            rc = bench_failed(b, "bake", st, NULL);
            goto done;
        }
    }
    if ((rc = bin_means(b, bins)) != CLI_OK)
        goto done;
    for (s = 0; s < p->nsupersample; s++) {
        err_acc el, eb, eo;
        double sec, wsec, osec;
        memset(&el, 0, sizeof el);
        memset(&eb, 0, sizeof eb);
        memset(&eo, 0, sizeof eo);
        /* first the rule before (points), beside it the default's */
        if ((rc = bench_time_bake(b, &b->model, 0, p->supersample[s],
                                  TSB_HORIZON_POINTS, table, &osec)) != CLI_OK)
            goto done;
        lookup_errors(b, table, wi, wo, &eo);
        if ((rc = bench_time_bake(b, &b->model, 0, p->supersample[s],
                                  TSB_HORIZON_ABOVE, table, &sec)) != CLI_OK ||
            (rc = write_table(b, table, &wsec, &bytes)) != CLI_OK)
            goto done;
        remove(b->merl_path);
        if (bench_stopped()) {
            rc = bench_failed(b, "merl", TSB_ERR_CANCELLED, NULL);
            goto done;
        }
        lookup_errors(b, table, wi, wo, &el);
        binmean_errors(b, table, bins, &eb);
        memset(&look[s], 0, sizeof look[s]);
        look[s].task = "merl-lookup";
        setting_ss(look[s].setting, sizeof look[s].setting, p->supersample[s],
                   TSB_HORIZON_ABOVE);
        look[s].seconds = sec;
        look[s].bytes = bytes;
        look[s].max_err = look[s].rms_err = NAN;
        mean[s] = look[s];
        mean[s].task = "merl-binmean";
        old[s] = look[s];
        old[s].seconds = osec;
        setting_ss(old[s].setting, sizeof old[s].setting, p->supersample[s],
                   TSB_HORIZON_POINTS);
        bench_set_errors(&look[s], &el);
        bench_set_errors(&mean[s], &eb);
        bench_set_errors(&old[s], &eo);
        bench_advance(b, 3); /* its merl-lookup rows and its merl-binmean */
    }
    for (s = 0; s < p->nsupersample; s++)
        if (b->nrows + 1 < BENCH_MAX_ROWS) {
            b->rows[b->nrows++] = look[s];
            b->rows[b->nrows++] = old[s];
        }
    for (s = 0; s < p->nsupersample; s++)
        if (b->nrows < BENCH_MAX_ROWS)
            b->rows[b->nrows++] = mean[s];
    bench_flush_rows(b);

    /* The write of the last table, --repeat times. */
    for (s = 0; s < p->repeat; s++) {
        double sec;
        if ((rc = write_table(b, table, &sec, &bytes)) != CLI_OK)
            goto done;
        remove(b->merl_path);
        b->times[s] = sec;
    }
    bench_put_row(b, "merl-write", "write",
                  bench_median(b->times, p->repeat), bytes, NULL);

    /* The bake per thread count and level (issue 2's benchmark). */
    for (t = 0; t < p->nthreads; t++) {
        for (s = 0; s < p->nsupersample; s++) {
            char setting[32];
            double sec;
            size_t w;
            if ((rc = bench_time_bake(b, &b->model, p->threads[t],
                                      p->supersample[s], TSB_HORIZON_ABOVE,
                                      table, &sec)) != CLI_OK)
                goto done;
            w = (size_t)snprintf(setting, sizeof setting, "t%d ",
                                 p->threads[t]);
            setting_ss(setting + w, sizeof setting - w, p->supersample[s],
                       TSB_HORIZON_ABOVE);
            bench_put_row(b, "merl-threads", setting, sec, -1, NULL);
        }
    }
done:
    free(bins);
    free(table);
    return rc;
}

