/* test_merl.c - MERL .binary tables (merl.c): the sample points, the bake
 * against the model's own evaluator, the file bytes, the reader's checks,
 * cancellation, and MERL's lookup (formats/merl-binary.md). */
#include "tsb_test.h"
#include "test_model_copper.h"

#include "tsbrdf.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define CELLS TSB_MERL_CELLS
#define PI 3.14159265358979323846264338327950288
#define DEG (PI / 180.0)

static const double scale[3] = { TSB_MERL_SCALE_R, TSB_MERL_SCALE_G,
                                  TSB_MERL_SCALE_B };

/* make_model(): the shared copper-like material (test_model_copper.h). */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double *new_table(void)
{
    double *t = malloc(sizeof *t * TSB_MERL_VALUES);
    assert_non_null(t);
    return t;
}

static size_t index_of(int i, int j, int k)
{
    return (size_t)k + 180u * ((size_t)j + 90u * (size_t)i);
}

/* Where a direction pair lands through MERL's reader: vectors -> paper
 * angles -> radians -> std_coords_to_half_diff_coords -> the bins. The
 * paper frame puts w_i at azimuth 180 degrees. */
static void land(tsb_vec3 w_in, tsb_vec3 w_out, int *i, int *j, int *k)
{
    double psi, th, ph, t_h, p_h, t_d, p_d;
    assert_int_equal(tsb_angles_from_vectors(w_in, w_out, &psi, &th, &ph), TSB_OK);
    tsb_merl_half_diff(psi * DEG, PI, th * DEG, ph * DEG, &t_h, &p_h, &t_d, &p_d);
    tsb_merl_bins(t_h, t_d, p_d, i, j, k);
}

/* ---------------------------------------------------------------- dirs */

static void test_sample_dirs_range(void **state)
{
    (void)state;
    tsb_vec3 a, b;
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &a, &b), TSB_OK);
    assert_int_equal(tsb_merl_sample_dirs(89, 89, 179, TSB_SAMPLE_EDGE, 1, 0, 0, 0, &a, &b), TSB_OK);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 0, 0, 0, 0, &a, &b), TSB_OK);
    assert_int_equal(tsb_merl_sample_dirs(-1, 0, 0, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(90, 0, 0, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 90, 0, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 180, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, (tsb_sample)2, 1, 0, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 17, 0, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, -1, 0, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 2, 2, 0, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 2, 0, -1, 0, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 2, 0, 0, 2, &a, &b), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, NULL, &b), TSB_ERR_NULL);
    assert_int_equal(tsb_merl_sample_dirs(0, 0, 0, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &a, NULL), TSB_ERR_NULL);
}

/* The directions are the documented inverse mapping: unit vectors,
 * half vector (sin th_h, 0, cos th_h), angle(w_in, h) = theta_d, mirror
 * w_out = 2 (h . w_in) h - w_in, and phi_d the azimuth of w_in about h. */
static void test_sample_dirs_geometry(void **state)
{
    (void)state;
    const int bins[][3] = { { 10, 20, 30 }, { 0, 0, 0 }, { 89, 89, 179 },
                            { 45, 60, 90 }, { 3, 88, 150 } };
    for (size_t t = 0; t < sizeof bins / sizeof bins[0]; ++t) {
        int i = bins[t][0], j = bins[t][1], k = bins[t][2];
        for (int s = 0; s < 2; ++s) {
            tsb_vec3 wi, wo;
            assert_int_equal(tsb_merl_sample_dirs(i, j, k, (tsb_sample)s, 1, 0, 0, 0, &wi, &wo), TSB_OK);
            double off = s == TSB_SAMPLE_EDGE ? 0.0 : 0.5;
            double th = (i + off) / 90.0, td = (j + off) * DEG, pd = (k + off) * DEG;
            th = th * th * 90.0 * DEG;
            double h[3] = { sin(th), 0.0, cos(th) };
            assert_close(wi.x * wi.x + wi.y * wi.y + wi.z * wi.z, 1.0, 4 * DBL_EPSILON, 0);
            assert_close(wo.x * wo.x + wo.y * wo.y + wo.z * wo.z, 1.0, 4 * DBL_EPSILON, 0);
            double hd = h[0] * wi.x + h[2] * wi.z;
            assert_close(hd, cos(td), 0, 4 * DBL_EPSILON);
            assert_close(wo.x, 2 * hd * h[0] - wi.x, 0, 8 * DBL_EPSILON);
            assert_close(wo.y, -wi.y, 0, 0);
            assert_close(wo.z, 2 * hd * h[2] - wi.z, 0, 8 * DBL_EPSILON);
            /* d = R_y(-th_h) w_in = (sin td cos pd, sin td sin pd, cos td) */
            double dx = cos(th) * wi.x - sin(th) * wi.z;
            assert_close(dx, sin(td) * cos(pd), 0, 8 * DBL_EPSILON);
            assert_close(wi.y, sin(td) * sin(pd), 0, 8 * DBL_EPSILON);
        }
    }
}

/* Every bin's centre, through MERL's reader, lands in its own bin. */
static void test_centre_lands_in_own_bin(void **state)
{
    (void)state;
    long own = 0;
    for (int i = 0; i < 90; ++i)
        for (int j = 0; j < 90; ++j)
            for (int k = 0; k < 180; ++k) {
                tsb_vec3 wi, wo;
                tsb_merl_sample_dirs(i, j, k, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &wi, &wo);
                int a, b, c;
                land(wi, wo, &a, &b, &c);
                if (a == i && b == j && c == k) ++own;
            }
    assert_int_equal(own, CELLS);
}

/* Exact lower edges sit on the readers' bin boundaries, so rounding decides
 * on which side a reader puts them.
 *  - Computed in radians the way a numpy writer does, (i/90)^2 pi/2,
 *    j/90 pi/2, k/180 pi, and floored by the reader's own operations,
 *    12 of 90 theta_h edges, 7 theta_d and 16 phi_d fall in the bin below
 *    (the counts of the design note).
 *  - Our edge angles in degrees, converted with pi/180: 13, 5 and 11.
 *  - Through whole direction vectors and MERL's half/difference transform
 *    (what a renderer sees), almost every bin loses some of its edge cells
 *    to the bin below: each i >= 1, j >= 1, k >= 1 does here (89, 89, 179)
 *    and no coordinate moves further, except phi_d where it is undefined
 *    (theta_h = 0 or theta_d = 0). */
static void test_edge_lands_below(void **state)
{
    (void)state;
    int ni = 0, nj = 0, nk = 0, a, b, c;
    for (int i = 0; i < 90; ++i) {
        double r = (double)i / 90;
        tsb_merl_bins(r * r * (PI / 2), 0.0, 0.0, &a, &b, &c);
        ni += a == i - 1;
        assert_true(a == i || a == i - 1);
    }
    for (int j = 0; j < 90; ++j) {
        tsb_merl_bins(0.0, (double)j / 90 * (PI / 2), 0.0, &a, &b, &c);
        nj += b == j - 1;
        assert_true(b == j || b == j - 1);
    }
    for (int k = 0; k < 180; ++k) {
        tsb_merl_bins(0.0, 0.0, (double)k / 180 * PI, &a, &b, &c);
        nk += c == k - 1;
        assert_true(c == k || c == k - 1);
    }
    assert_int_equal(ni, 12);
    assert_int_equal(nj, 7);
    assert_int_equal(nk, 16);

    ni = nj = nk = 0;
    for (int i = 0; i < 90; ++i) {
        double r = (double)i / 90;
        tsb_merl_bins(r * r * 90.0 * DEG, 0.0, 0.0, &a, &b, &c);
        ni += a == i - 1;
    }
    for (int j = 0; j < 90; ++j) {
        tsb_merl_bins(0.0, j * DEG, 0.0, &a, &b, &c);
        nj += b == j - 1;
    }
    for (int k = 0; k < 180; ++k) {
        tsb_merl_bins(0.0, 0.0, k * DEG, &a, &b, &c);
        nk += c == k - 1;
    }
    assert_int_equal(ni, 13);
    assert_int_equal(nj, 5);
    assert_int_equal(nk, 11);

    static char below_i[90], below_j[90], below_k[180];
    memset(below_i, 0, sizeof below_i);
    memset(below_j, 0, sizeof below_j);
    memset(below_k, 0, sizeof below_k);
    for (int i = 0; i < 90; ++i)
        for (int j = 0; j < 90; ++j)
            for (int k = 0; k < 180; ++k) {
                tsb_vec3 wi, wo;
                tsb_merl_sample_dirs(i, j, k, TSB_SAMPLE_EDGE, 1, 0, 0, 0, &wi, &wo);
                land(wi, wo, &a, &b, &c);
                assert_true(a == i || a == i - 1);
                assert_true(b == j || b == j - 1);
                if (i > 0 && j > 0)
                    assert_true(c == k || c == k - 1 || (k == 0 && c == 179));
                below_i[i] |= a == i - 1;
                below_j[j] |= b == j - 1;
                below_k[k] |= i > 0 && j > 0 && c == k - 1;
            }
    ni = nj = nk = 0;
    for (int t = 0; t < 90; ++t) ni += below_i[t], nj += below_j[t];
    for (int t = 0; t < 180; ++t) nk += below_k[t];
    print_message("edge samples through MERL's transform: %d theta_h, %d theta_d, "
                  "%d phi_d bins lose cells to the bin below\n", ni, nj, nk);
    assert_true(ni >= 80 && nj >= 80 && nk >= 160);
}

/* ---------------------------------------------------------------- bake */

/* rho of the model at the directions of a sample point; 0 where the model
 * has no finite value (masking off, grazing), as the bake stores. */
static void eval_point(const tsb_model *m, int i, int j, int k, tsb_sample s,
                       int n, int a, int b, int c, double rho[3])
{
    tsb_vec3 wi, wo;
    assert_int_equal(tsb_merl_sample_dirs(i, j, k, s, n, a, b, c, &wi, &wo), TSB_OK);
    tsb_status st = tsb_eval(m, wi, wo, rho);
    assert_true(st == TSB_OK || st == TSB_ERR_DIVERGENT);
}

/* Largest relative difference between the table and tsb_eval over all
 * bins (or every 7th when sparse), checking finiteness and sign on the
 * way. */
static double compare_with_eval(const tsb_model *m, const double *t,
                                tsb_sample s, int stride)
{
    double worst = 0.0;
    for (size_t idx = 0; idx < CELLS; idx += (size_t)stride) {
        int k = (int)(idx % 180), j = (int)(idx / 180 % 90), i = (int)(idx / 16200);
        double rho[3];
        eval_point(m, i, j, k, s, 1, 0, 0, 0, rho);
        for (int ch = 0; ch < 3; ++ch) {
            double v = t[idx + (size_t)ch * CELLS];
            assert_true(isfinite(v) && v >= 0.0);
            double want = rho[ch] / scale[ch];
            double m_ = fmax(fabs(v), fabs(want));
            double rel = m_ > 0 ? fabs(v - want) / m_ : 0.0;
            if (rel > worst) worst = rel;
        }
    }
    return worst;
}

/* Bakes the model with the given sampling and checks the table against
 * tsb_eval at every stride-th bin to 1e-13 (the worst seen is ~8e-15).
 * The point rule for every bin (TSB_HORIZON_POINTS): what the default
 * does at bins that straddle the horizon is tested below. */
static void check_bake(double *t, unsigned effects, tsb_path path,
                       tsb_sample sample, int stride)
{
    tsb_model m;
    make_model(&m, effects, path);
    tsb_bake_options o = { sample, 1, 2, NULL, NULL, TSB_HORIZON_POINTS };
    assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_OK);
    double worst = compare_with_eval(&m, t, sample, stride);
    if (!(worst <= 1e-13)) {
        print_error("effects %u, path %d, sample %d: worst relative difference %.3g\n",
                    effects, (int)path, (int)sample, worst);
        fail();
    }
}

static void test_bake_matches_eval_all_effects(void **state)
{
    (void)state;
    double *t = new_table();
    for (unsigned e = 0; e <= TSB_EFFECTS_ALL; ++e)
        check_bake(t, e, TSB_PATH_VECTOR, TSB_SAMPLE_CENTRE, 1);
    free(t);
}

static void test_bake_edge_matches_eval(void **state)
{
    (void)state;
    double *t = new_table();
    check_bake(t, TSB_EFFECTS_ALL, TSB_PATH_VECTOR, TSB_SAMPLE_EDGE, 1);
    /* Edge bin (0, j, k) has theta_h = 0: the specular direction. */
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double rho[3];
    eval_point(&m, 0, 10, 20, TSB_SAMPLE_EDGE, 1, 0, 0, 0, rho);
    assert_close(t[index_of(0, 10, 20)], rho[0] / scale[0], 1e-15, 0);
    free(t);
}

/* The paper path's q needs eq. (14) angles per pair; the bake then goes
 * through tsb_eval itself (every 7th bin checked: it is slow). */
static void test_bake_paper_path(void **state)
{
    (void)state;
    double *t = new_table();
    check_bake(t, TSB_EFFECTS_ALL, TSB_PATH_PAPER, TSB_SAMPLE_CENTRE, 7);
    check_bake(t, TSB_EFFECT_FRESNEL, TSB_PATH_PAPER, TSB_SAMPLE_CENTRE, 7);
    free(t);
}

/* Under the point rule, bins whose sample is below the horizon (cos psi
 * <= 0 or cos th < 0) are exactly 0 in every channel, whatever the
 * effects. (The default fills those that straddle the horizon: below.) */
static void test_below_horizon_zero(void **state)
{
    (void)state;
    double *t = new_table();
    const unsigned effects[] = { TSB_EFFECTS_ALL, TSB_EFFECT_DIFFUSE, 0 };
    for (int s = 0; s < 2; ++s) {
        for (size_t e = 0; e < sizeof effects / sizeof effects[0]; ++e) {
            tsb_model m;
            make_model(&m, effects[e], TSB_PATH_VECTOR);
            tsb_bake_options o = { (tsb_sample)s, 0, 0, NULL, NULL, TSB_HORIZON_POINTS };
            assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_OK);
            long below = 0, grazing_in = 0;
            for (int i = 0; i < 90; ++i)
                for (int j = 0; j < 90; ++j)
                    for (int k = 0; k < 180; ++k) {
                        tsb_vec3 wi, wo;
                        tsb_merl_sample_dirs(i, j, k, (tsb_sample)s, 1, 0, 0, 0, &wi, &wo);
                        if (wi.z > 0.0 && wo.z >= 0.0) continue;
                        ++below;
                        grazing_in += wi.z == 0.0;
                        size_t idx = index_of(i, j, k);
                        for (int ch = 0; ch < 3; ++ch)
                            assert_true(t[idx + (size_t)ch * CELLS] == 0.0);
                    }
            assert_true(below > 100000); /* theta_d + theta_h > 90 deg is common */
            /* Edge samples include exact psi = 90 deg (e.g. bin (30, 80, 0):
             * theta_h = 10, theta_d = 80, phi_d = 0): below the horizon. */
            if (s == TSB_SAMPLE_EDGE) assert_true(grazing_in > 0);
        }
    }
    free(t);
}

/* Supersample 2: the mean of the 8 sub-bin centres, each evaluated on its
 * own by tsb_eval. */
static void test_supersample_mean(void **state)
{
    (void)state;
    double *t = new_table();
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    /* the point rule: each bin the mean of its 8 points */
    tsb_bake_options o = { TSB_SAMPLE_CENTRE, 2, 0, NULL, NULL, TSB_HORIZON_POINTS };
    assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_OK);
    tsb_rng rng = { 20240611u };
    for (int trial = 0; trial < 3000; ++trial) {
        int i = (int)(tsb_rng_u64(&rng) % 90), j = (int)(tsb_rng_u64(&rng) % 90);
        int k = (int)(tsb_rng_u64(&rng) % 180);
        if (trial == 0) i = 10, j = 20, k = 30;
        double sum[3] = { 0, 0, 0 };
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                for (int c = 0; c < 2; ++c) {
                    double rho[3];
                    eval_point(&m, i, j, k, TSB_SAMPLE_CENTRE, 2, a, b, c, rho);
                    for (int ch = 0; ch < 3; ++ch) sum[ch] += rho[ch];
                }
        size_t idx = index_of(i, j, k);
        for (int ch = 0; ch < 3; ++ch)
            assert_close(t[idx + (size_t)ch * CELLS], sum[ch] / 8.0 / scale[ch], 1e-13, 0);
    }
    /* Sub-bin centres of a bin differ from its centre: a sanity check that
     * supersampling did something where the lobe varies. */
    double *one = new_table();
    assert_int_equal(tsb_merl_bake(&m, NULL, one), TSB_OK);
    assert_true(memcmp(t, one, sizeof *t * TSB_MERL_VALUES) != 0);
    free(one);
    free(t);
}

static void test_threads_bit_identical(void **state)
{
    (void)state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double *ref = new_table(), *t = new_table();
    tsb_bake_options o = { TSB_SAMPLE_CENTRE, 0, 1, NULL, NULL, TSB_HORIZON_ABOVE };
    assert_int_equal(tsb_merl_bake(&m, &o, ref), TSB_OK);
    const int threads[] = { 2, 3, 0, 1024 };
    for (size_t n = 0; n < sizeof threads / sizeof threads[0]; ++n) {
        o.threads = threads[n];
        memset(t, 0xff, sizeof *t * TSB_MERL_VALUES);
        assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_OK);
        assert_memory_equal(ref, t, sizeof *t * TSB_MERL_VALUES);
    }
    o.supersample = 2;
    o.threads = 1;
    assert_int_equal(tsb_merl_bake(&m, &o, ref), TSB_OK);
    o.threads = 2;
    assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_OK);
    assert_memory_equal(ref, t, sizeof *t * TSB_MERL_VALUES);
    free(ref);
    free(t);
}

static void test_option_range_errors(void **state)
{
    (void)state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double dummy = 0.0; /* never written: options are checked first */
    const tsb_bake_options bad[] = {
        { TSB_SAMPLE_CENTRE, -1, 0, NULL, NULL, TSB_HORIZON_ABOVE },
        { TSB_SAMPLE_CENTRE, 17, 0, NULL, NULL, TSB_HORIZON_ABOVE },
        { TSB_SAMPLE_CENTRE, 0, -1, NULL, NULL, TSB_HORIZON_ABOVE },
        { TSB_SAMPLE_CENTRE, 0, 1025, NULL, NULL, TSB_HORIZON_ABOVE },
        { (tsb_sample)2, 0, 0, NULL, NULL, TSB_HORIZON_ABOVE },
        { (tsb_sample)-1, 0, 0, NULL, NULL, TSB_HORIZON_ABOVE },
        { TSB_SAMPLE_CENTRE, 0, 0, NULL, NULL, (tsb_horizon)2 },
        { TSB_SAMPLE_CENTRE, 0, 0, NULL, NULL, (tsb_horizon)-1 },
    };
    char dir[] = "/tmp/tsb_merl_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[64];
    snprintf(path, sizeof path, "%s/x.binary", dir);
    for (size_t t = 0; t < sizeof bad / sizeof bad[0]; ++t) {
        assert_int_equal(tsb_merl_bake(&m, &bad[t], &dummy), TSB_ERR_RANGE);
        assert_int_equal(tsb_merl_bake_file(&m, &bad[t], path, NULL), TSB_ERR_RANGE);
        assert_int_equal(access(path, F_OK), -1);
    }
    assert_true(dummy == 0.0);
    /* A model that tsb_model_init did not make. */
    tsb_model junk = m;
    junk.mat.c = -1.0;
    assert_int_equal(tsb_merl_bake(&junk, NULL, &dummy), TSB_ERR_RANGE);
    junk = m;
    junk.fresnel_src[1] = 7;
    assert_int_equal(tsb_merl_bake(&junk, NULL, &dummy), TSB_ERR_RANGE);
    assert_int_equal(tsb_merl_bake(NULL, NULL, &dummy), TSB_ERR_NULL);
    assert_int_equal(tsb_merl_bake(&m, NULL, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_merl_bake_file(NULL, NULL, path, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_merl_bake_file(&m, NULL, NULL, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_merl_write(NULL, &dummy, NULL, NULL, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_merl_write(path, NULL, NULL, NULL, NULL), TSB_ERR_NULL);
    double *t = &dummy;
    assert_int_equal(tsb_merl_read(NULL, &t, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_merl_read(path, NULL, NULL), TSB_ERR_NULL);
    rmdir(dir);
}

/* ---------------------------------------------------------------- files */

typedef struct fixture {
    char dir[64];
    char path[128];
} fixture;

static int setup(void **state)
{
    fixture *fx = calloc(1, sizeof *fx);
    if (!fx) return -1;
    strcpy(fx->dir, "/tmp/tsb_merl_XXXXXX");
    if (!mkdtemp(fx->dir)) {
        free(fx);
        return -1;
    }
    snprintf(fx->path, sizeof fx->path, "%s/out.binary", fx->dir);
    *state = fx;
    return 0;
}

static int teardown(void **state)
{
    fixture *fx = *state;
    DIR *d = opendir(fx->dir);
    if (d) {
        struct dirent *e;
        while ((e = readdir(d))) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
            char p[512];
            snprintf(p, sizeof p, "%s/%s", fx->dir, e->d_name);
            if (unlink(p) != 0) rmdir(p);
        }
        closedir(d);
    }
    rmdir(fx->dir);
    free(fx);
    return 0;
}

/* The directory holds exactly `files` entries and none is a temporary. */
static void assert_dir_clean(const char *dir, int files)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        assert_null(strstr(e->d_name, ".tmp."));
        ++n;
    }
    closedir(d);
    assert_int_equal(n, files);
}

static unsigned char *slurp(const char *path, long *size)
{
    FILE *fp = fopen(path, "rb");
    assert_non_null(fp);
    assert_int_equal(fseek(fp, 0, SEEK_END), 0);
    *size = ftell(fp);
    rewind(fp);
    unsigned char *b = malloc((size_t)*size + 1);
    assert_non_null(b);
    assert_int_equal(fread(b, 1, (size_t)*size, fp), (size_t)*size);
    fclose(fp);
    return b;
}

static void write_bytes(const char *path, const void *data, size_t n)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    if (n) assert_int_equal(fwrite(data, 1, n, fp), n);
    assert_int_equal(fclose(fp), 0);
}

/* A table of awkward doubles: negative (the -1 of measured data), -0,
 * subnormal, huge, infinite, NaN, and an index-dependent pattern. */
static void fill_varied(double *t)
{
    for (size_t v = 0; v < TSB_MERL_VALUES; ++v)
        t[v] = (double)v * 0.001 - 7.0;
    t[0] = -1.0;
    t[1] = -0.0;
    t[2] = 4.9406564584124654e-324;   /* smallest subnormal */
    t[3] = 2.2250738585072009e-308;   /* largest subnormal */
    t[4] = DBL_MAX;
    t[5] = -INFINITY;
    t[6] = NAN;
    t[CELLS] = 1.0 / 3.0;
    t[TSB_MERL_VALUES - 1] = -5e-320;
}

static void test_write_read_roundtrip(void **state)
{
    fixture *fx = *state;
    double *t = new_table();
    fill_varied(t);
    tsb_diag d;
    assert_int_equal(tsb_merl_write(fx->path, t, NULL, NULL, &d), TSB_OK);
    assert_string_equal(d.message, "");
    double *back = NULL;
    assert_int_equal(tsb_merl_read(fx->path, &back, &d), TSB_OK);
    assert_non_null(back);
    assert_memory_equal(t, back, sizeof *t * TSB_MERL_VALUES);
    tsb_free(back);
    tsb_free(NULL);
    assert_dir_clean(fx->dir, 1);
    free(t);
}

/* The bytes themselves: 90 90 180 as little-endian int32, then doubles in
 * little-endian order, R plane first; 34,992,012 bytes. */
static void test_file_bytes(void **state)
{
    fixture *fx = *state;
    double *t = new_table();
    fill_varied(t);
    assert_int_equal(tsb_merl_write(fx->path, t, NULL, NULL, NULL), TSB_OK);
    long size;
    unsigned char *b = slurp(fx->path, &size);
    assert_int_equal(size, 34992012L);
    assert_int_equal(size, TSB_MERL_FILE_SIZE);
    const unsigned char header[12] = { 90, 0, 0, 0, 90, 0, 0, 0, 180, 0, 0, 0 };
    assert_memory_equal(b, header, 12);
    /* -1.0 is 0xBFF0000000000000; little-endian: 00 .. 00 F0 BF. */
    const unsigned char minus_one[8] = { 0, 0, 0, 0, 0, 0, 0xf0, 0xbf };
    assert_memory_equal(b + 12, minus_one, 8);
    /* 1/3 = 0x3FD5555555555555 at the start of the G plane. */
    const unsigned char third[8] = { 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0xd5, 0x3f };
    assert_memory_equal(b + 12 + 8 * (size_t)CELLS, third, 8);
    /* Bin (10, 20, 30) of the B plane. */
    size_t v = 2 * (size_t)CELLS + index_of(10, 20, 30);
    uint64_t bits = 0;
    for (int by = 7; by >= 0; --by) bits = bits << 8 | b[12 + 8 * v + (size_t)by];
    double x;
    memcpy(&x, &bits, 8);
    assert_true(x == t[v]);
    free(b);
    free(t);
}

/* Streaming bake_file and bake + write give the same bytes. */
static void test_bake_file_equals_bake_write(void **state)
{
    fixture *fx = *state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double *t = new_table();
    assert_int_equal(tsb_merl_bake(&m, NULL, t), TSB_OK);
    char other[160];
    snprintf(other, sizeof other, "%s/other.binary", fx->dir);
    assert_int_equal(tsb_merl_write(other, t, NULL, NULL, NULL), TSB_OK);
    const int threads[] = { 1, 2, 0 };
    long sa, sb;
    unsigned char *a = slurp(other, &sa);
    for (size_t n = 0; n < 3; ++n) {
        tsb_bake_options o = { TSB_SAMPLE_CENTRE, 0, threads[n], NULL, NULL, TSB_HORIZON_ABOVE };
        tsb_diag d;
        assert_int_equal(tsb_merl_bake_file(&m, &o, fx->path, &d), TSB_OK);
        unsigned char *b = slurp(fx->path, &sb);
        assert_int_equal(sa, sb);
        assert_memory_equal(a, b, (size_t)sa);
        free(b);
    }
    /* And it reads back as the table. */
    double *back;
    assert_int_equal(tsb_merl_read(fx->path, &back, NULL), TSB_OK);
    assert_memory_equal(t, back, sizeof *t * TSB_MERL_VALUES);
    tsb_free(back);
    assert_dir_clean(fx->dir, 2);
    free(a);
    free(t);
}

static void test_read_rejects(void **state)
{
    fixture *fx = *state;
    tsb_diag d;
    static double sentinel;
    double *t = &sentinel; /* must come back NULL */
    char want[300];

    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_ERR_IO);
    assert_null(t);
    snprintf(want, sizeof want, "cannot open '%s': No such file or directory", fx->path);
    assert_string_equal(d.message, want);

    assert_int_equal(tsb_merl_read(fx->dir, &t, &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "Is a directory"));

    unsigned char *bytes = calloc(1, TSB_MERL_FILE_SIZE + 8);
    assert_non_null(bytes);
    const unsigned char header[12] = { 90, 0, 0, 0, 90, 0, 0, 0, 180, 0, 0, 0 };
    memcpy(bytes, header, 12);

    write_bytes(fx->path, bytes, 0);
    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_ERR_FORMAT);
    snprintf(want, sizeof want,
             "'%s': size 0 bytes is shorter than a MERL table (34992012 bytes)", fx->path);
    assert_string_equal(d.message, want);

    write_bytes(fx->path, bytes, TSB_MERL_FILE_SIZE - 8);
    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_ERR_FORMAT);
    assert_non_null(strstr(d.message, "size 34992004 bytes is shorter"));

    write_bytes(fx->path, bytes, TSB_MERL_FILE_SIZE + 1);
    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_ERR_FORMAT);
    assert_non_null(strstr(d.message, "size 34992013 bytes is longer"));
    assert_null(t);

    /* A table at MERL's full phi_d resolution (360) is not ours. */
    bytes[8] = 0x68;
    bytes[9] = 0x01;
    write_bytes(fx->path, bytes, TSB_MERL_FILE_SIZE);
    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_ERR_FORMAT);
    snprintf(want, sizeof want, "'%s': header is 90 90 360, a MERL table has 90 90 180",
             fx->path);
    assert_string_equal(d.message, want);

    /* The dimensions in the wrong order. */
    bytes[0] = 180; bytes[8] = 90; bytes[9] = 0;
    write_bytes(fx->path, bytes, TSB_MERL_FILE_SIZE);
    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_ERR_FORMAT);
    assert_non_null(strstr(d.message, "header is 180 90 90"));

    /* Written big-endian. */
    const unsigned char be[12] = { 0, 0, 0, 90, 0, 0, 0, 90, 0, 0, 0, 180 };
    memcpy(bytes, be, 12);
    write_bytes(fx->path, bytes, TSB_MERL_FILE_SIZE);
    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_ERR_FORMAT);
    assert_non_null(strstr(d.message, "(this file is big-endian)"));
    assert_null(t);

    /* The right header and size: accepted, whatever the doubles. */
    memcpy(bytes, header, 12);
    write_bytes(fx->path, bytes, TSB_MERL_FILE_SIZE);
    assert_int_equal(tsb_merl_read(fx->path, &t, &d), TSB_OK);
    assert_non_null(t);
    assert_true(t[0] == 0.0 && t[TSB_MERL_VALUES - 1] == 0.0);
    tsb_free(t);
    free(bytes);
}

/* ---------------------------------------------------------------- progress */

typedef struct progress_log {
    int calls;
    int stop_at;        /* cancel on this call (1-based); 0: never */
    int stop_at_end;    /* cancel when the fraction reaches 1 */
    double last;
    int monotone;       /* stays 1 while fractions never decrease */
    int in_range;
} progress_log;

static int record(void *user, double f)
{
    progress_log *p = user;
    ++p->calls;
    if (f < p->last) p->monotone = 0;
    if (!(f >= 0.0 && f <= 1.0)) p->in_range = 0;
    p->last = f;
    if (p->stop_at && p->calls >= p->stop_at) return 1;
    if (p->stop_at_end && f >= 1.0) return 1;
    return 0;
}

static progress_log new_log(int stop_at, int stop_at_end)
{
    progress_log p = { 0, stop_at, stop_at_end, 0.0, 1, 1 };
    return p;
}

static void test_progress_reaches_one(void **state)
{
    fixture *fx = *state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double *t = new_table();
    progress_log p = new_log(0, 0);
    tsb_bake_options o = { TSB_SAMPLE_CENTRE, 0, 2, record, &p, TSB_HORIZON_ABOVE };
    assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_OK);
    assert_int_equal(p.calls, 90); /* once per theta_h slab */
    assert_true(p.monotone && p.in_range);
    assert_true(p.last == 1.0);

    p = new_log(0, 0);
    assert_int_equal(tsb_merl_write(fx->path, t, record, &p, NULL), TSB_OK);
    assert_true(p.calls >= 5 && p.monotone && p.in_range && p.last == 1.0);

    p = new_log(0, 0);
    assert_int_equal(tsb_merl_bake_file(&m, &o, fx->path, NULL), TSB_OK);
    assert_true(p.calls >= 5 && p.monotone && p.in_range && p.last == 1.0);
    free(t);
}

static void test_cancel_bake(void **state)
{
    (void)state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double *t = new_table();
    for (int threads = 1; threads <= 2; ++threads) {
        progress_log p = new_log(1, 0);
        tsb_bake_options o = { TSB_SAMPLE_CENTRE, 0, threads, record, &p, TSB_HORIZON_ABOVE };
        assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_ERR_CANCELLED);
        assert_int_equal(p.calls, 1); /* no call after the cancel */
        /* Cancelling at the very end still reports the cancel. */
        p = new_log(0, 1);
        assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_ERR_CANCELLED);
    }
    /* A cancel stops a slow bake early: supersample 16 would take minutes. */
    progress_log p = new_log(1, 0);
    tsb_bake_options o = { TSB_SAMPLE_CENTRE, 16, 2, record, &p, TSB_HORIZON_ABOVE };
    assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_ERR_CANCELLED);
    free(t);
}

/* Cancelling bake_file at any point leaves no file, no temporary, and an
 * existing table as it was. */
static void test_cancel_bake_file(void **state)
{
    fixture *fx = *state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    const char old[] = "an existing table";
    for (int existing = 0; existing <= 1; ++existing) {
        if (existing) write_bytes(fx->path, old, sizeof old);
        const int stops[][2] = { { 1, 0 }, { 45, 0 }, { 0, 1 } };
        for (size_t s = 0; s < 3; ++s) {
            for (int threads = 1; threads <= 2; ++threads) {
                progress_log p = new_log(stops[s][0], stops[s][1]);
                tsb_bake_options o = { TSB_SAMPLE_CENTRE, 0, threads, record, &p, TSB_HORIZON_ABOVE };
                assert_int_equal(tsb_merl_bake_file(&m, &o, fx->path, NULL),
                                 TSB_ERR_CANCELLED);
                assert_dir_clean(fx->dir, existing);
                if (existing) {
                    long n;
                    unsigned char *b = slurp(fx->path, &n);
                    assert_int_equal(n, (long)sizeof old);
                    assert_memory_equal(b, old, sizeof old);
                    free(b);
                }
            }
        }
    }
}

static void test_cancel_write(void **state)
{
    fixture *fx = *state;
    double *t = new_table();
    fill_varied(t);
    const char old[] = "an existing table";
    write_bytes(fx->path, old, sizeof old);
    const int stops[][2] = { { 1, 0 }, { 3, 0 }, { 0, 1 } };
    for (size_t s = 0; s < 3; ++s) {
        progress_log p = new_log(stops[s][0], stops[s][1]);
        assert_int_equal(tsb_merl_write(fx->path, t, record, &p, NULL), TSB_ERR_CANCELLED);
        assert_dir_clean(fx->dir, 1);
        long n;
        unsigned char *b = slurp(fx->path, &n);
        assert_int_equal(n, (long)sizeof old);
        assert_memory_equal(b, old, sizeof old);
        free(b);
    }
    free(t);
}

static void test_file_errors(void **state)
{
    fixture *fx = *state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    char path[200];
    snprintf(path, sizeof path, "%s/missing/x.binary", fx->dir);
    tsb_diag d;
    /* bake_file fails before it bakes: the progress is never called. */
    progress_log p = new_log(0, 0);
    tsb_bake_options o = { TSB_SAMPLE_CENTRE, 0, 0, record, &p, TSB_HORIZON_ABOVE };
    assert_int_equal(tsb_merl_bake_file(&m, &o, path, &d), TSB_ERR_IO);
    assert_int_equal(p.calls, 0);
    assert_non_null(strstr(d.message, "cannot create '"));
    assert_non_null(strstr(d.message, "No such file or directory"));
    double *t = new_table();
    memset(t, 0, sizeof *t * TSB_MERL_VALUES);
    assert_int_equal(tsb_merl_write(path, t, NULL, NULL, &d), TSB_ERR_IO);
    assert_int_equal(tsb_merl_write("/dev/null/x.binary", t, NULL, NULL, &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "Not a directory"));
    assert_dir_clean(fx->dir, 0);
    free(t);
}

/* Only a regular file is read, and a FIFO is refused without waiting for a
 * writer (open() of a FIFO blocks forever otherwise: the alarm turns such a
 * hang into a failure). A device is refused too. */
static void test_read_refuses_non_regular(void **state)
{
    fixture *fx = *state;
    char path[200];
    snprintf(path, sizeof path, "%s/fifo.binary", fx->dir);
    assert_int_equal(mkfifo(path, 0600), 0);
    tsb_diag d;
    double *t = NULL;
    alarm(20);
    assert_int_equal(tsb_merl_read(path, &t, &d), TSB_ERR_IO);
    alarm(0);
    assert_null(t);
    assert_non_null(strstr(d.message, "not a regular file"));
    assert_int_equal(tsb_merl_read("/dev/null", &t, &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "not a regular file"));
    assert_int_equal(tsb_merl_read(fx->dir, &t, &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "Is a directory"));
    unlink(path);
}

/* ------------------------------------------------------- the horizon */

/* A direction uniform in solid angle over the upper hemisphere. */
static void uniform_dir(tsb_rng *rng, double *theta, double *phi, tsb_vec3 *v)
{
    double z = tsb_rng_unit(rng), p = 2.0 * M_PI * tsb_rng_unit(rng);
    double r = sqrt(1.0 - z * z);
    *theta = acos(z);
    *phi = p;
    v->x = r * cos(p);
    v->y = r * sin(p);
    v->z = z;
}

/* What MERL's nearest-bin reader returns for 10^5 pairs uniform in solid
 * angle, both directions above the horizon, against the model: how many
 * read 0 where the model is > 0, and the 99th percentile of the relative
 * error (over pairs with the model > 0). */
static void reader_errors(const double *t, const tsb_model *m, int *zeros,
                          double *p99)
{
    enum { PAIRS = 100000 };
    static double rel[PAIRS * 3];
    size_t nrel = 0;
    tsb_rng rng = { 1402u };
    *zeros = 0;
    for (int n = 0; n < PAIRS; ++n) {
        double ti, pi_, to, po, got[3], want[3];
        tsb_vec3 wi, wo;
        uniform_dir(&rng, &ti, &pi_, &wi);
        uniform_dir(&rng, &to, &po, &wo);
        if (!(wi.z > 0.0) || !(wo.z > 0.0)) continue;
        tsb_merl_lookup(t, ti, pi_, to, po, got);
        if (tsb_eval(m, wi, wo, want) != TSB_OK) continue;
        int zero = 0;
        for (int c = 0; c < 3; ++c) {
            if (!(want[c] > 0.0)) continue;
            if (got[c] == 0.0 && !zero && getenv("TSB_TEST_VERBOSE")) {
                double th, ph, td, pd;
                int bi, bj, bk;
                tsb_merl_half_diff(ti, pi_, to, po, &th, &ph, &td, &pd);
                tsb_merl_bins(th, td, pd, &bi, &bj, &bk);
                print_message("zero at cos %g %g: th %.9g td %.9g pd %.9g deg, bin %d %d %d\n",
                              wi.z, wo.z, th / M_PI * 180, td / M_PI * 180, pd / M_PI * 180,
                              bi, bj, bk);
            }
            if (got[c] == 0.0) zero = 1;
            rel[nrel++] = fabs(got[c] - want[c]) / want[c];
        }
        *zeros += zero;
    }
    qsort(rel, nrel, sizeof rel[0], cmp_double);
    *p99 = rel[(size_t)(0.99 * (double)nrel)];
}

/* A bin that straddles the horizon holds the mean over its part above it
 * (the default): no pair above the horizon reads 0 where the model is >
 * 0, and supersampling is no worse than bin centres at the 99th
 * percentile. The rule before (TSB_HORIZON_POINTS) fails both. */
static void test_horizon_bins_above(void **state)
{
    (void)state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double *t = new_table();
    int zeros[2][3];
    double p99[2][3];
    for (int rule = 0; rule < 2; ++rule) {
        for (int n = 1; n <= 3; ++n) {
            tsb_bake_options o = { TSB_SAMPLE_CENTRE, n, 0, NULL, NULL,
                                   rule ? TSB_HORIZON_POINTS : TSB_HORIZON_ABOVE };
            assert_int_equal(tsb_merl_bake(&m, &o, t), TSB_OK);
            reader_errors(t, &m, &zeros[rule][n - 1], &p99[rule][n - 1]);
            print_message("[  HORIZON ] %s, supersample %d: %d pairs read 0, p99 %.4g\n",
                          rule ? "points" : "above", n, zeros[rule][n - 1],
                          p99[rule][n - 1]);
        }
    }
    /* supersampling averages: at the 99th percentile it is as good as
     * the bin centres to within 1 % (0.4 % seen), where before it was
     * 3.3 times worse */
    for (int n = 0; n < 3; ++n) {
        assert_int_equal(zeros[0][n], 0);
        assert_true(p99[0][n] <= p99[0][0] * 1.01);
        assert_true(p99[0][n] < p99[1][0]);
    }
    /* the old rule: zeros, and supersampling worse than centres */
    assert_true(zeros[1][0] > 0);
    assert_true(p99[1][1] > p99[1][0]);
    free(t);
}

/* p of the horizon at (theta_h, theta_d) in degrees, in long double: the
 * pair is above it for phi_d in (p, 180 - p] (cot theta_h cot theta_d =
 * cos p). */
static long double horizon_p_ld(long double th, long double td)
{
    if (th <= 0 || td <= 0) return 0;
    long double x = 1.0L / tanl(th * (M_PI / 180.0L)) / tanl(td * (M_PI / 180.0L));
    if (td >= 90 || th >= 90) x = 0;
    return x >= 1 ? 0 : acosl(x) * (180.0L / M_PI);
}

/* Bins wholly above or wholly below the horizon hold the same bytes under
 * both rules: only straddling bins change. Which bins straddle is decided
 * here exactly, from p at the bin's corners (p grows with theta_h and
 * theta_d), with a margin of 1e-9 degree for rounding. */
static void test_horizon_only_straddling_change(void **state)
{
    (void)state;
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    double *above = new_table(), *points = new_table();
    for (int n = 1; n <= 2; ++n) {
        tsb_bake_options o = { TSB_SAMPLE_CENTRE, n, 0, NULL, NULL, TSB_HORIZON_ABOVE };
        assert_int_equal(tsb_merl_bake(&m, &o, above), TSB_OK);
        o.horizon = TSB_HORIZON_POINTS;
        assert_int_equal(tsb_merl_bake(&m, &o, points), TSB_OK);
        long changed = 0, straddling = 0;
        for (int i = 0; i < 90; ++i)
            for (int j = 0; j < 90; ++j) {
                long double r0 = i / 90.0L, r1 = (i + 1) / 90.0L;
                long double p_near = horizon_p_ld(r0 * r0 * 90, j);
                long double p_far = horizon_p_ld(r1 * r1 * 90, j + 1);
                for (int k = 0; k < 180; ++k) {
                    const long double e = 1e-9L;
                    int wholly_above = k >= p_far - e && k + 1 <= 180 - p_far + e;
                    int wholly_below = k + 1 <= p_near + e || k >= 180 - p_near - e;
                    int straddles = !wholly_above && !wholly_below;
                    straddling += straddles;
                    size_t idx = index_of(i, j, k);
                    int same = above[idx] == points[idx] &&
                               above[idx + CELLS] == points[idx + CELLS] &&
                               above[idx + 2 * CELLS] == points[idx + 2 * CELLS];
                    changed += !same;
                    if (!same && !straddles) {
                        print_error("bin %d %d %d changed but does not straddle "
                                    "(p %.12Lg .. %.12Lg)\n", i, j, k, p_near, p_far);
                        fail();
                    }
                }
            }
        print_message("[  HORIZON ] supersample %d: %ld of %ld straddling bins "
                      "changed, no other\n", n, changed, straddling);
        assert_true(changed > 1000);
        assert_true(changed <= straddling);
    }
    free(above);
    free(points);
}

/* ---------------------------------------------------------------- lookup */

static void test_half_diff_known(void **state)
{
    (void)state;
    double th, ph, td, pd;
    /* The mirror pair: h is the normal, d is w_in. */
    tsb_merl_half_diff(30 * DEG, 0.0, 30 * DEG, PI, &th, &ph, &td, &pd);
    assert_close(th, 0.0, 0, 1e-7); /* acos near 1: ~sqrt(eps) */
    assert_close(td, 30 * DEG, 1e-7, 0);
    /* Retro-reflection: w_in = w_out, so h = w_in and theta_d = 0. */
    tsb_merl_half_diff(40 * DEG, 0.3, 40 * DEG, 0.3, &th, &ph, &td, &pd);
    assert_close(th, 40 * DEG, 1e-14, 0);
    assert_close(ph, 0.3, 1e-14, 0);
    assert_close(td, 0.0, 0, 1e-7); /* acos near 1: ~sqrt(eps) */
    /* Every output pointer may be NULL. */
    tsb_merl_half_diff(0.1, 0.2, 0.3, 0.4, NULL, NULL, NULL, NULL);
    /* The sample directions of a bin come back as its angles. */
    tsb_vec3 wi, wo;
    tsb_merl_sample_dirs(10, 20, 30, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &wi, &wo);
    double ti = acos(wi.z), pi_ = atan2(wi.y, wi.x);
    double to = acos(wo.z), po = atan2(wo.y, wo.x);
    tsb_merl_half_diff(ti, pi_, to, po, &th, &ph, &td, &pd);
    double r = 10.5 / 90;
    assert_close(th, r * r * 90 * DEG, 1e-12, 0);
    assert_close(ph, 0.0, 0, 1e-14);
    assert_close(td, 20.5 * DEG, 1e-12, 0);
    assert_close(pd, 30.5 * DEG, 1e-12, 0);
}

/* MERL's floor and clamp rules, and our defined answers where its casts
 * would be undefined. */
static void test_bins_rules(void **state)
{
    (void)state;
    int i, j, k;
    tsb_merl_bins(0.0, 0.0, 0.0, &i, &j, &k);
    assert_true(i == 0 && j == 0 && k == 0);
    tsb_merl_bins(PI / 2, PI / 2, PI, &i, &j, &k);
    assert_true(i == 89 && j == 89 && k == 179);
    tsb_merl_bins(-0.5, -0.5, -0.5 * DEG, &i, &j, &k);
    assert_true(i == 0 && j == 0 && k == 179); /* phi_d < 0 folds by +pi */
    tsb_merl_bins(-2.0 * DEG, 0, -179.5 * DEG, &i, &j, &k);
    assert_true(i == 0 && k == 0);
    tsb_merl_bins(NAN, NAN, NAN, &i, &j, &k);
    assert_true(i == 0 && j == 0 && k == 0);
    tsb_merl_bins(1e300, 1e300, 1e300, &i, &j, &k);
    assert_true(i == 89 && j == 89 && k == 179);
    tsb_merl_bins(INFINITY, INFINITY, INFINITY, &i, &j, &k);
    assert_true(i == 89 && j == 89 && k == 179);
    tsb_merl_bins(-INFINITY, -INFINITY, -INFINITY, &i, &j, &k);
    assert_true(i == 0 && j == 0 && k == 0);
    /* theta_h is non-linear: bin i starts at (i/90)^2 * 90 degrees. */
    tsb_merl_bins(1.0 * DEG, 1.5 * DEG, 1.5 * DEG, &i, &j, &k);
    assert_true(i == 9 && j == 1 && k == 1); /* sqrt(90) = 9.49 */
    tsb_merl_bins(23.0 * DEG, 45.5 * DEG, 90.5 * DEG, &i, &j, &k);
    assert_true(i == 45 && j == 45 && k == 90);
    tsb_merl_bins(0.1, 0.2, 0.3, NULL, NULL, NULL);
}

static void test_lookup(void **state)
{
    (void)state;
    /* A table holding its own index: the lookup names the bin. */
    double *t = new_table();
    for (size_t v = 0; v < TSB_MERL_VALUES; ++v) t[v] = (double)(v % CELLS);
    tsb_rng rng = { 7u };
    for (int trial = 0; trial < 2000; ++trial) {
        int i = (int)(tsb_rng_u64(&rng) % 90), j = (int)(tsb_rng_u64(&rng) % 90);
        int k = (int)(tsb_rng_u64(&rng) % 180);
        tsb_vec3 wi, wo;
        tsb_merl_sample_dirs(i, j, k, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &wi, &wo);
        double rgb[3];
        tsb_merl_lookup(t, acos(wi.z), atan2(wi.y, wi.x), acos(wo.z),
                        atan2(wo.y, wo.x), rgb);
        for (int ch = 0; ch < 3; ++ch)
            assert_true(rgb[ch] == (double)index_of(i, j, k) * scale[ch]);
    }
    /* A baked table looked up at a bin's centre gives the model there. */
    tsb_model m;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    assert_int_equal(tsb_merl_bake(&m, NULL, t), TSB_OK);
    tsb_vec3 wi, wo;
    tsb_merl_sample_dirs(10, 20, 30, TSB_SAMPLE_CENTRE, 1, 0, 0, 0, &wi, &wo);
    double rgb[3], rho[3];
    tsb_merl_lookup(t, acos(wi.z), atan2(wi.y, wi.x), acos(wo.z), atan2(wo.y, wo.x), rgb);
    assert_int_equal(tsb_eval(&m, wi, wo, rho), TSB_OK);
    for (int ch = 0; ch < 3; ++ch) assert_close(rgb[ch], rho[ch], 1e-13, 0);
    /* NULL is harmless. */
    tsb_merl_lookup(NULL, 0.1, 0.2, 0.3, 0.4, rgb);
    assert_true(rgb[0] == 0.0 && rgb[1] == 0.0 && rgb[2] == 0.0);
    tsb_merl_lookup(t, 0.1, 0.2, 0.3, 0.4, NULL);
    free(t);
}

int main(void)
{
#define FILE_TEST(f) cmocka_unit_test_setup_teardown(f, setup, teardown)
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sample_dirs_range),
        cmocka_unit_test(test_sample_dirs_geometry),
        cmocka_unit_test(test_centre_lands_in_own_bin),
        cmocka_unit_test(test_edge_lands_below),
        cmocka_unit_test(test_bake_matches_eval_all_effects),
        cmocka_unit_test(test_bake_edge_matches_eval),
        cmocka_unit_test(test_bake_paper_path),
        cmocka_unit_test(test_below_horizon_zero),
        cmocka_unit_test(test_supersample_mean),
        cmocka_unit_test(test_threads_bit_identical),
        cmocka_unit_test(test_option_range_errors),
        FILE_TEST(test_write_read_roundtrip),
        FILE_TEST(test_file_bytes),
        FILE_TEST(test_bake_file_equals_bake_write),
        FILE_TEST(test_read_rejects),
        FILE_TEST(test_progress_reaches_one),
        cmocka_unit_test(test_cancel_bake),
        FILE_TEST(test_cancel_bake_file),
        FILE_TEST(test_cancel_write),
        FILE_TEST(test_file_errors),
        cmocka_unit_test(test_half_diff_known),
        cmocka_unit_test(test_bins_rules),
        cmocka_unit_test(test_lookup),
        FILE_TEST(test_read_refuses_non_regular),
        cmocka_unit_test(test_horizon_bins_above),
        cmocka_unit_test(test_horizon_only_straddling_change),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
