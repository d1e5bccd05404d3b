/* bench_pairs.h - what the one-thread speed programs share (batch_speed.c,
 * ab_speed.c): random pairs, both directions uniform over the upper
 * hemisphere from a fixed seed, the thread's clocks, and medians. */
#ifndef TSB_BENCH_PAIRS_H
#define TSB_BENCH_PAIRS_H

#include <tsbrdf.h>

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

static uint64_t rng_s = 7;

/* uniform in [0, 1), splitmix64 */
static double unit(void)
{
    uint64_t z = (rng_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
}

/* uniform in solid angle over the upper hemisphere */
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

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the median of v[0..n), which it sorts */
static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

#endif
