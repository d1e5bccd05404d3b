/* test_masking.c - G: each row of Table I against the vector form in the
 * plane of incidence (where psi_p = psi, th_p = th, eq. 15), the boundaries
 * of eqs. (17)-(19), G = 0 at +-90 deg, shadowing = masking with the angles
 * swapped, the printed and rationalized eq. (21) against the closed form,
 * and the paper path against the vector path over the hemisphere. */
#include "tsb_test.h"
#include "independent.h"
#include "tsbrdf.h"
#include "reference.h"

#define D2R (3.14159265358979323846 / 180.0)

/* Independent value: vector form in the plane of incidence, long double.
 * th_p < 0 is the phi = 180 side. */
static double g_plane_ref(double psi_deg, double th_p_deg)
{
    double ph = th_p_deg < 0 ? 180.0 : 0.0;
    double th = fabs(th_p_deg);
    const double one[3] = { 1, 1, 1 }, zero[3] = { 0, 0, 0 };
    ref_result r = ref_rho(psi_deg, th, ph, 0.0L, one, zero, zero, zero, 2u);
    return (double)r.G;
}

static void each_region_of_table1(void **state)
{
    (void)state;
    /* psi_p <= 45: masking at th_p >= (psi+180)/3 and <= (psi-180)/3 */
    const double cases[][2] = {
        { 10, 80 }, { 10, -70 }, { 10, 30 },   /* masking, masking(neg), G = 1 */
        { 30, 75 }, { 30, -55 }, { 30, 0 },
        { 60, 85 }, { 60, -75 }, { 60, -45 }, { 60, 20 },  /* mask, mask-shadow, shadow, 1 */
        { 75, 87 }, { 75, -80 }, { 75, -30 }, { 75, 70 },
        { 85, -86 }, { 85, 0 }, { 85, 80 }, { 85, 89 },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        double g = tsb_g_table1(cases[i][0] * D2R, cases[i][1] * D2R);
        assert_close(g, g_plane_ref(cases[i][0], cases[i][1]), 1e-13, 1e-300);
    }
    /* and the regions are really distinct: some G < 1, some = 1 */
    assert_true(tsb_g_table1(10 * D2R, 30 * D2R) == 1.0);
    assert_true(tsb_g_table1(60 * D2R, -45 * D2R) < 1.0);
    assert_true(tsb_g_table1(60 * D2R, 85 * D2R) < 1.0);
}

static void boundaries_give_one(void **state)
{
    (void)state;
    for (double p = 0; p <= 89.5; p += 0.5) {
        double a = p * D2R;
        /* eq. (17) */
        /* G's slope at the boundary grows as 1 / cos th_p: so does the
         * effect of rounding th_p itself */
        assert_close(tsb_g_table1(a, (a + M_PI) / 3), 1.0, 1e-14 / cos((a + M_PI) / 3), 0);
        if (p <= 45) /* eq. (18) */
            assert_close(tsb_g_table1(a, (a - M_PI) / 3), 1.0, 1e-14, 0);
        else         /* eq. (19), and the meeting point th_p = -psi_p */
            assert_close(tsb_g_table1(a, 3 * a - M_PI), 1.0, 1e-14, 0);
    }
    /* at th_p = -psi_p the masking and the interchanged forms agree */
    for (double p = 46; p < 90; p += 2) {
        double a = p * D2R;
        assert_close(tsb_g_table1(a, -a + 1e-12), tsb_g_table1(a, -a - 1e-12), 1e-10, 0);
    }
}

static void zero_at_ninety(void **state)
{
    (void)state;
    for (double p = 0; p < 90; p += 5) {
        assert_true(tsb_g_table1(p * D2R, M_PI / 2) == 0.0);
        assert_true(tsb_g_table1(p * D2R, -M_PI / 2) == 0.0);
        /* G / cos th_p stays finite there: 2 cos x / |sin x| */
        double x = (M_PI / 2 - p * D2R) / 2;
        assert_close(tsb_g_table1_over_cos(p * D2R, M_PI / 2), 2 * cos(x) / sin(x), 1e-14, 0);
    }
}

/* Reversing the path (eq. 19's argument): G(psi; th, ph) = G(th; psi, ph),
 * so the shadowing rows are the masking rows with the angles swapped. */
static void shadowing_is_masking_swapped(void **state)
{
    (void)state;
    for (double psi = 0; psi < 90; psi += 3.7) {
        for (double th = 0; th < 90; th += 4.1) {
            for (double ph = 0; ph <= 180; ph += 15) {
                double a, b;
                assert_int_equal(tsb_g_over_cos_deg(TSB_PATH_PAPER, psi, th, ph, &a), TSB_OK);
                assert_int_equal(tsb_g_over_cos_deg(TSB_PATH_PAPER, th, psi, ph, &b), TSB_OK);
                /* G = a cos th = b cos psi */
                assert_close(a * cos(th * D2R), b * cos(psi * D2R), 1e-12, 1e-300);
            }
        }
    }
}

static void printed_forms_agree_where_they_can(void **state)
{
    (void)state;
    /* masking rows, away from A = 0 where the printed form is 0/0 */
    const double cases[][2] = { { 10, 75 }, { 30, 80 }, { 60, 85 }, { 75, -85 }, { 20, -80 }, { 45, 80 } };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        double a = cases[i][0] * D2R, b = cases[i][1] * D2R;
        double g = tsb_g_table1(a, b);
        assert_close(tsb_g_eq21_printed(a, b), g, 1e-12, 0);
        assert_close(tsb_g_eq21_rationalized(a, b), g, 1e-13, 0);
    }
    /* Just past eq. (17), A ~ 1e-9: the printed form's 1 - sqrt(1 - A^2)
     * rounds to 0 and it returns exactly 1, while G = 1 - A/2 + ... < 1;
     * the rationalized form keeps the digits. */
    double a = 20 * D2R, b = (a + M_PI) / 3 + 1e-9;
    double g = tsb_g_table1(a, b);
    assert_true(g < 1.0 - 1e-10);
    assert_true(tsb_g_eq21_printed(a, b) == 1.0);
    assert_close(tsb_g_eq21_rationalized(a, b), g, 1e-14, 0);
}

/* The requirement: paper path = vector path to 1e-12 relative over
 * a dense grid of the hemisphere. */
static void paper_equals_vector_dense(void **state)
{
    (void)state;
    double worst = 0;
    long n = 0;
    for (double psi = 0; psi < 90; psi += 1.0) {
        for (double th = 0; th <= 90; th += 1.0) {
            for (double ph = -180; ph <= 180; ph += 2.5) {
                double v, p;
                assert_int_equal(tsb_g_over_cos_deg(TSB_PATH_VECTOR, psi, th, ph, &v), TSB_OK);
                assert_int_equal(tsb_g_over_cos_deg(TSB_PATH_PAPER, psi, th, ph, &p), TSB_OK);
                assert_true(isfinite(v) && v > 0);
                double rel = fabs(v - p) / v;
                if (rel > worst) worst = rel;
                assert_close(p, v, 1e-12, 0);
                ++n;
            }
        }
    }
    print_message("%ld points, worst relative difference %.3g\n", n, worst);
}

static void vector_form_matches_reference(void **state)
{
    (void)state;
    const double one[3] = { 1, 1, 1 }, zero[3] = { 0, 0, 0 };
    for (double psi = 0.5; psi < 90; psi += 7.3)
        for (double th = 0.25; th <= 90; th += 6.1)
            for (double ph = -170; ph <= 180; ph += 17) {
                tsb_pair p;
                assert_int_equal(tsb_pair_from_angles(psi, th, ph, &p), TSB_OK);
                ref_result r = ref_rho(psi, th, ph, 0, one, zero, zero, zero, 2u);
                assert_close(tsb_g_vector(&p), (double)r.G, 1e-13, 1e-300);
            }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(each_region_of_table1),
        cmocka_unit_test(boundaries_give_one),
        cmocka_unit_test(zero_at_ninety),
        cmocka_unit_test(shadowing_is_masking_swapped),
        cmocka_unit_test(printed_forms_agree_where_they_can),
        cmocka_unit_test(paper_equals_vector_dense),
        cmocka_unit_test(vector_form_matches_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
