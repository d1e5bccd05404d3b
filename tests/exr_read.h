/* exr_read.h - reads a whole scanline EXR file back with OpenEXR's C API,
 * for the tests of the EXR writer: every part's name, windows,
 * compression, channels (in the file's order) and pixels, the raw bits of
 * each value kept so that tests compare exactly. The context stays open for
 * attribute queries until exr_file_free(). */
#ifndef TSB_EXR_READ_H
#define TSB_EXR_READ_H

#include "tsb_test.h"

#include <math.h>
#include <openexr.h>
#include <stdlib.h>
#include <string.h>

typedef struct exr_part_data {
    const char *name;
    int width, height;
    exr_attr_box2i_t data_window, display_window;
    exr_compression_t compression;
    int lines;                 /* scanlines per chunk */
    int channel_count;
    const char *channel[8];    /* names in file order ("A", "B", ...) */
    exr_pixel_type_t type[8];
    uint32_t *bits[8];         /* width * height raw values per channel */
} exr_part_data;

typedef struct exr_file_data {
    exr_context_t ctxt;
    int part_count;
    exr_part_data *parts;
} exr_file_data;

/* IEEE binary16 bits as a double (exact). */
static inline double half_to_double(uint32_t h)
{
    int e = (int)((h >> 10) & 0x1f);
    double m = (double)(h & 0x3ff), v;
    if (e == 0x1f) v = m != 0.0 ? NAN : INFINITY;
    else if (e == 0) v = ldexp(m, -24);
    else v = ldexp(1024.0 + m, e - 25);
    return (h & 0x8000u) ? -v : v;
}

/* Value i of a channel as a double (half or float). */
static inline double exr_value(const exr_part_data *p, int c, size_t i)
{
    uint32_t b = p->bits[c][i];
    if (p->type[c] == EXR_PIXEL_HALF) return half_to_double(b);
    float f;
    memcpy(&f, &b, sizeof f);
    return f;
}

/* The index of channel name in p, or -1. */
static inline int exr_channel(const exr_part_data *p, const char *name)
{
    for (int c = 0; c < p->channel_count; ++c)
        if (strcmp(p->channel[c], name) == 0) return c;
    return -1;
}

static inline void exr_read_part(exr_context_t ctxt, int part,
                                 exr_part_data *p)
{
    const exr_attr_chlist_t *chl;
    int32_t lines;
    assert_int_equal(exr_get_name(ctxt, part, &p->name), EXR_ERR_SUCCESS);
    assert_int_equal(exr_get_data_window(ctxt, part, &p->data_window), EXR_ERR_SUCCESS);
    assert_int_equal(exr_get_display_window(ctxt, part, &p->display_window),
                     EXR_ERR_SUCCESS);
    assert_int_equal(exr_get_compression(ctxt, part, &p->compression), EXR_ERR_SUCCESS);
    assert_int_equal(exr_get_scanlines_per_chunk(ctxt, part, &lines), EXR_ERR_SUCCESS);
    assert_int_equal(exr_get_channels(ctxt, part, &chl), EXR_ERR_SUCCESS);
    p->lines = lines;
    p->width = p->data_window.max.x - p->data_window.min.x + 1;
    p->height = p->data_window.max.y - p->data_window.min.y + 1;
    assert_true(chl->num_channels <= 8);
    p->channel_count = chl->num_channels;
    size_t n = (size_t)p->width * (size_t)p->height;
    for (int c = 0; c < chl->num_channels; ++c) {
        p->channel[c] = chl->entries[c].name.str;
        p->type[c] = chl->entries[c].pixel_type;
        p->bits[c] = calloc(n, sizeof(uint32_t));
        assert_non_null(p->bits[c]);
    }
    /* Decoded into per-channel planes of the file's own type, then widened
     * to 32 bits. */
    unsigned char *plane[8];
    for (int c = 0; c < p->channel_count; ++c) {
        plane[c] = malloc(n * 4);
        assert_non_null(plane[c]);
    }
    exr_decode_pipeline_t dec;
    memset(&dec, 0, sizeof dec);
    int started = 0;
    for (int y = p->data_window.min.y; y <= p->data_window.max.y; y += lines) {
        exr_chunk_info_t ci;
        assert_int_equal(exr_read_scanline_chunk_info(ctxt, part, y, &ci), EXR_ERR_SUCCESS);
        if (!started)
            assert_int_equal(exr_decoding_initialize(ctxt, part, &ci, &dec),
                             EXR_ERR_SUCCESS);
        else
            assert_int_equal(exr_decoding_update(ctxt, part, &ci, &dec),
                             EXR_ERR_SUCCESS);
        for (int i = 0; i < dec.channel_count; ++i) {
            exr_coding_channel_info_t *ch = &dec.channels[i];
            int c = exr_channel(p, ch->channel_name);
            int es = ch->bytes_per_element;
            assert_true(c >= 0);
            ch->user_bytes_per_element = (int16_t)es;
            ch->user_data_type = ch->data_type;
            ch->user_pixel_stride = es;
            ch->user_line_stride = es * p->width;
            ch->decode_to_ptr = plane[c] + (size_t)(ci.start_y - p->data_window.min.y) *
                                               (size_t)p->width * (size_t)es;
        }
        if (!started) {
            assert_int_equal(exr_decoding_choose_default_routines(ctxt, part, &dec),
                             EXR_ERR_SUCCESS);
            started = 1;
        }
        assert_int_equal(exr_decoding_run(ctxt, part, &dec), EXR_ERR_SUCCESS);
    }
    if (started) exr_decoding_destroy(ctxt, &dec);
    for (int c = 0; c < p->channel_count; ++c) {
        for (size_t i = 0; i < n; ++i) {
            if (p->type[c] == EXR_PIXEL_HALF) {
                uint16_t h;
                memcpy(&h, plane[c] + 2 * i, 2);
                p->bits[c][i] = h;
            } else {
                memcpy(&p->bits[c][i], plane[c] + 4 * i, 4);
            }
        }
        free(plane[c]);
    }
}

/* Reads the whole file; fails the test if OpenEXR cannot. */
static inline void exr_file_read(const char *path, exr_file_data *f)
{
    int count;
    memset(f, 0, sizeof *f);
    assert_int_equal(exr_start_read(&f->ctxt, path, NULL), EXR_ERR_SUCCESS);
    assert_int_equal(exr_get_count(f->ctxt, &count), EXR_ERR_SUCCESS);
    f->part_count = count;
    f->parts = calloc((size_t)count, sizeof *f->parts);
    assert_non_null(f->parts);
    for (int p = 0; p < count; ++p) {
        exr_storage_t storage;
        assert_int_equal(exr_get_storage(f->ctxt, p, &storage), EXR_ERR_SUCCESS);
        assert_int_equal(storage, EXR_STORAGE_SCANLINE);
        exr_read_part(f->ctxt, p, &f->parts[p]);
    }
}

static inline void exr_file_free(exr_file_data *f)
{
    for (int p = 0; p < f->part_count; ++p)
        for (int c = 0; c < f->parts[p].channel_count; ++c)
            free(f->parts[p].bits[c]);
    free(f->parts);
    exr_finish(&f->ctxt);
    memset(f, 0, sizeof *f);
}

/* A string attribute of a part ("" if missing, which then fails). */
static inline const char *exr_string_attr(const exr_file_data *f, int part,
                                          const char *name)
{
    const char *s = NULL;
    int32_t len = 0;
    assert_int_equal(exr_attr_get_string(f->ctxt, part, name, &len, &s),
                     EXR_ERR_SUCCESS);
    return s ? s : "";
}

static inline double exr_double_attr(const exr_file_data *f, int part,
                                     const char *name)
{
    double v = NAN;
    assert_int_equal(exr_attr_get_double(f->ctxt, part, name, &v), EXR_ERR_SUCCESS);
    return v;
}

#endif
