/* lobes_engine.c - the evaluation cost of EXR lobe images without any
 * file, for tests/bench/lobes_speed.sh: every pixel of COUNT lobes of
 * N x N (psi = 0, 90/COUNT, ... degrees, as the script's tsbrdf lobes run),
 *   engine  the model's own evaluator on each pixel's two directions,
 *           tsb_eval(model, w_i, w_o), the public vector API;
 *   rows    the row evaluator the EXR writer calls (exr_pixels.h, internal).
 * Both in parallel over the lobes with OpenMP, timed with a monotonic clock
 * around the loop only; prints one line per (kind, threads, repeat):
 *     KIND THREADS SECONDS EVALS VALID
 * EVALS is the number of pixels inside the disk (direction pairs handed to
 * the model), VALID those with w_o above the horizon. A measurement:
 * asserts nothing.
 *
 *   lobes_engine [--size N] [--count K] [--threads-list 1,2] [--repeat R]
 */
#include "exr_pixels.h"

#include "tsbrdf.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#ifdef _OPENMP
#include <omp.h>
#endif

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* One lobe through tsb_eval(); adds to *evals, *valid, and a checksum. */
static double engine_lobe(const tsb_model *m, double psi, int n, long *evals,
                          long *valid)
{
    tsb_vec3 wi = tsb_dir_deg(psi, 180.0);
    double sum = 0.0;
    for (int y = 0; y < n; ++y) {
        double v = 1.0 - 2.0 * (y + 0.5) / n;
        for (int x = 0; x < n; ++x) {
            double u = 2.0 * (x + 0.5) / n - 1.0, rho[3];
            if (!(u * u + v * v < 1.0)) continue;
            tsb_vec3 h = { u, v, sqrt(1.0 - u * u - v * v) };
            double d = wi.x * h.x + wi.z * h.z;
            tsb_vec3 wo = { 2.0 * d * h.x - wi.x, 2.0 * d * h.y,
                            2.0 * d * h.z - wi.z };
            ++*evals;
            if (!(wo.z >= 0.0)) continue;
            if (tsb_eval(m, wi, wo, rho) == TSB_OK) {
                ++*valid;
                sum += rho[0] + rho[1] + rho[2];
            }
        }
    }
    return sum;
}

/* One lobe through the writer's row evaluator. */
static double rows_lobe(const tsb_model *m, double psi, int n, double *row,
                        long *evals, long *valid)
{
    tsb_image im;
    double sum = 0.0;
    if (tsb_image_lobe(&im, psi, n) != TSB_OK) return 0.0;
    for (int y = 0; y < n; ++y) {
        double v = 1.0 - 2.0 * (y + 0.5) / n;
        tsb_image_row(m, &im, y, 0, n, row);
        for (int x = 0; x < n; ++x) {
            double u = 2.0 * (x + 0.5) / n - 1.0;
            if (u * u + v * v < 1.0) ++*evals;
            if (row[4 * x + 3] != 0.0) {
                ++*valid;
                sum += row[4 * x] + row[4 * x + 1] + row[4 * x + 2];
            }
        }
    }
    return sum;
}

static void run(const char *kind, const tsb_model *m, int n, int count,
                int threads)
{
    long evals = 0, valid = 0;
    double sum = 0.0, t0 = now();
#ifdef _OPENMP
#pragma omp parallel num_threads(threads) reduction(+ : evals, valid, sum)
#else
    (void)threads;
#endif
    {
        double *row = malloc(sizeof *row * 4 * (size_t)n);
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1)
#endif
        for (int k = 0; k < count; ++k) {
            double psi = 90.0 * k / count;
            sum += strcmp(kind, "engine") == 0
                       ? engine_lobe(m, psi, n, &evals, &valid)
                       : (row ? rows_lobe(m, psi, n, row, &evals, &valid) : 0.0);
        }
        free(row);
    }
    double t = now() - t0;
    printf("%s %d %.6f %ld %ld\n", kind, threads, t, evals, valid);
    if (!(sum > 0.0)) fprintf(stderr, "lobes_engine: no value computed\n");
}

int main(int argc, char **argv)
{
    int n = 256, count = 90, repeat = 5, threads[16] = { 1, 2 }, nthreads = 2;
    for (int i = 1; i < argc; ++i) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v) {
            fprintf(stderr, "lobes_engine: %s needs a value\n", a);
            return 2;
        }
        if (strcmp(a, "--size") == 0) n = atoi(v);
        else if (strcmp(a, "--count") == 0) count = atoi(v);
        else if (strcmp(a, "--repeat") == 0) repeat = atoi(v);
        else if (strcmp(a, "--threads-list") == 0) {
            char *copy = strdup(v), *tok, *save = NULL;
            nthreads = 0;
            for (tok = strtok_r(copy, ",", &save); tok && nthreads < 16;
                 tok = strtok_r(NULL, ",", &save))
                threads[nthreads++] = atoi(tok);
            free(copy);
        } else {
            fprintf(stderr, "lobes_engine: unknown option %s\n", a);
            return 2;
        }
        ++i;
    }
    if (n < 1 || n > TSB_EXR_MAX_SIZE || count < 1 || repeat < 1 || nthreads < 1) {
        fprintf(stderr, "lobes_engine: bad size, count, repeat or threads\n");
        return 2;
    }
    tsb_material mat;
    tsb_model m;
    if (tsb_preset_material(tsb_preset_find(TSB_DEFAULT_PRESET), &mat) != TSB_OK ||
        tsb_model_init(&m, &mat, TSB_PATH_VECTOR) != TSB_OK) {
        fprintf(stderr, "lobes_engine: no default material\n");
        return 1;
    }
    for (int r = 0; r < repeat; ++r)
        for (int t = 0; t < nthreads; ++t) {
            run("engine", &m, n, count, threads[t]);
            run("rows", &m, n, count, threads[t]);
        }
    return 0;
}
