/* test_info.c - tsb_info_read and "tsbrdf info": what a MERL table or an
 * OpenEXR file holds.
 *
 * The EXR files are written here with OpenEXR's C API (a small writer of
 * our own, independent of the library's), with values chosen so that every
 * count and range can be worked out by hand: HALF, FLOAT and UINT channels
 * with NaN, infinities, -0, negatives, subnormal and extreme halves, a
 * subsampled channel, a tiled part and a mipmapped one whose lower levels
 * hold values that must not be counted. Truncated copies are cut at every
 * length, corrupted copies at random bytes. MERL tables are written with
 * tsb_merl_write and their statistics compared with a direct computation.
 * The program itself is run with cli_run.h. */
#include "cli_run.h"
#include "tsb_files.h"

#include <tsbrdf.h>
#include "inspect.h"

#include <openexr.h>

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char dir[512]; /* the group's directory (tsb_files.h) */

/* dir/name in a buffer of the caller's. */
static const char *path_in(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", dir, name);
    return buf;
}

/* ------------------------------------------------------------------ */
/* An EXR writer for the tests.                                        */
/* ------------------------------------------------------------------ */

/* Half bits of a float that a half represents exactly (a normal half or
 * zero): only the exponent is re-biased. */
static uint16_t half_of(float f)
{
    uint32_t b;
    memcpy(&b, &f, 4);
    uint32_t sign = (b >> 16) & 0x8000u, exp = (b >> 23) & 0xffu;
    if (exp == 0) return (uint16_t)sign;
    return (uint16_t)(sign | ((exp - 112u) << 10) | ((b >> 13) & 0x3ffu));
}

static uint32_t float_bits(float f)
{
    uint32_t b;
    memcpy(&b, &f, 4);
    return b;
}

typedef struct chan_spec {
    const char *name;
    exr_pixel_type_t type;
    int xs, ys; /* sampling */
} chan_spec;

typedef struct part_spec {
    const char *name;
    exr_storage_t storage;
    int width, height;
    exr_compression_t compression;
    int tile_w, tile_h;
    exr_tile_level_mode_t levels;
    int nch;
    chan_spec ch[3];
} part_spec;

/* The bits of a sample (sx, sy) of channel c at level (lx, ly): half
 * bits, float bits or the uint value. */
typedef uint32_t (*pixel_fn)(int part, int c, int lx, int sx, int sy);

static char exr_message[512];

static void keep_exr_error(exr_const_context_t ctxt, exr_result_t code,
                           const char *msg)
{
    (void)ctxt;
    (void)code;
    snprintf(exr_message, sizeof exr_message, "%s", msg ? msg : "");
}

#define EXR_OK(call)                                                         \
    do {                                                                     \
        exr_result_t rv_ = (call);                                           \
        if (rv_ != EXR_ERR_SUCCESS) {                                        \
            print_error("%s: %s (%s)\n", #call,                              \
                        exr_get_default_error_message(rv_), exr_message);    \
            fail();                                                          \
        }                                                                    \
    } while (0)

/* Encodes one chunk, filling each channel from pixel(). */
static void write_chunk(exr_context_t ctxt, int p, const part_spec *ps,
                        pixel_fn pixel, exr_encode_pipeline_t *enc,
                        int *started, const exr_chunk_info_t *ci, int lx,
                        int x0, int y0)
{
    unsigned char *bufs[3] = {NULL, NULL, NULL};
    if (!*started)
        EXR_OK(exr_encoding_initialize(ctxt, p, ci, enc));
    else
        EXR_OK(exr_encoding_update(ctxt, p, ci, enc));
    for (int c = 0; c < enc->channel_count; ++c) {
        exr_coding_channel_info_t *ch = &enc->channels[c];
        int k = -1;
        for (int j = 0; j < ps->nch; ++j)
            if (strcmp(ps->ch[j].name, ch->channel_name) == 0) k = j;
        assert_true(k >= 0);
        int bpe = ch->bytes_per_element, xs = ps->ch[k].xs,
            ys = ps->ch[k].ys;
        bufs[c] = calloc((size_t)(ch->width * ch->height + 1), (size_t)bpe);
        assert_non_null(bufs[c]);
        /* The first sampled row and column of the chunk. */
        int sy0 = (y0 + ys - 1) / ys, sx0 = (x0 + xs - 1) / xs;
        for (int j = 0; j < ch->height; ++j) {
            for (int i = 0; i < ch->width; ++i) {
                uint32_t v = pixel(p, k, lx, sx0 + i, sy0 + j);
                unsigned char *dst =
                    bufs[c] + ((size_t)j * ch->width + i) * (size_t)bpe;
                if (bpe == 2) {
                    uint16_t h = (uint16_t)v;
                    memcpy(dst, &h, 2);
                } else {
                    memcpy(dst, &v, 4);
                }
            }
        }
        ch->encode_from_ptr = bufs[c];
        ch->user_pixel_stride = bpe;
        ch->user_line_stride = ch->width * bpe;
        ch->user_bytes_per_element = (int16_t)bpe;
        ch->user_data_type = ch->data_type;
    }
    if (!*started) EXR_OK(exr_encoding_choose_default_routines(ctxt, p, enc));
    *started = 1;
    EXR_OK(exr_encoding_run(ctxt, p, enc));
    for (int c = 0; c < 3; ++c) free(bufs[c]);
}

typedef void (*attr_fn)(exr_context_t ctxt, int part);

static void write_exr(const char *path, const part_spec *parts, int n,
                      pixel_fn pixel, attr_fn attrs)
{
    exr_context_t ctxt;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_attr_box2i_t display;
    display.min.arr[0] = display.min.arr[1] = 0;
    display.max.arr[0] = display.max.arr[1] = 255;
    init.error_handler_fn = keep_exr_error;
    EXR_OK(exr_start_write(&ctxt, path, EXR_WRITE_FILE_DIRECTLY, &init));
    for (int p = 0; p < n; ++p) {
        const part_spec *ps = &parts[p];
        int idx;
        EXR_OK(exr_add_part(ctxt, ps->name, ps->storage, &idx));
        assert_int_equal(idx, p);
        EXR_OK(exr_initialize_required_attr_simple(ctxt, p, ps->width,
                                                   ps->height,
                                                   ps->compression));
        /* One display window for all parts, as C++ readers require. */
        EXR_OK(exr_set_display_window(ctxt, p, &display));
        if (ps->storage == EXR_STORAGE_TILED)
            EXR_OK(exr_set_tile_descriptor(ctxt, p, (uint32_t)ps->tile_w,
                                           (uint32_t)ps->tile_h, ps->levels,
                                           EXR_TILE_ROUND_DOWN));
        for (int c = 0; c < ps->nch; ++c)
            EXR_OK(exr_add_channel(ctxt, p, ps->ch[c].name, ps->ch[c].type,
                                   EXR_PERCEPTUALLY_LOGARITHMIC,
                                   ps->ch[c].xs, ps->ch[c].ys));
        if (attrs) attrs(ctxt, p);
    }
    EXR_OK(exr_write_header(ctxt));
    for (int p = 0; p < n; ++p) {
        const part_spec *ps = &parts[p];
        exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
        int started = 0;
        if (ps->storage == EXR_STORAGE_SCANLINE) {
            int32_t lines;
            EXR_OK(exr_get_scanlines_per_chunk(ctxt, p, &lines));
            for (int y = 0; y < ps->height; y += lines) {
                exr_chunk_info_t ci;
                EXR_OK(exr_write_scanline_chunk_info(ctxt, p, y, &ci));
                write_chunk(ctxt, p, ps, pixel, &enc, &started, &ci, 0, 0, y);
            }
        } else {
            int32_t nlx, nly;
            EXR_OK(exr_get_tile_levels(ctxt, p, &nlx, &nly));
            for (int l = 0; l < nlx; ++l) {
                int32_t lw, lh;
                EXR_OK(exr_get_level_sizes(ctxt, p, l, l, &lw, &lh));
                for (int ty = 0; ty * ps->tile_h < lh; ++ty) {
                    for (int tx = 0; tx * ps->tile_w < lw; ++tx) {
                        exr_chunk_info_t ci;
                        EXR_OK(exr_write_tile_chunk_info(ctxt, p, tx, ty, l,
                                                         l, &ci));
                        write_chunk(ctxt, p, ps, pixel, &enc, &started, &ci,
                                    l, tx * ps->tile_w, ty * ps->tile_h);
                    }
                }
            }
        }
        if (started) EXR_OK(exr_encoding_destroy(ctxt, &enc));
    }
    EXR_OK(exr_finish(&ctxt));
}

/* ------------------------------------------------------------------ */
/* The test file: five parts with values known by construction.        */
/* ------------------------------------------------------------------ */

#define HALF_NAN 0x7e00u
#define HALF_NEG_INF 0xfc00u
#define HALF_MAX 0x7bffu      /* 65504 */
#define HALF_NEG_MAX 0xfbffu  /* -65504 */
#define HALF_MIN_SUB 0x0001u  /* 2^-24 */

static const part_spec test_parts[] = {
    /* 37 x 23 in ZIP chunks of 16 lines: a full chunk and a short one. */
    {"mixed", EXR_STORAGE_SCANLINE, 37, 23, EXR_COMPRESSION_ZIP, 0, 0,
     EXR_TILE_ONE_LEVEL, 3,
     {{"f", EXR_PIXEL_FLOAT, 1, 1}, {"h", EXR_PIXEL_HALF, 1, 1},
      {"u", EXR_PIXEL_UINT, 1, 1}}},
    /* A chroma channel at half resolution both ways. */
    {"sampled", EXR_STORAGE_SCANLINE, 8, 6, EXR_COMPRESSION_NONE, 0, 0,
     EXR_TILE_ONE_LEVEL, 2,
     {{"Y", EXR_PIXEL_FLOAT, 1, 1}, {"C", EXR_PIXEL_HALF, 2, 2}}},
    /* 40 x 20 in 16 x 16 tiles: partial tiles on both edges. */
    {"tiles", EXR_STORAGE_TILED, 40, 20, EXR_COMPRESSION_ZIP, 16, 16,
     EXR_TILE_ONE_LEVEL, 1, {{"Z", EXR_PIXEL_FLOAT, 1, 1}}},
    /* Levels 20 x 12, 10 x 6, 5 x 3, 2 x 1, 1 x 1. One tile across every
     * level but the first: OpenEXRCore 3.1.5 encodes an edge tile of a
     * lower level at the wrong width (and its reader then rejects it). */
    {"mip", EXR_STORAGE_TILED, 20, 12, EXR_COMPRESSION_RLE, 16, 16,
     EXR_TILE_MIPMAP_LEVELS, 1, {{"A", EXR_PIXEL_HALF, 1, 1}}},
    /* Every half bit pattern once; subnormals of both signs. */
    {"halves", EXR_STORAGE_SCANLINE, 256, 256, EXR_COMPRESSION_PIZ, 0, 0,
     EXR_TILE_ONE_LEVEL, 3,
     {{"all", EXR_PIXEL_HALF, 1, 1}, {"nsub", EXR_PIXEL_HALF, 1, 1},
      {"sub", EXR_PIXEL_HALF, 1, 1}}},
};
#define SMALL_PARTS 4 /* the file cut at every length: parts 0-3 */

static uint32_t test_pixel(int part, int c, int lx, int x, int y)
{
    switch (part) {
    case 0:
        if (c == 0) { /* f = x - 18 */
            if (y == 0 && x == 0) return float_bits(NAN);
            if (y == 0 && x == 1) return float_bits(INFINITY);
            if (y == 0 && x == 2) return float_bits(-INFINITY);
            if (y == 0 && x == 36) return float_bits(-0.0f);
            return float_bits((float)(x - 18));
        }
        if (c == 1) { /* h = (y - 11) / 2 */
            if (x == 5 && y == 5) return HALF_NAN;
            if (x == 6 && y == 5) return HALF_NEG_INF;
            if (x == 0 && y == 11) return HALF_MIN_SUB;
            if (x == 1 && y == 22) return HALF_MAX;
            if (x == 2 && y == 22) return HALF_NEG_MAX;
            return half_of((float)(y - 11) * 0.5f);
        }
        if (x == 36 && y == 22) return 4294967295u; /* u = 1000 x y */
        return (uint32_t)(1000 * x * y);
    case 1:
        if (c == 0) return float_bits((float)(8 * y + x)); /* Y: 0..47 */
        return half_of(-(float)(x + 4 * y));               /* C: 0..-11 */
    case 2:
        return float_bits((float)(x + 100 * y)); /* Z: 0..1939 */
    case 3:
        return half_of(lx == 0 ? 1.0f : -2.0f);  /* only level 0 counts */
    default: {
        uint32_t i = (uint32_t)(256 * y + x);
        if (c == 0) return i;                   /* all */
        if (c == 1) return 0x8000u | (1 + i % 1023); /* nsub */
        return 1 + i % 1023;                    /* sub */
    }
    }
}

/* 1 if s is valid UTF-8 (no stray or missing continuation bytes). */
static int valid_utf8(const char *s)
{
    const unsigned char *u = (const unsigned char *)s;
    while (*u) {
        int more = *u < 0x80 ? 0 : (*u & 0xe0) == 0xc0 ? 1
                 : (*u & 0xf0) == 0xe0 ? 2 : (*u & 0xf8) == 0xf0 ? 3 : -1;
        if (more < 0) return 0;
        for (++u; more > 0; --more, ++u)
            if ((*u & 0xc0) != 0x80) return 0;
    }
    return 1;
}

static void test_attrs(exr_context_t ctxt, int part)
{
    if (part != 0) return;
    const char *names[2] = {"a", "b c"};
    const float weights[2] = {0.1f, 2.0f};
    exr_attr_v3f_t dir3;
    dir3.arr[0] = 1.0f;
    dir3.arr[1] = -0.5f;
    dir3.arr[2] = 0.25f;
    EXR_OK(exr_attr_set_string(ctxt, part, "comment",
                               "hello, \"world\"\n\tbye"));
    /* file text reaches a terminal: valid UTF-8 of printable characters
     * passes; C1 controls (U+009B is a terminal's CSI), bidi overrides and
     * invalid bytes (stray, overlong, truncated, surrogate) are escaped */
    EXR_OK(exr_attr_set_string(ctxt, part, "utf8", "Gr\xc3\xbc\xc3\x9f""e \xe6\x97\xa5 \xe2\x9c\x93 \xf0\x9f\x98\x80"));
    EXR_OK(exr_attr_set_string(ctxt, part, "csi", "a\xc2\x9b""31mb\xe2\x80\xae""c"));
    EXR_OK(exr_attr_set_string(ctxt, part, "bad", "\xff\xfe|\xc0\xaf|\xe2\x82|\xed\xa0\x80|\x80"));
    EXR_OK(exr_attr_set_int(ctxt, part, "n\xc2\x9b\xe6\x97\xa5", 1));
    {
        /* cut in the middle of 3-byte characters: the cut text stays
         * valid UTF-8 */
        char longtext[3 * 300 + 2];
        longtext[0] = 'x';
        for (int i = 0; i < 300; ++i) memcpy(longtext + 1 + 3 * i, "\xe6\x97\xa5", 3);
        longtext[sizeof longtext - 1] = '\0';
        EXR_OK(exr_attr_set_string(ctxt, part, "long", longtext));
    }
    EXR_OK(exr_attr_set_double(ctxt, part, "tsbrdf:c_per_deg", 0.05));
    EXR_OK(exr_attr_set_int(ctxt, part, "answer", -42));
    EXR_OK(exr_attr_set_float(ctxt, part, "big", 3600.0f));
    EXR_OK(exr_attr_set_v3f(ctxt, part, "direction", &dir3));
    EXR_OK(exr_attr_set_string_vector(ctxt, part, "names", 2, names));
    EXR_OK(exr_attr_set_float_vector(ctxt, part, "weights", 2, weights));
}

static char exr_path[600], small_path[600];

/* ------------------------------------------------------------------ */
/* Checks.                                                             */
/* ------------------------------------------------------------------ */

static const tsb_info_attr *find_attr(const tsb_info_part *p,
                                      const char *name)
{
    for (int a = 0; a < p->attr_count; ++a)
        if (strcmp(p->attrs[a].name, name) == 0) return &p->attrs[a];
    print_error("no attribute '%s' in part '%s'\n", name, p->name);
    fail();
    return NULL;
}

static void assert_attr(const tsb_info_part *p, const char *name,
                        const char *type, const char *value)
{
    const tsb_info_attr *a = find_attr(p, name);
    assert_string_equal(a->type, type);
    assert_string_equal(a->value, value);
}

static void assert_channel(const tsb_info_channel *c, const char *name,
                           const char *type, unsigned long long count,
                           unsigned long long zeros,
                           unsigned long long negatives,
                           unsigned long long nonfinite, double min,
                           double max)
{
    assert_string_equal(c->name, name);
    assert_string_equal(c->type, type);
    assert_int_equal(c->count, count);
    assert_int_equal(c->zeros, zeros);
    assert_int_equal(c->negatives, negatives);
    assert_int_equal(c->nonfinite, nonfinite);
    /* Exact: every value is a float, a half or a uint, all exact doubles. */
    if (!(c->min == min && c->max == max)) {
        print_error("%s: min %.17g max %.17g, expected %.17g %.17g\n", name,
                    c->min, c->max, min, max);
        fail();
    }
}

static void assert_part(const tsb_info_part *p, const char *name, int width,
                        int height, const char *storage,
                        const char *compression, int channels)
{
    assert_string_equal(p->name, name);
    assert_int_equal(p->width, width);
    assert_int_equal(p->height, height);
    assert_string_equal(p->storage, storage);
    assert_string_equal(p->compression, compression);
    assert_int_equal(p->channel_count, channels);
}

/* A failing read: status, no description, a message naming the file. */
static void assert_info_fails(const char *path, tsb_status want,
                              const char *needle)
{
    tsb_info *info = (tsb_info *)&info; /* must be set to NULL */
    tsb_diag d;
    tsb_status st = tsb_info_read(path, &info, &d);
    if (st != want) {
        print_error("'%s': status %d (%s), expected %d; %s\n", path, (int)st,
                    tsb_strerror(st), (int)want, d.message);
        fail();
    }
    assert_null(info);
    assert_non_null(strstr(d.message, path));
    if (needle && !strstr(d.message, needle)) {
        print_error("expected \"%s\" in: %s\n", needle, d.message);
        fail();
    }
}

/* ------------------------------------------------------------------ */
/* EXR.                                                                */
/* ------------------------------------------------------------------ */

static void test_exr_multipart(void **state)
{
    tsb_info *info = NULL;
    tsb_diag d;
    (void)state;
    tsb_status st = tsb_info_read(exr_path, &info, &d);
    if (st != TSB_OK) print_error("%s\n", d.message);
    assert_int_equal(st, TSB_OK);
    assert_int_equal(info->kind, TSB_INFO_EXR);
    struct stat sb;
    assert_int_equal(stat(exr_path, &sb), 0);
    assert_int_equal(info->file_size, (long long)sb.st_size);
    assert_int_equal(info->dims[0], 0);
    assert_int_equal(info->part_count, 5);

    const tsb_info_part *p = &info->parts[0];
    assert_part(p, "mixed", 37, 23, "scanline", "zip", 3);
    /* f = x - 18: x = 18 in 23 rows and the -0 are zeros; x < 18 in 23
     * rows less the three that row 0 replaces by NaN, +inf, -inf. */
    assert_channel(&p->channels[0], "f", "float", 851, 23 + 1, 18 * 23 - 3, 3,
                   -18, 18);
    /* h = (y - 11)/2: row 11 is zero but for the subnormal; 11 rows are
     * negative, less NaN and -inf of row 5, plus -65504 in row 22. */
    assert_channel(&p->channels[1], "h", "half", 851, 37 - 1, 11 * 37 - 2 + 1,
                   2, -65504, 65504);
    /* u = 1000 x y: zero on row 0 and column 0. */
    assert_channel(&p->channels[2], "u", "uint", 851, 37 + 23 - 1, 0, 0, 0,
                   4294967295.0);
    assert_int_equal(p->channels[2].x_sampling, 1);
    assert_attr(p, "comment", "string", "\"hello, \\\"world\\\"\\n\\tbye\"");
    assert_attr(p, "tsbrdf:c_per_deg", "double", "0.05");
    assert_attr(p, "utf8", "string", "\"Gr\xc3\xbc\xc3\x9f""e \xe6\x97\xa5 \xe2\x9c\x93 \xf0\x9f\x98\x80\"");
    assert_attr(p, "csi", "string", "\"a\\u009b31mb\\u202ec\"");
    assert_attr(p, "bad", "string", "\"\\xff\\xfe|\\xc0\\xaf|\\xe2\\x82|\\xed\\xa0\\x80|\\x80\"");
    assert_attr(p, "n\\u009b\xe6\x97\xa5", "int", "1");
    {
        const tsb_info_attr *a = find_attr(p, "long");
        size_t n = strlen(a->value);
        assert_true(n > 400 && n < sizeof a->value);
        assert_string_equal(a->value + n - 3, "...");
        assert_true(valid_utf8(a->value));
    }
    assert_attr(p, "answer", "int", "-42");
    assert_attr(p, "big", "float", "3600");
    assert_attr(p, "direction", "v3f", "(1, -0.5, 0.25)");
    assert_attr(p, "names", "stringvector", "[\"a\", \"b c\"]");
    assert_attr(p, "weights", "floatvector", "[0.1, 2]");
    assert_attr(p, "channels", "chlist", "f float, h half, u uint");
    assert_attr(p, "compression", "compression", "zip");
    assert_attr(p, "dataWindow", "box2i", "(0, 0) - (36, 22)");
    assert_attr(p, "lineOrder", "lineOrder", "increasing_y");
    assert_attr(p, "name", "string", "\"mixed\"");
    assert_attr(p, "pixelAspectRatio", "float", "1");
    /* Sorted by name. */
    for (int a = 1; a < p->attr_count; ++a)
        assert_true(strcmp(p->attrs[a - 1].name, p->attrs[a].name) < 0);

    p = &info->parts[1];
    assert_part(p, "sampled", 8, 6, "scanline", "none", 2);
    assert_attr(p, "channels", "chlist", "C half (sampling 2 x 2), Y float");
    assert_channel(&p->channels[0], "C", "half", 12, 1, 11, 0, -11, 0);
    assert_int_equal(p->channels[0].x_sampling, 2);
    assert_int_equal(p->channels[0].y_sampling, 2);
    assert_channel(&p->channels[1], "Y", "float", 48, 1, 0, 0, 0, 47);

    p = &info->parts[2];
    assert_part(p, "tiles", 40, 20, "tiled", "zip", 1);
    assert_attr(p, "tiles", "tiledesc", "16 x 16, one level");
    assert_channel(&p->channels[0], "Z", "float", 800, 1, 0, 0, 0, 1939);

    /* The lower levels (-2) are read but not counted. */
    p = &info->parts[3];
    assert_part(p, "mip", 20, 12, "tiled", "rle", 1);
    assert_attr(p, "tiles", "tiledesc", "16 x 16, mipmap, round down");
    assert_channel(&p->channels[0], "A", "half", 240, 0, 0, 0, 1, 1);

    /* Every half: 2048 patterns are NaN or infinite, +-0 are zeros, the
     * other 32767 - 1024 negative ones are negative. Subnormals exact. */
    p = &info->parts[4];
    assert_part(p, "halves", 256, 256, "scanline", "piz", 3);
    assert_channel(&p->channels[0], "all", "half", 65536, 2, 32768 - 1 - 1024,
                   2048, -65504, 65504);
    assert_channel(&p->channels[1], "nsub", "half", 65536, 0, 65536, 0,
                   -ldexp(1023, -24), -ldexp(1, -24));
    assert_channel(&p->channels[2], "sub", "half", 65536, 0, 0, 0,
                   ldexp(1, -24), ldexp(1023, -24));
    tsb_info_free(info);
}

/* The small file cut at every length: each copy is an error, with a
 * message, never a crash or a description of part of it. */
static void test_exr_truncated_everywhere(void **state)
{
    char cut[600];
    size_t n;
    (void)state;
    unsigned char *full = (unsigned char *)read_whole(small_path, &n);
    path_in(cut, sizeof cut, "cut.exr");

    /* Where the header ends and the chunk tables begin: the first chunk
     * (part 0, y = 0) is written first, right after the tables. */
    exr_context_t ctxt;
    exr_chunk_info_t ci;
    int32_t chunks, total = 0;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = keep_exr_error;
    EXR_OK(exr_start_read(&ctxt, small_path, &init));
    for (int p = 0; p < SMALL_PARTS; ++p) {
        EXR_OK(exr_get_chunk_count(ctxt, p, &chunks));
        total += chunks;
    }
    EXR_OK(exr_read_scanline_chunk_info(ctxt, 0, 0, &ci));
    EXR_OK(exr_finish(&ctxt));
    size_t first_chunk = (size_t)ci.data_offset - 12; /* part, y, size */
    size_t tables = first_chunk - 8 * (size_t)total;
    assert_true(tables > 100 && first_chunk < n);

    for (size_t len = 0; len < n; ++len) {
        write_file(cut, full, len);
        const char *needle = len < 4          ? "neither"
                             : len < tables   ? "header"
                             : len < first_chunk ? "part "
                                                 : "truncated";
        assert_info_fails(cut, TSB_ERR_FORMAT, needle);
    }
    /* A cut inside the last chunk's data is seen as a short file. */
    write_file(cut, full, n - 1);
    assert_info_fails(cut, TSB_ERR_FORMAT, "OpenEXR file truncated");
    free(full);
    unlink(cut);
}

/* Random bytes changed: OK (pixel data carries no checksum) or FORMAT,
 * never anything else, never a crash. */
static void test_exr_corrupted(void **state)
{
    char bad[600];
    size_t n;
    tsb_rng rng = {20240607u};
    int ok = 0, format = 0;
    (void)state;
    unsigned char *full = (unsigned char *)read_whole(small_path, &n);
    unsigned char *copy = malloc(n);
    assert_non_null(copy);
    path_in(bad, sizeof bad, "bad.exr");
    for (int t = 0; t < 400; ++t) {
        memcpy(copy, full, n);
        int flips = 1 + (int)(tsb_rng_u64(&rng) % 4);
        for (int f = 0; f < flips; ++f) {
            /* Mostly in the header and tables, where damage matters. */
            size_t at = (tsb_rng_u64(&rng) % 2) ? tsb_rng_u64(&rng) % 700
                                                : tsb_rng_u64(&rng) % n;
            if (at < 4) at = 4; /* keep the magic */
            copy[at % n] = (unsigned char)tsb_rng_u64(&rng);
        }
        write_file(bad, copy, n);
        tsb_info *info = NULL;
        tsb_diag d;
        tsb_status st = tsb_info_read(bad, &info, &d);
        if (st == TSB_OK) {
            ok++;
            assert_non_null(info);
            tsb_info_free(info);
        } else {
            if (st != TSB_ERR_FORMAT) {
                print_error("status %d: %s\n", (int)st, d.message);
                fail();
            }
            assert_null(info);
            assert_true(d.message[0] != '\0');
            format++;
        }
    }
    assert_true(format > 0);
    free(copy);
    free(full);
    unlink(bad);
}

/* n random bytes, lo <= n <= hi. */
static size_t random_bytes(unsigned char *buf, size_t lo, size_t hi,
                           tsb_rng *rng)
{
    size_t n = lo + tsb_rng_u64(rng) % (hi - lo + 1);
    for (size_t i = 0; i < n; ++i) buf[i] = (unsigned char)tsb_rng_u64(rng);
    return n;
}

/* The magic followed by noise. */
static void test_exr_noise(void **state)
{
    char path[600];
    unsigned char buf[3000];
    tsb_rng rng = {7u};
    (void)state;
    path_in(path, sizeof path, "noise.exr");
    for (int t = 0; t < 50; ++t) {
        size_t n = random_bytes(buf, 8, sizeof buf, &rng);
        buf[0] = 0x76, buf[1] = 0x2f, buf[2] = 0x31, buf[3] = 0x01;
        if (t % 2) buf[4] = 2, buf[5] = buf[6] = buf[7] = 0; /* version 2 */
        write_file(path, buf, n);
        assert_info_fails(path, TSB_ERR_FORMAT, "OpenEXR file truncated");
    }
    unlink(path);
}

/* ------------------------------------------------------------------ */
/* MERL.                                                               */
/* ------------------------------------------------------------------ */

static char merl_path[600];
static double *merl_table;

/* R holds -1 (the "no data" of measured tables) to 5, G a ramp, B two
 * non-finite values. */
static void fill_table(double *t)
{
    double *r = t, *g = t + TSB_MERL_CELLS, *b = t + 2 * TSB_MERL_CELLS;
    for (size_t i = 0; i < TSB_MERL_CELLS; ++i) {
        r[i] = (double)(i % 7) - 1.0;
        g[i] = (double)i * 0.001;
        b[i] = 2.0;
    }
    b[0] = NAN;
    b[1] = -INFINITY;
}

static void test_merl_known(void **state)
{
    static const char *const names[3] = {"R", "G", "B"};
    const double scale[3] = {TSB_MERL_SCALE_R, TSB_MERL_SCALE_G,
                             TSB_MERL_SCALE_B};
    tsb_info *info = NULL;
    tsb_diag d;
    (void)state;
    tsb_status st = tsb_info_read(merl_path, &info, &d);
    if (st != TSB_OK) print_error("%s\n", d.message);
    assert_int_equal(st, TSB_OK);
    assert_int_equal(info->kind, TSB_INFO_MERL);
    assert_int_equal(info->file_size, TSB_MERL_FILE_SIZE);
    assert_int_equal(info->dims[0], 90);
    assert_int_equal(info->dims[1], 90);
    assert_int_equal(info->dims[2], 180);
    assert_int_equal(info->part_count, 1);
    const tsb_info_part *p = &info->parts[0];
    assert_part(p, "table", 180, 8100, "planar", "none", 3);
    assert_int_equal(p->attr_count, 0);

    /* Directly: what a reader sees, stored value times scale. */
    for (int c = 0; c < 3; ++c) {
        const double *plane = merl_table + (size_t)c * TSB_MERL_CELLS;
        unsigned long long z = 0, neg = 0, nf = 0;
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < TSB_MERL_CELLS; ++i) {
            double v = plane[i] * scale[c];
            if (isnan(v) || isinf(v)) {
                nf++;
                continue;
            }
            z += v == 0;
            neg += v < 0;
            lo = fmin(lo, v);
            hi = fmax(hi, v);
        }
        assert_channel(&p->channels[c], names[c], "double", TSB_MERL_CELLS, z,
                       neg, nf, lo, hi);
    }
    /* And by hand: i % 7 == 0 gives -1, == 1 gives 0 (208,286 each). */
    assert_int_equal(p->channels[0].negatives, 208286);
    assert_int_equal(p->channels[0].zeros, 208286);
    assert_true(p->channels[0].min == -1.0 * TSB_MERL_SCALE_R);
    assert_true(p->channels[0].max == 5.0 * TSB_MERL_SCALE_R);
    assert_int_equal(p->channels[1].zeros, 1);
    assert_int_equal(p->channels[2].nonfinite, 2);
    assert_true(p->channels[2].min == 2.0 * TSB_MERL_SCALE_B);
    tsb_info_free(info);
}

static void test_merl_bad_size(void **state)
{
    char path[600];
    unsigned char *head = calloc(1, 1000);
    (void)state;
    assert_non_null(head);
    const unsigned char h[12] = {90, 0, 0, 0, 90, 0, 0, 0, 180, 0, 0, 0};
    memcpy(head, h, sizeof h);
    path_in(path, sizeof path, "short.binary");
    write_file(path, head, 1000);
    assert_info_fails(path, TSB_ERR_FORMAT,
                      "size 1000 bytes is shorter than a MERL table");
    write_file(path, head, 12);
    assert_info_fails(path, TSB_ERR_FORMAT, "size 12 bytes is shorter");
    /* One byte too many (sparse, not written). */
    write_file(path, head, 12);
    assert_int_equal(truncate(path, TSB_MERL_FILE_SIZE + 1), 0);
    assert_info_fails(path, TSB_ERR_FORMAT, "is longer than a MERL table");
    /* The right size with another header: the table's reader says why. */
    memset(head, 0, 12);
    head[3] = 90, head[7] = 90, head[11] = 180; /* big-endian */
    write_file(path, head, 12);
    assert_int_equal(truncate(path, TSB_MERL_FILE_SIZE), 0);
    assert_info_fails(path, TSB_ERR_FORMAT, "(this file is big-endian)");
    unlink(path);
    free(head);
}

/* ------------------------------------------------------------------ */
/* Neither, missing, a directory.                                      */
/* ------------------------------------------------------------------ */

static void test_neither(void **state)
{
    char path[600];
    unsigned char buf[4096];
    tsb_rng rng = {99u};
    (void)state;
    path_in(path, sizeof path, "neither.dat");
    write_file(path, "", 0);
    assert_info_fails(path, TSB_ERR_FORMAT,
                      "is neither a MERL .binary table nor an OpenEXR file: "
                      "it is empty");
    write_file(path, "v/1", 3); /* the magic, cut */
    assert_info_fails(path, TSB_ERR_FORMAT, "is neither");
    write_file(path, "hello, world\n", 13);
    assert_info_fails(path, TSB_ERR_FORMAT, "(13 bytes;");
    for (int t = 0; t < 20; ++t) {
        size_t n = random_bytes(buf, 1, sizeof buf, &rng);
        buf[0] = 0; /* neither magic nor header */
        write_file(path, buf, n);
        assert_info_fails(path, TSB_ERR_FORMAT, "is neither");
    }
    unlink(path);
}

static void test_missing_and_directory(void **state)
{
    char path[600];
    (void)state;
    path_in(path, sizeof path, "no-such-file.exr");
    assert_info_fails(path, TSB_ERR_IO, "No such file or directory");
    assert_info_fails(dir, TSB_ERR_IO, "Is a directory");
    assert_info_fails("/dev/null", TSB_ERR_IO, "not a regular file");
    /* a FIFO with no writer: refused at once, not waited on (the alarm
     * turns a hang into a failure) */
    path_in(path, sizeof path, "fifo.exr");
    assert_int_equal(mkfifo(path, 0600), 0);
    alarm(20);
    assert_info_fails(path, TSB_ERR_IO, "not a regular file");
    alarm(0);
    unlink(path);
}

static void test_null(void **state)
{
    tsb_info *info = NULL;
    (void)state;
    assert_int_equal(tsb_info_read(NULL, &info, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_info_read(exr_path, NULL, NULL), TSB_ERR_NULL);
    /* No diag is fine. */
    assert_int_equal(tsb_info_read(exr_path, &info, NULL), TSB_OK);
    tsb_info_free(info);
    tsb_info_free(NULL);
}

/* ------------------------------------------------------------------ */
/* The program.                                                        */
/* ------------------------------------------------------------------ */

static void test_cli_exr(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "info", exr_path);
    assert_ok(&r);
    assert_contains(r.out, "file: ");
    assert_contains(r.out, "kind: OpenEXR, 5 parts, ");
    assert_contains(r.out, "part 0 'mixed': 37 x 23, scanline, compression "
                           "zip\n  attributes:\n");
    assert_contains(r.out,
                    "    comment (string) \"hello, \\\"world\\\"\\n\\tbye\"\n");
    assert_contains(r.out, "    tsbrdf:c_per_deg (double) 0.05\n");
    /* nothing on stdout a terminal would act on: no C1 CSI, no bidi
     * override, no invalid UTF-8 (valid multi-byte text passes) */
    assert_contains(r.out, "    csi (string) \"a\\u009b31mb\\u202ec\"\n");
    assert_null(strstr(r.out, "\xc2\x9b"));
    assert_null(strstr(r.out, "\xe2\x80\xae"));
    assert_null(strstr(r.out, "\xff"));
    assert_contains(r.out, "\xe6\x97\xa5 \xe2\x9c\x93");
    assert_true(valid_utf8(r.out));
    assert_contains(r.out, "  channels:\n"
                           "    f  float  min -18  max 18  zeros 24  "
                           "negative 411  non-finite 3\n"
                           "    h  half   min -65504  max 65504  zeros 36  "
                           "negative 406  non-finite 2\n"
                           "    u  uint   min 0  max 4294967295  zeros 59  "
                           "negative 0  non-finite 0\n");
    /* C holds -0 at (0, 0): a zero, and the largest value. */
    assert_contains(r.out, "    C  half (sampling 2 x 2)  min -11  max -0  "
                           "zeros 1  negative 11  non-finite 0\n"
                           "    Y  float                  min 0  max 47  ");
    assert_contains(r.out, "part 3 'mip': 20 x 12, tiled, compression rle\n");
    assert_contains(r.out, "    sub   half  min 5.9604645e-08  max "
                           "6.097555e-05  zeros 0");
    run_free(&r);
}

static void test_cli_merl(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "info", merl_path);
    assert_ok(&r);
    assert_contains(r.out, "kind: MERL .binary table, 34,992,012 bytes\n");
    assert_contains(r.out, "dims: 90 x 90 x 180 (theta_h x theta_d x phi_d)");
    assert_contains(r.out, "stored value x scale");
    assert_contains(r.out, "channels (1,458,000 cells each):\n");
    /* The shortest text of each double: -1/1500, 5/1500, 2 * 1.66/1500. */
    assert_contains(r.out, "    R  double  min -0.0006666666666666666  max "
                           "0.003333333333333333  zeros 208286  "
                           "negative 208286  non-finite 0\n");
    assert_contains(r.out, "    B  double  min 0.002213333333333333  max "
                           "0.002213333333333333  zeros 0  negative 0  "
                           "non-finite 2\n");
    assert_contains(r.out, "note: measured MERL tables hold -1 (no data)");
    run_free(&r);
}

static void test_cli_errors(void **state)
{
    char cut[600], missing[600];
    size_t n;
    run_result r;
    (void)state;
    unsigned char *full = (unsigned char *)read_whole(small_path, &n);
    path_in(cut, sizeof cut, "cut-cli.exr");
    write_file(cut, full, n / 2);
    free(full);
    RUN(&r, "info", cut);
    assert_failed(&r, 1, "tsbrdf: info: ");
    assert_contains(r.err, "truncated");
    run_free(&r);
    unlink(cut);

    RUN(&r, "info", path_in(missing, sizeof missing, "missing.exr"));
    assert_failed(&r, 1, "No such file or directory");
    run_free(&r);
    RUN(&r, "info", dir);
    assert_failed(&r, 1, "Is a directory");
    run_free(&r);

    RUN(&r, "info");
    assert_failed(&r, 2, "tsbrdf: info: no file given");
    run_free(&r);
    RUN(&r, "info", exr_path, exr_path);
    assert_failed(&r, 2, "tsbrdf: info: ");
    run_free(&r);
    RUN(&r, "info", "--frobnicate", exr_path);
    assert_failed(&r, 2, "--frobnicate");
    run_free(&r);

    RUN(&r, "info", "--help");
    assert_ok(&r);
    assert_contains(r.out, "usage: tsbrdf info FILE\n");
    assert_contains(r.out, "Exit status:");
    run_free(&r);
}

/* ------------------------------------------------------------------ */

static int group_setup(void **state)
{
    tsb_diag d;
    (void)state;
    make_temp_dir(dir, sizeof dir, "test-info");
    path_in(exr_path, sizeof exr_path, "parts.exr");
    path_in(small_path, sizeof small_path, "small.exr");
    path_in(merl_path, sizeof merl_path, "table.binary");
    write_exr(exr_path, test_parts, 5, test_pixel, test_attrs);
    write_exr(small_path, test_parts, SMALL_PARTS, test_pixel, test_attrs);
    merl_table = malloc(sizeof *merl_table * TSB_MERL_VALUES);
    if (!merl_table) return -1;
    fill_table(merl_table);
    if (tsb_merl_write(merl_path, merl_table, NULL, NULL, &d) != TSB_OK) {
        fprintf(stderr, "%s\n", d.message);
        return -1;
    }
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    free(merl_table);
    remove_tree(dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exr_multipart),
        cmocka_unit_test(test_exr_truncated_everywhere),
        cmocka_unit_test(test_exr_corrupted),
        cmocka_unit_test(test_exr_noise),
        cmocka_unit_test(test_merl_known),
        cmocka_unit_test(test_merl_bad_size),
        cmocka_unit_test(test_neither),
        cmocka_unit_test(test_missing_and_directory),
        cmocka_unit_test(test_null),
        cmocka_unit_test(test_cli_exr),
        cmocka_unit_test(test_cli_merl),
        cmocka_unit_test(test_cli_errors),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
