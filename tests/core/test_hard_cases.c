/* test_hard_cases.c - the hard cases at scale: 10^7 seeded direction pairs
 * from adversarial families, over extreme parameters, each checked for a
 * finite, non-negative value, exactly 0 below the horizon, reciprocity, and
 * agreement with the long double paper path to 1e-12 relative wherever the
 * value is a normal double.
 *
 * Exceptions, by design: reciprocity is not asked where psi or th is
 * exactly 90 deg (psi = 90 is below the horizon, th = 90 is the finite
 * limit of eq. 22: see tsbrdf.h); a pair with masking off that is exactly
 * grazing has no finite value (TSB_ERR_DIVERGENT, value 0) and is counted,
 * not compared; where the facet normal is within 1e-6 rad of horizontal
 * (cos alpha < 1e-6, which takes both directions within a few 1e-5 deg of
 * the horizon) the paper path's angles alpha, th_p near 90 deg carry an
 * absolute error of an ulp of pi/2, a relative error of eps / cos(alpha) of
 * the G it gives, even in long double: there the reference is the long
 * double vector form of tests/reference.h, which has no such loss. */
#include "tsb_test.h"
#include "independent.h"
#include "tsbrdf.h"
#include "reference.h"

#include <stdlib.h>
#include <string.h>

#define PAIRS 10000000L

/* 10^-k with k uniform in [1, 13]: the scales where digits are lost. */
static double tiny(tsb_rng *r) { return pow(10.0, -1.0 - 12.0 * tsb_rng_unit(r)); }
static double sgn(tsb_rng *r) { return tsb_rng_unit(r) < 0.5 ? -1.0 : 1.0; }

/* One pair (psi, th, ph) in degrees from family f. */
static void draw(tsb_rng *r, int f, double *psi, double *th, double *ph)
{
    double u = 89.999 * tsb_rng_unit(r), v = 360 * tsb_rng_unit(r) - 180;
    switch (f) {
    case 0: /* th near the horizon, on either side */
        *psi = u; *th = 90 + sgn(r) * tiny(r); *ph = v; break;
    case 1: /* psi near the horizon, on either side */
        *psi = 90 + sgn(r) * tiny(r); *th = 90 * tsb_rng_unit(r); *ph = v; break;
    case 2: /* alpha -> 0: near the mirror direction */
        *psi = u; *th = u + sgn(r) * tiny(r); *ph = sgn(r) * tiny(r); break;
    case 3: /* psi' -> 0: near retro-reflection */
        *psi = u; *th = u + sgn(r) * tiny(r); *ph = 180 - tiny(r); break;
    case 4: /* psi near 0 */
        *psi = tiny(r); *th = 90 * tsb_rng_unit(r); *ph = v; break;
    case 5: /* retro-reflection at grazing: both near 90 deg, ph near 180 */
        *psi = 90 - tiny(r); *th = 90 - tiny(r); *ph = 180 - sgn(r) * tiny(r); break;
    case 6: /* ph near 0 and near 180 */
        *psi = u; *th = 90 * tsb_rng_unit(r);
        *ph = (tsb_rng_unit(r) < 0.5 ? 0 : 180) + sgn(r) * tiny(r); break;
    case 7: /* w_i near -w_o: both grazing, ph near 0 */
        *psi = 90 - tiny(r); *th = 90 - tiny(r); *ph = sgn(r) * tiny(r); break;
    default: /* anywhere, for contrast */
        *psi = u; *th = 90 * tsb_rng_unit(r); *ph = v; break;
    }
}

#define N_FAMILIES 9

static void hard_cases_at_scale(void **state)
{
    (void)state;
    const double cs[] = { 0, 1e-6, 0.05, 1, 10 };
    const double ns[] = { 1.0 + 1e-9, 0.5, 1.7455 };
    const double ks[] = { 0, 1e-8, 100 };
    enum { NM = 5 * 3 * 3 * 2 };
    tsb_model models[NM];
    int nm = 0;
    for (int a = 0; a < 5; ++a)
        for (int b = 0; b < 3; ++b)
            for (int k = 0; k < 3; ++k)
                for (int e = 0; e < 2; ++e) {
                    tsb_material mat;
                    memset(&mat, 0, sizeof mat);
                    mat.c = cs[a];
                    for (int ch = 0; ch < 3; ++ch) {
                        mat.n[ch] = ns[b] * (1.0 + 0.1 * ch * (b == 2));
                        mat.k[ch] = ks[k];
                        mat.rho_d[ch] = 0.1;
                        mat.s[ch] = 1.0;
                    }
                    /* all effects, or the facet term alone (no diffuse to
                     * hide its digits) */
                    mat.effects = e ? TSB_EFFECTS_ALL : (TSB_EFFECT_FRESNEL | TSB_EFFECT_MASKING);
                    assert_int_equal(tsb_model_init(&models[nm++], &mat, TSB_PATH_VECTOR), TSB_OK);
                }
    tsb_rng r = { 20261212 };
    long compared = 0, below = 0, skipped_subnormal = 0, vector_refs = 0;
    double worst = 0;
    for (long i = 0; i < PAIRS; ++i) {
        const tsb_model *m = &models[i % NM];
        double psi, th, ph;
        draw(&r, (int)(i / NM % N_FAMILIES), &psi, &th, &ph);
        double rho[3], back[3];
        long double ref[3];
        assert_int_equal(tsb_eval_deg(m, psi, th, ph, rho), TSB_OK);
        int is_below = !(psi < 90) || th > 90;
        for (int c = 0; c < 3; ++c) {
            if (!(isfinite(rho[c]) && rho[c] >= 0.0)) {
                print_error("not finite or negative: %.17g at %.17g %.17g %.17g\n", rho[c], psi, th, ph);
                fail();
            }
            if (is_below && rho[c] != 0.0) {
                print_error("below the horizon but %.17g at %.17g %.17g %.17g\n", rho[c], psi, th, ph);
                fail();
            }
        }
        if (is_below) { ++below; continue; }
        if (th != 90.0) {
            assert_int_equal(tsb_eval_deg(m, th, psi, ph, back), TSB_OK);
            /* relative where normal; a subnormal carries fewer digits */
            for (int c = 0; c < 3; ++c) assert_close(back[c], rho[c], 1e-12, DBL_MIN);
        }
        tsb_pair pair;
        assert_int_equal(tsb_pair_from_angles(psi, th, ph, &pair), TSB_OK);
        if (pair.cos_h >= 1e-6) {
            assert_int_equal(tsb_eval_reference_deg(m, psi, th, ph, ref), TSB_OK);
        } else {
            ref_result rr = ref_rho(psi, th, ph, m->mat.c, m->mat.n, m->mat.k,
                                    m->mat.rho_d, m->mat.s, m->mat.effects);
            for (int c = 0; c < 3; ++c) ref[c] = rr.rho[c];
            ++vector_refs;
        }
        for (int c = 0; c < 3; ++c) {
            if (!(fabsl(ref[c]) >= DBL_MIN)) { ++skipped_subnormal; continue; }
            double rel = (double)(fabsl(rho[c] - ref[c]) / ref[c]);
            if (rel > worst) worst = rel;
            if (!(rel <= 1e-12)) {
                print_error("%.17g vs long double %.17Lg (rel %.3g) at %.17g %.17g %.17g, c %g n %g k %g effects %u\n",
                            rho[c], ref[c], rel, psi, th, ph, m->mat.c, m->mat.n[c], m->mat.k[c], m->mat.effects);
                fail();
            }
            ++compared;
        }
    }
    print_message("%ld pairs: %ld values compared, worst relative %.3g; %ld below the horizon; "
                  "%ld subnormal or zero; %ld pairs against the vector reference\n",
                  PAIRS, compared, worst, below, skipped_subnormal, vector_refs);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(hard_cases_at_scale),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
