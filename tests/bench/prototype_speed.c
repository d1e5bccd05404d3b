/* prototype_speed.c - tsb_eval_n and tsb_eval_soa against the prototype
 * that issue 12 set its speed goals by, re-made from the words, on
 * the same random pairs (both directions uniform over the upper
 * hemisphere) for paper-al and gold, one thread, in one process. A
 * program, not a test: it measures and asserts nothing.
 *
 * The goals are rates (80 and 50 M/s per core for paper-al and
 * gold) that its prototype's 93 and 63 M/s were measured beside, on the
 * machine of that day; rates move with the machine (this project's has
 * changed under it twice), ratios much less. So this program measures the
 * ratios: the goals are 80 / 93 = 0.86 of the prototype for paper-al and
 * 50 / 63 = 0.79 for gold.
 *
 * The prototype as the issue describes it: structure of arrays, eq. (12)
 * written plainly, vectorized by GCC with glibc's libmvec (acos and exp:
 * this file alone is compiled with -ffast-math, which is what makes glibc
 * declare them vector functions), 4 divisions and square roots for the
 * geometry (1 / |h| from one square root and one division, 1 / cos psi',
 * 1 / (cos psi cos th)) and 5 for each distinct (n, k) in fresnel.c's
 * form, 9 in all for one (n, k), no error bound, no careful path, blocks of
 * BLOCK pairs. It keeps libmvec's acos, where the "acos replaced by
 * a polynomial in alpha^2 where that is accurate" does not say enough to
 * be re-made; so it may run slower than the issue's. Its kernel is built
 * for AVX-512 and for AVX2, each with FMA, and the widest the processor
 * has is picked, as the library's is (no -march in the build), else the
 * baseline.
 *
 * Every round runs the three back to back (rotating which goes first) and
 * takes the ratios within the round; it prints the medians over the rounds
 * of millions per second of the thread's CPU time, the median and quartiles
 * of the per-round ratios, and the largest relative difference of the
 * prototype's values from tsb_eval_n's (which are tsb_eval's to 1e-13).
 *     prototype_speed [pairs [rounds]]   (default 10^6 pairs, 11 rounds) */
#include "bench_pairs.h"

#include <stdio.h>
#include <string.h>

#define BLOCK 256
#define ROUNDS_MAX 99

/* The prototype's Fresnel factor for a block, fresnel.c's formula without
 * its care for a ~ c and for a = 0 (5 divisions and square roots). */
#define PROTO_FRESNEL_BODY                                                     \
    double nk2 = 4.0 * n * n * k * k, nn = (n - 1.0) * (n + 1.0) - k * k;      \
    _Pragma("omp simd") for (int j = 0; j < nb; ++j)                          \
    {                                                                          \
        double c = cd[j], s2 = (1.0 - c) * (1.0 + c), t0 = nn + c * c;         \
        double w = sqrt(t0 * t0 + nk2);                                        \
        double a = sqrt(0.5 * (w + t0)), b = n * k / a;                        \
        double ap = a + c, am = a - c, b2 = b * b;                             \
        double rs = (am * am + b2) / (ap * ap + b2);                           \
        double u = a * c - s2, v = a * c + s2, bc2 = b2 * c * c;               \
        double rp = rs * (u * u + bc2) / (v * v + bc2);                        \
        F[j] = 0.5 * (rs + rp);                                                \
    }

/* The prototype's block: D G / (cos psi cos th) from the geometry, F per
 * distinct (n, k), rho = rho_d + s F D G / (cos psi cos th). */
#define PROTO_BLOCK_BODY(fresnel)                                              \
    double cd[BLOCK], dq[BLOCK], F[3][BLOCK];                                  \
    _Pragma("omp simd") for (int j = 0; j < nb; ++j)                          \
    {                                                                          \
        double hx = w[0][j] + w[3][j], hy = w[1][j] + w[4][j];                 \
        double hz = w[2][j] + w[5][j];                                         \
        double il = 1.0 / sqrt(hx * hx + hy * hy + hz * hz);                   \
        hx *= il;                                                              \
        hy *= il;                                                              \
        hz *= il;                                                              \
        double c = w[0][j] * hx + w[1][j] * hy + w[2][j] * hz;                 \
        double al = acos(hz), D = exp(-k2 * al * al), ic = 1.0 / c;            \
        double g = fmin(1.0, fmin(2.0 * hz * w[5][j] * ic, 2.0 * hz * w[2][j] * ic)); \
        cd[j] = c;                                                             \
        dq[j] = D * g / (w[2][j] * w[5][j]);                                   \
    }                                                                          \
    for (int ch = 0; ch < nch; ++ch)                                           \
        fresnel(nb, cd, nkv[2 * ch], nkv[2 * ch + 1], F[ch]);                  \
    for (int ch = 0; ch < 3; ++ch) {                                           \
        const double *f = F[nch == 1 ? 0 : ch];                                \
        double sc = s[ch], r0 = rd[ch], *o = rho[ch];                          \
        _Pragma("omp simd") for (int j = 0; j < nb; ++j) o[j] = r0 + sc * f[j] * dq[j]; \
    }

#define PROTO_ARGS                                                             \
    int nb, double k2, const double *nkv, int nch, const double *s,            \
        const double *rd, const double *const *w, double *const *rho

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define PROTO_AVX2 1
__attribute__((target("avx2,fma"))) static void
fresnel_avx2(int nb, const double *cd, double n, double k, double *F)
{
    PROTO_FRESNEL_BODY
}
__attribute__((target("avx2,fma"))) static void block_avx2(PROTO_ARGS)
{
    PROTO_BLOCK_BODY(fresnel_avx2)
}
__attribute__((target("avx512f,fma"))) static void
fresnel_avx512(int nb, const double *cd, double n, double k, double *F)
{
    PROTO_FRESNEL_BODY
}
__attribute__((target("avx512f,fma"))) static void block_avx512(PROTO_ARGS)
{
    PROTO_BLOCK_BODY(fresnel_avx512)
}
#endif

static void fresnel_base(int nb, const double *cd, double n, double k, double *F)
{
    PROTO_FRESNEL_BODY
}
static void block_base(PROTO_ARGS)
{
    PROTO_BLOCK_BODY(fresnel_base)
}

/* The prototype on n pairs of the six arrays w into the three rho. */
static void prototype(const tsb_material *m, size_t n, const double *const w[6],
                      double *const rho[3])
{
    double kd = m->c * (180.0 / 3.14159265358979323846), k2 = kd * kd;
    int grey = m->n[0] == m->n[1] && m->n[1] == m->n[2] && m->k[0] == m->k[1] &&
               m->k[1] == m->k[2];
    double nkv[6], rd[3];
    for (int c = 0; c < 3; ++c) {
        nkv[2 * c] = m->n[c];
        nkv[2 * c + 1] = m->k[c];
        rd[c] = m->rho_d[c];
    }
    void (*block)(PROTO_ARGS) = block_base;
#ifdef PROTO_AVX2
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) block = block_avx2;
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma")) block = block_avx512;
#endif
    for (size_t b = 0; b < n; b += BLOCK) {
        int nb = n - b < BLOCK ? (int)(n - b) : BLOCK;
        const double *wb[6];
        double *rb[3];
        for (int c = 0; c < 6; ++c) wb[c] = w[c] + b;
        for (int c = 0; c < 3; ++c) rb[c] = rho[c] + b;
        block(nb, k2, nkv, grey ? 1 : 3, m->s, rd, wb, rb);
    }
}

static const char *mats[2] = { "paper-al", "gold" };
static const char *whos[3] = { "prototype", "tsb_eval_n", "tsb_eval_soa" };

int main(int argc, char **argv)
{
    size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 1000000;
    int rounds = argc > 2 ? atoi(argv[2]) : 11;
    if (n < 1 || n > 100000000 || rounds < 1 || rounds > ROUNDS_MAX) {
        fprintf(stderr, "usage: prototype_speed [pairs (1..1e8) [rounds (1..%d)]]\n",
                ROUNDS_MAX);
        return 2;
    }
    tsb_vec3 *wi = malloc(n * sizeof *wi), *wo = malloc(n * sizeof *wo);
    double *soa = malloc(12 * n * sizeof *soa), *rho = malloc(3 * n * sizeof *rho);
    if (!wi || !wo || !soa || !rho) {
        fprintf(stderr, "prototype_speed: out of memory\n");
        return 1;
    }
    const double *w[6];
    double *rp[3], *rs[3];
    for (int c = 0; c < 6; ++c) w[c] = soa + c * n;
    for (int c = 0; c < 3; ++c) {
        rp[c] = soa + (6 + c) * n;
        rs[c] = soa + (9 + c) * n;
    }
    for (size_t j = 0; j < n; ++j) {
        wi[j] = dir();
        wo[j] = dir();
        soa[j] = wi[j].x, soa[n + j] = wi[j].y, soa[2 * n + j] = wi[j].z;
        soa[3 * n + j] = wo[j].x, soa[4 * n + j] = wo[j].y, soa[5 * n + j] = wo[j].z;
    }
    printf("%zu random pairs, one thread, %d rounds; M/s of the thread's CPU time "
           "(medians), ratio to the prototype within each round\n", n, rounds);
    printf("%-8s %-13s %8s %8s %14s\n", "material", "evaluator", "M/s", "ratio",
           "quartiles");
    for (int mi = 0; mi < 2; ++mi) {
        tsb_material mat;
        tsb_model model;
        if (tsb_preset_material(tsb_preset_find(mats[mi]), &mat) != TSB_OK ||
            tsb_model_init(&model, &mat, TSB_PATH_VECTOR) != TSB_OK) {
            fprintf(stderr, "prototype_speed: no model for %s\n", mats[mi]);
            return 1;
        }
        double rate[3][ROUNDS_MAX], ratio[3][ROUNDS_MAX];
        for (int r = 0; r < rounds; ++r) {
            double t[3];
            for (int k = 0; k < 3; ++k) {
                int who = (r + k) % 3;
                stamp a = now();
                if (who == 0) prototype(&mat, n, w, rp);
                else if (who == 1) tsb_eval_n(&model, n, wi, wo, rho);
                else tsb_eval_soa(&model, n, w, w + 3, rs);
                stamp b = now();
                t[who] = b.cpu - a.cpu;
            }
            for (int who = 0; who < 3; ++who) {
                rate[who][r] = (double)n / t[who] / 1e6;
                ratio[who][r] = t[0] / t[who];
            }
        }
        double worst = 0.0;
        for (size_t j = 0; j < n; ++j)
            for (int c = 0; c < 3; ++c) {
                double a = rho[3 * j + c], b = rp[c][j];
                double d = a == b ? 0.0 : fabs(a - b) / fmax(fabs(a), fabs(b));
                if (!(d <= worst)) worst = d; /* NaN too */
            }
        for (int who = 0; who < 3; ++who) {
            double q[ROUNDS_MAX];
            memcpy(q, ratio[who], sizeof(double) * (size_t)rounds);
            qsort(q, (size_t)rounds, sizeof *q, cmp);
            printf("%-8s %-13s %8.2f %8.3f %6.3f..%.3f\n", mats[mi], whos[who],
                   median(rate[who], rounds), median(ratio[who], rounds),
                   q[rounds / 4], q[(3 * rounds) / 4]);
        }
        printf("%-8s prototype's largest relative difference from tsb_eval_n: %.2g\n",
               mats[mi], worst);
    }
    free(wi);
    free(wo);
    free(soa);
    free(rho);
    return 0;
}
