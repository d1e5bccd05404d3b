/* test_rgl.c - RGL .bsdf files: tsb_rgl_bake_file and their description by
 * tsb_info_read.
 *
 * The files are parsed here with a reader of our own (the container of
 * formats/rgl-bsdf.md), and every rgb node is recomputed from tsb_eval on
 * the node's directions and the file's own ndf and sigma, as Mitsuba
 * interpolates them: the stored value must be that within float rounding.
 * Then: the same bytes for every thread count, progress and cancel, the
 * options, and the inspector on truncated and corrupted copies. Mitsuba
 * itself reads the files in tests/io/rgl_mitsuba.py. */
#include "tsb_files.h"

#include <tsbrdf.h>
#include "inspect.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[512];

static const char *path_in(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", dir, name);
    return buf;
}

static void model_of(const char *name, double c, tsb_path path, tsb_model *m)
{
    const tsb_preset *p = tsb_preset_find(name);
    tsb_material mat;
    assert_non_null(p);
    assert_int_equal(tsb_preset_material(p, &mat), TSB_OK);
    if (c >= 0.0) {
        mat.c = c;
        assert_int_equal(tsb_material_set_specular(&mat, p->spec_mode,
                                                   p->spec_value), TSB_OK);
    }
    assert_int_equal(tsb_model_init(m, &mat, path), TSB_OK);
}

static void bake(const tsb_model *m, int T, int N, int threads,
                 const char *path)
{
    tsb_rgl_options o;
    tsb_diag d;
    memset(&o, 0, sizeof o);
    o.theta_count = T;
    o.grid = N;
    o.threads = threads;
    tsb_status st = tsb_rgl_bake_file(m, &o, path, &d);
    if (st != TSB_OK) print_error("%s\n", d.message);
    assert_int_equal(st, TSB_OK);
}

/* ------------------------------------------------------------------ */
/* A reader of our own.                                                */
/* ------------------------------------------------------------------ */

typedef struct field {
    char name[32];
    int dtype, ndim;
    uint64_t shape[8], offset, count;
    size_t name_at; /* byte of the name, for the corruption tests */
    size_t dtype_at, offset_at, shape_at;
} field;

typedef struct tfile {
    unsigned char *data;
    size_t size, header_end;
    int count;
    field f[16];
} tfile;

static uint64_t le(const unsigned char *p, int n)
{
    uint64_t v = 0;
    for (int b = n - 1; b >= 0; --b) v = v << 8 | p[b];
    return v;
}

static void parse(tfile *t, const char *path)
{
    t->data = (unsigned char *)read_whole(path, &t->size);
    assert_true(t->size > 18);
    assert_memory_equal(t->data, "tensor_file", 12);
    assert_int_equal(t->data[12], 1);
    assert_int_equal(t->data[13], 0);
    t->count = (int)le(t->data + 14, 4);
    assert_int_equal(t->count, 9);
    size_t p = 18;
    for (int i = 0; i < t->count; ++i) {
        field *f = &t->f[i];
        size_t len = (size_t)le(t->data + p, 2);
        assert_true(len < sizeof f->name);
        f->name_at = p + 2;
        memcpy(f->name, t->data + p + 2, len);
        f->name[len] = '\0';
        p += 2 + len;
        f->ndim = (int)le(t->data + p, 2);
        f->dtype_at = p + 2;
        f->dtype = t->data[p + 2];
        f->offset_at = p + 3;
        f->offset = le(t->data + p + 3, 8);
        f->shape_at = p + 11;
        p += 11;
        f->count = 1;
        for (int d = 0; d < f->ndim; ++d, p += 8) {
            f->shape[d] = le(t->data + p, 8);
            f->count *= f->shape[d];
        }
    }
    t->header_end = p;
}

static const field *get(const tfile *t, const char *name)
{
    for (int i = 0; i < t->count; ++i)
        if (strcmp(t->f[i].name, name) == 0) return &t->f[i];
    fail_msg("no field %s", name);
    return NULL;
}

static float f32(const tfile *t, const field *f, size_t i)
{
    uint32_t u = (uint32_t)le(t->data + f->offset + 4 * i, 4);
    float v;
    memcpy(&v, &u, 4);
    return v;
}

/* Mitsuba's Marginal2D interpolation of a row of n at u. */
static double interp_row(const tfile *t, const field *f, int n, double u)
{
    double x = u * (n - 1);
    int i = (int)x;
    if (i >= n - 1) return f32(t, f, (size_t)n - 1);
    double w = x - i;
    return (1.0 - w) * f32(t, f, (size_t)i) + w * f32(t, f, (size_t)i + 1);
}

/* ------------------------------------------------------------------ */
/* The layout.                                                         */
/* ------------------------------------------------------------------ */

static void test_layout(void **state)
{
    char path[600];
    tsb_model m;
    tfile t;
    (void)state;
    model_of("paper-al", -1.0, TSB_PATH_VECTOR, &m);
    path_in(path, sizeof path, "layout.bsdf");
    bake(&m, 5, 12, 0, path);
    parse(&t, path);
    static const char *const names[9] = {"description", "jacobian", "phi_i",
        "theta_i", "ndf", "sigma", "vndf", "luminance", "rgb"};
    static const int ndims[9] = {1, 1, 1, 1, 2, 2, 4, 4, 5};
    uint64_t end = t.header_end;
    for (int i = 0; i < 9; ++i) {
        const field *f = &t.f[i];
        assert_string_equal(f->name, names[i]);
        assert_int_equal(f->ndim, ndims[i]);
        assert_int_equal(f->dtype, i < 2 ? 1 : 10);
        assert_int_equal(f->offset % 8, 0);
        assert_true(f->offset >= end && f->offset < end + 8); /* packed */
        end = f->offset + f->count * (i < 2 ? 1u : 4u);
    }
    assert_int_equal(end, t.size);
    const field *rgb = get(&t, "rgb"), *lum = get(&t, "luminance");
    const uint64_t want_rgb[5] = {1, 5, 3, 12, 12}, want_lum[4] = {1, 5, 12, 12};
    assert_memory_equal(rgb->shape, want_rgb, sizeof want_rgb);
    assert_memory_equal(lum->shape, want_lum, sizeof want_lum);
    assert_int_equal(get(&t, "vndf")->shape[1], 5);
    assert_int_equal(get(&t, "ndf")->shape[0], 2);
    assert_int_equal(get(&t, "ndf")->shape[1], 4096);
    assert_int_equal(t.data[get(&t, "jacobian")->offset], 1);
    assert_true(f32(&t, get(&t, "phi_i"), 0) == 0.0f);
    const field *desc = get(&t, "description");
    char *text = calloc(1, (size_t)desc->count + 1);
    memcpy(text, t.data + desc->offset, (size_t)desc->count);
    assert_non_null(strstr(text, "Torrance-Sparrow"));
    assert_non_null(strstr(text, tsb_version()));
    assert_non_null(strstr(text, "c = 0.05 per degree"));
    free(text);
    /* theta_i: 0 to 89.9 deg, increasing, steps shrinking toward grazing */
    const field *th = get(&t, "theta_i");
    assert_true(f32(&t, th, 0) == 0.0f);
    assert_true(f32(&t, th, 4) == (float)(89.9 * M_PI / 180.0));
    for (int i = 1; i < 4; ++i)
        assert_true(f32(&t, th, (size_t)i + 1) - f32(&t, th, (size_t)i) <
                    f32(&t, th, (size_t)i) - f32(&t, th, (size_t)i - 1));
    /* sigma = max(cos theta, 1e-4) on both rows; vndf constant */
    const field *sg = get(&t, "sigma");
    for (int k = 0; k < 4096; k += 7) {
        double u = k / 4095.0, c = cos(M_PI / 2 * u * u);
        assert_close(f32(&t, sg, (size_t)k), c > 1e-4 ? c : 1e-4, 1e-6, 0.0);
        assert_true(f32(&t, sg, (size_t)k) == f32(&t, sg, 4096u + k));
    }
    for (size_t k = 0; k < get(&t, "vndf")->count; ++k)
        assert_true(f32(&t, get(&t, "vndf"), k) == 1.0f);
    /* every value finite and >= 0; rows j and N-1-j equal; luminance 0 at
     * the pole columns */
    for (size_t k = 0; k < rgb->count; ++k) {
        float v = f32(&t, rgb, k);
        assert_true(isfinite(v) && v >= 0.0f);
        size_t i = k % 12, j = k / 12 % 12, rest = k / 144;
        assert_true(v == f32(&t, rgb, rest * 144 + (11 - j) * 12 + i));
    }
    for (size_t k = 0; k < lum->count; ++k) {
        float v = f32(&t, lum, k);
        assert_true(isfinite(v) && v >= 0.0f);
        if (k % 12 < 2) assert_true(v == 0.0f);
    }
    free(t.data);
    unlink(path);
}

/* Every rgb node against tsb_eval on its directions: f cos(theta_light)
 * 4 sigma / ndf, 0 below the horizon. */
static void check_values(const tsb_model *m, int T, int N, double tol)
{
    char path[600];
    tfile t;
    path_in(path, sizeof path, "values.bsdf");
    bake(m, T, N, 0, path);
    parse(&t, path);
    const field *rgb = get(&t, "rgb"), *th = get(&t, "theta_i"),
                *ndf = get(&t, "ndf"), *sg = get(&t, "sigma");
    double worst = 0.0;
    for (int a = 0; a < T; ++a) {
        double ti = f32(&t, th, (size_t)a);
        double s4 = 4.0 * interp_row(&t, sg, 4096, sqrt(ti * 2.0 / M_PI));
        tsb_vec3 v = {sin(ti), 0.0, cos(ti)};
        for (int j = 0; j < N; ++j) {
            double ph = (2.0 * j / (N - 1) - 1.0) * M_PI;
            for (int i = 0; i < N; ++i) {
                double u = (double)i / (N - 1), tm = M_PI / 2 * u * u;
                tsb_vec3 h = {sin(tm) * cos(ph), sin(tm) * sin(ph), cos(tm)};
                double d = h.x * v.x + h.y * v.y + h.z * v.z;
                tsb_vec3 l = {2 * d * h.x - v.x, 2 * d * h.y - v.y,
                              2 * d * h.z - v.z};
                double rho[3] = {0, 0, 0};
                if (d > 0.0 && l.z > 1e-12) tsb_eval(m, l, v, rho);
                double nd = interp_row(&t, ndf, 4096, u);
                for (int c = 0; c < 3; ++c) {
                    double want = l.z > 1e-12 && d > 0 ? rho[c] * l.z * s4 / nd : 0.0;
                    double got = f32(&t, rgb, (((size_t)a * 3 + c) * N + j) * N + i);
                    double err = fabs(got - want) / (fabs(want) + 1e-30);
                    if (want == 0.0) {
                        /* grazing by rounding: either side is fine */
                        if (got != 0.0 && fabs(l.z) > 1e-9) err = 1.0;
                        else err = 0.0;
                    }
                    if (err > worst) worst = err;
                    if (err > tol) {
                        print_error("slice %d node (%d, %d) ch %d: %.9g, want "
                                    "%.9g\n", a, i, j, c, got, want);
                        fail();
                    }
                }
            }
        }
    }
    print_message("worst relative difference %.3g (%d x %d^2)\n", worst, T, N);
    free(t.data);
    unlink(path);
}

static void test_values(void **state)
{
    tsb_model m;
    (void)state;
    for (size_t p = 0; p < tsb_preset_count(); ++p) {
        model_of(tsb_preset_at(p)->name, -1.0, TSB_PATH_VECTOR, &m);
        check_values(&m, 6, 40, 1e-6);
    }
    model_of("gold", 0.5, TSB_PATH_VECTOR, &m);
    check_values(&m, 6, 40, 1e-6);
    model_of("paper-al", 0.02, TSB_PATH_VECTOR, &m);
    check_values(&m, 6, 40, 1e-6);
    /* the paper path evaluates each node with tsb_eval; an index with
     * k = 0 and n < 1 has F evaluated per node too */
    model_of("paper-mgo", -1.0, TSB_PATH_PAPER, &m);
    check_values(&m, 4, 24, 1e-6);
    tsb_material mat = m.mat;
    mat.n[0] = 0.5;
    mat.k[0] = 0.0;
    assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_VECTOR), TSB_OK);
    check_values(&m, 4, 24, 1e-6);
}

/* ------------------------------------------------------------------ */
/* Threads, progress, cancel, options.                                 */
/* ------------------------------------------------------------------ */

static void test_threads_identical(void **state)
{
    char a[600], b[600];
    tsb_model m;
    size_t na, nb;
    (void)state;
    model_of("copper", -1.0, TSB_PATH_VECTOR, &m);
    path_in(a, sizeof a, "t1.bsdf");
    path_in(b, sizeof b, "tn.bsdf");
    bake(&m, 17, 33, 1, a);
    char *da = read_whole(a, &na);
    for (int threads = 2; threads <= 5; threads += 3) {
        bake(&m, 17, 33, threads, b);
        char *db = read_whole(b, &nb);
        assert_int_equal(na, nb);
        assert_memory_equal(da, db, na);
        free(db);
    }
    free(da);
    unlink(a);
    unlink(b);
}

typedef struct progress_log {
    int calls, stop_at;
    double last;
    int monotonic;
} progress_log;

static int on_progress(void *user, double fraction)
{
    progress_log *p = user;
    if (fraction < p->last || fraction < 0.0 || fraction > 1.0) p->monotonic = 0;
    p->last = fraction;
    return ++p->calls == p->stop_at;
}

static void test_progress_cancel(void **state)
{
    char path[600];
    tsb_model m;
    tsb_rgl_options o;
    tsb_diag d;
    (void)state;
    model_of("gold", -1.0, TSB_PATH_VECTOR, &m);
    path_in(path, sizeof path, "cancel.bsdf");
    int before = count_entries(dir);
    memset(&o, 0, sizeof o);
    o.theta_count = 12;
    o.grid = 16;
    o.progress = on_progress;
    progress_log log = {0, 0, 0.0, 1};
    o.progress_user = &log;
    assert_int_equal(tsb_rgl_bake_file(&m, &o, path, &d), TSB_OK);
    assert_int_equal(log.calls, 12);
    assert_true(log.monotonic && log.last == 1.0);
    size_t n;
    char *old = read_whole(path, &n);
    for (int stop = 1; stop <= 12; stop += 11) {
        progress_log c = {0, stop, 0.0, 1};
        o.progress_user = &c;
        o.grid = 20; /* a different file: it must not replace the old one */
        assert_int_equal(tsb_rgl_bake_file(&m, &o, path, &d), TSB_ERR_CANCELLED);
        assert_int_equal(count_entries(dir), before + 1);
        size_t n2;
        char *now = read_whole(path, &n2);
        assert_int_equal(n, n2);
        assert_memory_equal(old, now, n);
        free(now);
    }
    free(old);
    unlink(path);
    assert_int_equal(count_entries(dir), before);
}

static void test_options(void **state)
{
    char path[600];
    tsb_model m;
    tsb_rgl_options o;
    tsb_diag d;
    (void)state;
    model_of("paper-al", -1.0, TSB_PATH_VECTOR, &m);
    path_in(path, sizeof path, "options.bsdf");
    int before = count_entries(dir);
    const int bad[][3] = {{1, 0, 0}, {-1, 0, 0}, {TSB_RGL_MAX_THETA + 1, 0, 0},
                          {0, 1, 0}, {0, -3, 0}, {0, TSB_RGL_MAX_GRID + 1, 0},
                          {0, 0, -1}, {0, 0, TSB_MAX_THREADS + 1}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        memset(&o, 0, sizeof o);
        o.theta_count = bad[k][0];
        o.grid = bad[k][1];
        o.threads = bad[k][2];
        assert_int_equal(tsb_rgl_bake_file(&m, &o, path, &d), TSB_ERR_RANGE);
    }
    assert_int_equal(count_entries(dir), before);
    assert_int_equal(tsb_rgl_bake_file(NULL, NULL, path, &d), TSB_ERR_NULL);
    assert_int_equal(tsb_rgl_bake_file(&m, NULL, NULL, &d), TSB_ERR_NULL);
    tsb_model broken = m;
    broken.fresnel_src[2] = 7;
    assert_int_equal(tsb_rgl_bake_file(&broken, NULL, path, &d), TSB_ERR_RANGE);
    char missing[700];
    snprintf(missing, sizeof missing, "%s/no/such/dir/x.bsdf", dir);
    assert_int_equal(tsb_rgl_bake_file(&m, NULL, missing, &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "no/such/dir"));
    /* the defaults: 64 x 160^2 */
    assert_int_equal(tsb_rgl_bake_file(&m, NULL, path, NULL), TSB_OK);
    tfile t;
    parse(&t, path);
    assert_int_equal(get(&t, "rgb")->shape[1], TSB_RGL_DEFAULT_THETA);
    assert_int_equal(get(&t, "rgb")->shape[4], TSB_RGL_DEFAULT_GRID);
    free(t.data);
    unlink(path);
}

/* ------------------------------------------------------------------ */
/* tsb_info_read.                                                      */
/* ------------------------------------------------------------------ */

static void assert_fails(const char *path, const char *needle)
{
    tsb_info *info = (tsb_info *)&info;
    tsb_diag d;
    tsb_status st = tsb_info_read(path, &info, &d);
    if (st != TSB_ERR_FORMAT || (needle && !strstr(d.message, needle))) {
        print_error("status %d, expected FORMAT with \"%s\": %s\n", (int)st,
                    needle ? needle : "", d.message);
        fail();
    }
    assert_null(info);
    assert_non_null(strstr(d.message, path));
}

static void test_info(void **state)
{
    char path[600];
    tsb_model m;
    tsb_info *info;
    tsb_diag d;
    (void)state;
    model_of("gold", -1.0, TSB_PATH_VECTOR, &m);
    path_in(path, sizeof path, "info.bsdf");
    bake(&m, 3, 8, 0, path);
    assert_int_equal(tsb_info_read(path, &info, &d), TSB_OK);
    assert_int_equal(info->kind, TSB_INFO_RGL);
    assert_int_equal(info->file_size, file_size(path));
    assert_int_equal(info->dims[1], 3);
    assert_int_equal(info->dims[2], 8);
    assert_int_equal(info->part_count, 1);
    const tsb_info_part *p = &info->parts[0];
    assert_int_equal(p->channel_count, 9);
    assert_string_equal(p->channels[8].name, "rgb");
    assert_string_equal(p->channels[8].type, "float32");
    assert_int_equal(p->channels[8].count, 3 * 3 * 64);
    assert_int_equal(p->channels[8].negatives, 0);
    assert_int_equal(p->channels[8].nonfinite, 0);
    assert_true(p->channels[8].max > 0.0);
    assert_string_equal(p->channels[1].name, "jacobian");
    assert_true(p->channels[1].min == 1.0 && p->channels[1].max == 1.0);
    assert_string_equal(p->attrs[1].name, "description");
    assert_non_null(strstr(p->attrs[1].value, "\"Torrance-Sparrow"));
    assert_string_equal(p->attrs[10].name, "rgb");
    assert_string_equal(p->attrs[10].type, "float32[1, 3, 3, 8, 8]");
    tsb_info_free(info);
    unlink(path);
}

static void test_info_truncated(void **state)
{
    char path[600], cut[600];
    tsb_model m;
    tfile t;
    (void)state;
    model_of("paper-al", -1.0, TSB_PATH_VECTOR, &m);
    path_in(path, sizeof path, "full.bsdf");
    path_in(cut, sizeof cut, "cut.bsdf");
    bake(&m, 2, 4, 0, path);
    parse(&t, path);
    for (size_t len = 0; len < t.size; len += len < t.header_end + 64 ? 1 : 61) {
        write_file(cut, t.data, len);
        assert_fails(cut, len == 0 ? "empty" : "truncated");
    }
    write_file(cut, t.data, t.size - 1);
    assert_fails(cut, "field \"rgb\" ends at byte");
    free(t.data);
    unlink(cut);
    unlink(path);
}

/* One copy of the file with n bytes at `at` replaced. */
static void corrupt(const tfile *t, const char *path, size_t at,
                    const void *bytes, size_t n, const char *needle)
{
    unsigned char *copy = malloc(t->size);
    memcpy(copy, t->data, t->size);
    memcpy(copy + at, bytes, n);
    write_file(path, copy, t->size);
    free(copy);
    if (needle) assert_fails(path, needle);
}

static void test_info_corrupted(void **state)
{
    char path[600], bad[600];
    tsb_model m;
    tfile t;
    (void)state;
    model_of("paper-al", -1.0, TSB_PATH_VECTOR, &m);
    path_in(path, sizeof path, "good.bsdf");
    path_in(bad, sizeof bad, "bad.bsdf");
    bake(&m, 2, 4, 0, path);
    parse(&t, path);
    const field *rgb = get(&t, "rgb"), *lum = get(&t, "luminance");
    unsigned char b8[8];

    corrupt(&t, bad, 0, "tensor_filf", 11, "neither");
    corrupt(&t, bad, 12, "\2", 1, "version 2.0");
    corrupt(&t, bad, 14, "\0\0\0\0", 4, "0 fields");
    corrupt(&t, bad, 14, "\377\377\0\0", 4, "65535 fields");
    corrupt(&t, bad, 14, "\12\0\0\0", 4, "field 9"); /* 10 fields: the data read as a header */
    corrupt(&t, bad, rgb->dtype_at, "\14", 1, "unknown dtype 12");
    corrupt(&t, bad, rgb->dtype_at, "\0", 1, "unknown dtype 0");
    corrupt(&t, bad, rgb->dtype_at, "\13", 1, "\"rgb\" ends at byte"); /* float64: twice the bytes */
    corrupt(&t, bad, rgb->dtype_at, "\6", 1, "\"rgb\" is int32[1, 2, 3, 4, 4], Mitsuba");
    for (int k = 0; k < 8; ++k) b8[k] = (unsigned char)((rgb->offset + 4) >> (8 * k));
    corrupt(&t, bad, rgb->offset_at, b8, 8, "not a multiple of 8");
    for (int k = 0; k < 8; ++k) b8[k] = (unsigned char)((t.size + 8) >> (8 * k));
    corrupt(&t, bad, rgb->offset_at, b8, 8, "ends at byte");
    memset(b8, 0, 8);
    corrupt(&t, bad, rgb->offset_at, b8, 8, "inside the header");
    memset(b8, 0xff, 8);
    corrupt(&t, bad, rgb->shape_at, b8, 8, "more than 2^62");
    b8[0] = 5;
    memset(b8 + 1, 0, 7);
    corrupt(&t, bad, lum->shape_at + 16, b8, 8, "\"luminance\" is float32[1, 2, 5, 4]");
    corrupt(&t, bad, rgb->shape_at + 16, b8, 8, "\"rgb\" ends at byte");
    corrupt(&t, bad, rgb->name_at, "rgc", 3, "without the field \"rgb\"");
    corrupt(&t, bad, get(&t, "ndf")->name_at, "rgb", 3, "appears twice");
    corrupt(&t, bad, get(&t, "description")->name_at, "wavelengths", 11,
            "without the field \"description\"");
    corrupt(&t, bad, get(&t, "sigma")->name_at - 2, "\0\0", 2, "empty name");
    corrupt(&t, bad, get(&t, "vndf")->dtype_at - 2, "\11\0", 2, "9 dimensions");

    /* random bytes in the header: OK or FORMAT, never anything else */
    tsb_rng rng = {2024u};
    for (int k = 0; k < 300; ++k) {
        unsigned char x = (unsigned char)(tsb_rng_u64(&rng) & 0xff);
        size_t at = (size_t)(tsb_rng_u64(&rng) % t.header_end);
        corrupt(&t, bad, at, &x, 1, NULL);
        tsb_info *info = NULL;
        tsb_diag d;
        tsb_status st = tsb_info_read(bad, &info, &d);
        assert_true(st == TSB_OK || st == TSB_ERR_FORMAT);
        assert_true((st == TSB_OK) == (info != NULL));
        if (st == TSB_ERR_FORMAT) assert_true(d.message[0] != '\0');
        tsb_info_free(info);
    }
    free(t.data);
    unlink(bad);
    unlink(path);
}

static int group_setup(void **state)
{
    (void)state;
    make_temp_dir(dir, sizeof dir, "rgl");
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    remove_tree(dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layout),
        cmocka_unit_test(test_values),
        cmocka_unit_test(test_threads_identical),
        cmocka_unit_test(test_progress_cancel),
        cmocka_unit_test(test_options),
        cmocka_unit_test(test_info),
        cmocka_unit_test(test_info_truncated),
        cmocka_unit_test(test_info_corrupted),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
