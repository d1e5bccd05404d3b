/* test_exr.c - EXR lobe images and image slices (exr_pixels.c, exr_lobes.c;
 * formats/exr-lobes.md): the pixel functions against an independent
 * computation through the vector API, the files read back with OpenEXR's C
 * API pixel by pixel (FLOAT: the value rounded to float; HALF: the nearest
 * half), part names and order, windows, attributes, the A channel, every
 * lossless compression, byte-identical files for every thread count, the
 * checks of bad input (each before any file exists), I/O failures and
 * cancellation leaving nothing behind. */
#include "tsb_test.h"
#include "test_model_copper.h"

#include "exr_read.h"
#include "tsb_files.h"

#include "tsbrdf.h"

#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ */
/* Models and the independent reference.                               */
/* ------------------------------------------------------------------ */

/* make_model(): the shared copper-like material (test_model_copper.h). */

static void preset_model(tsb_model *m, const char *name)
{
    tsb_material mat;
    assert_int_equal(tsb_preset_material(tsb_preset_find(name), &mat), TSB_OK);
    assert_int_equal(tsb_model_init(m, &mat, TSB_PATH_VECTOR), TSB_OK);
}

/* The lobe pixel from the formulas of formats/exr-lobes.md, evaluated by
 * tsb_eval() on the two directions (the vector API). Returns cos th (1
 * outside the disk). */
static double lobe_reference(const tsb_model *m, double psi, int n, int x,
                             int y, double rgba[4])
{
    double u = 2.0 * (x + 0.5) / n - 1.0, v = 1.0 - 2.0 * (y + 0.5) / n;
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
    if (!(u * u + v * v < 1.0)) return 1.0;
    tsb_vec3 h = { u, v, sqrt(1.0 - u * u - v * v) };
    tsb_vec3 wi = tsb_dir_deg(psi, 180.0); /* (-sin psi, 0, cos psi) */
    assert_true(wi.y == 0.0);
    double d = wi.x * h.x + wi.y * h.y + wi.z * h.z;
    tsb_vec3 wo = { 2.0 * d * h.x - wi.x, 2.0 * d * h.y - wi.y,
                    2.0 * d * h.z - wi.z };
    if (!(wo.z >= 0.0)) return wo.z;
    tsb_status st = tsb_eval(m, wi, wo, rgba);
    if (st == TSB_ERR_DIVERGENT) return wo.z;
    assert_int_equal(st, TSB_OK);
    rgba[3] = 1.0;
    return wo.z;
}

/* The slice pixel: w_in = R_y(theta_h) d, w_out = 2 (h . w_in) h - w_in,
 * written out here from the public direction helper. Returns the smaller
 * of cos psi, cos th. */
static double slice_reference(const tsb_model *m, double phi_d, int w, int hgt,
                            int square, int x, int y, double rgba[4])
{
    double t = (x + 0.5) / w;
    double th = square ? t * t * 90.0 : t * 90.0;
    double td = (y + 0.5) / hgt * 90.0;
    tsb_vec3 d = tsb_dir_deg(td, phi_d), r = tsb_dir_deg(th, 0.0);
    double sh = r.x, ch = r.z;
    tsb_vec3 wi = { ch * d.x + sh * d.z, d.y, ch * d.z - sh * d.x };
    tsb_vec3 h = { sh, 0.0, ch };
    double k = h.x * wi.x + h.y * wi.y + h.z * wi.z;
    tsb_vec3 wo = { 2.0 * k * h.x - wi.x, 2.0 * k * h.y - wi.y,
                    2.0 * k * h.z - wi.z };
    double lo = fmin(wi.z, wo.z);
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
    if (!(wi.z > 0.0) || !(wo.z >= 0.0)) return lo;
    tsb_status st = tsb_eval(m, wi, wo, rgba);
    if (st == TSB_ERR_DIVERGENT) return lo;
    assert_int_equal(st, TSB_OK);
    rgba[3] = 1.0;
    return lo;
}

/* Agreement of a pixel with its reference: A exactly, except within
 * rounding of the horizon (|cos| < 1e-14), where the two computations of
 * the cosine may fall on either side of 0 or on 0 exactly (no finite value
 * with masking off); rho to 1e-13. Returns the relative difference seen. */
static double compare_pixel(const double got[4], const double want[4],
                            double cos_o, int x, int y)
{
    if (got[3] != want[3]) {
        if (fabs(cos_o) < 1e-14) return 0.0;
        print_error("pixel (%d, %d): A = %g, reference %g (cos th %.3g)\n", x,
                    y, got[3], want[3], cos_o);
        fail();
    }
    double worst = 0.0;
    for (int c = 0; c < 3; ++c) {
        assert_close(got[c], want[c], 1e-13, 1e-300);
        double m = fmax(fabs(got[c]), fabs(want[c]));
        if (m > 0.0) worst = fmax(worst, fabs(got[c] - want[c]) / m);
    }
    if (got[3] == 0.0)
        for (int c = 0; c < 3; ++c) assert_true(got[c] == 0.0);
    return worst;
}

/* ------------------------------------------------------------------ */
/* Pixel functions.                                                    */
/* ------------------------------------------------------------------ */

static const unsigned effect_sets[] = {
    TSB_EFFECTS_ALL, TSB_EFFECT_MASKING | TSB_EFFECT_FRESNEL,
    TSB_EFFECT_FRESNEL | TSB_EFFECT_DIFFUSE, 0u
};

static void test_lobe_pixels_match_vector_api(void **state)
{
    (void)state;
    static const double psis[] = { 0.0, 10.0, 45.0, 60.0, 75.0, 89.5 };
    static const int sizes[] = { 1, 2, 7, 64 };
    double worst = 0.0;
    int valid = 0, outside = 0, below = 0;
    for (size_t e = 0; e < sizeof effect_sets / sizeof *effect_sets; ++e) {
        tsb_model m;
        make_model(&m, effect_sets[e], TSB_PATH_VECTOR);
        for (size_t p = 0; p < sizeof psis / sizeof *psis; ++p) {
            for (size_t s = 0; s < sizeof sizes / sizeof *sizes; ++s) {
                int n = sizes[s];
                for (int y = 0; y < n; ++y) {
                    for (int x = 0; x < n; ++x) {
                        double got[4], want[4];
                        assert_int_equal(tsb_lobe_pixel(&m, psis[p], n, x, y, got),
                                         TSB_OK);
                        double co = lobe_reference(&m, psis[p], n, x, y, want);
                        double u = 2.0 * (x + 0.5) / n - 1.0, v = 1.0 - 2.0 * (y + 0.5) / n;
                        double r2 = u * u + v * v;
                        worst = fmax(worst, compare_pixel(got, want, co, x, y));
                        if (got[3] == 1.0) valid++;
                        else if (!(r2 < 1.0)) outside++;
                        else below++;
                    }
                }
            }
        }
    }
    /* Every kind of pixel was seen. */
    assert_true(valid > 1000);
    assert_true(outside > 100);
    assert_true(below > 100);
    print_message("lobes: worst relative difference %.3g over %d valid pixels\n",
                  worst, valid);
}

/* At the horizon: at psi = 0 and N = 2 the pixel centres have
 * u^2 = v^2 = 1/4, so cos th = 1 - 2 (u^2 + v^2) = 0 but for rounding
 * (2.2e-16 here). With masking rho tends to the finite limit of eq. (22);
 * without masking it is huge but finite: both valid. A slice pixel exactly
 * on the horizon (theta_h + theta_d = 90 deg at phi_d = 180, where the
 * cosines come out exactly 0) has no finite value without masking: A = 0. */
static void test_lobe_pixel_on_the_horizon(void **state)
{
    (void)state;
    tsb_model m;
    double px[4];
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    for (int y = 0; y < 2; ++y) {
        for (int x = 0; x < 2; ++x) {
            assert_int_equal(tsb_lobe_pixel(&m, 0.0, 2, x, y, px), TSB_OK);
            assert_true(px[3] == 1.0);
            assert_true(px[0] > 0.0 && isfinite(px[0]));
        }
    }
    double limit = px[0];
    assert_int_equal(tsb_slice_pixel(&m, 180.0, 4, 4, 0, 1, 2, px), TSB_OK);
    assert_true(px[3] == 1.0 && isfinite(px[0]) && px[0] > 0.0);
    make_model(&m, TSB_EFFECT_FRESNEL | TSB_EFFECT_DIFFUSE, TSB_PATH_VECTOR);
    assert_int_equal(tsb_lobe_pixel(&m, 0.0, 2, 1, 0, px), TSB_OK);
    assert_true(px[3] == 1.0 && isfinite(px[0]) && px[0] > 1e3 * limit);
    /* theta_h = (1.5 / 4) 90 = 33.75, theta_d = (2.5 / 4) 90 = 56.25. */
    assert_int_equal(tsb_slice_pixel(&m, 180.0, 4, 4, 0, 1, 2, px), TSB_OK);
    assert_true(px[3] == 0.0 && px[0] == 0.0 && px[1] == 0.0 && px[2] == 0.0);
}

/* At phi_d = 0 and 180 the slice's edge theta_h + theta_d = 90 is exactly
 * the horizon: A is decided from the angles as formats/exr-lobes.md
 * states (the sum in double precision: valid iff theta_h + theta_d < 90
 * at phi_d = 0, <= 90 at 180), not from cosines that rounding leaves a
 * few ulp off zero. Sizes whose pixel centres land on the edge exactly. */
static void test_slice_edges_from_angles(void **state)
{
    (void)state;
    static const int sizes[][2] = { { 90, 90 }, { 180, 90 }, { 4, 4 }, { 90, 45 },
                                    { 256, 256 } };
    unsigned effects[] = { TSB_EFFECTS_ALL, TSB_EFFECT_FRESNEL | TSB_EFFECT_DIFFUSE };
    int on_edge = 0, checked = 0;
    for (size_t e = 0; e < 2; ++e) {
        tsb_model m;
        make_model(&m, effects[e], TSB_PATH_VECTOR);
        for (int phi = 0; phi <= 180; phi += 180) {
            for (size_t s = 0; s < sizeof sizes / sizeof *sizes; ++s) {
                int w = sizes[s][0], h = sizes[s][1];
                for (int y = 0; y < h; ++y) {
                    for (int x = 0; x < w; ++x) {
                        double th = (x + 0.5) / w * 90.0, td = (y + 0.5) / h * 90.0;
                        double sum = th + td, px[4];
                        int want = phi == 0 ? sum < 90.0 : sum <= 90.0;
                        /* masking off: no finite value exactly on the edge */
                        if (sum == 90.0 && !(effects[e] & TSB_EFFECT_MASKING)) want = 0;
                        on_edge += sum == 90.0;
                        assert_int_equal(tsb_slice_pixel(&m, phi, w, h, 0, x, y, px),
                                         TSB_OK);
                        if ((px[3] == 1.0) != want) {
                            print_error("phi_d %d, %dx%d pixel (%d, %d): th %.17g td %.17g "
                                        "A %g, want %d (R %g)\n", phi, w, h, x, y, th,
                                        td, px[3], want, px[0]);
                            fail();
                        }
                        assert_true(isfinite(px[0]) && px[0] >= 0.0);
                        ++checked;
                    }
                }
            }
        }
    }
    assert_true(on_edge > 100);
    assert_true(checked > 100000);
}

static void test_slice_pixels_match_vector_api(void **state)
{
    (void)state;
    static const double phis[] = { 0.0, 1.0, 45.0, 90.0, 135.0, 180.0 };
    static const int sizes[][2] = { { 1, 1 }, { 3, 5 }, { 45, 30 } };
    double worst = 0.0;
    int valid = 0, below = 0;
    for (size_t e = 0; e < sizeof effect_sets / sizeof *effect_sets; ++e) {
        tsb_model m;
        make_model(&m, effect_sets[e], TSB_PATH_VECTOR);
        for (size_t p = 0; p < sizeof phis / sizeof *phis; ++p) {
            for (size_t s = 0; s < sizeof sizes / sizeof *sizes; ++s) {
                for (int sq = 0; sq < 2; ++sq) {
                    int w = sizes[s][0], h = sizes[s][1];
                    for (int y = 0; y < h; ++y) {
                        for (int x = 0; x < w; ++x) {
                            double got[4], want[4];
                            assert_int_equal(tsb_slice_pixel(&m, phis[p], w, h, sq,
                                                             x, y, got),
                                             TSB_OK);
                            double lo = slice_reference(&m, phis[p], w, h, sq, x, y,
                                                        want);
                            worst = fmax(worst, compare_pixel(got, want, lo, x, y));
                            if (got[3] == 1.0) valid++;
                            else below++;
                        }
                    }
                }
            }
        }
    }
    assert_true(valid > 1000);
    assert_true(below > 100);
    print_message("slices: worst relative difference %.3g over %d valid pixels\n",
                  worst, valid);
}

/* The slice at phi_d = 90: w_i and w_o stay above the horizon whatever
 * theta_h (their z is cos theta_d cos theta_h): every pixel is valid; its
 * theta_h = 0 column is the retro-reflection of theta_d. */
static void test_slice_phi_d_90_all_valid(void **state)
{
    (void)state;
    tsb_model m;
    preset_model(&m, "paper-al");
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            double px[4];
            assert_int_equal(tsb_slice_pixel(&m, 90.0, 16, 16, 0, x, y, px), TSB_OK);
            assert_true(px[3] == 1.0);
        }
}

/* The paper path goes through tsb_eval() with the pixel's directions. */
static void test_paper_path_pixels(void **state)
{
    (void)state;
    tsb_model paper, vector;
    make_model(&paper, TSB_EFFECTS_ALL, TSB_PATH_PAPER);
    make_model(&vector, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            double a[4], b[4], r[4];
            assert_int_equal(tsb_lobe_pixel(&paper, 45.0, 16, x, y, a), TSB_OK);
            assert_int_equal(tsb_lobe_pixel(&vector, 45.0, 16, x, y, b), TSB_OK);
            lobe_reference(&paper, 45.0, 16, x, y, r);
            assert_true(a[3] == r[3]);
            for (int c = 0; c < 3; ++c) {
                assert_close(a[c], r[c], 1e-13, 1e-300);
                assert_close(a[c], b[c], 1e-9, 1e-300); /* the paths agree */
            }
            assert_int_equal(tsb_slice_pixel(&paper, 30.0, 16, 16, 1, x, y, a), TSB_OK);
            slice_reference(&paper, 30.0, 16, 16, 1, x, y, r);
            assert_true(a[3] == r[3]);
            for (int c = 0; c < 3; ++c) assert_close(a[c], r[c], 1e-13, 1e-300);
        }
    }
}

static void test_pixel_bad_input(void **state)
{
    (void)state;
    tsb_model m, bad;
    double px[4];
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    assert_int_equal(tsb_lobe_pixel(NULL, 45, 8, 0, 0, px), TSB_ERR_NULL);
    assert_int_equal(tsb_lobe_pixel(&m, 45, 8, 0, 0, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_lobe_pixel(&m, 90, 8, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_lobe_pixel(&m, -1, 8, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_lobe_pixel(&m, NAN, 8, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_lobe_pixel(&m, 45, 0, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_lobe_pixel(&m, 45, TSB_EXR_MAX_SIZE + 1, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_lobe_pixel(&m, 45, 8, 8, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_lobe_pixel(&m, 45, 8, 0, -1, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_slice_pixel(&m, 180.5, 8, 8, 0, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_slice_pixel(&m, -0.5, 8, 8, 0, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_slice_pixel(&m, 90, 8, 0, 0, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_slice_pixel(&m, 90, 8, 4, 0, 0, 4, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_slice_pixel(&m, 180, 8, 4, 0, 7, 3, px), TSB_OK);
    bad = m;
    bad.fresnel_src[2] = 7; /* not a model tsb_model_init() made */
    assert_int_equal(tsb_lobe_pixel(&bad, 45, 8, 0, 0, px), TSB_ERR_RANGE);
    assert_int_equal(tsb_slice_pixel(&bad, 45, 8, 8, 0, 0, 0, px), TSB_ERR_RANGE);
}

/* ------------------------------------------------------------------ */
/* Files.                                                              */
/* ------------------------------------------------------------------ */

typedef struct fixture {
    char dir[512];
    char out[600];    /* dir/out.exr */
    char other[600];  /* dir/other.exr */
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    if (!f) return -1;
    make_temp_dir(f->dir, sizeof f->dir, "test-exr");
    snprintf(f->out, sizeof f->out, "%s/out.exr", f->dir);
    snprintf(f->other, sizeof f->other, "%s/other.exr", f->dir);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    remove_tree(f->dir);
    free(f);
    return 0;
}

/* The value as the file must hold it. */
static double stored(double v, exr_pixel_type_t type)
{
    return type == EXR_PIXEL_HALF ? v : (double)(float)v;
}

/* h is the nearest half to v (ties to even), checked from the halves'
 * bits: no neighbouring half is closer. */
static void assert_nearest_half(uint32_t h, double v)
{
    double got = half_to_double(h);
    if (v >= 65520.0) { /* beyond the largest half: the largest half */
        assert_true(got == 65504.0);
        return;
    }
    assert_true(isfinite(got));
    double err = fabs(got - v);
    for (int step = -1; step <= 1; step += 2) {
        uint32_t nb = h + (uint32_t)step;
        if ((h & 0x7fffu) == 0 && step < 0) continue;
        double other = half_to_double(nb);
        if (!isfinite(other)) continue;
        double e2 = fabs(other - v);
        if (e2 < err || (e2 == err && (nb & 1u) == 0)) {
            print_error("half 0x%04x = %.17g for %.17g; 0x%04x = %.17g is nearer\n",
                        (unsigned)h, got, v, (unsigned)nb, other);
            fail();
        }
    }
}

/* Every pixel of every part against the pixel function; type is the
 * channels' type. Checks the windows, channels and the A channel too. */
static void check_pixels(const exr_file_data *f, const tsb_model *m,
                         const double *angles, int slice, int w, int h,
                         int square, exr_pixel_type_t type)
{
    static const char *const rgba[4] = { "R", "G", "B", "A" };
    for (int p = 0; p < f->part_count; ++p) {
        const exr_part_data *d = &f->parts[p];
        assert_int_equal(d->width, w);
        assert_int_equal(d->height, h);
        assert_int_equal(d->data_window.min.x, 0);
        assert_int_equal(d->data_window.min.y, 0);
        assert_memory_equal(&d->display_window, &f->parts[0].display_window,
                            sizeof d->display_window);
        assert_memory_equal(&d->display_window, &d->data_window,
                            sizeof d->data_window);
        assert_int_equal(d->channel_count, 4);
        /* The file's order is sorted by name. */
        assert_string_equal(d->channel[0], "A");
        assert_string_equal(d->channel[1], "B");
        assert_string_equal(d->channel[2], "G");
        assert_string_equal(d->channel[3], "R");
        int ch[4];
        for (int c = 0; c < 4; ++c) {
            ch[c] = exr_channel(d, rgba[c]);
            assert_true(ch[c] >= 0);
            assert_int_equal(d->type[ch[c]], type);
        }
        int ones = 0, zeros = 0;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                double want[4];
                size_t i = (size_t)y * (size_t)w + (size_t)x;
                if (slice)
                    assert_int_equal(tsb_slice_pixel(m, angles[p], w, h, square, x, y,
                                                     want),
                                     TSB_OK);
                else
                    assert_int_equal(tsb_lobe_pixel(m, angles[p], w, x, y, want),
                                     TSB_OK);
                for (int c = 0; c < 4; ++c) {
                    if (type == EXR_PIXEL_HALF) {
                        assert_nearest_half(d->bits[ch[c]][i], want[c]);
                    } else {
                        double got = exr_value(d, ch[c], i);
                        if (got != stored(want[c], type)) {
                            print_error("part %d pixel (%d, %d) %s: %.9g, expected %.9g\n",
                                        p, x, y, rgba[c], got, want[c]);
                            fail();
                        }
                    }
                }
                double a = exr_value(d, ch[3], i);
                assert_true(a == 0.0 || a == 1.0);
                if (a == 0.0) {
                    zeros++;
                    for (int c = 0; c < 3; ++c) assert_true(exr_value(d, ch[c], i) == 0.0);
                } else {
                    ones++;
                }
            }
        }
        assert_true(ones > 0);
        if (!slice && w >= 8) assert_true(zeros > 0); /* the corners */
    }
}

/* "R,G,B" attributes read back as the doubles. */
static void assert_rgb_attr(const exr_file_data *f, int part, const char *name,
                            const double v[3])
{
    const char *s = exr_string_attr(f, part, name);
    char *end;
    for (int c = 0; c < 3; ++c) {
        double got = strtod(s, &end);
        assert_true(got == v[c]);
        assert_true(*end == (c < 2 ? ',' : '\0'));
        s = end + 1;
    }
}

static void check_attributes(const exr_file_data *f, const tsb_model *m,
                             const double *angles, int slice, int square)
{
    char effects[64];
    tsb_effects_format(m->mat.effects, effects, sizeof effects);
    for (int p = 0; p < f->part_count; ++p) {
        int32_t version = 0;
        assert_int_equal(exr_attr_get_int(f->ctxt, p, "tsbrdf:format_version", &version),
                         EXR_ERR_SUCCESS);
        assert_int_equal(version, 1);
        assert_string_equal(exr_string_attr(f, p, "tsbrdf:layout"),
                            slice ? "slice" : "lobes");
        assert_non_null(strstr(exr_string_attr(f, p, "tsbrdf:model"),
                               "Torrance-Sparrow 1967"));
        assert_non_null(strstr(exr_string_attr(f, p, "tsbrdf:units"), "1/sr"));
        assert_non_null(strstr(exr_string_attr(f, p, "tsbrdf:param"),
                               slice ? "theta_d = (y + 0.5) / H * 90 deg"
                                     : "(u, v) = (2 (x + 0.5) / N - 1, 1 - 2 (y + 0.5) / N)"));
        if (slice) {
            assert_true(exr_double_attr(f, p, "tsbrdf:phi_d_deg") == angles[p]);
            assert_string_equal(exr_string_attr(f, p, "tsbrdf:spacing"),
                                square ? "square" : "linear");
        } else {
            assert_true(exr_double_attr(f, p, "tsbrdf:psi_deg") == angles[p]);
        }
        assert_true(exr_double_attr(f, p, "tsbrdf:c_per_deg") == m->mat.c);
        assert_true(exr_double_attr(f, p, "tsbrdf:facet_norm_sr") == m->norm);
        assert_rgb_attr(f, p, "tsbrdf:n", m->mat.n);
        assert_rgb_attr(f, p, "tsbrdf:k", m->mat.k);
        assert_rgb_attr(f, p, "tsbrdf:rho_d_per_sr", m->mat.rho_d);
        assert_rgb_attr(f, p, "tsbrdf:s_per_sr", m->mat.s);
        assert_string_equal(exr_string_attr(f, p, "tsbrdf:effects"), effects);
        assert_string_equal(exr_string_attr(f, p, "tsbrdf:path"),
                            m->path == TSB_PATH_PAPER ? "paper" : "vector");
        assert_string_equal(exr_string_attr(f, p, "tsbrdf:version"), tsb_version());
    }
}

static void test_lobes_float_file(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 10.0, 45.0, 47.5, 75.0, 0.0 };
    static const char *const names[] = { "psi_10", "psi_45", "psi_47.5", "psi_75",
                                         "psi_0" };
    tsb_model m;
    tsb_exr_options o;
    tsb_diag diag;
    exr_file_data d;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    memset(&o, 0, sizeof o);
    o.width = 37; /* odd: the centre column is u = 0 */
    assert_int_equal(tsb_lobes_write(&m, psi, 5, &o, f->out, &diag), TSB_OK);
    assert_string_equal(diag.message, "");
    assert_int_equal(count_entries(f->dir), 1);
    exr_file_read(f->out, &d);
    assert_int_equal(d.part_count, 5);
    for (int p = 0; p < 5; ++p) {
        assert_string_equal(d.parts[p].name, names[p]);
        assert_int_equal(d.parts[p].compression, EXR_COMPRESSION_NONE);
    }
    check_pixels(&d, &m, psi, 0, 37, 37, 0, EXR_PIXEL_FLOAT);
    check_attributes(&d, &m, psi, 0, 0);
    exr_file_free(&d);
}

static void test_lobes_default_size(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 60.0 };
    tsb_model m;
    exr_file_data d;
    preset_model(&m, "paper-al");
    assert_int_equal(tsb_lobes_write(&m, psi, 1, NULL, f->out, NULL), TSB_OK);
    exr_file_read(f->out, &d);
    assert_int_equal(d.part_count, 1);
    assert_int_equal(d.parts[0].width, TSB_EXR_DEFAULT_SIZE);
    assert_int_equal(d.parts[0].height, TSB_EXR_DEFAULT_SIZE);
    check_pixels(&d, &m, psi, 0, 256, 256, 0, EXR_PIXEL_FLOAT);
    exr_file_free(&d);
}

/* The paper path through the writer: the same pixels as the pixel
 * function (which goes through tsb_eval()), and "paper" in the header. */
static void test_paper_path_file(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 25.0, 70.0 }, phi[] = { 45.0 };
    tsb_model m;
    tsb_exr_options o;
    exr_file_data d;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_PAPER);
    memset(&o, 0, sizeof o);
    o.width = 24;
    o.threads = 2;
    assert_int_equal(tsb_lobes_write(&m, psi, 2, &o, f->out, NULL), TSB_OK);
    exr_file_read(f->out, &d);
    check_pixels(&d, &m, psi, 0, 24, 24, 0, EXR_PIXEL_FLOAT);
    check_attributes(&d, &m, psi, 0, 0);
    exr_file_free(&d);
    assert_int_equal(tsb_slices_write(&m, phi, 1, &o, f->out, NULL), TSB_OK);
    exr_file_read(f->out, &d);
    check_pixels(&d, &m, phi, 1, 24, 24, 0, EXR_PIXEL_FLOAT);
    exr_file_free(&d);
}

/* HALF: the nearest half of each value, one rounding from the double;
 * values beyond the largest half hold the largest half, 65504 (a large
 * specular level): a file never holds inf, as rho never is. */
static void test_lobes_half_file(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 30.0, 80.0 };
    tsb_model m;
    tsb_material mat;
    tsb_exr_options o;
    exr_file_data d;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    mat = m.mat;
    mat.s[0] = 3e5; /* the peak of R above 65504 */
    mat.rho_d[2] = 1e-6; /* B near and below 2^-14: subnormal halves */
    mat.s[2] = 1e-5;
    assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_VECTOR), TSB_OK);
    memset(&o, 0, sizeof o);
    o.width = 48;
    o.pixel = TSB_EXR_HALF;
    o.compression = TSB_EXR_ZIP;
    assert_int_equal(tsb_lobes_write(&m, psi, 2, &o, f->out, NULL), TSB_OK);
    exr_file_read(f->out, &d);
    check_pixels(&d, &m, psi, 0, 48, 48, 0, EXR_PIXEL_HALF);
    int inf = 0, clipped = 0, finite_big = 0, subnormal = 0;
    for (int p = 0; p < 2; ++p) {
        const exr_part_data *q = &d.parts[p];
        int r = exr_channel(q, "R"), b = exr_channel(q, "B");
        for (size_t i = 0; i < 48u * 48u; ++i) {
            double v = exr_value(q, r, i);
            if (isinf(v)) inf++;
            if (v == 65504.0) clipped++;
            else if (v > 1000.0) finite_big++;
            uint32_t hb = q->bits[b][i];
            if (hb != 0 && (hb & 0x7c00u) == 0) subnormal++;
        }
    }
    assert_int_equal(inf, 0);
    assert_true(clipped > 0);
    assert_true(finite_big > 0);
    assert_true(subnormal > 0);
    exr_file_free(&d);
}

static void test_slices_file(void **state)
{
    fixture *f = *state;
    static const double phi[] = { 90.0, 0.0, 180.0, 12.25 };
    static const char *const names[] = { "phid_90", "phid_0", "phid_180", "phid_12.25" };
    tsb_model m;
    tsb_exr_options o;
    exr_file_data d;
    make_model(&m, TSB_EFFECT_FRESNEL | TSB_EFFECT_MASKING, TSB_PATH_VECTOR);
    for (int square = 0; square < 2; ++square) {
        memset(&o, 0, sizeof o);
        o.width = 45;
        o.height = 31;
        o.square_theta_h = square;
        o.compression = square ? TSB_EXR_PIZ : TSB_EXR_RLE;
        assert_int_equal(tsb_slices_write(&m, phi, 4, &o, f->out, NULL), TSB_OK);
        exr_file_read(f->out, &d);
        assert_int_equal(d.part_count, 4);
        for (int p = 0; p < 4; ++p) assert_string_equal(d.parts[p].name, names[p]);
        check_pixels(&d, &m, phi, 1, 45, 31, square, EXR_PIXEL_FLOAT);
        check_attributes(&d, &m, phi, 1, square);
        exr_file_free(&d);
    }
    /* Height 0 means W x W. */
    memset(&o, 0, sizeof o);
    o.width = 20;
    assert_int_equal(tsb_slices_write(&m, phi, 1, &o, f->out, NULL), TSB_OK);
    exr_file_read(f->out, &d);
    assert_int_equal(d.parts[0].width, 20);
    assert_int_equal(d.parts[0].height, 20);
    exr_file_free(&d);
    assert_int_equal(count_entries(f->dir), 1);
}

/* Every compression gives the same pixels (all are lossless), with the
 * scanlines per chunk OpenEXR defines for it. */
static void test_compressions_lossless(void **state)
{
    fixture *f = *state;
    static const tsb_exr_compression comps[] = { TSB_EXR_NONE, TSB_EXR_RLE, TSB_EXR_ZIPS,
                                                 TSB_EXR_ZIP, TSB_EXR_PIZ };
    static const exr_compression_t theirs[] = {
        EXR_COMPRESSION_NONE, EXR_COMPRESSION_RLE, EXR_COMPRESSION_ZIPS,
        EXR_COMPRESSION_ZIP, EXR_COMPRESSION_PIZ };
    static const int lines[] = { 1, 1, 1, 16, 32 };
    static const double psi[] = { 20.0, 70.0 };
    tsb_model m;
    preset_model(&m, "paper-mgo");
    for (int half = 0; half < 2; ++half) {
        for (size_t c = 0; c < 5; ++c) {
            tsb_exr_options o;
            exr_file_data d;
            memset(&o, 0, sizeof o);
            o.width = 50; /* not a multiple of 16 or 32: a short last chunk */
            o.compression = comps[c];
            o.pixel = half ? TSB_EXR_HALF : TSB_EXR_FLOAT;
            o.threads = 2;
            assert_int_equal(tsb_lobes_write(&m, psi, 2, &o, f->out, NULL), TSB_OK);
            exr_file_read(f->out, &d);
            assert_int_equal(d.parts[1].compression, theirs[c]);
            assert_int_equal(d.parts[1].lines, lines[c]);
            check_pixels(&d, &m, psi, 0, 50, 50, 0,
                         half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT);
            exr_file_free(&d);
        }
    }
}

/* The file is the same byte for byte for every thread count and run. */
static void test_byte_identical_across_threads(void **state)
{
    fixture *f = *state;
    static const int threads[] = { 1, 2, 3, 8, 0 };
    static const tsb_exr_compression comps[] = { TSB_EXR_NONE, TSB_EXR_ZIP, TSB_EXR_PIZ };
    double psi[12];
    tsb_model m;
    for (int i = 0; i < 12; ++i) psi[i] = 7.0 * i + 0.5;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    for (size_t c = 0; c < 3; ++c) {
        for (int slice = 0; slice < 2; ++slice) {
            char *first = NULL;
            size_t first_n = 0;
            for (size_t t = 0; t < sizeof threads / sizeof *threads; ++t) {
                for (int run = 0; run < 2; ++run) {
                    tsb_exr_options o;
                    memset(&o, 0, sizeof o);
                    o.width = 40;
                    o.compression = comps[c];
                    o.threads = threads[t];
                    if (slice)
                        assert_int_equal(tsb_slices_write(&m, psi, 12, &o, f->out, NULL),
                                         TSB_OK);
                    else
                        assert_int_equal(tsb_lobes_write(&m, psi, 12, &o, f->out, NULL),
                                         TSB_OK);
                    size_t n;
                    char *data = read_whole(f->out, &n);
                    if (!first) {
                        first = data;
                        first_n = n;
                        continue;
                    }
                    assert_int_equal(n, first_n);
                    assert_memory_equal(data, first, n);
                    free(data);
                }
            }
            free(first);
        }
    }
}

/* Each bad input is reported before any file exists: the directory stays
 * as it was and an existing target is untouched. */
static void test_bad_input(void **state)
{
    fixture *f = *state;
    tsb_model m, bad;
    tsb_exr_options o;
    tsb_diag diag;
    double psi[TSB_EXR_MAX_PARTS + 1];
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    for (int i = 0; i <= TSB_EXR_MAX_PARTS; ++i) psi[i] = i * (89.0 / TSB_EXR_MAX_PARTS);
    write_file(f->other, "old\n", 4);

#define EXPECT(st, needle, call)                                              \
    do {                                                                      \
        strcpy(diag.message, "junk");                                         \
        assert_int_equal((call), (st));                                       \
        if ((needle)[0]) assert_non_null(strstr(diag.message, (needle)));     \
        assert_int_equal(count_entries(f->dir), 1);                           \
        assert_file_is(f->other, "old\n");                                    \
    } while (0)

    memset(&o, 0, sizeof o);
    EXPECT(TSB_ERR_NULL, "", tsb_lobes_write(NULL, psi, 1, &o, f->other, &diag));
    EXPECT(TSB_ERR_NULL, "", tsb_lobes_write(&m, NULL, 1, &o, f->other, &diag));
    EXPECT(TSB_ERR_NULL, "", tsb_lobes_write(&m, psi, 1, &o, NULL, &diag));
    EXPECT(TSB_ERR_RANGE, "0 values of psi", tsb_lobes_write(&m, psi, 0, &o, f->other, &diag));
    EXPECT(TSB_ERR_RANGE, "1025 values", tsb_lobes_write(&m, psi, TSB_EXR_MAX_PARTS + 1, &o,
                                                         f->other, &diag));
    EXPECT(TSB_ERR_RANGE, "-1 values of phi_d", tsb_slices_write(&m, psi, -1, &o, f->other,
                                                                  &diag));
    static const double bad_psi[][2] = { { 90.0, 0 }, { -1e-300, 0 }, { NAN, 0 },
                                         { INFINITY, 0 }, { 89.99999999999999, 95 } };
    for (size_t i = 0; i < 5; ++i)
        EXPECT(TSB_ERR_RANGE, "out of range",
               tsb_lobes_write(&m, bad_psi[i], i == 4 ? 2 : 1, &o, f->other, &diag));
    EXPECT(TSB_ERR_RANGE, "95 is out of range: each psi must be in [0, 90) degrees",
           tsb_lobes_write(&m, bad_psi[4], 2, &o, f->other, &diag));
    static const double twice[] = { 10, 45, 60, 45 }, zeros[] = { 0.0, -0.0 },
                        alike[] = { 45.0, 45.0000001 }, phi_bad[] = { 180.5 };
    EXPECT(TSB_ERR_RANGE, "45 is given twice", tsb_lobes_write(&m, twice, 4, &o, f->other, &diag));
    EXPECT(TSB_ERR_RANGE, "same angle", tsb_lobes_write(&m, zeros, 2, &o, f->other, &diag));
    EXPECT(TSB_ERR_RANGE, "would both be part 'psi_45'",
           tsb_lobes_write(&m, alike, 2, &o, f->other, &diag));
    EXPECT(TSB_ERR_RANGE, "each phi_d must be in [0, 180]",
           tsb_slices_write(&m, phi_bad, 1, &o, f->other, &diag));
    EXPECT(TSB_ERR_RANGE, "is given twice", tsb_slices_write(&m, twice, 4, &o, f->other, &diag));

    /* Options. */
    static const double one[] = { 45.0 };
    o.width = -1;
    EXPECT(TSB_ERR_RANGE, "image size", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.width = TSB_EXR_MAX_SIZE + 1;
    EXPECT(TSB_ERR_RANGE, "image size", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.width = 8;
    o.height = 8;
    EXPECT(TSB_ERR_RANGE, "height", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.height = TSB_EXR_MAX_SIZE + 1;
    EXPECT(TSB_ERR_RANGE, "image size", tsb_slices_write(&m, one, 1, &o, f->other, &diag));
    o.height = 0;
    o.square_theta_h = 1;
    EXPECT(TSB_ERR_RANGE, "square_theta_h", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.square_theta_h = 0;
    o.pixel = (tsb_exr_pixel)2;
    EXPECT(TSB_ERR_RANGE, "pixel type", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.pixel = TSB_EXR_FLOAT;
    o.compression = (tsb_exr_compression)5; /* PXR24 in OpenEXR: lossy */
    EXPECT(TSB_ERR_RANGE, "compression", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.compression = (tsb_exr_compression)-1;
    EXPECT(TSB_ERR_RANGE, "compression", tsb_slices_write(&m, one, 1, &o, f->other, &diag));
    o.compression = TSB_EXR_NONE;
    o.threads = -1;
    EXPECT(TSB_ERR_RANGE, "threads", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.threads = TSB_MAX_THREADS + 1;
    EXPECT(TSB_ERR_RANGE, "threads", tsb_lobes_write(&m, one, 1, &o, f->other, &diag));
    o.threads = 0;
    bad = m;
    bad.path = (tsb_path)9;
    EXPECT(TSB_ERR_RANGE, "tsb_model_init", tsb_lobes_write(&bad, one, 1, &o, f->other, &diag));
#undef EXPECT
    /* The largest count and size are accepted (a 1 x 1 image each). */
    o.width = 1;
    assert_int_equal(tsb_lobes_write(&m, psi, TSB_EXR_MAX_PARTS, &o, f->out, NULL), TSB_OK);
    exr_file_data d;
    exr_file_read(f->out, &d);
    assert_int_equal(d.part_count, TSB_EXR_MAX_PARTS);
    exr_file_free(&d);
}

/* A path that cannot be written: TSB_ERR_IO naming it; nothing is left. */
static void test_unwritable(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 45.0 };
    char file[700], below[800];
    tsb_model m;
    tsb_diag diag;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    assert_int_equal(tsb_lobes_write(&m, psi, 1, NULL, "/nonexistent-dir/x.exr", &diag),
                     TSB_ERR_IO);
    assert_non_null(strstr(diag.message, "/nonexistent-dir/x.exr"));
    snprintf(file, sizeof file, "%s/file", f->dir);
    snprintf(below, sizeof below, "%s/x.exr", file);
    write_file(file, "keep\n", 5);
    assert_int_equal(tsb_slices_write(&m, psi, 1, NULL, below, &diag), TSB_ERR_IO);
    assert_non_null(strstr(diag.message, "x.exr"));
    assert_int_equal(count_entries(f->dir), 1);
    assert_file_is(file, "keep\n");
    /* A directory as the target is not replaced. */
    assert_int_equal(mkdir(f->out, 0755), 0);
    assert_int_equal(tsb_lobes_write(&m, psi, 1, NULL, f->out, &diag), TSB_ERR_IO);
    assert_int_equal(count_entries(f->dir), 2);
    assert_int_equal(count_entries(f->out), 0);
}

/* A device as the target (/dev/full) is refused before anything is
 * written: renaming over it would replace the device node. */
static void test_device_target(void **state)
{
    (void)state;
    static const double psi[] = { 45.0 };
    tsb_model m;
    tsb_diag diag;
    if (access("/dev/full", W_OK) != 0) {
        print_message("no /dev/full: skipped\n");
        return;
    }
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    assert_int_equal(tsb_lobes_write(&m, psi, 1, NULL, "/dev/full", &diag), TSB_ERR_IO);
    assert_non_null(strstr(diag.message, "/dev/full"));
}

typedef struct progress_log {
    int calls;
    int stop_at;      /* cancel on this call (1-based); 0: never */
    double last;
    int monotone;
} progress_log;

static int on_progress(void *user, double fraction)
{
    progress_log *p = user;
    p->calls++;
    if (!(fraction > p->last) || fraction > 1.0) p->monotone = 0;
    p->last = fraction;
    return p->stop_at && p->calls >= p->stop_at;
}

static void test_progress_and_cancel(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 10, 20, 30, 40, 50, 60 };
    tsb_model m;
    tsb_exr_options o;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    memset(&o, 0, sizeof o);
    o.width = 33;
    o.compression = TSB_EXR_ZIP; /* 3 chunks a part */
    o.threads = 2;
    progress_log p = { 0, 0, 0.0, 1 };
    o.progress = on_progress;
    o.progress_user = &p;
    assert_int_equal(tsb_lobes_write(&m, psi, 6, &o, f->out, NULL), TSB_OK);
    assert_true(p.monotone);
    assert_true(p.last == 1.0);
    assert_int_equal(p.calls, 18);

    /* A cancel at any point, the last call included, leaves nothing and
     * keeps the file that was there. */
    static const int stops[] = { 1, 2, 9, 18 };
    for (size_t s = 0; s < 4; ++s) {
        for (int slice = 0; slice < 2; ++slice) {
            size_t n0, n1;
            char *before = read_whole(f->out, &n0);
            progress_log q = { 0, stops[s], 0.0, 1 };
            o.progress_user = &q;
            tsb_diag diag;
            tsb_status st = slice ? tsb_slices_write(&m, psi, 6, &o, f->out, &diag)
                                  : tsb_lobes_write(&m, psi, 6, &o, f->out, &diag);
            assert_int_equal(st, TSB_ERR_CANCELLED);
            assert_int_equal(q.calls, stops[s]); /* no call after the cancel */
            assert_int_equal(count_entries(f->dir), 1);
            char *after = read_whole(f->out, &n1);
            assert_int_equal(n0, n1);
            assert_memory_equal(before, after, n0);
            free(before);
            free(after);
        }
    }
    /* And a new file is not created. */
    progress_log q = { 0, 3, 0.0, 1 };
    o.progress_user = &q;
    assert_int_equal(tsb_lobes_write(&m, psi, 6, &o, f->other, NULL), TSB_ERR_CANCELLED);
    assert_int_equal(count_entries(f->dir), 1);
}

/* A file another program can take apart: the expected size of an
 * uncompressed FLOAT file, from the layout of formats/exr-lobes.md. */
static void test_uncompressed_size(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 10, 45, 60, 75 };
    tsb_model m;
    tsb_exr_options o;
    make_model(&m, TSB_EFFECTS_ALL, TSB_PATH_VECTOR);
    memset(&o, 0, sizeof o);
    o.width = 64;
    assert_int_equal(tsb_lobes_write(&m, psi, 4, &o, f->out, NULL), TSB_OK);
    long size = file_size(f->out);
    /* Pixel data: 4 parts x 64 chunks x (12 bytes of chunk header + 64 x
     * 4 x 4 bytes), and the offset tables, 8 bytes per chunk. The header is
     * what remains. */
    long data = 4L * 64 * (12 + 64 * 16) + 4L * 64 * 8;
    assert_true(size > data);
    assert_true(size - data < 4 * 2048);
}

#define F(name) cmocka_unit_test_setup_teardown(name, setup, teardown)

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lobe_pixels_match_vector_api),
        cmocka_unit_test(test_lobe_pixel_on_the_horizon),
        cmocka_unit_test(test_slice_pixels_match_vector_api),
        cmocka_unit_test(test_slice_edges_from_angles),
        cmocka_unit_test(test_slice_phi_d_90_all_valid),
        cmocka_unit_test(test_paper_path_pixels),
        cmocka_unit_test(test_pixel_bad_input),
        F(test_lobes_float_file),
        F(test_lobes_default_size),
        F(test_paper_path_file),
        F(test_lobes_half_file),
        F(test_slices_file),
        F(test_compressions_lossless),
        F(test_byte_identical_across_threads),
        F(test_bad_input),
        F(test_unwritable),
        F(test_device_target),
        F(test_progress_and_cancel),
        F(test_uncompressed_size),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
