/* bench_lobes.c - "tsbrdf bench": the lobes rows: sizes, pixel types, compressions, bilinear error. */
#include "bench.h"

#include "args.h"
#include "io.h"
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

const double bench_lobe_psi[BENCH_LOBE_PSI_COUNT] = {10.0, 45.0, 60.0, 75.0};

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
    /* A NaN stays as it came (the file's quiet NaN has lost its sign and
     * payload, which no error below can tell apart anyway). */
    if (isnan(x))
        return x;
    return (double)tsb_half_to_float(tsb_half_from_double(x));
}

/* The N x N image of one psi, rgba per pixel, RGB rounded by store. */
int bench_lobe_image(const tsb_model *m, double psi, int size,
                     double (*store)(double), double *img)
{
    int x, y, c;
    for (y = 0; y < size; y++) {
        if (bench_stopped())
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
        return bench_failed(b, "lobes", TSB_ERR_NOMEM, NULL);
    r.s = BENCH_SEED + 2u;
    for (q = 0; q < BENCH_LOBE_PSI_COUNT; q++) {
        double sp = sin(bench_lobe_psi[q] * M_PI / 180.0);
        double cp = cos(bench_lobe_psi[q] * M_PI / 180.0);
        long i;
        if (bench_lobe_image(&b->model, bench_lobe_psi[q], size, store,
                             img) != 0) {
            free(img);
            return bench_failed(b, "lobes", TSB_ERR_CANCELLED, NULL);
        }
        for (i = 0; i < b->plan->lobe_points; i++) {
            int tries;
            for (tries = 0; tries < 10000; tries++) {
                double rad = sqrt(cli_rng_unit(&r));
                double ang = 2.0 * M_PI * cli_rng_unit(&r);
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
                        bench_err_add(e,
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
int bench_lobes_measure(bench *b, const tsb_model *m, int size,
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
        double t0 = bench_now();
        diag.message[0] = '\0';
        st = tsb_lobes_write(m, bench_lobe_psi, BENCH_LOBE_PSI_COUNT, &eo,
                             b->lobes_path, &diag);
        b->times[r] = bench_now() - t0;
        if (st != TSB_OK)
            return bench_failed(b, "lobes", st, &diag);
        *bytes = bench_file_bytes(b->lobes_path);
        remove(b->lobes_path);
    }
    *seconds = bench_median(b->times, b->plan->repeat);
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
    if ((rc = bench_lobes_measure(b, &b->model, size, pixel, compression,
                                  &sec, &bytes)) != CLI_OK ||
        (store && (rc = lobe_errors(b, size, store, &e)) != CLI_OK))
        return rc;
    bench_put_row(b, task, setting, sec, bytes, store ? &e : NULL);
    return CLI_OK;
}

int bench_task_lobes(bench *b)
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
    if ((rc = bench_lobes_measure(b, &b->model, 64, TSB_EXR_FLOAT,
                                  TSB_EXR_NONE, &sec, &bytes)) != CLI_OK)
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

