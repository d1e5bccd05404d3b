/* test_geometry.c - direction pairs from angles and from vectors, the
 * eq. (14) angles, and the angle conversions. */
#include "tsb_test.h"
#include "independent.h"
#include "tsbrdf.h"

#define D2R (M_PI / 180.0)

/* In the plane of incidence eq. (14) reduces to eq. (15). */
static void plane_of_incidence_is_eq15(void **state)
{
    (void)state;
    for (double psi = 0; psi < 90; psi += 5) {
        for (double th = 0; th <= 90; th += 5) {
            tsb_paper_angles a;
            assert_int_equal(tsb_paper_angles_deg(psi, th, 0, &a), TSB_OK);
            assert_close(a.psi_d, (psi + th) / 2 * D2R, 1e-14, 1e-15);
            assert_close(a.alpha, fabs(th - psi) / 2 * D2R, 1e-13, 1e-15);
            assert_close(a.psi_p, psi * D2R, 1e-14, 1e-15);
            assert_close(a.theta_p, th * D2R, 1e-13, 1e-15);
            /* phi = 180: the reflected ray is on the source side, th_p = -th */
            assert_int_equal(tsb_paper_angles_deg(psi, th, 180, &a), TSB_OK);
            assert_close(a.theta_p, -th * D2R, 1e-13, 1e-15);
        }
    }
}

/* The design note's example of the quadrant trap: psi = 75, ph = 150. The
 * eq. (14) alpha must equal the angle of the half vector. */
static void quadrants_are_right(void **state)
{
    (void)state;
    for (double ph = 0; ph <= 180; ph += 10) {
        for (double th = 5; th <= 90; th += 5) {
            tsb_paper_angles a;
            tsb_pair p;
            assert_int_equal(tsb_paper_angles_deg(75, th, ph, &a), TSB_OK);
            assert_int_equal(tsb_pair_from_angles(75, th, ph, &p), TSB_OK);
            assert_close(a.alpha, p.alpha_deg * D2R, 1e-12, 1e-14);
            assert_close(cos(a.psi_d), p.cos_d, 1e-13, 1e-15);
            /* th_p = psi_p + 2 alpha must be the projection of w_o */
            tsb_vec3 wo = tsb_dir_deg(th, ph);
            assert_close(cos(a.theta_p) * a.proj_o, wo.z, 1e-12, 1e-14);
        }
    }
    /* The literal principal-value eq. (14) is wrong for part of this
     * row; ours is right everywhere (checked above). */
    {
        int wrong = 0;
        for (double th = 5; th <= 90; th += 5) {
            double psi = 75 * D2R, t = th * D2R, ph = 150 * D2R;
            double psid = 0.5 * acos(cos(t) * cos(psi) - sin(t) * sin(psi) * cos(ph));
            double b1 = asin(sin(ph) * sin(t) / sin(2 * psid));
            double alpha_lit = acos(cos(psi) * cos(psid) + sin(psi) * sin(psid) * cos(b1));
            tsb_pair p;
            tsb_pair_from_angles(75, th, 150, &p);
            if (fabs(alpha_lit - p.alpha_deg * D2R) > 1e-3) ++wrong;
        }
        print_message("literal eq. (14) wrong at %d of 18 points of psi = 75, ph = 150\n", wrong);
        assert_true(wrong > 0);
    }
}

/* The half vector from angles keeps its digits near grazing: the design
 * note's psi = 89.999999, th = 89.9999 case, against long double. */
static void grazing_pairs_keep_digits(void **state)
{
    (void)state;
    const double cases[][3] = { { 89.999999, 89.9999, 0 }, { 89.9999999, 89.99999999, 0 },
                                { 89.999999, 89.9999, 180 }, { 45, 45.0000001, 0 },
                                { 89.99, 89.99, 1e-7 }, { 30, 30, 179.9999999 } };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        long double sp, cp, st, ct, sf, cf;
        ref_sincos_deg(cases[i][0], &sp, &cp);
        ref_sincos_deg(cases[i][1], &st, &ct);
        ref_sincos_deg(cases[i][2], &sf, &cf);
        /* reference: the half-angle identities in long double (11 more
         * bits than double) */
        long double sm, cm, sh, ch, sf2, cf2;
        ref_sincos_deg(0.5L * ((long double)cases[i][1] + cases[i][0]), &sm, &cm);
        ref_sincos_deg(0.5L * ((long double)cases[i][1] - cases[i][0]), &sh, &ch);
        ref_sincos_deg(0.5L * cases[i][2], &sf2, &cf2);
        long double sx = 2 * cm * sh - 2 * st * sf2 * sf2, sy = st * sf, sz = 2 * cm * ch;
        (void)sp; (void)cp; (void)ct; (void)cf; (void)cf2;
        long double alpha = atan2l(sqrtl(sx * sx + sy * sy), sz) * 180.0L / REF_PI;
        tsb_pair p;
        assert_int_equal(tsb_pair_from_angles(cases[i][0], cases[i][1], cases[i][2], &p), TSB_OK);
        assert_close(p.alpha_deg, (double)alpha, 1e-13, 1e-300);
    }
    /* and the naive double computation would not be */
    {
        double sp = sin(89.999999 * D2R), st = sin(89.9999 * D2R);
        double naive = st - sp;
        double good = 2 * cos((89.9999 + 89.999999) / 2 * D2R) * sin((89.9999 - 89.999999) / 2 * D2R);
        assert_true(fabs(naive - good) / fabs(good) > 1e-6);
    }
}

static void vectors_and_angles_agree(void **state)
{
    (void)state;
    tsb_rng r = { 7 };
    for (int n = 0; n < 20000; ++n) {
        double psi = 89.9 * tsb_rng_unit(&r), th = 90 * tsb_rng_unit(&r);
        double ph = 360 * tsb_rng_unit(&r) - 180;
        tsb_pair a, b;
        tsb_vec3 wi = tsb_dir_deg(psi, 180), wo = tsb_dir_deg(th, ph);
        assert_int_equal(tsb_pair_from_angles(psi, th, ph, &a), TSB_OK);
        assert_int_equal(tsb_pair_from_vectors(wi, wo, &b), TSB_OK);
        assert_close(a.cos_h, b.cos_h, 1e-12, 1e-15);
        assert_close(a.cos_d, b.cos_d, 1e-12, 1e-15);
        double p2, t2, f2;
        assert_int_equal(tsb_angles_from_vectors(wi, wo, &p2, &t2, &f2), TSB_OK);
        assert_close(p2, psi, 1e-12, 1e-11);
        assert_close(t2, th, 1e-12, 1e-11);
        if (th > 1e-6) assert_close(f2, ph, 1e-12, 1e-9);
    }
}

static void exact_ninety_and_reduction(void **state)
{
    (void)state;
    tsb_pair p;
    assert_int_equal(tsb_pair_from_angles(30, 90, 0, &p), TSB_OK);
    assert_true(p.above && p.cos_o == 0.0);
    assert_int_equal(tsb_pair_from_angles(90, 30, 0, &p), TSB_OK);
    assert_false(p.above);
    assert_int_equal(tsb_pair_from_angles(30, 90.000001, 0, &p), TSB_OK);
    assert_false(p.above);
    /* any finite angle: th = -30 at ph = 0 is th = 30 at ph = 180 */
    tsb_pair q;
    assert_int_equal(tsb_pair_from_angles(30, -30, 0, &p), TSB_OK);
    assert_int_equal(tsb_pair_from_angles(30, 30, 180, &q), TSB_OK);
    assert_close(p.cos_d, q.cos_d, 1e-15, 0);
    assert_close(p.alpha_deg, q.alpha_deg, 1e-14, 0);
    assert_int_equal(tsb_pair_from_angles(390, 30, 720, &p), TSB_OK);
    assert_int_equal(tsb_pair_from_angles(30, 30, 0, &q), TSB_OK);
    assert_close(p.cos_d, q.cos_d, 1e-14, 0);
    assert_int_equal(tsb_pair_from_angles(NAN, 0, 0, &p), TSB_ERR_RANGE);
    assert_int_equal(tsb_pair_from_angles(0, INFINITY, 0, &p), TSB_ERR_RANGE);
    tsb_vec3 z = { 0, 0, 0 }, up = { 0, 0, 1 };
    assert_int_equal(tsb_pair_from_vectors(z, up, &p), TSB_ERR_DIRECTION);
    tsb_vec3 bad = { NAN, 0, 1 };
    assert_int_equal(tsb_pair_from_vectors(up, bad, &p), TSB_ERR_DIRECTION);
    assert_int_equal(tsb_pair_from_angles(0, 0, 0, NULL), TSB_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(plane_of_incidence_is_eq15),
        cmocka_unit_test(quadrants_are_right),
        cmocka_unit_test(grazing_pairs_keep_digits),
        cmocka_unit_test(vectors_and_angles_agree),
        cmocka_unit_test(exact_ninety_and_reduction),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
