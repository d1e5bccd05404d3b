/* ab_speed.c - two builds of libtsbrdf side by side in one process: the
 * public entry points tsb_eval (pair by pair), tsb_eval_n, tsb_eval_soa
 * (the same pairs as arrays of components; a library without it, from
 * before fd4bf44, has that row left out), tsb_sample_dir (sample by
 * sample) and tsb_sample_dir_n of library A and of library B,
 * each loaded by dlopen, on the same random pairs as batch_speed (both
 * directions uniform over the upper hemisphere) for paper-al and gold, one
 * thread. A program, not a test: it measures and asserts nothing.
 *
 * On a shared machine whose rates drift by tens of per cent from one
 * minute to the next, two builds timed one after the other cannot be told
 * apart; here every round runs each row of A and of B back to back (in
 * the order A B, then B A), and the ratio B / A is taken within the round.
 * It prints the medians over the rounds of millions per second of the
 * thread's CPU time, and the median and quartiles of the per-round ratios,
 * and the checksums of both (the same for the same answers).
 *     ab_speed LIB_A.so LIB_B.so [pairs [rounds [length]]]
 * (length: of every w_i, 1 by default; another one times the batch's way
 * for vectors not of unit length)
 * for example a worktree's build against this one:
 *     build/tests/ab_speed ../old/build/libtsbrdf.so build/libtsbrdf.so  */
#include "bench_pairs.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

/* What a row calls of a library. */
typedef struct lib {
    tsb_status (*eval)(const tsb_model *, tsb_vec3, tsb_vec3, double *);
    tsb_status (*eval_n)(const tsb_model *, size_t, const tsb_vec3 *,
                         const tsb_vec3 *, double *);
    tsb_status (*eval_soa)(const tsb_model *, size_t, const double *const[3],
                           const double *const[3], double *const[3]); /* or NULL */
    tsb_status (*sample)(const tsb_model *, tsb_vec3, double, double, double,
                         tsb_vec3 *, double *, double *);
    tsb_status (*sample_n)(const tsb_model *, size_t, const tsb_vec3 *,
                           const double *, tsb_vec3 *, double *, double *);
    tsb_model model[2]; /* paper-al, gold, made by this library */
} lib;

#define ROUNDS_MAX 99
#define WHATS 5
#define ROWS (2 * WHATS) /* what x material */
enum { EVAL, EVAL_N, EVAL_SOA, SAMPLE, SAMPLE_N };
static const char *whats[WHATS] = { "eval", "eval_n", "eval_soa", "sample", "sample_n" };

/* tsb_eval_soa's arrays: the pairs' components, and rho's channels */
static const double *soa_i[3], *soa_o[3];
static double *soa_rho[3];
static const char *mats[2] = { "paper-al", "gold" };

/* Loads the library at path into L; 0 and a message on stderr if it
 * cannot (no such file, or an entry point missing). */
static int load(const char *path, lib *L)
{
    /* a path without a slash would be searched for, not taken */
    char buf[4096];
    if (!strchr(path, '/')) {
        if (snprintf(buf, sizeof buf, "./%s", path) >= (int)sizeof buf) return 0;
        path = buf;
    }
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "ab_speed: %s\n", dlerror());
        return 0;
    }
    /* POSIX's way from dlsym's void * to a function pointer */
    const tsb_preset *(*find)(const char *);
    tsb_status (*material)(const tsb_preset *, tsb_material *);
    tsb_status (*init)(tsb_model *, const tsb_material *, tsb_path);
    *(void **)&find = dlsym(h, "tsb_preset_find");
    *(void **)&material = dlsym(h, "tsb_preset_material");
    *(void **)&init = dlsym(h, "tsb_model_init");
    *(void **)&L->eval = dlsym(h, "tsb_eval");
    *(void **)&L->eval_n = dlsym(h, "tsb_eval_n");
    *(void **)&L->eval_soa = dlsym(h, "tsb_eval_soa");
    *(void **)&L->sample = dlsym(h, "tsb_sample_dir");
    *(void **)&L->sample_n = dlsym(h, "tsb_sample_dir_n");
    if (!find || !material || !init || !L->eval || !L->eval_n || !L->sample ||
        !L->sample_n) {
        fprintf(stderr, "ab_speed: %s lacks an entry point this program calls\n", path);
        return 0;
    }
    for (int mi = 0; mi < 2; ++mi) {
        tsb_material mat;
        if (material(find(mats[mi]), &mat) != TSB_OK ||
            init(&L->model[mi], &mat, TSB_PATH_VECTOR) != TSB_OK) {
            fprintf(stderr, "ab_speed: %s: no model for %s\n", path, mats[mi]);
            return 0;
        }
    }
    return 1;
}

/* One timed run of row `what` of library L for material mi: millions per
 * second of CPU time (0 for a row the library has no entry point for);
 * the checksum into *sink. */
static double run(const lib *L, int what, int mi, size_t n, const tsb_vec3 *wi,
                  const tsb_vec3 *wo, const double *u, tsb_vec3 *o, double *pdf,
                  double *rho, double *sink)
{
    const tsb_model *m = &L->model[mi];
    double sum = 0.0;
    stamp t0 = now(), t1;
    if (what == EVAL_SOA && !L->eval_soa) {
        *sink = 0.0;
        return 0.0;
    }
    if (what == EVAL) {
        for (size_t j = 0; j < n; ++j) {
            L->eval(m, wi[j], wo[j], rho + 3 * j);
            sum += rho[3 * j];
        }
        t1 = now();
    } else if (what == EVAL_N) {
        L->eval_n(m, n, wi, wo, rho);
        t1 = now(); /* the checksum after the call is not its time */
        for (size_t j = 0; j < n; ++j) sum += rho[3 * j];
    } else if (what == EVAL_SOA) {
        L->eval_soa(m, n, soa_i, soa_o, soa_rho);
        t1 = now();
        for (size_t j = 0; j < n; ++j) sum += soa_rho[0][j];
    } else if (what == SAMPLE) {
        for (size_t j = 0; j < n; ++j) {
            L->sample(m, wi[j], u[3 * j], u[3 * j + 1], u[3 * j + 2], o, pdf, rho);
            sum += rho[0] * o->z / *pdf;
        }
        t1 = now();
    } else {
        L->sample_n(m, n, wi, u, o, pdf, rho);
        t1 = now();
        for (size_t j = 0; j < n; ++j) sum += rho[3 * j] * o[j].z / pdf[j];
    }
    *sink = sum;
    return n / (t1.cpu - t0.cpu) * 1e-6;
}

int main(int argc, char **argv)
{
    size_t n = argc > 3 ? (size_t)strtoull(argv[3], NULL, 10) : 1000000;
    int rounds = argc > 4 ? atoi(argv[4]) : 11;
    double length = argc > 5 ? atof(argv[5]) : 1.0;
    if (argc < 3 || n < 1 || rounds < 1 || rounds > ROUNDS_MAX || !(length > 0.0)) {
        fprintf(stderr, "usage: ab_speed LIB_A.so LIB_B.so [pairs [rounds (1-%d) "
                "[length of w_i]]]\n", ROUNDS_MAX);
        return 2;
    }
    static lib L[2];
    if (!load(argv[1], &L[0]) || !load(argv[2], &L[1])) return 1;
    tsb_vec3 *wi = malloc(n * sizeof *wi), *wo = malloc(n * sizeof *wo);
    tsb_vec3 *o = malloc(n * sizeof *o);
    double *u = malloc(3 * n * sizeof *u), *rho = malloc(3 * n * sizeof *rho);
    double *pdf = malloc(n * sizeof *pdf);
    if (!wi || !wo || !o || !u || !rho || !pdf) return 1;
    double *comp[9];
    for (int c = 0; c < 9; ++c)
        if (!(comp[c] = malloc(n * sizeof **comp))) return 1;
    for (size_t j = 0; j < n; ++j) { /* batch_speed's pairs and u */
        wi[j] = dir();
        wo[j] = dir();
        wi[j].x *= length; wi[j].y *= length; wi[j].z *= length;
        u[3 * j] = unit(); u[3 * j + 1] = unit(); u[3 * j + 2] = unit();
        comp[0][j] = wi[j].x; comp[1][j] = wi[j].y; comp[2][j] = wi[j].z;
        comp[3][j] = wo[j].x; comp[4][j] = wo[j].y; comp[5][j] = wo[j].z;
    }
    for (int c = 0; c < 3; ++c) {
        soa_i[c] = comp[c];
        soa_o[c] = comp[3 + c];
        soa_rho[c] = comp[6 + c];
    }
    static double rate[2][ROWS][ROUNDS_MAX], ratio[ROWS][ROUNDS_MAX];
    double sink[2][ROWS];
    for (int r = 0; r < rounds; ++r)
        for (int row = 0; row < ROWS; ++row) {
            for (int k = 0; k < 2; ++k) {
                int ab = r % 2 ? 1 - k : k; /* A B, then B A */
                rate[ab][row][r] = run(&L[ab], row % WHATS, row / WHATS, n, wi, wo, u,
                                       o, pdf, rho, &sink[ab][row]);
            }
            ratio[row][r] = rate[1][row][r] / rate[0][row][r];
        }
    printf("%zu random pairs (|w_i| = %g), one thread, %d rounds; A = %s, B = %s\n", n,
           length, rounds, argv[1], argv[2]);
    printf("%-8s %-9s %8s %8s %7s %15s  %s\n", "what", "material", "A M/s", "B M/s",
           "B/A", "B/A quartiles", "checksums A, B");
    for (int row = 0; row < ROWS; ++row) {
        if (row % WHATS == EVAL_SOA && (!L[0].eval_soa || !L[1].eval_soa)) {
            printf("%-8s %-9s (left out: %s has no tsb_eval_soa)\n", whats[row % WHATS],
                   mats[row / WHATS], argv[L[0].eval_soa ? 2 : 1]);
            continue;
        }
        double a = median(rate[0][row], rounds), b = median(rate[1][row], rounds);
        double q = median(ratio[row], rounds); /* sorts ratio[row] */
        printf("%-8s %-9s %8.2f %8.2f %7.3f %7.3f..%-7.3f  %.9g, %.9g\n", whats[row % WHATS],
               mats[row / WHATS], a, b, q, ratio[row][rounds / 4],
               ratio[row][(3 * rounds) / 4 < rounds ? (3 * rounds) / 4 : rounds - 1],
               sink[0][row], sink[1][row]);
    }
    free(wi); free(wo); free(o); free(u); free(rho); free(pdf);
    for (int c = 0; c < 9; ++c) free(comp[c]);
    return 0;
}
