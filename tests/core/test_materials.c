/* test_materials.c - presets, the specular forms, effect lists, and the
 * status texts (each code its own message, never NULL). */
#include "tsb_test.h"
#include "tsbrdf.h"

#include <string.h>

static void presets_exist_and_are_valid(void **state)
{
    (void)state;
    const char *names[] = { "paper-fig8", "paper-al", "paper-mgo", "aluminium", "gold", "silver", "copper" };
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        const tsb_preset *p = tsb_preset_find(names[i]);
        assert_non_null(p);
        assert_true(strlen(p->source) > 10 && strlen(p->summary) > 10);
        tsb_material m;
        assert_int_equal(tsb_preset_material(p, &m), TSB_OK);
        assert_int_equal(tsb_material_check(&m), TSB_OK);
        assert_true(m.rho_d[0] > 0); /* a documented absolute diffuse level */
    }
    assert_null(tsb_preset_find("unobtainium"));
    assert_null(tsb_preset_at(tsb_preset_count()));
    assert_non_null(tsb_preset_find(TSB_DEFAULT_PRESET));
}

static void paper_presets_are_the_papers(void **state)
{
    (void)state;
    tsb_material m;
    tsb_preset_material(tsb_preset_find("paper-fig8"), &m);
    assert_true(m.c == 0.05);
    assert_false(m.effects & TSB_EFFECT_FRESNEL);
    assert_close(m.s[0] / m.rho_d[0], 2.0 / 3.0, 2 * DBL_EPSILON, 0);
    tsb_preset_material(tsb_preset_find("paper-al"), &m);
    for (int c = 0; c < 3; ++c) {
        assert_true(m.n[c] == 0.769 && m.k[c] == 6.078);
        assert_close(m.s[c] / m.rho_d[c], 2.0 / 3.0, 2 * DBL_EPSILON, 0);
    }
    assert_true(m.effects == TSB_EFFECTS_ALL);
    tsb_preset_material(tsb_preset_find("paper-mgo"), &m);
    assert_true(m.n[0] == 1.7455 && m.k[0] == 0.0);
    assert_close(m.s[1] / m.rho_d[1], 2.0, 2 * DBL_EPSILON, 0);
    /* RGB metals: 650 / 550 / 450 nm as R / G / B */
    tsb_preset_material(tsb_preset_find("gold"), &m);
    assert_true(m.n[0] == 0.156 && m.k[0] == 3.602 && m.n[2] == 1.383 && m.k[2] == 1.916);
    tsb_preset_material(tsb_preset_find("aluminium"), &m);
    assert_true(m.n[1] == 0.959 && m.k[1] == 6.687);
}

static void specular_forms(void **state)
{
    (void)state;
    tsb_material m;
    tsb_preset_material(tsb_preset_find("paper-al"), &m);
    const double one[3] = { 1, 1, 1 }, two[3] = { 2, 2, 2 };
    assert_int_equal(tsb_material_set_specular(&m, TSB_SPEC_KS, one), TSB_OK);
    assert_close(m.s[0], 1.0 / (4 * tsb_facet_norm(m.c)), 2 * DBL_EPSILON, 0);
    assert_int_equal(tsb_material_set_specular(&m, TSB_SPEC_G, two), TSB_OK);
    assert_close(m.s[0], 2 * m.rho_d[0], 0, 0);
    assert_int_equal(tsb_material_set_specular(&m, TSB_SPEC_ABSOLUTE, two), TSB_OK);
    assert_true(m.s[2] == 2.0);
    const double neg[3] = { 1, -1, 1 };
    assert_int_equal(tsb_material_set_specular(&m, TSB_SPEC_G, neg), TSB_ERR_RANGE);
}

static void effect_lists(void **state)
{
    (void)state;
    unsigned e = 99;
    assert_int_equal(tsb_effects_parse("none", &e), TSB_OK);
    assert_int_equal(e, 0);
    assert_int_equal(tsb_effects_parse("masking,fresnel", &e), TSB_OK);
    assert_int_equal(e, TSB_EFFECT_MASKING | TSB_EFFECT_FRESNEL);
    assert_int_equal(tsb_effects_parse("diffuse", &e), TSB_OK);
    assert_int_equal(e, TSB_EFFECT_DIFFUSE);
    const char *bad[] = { "", "fresnel,", ",masking", "fresnel,fresnel", "shiny", "none,fresnel", "Fresnel" };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i)
        assert_int_equal(tsb_effects_parse(bad[i], &e), TSB_ERR_UNKNOWN);
    char buf[64];
    assert_int_equal(tsb_effects_format(TSB_EFFECTS_ALL, buf, sizeof buf), strlen("fresnel,masking,diffuse"));
    assert_string_equal(buf, "fresnel,masking,diffuse");
    tsb_effects_format(0, buf, sizeof buf);
    assert_string_equal(buf, "none");
    tsb_effects_format(TSB_EFFECT_DIFFUSE | TSB_EFFECT_FRESNEL, buf, sizeof buf);
    assert_string_equal(buf, "fresnel,diffuse");
}

/* Every status has its own message (the libsndfile error_test idea). */
static void every_status_has_its_own_message(void **state)
{
    (void)state;
    for (int a = 0; a < TSB_STATUS_COUNT; ++a) {
        const char *ma = tsb_strerror((tsb_status)a);
        assert_non_null(ma);
        assert_true(strlen(ma) > 3);
        assert_string_not_equal(ma, "unknown status");
        for (int b = 0; b < a; ++b) assert_string_not_equal(ma, tsb_strerror((tsb_status)b));
    }
    assert_string_equal(tsb_strerror((tsb_status)TSB_STATUS_COUNT), "unknown status");
    assert_string_equal(tsb_strerror((tsb_status)-1), "unknown status");
    assert_string_equal(tsb_version(), TSB_VERSION_STRING);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(presets_exist_and_are_valid),
        cmocka_unit_test(paper_presets_are_the_papers),
        cmocka_unit_test(specular_forms),
        cmocka_unit_test(effect_lists),
        cmocka_unit_test(every_status_has_its_own_message),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
