/* test_albedo.c - the directional-hemispherical reflectance: diffuse alone
 * is pi rho_d, the normalized form with fresnel off never exceeds 1 beyond
 * its error estimate, the estimate shrinks and bounds the error against a
 * much finer rule, and bad arguments are refused. */
#include "tsb_test.h"
#include "tsbrdf.h"

#include <string.h>

static tsb_model make(const char *preset, unsigned effects, double c, int ks)
{
    tsb_material mat;
    assert_int_equal(tsb_preset_material(tsb_preset_find(preset), &mat), TSB_OK);
    mat.effects = effects;
    mat.c = c;
    if (ks) {
        const double one[3] = { 1, 1, 1 };
        assert_int_equal(tsb_material_set_specular(&mat, TSB_SPEC_KS, one), TSB_OK);
    }
    tsb_model m;
    assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_VECTOR), TSB_OK);
    return m;
}

static void diffuse_alone_is_pi_rho_d(void **state)
{
    (void)state;
    tsb_model m = make("paper-mgo", TSB_EFFECT_DIFFUSE, 0.05, 0);
    m.mat.s[0] = m.mat.s[1] = m.mat.s[2] = 0.0; /* no facet term */
    for (double psi = 0; psi < 90; psi += 20) {
        double a[3], e[3];
        assert_int_equal(tsb_albedo_deg(&m, psi, 64, a, e), TSB_OK);
        for (int c = 0; c < 3; ++c) {
            assert_close(a[c], M_PI * m.mat.rho_d[c], 4 * DBL_EPSILON, 0);
            assert_true(e[c] == 0.0);
        }
    }
}

static void normalized_form_never_exceeds_one(void **state)
{
    (void)state;
    const double cs[] = { 0, 1e-6, 0.02, 0.05, 0.2, 1, 10 };
    for (size_t i = 0; i < sizeof cs / sizeof cs[0]; ++i) {
        tsb_model m = make("paper-al", TSB_EFFECT_MASKING, cs[i], 1);
        for (double psi = 0; psi < 90; psi += 7.5) {
            double a[3], e[3];
            assert_int_equal(tsb_albedo_deg(&m, psi, 256, a, e), TSB_OK);
            assert_true(a[0] > 0.3);
            if (!(a[0] <= 1.0 + e[0] + 1e-12))
                print_error("c %g psi %g: albedo %.17g err %.3g\n", cs[i], psi, a[0], e[0]);
            assert_true(a[0] <= 1.0 + e[0] + 1e-12);
        }
    }
    /* a narrow lobe at moderate incidence loses nothing to masking */
    tsb_model m = make("paper-al", TSB_EFFECT_MASKING, 1.0, 1);
    double a[3], e[3];
    assert_int_equal(tsb_albedo_deg(&m, 30, 256, a, e), TSB_OK);
    assert_close(a[0], 1.0, 1e-9, 0);
}

static void error_estimate_is_honest(void **state)
{
    (void)state;
    const char *names[] = { "paper-al", "gold", "paper-fig8" };
    for (int i = 0; i < 3; ++i) {
        tsb_model m = make(names[i], TSB_EFFECTS_ALL, 0.05, 0);
        if (i == 2) m.mat.effects = TSB_EFFECT_MASKING | TSB_EFFECT_DIFFUSE;
        for (double psi = 0; psi < 90; psi += 25) {
            double a[3], e[3], ref[3], eref[3], a2[3], e2[3];
            assert_int_equal(tsb_albedo_deg(&m, psi, 64, a, e), TSB_OK);
            assert_int_equal(tsb_albedo_deg(&m, psi, 256, a2, e2), TSB_OK);
            assert_int_equal(tsb_albedo_deg(&m, psi, 1024, ref, eref), TSB_OK);
            for (int c = 0; c < 3; ++c) {
                assert_true(fabs(a[c] - ref[c]) <= e[c] + eref[c]);
                if (!(fabs(a2[c] - ref[c]) <= e2[c] + eref[c]))
                    print_error("%s psi %g: |%.17g - %.17g| > %.3g + %.3g\n", names[i], psi, a2[c], ref[c], e2[c], eref[c]);
                assert_true(fabs(a2[c] - ref[c]) <= e2[c] + eref[c]);
                assert_true(e2[c] < e[c]);
            }
        }
    }
}

static void bad_arguments(void **state)
{
    (void)state;
    tsb_model m = make("paper-al", TSB_EFFECTS_ALL, 0.05, 0);
    double a[3], e[3];
    assert_int_equal(tsb_albedo_deg(&m, 90, 64, a, e), TSB_ERR_RANGE);
    assert_int_equal(tsb_albedo_deg(&m, -1, 64, a, e), TSB_ERR_RANGE);
    assert_int_equal(tsb_albedo_deg(&m, NAN, 64, a, e), TSB_ERR_RANGE);
    assert_int_equal(tsb_albedo_deg(&m, 30, 8, a, e), TSB_ERR_RANGE);
    assert_int_equal(tsb_albedo_deg(&m, 30, TSB_ALBEDO_MAX_SAMPLES + 1, a, e), TSB_ERR_RANGE);
    assert_int_equal(tsb_albedo_deg(NULL, 30, 64, a, e), TSB_ERR_NULL);
    assert_int_equal(tsb_albedo_deg(&m, 30, 0, a, e), TSB_OK); /* default */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(diffuse_alone_is_pi_rho_d),
        cmocka_unit_test(normalized_form_never_exceeds_one),
        cmocka_unit_test(error_estimate_is_honest),
        cmocka_unit_test(bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
