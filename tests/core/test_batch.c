/* test_batch.c - tsb_eval_n against tsb_eval: the same values to 1e-13
 * relative on every pair (10^6 random pairs and the hard cases), the same
 * horizon rule, and as status the first non-OK status in pair order. */
#include "tsb_test.h"

#include <tsbrdf.h>

#include <stdlib.h>
#include <string.h>

static tsb_vec3 rand_dir(tsb_rng *r, int upper)
{
    double z = upper ? tsb_rng_unit(r) : 2.0 * tsb_rng_unit(r) - 1.0;
    double ph = 2.0 * M_PI * tsb_rng_unit(r), s = sqrt(fmax(0.0, 1.0 - z * z));
    double l = 0.5 + 2.0 * tsb_rng_unit(r); /* not unit: normalized inside */
    tsb_vec3 v = { l * s * cos(ph), l * s * sin(ph), l * z };
    return v;
}

/* Evaluates n pairs both ways and compares. */
static void compare(const tsb_model *m, size_t n, const tsb_vec3 *wi,
                    const tsb_vec3 *wo)
{
    double *rb = malloc(3 * n * sizeof *rb);
    assert_non_null(rb);
    tsb_status st = tsb_eval_n(m, n, wi, wo, rb), first = TSB_OK;
    double worst = 0.0;
    size_t wj = 0;
    for (size_t j = 0; j < n; ++j) {
        double r[3];
        tsb_status s1 = tsb_eval(m, wi[j], wo[j], r);
        if (s1 != TSB_OK && first == TSB_OK) first = s1;
        for (int c = 0; c < 3; ++c) {
            double a = r[c], b = rb[3 * j + c];
            assert_false(isnan(b));
            if (a == b) continue;
            double rel = fabs(a - b) / fmax(fabs(a), fabs(b));
            if (rel > worst) { worst = rel; wj = j; }
        }
    }
    if (worst > 1e-13)
        print_error("pair %zu: (%.17g %.17g %.17g) (%.17g %.17g %.17g) rel %.3g\n", wj,
                    wi[wj].x, wi[wj].y, wi[wj].z, wo[wj].x, wo[wj].y, wo[wj].z, worst);
    assert_true(worst <= 1e-13);
    assert_int_equal(st, first);
    free(rb);
}

static void model_of(tsb_model *m, const char *preset, double c, unsigned effects)
{
    tsb_material mat;
    assert_int_equal(tsb_preset_material(tsb_preset_find(preset), &mat), TSB_OK);
    if (c >= 0.0) mat.c = c;
    mat.effects = effects;
    assert_int_equal(tsb_model_init(m, &mat, TSB_PATH_VECTOR), TSB_OK);
}

static void random_pairs(void **state)
{
    (void)state;
    const size_t big = 1000000, small = 20000;
    tsb_vec3 *wi = malloc(big * sizeof *wi), *wo = malloc(big * sizeof *wo);
    assert_non_null(wi);
    assert_non_null(wo);
    tsb_rng r = { 12 };
    for (size_t j = 0; j < big; ++j) {
        wi[j] = rand_dir(&r, j % 4 != 0);
        wo[j] = rand_dir(&r, j % 3 != 0);
    }
    tsb_model m;
    model_of(&m, "paper-al", -1.0, TSB_EFFECTS_ALL);
    compare(&m, big, wi, wo);
    /* every preset, a sharp and a broad lobe, every effects setting */
    for (size_t p = 0; p < tsb_preset_count(); ++p) {
        const double cs[3] = { -1.0, 0.5, 0.02 };
        for (int ci = 0; ci < 3; ++ci)
            for (unsigned e = 0; e <= TSB_EFFECTS_ALL; ++e) {
                model_of(&m, tsb_preset_at(p)->name, cs[ci], e);
                compare(&m, small, wi + (p * 24 + ci * 8 + e) * 1000, wo);
            }
    }
    free(wi);
    free(wo);
}

static tsb_vec3 v3(double x, double y, double z)
{
    tsb_vec3 v = { x, y, z };
    return v;
}

static void hard_cases(void **state)
{
    (void)state;
    const double g = cos(89.9999 * M_PI / 180.0), sg = sin(89.9999 * M_PI / 180.0);
    tsb_vec3 wi[] = {
        v3(0, 0, 1), v3(0, 0, 1), v3(-0.5, 0, sqrt(0.75)), v3(-sg, 0, g),
        v3(-sg, 0, g), v3(-1, 0, 1e-300), v3(-1, 0, 1e-160), v3(-1, 0, 1e-160),
        v3(-1, 0, 0), v3(-1, 0, -1e-3), v3(0.3, 0.2, 0.9), v3(0, 0, 0),
        v3(NAN, 0, 1), v3(1e200, 0, 1e200), v3(-1e-200, 0, 1e-200),
        v3(-0.5, 0, sqrt(0.75)), v3(-0.5, 0, sqrt(0.75)), v3(0.6, 0, 0.8),
        v3(-sg, 0, g), v3(0, -1, 1e-20),
    };
    tsb_vec3 wo[] = {
        v3(0, 0, 1), v3(1, 0, 0), v3(0.5, 0, sqrt(0.75)), v3(sg, 0, g),
        v3(sg, 1e-7, g), v3(1, 0, 1e-300), v3(1, 0, 1e-160), v3(0.3, 0.95, 1e-170),
        v3(1, 0, 1), v3(0, 0, 1), v3(-0.3, -0.2, -0.9), v3(0, 0, 1),
        v3(0, 0, 1), v3(1e200, 1, 1e200), v3(1e-200, 0, 1e-200),
        v3(0.5, 1e-9, sqrt(0.75)), v3(0.5 + 1e-12, 0, sqrt(0.75) - 1e-12),
        v3(-0.6, 0, -0.8), v3(sg, 0, -1e-300), v3(0, 1, 0),
    };
    const size_t n = sizeof wi / sizeof wi[0];
    for (size_t p = 0; p < tsb_preset_count(); ++p) {
        const double cs[3] = { -1.0, 0.5, 0.02 };
        for (int ci = 0; ci < 3; ++ci)
            for (unsigned e = 0; e <= TSB_EFFECTS_ALL; ++e) {
                tsb_model m;
                model_of(&m, tsb_preset_at(p)->name, cs[ci], e);
                compare(&m, n, wi, wo);
                for (size_t j = 0; j < n; ++j) compare(&m, 1, wi + j, wo + j);
            }
    }
    /* the overflow case: DBL_MAX and TSB_ERR_OVERFLOW, as tsb_eval */
    tsb_model m;
    model_of(&m, "paper-al", -1.0, TSB_EFFECTS_ALL);
    double rho[3];
    assert_int_equal(tsb_eval_n(&m, 1, wi + 6, wo + 6, rho), TSB_ERR_OVERFLOW);
    assert_true(rho[0] == DBL_MAX);
    /* below the horizon: 0, TSB_OK */
    assert_int_equal(tsb_eval_n(&m, 1, wi + 10, wo + 10, rho), TSB_OK);
    assert_true(rho[0] == 0.0 && rho[1] == 0.0 && rho[2] == 0.0);
    /* the first non-OK status in pair order: DIRECTION before OVERFLOW */
    tsb_vec3 a[2] = { wi[11], wi[6] }, b[2] = { wo[11], wo[6] };
    double r2[6];
    assert_int_equal(tsb_eval_n(&m, 2, a, b, r2), TSB_ERR_DIRECTION);
    assert_true(r2[3] == DBL_MAX);
    /* masking off at grazing: DIVERGENT, rho 0 */
    model_of(&m, "paper-al", -1.0, TSB_EFFECT_FRESNEL);
    assert_int_equal(tsb_eval_n(&m, 1, wi + 1, wo + 1, rho), TSB_ERR_DIVERGENT);
    assert_true(rho[0] == 0.0);
    assert_int_equal(tsb_eval_n(&m, 0, NULL, NULL, NULL), TSB_OK);
    assert_int_equal(tsb_eval_n(NULL, 1, wi, wo, rho), TSB_ERR_NULL);
    /* the paper path goes pair by pair through tsb_eval */
    tsb_material mat = m.mat;
    assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_PAPER), TSB_OK);
    compare(&m, n, wi, wo);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_pairs),
        cmocka_unit_test(hard_cases),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
