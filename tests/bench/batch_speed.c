/* batch_speed.c - evaluations per second on one thread: tsb_eval pair by
 * pair, tsb_eval_n in one call, and tsb_sample_dir, on 10^6 random pairs
 * (both directions uniform over the upper hemisphere) for paper-al and
 * gold. A program, not a test: it measures and asserts nothing. Prints
 * millions per second of wall time and of the thread's CPU time (the
 * latter is what matters on a loaded machine).
 *     batch_speed [pairs]  */
#include <tsbrdf.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static uint64_t rng_s = 7;
static double unit(void)
{
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
}

static tsb_vec3 dir(void)
{
    double z = unit(), ph = 6.283185307179586 * unit(), s = sqrt(1.0 - z * z);
    tsb_vec3 v = { s * cos(ph), s * sin(ph), z };
    return v;
}

typedef struct { double wall, cpu; } stamp;
static stamp now(void)
{
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &b);
    stamp s = { a.tv_sec + 1e-9 * a.tv_nsec, b.tv_sec + 1e-9 * b.tv_nsec };
    return s;
}

static void report(const char *what, const char *mat, size_t n, stamp t0, double sink)
{
    stamp t1 = now();
    printf("%-10s %-9s %8.2f M/s wall %8.2f M/s cpu   (checksum %.6g)\n", what, mat,
           n / (t1.wall - t0.wall) * 1e-6, n / (t1.cpu - t0.cpu) * 1e-6, sink);
}

int main(int argc, char **argv)
{
    size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 1000000;
    tsb_vec3 *wi = malloc(n * sizeof *wi), *wo = malloc(n * sizeof *wo);
    double *rho = malloc(3 * n * sizeof *rho), (*u)[3] = malloc(n * sizeof *u);
    if (!wi || !wo || !rho || !u) return 1;
    for (size_t j = 0; j < n; ++j) {
        wi[j] = dir();
        wo[j] = dir();
        u[j][0] = unit(); u[j][1] = unit(); u[j][2] = unit();
    }
    const char *mats[2] = { "paper-al", "gold" };
    for (int mi = 0; mi < 2; ++mi) {
        tsb_material mat;
        tsb_model m;
        if (tsb_preset_material(tsb_preset_find(mats[mi]), &mat) != TSB_OK ||
            tsb_model_init(&m, &mat, TSB_PATH_VECTOR) != TSB_OK) return 1;
        double sink = 0.0;
        stamp t0 = now();
        for (size_t j = 0; j < n; ++j) {
            tsb_eval(&m, wi[j], wo[j], rho + 3 * j);
            sink += rho[3 * j];
        }
        report("eval", mats[mi], n, t0, sink);
        sink = 0.0;
        t0 = now();
        tsb_eval_n(&m, n, wi, wo, rho);
        for (size_t j = 0; j < n; ++j) sink += rho[3 * j];
        report("eval_n", mats[mi], n, t0, sink);
        sink = 0.0;
        t0 = now();
        for (size_t j = 0; j < n; ++j) {
            tsb_vec3 o;
            double pdf, r[3];
            tsb_sample_dir(&m, wi[j], u[j][0], u[j][1], u[j][2], &o, &pdf, r);
            sink += r[0] * o.z / pdf;
        }
        report("sample", mats[mi], n, t0, sink);
    }
    free(wi); free(wo); free(rho); free(u);
    return 0;
}
