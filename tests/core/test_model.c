/* test_model.c - rho of eq. (12) and the ratio of eq. (23): against an
 * independent long double evaluation, reciprocity, phi -> -phi symmetry,
 * the hard cases of the design note, effects, and argument checks. */
#include "tsb_test.h"
#include "independent.h"
#include "tsbrdf.h"

#include <float.h>
#include <string.h>

#define D2R (M_PI / 180.0)

static tsb_material rgb_material(unsigned effects)
{
    tsb_material m;
    memset(&m, 0, sizeof m);
    m.c = 0.05;
    const double n[3] = { 0.156, 0.424, 1.383 }, k[3] = { 3.602, 2.472, 1.916 };
    for (int c = 0; c < 3; ++c) {
        m.n[c] = n[c];
        m.k[c] = k[c];
        m.rho_d[c] = 0.01 * (c + 1);
        m.s[c] = 0.5 + 0.1 * c;
    }
    m.effects = effects;
    return m;
}

static void matches_reference(void **state)
{
    (void)state;
    for (unsigned e = 0; e < 8; ++e) {
        tsb_material mat = rgb_material(e);
        tsb_model m;
        assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_VECTOR), TSB_OK);
        for (double psi = 0; psi < 90; psi += 6.7)
            for (double th = 0.3; th < 90; th += 5.9)
                for (double ph = -180; ph <= 180; ph += 22.5) {
                    double rho[3];
                    assert_int_equal(tsb_eval_deg(&m, psi, th, ph, rho), TSB_OK);
                    ref_result r = ref_rho(psi, th, ph, mat.c, mat.n, mat.k, mat.rho_d, mat.s, e);
                    for (int c = 0; c < 3; ++c)
                        assert_close(rho[c], (double)r.rho[c], 1e-12, 1e-300);
                }
    }
}

static void reciprocity_and_symmetry(void **state)
{
    (void)state;
    tsb_material mat = rgb_material(TSB_EFFECTS_ALL);
    for (int path = 0; path < 2; ++path) {
        tsb_model m;
        assert_int_equal(tsb_model_init(&m, &mat, (tsb_path)path), TSB_OK);
        tsb_rng r = { 42 };
        for (int n = 0; n < 50000; ++n) {
            double psi = 89.999 * tsb_rng_unit(&r), th = 89.999 * tsb_rng_unit(&r);
            double ph = 360 * tsb_rng_unit(&r) - 180;
            double a[3], b[3], c[3], d[3], e[3];
            tsb_vec3 wi = tsb_dir_deg(psi, 180), wo = tsb_dir_deg(th, ph);
            assert_int_equal(tsb_eval(&m, wi, wo, a), TSB_OK);
            assert_int_equal(tsb_eval(&m, wo, wi, b), TSB_OK);
            assert_int_equal(tsb_eval_deg(&m, psi, th, ph, c), TSB_OK);
            assert_int_equal(tsb_eval_deg(&m, th, psi, ph, d), TSB_OK);
            assert_int_equal(tsb_eval_deg(&m, psi, th, -ph, e), TSB_OK);
            for (int ch = 0; ch < 3; ++ch) {
                assert_close(a[ch], b[ch], 1e-12, 1e-300);
                assert_close(c[ch], d[ch], 1e-12, 1e-300);
                assert_close(c[ch], e[ch], 1e-14, 1e-300);
                assert_close(a[ch], c[ch], 1e-11, 1e-300);
            }
        }
    }
}

/* G / cos th at th = 90 deg exactly is the limit 2 cos(alpha) / cos(psi'). */
static void grazing_limit_exact(void **state)
{
    (void)state;
    for (int path = 0; path < 2; ++path) {
        for (double psi = 0; psi < 90; psi += 7.5) {
            for (double ph = 0; ph <= 180; ph += 30) {
                double v, near;
                assert_int_equal(tsb_g_over_cos_deg((tsb_path)path, psi, 90, ph, &v), TSB_OK);
                tsb_pair p;
                tsb_pair_from_angles(psi, 90, ph, &p);
                assert_true(isfinite(v) && v > 0);
                assert_close(v, 2 * p.cos_h / p.cos_d, 1e-13, 0);
                /* and it is the limit from above the horizon */
                assert_int_equal(tsb_g_over_cos_deg((tsb_path)path, psi, 90 - 1e-9, ph, &near), TSB_OK);
                assert_close(near, v, 1e-8, 0);
            }
        }
    }
    /* the rho there is finite and positive */
    tsb_material mat = rgb_material(TSB_EFFECTS_ALL);
    tsb_model m;
    tsb_model_init(&m, &mat, TSB_PATH_VECTOR);
    double rho[3];
    assert_int_equal(tsb_eval_deg(&m, 75, 90, 0, rho), TSB_OK);
    for (int c = 0; c < 3; ++c) assert_true(isfinite(rho[c]) && rho[c] > mat.rho_d[c]);
}

static void assert_good(const double rho[3])
{
    for (int c = 0; c < 3; ++c) assert_true(isfinite(rho[c]) && rho[c] >= 0.0);
}

static void hard_cases(void **state)
{
    (void)state;
    tsb_material mat = rgb_material(TSB_EFFECTS_ALL);
    for (int path = 0; path < 2; ++path) {
        tsb_model m;
        tsb_model_init(&m, &mat, (tsb_path)path);
        double rho[3];
        /* alpha = 0 (specular): D = 1, G = 1, F at psi */
        for (double psi = 0; psi < 90; psi += 10) {
            assert_int_equal(tsb_eval_deg(&m, psi, psi, 0, rho), TSB_OK);
            double cp = cos(psi * D2R);
            for (int c = 0; c < 3; ++c)
                assert_close(rho[c], mat.rho_d[c] + mat.s[c] * tsb_fresnel(cp, mat.n[c], mat.k[c]) / (cp * cp), 1e-13, 0);
        }
        /* psi = 0, every th and ph */
        for (double th = 0; th <= 90; th += 15)
            for (double ph = -180; ph <= 180; ph += 45) {
                assert_int_equal(tsb_eval_deg(&m, 0, th, ph, rho), TSB_OK);
                assert_good(rho);
            }
        /* psi' = 0: retro-reflection th = psi, ph = 180 */
        for (double psi = 0; psi < 90; psi += 10) {
            assert_int_equal(tsb_eval_deg(&m, psi, psi, 180, rho), TSB_OK);
            assert_good(rho);
            double ref[3];
            tsb_eval_deg(&m, psi, psi, 180 - 1e-7, ref);
            for (int c = 0; c < 3; ++c) assert_close(rho[c], ref[c], 1e-7, 0);
        }
        /* w_i = -w_o on the horizon: below the horizon, exactly 0 */
        assert_int_equal(tsb_eval_deg(&m, 90, 90, 180, rho), TSB_OK);
        for (int c = 0; c < 3; ++c) assert_true(rho[c] == 0.0);
        /* and approaching it from above stays finite */
        assert_int_equal(tsb_eval_deg(&m, 89.9999999, 89.9999999, 180, rho), TSB_OK);
        assert_good(rho);
        /* below the horizon: exactly 0 */
        assert_int_equal(tsb_eval_deg(&m, 30, 90.0000001, 0, rho), TSB_OK);
        for (int c = 0; c < 3; ++c) assert_true(rho[c] == 0.0);
        assert_int_equal(tsb_eval_deg(&m, 95, 30, 0, rho), TSB_OK);
        for (int c = 0; c < 3; ++c) assert_true(rho[c] == 0.0);
        /* directions whose dot products round past 1 */
        tsb_vec3 a = { 1e-9, 0, 1 }, b = { -1e-9, 1e-17, 1 + 1e-16 };
        assert_int_equal(tsb_eval(&m, a, b, rho), TSB_OK);
        assert_good(rho);
        tsb_vec3 c1 = { 0.6, 0, 0.8 }, c2 = { 0.6 * (1 + 2e-16), 0, 0.8 * (1 - 1e-16) };
        assert_int_equal(tsb_eval(&m, c1, c2, rho), TSB_OK);
        assert_good(rho);
        /* grazing on both sides */
        assert_int_equal(tsb_eval_deg(&m, 89.999999, 89.9999, 0, rho), TSB_OK);
        assert_good(rho);
    }
}

static void effects_are_neutral_terms(void **state)
{
    (void)state;
    tsb_material all = rgb_material(TSB_EFFECTS_ALL);
    tsb_model ma;
    tsb_model_init(&ma, &all, TSB_PATH_VECTOR);
    for (unsigned e = 0; e < 8; ++e) {
        tsb_material mat = rgb_material(e);
        tsb_model m;
        tsb_model_init(&m, &mat, TSB_PATH_VECTOR);
        for (double psi = 5; psi < 90; psi += 20)
            for (double th = 5; th < 90; th += 20)
                for (double ph = 0; ph <= 180; ph += 60) {
                    tsb_pair p;
                    tsb_pair_from_angles(psi, th, ph, &p);
                    tsb_terms t;
                    double rho[3];
                    assert_int_equal(tsb_eval_terms(&ma, &p, &t), TSB_OK);
                    assert_int_equal(tsb_eval_pair(&m, &p, rho), TSB_OK);
                    double G = (e & TSB_EFFECT_MASKING) ? t.G : 1.0;
                    for (int c = 0; c < 3; ++c) {
                        double F = (e & TSB_EFFECT_FRESNEL) ? t.F[c] : 1.0;
                        double rd = (e & TSB_EFFECT_DIFFUSE) ? mat.rho_d[c] : 0.0;
                        double want = rd + mat.s[c] * F * G * t.D / (p.cos_i * p.cos_o);
                        assert_close(rho[c], want, 1e-13, 1e-300);
                    }
                }
    }
    /* masking off at exactly grazing has no finite value */
    tsb_material pk = rgb_material(TSB_EFFECT_FRESNEL);
    tsb_model m;
    tsb_model_init(&m, &pk, TSB_PATH_VECTOR);
    double rho[3] = { 1, 1, 1 };
    assert_int_equal(tsb_eval_deg(&m, 30, 90, 0, rho), TSB_ERR_DIVERGENT);
    assert_true(rho[0] == 0 && rho[1] == 0 && rho[2] == 0);
}

/* An effect that is off gives exactly the value with its term neutral:
 * diffuse off is bit for bit rho_d = 0, masking off is bit for bit the
 * value wherever G = 1, and fresnel off reports F = 1 exactly. */
static void effects_off_are_exact(void **state)
{
    (void)state;
    tsb_material on = rgb_material(TSB_EFFECTS_ALL), zero = on, off = on;
    for (int c = 0; c < 3; ++c) zero.rho_d[c] = 0.0;
    off.effects &= ~TSB_EFFECT_DIFFUSE;
    tsb_material nomask = on;
    nomask.effects &= ~TSB_EFFECT_MASKING;
    tsb_material nofres = on;
    nofres.effects &= ~TSB_EFFECT_FRESNEL;
    tsb_model mon, mzero, moff, mnomask, mnofres;
    tsb_model_init(&mon, &on, TSB_PATH_VECTOR);
    tsb_model_init(&mzero, &zero, TSB_PATH_VECTOR);
    tsb_model_init(&moff, &off, TSB_PATH_VECTOR);
    tsb_model_init(&mnomask, &nomask, TSB_PATH_VECTOR);
    tsb_model_init(&mnofres, &nofres, TSB_PATH_VECTOR);
    long g_one = 0;
    for (double psi = 0; psi < 90; psi += 4.3)
        for (double th = 0; th < 90; th += 3.7)
            for (double ph = -180; ph <= 180; ph += 15) {
                double a[3], b[3], c1[3], d[3];
                tsb_eval_deg(&mzero, psi, th, ph, a);
                tsb_eval_deg(&moff, psi, th, ph, b);
                for (int c = 0; c < 3; ++c) assert_true(a[c] == b[c]);
                tsb_pair p;
                tsb_pair_from_angles(psi, th, ph, &p);
                if (tsb_g_vector(&p) == 1.0) {
                    tsb_eval_deg(&mon, psi, th, ph, c1);
                    tsb_eval_deg(&mnomask, psi, th, ph, d);
                    for (int c = 0; c < 3; ++c) assert_true(c1[c] == d[c]);
                    ++g_one;
                }
                tsb_terms t;
                tsb_eval_terms(&mnofres, &p, &t);
                for (int c = 0; c < 3; ++c) assert_true(t.F[c] == 1.0);
            }
    assert_true(g_one > 1000);
}

/* Eq. (23) is the paper's ratio; with F = 1, g = 2/3, c = 0.05 (Fig. 8) it
 * is (g [G/cos th] D + cos psi) / (g / cos psi + cos psi). */
static void ratio_is_eq23(void **state)
{
    (void)state;
    const tsb_preset *p = tsb_preset_find("paper-fig8");
    assert_non_null(p);
    tsb_material mat;
    assert_int_equal(tsb_preset_material(p, &mat), TSB_OK);
    tsb_model m;
    assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_PAPER), TSB_OK);
    const double g = 2.0 / 3.0;
    for (double psi = 10; psi < 80; psi += 15)
        for (double th = -85; th <= 90; th += 5) {
            double ph = th < 0 ? 180 : 0, at = fabs(th);
            double ratio[3], goc;
            assert_int_equal(tsb_eval_ratio_deg(&m, psi, at, ph, ratio), TSB_OK);
            tsb_g_over_cos_deg(TSB_PATH_PAPER, psi, at, ph, &goc);
            double alpha = fabs(th - psi) / 2; /* eq. (15) */
            double cp = cos(psi * D2R);
            double want = (g * goc * exp(-pow(0.05 * alpha, 2)) + cp) / (g / cp + cp);
            for (int c = 0; c < 3; ++c) assert_close(ratio[c], want, 1e-12, 0);
        }
    double ratio[3];
    assert_int_equal(tsb_eval_ratio_deg(&m, 45, 45, 0, ratio), TSB_OK);
    assert_true(ratio[0] == 1.0 && ratio[1] == 1.0 && ratio[2] == 1.0);
    assert_int_equal(tsb_eval_ratio_deg(&m, 90, 45, 0, ratio), TSB_ERR_RANGE);
}

static void model_checks_arguments(void **state)
{
    (void)state;
    tsb_material mat = rgb_material(TSB_EFFECTS_ALL);
    tsb_model m;
    assert_int_equal(tsb_model_init(NULL, &mat, TSB_PATH_VECTOR), TSB_ERR_NULL);
    assert_int_equal(tsb_model_init(&m, &mat, (tsb_path)7), TSB_ERR_RANGE);
    tsb_material bad = mat;
    bad.c = -1;
    assert_int_equal(tsb_model_init(&m, &bad, TSB_PATH_VECTOR), TSB_ERR_RANGE);
    assert_string_equal(tsb_material_problem(&bad), "c");
    bad = mat; bad.n[1] = 0;
    assert_string_equal(tsb_material_problem(&bad), "n");
    bad = mat; bad.k[2] = NAN;
    assert_string_equal(tsb_material_problem(&bad), "k");
    bad = mat; bad.rho_d[0] = -1e-300;
    assert_string_equal(tsb_material_problem(&bad), "diffuse");
    bad = mat; bad.s[0] = INFINITY;
    assert_string_equal(tsb_material_problem(&bad), "specular");
    bad = mat; bad.effects = 8;
    assert_string_equal(tsb_material_problem(&bad), "effects");
    assert_null(tsb_material_problem(&mat));
    /* channels that share (n, k) share F */
    tsb_material same = mat;
    same.n[2] = same.n[0]; same.k[2] = same.k[0];
    assert_int_equal(tsb_model_init(&m, &same, TSB_PATH_VECTOR), TSB_OK);
    assert_int_equal(m.fresnel_src[2], 0);
    assert_int_equal(m.fresnel_src[1], 1);
}

/* Both directions grazing, cosines from 1e-100 down to the smallest
 * subnormal: the exact rho (about s F D / cos^2 at the mirror) leaves the
 * range of a double for cosines below ~1e-154. The library returns
 * TSB_ERR_OVERFLOW with DBL_MAX in each channel whose exact value exceeds
 * it, and the value to rounding in every other (also where a huge q meets a
 * tiny D and the product is an ordinary number). Never inf or NaN. */
static void overflow_is_clamped(void **state)
{
    (void)state;
    const double cz[] = { 1e-100, 1e-150, 1e-155, 1e-160, 1e-200, 1e-250,
                          1e-300, 1e-310, 4.9406564584124654e-324 };
    const double phis[] = { 0.0, 1e-3, 60.0, 150.0, 179.999 };
    const unsigned fx[] = { TSB_EFFECTS_ALL, TSB_EFFECT_FRESNEL | TSB_EFFECT_DIFFUSE,
                            TSB_EFFECT_MASKING, 0u };
    const double cs[] = { 0.05, 0.5 };
    int overflowed = 0, finite_checked = 0;
    for (size_t e = 0; e < sizeof fx / sizeof fx[0]; ++e)
    for (size_t ci = 0; ci < 2; ++ci)
    for (size_t i = 0; i < sizeof cz / sizeof cz[0]; ++i)
    for (size_t j = 0; j < sizeof phis / sizeof phis[0]; ++j) {
        tsb_material mat = rgb_material(fx[e]);
        mat.c = cs[ci];
        tsb_model m;
        assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_VECTOR), TSB_OK);
        long double ph = phis[j] * (REF_PI / 180.0L);
        tsb_vec3 wi = { -1.0, 0.0, cz[i] };
        tsb_vec3 wo = { (double)cosl(ph), (double)sinl(ph), cz[i] };
        double rho[3];
        tsb_status st = tsb_eval(&m, wi, wo, rho);
        /* the exact value in long double (its range reaches 1e4932) */
        long double z = cz[i];
        long double sx = (long double)wo.x - 1.0L, sy = wo.y, sz = 2.0L * z;
        long double dx = (long double)wo.x + 1.0L, dy = wo.y;
        long double ls = sqrtl(sx * sx + sy * sy + sz * sz);
        long double ld = sqrtl(dx * dx + dy * dy);
        long double cos_h = sz / ls, cos_d = ls / sqrtl(ls * ls + ld * ld);
        long double alpha = atan2l(sqrtl(sx * sx + sy * sy), sz) * (180.0L / REF_PI);
        long double q = 1.0L / (z * z);
        if (fx[e] & TSB_EFFECT_MASKING) {
            long double g = 2.0L * cos_h * z / cos_d;
            if (g < 1.0L) q *= g;
        }
        long double D = expl(-(mat.c * alpha) * (mat.c * alpha));
        int any_over = 0;
        for (int c = 0; c < 3; ++c) {
            long double F = (fx[e] & TSB_EFFECT_FRESNEL)
                                ? ref_fresnel(cos_d, mat.n[c], mat.k[c]) : 1.0L;
            long double want = ((fx[e] & TSB_EFFECT_DIFFUSE) ? mat.rho_d[c] : 0.0L) +
                               mat.s[c] * F * D * q;
            assert_true(isfinite(rho[c]) && rho[c] >= 0.0);
            if (want > DBL_MAX) {
                any_over = 1;
                assert_true(rho[c] == DBL_MAX);
            } else {
                /* a subnormal cosine has fewer significant bits (one at the
                 * smallest): the half vector's z is subnormal too and rounds
                 * to a multiple of the smallest subnormal, an error that q
                 * (~ cos_h / cos) carries: about DBL_TRUE_MIN / cz */
                long double tol = 1e-9L + 8.0L * 4.9406564584124654e-324L / cz[i];
                long double err = fabsl(rho[c] - want);
                if (!(err <= tol * want + 1e-300L)) {
                    print_error("cz %g phi %g effects %u c %g ch %d: rho %.17g want %.17Lg\n",
                                cz[i], phis[j], fx[e], mat.c, c, rho[c], want);
                    fail();
                }
                ++finite_checked;
            }
        }
        if (st != (any_over ? TSB_ERR_OVERFLOW : TSB_OK)) {
            print_error("cz %g phi %g effects %u: status %d\n", cz[i], phis[j], fx[e], (int)st);
            fail();
        }
        overflowed += any_over;
    }
    /* both outcomes must have happened, or the test proves nothing */
    assert_true(overflowed > 10);
    assert_true(finite_checked > 100);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matches_reference),
        cmocka_unit_test(reciprocity_and_symmetry),
        cmocka_unit_test(grazing_limit_exact),
        cmocka_unit_test(hard_cases),
        cmocka_unit_test(overflow_is_clamped),
        cmocka_unit_test(effects_are_neutral_terms),
        cmocka_unit_test(effects_off_are_exact),
        cmocka_unit_test(ratio_is_eq23),
        cmocka_unit_test(model_checks_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
