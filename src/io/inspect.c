/* inspect.c - what a file holds (tsbrdf info): a MERL .binary table or any
 * OpenEXR file, told apart by content, never by name.
 *
 *   OpenEXR   the magic 76 2f 31 01 (0x762f3101 little-endian) at offset 0;
 *   MERL      the header 90 90 180 (little-endian int32), or a file of
 *             exactly TSB_MERL_FILE_SIZE bytes: tsb_merl_read then judges
 *             size and header with its own messages (a file with a MERL
 *             header and the wrong size is a truncated or oversized table).
 *
 * A MERL table is described by what a reader sees: stored value times the
 * channel's scale (formats/merl-binary.md). An EXR file is read through
 * OpenEXRCore with our own pread-based stream and error handler (its
 * default handler prints to stderr, which the library must never do), and
 * every chunk of every part is read and decoded, one chunk at a time, so
 * that a truncated or damaged file is an error, never a partial answer, and
 * memory stays at one chunk. */
#include "inspect.h"
#include "io.h"

#include <openexr.h>

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* The largest decoded chunk we accept (a header can claim any size; a real
 * chunk is at most 256 lines or one tile). */
#define INFO_MAX_CHUNK_BYTES ((uint64_t)1 << 30)

static const unsigned char exr_magic[4] = {0x76, 0x2f, 0x31, 0x01};

/* ------------------------------------------------------------------ */
/* Text.                                                               */
/* ------------------------------------------------------------------ */

/* A bounded text being built; cut short with "..." when full. */
typedef struct text_buf {
    char *s;
    size_t cap, len;
    int cut;
} text_buf;

static void tb_init(text_buf *t, char *s, size_t cap)
{
    t->s = s;
    t->cap = cap;
    t->len = 0;
    t->cut = 0;
    s[0] = '\0';
}

static void tb_putc(text_buf *t, char c)
{
    if (t->len + 1 < t->cap) {
        t->s[t->len++] = c;
        t->s[t->len] = '\0';
    } else {
        t->cut = 1;
    }
}

static void tb_puts(text_buf *t, const char *s)
{
    while (*s) tb_putc(t, *s++);
}

/* Appends n bytes at once, or none (the text is then cut), so that a
 * multi-byte character or an escape is never split by the cut; it keeps
 * room for the "..." that tb_finish puts after a cut. */
static void tb_putn(text_buf *t, const char *s, size_t n)
{
    if (t->cut || t->len + n + 3 >= t->cap) {
        t->cut = 1;
        return;
    }
    memcpy(t->s + t->len, s, n);
    t->len += n;
    t->s[t->len] = '\0';
}

/* The code point of the valid UTF-8 sequence at s (at most n bytes): its
 * length, or 0 if the bytes are not one (stray continuation, overlong,
 * surrogate, beyond U+10FFFF, truncated). */
static size_t utf8_decode(const unsigned char *s, size_t n, unsigned long *cp)
{
    size_t len;
    unsigned long v, min;
    if (s[0] < 0x80) { *cp = s[0]; return 1; }
    else if ((s[0] & 0xe0) == 0xc0) { len = 2; v = s[0] & 0x1fu; min = 0x80; }
    else if ((s[0] & 0xf0) == 0xe0) { len = 3; v = s[0] & 0x0fu; min = 0x800; }
    else if ((s[0] & 0xf8) == 0xf0) { len = 4; v = s[0] & 0x07u; min = 0x10000; }
    else return 0;
    if (len > n) return 0;
    for (size_t i = 1; i < len; ++i) {
        if ((s[i] & 0xc0) != 0x80) return 0;
        v = v << 6 | (s[i] & 0x3fu);
    }
    if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff)) return 0;
    *cp = v;
    return len;
}

/* A code point a terminal shows as itself: not a C0 or C1 control (U+009B
 * is CSI on many terminals), not a line or paragraph separator, not a
 * bidirectional control that reorders what follows, not a BOM or a
 * noncharacter. */
static int printable(unsigned long cp)
{
    if (cp < 0x20 || (cp >= 0x7f && cp <= 0x9f)) return 0;
    if (cp == 0x200e || cp == 0x200f || cp == 0x2028 || cp == 0x2029) return 0;
    if ((cp >= 0x202a && cp <= 0x202e) || (cp >= 0x2066 && cp <= 0x2069)) return 0;
    if (cp == 0xfeff || (cp >= 0xfff9 && cp <= 0xfffb)) return 0;
    if ((cp >= 0xfdd0 && cp <= 0xfdef) || (cp & 0xfffe) == 0xfffe) return 0;
    return 1;
}

/* Appends n bytes of file text as one printable line: valid UTF-8 of
 * printable characters as it is; '\\' and '"' escaped; \n and \t; other
 * control or invisible characters as \u00XX (\uXXXX); every byte that is
 * not part of valid UTF-8 as \xHH. */
static void tb_escaped(text_buf *t, const char *s, size_t n)
{
    const unsigned char *u = (const unsigned char *)s;
    char esc[16];
    for (size_t i = 0; i < n;) {
        unsigned long cp;
        size_t len = utf8_decode(u + i, n - i, &cp);
        if (len == 0) {
            snprintf(esc, sizeof esc, "\\x%02x", u[i]);
            tb_putn(t, esc, 4);
            i += 1;
            continue;
        }
        if (cp == '\\' || cp == '"') {
            esc[0] = '\\';
            esc[1] = (char)cp;
            tb_putn(t, esc, 2);
        } else if (cp == '\n') {
            tb_putn(t, "\\n", 2);
        } else if (cp == '\t') {
            tb_putn(t, "\\t", 2);
        } else if (cp < 0x80 && printable(cp)) {
            tb_putn(t, s + i, 1);
        } else if (cp < 0x80) {
            snprintf(esc, sizeof esc, "\\x%02lx", cp);
            tb_putn(t, esc, 4);
        } else if (printable(cp)) {
            tb_putn(t, s + i, len);
        } else {
            int w = snprintf(esc, sizeof esc, cp > 0xffff ? "\\U%08lx" : "\\u%04lx", cp);
            tb_putn(t, esc, (size_t)w);
        }
        i += len;
    }
}

/* Marks a cut text with a trailing "...". */
static void tb_finish(text_buf *t)
{
    if (!t->cut || t->cap < 4) return;
    size_t at = t->len < t->cap - 4 ? t->len : t->cap - 4;
    /* never inside a multi-byte character (tb_putn keeps room for the
     * "..." after file text, so this backs up only after tb_putc) */
    while (at > 0 && ((unsigned char)t->s[at] & 0xc0) == 0x80) --at;
    memcpy(t->s + at, "...", 4);
    t->len = at + 3;
}

static void copy_name(char *dst, size_t cap, const char *src)
{
    text_buf t;
    tb_init(&t, dst, cap);
    if (src) tb_escaped(&t, src, strlen(src));
    tb_finish(&t);
}

/* The shortest decimal text that reads back as the same double (or, for
 * is_float, the same float). */
static void tb_number(text_buf *t, double v, int is_float)
{
    char buf[40];
    tsb_format_double(v, is_float ? TSB_NUMBER_FLOAT : TSB_NUMBER_SHORTEST,
                      buf, sizeof buf);
    tb_puts(t, buf);
}

static void tb_int(text_buf *t, long long v)
{
    char buf[32];
    snprintf(buf, sizeof buf, "%lld", v);
    tb_puts(t, buf);
}

/* "(a, b, c)" from n numbers. */
static void tb_tuple(text_buf *t, const double *v, int n, int is_float)
{
    tb_putc(t, '(');
    for (int i = 0; i < n; ++i) {
        if (i) tb_puts(t, ", ");
        tb_number(t, v[i], is_float);
    }
    tb_putc(t, ')');
}

static void tb_ituple(text_buf *t, const int32_t *v, int n)
{
    tb_putc(t, '(');
    for (int i = 0; i < n; ++i) {
        if (i) tb_puts(t, ", ");
        tb_int(t, v[i]);
    }
    tb_putc(t, ')');
}

/* "[a b c; d e f; g h i]" of an n x n matrix. */
static void tb_matrix(text_buf *t, const double *m, int n, int is_float)
{
    tb_putc(t, '[');
    for (int i = 0; i < n * n; ++i) {
        if (i) tb_puts(t, i % n ? " " : "; ");
        tb_number(t, m[i], is_float);
    }
    tb_putc(t, ']');
}

static void tb_quoted(text_buf *t, const exr_attr_string_t *s)
{
    tb_putc(t, '"');
    if (s && s->str && s->length > 0) tb_escaped(t, s->str, (size_t)s->length);
    tb_putc(t, '"');
}

static const char *compression_name(int c)
{
    static const char *const names[] = {"none", "rle",   "zips", "zip",
                                        "piz",  "pxr24", "b44",  "b44a",
                                        "dwaa", "dwab"};
    return c >= 0 && c < (int)(sizeof names / sizeof names[0]) ? names[c]
                                                                : "unknown";
}

static const char *pixel_type_name(int type)
{
    switch (type) {
    case EXR_PIXEL_UINT: return "uint";
    case EXR_PIXEL_HALF: return "half";
    case EXR_PIXEL_FLOAT: return "float";
    }
    return "unknown";
}

static const char *storage_name(exr_storage_t s)
{
    switch (s) {
    case EXR_STORAGE_SCANLINE: return "scanline";
    case EXR_STORAGE_TILED: return "tiled";
    case EXR_STORAGE_DEEP_SCANLINE: return "deepscanline";
    case EXR_STORAGE_DEEP_TILED: return "deeptile";
    default: return "unknown";
    }
}

static const char *lineorder_name(int l)
{
    switch (l) {
    case EXR_LINEORDER_INCREASING_Y: return "increasing_y";
    case EXR_LINEORDER_DECREASING_Y: return "decreasing_y";
    case EXR_LINEORDER_RANDOM_Y: return "random_y";
    }
    return "unknown";
}

/* The value of an attribute as text; types we do not spell out show their
 * size. */
static void render_attr(text_buf *t, const exr_attribute_t *a)
{
    double v[16];
    int i;

    switch (a->type) {
    case EXR_ATTR_BOX2I:
        tb_ituple(t, a->box2i->min.arr, 2);
        tb_puts(t, " - ");
        tb_ituple(t, a->box2i->max.arr, 2);
        return;
    case EXR_ATTR_BOX2F:
        v[0] = a->box2f->min.x, v[1] = a->box2f->min.y;
        v[2] = a->box2f->max.x, v[3] = a->box2f->max.y;
        tb_tuple(t, v, 2, 1);
        tb_puts(t, " - ");
        tb_tuple(t, v + 2, 2, 1);
        return;
    case EXR_ATTR_CHLIST:
        for (i = 0; i < a->chlist->num_channels; ++i) {
            const exr_attr_chlist_entry_t *e = &a->chlist->entries[i];
            if (i) tb_puts(t, ", ");
            tb_escaped(t, e->name.str, (size_t)e->name.length);
            tb_putc(t, ' ');
            tb_puts(t, pixel_type_name(e->pixel_type));
            if (e->x_sampling != 1 || e->y_sampling != 1) {
                tb_puts(t, " (sampling ");
                tb_int(t, e->x_sampling);
                tb_puts(t, " x ");
                tb_int(t, e->y_sampling);
                tb_putc(t, ')');
            }
        }
        return;
    case EXR_ATTR_CHROMATICITIES: {
        const exr_attr_chromaticities_t *c = a->chromaticities;
        const float xy[8] = {c->red_x,  c->red_y,   c->green_x, c->green_y,
                             c->blue_x, c->blue_y,  c->white_x, c->white_y};
        static const char *const what[4] = {"red ", " green ", " blue ",
                                            " white "};
        for (i = 0; i < 4; ++i) {
            v[0] = xy[2 * i], v[1] = xy[2 * i + 1];
            tb_puts(t, what[i]);
            tb_tuple(t, v, 2, 1);
        }
        return;
    }
    case EXR_ATTR_COMPRESSION: tb_puts(t, compression_name(a->uc)); return;
    case EXR_ATTR_DOUBLE: tb_number(t, a->d, 0); return;
    case EXR_ATTR_ENVMAP:
        tb_puts(t, a->uc == EXR_ENVMAP_LATLONG ? "latlong"
                   : a->uc == EXR_ENVMAP_CUBE  ? "cube"
                                               : "unknown");
        return;
    case EXR_ATTR_FLOAT: tb_number(t, a->f, 1); return;
    case EXR_ATTR_FLOAT_VECTOR:
        tb_putc(t, '[');
        for (i = 0; i < a->floatvector->length && !t->cut; ++i) {
            if (i) tb_puts(t, ", ");
            tb_number(t, a->floatvector->arr[i], 1);
        }
        tb_putc(t, ']');
        return;
    case EXR_ATTR_INT: tb_int(t, a->i); return;
    case EXR_ATTR_KEYCODE: {
        const exr_attr_keycode_t *k = a->keycode;
        const int32_t kv[7] = {k->film_mfc_code,   k->film_type,
                               k->prefix,          k->count,
                               k->perf_offset,     k->perfs_per_frame,
                               k->perfs_per_count};
        tb_ituple(t, kv, 7);
        return;
    }
    case EXR_ATTR_LINEORDER: tb_puts(t, lineorder_name(a->uc)); return;
    case EXR_ATTR_M33F:
        for (i = 0; i < 9; ++i) v[i] = a->m33f->m[i];
        tb_matrix(t, v, 3, 1);
        return;
    case EXR_ATTR_M33D: tb_matrix(t, a->m33d->m, 3, 0); return;
    case EXR_ATTR_M44F:
        for (i = 0; i < 16; ++i) v[i] = a->m44f->m[i];
        tb_matrix(t, v, 4, 1);
        return;
    case EXR_ATTR_M44D: tb_matrix(t, a->m44d->m, 4, 0); return;
    case EXR_ATTR_PREVIEW:
        tb_int(t, a->preview->width);
        tb_puts(t, " x ");
        tb_int(t, a->preview->height);
        tb_puts(t, " RGBA8 preview");
        return;
    case EXR_ATTR_RATIONAL:
        tb_int(t, a->rational->num);
        tb_putc(t, '/');
        tb_int(t, a->rational->denom);
        return;
    case EXR_ATTR_STRING: tb_quoted(t, a->string); return;
    case EXR_ATTR_STRING_VECTOR:
        tb_putc(t, '[');
        for (i = 0; i < a->stringvector->n_strings && !t->cut; ++i) {
            if (i) tb_puts(t, ", ");
            tb_quoted(t, &a->stringvector->strings[i]);
        }
        tb_putc(t, ']');
        return;
    case EXR_ATTR_TILEDESC: {
        const exr_attr_tiledesc_t *d = a->tiledesc;
        int mode = EXR_GET_TILE_LEVEL_MODE(*d);
        tb_int(t, d->x_size);
        tb_puts(t, " x ");
        tb_int(t, d->y_size);
        tb_puts(t, mode == EXR_TILE_ONE_LEVEL      ? ", one level"
                   : mode == EXR_TILE_MIPMAP_LEVELS ? ", mipmap"
                   : mode == EXR_TILE_RIPMAP_LEVELS ? ", ripmap"
                                                    : ", unknown levels");
        if (mode != EXR_TILE_ONE_LEVEL)
            tb_puts(t, EXR_GET_TILE_ROUND_MODE(*d) == EXR_TILE_ROUND_UP
                           ? ", round up"
                           : ", round down");
        return;
    }
    case EXR_ATTR_TIMECODE: {
        char buf[64];
        snprintf(buf, sizeof buf, "time and flags 0x%08lx, user data 0x%08lx",
                 (unsigned long)a->timecode->time_and_flags,
                 (unsigned long)a->timecode->user_data);
        tb_puts(t, buf);
        return;
    }
    case EXR_ATTR_V2I: tb_ituple(t, a->v2i->arr, 2); return;
    case EXR_ATTR_V2F:
        v[0] = a->v2f->x, v[1] = a->v2f->y;
        tb_tuple(t, v, 2, 1);
        return;
    case EXR_ATTR_V2D: tb_tuple(t, a->v2d->arr, 2, 0); return;
    case EXR_ATTR_V3I: tb_ituple(t, a->v3i->arr, 3); return;
    case EXR_ATTR_V3F:
        v[0] = a->v3f->x, v[1] = a->v3f->y, v[2] = a->v3f->z;
        tb_tuple(t, v, 3, 1);
        return;
    case EXR_ATTR_V3D: tb_tuple(t, a->v3d->arr, 3, 0); return;
    case EXR_ATTR_OPAQUE:
        tb_putc(t, '<');
        tb_int(t, a->opaque ? a->opaque->size : 0);
        tb_puts(t, " bytes>");
        return;
    default: tb_puts(t, "<unknown type>"); return;
    }
}

/* ------------------------------------------------------------------ */
/* Statistics of one channel.                                          */
/* ------------------------------------------------------------------ */

static void stats_start(tsb_info_channel *c)
{
    c->count = c->zeros = c->negatives = c->nonfinite = 0;
    c->min = INFINITY;
    c->max = -INFINITY;
}

static void stats_add(tsb_info_channel *c, double v)
{
    c->count++;
    if (!isfinite(v)) {
        c->nonfinite++;
        return;
    }
    if (v == 0.0) /* -0 too */
        c->zeros++;
    else if (v < 0.0)
        c->negatives++;
    if (v < c->min) c->min = v;
    if (v > c->max) c->max = v;
}

static void stats_end(tsb_info_channel *c)
{
    if (c->count == c->nonfinite) c->min = c->max = 0.0;
}

/* Adds n values of an EXR pixel type, in the host order the decoder gave. */
static void stats_add_pixels(tsb_info_channel *c, int type,
                             const unsigned char *p, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        double v;
        if (type == EXR_PIXEL_HALF) {
            uint16_t h;
            memcpy(&h, p + 2 * i, 2);
            v = tsb_half_to_float(h);
        } else if (type == EXR_PIXEL_FLOAT) {
            float f;
            memcpy(&f, p + 4 * i, 4);
            v = f;
        } else {
            uint32_t u;
            memcpy(&u, p + 4 * i, 4);
            v = u;
        }
        stats_add(c, v);
    }
}

/* ------------------------------------------------------------------ */
/* The description.                                                    */
/* ------------------------------------------------------------------ */

void tsb_info_free(tsb_info *info)
{
    if (!info) return;
    for (int p = 0; p < info->part_count && info->parts; ++p) {
        free(info->parts[p].channels);
        free(info->parts[p].attrs);
    }
    free(info->parts);
    free(info);
}

static tsb_status no_memory(tsb_diag *diag, const char *path)
{
    tsb_diag_set(diag, "cannot allocate the description of '%s'", path);
    return TSB_ERR_NOMEM;
}

/* ------------------------------------------------------------------ */
/* MERL.                                                               */
/* ------------------------------------------------------------------ */

static tsb_status merl_info(const char *path, tsb_info *info, tsb_diag *diag)
{
    static const char *const names[TSB_CHANNELS] = {"R", "G", "B"};
    const double scale[TSB_CHANNELS] = {TSB_MERL_SCALE_R, TSB_MERL_SCALE_G,
                                        TSB_MERL_SCALE_B};
    double *table = NULL;
    tsb_status st = tsb_merl_read(path, &table, diag);
    if (st != TSB_OK) return st;

    tsb_info_part *part = calloc(1, sizeof *part);
    tsb_info_channel *ch = calloc(TSB_CHANNELS, sizeof *ch);
    if (!part || !ch) {
        free(part);
        free(ch);
        tsb_free(table);
        return no_memory(diag, path);
    }
    info->kind = TSB_INFO_MERL;
    info->dims[0] = TSB_MERL_THETA_H;
    info->dims[1] = TSB_MERL_THETA_D;
    info->dims[2] = TSB_MERL_PHI_D;
    info->part_count = 1;
    info->parts = part;
    copy_name(part->name, sizeof part->name, "table");
    part->width = TSB_MERL_PHI_D;
    part->height = TSB_MERL_THETA_H * TSB_MERL_THETA_D;
    copy_name(part->storage, sizeof part->storage, "planar");
    copy_name(part->compression, sizeof part->compression, "none");
    part->channel_count = TSB_CHANNELS;
    part->channels = ch;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        const double *plane = table + (size_t)c * TSB_MERL_CELLS;
        copy_name(ch[c].name, sizeof ch[c].name, names[c]);
        copy_name(ch[c].type, sizeof ch[c].type, "double");
        ch[c].x_sampling = ch[c].y_sampling = 1;
        stats_start(&ch[c]);
        /* What a reader sees (BRDFRead.cpp lookup_brdf_val). */
        for (size_t i = 0; i < TSB_MERL_CELLS; ++i)
            stats_add(&ch[c], plane[i] * scale[c]);
        stats_end(&ch[c]);
    }
    tsb_free(table);
    return TSB_OK;
}

/* ------------------------------------------------------------------ */
/* RGL .bsdf (tensor_file, formats/rgl-bsdf.md).                       */
/* ------------------------------------------------------------------ */

#define RGL_MAX_FIELDS 1024
#define RGL_MAX_NDIM 8
#define RGL_CHUNK ((size_t)1 << 20)

static const unsigned char rgl_magic[12] = "tensor_file"; /* with its NUL */

typedef struct rgl_info_field {
    char name[64];            /* escaped                                    */
    char raw[256];            /* as in the file (cut at 255 bytes)          */
    int dtype, ndim;
    uint64_t shape[RGL_MAX_NDIM];
    uint64_t offset, count, bytes;
} rgl_info_field;

/* The dtypes of Mitsuba's Struct::Type (tensor_io.py's dtype_map). */
static int rgl_dtype_size(int dtype)
{
    static const int size[12] = {0, 1, 1, 2, 2, 4, 4, 8, 8, 2, 4, 8};
    return dtype >= 1 && dtype <= 11 ? size[dtype] : 0;
}

static const char *rgl_dtype_name(int dtype)
{
    static const char *const name[12] = {
        "?", "uint8", "int8", "uint16", "int16", "uint32", "int32",
        "uint64", "int64", "float16", "float32", "float64"};
    return dtype >= 1 && dtype <= 11 ? name[dtype] : "?";
}

static uint64_t rgl_le(const unsigned char *p, int n)
{
    uint64_t v = 0;
    for (int b = n - 1; b >= 0; --b) v = v << 8 | p[b];
    return v;
}

/* Reads n bytes at off; TSB_ERR_FORMAT (with what) if the file ends
 * first, TSB_ERR_IO on a read error. */
static tsb_status rgl_pread(int fd, const char *path, long long size,
                            uint64_t off, void *buf, size_t n,
                            const char *what, tsb_diag *diag)
{
    char text[128];
    if (off > (uint64_t)size || n > (uint64_t)size - off) {
        tsb_diag_set(diag, "'%s': truncated RGL .bsdf file: %s ends at byte "
                     "%llu, the file has %lld", path, what,
                     (unsigned long long)(off + n), size);
        return TSB_ERR_FORMAT;
    }
    size_t got = 0;
    while (got < n) {
        ssize_t r = pread(fd, (unsigned char *)buf + got, n - got,
                          (off_t)(off + got));
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            tsb_diag_set(diag, "cannot read '%s': %s", path,
                         tsb_errno_text(errno, text, sizeof text));
            return TSB_ERR_IO;
        }
        if (r == 0) {
            tsb_diag_set(diag, "'%s': truncated RGL .bsdf file (it shrank "
                         "while being read)", path);
            return TSB_ERR_FORMAT;
        }
        got += (size_t)r;
    }
    return TSB_OK;
}

static const rgl_info_field *rgl_find(const rgl_info_field *f, int n,
                                      const char *name)
{
    for (int i = 0; i < n; ++i)
        if (strcmp(f[i].raw, name) == 0) return &f[i];
    return NULL;
}

static void rgl_shape_text(const rgl_info_field *f, char *buf, size_t cap)
{
    text_buf t;
    tb_init(&t, buf, cap);
    tb_puts(&t, rgl_dtype_name(f->dtype));
    tb_putc(&t, '[');
    for (int d = 0; d < f->ndim; ++d) {
        if (d) tb_puts(&t, ", ");
        tb_int(&t, (long long)f->shape[d]);
    }
    tb_putc(&t, ']');
    tb_finish(&t);
}

/* What Mitsuba 3's `measured` requires of the nine fields (measured.cpp),
 * with the checks it leaves out: every 2-D table at least 2 x 2. */
static tsb_status rgl_check_fields(const rgl_info_field *f, int n,
                                   const char *path, tsb_diag *diag)
{
    static const char *const need[] = {"description", "jacobian", "phi_i",
                                       "theta_i", "ndf", "sigma", "vndf",
                                       "luminance"};
    const rgl_info_field *by[8];
    for (int i = 0; i < 8; ++i) {
        by[i] = rgl_find(f, n, need[i]);
        if (!by[i]) {
            tsb_diag_set(diag, "'%s': RGL .bsdf file without the field "
                         "\"%s\"", path, need[i]);
            return TSB_ERR_FORMAT;
        }
    }
    const rgl_info_field *wl = rgl_find(f, n, "wavelengths");
    const char *sname = wl ? "spectra" : "rgb";
    const rgl_info_field *sp = rgl_find(f, n, sname);
    if (!sp) {
        tsb_diag_set(diag, "'%s': RGL .bsdf file without the field \"%s\"%s",
                     path, sname, wl ? " (it has wavelengths)" : "");
        return TSB_ERR_FORMAT;
    }
    const rgl_info_field *desc = by[0], *jac = by[1], *phi = by[2],
                         *th = by[3], *ndf = by[4], *sig = by[5],
                         *vndf = by[6], *lum = by[7];
    const char *bad = NULL, *want = NULL;
#define RGL_WANT(cond, field, text)                                       \
    if (!bad && !(cond)) {                                               \
        bad = (field)->raw;                                              \
        want = (text);                                                   \
    }
    RGL_WANT(desc->dtype == 1 && desc->ndim == 1, desc, "uint8, 1-D");
    RGL_WANT(jac->dtype == 1 && jac->ndim == 1 && jac->shape[0] == 1, jac,
             "uint8[1]");
    RGL_WANT(phi->dtype == 10 && phi->ndim == 1 && phi->shape[0] >= 1, phi,
             "float32, 1-D, at least 1 entry");
    RGL_WANT(th->dtype == 10 && th->ndim == 1 && th->shape[0] >= 1, th,
             "float32, 1-D, at least 1 entry");
    RGL_WANT(ndf->dtype == 10 && ndf->ndim == 2 && ndf->shape[0] >= 2 &&
                 ndf->shape[1] >= 2, ndf, "float32, 2-D, at least 2 x 2");
    RGL_WANT(sig->dtype == 10 && sig->ndim == 2 && sig->shape[0] >= 2 &&
                 sig->shape[1] >= 2, sig, "float32, 2-D, at least 2 x 2");
    RGL_WANT(vndf->dtype == 10 && vndf->ndim == 4 &&
                 vndf->shape[0] == phi->shape[0] &&
                 vndf->shape[1] == th->shape[0] && vndf->shape[2] >= 2 &&
                 vndf->shape[3] >= 2, vndf,
             "float32 [phi_i, theta_i, >= 2, >= 2]");
    RGL_WANT(lum->dtype == 10 && lum->ndim == 4 &&
                 lum->shape[0] == phi->shape[0] &&
                 lum->shape[1] == th->shape[0] && lum->shape[2] >= 2 &&
                 lum->shape[2] == lum->shape[3], lum,
             "float32 [phi_i, theta_i, N, N]");
    if (wl) RGL_WANT(wl->dtype == 10 && wl->ndim == 1, wl, "float32, 1-D");
    RGL_WANT(sp->dtype == 10 && sp->ndim == 5 &&
                 sp->shape[0] == phi->shape[0] &&
                 sp->shape[1] == th->shape[0] &&
                 sp->shape[2] == (wl ? wl->shape[0] : 3) &&
                 sp->shape[3] == lum->shape[2] &&
                 sp->shape[4] == lum->shape[3], sp,
             wl ? "float32 [phi_i, theta_i, wavelengths, N, N] (N of luminance)"
                : "float32 [phi_i, theta_i, 3, N, N] (N of luminance)");
#undef RGL_WANT
    if (bad) {
        char got[160];
        const rgl_info_field *b = rgl_find(f, n, bad);
        rgl_shape_text(b, got, sizeof got);
        tsb_diag_set(diag, "'%s': RGL .bsdf field \"%s\" is %s, Mitsuba's "
                     "measured needs %s", path, b->name, got, want);
        return TSB_ERR_FORMAT;
    }
    return TSB_OK;
}

/* The header: every field's name, type, shape and place, checked against
 * the file's size before a byte of data is read. */
static tsb_status rgl_header(int fd, const char *path, long long size,
                             rgl_info_field **out, int *count,
                             unsigned char version[2], tsb_diag *diag)
{
    unsigned char b[18];
    *out = NULL;
    tsb_status st = rgl_pread(fd, path, size, 0, b, 18, "the header", diag);
    if (st != TSB_OK) return st;
    version[0] = b[12];
    version[1] = b[13];
    if (b[12] != 1 || b[13] != 0) {
        tsb_diag_set(diag, "'%s': tensor_file version %u.%u, only 1.0 is "
                     "known", path, b[12], b[13]);
        return TSB_ERR_FORMAT;
    }
    uint64_t n = rgl_le(b + 14, 4);
    if (n < 1 || n > RGL_MAX_FIELDS) {
        tsb_diag_set(diag, "'%s': tensor_file with %llu fields (1 to %d "
                     "allowed)", path, (unsigned long long)n, RGL_MAX_FIELDS);
        return TSB_ERR_FORMAT;
    }
    rgl_info_field *f = calloc((size_t)n, sizeof *f);
    if (!f) return no_memory(diag, path);
    uint64_t pos = 18;
    char what[96];
    for (uint64_t i = 0; i < n; ++i) {
        rgl_info_field *x = &f[i];
        unsigned char h[11], name[65535];
        snprintf(what, sizeof what, "the header of field %llu",
                 (unsigned long long)i);
        st = rgl_pread(fd, path, size, pos, h, 2, what, diag);
        if (st != TSB_OK) break;
        size_t len = (size_t)rgl_le(h, 2);
        st = rgl_pread(fd, path, size, pos + 2, name, len, what, diag);
        if (st != TSB_OK) break;
        size_t keep = len < sizeof x->raw - 1 ? len : sizeof x->raw - 1;
        memcpy(x->raw, name, keep);
        x->raw[keep] = '\0';
        {
            text_buf t;
            tb_init(&t, x->name, sizeof x->name);
            tb_escaped(&t, (const char *)name, len);
            tb_finish(&t);
        }
        st = rgl_pread(fd, path, size, pos + 2 + len, h, 11, what, diag);
        if (st != TSB_OK) break;
        x->ndim = (int)rgl_le(h, 2);
        x->dtype = h[2];
        x->offset = rgl_le(h + 3, 8);
        pos += 2 + len + 11;
        if (len == 0 || memchr(name, '\0', len)) {
            tsb_diag_set(diag, "'%s': tensor_file field %llu has %s name",
                         path, (unsigned long long)i,
                         len == 0 ? "an empty" : "a NUL in its");
            st = TSB_ERR_FORMAT;
            break;
        }
        if (x->ndim > RGL_MAX_NDIM) {
            tsb_diag_set(diag, "'%s': tensor_file field \"%s\" has %d "
                         "dimensions (at most %d)", path, x->name, x->ndim,
                         RGL_MAX_NDIM);
            st = TSB_ERR_FORMAT;
            break;
        }
        if (!rgl_dtype_size(x->dtype)) {
            tsb_diag_set(diag, "'%s': tensor_file field \"%s\" has the "
                         "unknown dtype %d", path, x->name, x->dtype);
            st = TSB_ERR_FORMAT;
            break;
        }
        unsigned char sh[8 * RGL_MAX_NDIM];
        st = rgl_pread(fd, path, size, pos, sh, 8 * (size_t)x->ndim, what,
                       diag);
        if (st != TSB_OK) break;
        pos += 8 * (uint64_t)x->ndim;
        x->count = 1;
        int too_big = 0;
        for (int d = 0; d < x->ndim; ++d) {
            x->shape[d] = rgl_le(sh + 8 * d, 8);
            if (x->shape[d] && x->count > ((uint64_t)1 << 62) / x->shape[d])
                too_big = 1;
            else
                x->count *= x->shape[d];
        }
        x->bytes = x->count * (uint64_t)rgl_dtype_size(x->dtype);
        if (too_big) {
            tsb_diag_set(diag, "'%s': tensor_file field \"%s\" has a shape "
                         "of more than 2^62 elements", path, x->name);
            st = TSB_ERR_FORMAT;
            break;
        }
        for (uint64_t k = 0; k < i; ++k) {
            if (strcmp(f[k].raw, x->raw) == 0 && len < sizeof x->raw) {
                tsb_diag_set(diag, "'%s': tensor_file field \"%s\" appears "
                             "twice", path, x->name);
                st = TSB_ERR_FORMAT;
                break;
            }
        }
        if (st != TSB_OK) break;
    }
    for (uint64_t i = 0; st == TSB_OK && i < n; ++i) {
        const rgl_info_field *x = &f[i];
        if (x->offset % 8 != 0) {
            tsb_diag_set(diag, "'%s': tensor_file field \"%s\" at offset "
                         "%llu, not a multiple of 8", path, x->name,
                         (unsigned long long)x->offset);
            st = TSB_ERR_FORMAT;
        } else if (x->bytes && x->offset < pos) {
            tsb_diag_set(diag, "'%s': tensor_file field \"%s\" at offset "
                         "%llu, inside the header (%llu bytes)", path,
                         x->name, (unsigned long long)x->offset,
                         (unsigned long long)pos);
            st = TSB_ERR_FORMAT;
        } else if (x->offset > (uint64_t)size ||
                   x->bytes > (uint64_t)size - x->offset) {
            tsb_diag_set(diag, "'%s': truncated RGL .bsdf file: field \"%s\" "
                         "ends at byte %llu, the file has %lld", path,
                         x->name, (unsigned long long)(x->offset + x->bytes),
                         size);
            st = TSB_ERR_FORMAT;
        }
    }
    if (st != TSB_OK) {
        free(f);
        return st;
    }
    *out = f;
    *count = (int)n;
    return TSB_OK;
}

/* Adds n values of a field's dtype (little-endian bytes) to c. */
static void rgl_stats(tsb_info_channel *c, int dtype, const unsigned char *p,
                      size_t n)
{
    int sz = rgl_dtype_size(dtype);
    for (size_t i = 0; i < n; ++i, p += sz) {
        uint64_t u = rgl_le(p, sz);
        double v;
        switch (dtype) {
        case 2: v = (double)(int8_t)(u & 0xff) ; break;
        case 4: v = u >= 0x8000u ? (double)u - 65536.0 : (double)u; break;
        case 6: v = u >= 0x80000000u ? (double)u - 4294967296.0 : (double)u; break;
        case 8: v = u >> 63 ? -(double)(~u + 1) : (double)u; break;
        case 9: v = tsb_half_to_float((uint16_t)u); break;
        case 10: {
            uint32_t w = (uint32_t)u;
            float fl;
            memcpy(&fl, &w, 4);
            v = fl;
            break;
        }
        case 11: memcpy(&v, &u, 8); break;
        default: v = (double)u; break;
        }
        stats_add(c, v);
    }
}

static tsb_status rgl_info(const char *path, int fd, long long size,
                           tsb_info *info, tsb_diag *diag)
{
    rgl_info_field *f = NULL;
    int n = 0;
    unsigned char version[2];
    tsb_status st = rgl_header(fd, path, size, &f, &n, version, diag);
    if (st != TSB_OK) return st;
    st = rgl_check_fields(f, n, path, diag);
    if (st != TSB_OK) {
        free(f);
        return st;
    }
    tsb_info_part *part = calloc(1, sizeof *part);
    tsb_info_channel *ch = calloc((size_t)n, sizeof *ch);
    tsb_info_attr *at = calloc((size_t)n + 2, sizeof *at);
    unsigned char *buf = malloc(RGL_CHUNK);
    if (!part || !ch || !at || !buf) {
        free(part);
        free(ch);
        free(at);
        free(buf);
        free(f);
        return no_memory(diag, path);
    }
    const rgl_info_field *lum = rgl_find(f, n, "luminance");
    info->kind = TSB_INFO_RGL;
    info->dims[0] = (int)lum->shape[0];
    info->dims[1] = (int)lum->shape[1];
    info->dims[2] = (int)lum->shape[2];
    info->part_count = 1;
    info->parts = part;
    copy_name(part->name, sizeof part->name, "fields");
    part->width = (int)lum->shape[3];
    part->height = (int)lum->shape[2];
    copy_name(part->storage, sizeof part->storage, "tensor");
    copy_name(part->compression, sizeof part->compression, "none");
    part->channels = ch;
    part->channel_count = n;
    part->attrs = at;
    part->attr_count = n + 2;
    copy_name(at[0].name, sizeof at[0].name, "version");
    copy_name(at[0].type, sizeof at[0].type, "uint8[2]");
    snprintf(at[0].value, sizeof at[0].value, "%u.%u", version[0], version[1]);
    copy_name(at[1].name, sizeof at[1].name, "description");
    copy_name(at[1].type, sizeof at[1].type, "string");
    for (int i = 0; st == TSB_OK && i < n; ++i) {
        tsb_info_attr *a = &at[i + 2];
        copy_name(a->name, sizeof a->name, f[i].name);
        rgl_shape_text(&f[i], a->type, sizeof a->type);
        snprintf(a->value, sizeof a->value, "offset %llu, %llu bytes",
                 (unsigned long long)f[i].offset,
                 (unsigned long long)f[i].bytes);
        memcpy(ch[i].name, f[i].name, sizeof ch[i].name);
        copy_name(ch[i].type, sizeof ch[i].type, rgl_dtype_name(f[i].dtype));
        ch[i].x_sampling = ch[i].y_sampling = 1;
        stats_start(&ch[i]);
        const int sz = rgl_dtype_size(f[i].dtype);
        const int is_desc = strcmp(f[i].raw, "description") == 0;
        text_buf t;
        if (is_desc) {
            tb_init(&t, at[1].value, sizeof at[1].value);
            tb_putc(&t, '"');
        }
        for (uint64_t done = 0; st == TSB_OK && done < f[i].bytes;) {
            size_t k = f[i].bytes - done < RGL_CHUNK ? (size_t)(f[i].bytes - done)
                                                     : RGL_CHUNK;
            k -= k % (size_t)sz;
            st = rgl_pread(fd, path, size, f[i].offset + done, buf, k,
                           "a field", diag);
            if (st != TSB_OK) break;
            rgl_stats(&ch[i], f[i].dtype, buf, k / (size_t)sz);
            if (is_desc) tb_escaped(&t, (const char *)buf, k);
            done += k;
        }
        if (is_desc) {
            tb_putc(&t, '"');
            tb_finish(&t);
        }
        stats_end(&ch[i]);
    }
    free(buf);
    free(f);
    return st;
}

/* ------------------------------------------------------------------ */
/* OpenEXR: the stream and the error handler.                          */
/* ------------------------------------------------------------------ */

typedef struct exr_source {
    int fd;
    int64_t size;
    int read_errno;    /* errno of a failed pread since cleared, else 0   */
    int short_read;    /* a read asked for bytes past the end of the file */
    char message[400]; /* OpenEXR's first message since cleared           */
} exr_source;

static void source_clear(exr_source *s)
{
    s->read_errno = 0;
    s->short_read = 0;
    s->message[0] = '\0';
}

/* Keeps OpenEXR's message for our diagnostic instead of printing it. */
static void on_exr_error(exr_const_context_t ctxt, exr_result_t code,
                         const char *msg)
{
    void *user = NULL;
    (void)code;
    if (exr_get_user_data(ctxt, &user) != EXR_ERR_SUCCESS || !user) return;
    exr_source *s = user;
    if (!s->message[0] && msg)
        snprintf(s->message, sizeof s->message, "%s", msg);
}

static int64_t source_read(exr_const_context_t ctxt, void *user, void *buf,
                           uint64_t size, uint64_t offset,
                           exr_stream_error_func_ptr_t error_cb)
{
    exr_source *s = user;
    unsigned char *p = buf;
    uint64_t got = 0;
    (void)ctxt;
    (void)error_cb;
    while (got < size) {
        if (offset >= (uint64_t)s->size || got >= (uint64_t)s->size - offset)
            break; /* the end of the file */
        uint64_t want = size - got;
        if (want > ((uint64_t)1 << 30)) want = (uint64_t)1 << 30;
        ssize_t r = pread(s->fd, p + got, (size_t)want, (off_t)(offset + got));
        if (r < 0) {
            if (errno == EINTR) continue;
            s->read_errno = errno;
            return -1;
        }
        if (r == 0) break;
        got += (uint64_t)r;
    }
    if (got < size) s->short_read = 1;
    return (int64_t)got;
}

static int64_t source_size(exr_const_context_t ctxt, void *user)
{
    (void)ctxt;
    return ((const exr_source *)user)->size;
}

typedef struct exr_job {
    const char *path;
    exr_source src;
    exr_context_t ctxt;
    tsb_diag *diag;
} exr_job;

/* The status and diagnostic of a failed OpenEXR call; where says what was
 * being read ("header" or a part and chunk). Reading chunks, OpenEXR asks
 * for exact byte counts, so a read that came back short means that the
 * file ends too soon; reading the header it reads ahead, so there a short
 * read proves nothing. */
static tsb_status exr_failed(exr_job *job, exr_result_t rv, const char *where)
{
    const char *detail = job->src.message[0]
                             ? job->src.message
                             : exr_get_default_error_message(rv);
    int header = strcmp(where, "header") == 0;
    /* OpenEXRCore 3.1's PIZ decoder reports damaged data as out of
     * memory; its message then says that decompression failed. */
    if (rv == EXR_ERR_OUT_OF_MEMORY &&
        strncmp(job->src.message, "Unable to decompress", 20) != 0) {
        tsb_diag_set(job->diag, "'%s': out of memory (%s)", job->path,
                     where);
        return TSB_ERR_NOMEM;
    }
    if (job->src.read_errno) {
        char text[128];
        tsb_diag_set(job->diag, "cannot read '%s' (%s): %s", job->path, where,
                     tsb_errno_text(job->src.read_errno, text, sizeof text));
        return TSB_ERR_IO;
    }
    tsb_diag_set(job->diag, "'%s': OpenEXR file %s (%lld bytes): %s: %s",
                 job->path,
                 job->src.short_read && !header ? "truncated"
                                                : "truncated or damaged",
                 (long long)job->src.size, where, detail);
    return TSB_ERR_FORMAT;
}

/* ------------------------------------------------------------------ */
/* OpenEXR: one part.                                                  */
/* ------------------------------------------------------------------ */

typedef struct part_job {
    exr_job *job;
    int index;
    tsb_info_part *out;
    const exr_attr_chlist_t *chlist;
    int locate_only;         /* deep or no channels: chunks not decoded  */
    exr_decode_pipeline_t dec;
    int dec_started;
    int *map;                /* decoder channel -> out->channels index  */
    unsigned char **buf;     /* per decoder channel                      */
    size_t *buf_size;
    int nbuf;
    char where[160];
} part_job;

static void where_part(part_job *pj, const char *fmt, int a, int b, int c,
                       int d)
{
    char what[96];
    snprintf(what, sizeof what, fmt, a, b, c, d);
    if (pj->out->name[0])
        snprintf(pj->where, sizeof pj->where, "part %d '%.40s'%s%s",
                 pj->index, pj->out->name, what[0] ? ", " : "", what);
    else
        snprintf(pj->where, sizeof pj->where, "part %d%s%s", pj->index,
                 what[0] ? ", " : "", what);
}

/* OpenEXR's buffers for a chunk (packed, unpacked, scratch), zeroed: its
 * decompressors can report success on damaged data without writing every
 * byte, and the statistics must not then depend on uninitialized memory
 * (valgrind saw it with PIZ). */
static void *zeroed_alloc(exr_transcoding_pipeline_buffer_id_t id, size_t n)
{
    (void)id;
    return calloc(1, n ? n : 1);
}

static void plain_free(exr_transcoding_pipeline_buffer_id_t id, void *p)
{
    (void)id;
    free(p);
}

/* Decodes one chunk into per-channel buffers and, if count, adds its
 * values to the statistics. Deep chunks are only located and checked
 * (their leader and size against the file), not decoded. */
static tsb_status decode_chunk(part_job *pj, const exr_chunk_info_t *ci,
                               int count)
{
    exr_job *job = pj->job;
    exr_result_t rv;
    if (pj->locate_only) return TSB_OK;

    source_clear(&job->src);
    if (!pj->dec_started) {
        rv = exr_decoding_initialize(job->ctxt, pj->index, ci, &pj->dec);
        if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);
        pj->dec_started = 1;
        pj->dec.alloc_fn = zeroed_alloc;
        pj->dec.free_fn = plain_free;
        int n = pj->dec.channel_count;
        pj->map = calloc((size_t)(n > 0 ? n : 1), sizeof *pj->map);
        pj->buf = calloc((size_t)(n > 0 ? n : 1), sizeof *pj->buf);
        pj->buf_size = calloc((size_t)(n > 0 ? n : 1), sizeof *pj->buf_size);
        if (!pj->map || !pj->buf || !pj->buf_size)
            return no_memory(job->diag, job->path);
        pj->nbuf = n;
        /* Channels come sorted by name; bind by name, never by index. */
        for (int c = 0; c < n; ++c) {
            pj->map[c] = -1;
            for (int j = 0; j < pj->chlist->num_channels; ++j)
                if (strcmp(pj->chlist->entries[j].name.str,
                           pj->dec.channels[c].channel_name) == 0)
                    pj->map[c] = j;
        }
    } else {
        rv = exr_decoding_update(job->ctxt, pj->index, ci, &pj->dec);
        if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);
    }

    for (int c = 0; c < pj->dec.channel_count && c < pj->nbuf; ++c) {
        exr_coding_channel_info_t *ch = &pj->dec.channels[c];
        int bpe = ch->bytes_per_element;
        /* The chunk size was bounded before the first chunk (read_part). */
        size_t need = (size_t)(ch->width > 0 ? ch->width : 0) *
                      (size_t)(ch->height > 0 ? ch->height : 0) * (size_t)bpe;
        if (need > pj->buf_size[c]) {
            unsigned char *b = realloc(pj->buf[c], need);
            if (!b) return no_memory(job->diag, job->path);
            pj->buf[c] = b;
            pj->buf_size[c] = need;
        }
        /* Zeroed, so that a decoder that leaves cells unwritten cannot
         * make the statistics depend on old memory. */
        if (need) memset(pj->buf[c], 0, need);
        ch->decode_to_ptr = need ? pj->buf[c] : NULL;
        ch->user_bytes_per_element = (int16_t)bpe;
        ch->user_data_type = ch->data_type;
        ch->user_pixel_stride = bpe;
        ch->user_line_stride = ch->width * bpe;
    }
    /* Chosen per chunk: which channels are present (not NULL) may differ
     * from chunk to chunk with subsampling. */
    rv = exr_decoding_choose_default_routines(job->ctxt, pj->index, &pj->dec);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_decoding_run(job->ctxt, pj->index, &pj->dec);
    if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);

    if (!count) return TSB_OK;
    for (int c = 0; c < pj->dec.channel_count && c < pj->nbuf; ++c) {
        const exr_coding_channel_info_t *ch = &pj->dec.channels[c];
        if (pj->map[c] < 0 || !ch->decode_to_ptr) continue;
        stats_add_pixels(&pj->out->channels[pj->map[c]], ch->data_type,
                         ch->decode_to_ptr,
                         (size_t)ch->width * (size_t)ch->height);
    }
    return TSB_OK;
}

/* Chunk by chunk over the whole data window (not over the file's own
 * chunk count, which could stop short of it). */
static tsb_status read_scanlines(part_job *pj, const exr_attr_box2i_t *dw)
{
    exr_job *job = pj->job;
    int32_t lines = 0;
    exr_result_t rv = exr_get_scanlines_per_chunk(job->ctxt, pj->index, &lines);
    if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);
    if (lines < 1) {
        tsb_diag_set(job->diag, "'%s': %s: %d scanlines per chunk", job->path,
                     pj->where, (int)lines);
        return TSB_ERR_FORMAT;
    }
    int64_t height = (int64_t)dw->max.y - dw->min.y + 1;
    int64_t chunks = (height + lines - 1) / lines;
    for (int64_t k = 0; k < chunks; ++k) {
        int64_t y = (int64_t)dw->min.y + k * lines;
        exr_chunk_info_t ci;
        where_part(pj, "chunk %d of %d (y = %d)", (int)k + 1, (int)chunks,
                   (int)y, 0);
        source_clear(&job->src);
        rv = exr_read_scanline_chunk_info(job->ctxt, pj->index, (int)y, &ci);
        if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);
        tsb_status st = decode_chunk(pj, &ci, 1);
        if (st != TSB_OK) return st;
    }
    return TSB_OK;
}

/* Every tile of every level is read and decoded; only the full-resolution
 * level (0, 0) is counted. */
static tsb_status read_tiles(part_job *pj)
{
    exr_job *job = pj->job;
    uint32_t tx, ty;
    exr_tile_level_mode_t mode;
    exr_tile_round_mode_t round;
    int32_t nlx = 0, nly = 0;
    exr_result_t rv = exr_get_tile_descriptor(job->ctxt, pj->index, &tx, &ty,
                                              &mode, &round);
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_tile_levels(job->ctxt, pj->index, &nlx, &nly);
    if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);
    for (int ly = 0; ly < nly; ++ly) {
        for (int lx = 0; lx < nlx; ++lx) {
            if (mode != EXR_TILE_RIPMAP_LEVELS && lx != ly) continue;
            int32_t lw, lh, tw, th;
            source_clear(&job->src);
            rv = exr_get_level_sizes(job->ctxt, pj->index, lx, ly, &lw, &lh);
            if (rv == EXR_ERR_SUCCESS)
                rv = exr_get_tile_sizes(job->ctxt, pj->index, lx, ly, &tw, &th);
            if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);
            if (tw < 1 || th < 1 || lw < 0 || lh < 0) {
                tsb_diag_set(job->diag, "'%s': %s: level (%d, %d) has tiles "
                             "of %d x %d",
                             job->path, pj->where, lx, ly, (int)tw, (int)th);
                return TSB_ERR_FORMAT;
            }
            int nx = (int)(((int64_t)lw + tw - 1) / tw);
            int ny = (int)(((int64_t)lh + th - 1) / th);
            for (int y = 0; y < ny; ++y) {
                for (int x = 0; x < nx; ++x) {
                    exr_chunk_info_t ci;
                    where_part(pj, "tile (%d, %d) of level (%d, %d)", x, y, lx,
                               ly);
                    source_clear(&job->src);
                    rv = exr_read_tile_chunk_info(job->ctxt, pj->index, x, y,
                                                  lx, ly, &ci);
                    if (rv != EXR_ERR_SUCCESS)
                        return exr_failed(job, rv, pj->where);
                    tsb_status st = decode_chunk(pj, &ci, lx == 0 && ly == 0);
                    if (st != TSB_OK) return st;
                }
            }
        }
    }
    return TSB_OK;
}

static int by_attr_name(const void *a, const void *b)
{
    return strcmp(((const tsb_info_attr *)a)->name,
                  ((const tsb_info_attr *)b)->name);
}

static tsb_status read_attrs(part_job *pj)
{
    exr_job *job = pj->job;
    int32_t n = 0;
    source_clear(&job->src);
    exr_result_t rv = exr_get_attribute_count(job->ctxt, pj->index, &n);
    if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj->where);
    if (n <= 0) return TSB_OK;
    pj->out->attrs = calloc((size_t)n, sizeof *pj->out->attrs);
    if (!pj->out->attrs) return no_memory(job->diag, job->path);
    for (int32_t i = 0; i < n; ++i) {
        const exr_attribute_t *a = NULL;
        tsb_info_attr *out = &pj->out->attrs[i];
        rv = exr_get_attribute_by_index(job->ctxt, pj->index,
                                        EXR_ATTR_LIST_SORTED_ORDER, i, &a);
        if (rv != EXR_ERR_SUCCESS || !a)
            return exr_failed(job, rv ? rv : EXR_ERR_UNKNOWN, pj->where);
        copy_name(out->name, sizeof out->name, a->name);
        copy_name(out->type, sizeof out->type, a->type_name);
        text_buf t;
        tb_init(&t, out->value, sizeof out->value);
        render_attr(&t, a);
        tb_finish(&t);
        pj->out->attr_count = (int)i + 1;
    }
    /* OpenEXR sorts the raw names; what is shown is the escaped text,
     * which must read sorted too (a byte >= 0x80 sorts after 'z' raw but
     * its escape "\\x.." before it) */
    qsort(pj->out->attrs, (size_t)n, sizeof *pj->out->attrs, by_attr_name);
    return TSB_OK;
}

static tsb_status read_channels(part_job *pj)
{
    exr_job *job = pj->job;
    const exr_attr_chlist_t *cl = NULL;
    source_clear(&job->src);
    exr_result_t rv = exr_get_channels(job->ctxt, pj->index, &cl);
    if (rv != EXR_ERR_SUCCESS || !cl)
        return exr_failed(job, rv ? rv : EXR_ERR_MISSING_REQ_ATTR, pj->where);
    pj->chlist = cl;
    if (cl->num_channels <= 0) return TSB_OK;
    pj->out->channels =
        calloc((size_t)cl->num_channels, sizeof *pj->out->channels);
    if (!pj->out->channels) return no_memory(job->diag, job->path);
    pj->out->channel_count = cl->num_channels;
    for (int c = 0; c < cl->num_channels; ++c) {
        const exr_attr_chlist_entry_t *e = &cl->entries[c];
        tsb_info_channel *ch = &pj->out->channels[c];
        copy_name(ch->name, sizeof ch->name, e->name.str);
        copy_name(ch->type, sizeof ch->type, pixel_type_name(e->pixel_type));
        ch->x_sampling = e->x_sampling;
        ch->y_sampling = e->y_sampling;
        stats_start(ch);
    }
    return TSB_OK;
}

static tsb_status read_part(exr_job *job, int index, tsb_info_part *out)
{
    part_job pj;
    const char *name = NULL;
    exr_storage_t storage;
    exr_compression_t comp;
    exr_attr_box2i_t dw;
    uint64_t chunk_bytes = 0;
    tsb_status st;

    memset(&pj, 0, sizeof pj);
    pj.job = job;
    pj.index = index;
    pj.out = out;
    where_part(&pj, "", 0, 0, 0, 0);
    source_clear(&job->src);
    exr_result_t rv = exr_get_name(job->ctxt, index, &name);
    if (rv == EXR_ERR_NO_ATTR_BY_NAME) { /* a single part needs no name */
        name = NULL;
        rv = EXR_ERR_SUCCESS;
    }
    if (rv == EXR_ERR_SUCCESS) {
        copy_name(out->name, sizeof out->name, name ? name : "");
        where_part(&pj, "", 0, 0, 0, 0);
        rv = exr_get_storage(job->ctxt, index, &storage);
    }
    if (rv == EXR_ERR_SUCCESS)
        rv = exr_get_compression(job->ctxt, index, &comp);
    if (rv == EXR_ERR_SUCCESS) rv = exr_get_data_window(job->ctxt, index, &dw);
    if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj.where);
    copy_name(out->storage, sizeof out->storage, storage_name(storage));
    copy_name(out->compression, sizeof out->compression,
              compression_name(comp));

    /* Absurd windows are refused before anything is sized from them. */
    int64_t w = (int64_t)dw.max.x - dw.min.x + 1;
    int64_t h = (int64_t)dw.max.y - dw.min.y + 1;
    if (w < 1 || h < 1 || w > INT32_MAX || h > INT32_MAX) {
        tsb_diag_set(job->diag, "'%s': %s: data window (%ld, %ld) - (%ld, %ld) "
                     "is empty or too large",
                     job->path, pj.where, (long)dw.min.x, (long)dw.min.y,
                     (long)dw.max.x, (long)dw.max.y);
        return TSB_ERR_FORMAT;
    }
    out->width = (int)w;
    out->height = (int)h;

    st = read_attrs(&pj);
    if (st == TSB_OK) st = read_channels(&pj);
    if (st != TSB_OK) return st;

    pj.locate_only = storage == EXR_STORAGE_DEEP_SCANLINE ||
                     storage == EXR_STORAGE_DEEP_TILED ||
                     out->channel_count == 0;
    if (!pj.locate_only) {
        rv = exr_get_chunk_unpacked_size(job->ctxt, index, &chunk_bytes);
        if (rv != EXR_ERR_SUCCESS) return exr_failed(job, rv, pj.where);
        if (chunk_bytes > INFO_MAX_CHUNK_BYTES) {
            tsb_diag_set(job->diag, "'%s': %s: chunks of %llu bytes decoded, "
                         "more than tsbrdf reads (%llu)",
                         job->path, pj.where, (unsigned long long)chunk_bytes,
                         (unsigned long long)INFO_MAX_CHUNK_BYTES);
            return TSB_ERR_FORMAT;
        }
    }
    if (storage == EXR_STORAGE_SCANLINE || storage == EXR_STORAGE_DEEP_SCANLINE)
        st = read_scanlines(&pj, &dw);
    else if (storage == EXR_STORAGE_TILED || storage == EXR_STORAGE_DEEP_TILED)
        st = read_tiles(&pj);
    else {
        tsb_diag_set(job->diag, "'%s': %s: unknown storage type %d", job->path,
                     pj.where, (int)storage);
        st = TSB_ERR_FORMAT;
    }

    if (pj.dec_started) exr_decoding_destroy(job->ctxt, &pj.dec);
    for (int c = 0; pj.buf && c < pj.nbuf; ++c) free(pj.buf[c]);
    free(pj.buf);
    free(pj.buf_size);
    free(pj.map);
    if (st != TSB_OK) return st;
    for (int c = 0; c < out->channel_count; ++c) stats_end(&out->channels[c]);
    return TSB_OK;
}

static tsb_status exr_info(const char *path, int fd, int64_t size,
                           tsb_info *info, tsb_diag *diag)
{
    exr_job job;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    tsb_status st = TSB_OK;
    int count = 0;

    memset(&job, 0, sizeof job);
    job.path = path;
    job.diag = diag;
    job.src.fd = fd;
    job.src.size = size;
    init.error_handler_fn = on_exr_error;
    init.user_data = &job.src;
    init.read_fn = source_read;
    init.size_fn = source_size;
    /* A damaged chunk table is an error, not something to guess around. */
    init.flags = EXR_CONTEXT_FLAG_DISABLE_CHUNK_RECONSTRUCTION;

    info->kind = TSB_INFO_EXR;
    exr_result_t rv = exr_start_read(&job.ctxt, path, &init);
    if (rv != EXR_ERR_SUCCESS) {
        /* exr_start_read frees the context itself on failure. */
        return exr_failed(&job, rv, "header");
    }
    source_clear(&job.src);
    rv = exr_get_count(job.ctxt, &count);
    if (rv != EXR_ERR_SUCCESS || count < 1) {
        st = exr_failed(&job, rv ? rv : EXR_ERR_FILE_BAD_HEADER, "header");
    } else {
        info->parts = calloc((size_t)count, sizeof *info->parts);
        if (!info->parts) st = no_memory(diag, path);
        else info->part_count = count;
    }
    for (int p = 0; st == TSB_OK && p < count; ++p)
        st = read_part(&job, p, &info->parts[p]);
    exr_finish(&job.ctxt);
    return st;
}

/* ------------------------------------------------------------------ */
/* Which kind.                                                         */
/* ------------------------------------------------------------------ */

tsb_status tsb_info_read(const char *path, tsb_info **info, tsb_diag *diag)
{
    char text[128];
    unsigned char head[12];
    struct stat sb;
    size_t got = 0;

    tsb_diag_set(diag, "%s", "");
    if (info) *info = NULL;
    if (!path || !info) return TSB_ERR_NULL;

    /* EXR parts are read at their offsets and a MERL table is judged by
     * its size: only a regular file will do (tsb_open_input). */
    int fd = tsb_open_input(path, diag);
    if (fd < 0) return TSB_ERR_IO;
    if (fstat(fd, &sb) != 0) {
        tsb_diag_set(diag, "cannot read '%s': %s", path,
                     tsb_errno_text(errno, text, sizeof text));
        close(fd);
        return TSB_ERR_IO;
    }
    while (got < sizeof head) {
        ssize_t r = pread(fd, head + got, sizeof head - got, (off_t)got);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            tsb_diag_set(diag, "cannot read '%s': %s", path,
                         tsb_errno_text(errno, text, sizeof text));
            close(fd);
            return TSB_ERR_IO;
        }
        if (r == 0) break;
        got += (size_t)r;
    }

    tsb_info *out = calloc(1, sizeof *out);
    if (!out) {
        close(fd);
        return no_memory(diag, path);
    }
    out->file_size = (long long)sb.st_size;
    tsb_status st;
    if (got == sizeof head && memcmp(head, rgl_magic, sizeof head) == 0) {
        st = rgl_info(path, fd, out->file_size, out, diag);
        close(fd);
    } else if (got < sizeof head && got > 0 && out->file_size == (long long)got &&
               memcmp(head, rgl_magic, got) == 0) {
        close(fd);
        tsb_diag_set(diag, "'%s': truncated RGL .bsdf file: %lld bytes, not "
                     "even the 12-byte magic \"tensor_file\\0\"", path,
                     out->file_size);
        st = TSB_ERR_FORMAT;
    } else if (got >= 4 && memcmp(head, exr_magic, 4) == 0) {
        st = exr_info(path, fd, (int64_t)sb.st_size, out, diag);
        close(fd);
    } else if ((got == sizeof head && tsb_merl_header_ok(head)) ||
               out->file_size == TSB_MERL_FILE_SIZE) {
        close(fd);
        st = merl_info(path, out, diag);
    } else {
        close(fd);
        if (out->file_size == 0)
            tsb_diag_set(diag, "'%s' is neither a MERL .binary table nor an "
                         "OpenEXR file: it is empty", path);
        else
            tsb_diag_set(diag, "'%s' is neither a MERL .binary table nor an "
                         "OpenEXR file (%lld bytes; neither the MERL header "
                         "90 90 180 nor the EXR magic 76 2f 31 01)",
                         path, out->file_size);
        st = TSB_ERR_FORMAT;
    }
    if (st != TSB_OK) {
        tsb_info_free(out);
        return st;
    }
    *info = out;
    return TSB_OK;
}
