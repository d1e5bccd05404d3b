/* bench_effects.c - "tsbrdf bench": the albedo rows and the effects rows. */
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
/* Albedo.                                                             */
/* ------------------------------------------------------------------ */

int bench_task_albedo(bench *b)
{
    const bench_plan *p = b->plan;
    double ref[TSB_CHANNELS], err[TSB_CHANNELS];
    tsb_status st;
    int n, r, c;

    st = tsb_albedo_deg(&b->model, BENCH_ALBEDO_PSI, p->albedo_ref, ref, err);
    if (st != TSB_OK)
        return bench_failed(b, "albedo", st, NULL);
    for (n = 16; n <= p->albedo_max; n *= 2) {
        double a[TSB_CHANNELS];
        char setting[32];
        err_acc e;
        for (r = 0; r < p->repeat; r++) {
            double t0 = bench_now();
            if (bench_stopped())
                return bench_failed(b, "albedo", TSB_ERR_CANCELLED, NULL);
            st = tsb_albedo_deg(&b->model, BENCH_ALBEDO_PSI, n, a, err);
            b->times[r] = bench_now() - t0;
            if (st != TSB_OK)
                return bench_failed(b, "albedo", st, NULL);
        }
        memset(&e, 0, sizeof e);
        for (c = 0; c < TSB_CHANNELS; c++)
            bench_err_add(&e, a[c], ref[c]);
        snprintf(setting, sizeof setting, "%d", n);
        bench_put_row(b, "albedo", setting,
                      bench_median(b->times, p->repeat), -1, &e);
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
    return st == TSB_OK ? CLI_OK : bench_failed(b, "effects", st, NULL);
}

int bench_task_effects_merl(bench *b)
{
    double *all = malloc(sizeof(double) * TSB_MERL_VALUES);
    double *one = malloc(sizeof(double) * TSB_MERL_VALUES);
    int which, rc = CLI_OK;

    if (!all || !one) {
        rc = bench_failed(b, "effects", TSB_ERR_NOMEM, NULL);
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
            (rc = bench_time_bake(b, &m, 0, 1, TSB_HORIZON_ABOVE,
                                  which ? one : all, &sec)) != CLI_OK)
            goto done;
        memset(&e, 0, sizeof e);
        for (i = 0; which && i < (size_t)TSB_MERL_VALUES; i++)
            bench_err_add(&e, one[i], all[i]);
        bench_put_row(b, "effects-merl", effect_setting[which], sec, -1,
                      which ? &e : NULL);
    }
done:
    free(one);
    free(all);
    return rc;
}

int bench_task_effects_lobes(bench *b)
{
    const int size = b->plan->lobe_size;
    const size_t pixels = (size_t)size * (size_t)size;
    double *all = malloc(sizeof(double) * 4 * pixels * BENCH_LOBE_PSI_COUNT);
    double *one = malloc(sizeof(double) * 4 * pixels);
    int which, q, rc = CLI_OK;

    if (!all || !one) {
        rc = bench_failed(b, "effects", TSB_ERR_NOMEM, NULL);
        goto done;
    }
    for (which = 0; which < 4; which++) {
        long long bytes = -1;
        tsb_model m;
        double sec;
        err_acc e;
        if ((rc = effects_model(b, which, &m)) != CLI_OK ||
            (rc = bench_lobes_measure(b, &m, size, TSB_EXR_FLOAT,
                                      TSB_EXR_NONE, &sec, &bytes)) != CLI_OK)
            goto done;
        memset(&e, 0, sizeof e);
        for (q = 0; q < BENCH_LOBE_PSI_COUNT; q++) {
            double *ref = all + 4 * pixels * (size_t)q;
            size_t i;
            int c;
            if (bench_lobe_image(&m, bench_lobe_psi[q], size, NULL,
                                 which ? one : ref) != 0) {
                rc = bench_failed(b, "effects", TSB_ERR_CANCELLED, NULL);
                goto done;
            }
            for (i = 0; which && i < pixels; i++)
                for (c = 0; c < 3; c++)
                    bench_err_add(&e, one[4 * i + c], ref[4 * i + c]);
        }
        bench_put_row(b, "effects-lobes", effect_setting[which], sec, bytes,
                      which ? &e : NULL);
    }
done:
    free(one);
    free(all);
    return rc;
}

