/* test_reference.c - both double paths against the long double paper path
 * (the same formulas in 11 more bits), over a dense hemisphere grid and for
 * every effect combination. */
#include "tsb_test.h"
#include "tsbrdf.h"
#include "reference.h"

static void paths_match_long_double(void **state)
{
    (void)state;
    const char *names[] = { "gold", "paper-mgo", "paper-fig8" };
    for (size_t n = 0; n < 3; ++n) {
        for (unsigned e = 0; e < 8; ++e) {
            tsb_material mat;
            assert_int_equal(tsb_preset_material(tsb_preset_find(names[n]), &mat), TSB_OK);
            mat.effects = e;
            tsb_model mv, mp;
            assert_int_equal(tsb_model_init(&mv, &mat, TSB_PATH_VECTOR), TSB_OK);
            assert_int_equal(tsb_model_init(&mp, &mat, TSB_PATH_PAPER), TSB_OK);
            double worst = 0;
            for (double psi = 0; psi < 90; psi += 2.9)
                for (double th = 0; th < 90; th += 3.1)
                    for (double ph = -180; ph <= 180; ph += 12.5) {
                        long double r[3];
                        double v[3], p[3];
                        assert_int_equal(tsb_eval_reference_deg(&mv, psi, th, ph, r), TSB_OK);
                        assert_int_equal(tsb_eval_deg(&mv, psi, th, ph, v), TSB_OK);
                        assert_int_equal(tsb_eval_deg(&mp, psi, th, ph, p), TSB_OK);
                        for (int c = 0; c < 3; ++c) {
                            assert_close(v[c], (double)r[c], 1e-12, 1e-300);
                            assert_close(p[c], (double)r[c], 1e-12, 1e-300);
                            if (r[c] > 0) worst = fmax(worst, (double)(fabsl(v[c] - r[c]) / r[c]));
                        }
                    }
            if (e == TSB_EFFECTS_ALL) print_message("%s: worst %.3g\n", names[n], worst);
        }
    }
}

static void g_over_cos_matches_long_double(void **state)
{
    (void)state;
    for (double psi = 0; psi < 90; psi += 1.3)
        for (double th = 0; th <= 90; th += 1.1)
            for (double ph = 0; ph <= 180; ph += 7.5) {
                long double r;
                double v, p;
                assert_int_equal(tsb_g_over_cos_reference_deg(psi, th, ph, &r), TSB_OK);
                tsb_g_over_cos_deg(TSB_PATH_VECTOR, psi, th, ph, &v);
                tsb_g_over_cos_deg(TSB_PATH_PAPER, psi, th, ph, &p);
                assert_close(v, (double)r, 1e-12, 0);
                assert_close(p, (double)r, 1e-12, 0);
            }
    long double r;
    assert_int_equal(tsb_g_over_cos_reference_deg(95, 30, 0, &r), TSB_OK);
    assert_true(r == 0);
    assert_int_equal(tsb_g_over_cos_reference_deg(NAN, 30, 0, &r), TSB_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paths_match_long_double),
        cmocka_unit_test(g_over_cos_matches_long_double),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
