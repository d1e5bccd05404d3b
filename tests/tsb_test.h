/* tsb_test.h - what every test program shares: cmocka and a
 * double-precision closeness check (cmocka 1.1.5's float assertion casts to
 * float). */
#ifndef TSB_TEST_H
#define TSB_TEST_H

#include <float.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <cmocka.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* |a - b| <= rel * max(|a|, |b|) + abs_tol, printing both values with 17
 * digits when it fails. Fails on NaN. */
#define assert_close(a, b, rel, abs_tol)                                      \
    do {                                                                      \
        double tsb_a_ = (a), tsb_b_ = (b);                                    \
        double tsb_m_ = fmax(fabs(tsb_a_), fabs(tsb_b_));                     \
        if (!(fabs(tsb_a_ - tsb_b_) <= (rel) * tsb_m_ + (abs_tol))) {         \
            print_error("%s = %.17g, %s = %.17g: rel diff %.3g > %.3g\n", #a, \
                        tsb_a_, #b, tsb_b_,                                   \
                        tsb_m_ > 0 ? fabs(tsb_a_ - tsb_b_) / tsb_m_ : 0.0,    \
                        (double)(rel));                                       \
            fail();                                                           \
        }                                                                     \
    } while (0)

/* A small seeded generator (splitmix64) so random sets are the same on
 * every machine. */
typedef struct { uint64_t s; } tsb_rng;
static inline uint64_t tsb_rng_u64(tsb_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
/* Uniform in [0, 1). */
static inline double tsb_rng_unit(tsb_rng *r)
{
    return (double)(tsb_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0);
}

#endif
