/* test_batch.c - the fast path of eq. (12) (fast.h) against the careful
 * path: tsb_eval_n and tsb_eval, which take the fast path where it holds,
 * give the careful path's values (tsb_eval_careful) to 1e-13 relative on
 * every pair (10^6 random pairs and the hard cases), the same horizon rule
 * and the same statuses; tsb_eval_n's status is the first non-OK status in
 * pair order. tsb_eval_soa gives tsb_eval_n's values bit for bit, and its
 * status, on every case. */
#include "tsb_test.h"

#include <tsbrdf.h>
#include "core.h"
#include "fast.h"
#include "sample.h"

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

static tsb_vec3 v3(double x, double y, double z)
{
    tsb_vec3 v = { x, y, z };
    return v;
}

/* The largest relative difference of a from b over 3 channels. */
static double rel3(const double *a, const double *b)
{
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        assert_false(isnan(a[c]));
        if (a[c] == b[c]) continue;
        double rel = fabs(a[c] - b[c]) / fmax(fabs(a[c]), fabs(b[c]));
        if (rel > worst) worst = rel;
    }
    return worst;
}

/* tsb_eval_soa on the n pairs, as nine arrays: the same bits in every
 * channel as tsb_eval_n's rb, and the same status st. */
static void same_as_soa(const tsb_model *m, size_t n, const tsb_vec3 *wi,
                        const tsb_vec3 *wo, const double *rb, tsb_status st)
{
    double *a = malloc(9 * n * sizeof *a);
    assert_non_null(a);
    const double *i3[3] = { a, a + n, a + 2 * n }, *o3[3] = { a + 3 * n, a + 4 * n, a + 5 * n };
    double *const r3[3] = { a + 6 * n, a + 7 * n, a + 8 * n };
    for (size_t j = 0; j < n; ++j) {
        a[j] = wi[j].x, a[n + j] = wi[j].y, a[2 * n + j] = wi[j].z;
        a[3 * n + j] = wo[j].x, a[4 * n + j] = wo[j].y, a[5 * n + j] = wo[j].z;
    }
    assert_int_equal(tsb_eval_soa(m, n, i3, o3, r3), st);
    for (size_t j = 0; j < n; ++j)
        for (int c = 0; c < 3; ++c)
            if (memcmp(&r3[c][j], &rb[3 * j + c], sizeof(double)) != 0) {
                print_error("pair %zu channel %d: tsb_eval_soa %.17g, tsb_eval_n %.17g\n", j, c,
                            r3[c][j], rb[3 * j + c]);
                fail();
            }
    free(a);
}

/* Evaluates n pairs the four ways (tsb_eval_soa as tsb_eval_n, bit for
 * bit) and compares with the careful path; returns the largest relative
 * difference. */
static double compare(const tsb_model *m, size_t n, const tsb_vec3 *wi,
                    const tsb_vec3 *wo)
{
    double *rb = malloc(3 * n * sizeof *rb);
    assert_non_null(rb);
    tsb_status st = tsb_eval_n(m, n, wi, wo, rb), first = TSB_OK;
    same_as_soa(m, n, wi, wo, rb, st);
    double worst = 0.0;
    size_t wj = 0;
    for (size_t j = 0; j < n; ++j) {
        double ref[3], r[3];
        tsb_status s0 = tsb_eval_careful(m, wi[j], wo[j], ref);
        tsb_status s1 = tsb_eval(m, wi[j], wo[j], r);
        assert_int_equal(s1, s0);
        if (s0 != TSB_OK && first == TSB_OK) first = s0;
        double e = fmax(rel3(r, ref), rel3(rb + 3 * j, ref));
        if (e > worst) { worst = e; wj = j; }
    }
    if (worst > 1e-13)
        print_error("pair %zu: (%.17g %.17g %.17g) (%.17g %.17g %.17g) rel %.3g\n", wj,
                    wi[wj].x, wi[wj].y, wi[wj].z, wo[wj].x, wo[wj].y, wo[wj].z, worst);
    assert_true(worst <= 1e-13);
    assert_int_equal(st, first);
    free(rb);
    return worst;
}

static void model_of(tsb_model *m, const char *preset, double c, unsigned effects)
{
    tsb_material mat;
    assert_int_equal(tsb_preset_material(tsb_preset_find(preset), &mat), TSB_OK);
    if (c >= 0.0) mat.c = c;
    mat.effects = effects;
    assert_int_equal(tsb_model_init(m, &mat, TSB_PATH_VECTOR), TSB_OK);
}

/* The k-th of the models every case runs through: each preset with its
 * own c, a sharp (c = 0.5) and a broad (c = 0.02) lobe, each effects
 * setting. 0 past the last. */
#define N_C 3
static int model_at(size_t k, tsb_model *m)
{
    const double cs[N_C] = { -1.0, 0.5, 0.02 };
    size_t e = k % (TSB_EFFECTS_ALL + 1), ci = k / (TSB_EFFECTS_ALL + 1) % N_C;
    size_t p = k / (TSB_EFFECTS_ALL + 1) / N_C;
    if (p >= tsb_preset_count()) return 0;
    model_of(m, tsb_preset_at(p)->name, cs[ci], (unsigned)e);
    return 1;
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
    printf("10^6 random pairs: worst %.3g\n", compare(&m, big, wi, wo));
    /* unit vectors, which tsb_eval and the batch's blocks of unit vectors
     * normalize by a Newton step: lengths inside the edge of that (|l^2 -
     * 1| < 1e-8, so that every block takes the step), then about the edge
     * (so that every block has some outside, and takes square roots) */
    const double edges[2][4] = { { 1.0, 1.0 + 0.99e-8, 1.0 - 0.99e-8, 1.0 + 5e-9 },
                                 { 1.0, 1.0 + 0.99e-8, 1.0 - 1.01e-8, 1.0 + 5e-9 } };
    for (int pass = 0; pass < 2; ++pass) {
        const double *edge = edges[pass];
        for (size_t j = 0; j < big; ++j) {
            double li = sqrt(wi[j].x * wi[j].x + wi[j].y * wi[j].y + wi[j].z * wi[j].z);
            double lo = sqrt(wo[j].x * wo[j].x + wo[j].y * wo[j].y + wo[j].z * wo[j].z);
            double a = sqrt(edge[j % 4]) / li, b = sqrt(edge[(j / 4) % 4]) / lo;
            wi[j].x *= a; wi[j].y *= a; wi[j].z *= a;
            wo[j].x *= b; wo[j].y *= b; wo[j].z *= b;
        }
        printf("10^6 %s-length pairs: worst %.3g\n", pass ? "edge" : "near-unit",
               compare(&m, big, wi, wo));
    }
    /* runs of blocks of unit vectors between blocks of long ones (tsb_eval_n
     * starts a block as the one before it went): every change of way */
    for (size_t j = 0; j < big; ++j) {
        double li = sqrt(wi[j].x * wi[j].x + wi[j].y * wi[j].y + wi[j].z * wi[j].z);
        double lo = sqrt(wo[j].x * wo[j].x + wo[j].y * wo[j].y + wo[j].z * wo[j].z);
        double a = (j / 128) % 3 == 1 ? 1.5 / li : 1.0 / li, b = 1.0 / lo;
        wi[j].x *= a; wi[j].y *= a; wi[j].z *= a;
        wo[j].x *= b; wo[j].y *= b; wo[j].z *= b;
    }
    printf("10^6 pairs, unit and long in runs of blocks: worst %.3g\n",
           compare(&m, big, wi, wo));
    /* every preset, a sharp and a broad lobe, every effects setting */
    double worst = 0.0;
    for (size_t k = 0; model_at(k, &m); ++k)
        worst = fmax(worst, compare(&m, small, wi + k * 1000, wo));
    printf("every preset, lobe and effects: worst %.3g\n", worst);
    free(wi);
    free(wo);
}

/* The fast path's parts against libm and the careful path: alpha within
 * 3e-16 relative of atan2 (2 ulp; fdlibm's polynomial is within 1 ulp,
 * the reduction adds one), on 10^6 random arguments over 16 decades of
 * y / x; exp(-t) within 3.4e-16 (3 ulp) of libm's on 10^6 random t in
 * [0, 708], denser near 0, and at the ends; log1p(x) within 6.7e-16 (6
 * ulp; 4 seen) on 10^6 random x in (-1, 0] over 17 decades and at the ends; and F
 * within its own bound of
 * fresnel.c, a bound of at most 4e-15, on a grid of cos psi' for metals,
 * dielectrics and the ends of the index range, away from the critical
 * angle (where tsb_fast_fresnel's bound grows, and the fresnel_edges case
 * holds the whole value). */
static void fast_parts(void **state)
{
    (void)state;
    tsb_rng r = { 3 };
    double worst = 0.0;
    for (int j = 0; j < 1000000; ++j) {
        double x = tsb_rng_unit(&r) + 1e-300, y = tsb_rng_unit(&r);
        y *= pow(10.0, -16.0 * tsb_rng_unit(&r));
        if (j % 2) { double t = x; x = y + 1e-300; y = t; }
        double a = atan2(y, x), b = tsb_fast_alpha(y, x);
        double e = a == b ? 0.0 : fabs(a - b) / a;
        if (e > worst) worst = e;
    }
    printf("tsb_fast_alpha vs atan2: worst %.3g\n", worst);
    assert_true(worst <= 3e-16);
    worst = 0.0;
    const double ln2 = 0.69314718055994531, ends[] = { 0.0, 1e-300, 0.5 * ln2, ln2, 600.0, 708.0 };
    for (int j = 0; j < 1000000 + 6; ++j) {
        double u = tsb_rng_unit(&r);
        double t = j < 6 ? ends[j] : 708.0 * u * u;
        double a = exp(-t), b = tsb_fast_exp(t);
        double e = a == b ? 0.0 : fabs(a - b) / a;
        if (e > worst) worst = e;
    }
    printf("tsb_fast_exp vs exp: worst %.3g\n", worst);
    assert_true(worst <= 3.4e-16);
    worst = 0.0;
    const double lends[] = { 0.0, -1e-300, -1e-17, -0x1p-53, -0.5, -(1.0 - 0x1p-53) };
    for (int j = 0; j < 1000000 + 6; ++j) {
        double u = tsb_rng_unit(&r);
        double x = j < 6 ? lends[j] : -u * pow(10.0, -17.0 * tsb_rng_unit(&r));
        if (j % 3 == 0 && j >= 6) x = -u; /* the whole range, near -1 too */
        double a = log1p(x), b = tsb_fast_log1p(x);
        double e = a == b ? 0.0 : fabs(a - b) / fabs(a);
        if (e > worst) worst = e;
    }
    printf("tsb_fast_log1p vs log1p: worst %.3g\n", worst);
    assert_true(worst <= 6.7e-16);
    /* the one-pair sampler's log(1 + x) less 1 + x's rounding */
    worst = 0.0;
    r.s = 29;
    for (int j = 0; j < 1000000 + 6; ++j) {
        double u = tsb_rng_unit(&r);
        double x = j < 6 ? lends[j] : -u * pow(10.0, -17.0 * tsb_rng_unit(&r));
        if (j % 3 == 0 && j >= 6) x = -u;
        double a = log1p(x), b = sample_log1p(x);
        double e = a == b ? 0.0 : fabs(a - b) / fabs(a);
        if (e > worst) worst = e;
    }
    printf("sample_log1p vs log1p: worst %.3g\n", worst);
    assert_true(worst <= 4.5e-16);
    const double nk[][2] = { { 0.769, 6.078 }, { 0.156, 3.602 }, { 1.7455, 0.0 },
                             { 1.5, 0.0 }, { 1.0 + 1e-9, 0.0 }, { 1.0, 1e-6 },
                             { 1e6, 1e6 }, { 1e-6, 1e6 }, { 3.0, 0.01 } };
    worst = 0.0;
    for (size_t i = 0; i < sizeof nk / sizeof nk[0]; ++i)
        for (int j = 0; j <= 20000; ++j) {
            double c = 0.05 + 0.95 * j / 20000.0, err;
            double a = tsb_fresnel(c, nk[i][0], nk[i][1]);
            double b = tsb_fast_fresnel(c, nk[i][0], nk[i][1], &err);
            double e = a == b ? 0.0 : fabs(a - b) / a;
            assert_true(err <= 4e-15);
            if (e > err) print_error("n %g k %g c %.17g: %.3g over its bound %.3g\n",
                                     nk[i][0], nk[i][1], c, e, err);
            assert_true(e <= err);
            if (e / err > worst) worst = e / err;
        }
    printf("tsb_fast_fresnel vs tsb_fresnel: worst %.3g of its bound\n", worst);
}

/* The model's tables of F (fresnel_table.c): every preset's channels have
 * one; each table stays within its bound of tsb_fresnel on 2 10^5 points
 * of its range (the ends of every piece among them) for the indices of
 * fresnel_edges and 200 random ones; an index whose F has a branch point
 * on the range (a dielectric with n < 1) has none; and a model whose
 * index was changed after tsb_model_init does not take its old table. */
static void fresnel_tables(void **state)
{
    (void)state;
    for (size_t p = 0; p < tsb_preset_count(); ++p) {
        tsb_model m;
        model_of(&m, tsb_preset_at(p)->name, -1.0, TSB_EFFECTS_ALL);
        for (int c = 0; c < TSB_CHANNELS; ++c) {
            const tsb_fresnel_table *t = &m.fresnel[m.fresnel_src[c]];
            assert_true(t->err > 0.0 && t->err <= 1e-14);
            assert_true(t->n == m.mat.n[c] && t->k == m.mat.k[c]);
        }
    }
    double nk[220][2] = {
        { 0.769, 6.078 }, { 0.156, 3.602 }, { 1.7455, 0.0 }, { 1.5, 0.0 },
        { 1.0 + 1e-9, 0.0 }, { 1.0, 1e-6 }, { 1e6, 1e6 }, { 1e-6, 1e6 },
        { 3.0, 0.01 }, { 1e6, 0.0 }, { 0.5, 0.0 }, { 0.5, 1e-8 },
        { 1e-3, 0.0 }, { 2.0, 1e-60 }, { 1.0 - 1e-9, 0.0 },
    };
    size_t count = 15, fitted = 0;
    tsb_rng r = { 17 };
    while (count < sizeof nk / sizeof nk[0]) { /* n in [1e-3, 1e6], k 0 or in [1e-4, 1e6] */
        nk[count][0] = fmin(1e6, 1e-3 * pow(1e9, tsb_rng_unit(&r)));
        nk[count][1] = tsb_rng_unit(&r) < 0.2 ? 0.0 : fmin(1e6, 1e-4 * pow(1e10, tsb_rng_unit(&r)));
        ++count;
    }
    double worst = 0.0;
    for (size_t i = 0; i < count; ++i) {
        tsb_fresnel_table t;
        int ok = tsb_fresnel_table_fit(nk[i][0], nk[i][1], &t);
        assert_int_equal(ok, t.err > 0.0);
        if (!ok) continue;
        ++fitted;
        for (int j = 0; j < 200000; ++j) {
            double c = j < TSB_FRESNEL_PIECES ? t.piece[j][0] - 0.5 / t.piece[j][1]
                                              : TSB_FRESNEL_LO + (1.0 - TSB_FRESNEL_LO) * tsb_rng_unit(&r);
            if (j == TSB_FRESNEL_PIECES) c = 1.0;
            if (!(c >= TSB_FRESNEL_LO)) continue; /* a piece below the range */
            double a = tsb_fresnel(c, nk[i][0], nk[i][1]), b = tsb_fast_fresnel_table(&t, c);
            double e = a == b ? 0.0 : fabs(a - b) / a;
            if (e > t.err) print_error("n %g k %g c %.17g: %.3g over its bound %.3g\n",
                                       nk[i][0], nk[i][1], c, e, t.err);
            assert_true(e <= t.err);
            if (e / t.err > worst) worst = e / t.err;
        }
    }
    printf("Fresnel tables of %zu of %zu indices: worst %.3g of the bound\n", fitted, count,
           worst);
    assert_true(fitted >= count / 2);
    tsb_fresnel_table t;
    assert_int_equal(tsb_fresnel_table_fit(0.5, 0.0, &t), 0);  /* critical at 60 deg */
    assert_int_equal(tsb_fresnel_table_fit(0.9, 0.0, &t), 0);
    assert_int_equal(tsb_fresnel_table_fit(1.0, 0.0, &t), 0);  /* F = 0 */
    /* a changed index: tsb_eval by the formula, not the old table */
    tsb_model m, changed;
    model_of(&m, "gold", -1.0, TSB_EFFECTS_ALL);
    changed = m;
    for (int c = 0; c < TSB_CHANNELS; ++c) changed.mat.n[c] *= 1.5;
    tsb_vec3 wi = { 0.3, 0.1, 0.9 }, wo = { -0.4, 0.2, 0.85 };
    double a[3], b[3];
    assert_int_equal(tsb_eval(&changed, wi, wo, a), TSB_OK);
    assert_int_equal(tsb_eval_careful(&changed, wi, wo, b), TSB_OK);
    assert_true(rel3(a, b) <= 1e-13);
}

/* Indices where the fast Fresnel form could lose digits (n near 1 with
 * k small, where a ~ cos psi'; a dielectric's critical angle, where
 * P = 0; n < 1; the ends of the range), on random pairs and on pairs whose
 * facet angle sweeps through the critical angle of n = 0.5 (60 deg from
 * the facet normal, cos psi' = 0.5). */
static void fresnel_edges(void **state)
{
    (void)state;
    const double nk[][2] = {
        { 1.0 + 1e-9, 0.0 }, { 1.0 - 1e-9, 0.0 }, { 1.0, 1e-6 }, { 0.5, 0.0 },
        { 0.5, 1e-8 }, { 1e-3, 0.0 }, { 1e-60, 0.0 }, { 2.0, 1e-60 },
        { 1e6, 1e6 }, { 1e6, 0.0 }, { 1e-6, 1e6 }, { 1.5, 0.0 },
    };
    const size_t n = 20000, sweep = 2001;
    tsb_vec3 *wi = malloc((n + sweep) * sizeof *wi), *wo = malloc((n + sweep) * sizeof *wo);
    assert_non_null(wi);
    assert_non_null(wo);
    tsb_rng r = { 5 };
    for (size_t j = 0; j < n; ++j) {
        wi[j] = rand_dir(&r, 1);
        wo[j] = rand_dir(&r, 1);
    }
    for (size_t j = 0; j < sweep; ++j) { /* psi' from 45 to 75 deg, in plane */
        double half = (45.0 + 30.0 * (double)j / (sweep - 1)) * M_PI / 180.0;
        wi[n + j] = v3(-sin(half), 0.0, cos(half));
        wo[n + j] = v3(sin(half), 0.0, cos(half));
    }
    for (size_t i = 0; i < sizeof nk / sizeof nk[0]; ++i) {
        tsb_material mat;
        assert_int_equal(tsb_preset_material(tsb_preset_find("paper-al"), &mat), TSB_OK);
        for (int c = 0; c < 3; ++c) {
            mat.n[c] = nk[i][0];
            mat.k[c] = nk[i][1];
        }
        mat.rho_d[0] = mat.rho_d[1] = mat.rho_d[2] = 0.0; /* the specular term alone */
        for (unsigned e = 0; e <= TSB_EFFECTS_ALL; ++e) {
            tsb_model m;
            mat.effects = e;
            assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_VECTOR), TSB_OK);
            compare(&m, n + sweep, wi, wo);
        }
    }
    free(wi);
    free(wo);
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
    tsb_model m;
    for (size_t k = 0; model_at(k, &m); ++k) {
        compare(&m, n, wi, wo);
        for (size_t j = 0; j < n; ++j) compare(&m, 1, wi + j, wo + j);
    }
    /* the overflow case: DBL_MAX and TSB_ERR_OVERFLOW, as tsb_eval */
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
    /* tsb_eval_soa: any of its nine arrays NULL */
    {
        const double x = 0.6, y = 0.0, z = 0.8;
        const double *i3[3] = { &x, &y, &z }, *o3[3] = { &x, &y, &z };
        double r[3];
        double *r3[3] = { r, r + 1, r + 2 };
        assert_int_equal(tsb_eval_soa(&m, 0, NULL, NULL, NULL), TSB_OK);
        assert_int_equal(tsb_eval_soa(NULL, 1, i3, o3, r3), TSB_ERR_NULL);
        assert_int_equal(tsb_eval_soa(&m, 1, NULL, o3, r3), TSB_ERR_NULL);
        assert_int_equal(tsb_eval_soa(&m, 1, i3, NULL, r3), TSB_ERR_NULL);
        assert_int_equal(tsb_eval_soa(&m, 1, i3, o3, NULL), TSB_ERR_NULL);
        for (int k = 0; k < 9; ++k) {
            const double *i4[3] = { &x, &y, &z }, *o4[3] = { &x, &y, &z };
            double *r4[3] = { r, r + 1, r + 2 };
            if (k < 3) i4[k] = NULL;
            else if (k < 6) o4[k - 3] = NULL;
            else r4[k - 6] = NULL;
            assert_int_equal(tsb_eval_soa(&m, 1, i4, o4, r4), TSB_ERR_NULL);
        }
        assert_int_equal(tsb_eval_soa(&m, 1, i3, o3, r3), TSB_OK);
        tsb_vec3 v = { x, y, z };
        double e[3], f[3];
        /* tsb_eval_n's bits; tsb_eval's value (its F from the model's
         * table, the batch's by the formula) */
        assert_int_equal(tsb_eval_n(&m, 1, &v, &v, e), TSB_OK);
        assert_true(r[0] == e[0] && r[1] == e[1] && r[2] == e[2]);
        assert_int_equal(tsb_eval(&m, v, v, f), TSB_OK);
        for (int c = 0; c < 3; ++c) assert_true(fabs(r[c] - f[c]) <= 1e-13 * f[c]);
    }
    /* the paper path goes pair by pair through tsb_eval */
    tsb_material mat = m.mat;
    assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_PAPER), TSB_OK);
    compare(&m, n, wi, wo);
}

/* tsb_sample_dir's rho, from the density's own geometry where the fast
 * path holds, is the careful path's value at (w_i, w_o) to 1e-13 too,
 * with the same status, for every preset, a sharp and a broad lobe, every
 * effects setting, at random w_i and u (grazing w_i among them). */
static void sample_rho(void **state)
{
    (void)state;
    tsb_rng r = { 77 };
    double worst = 0.0;
    tsb_model m;
    for (size_t k = 0; model_at(k, &m); ++k)
        for (int j = 0; j < 4000; ++j) {
            tsb_vec3 wi = rand_dir(&r, 1), wo;
            if (j % 8 == 0) wi.z *= 1e-4; /* near grazing */
            double pdf, rho[3], ref[3];
            double u1 = tsb_rng_unit(&r), u2 = tsb_rng_unit(&r), u3 = tsb_rng_unit(&r);
            tsb_status st = tsb_sample_dir(&m, wi, u1, u2, u3, &wo, &pdf, rho);
            if (wo.z < 0.0) {
                assert_int_equal(st, TSB_OK);
                assert_true(rho[0] == 0.0 && rho[1] == 0.0 && rho[2] == 0.0);
                continue;
            }
            assert_int_equal(st, tsb_eval_careful(&m, wi, wo, ref));
            double e3 = rel3(rho, ref);
            if (e3 > 1e-13)
                print_error("model %zu (c %g effects %u): w_i (%.17g %.17g %.17g) w_o "
                            "(%.17g %.17g %.17g): %.17g vs %.17g\n",
                            k, m.mat.c, m.mat.effects, wi.x, wi.y, wi.z, wo.x, wo.y, wo.z,
                            rho[0], ref[0]);
            if (e3 > worst) worst = e3;
        }
    printf("tsb_sample_dir rho vs the careful path: worst %.3g\n", worst);
    assert_true(worst <= 1e-13);
}

/* tsb_sample_dir_n against tsb_sample_dir sample by sample, for every
 * preset, a sharp and a broad lobe and every effects setting: the same
 * status (the first non-OK in order, and each error sample's zeros); w_o
 * unit and tsb_sample_dir's w_o but for its last bits (within 1e-14 + 1e-15
 * / (1 - u2): the inverse CDF steepens as u2 -> 1); pdf tsb_pdf's at the
 * returned w_o and rho tsb_eval's there, to 1e-13; rho 0 below the
 * horizon. The w_i are random (unit, of other lengths, grazing), with
 * some below the horizon, zero or NaN, and some u outside [0, 1]. */
static void sample_n(void **state)
{
    (void)state;
    enum { N = 3000 };
    static tsb_vec3 wi[N], wo[N];
    static double u[3 * N], pdf[N], rho[3 * N];
    tsb_rng r = { 91 };
    for (int j = 0; j < N; ++j) {
        wi[j] = rand_dir(&r, j % 50 != 0);            /* some below */
        if (j % 7 == 0) {                              /* unit */
            double l = sqrt(wi[j].x * wi[j].x + wi[j].y * wi[j].y + wi[j].z * wi[j].z);
            wi[j] = v3(wi[j].x / l, wi[j].y / l, wi[j].z / l);
        }
        if (j % 9 == 0) wi[j].z *= 1e-4;               /* near grazing */
        for (int k = 0; k < 3; ++k) u[3 * j + k] = tsb_rng_unit(&r);
        if (j % 11 == 0) u[3 * j + 1] = 1.0 - 1e-9 * tsb_rng_unit(&r); /* steep */
    }
    wi[5] = v3(0, 0, 0);
    wi[6] = v3(NAN, 0, 1);
    u[3 * 8] = -0.1;
    u[3 * 9 + 1] = NAN;
    u[3 * 10 + 2] = 1.0;
    u[3 * 12] = 1.5;
    double worst_w = 0.0, worst_p = 0.0, worst_r = 0.0;
    tsb_model m;
    for (size_t k = 0; model_at(k, &m); ++k) {
        tsb_status st = tsb_sample_dir_n(&m, N, wi, u, wo, pdf, rho), first = TSB_OK;
        for (int j = 0; j < N; ++j) {
            tsb_vec3 o;
            double p, rr[3];
            tsb_status s1 = tsb_sample_dir(&m, wi[j], u[3 * j], u[3 * j + 1], u[3 * j + 2],
                                           &o, &p, rr);
            if (s1 != TSB_OK && first == TSB_OK) first = s1;
            if (s1 != TSB_OK && s1 != TSB_ERR_OVERFLOW && s1 != TSB_ERR_DIVERGENT) {
                assert_true(wo[j].x == 0.0 && wo[j].y == 0.0 && wo[j].z == 0.0);
                assert_true(pdf[j] == 0.0 && rho[3 * j] == 0.0);
                continue;
            }
            double dw = fmax(fabs(wo[j].x - o.x), fmax(fabs(wo[j].y - o.y), fabs(wo[j].z - o.z)));
            double steep = 1e-14 + 1e-15 / (1.0 - fmin(u[3 * j + 1], 1.0 - 0x1p-53));
            if (dw > steep)
                print_error("model %zu sample %d: w_o off by %.3g (allowed %.3g)\n", k, j, dw, steep);
            assert_true(dw <= steep);
            worst_w = fmax(worst_w, dw / steep);
            assert_close(wo[j].x * wo[j].x + wo[j].y * wo[j].y + wo[j].z * wo[j].z, 1.0, 1e-14, 0);
            double pp, re[3];
            assert_int_equal(tsb_pdf(&m, wi[j], wo[j], &pp), TSB_OK);
            double ep = fabs(pdf[j] - pp) / pp;
            worst_p = fmax(worst_p, ep);
            if (ep > 1e-13)
                print_error("model %zu (c %g effects %u) sample %d: w_i (%.17g %.17g %.17g) "
                            "u (%.17g %.17g %.17g) w_o (%.17g %.17g %.17g): pdf %.17g vs %.17g\n",
                            k, m.mat.c, m.mat.effects, j, wi[j].x, wi[j].y, wi[j].z, u[3 * j],
                            u[3 * j + 1], u[3 * j + 2], wo[j].x, wo[j].y, wo[j].z, pdf[j], pp);
            assert_true(ep <= 1e-13);
            tsb_status s2 = tsb_eval(&m, wi[j], wo[j], re);
            assert_true(s2 == TSB_OK || s2 == s1);
            if (wo[j].z < 0.0) assert_true(rho[3 * j] == 0.0 && rho[3 * j + 2] == 0.0);
            double er = rel3(rho + 3 * j, re);
            worst_r = fmax(worst_r, er);
            assert_true(er <= 1e-13);
        }
        assert_int_equal(st, first);
    }
    printf("tsb_sample_dir_n: w_o %.3g of its allowance; pdf vs tsb_pdf %.3g; "
           "rho vs tsb_eval %.3g\n", worst_w, worst_p, worst_r);
    assert_int_equal(tsb_sample_dir_n(&m, 0, NULL, NULL, NULL, NULL, NULL), TSB_OK);
    assert_int_equal(tsb_sample_dir_n(NULL, 1, wi, u, wo, pdf, rho), TSB_ERR_NULL);
    assert_int_equal(tsb_sample_dir_n(&m, 1, wi, NULL, wo, pdf, rho), TSB_ERR_NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_pairs),
        cmocka_unit_test(hard_cases),
        cmocka_unit_test(fast_parts),
        cmocka_unit_test(fresnel_edges),
        cmocka_unit_test(fresnel_tables),
        cmocka_unit_test(sample_rho),
        cmocka_unit_test(sample_n),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
