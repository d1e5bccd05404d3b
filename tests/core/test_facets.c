/* test_facets.c - D of eq. (5) and its normalization Z. */
#include "tsb_test.h"
#include "tsbrdf.h"

/* Z by a plain composite Simpson rule over alpha, many points, as an
 * independent value. */
static double z_simpson(double c, int n)
{
    double h = (M_PI / 2) / n, sum = 0;
    for (int i = 0; i <= n; ++i) {
        double a = i * h;
        double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += w * tsb_facet_D(c, a * 180.0 / M_PI) * cos(a) * sin(a);
    }
    return 2 * M_PI * sum * h / 3;
}

static void shape(void **state)
{
    (void)state;
    assert_true(tsb_facet_D(0.05, 0) == 1.0);
    assert_close(tsb_facet_D(0.05, 20), exp(-1.0), 4 * DBL_EPSILON, 0);
    assert_true(tsb_facet_D(0, 89) == 1.0);
    assert_close(tsb_facet_D(0.05, -20), tsb_facet_D(0.05, 20), 0, 0);
}

static void normalization(void **state)
{
    (void)state;
    assert_close(tsb_facet_norm(0), M_PI, 2 * DBL_EPSILON, 0);
    const double cs[] = { 1e-6, 0.001, 0.01, 0.05, 0.2 };
    for (size_t i = 0; i < sizeof cs / sizeof cs[0]; ++i)
        assert_close(tsb_facet_norm(cs[i]), z_simpson(cs[i], 200000), 1e-11, 0);
    /* narrow lobes: Z -> pi / k^2 (1 - 2/(3 k^2) ...), k = c per radian */
    const double big[] = { 1.0, 10.0, 100.0 };
    for (size_t i = 0; i < 3; ++i) {
        double k = big[i] * 180.0 / M_PI;
        double approx = M_PI / (k * k) * (1.0 - 2.0 / (3.0 * k * k));
        assert_close(tsb_facet_norm(big[i]), approx, 5.0 / (k * k * k * k), 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shape),
        cmocka_unit_test(normalization),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
