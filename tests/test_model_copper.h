/* test_model_copper.h - the copper-like test material the MERL and EXR
 * tests share: every channel has its own rho_d and s, and G and B share
 * (n, k), so the bakers' shared-Fresnel path is exercised. */
#ifndef TSB_TEST_MODEL_COPPER_H
#define TSB_TEST_MODEL_COPPER_H

#include "tsb_test.h"
#include "tsbrdf.h"

#include <string.h>

static inline void make_model(tsb_model *m, unsigned effects, tsb_path path)
{
    tsb_material mat;
    memset(&mat, 0, sizeof mat);
    mat.c = 0.05;
    const double n[3] = { 0.238, 1.007, 1.007 }, k[3] = { 3.626, 2.582, 2.582 };
    const double rd[3] = { 0.011, 0.022, 0.033 }, s[3] = { 0.9, 0.5, 0.3 };
    for (int c = 0; c < 3; ++c) {
        mat.n[c] = n[c];
        mat.k[c] = k[c];
        mat.rho_d[c] = rd[c];
        mat.s[c] = s[c];
    }
    mat.effects = effects;
    assert_int_equal(tsb_model_init(m, &mat, path), TSB_OK);
}

#endif
