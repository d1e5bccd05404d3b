/* test_fresnel.c - F(psi', n - ik): normal incidence, the design note's
 * check values, grazing, the matched index, n < 1, and a complex-amplitude
 * reference. */
#include "tsb_test.h"
#include "independent.h"
#include "tsbrdf.h"

static double cosd(double d) { long double s, c; ref_sincos_deg(d, &s, &c); return (double)c; }

static void normal_incidence(void **state)
{
    (void)state;
    const double nk[][2] = { {0.769, 6.078}, {1.7455, 0}, {1.5, 0}, {0.05, 4.4},
                             {0.5, 0}, {1.0, 1e-8}, {3.0, 100.0}, {1.2, 0.3} };
    for (size_t i = 0; i < sizeof nk / sizeof nk[0]; ++i) {
        double n = nk[i][0], k = nk[i][1];
        double want = ((n - 1) * (n - 1) + k * k) / ((n + 1) * (n + 1) + k * k);
        assert_close(tsb_fresnel(1.0, n, k), want, 8 * DBL_EPSILON, 1e-300);
    }
}

/* The design note's values, to 10 digits (section 2). */
static void design_values(void **state)
{
    (void)state;
    const double deg[4] = { 0, 45, 75, 89 };
    const double al[4] = { 0.9232371081, 0.9196399036, 0.8854943850, 0.9731365766 };
    const double mgo[4] = { 0.07373138628, 0.08555619522, 0.2874505819, 0.9070908714 };
    for (int i = 0; i < 4; ++i) {
        assert_close(tsb_fresnel(cosd(deg[i]), 0.769, 6.078), al[i], 6e-10, 0);
        assert_close(tsb_fresnel(cosd(deg[i]), 1.7455, 0.0), mgo[i], 6e-10, 0);
    }
}

static void grazing_is_one(void **state)
{
    (void)state;
    const double nk[][2] = { {0.769, 6.078}, {1.7455, 0}, {0.5, 0}, {1 + 1e-9, 0}, {1, 1e-8}, {0.04, 2.6} };
    for (size_t i = 0; i < sizeof nk / sizeof nk[0]; ++i)
        assert_close(tsb_fresnel(0.0, nk[i][0], nk[i][1]), 1.0, 4 * DBL_EPSILON, 0);
    /* cos outside [0, 1] (rounding) is clamped, never NaN */
    assert_close(tsb_fresnel(1.0 + 1e-16, 1.5, 0), tsb_fresnel(1.0, 1.5, 0), 0, 0);
    assert_close(tsb_fresnel(-1e-17, 1.5, 0), 1.0, 4 * DBL_EPSILON, 0);
}

static void matched_index_reflects_nothing(void **state)
{
    (void)state;
    for (double c = 0; c <= 1.0; c += 0.125) assert_true(tsb_fresnel(c, 1.0, 0.0) == 0.0);
}

static void total_reflection_below_one(void **state)
{
    (void)state;
    /* n = 0.5, k = 0: from vacuum beyond asin(0.5) = 30 deg F = 1 */
    for (double d = 31; d < 90; d += 3) assert_close(tsb_fresnel(cosd(d), 0.5, 0), 1.0, 4 * DBL_EPSILON, 0);
}

static void against_complex_amplitudes(void **state)
{
    (void)state;
    const double nk[][2] = { {0.769, 6.078}, {1.7455, 0}, {0.05, 4.409}, {0.156, 3.602}, {1.383, 1.916},
                             {0.5, 1e-8}, {0.9, 1e-6}, {1.0 + 1e-6, 0}, {2.0, 100.0}, {1.5, 0} };
    double worst = 0;
    for (size_t i = 0; i < sizeof nk / sizeof nk[0]; ++i) {
        for (double d = 0; d < 90; d += 0.37) {
            long double s, c;
            ref_sincos_deg(d, &s, &c);
            double f = tsb_fresnel((double)c, nk[i][0], nk[i][1]);
            long double r = ref_fresnel((long double)(double)c, nk[i][0], nk[i][1]);
            assert_true(f >= 0.0 && f <= 1.0);
            double rel = (double)fabsl(f - r) / (double)r;
            if (rel > worst) worst = rel;
            if (rel > 1e-13) print_message("n %g k %g deg %g\n", nk[i][0], nk[i][1], d);
            assert_close(f, (double)r, 1e-13, 1e-300);
        }
    }
    print_message("worst relative difference to the complex form: %.3g\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(normal_incidence),
        cmocka_unit_test(design_values),
        cmocka_unit_test(grazing_is_one),
        cmocka_unit_test(matched_index_reflects_nothing),
        cmocka_unit_test(total_reflection_below_one),
        cmocka_unit_test(against_complex_amplitudes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
