/* exr_seeds.c - makes the small EXR files of tests/fuzz/corpus/info: one
 * per storage, pixel type and lossless compression that tsb_info_read
 * decodes, a few hundred bytes each, written with OpenEXR's C API.
 *     exr_seeds DIR      writes DIR/exr_<name> for each (no .exr: the
 *                        files are committed, and *.exr is ignored)
 * Built with the fuzz targets (TSB_FUZZ); tests/fuzz/run.sh does not run
 * it: its output is committed, and is to be made again only if this list
 * changes. */
#include <openexr.h>

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct seed_part {
    const char *name;
    exr_storage_t storage;
    int width, height;
    exr_compression_t compression;
    exr_pixel_type_t type;
    int tile, mipmap; /* tiled: tile size, and whether mipmapped */
    int chroma;       /* a channel "C" sampled 2 x 2 (scanline only) */
} seed_part;

typedef struct seed {
    const char *file;
    int parts;
    seed_part part[2];
} seed;

static const seed seeds[] = {
    {"scan_none_half", 1, {{"", EXR_STORAGE_SCANLINE, 4, 4, EXR_COMPRESSION_NONE, EXR_PIXEL_HALF, 0, 0, 0}}},
    {"scan_none_chroma", 1, {{"", EXR_STORAGE_SCANLINE, 4, 4, EXR_COMPRESSION_NONE, EXR_PIXEL_FLOAT, 0, 0, 1}}},
    {"scan_rle_uint", 1, {{"", EXR_STORAGE_SCANLINE, 5, 3, EXR_COMPRESSION_RLE, EXR_PIXEL_UINT, 0, 0, 0}}},
    {"scan_zips_float", 1, {{"", EXR_STORAGE_SCANLINE, 4, 4, EXR_COMPRESSION_ZIPS, EXR_PIXEL_FLOAT, 0, 0, 0}}},
    {"scan_zip_float", 1, {{"", EXR_STORAGE_SCANLINE, 3, 18, EXR_COMPRESSION_ZIP, EXR_PIXEL_FLOAT, 0, 0, 0}}},
    {"scan_piz_half", 1, {{"", EXR_STORAGE_SCANLINE, 4, 4, EXR_COMPRESSION_PIZ, EXR_PIXEL_HALF, 0, 0, 0}}},
    {"tiled_zip_float", 1, {{"", EXR_STORAGE_TILED, 6, 5, EXR_COMPRESSION_ZIP, EXR_PIXEL_FLOAT, 4, 0, 0}}},
    {"tiled_mip_rle_half", 1, {{"", EXR_STORAGE_TILED, 4, 4, EXR_COMPRESSION_RLE, EXR_PIXEL_HALF, 4, 1, 0}}},
    {"multipart", 2,
     {{"scan", EXR_STORAGE_SCANLINE, 4, 2, EXR_COMPRESSION_NONE, EXR_PIXEL_HALF, 0, 0, 0},
      {"tiles", EXR_STORAGE_TILED, 4, 4, EXR_COMPRESSION_PIZ, EXR_PIXEL_FLOAT, 4, 0, 0}}},
};

#define TRY(call)                                                            \
    do {                                                                     \
        exr_result_t rv_ = (call);                                           \
        if (rv_ != EXR_ERR_SUCCESS) {                                        \
            fprintf(stderr, "exr_seeds: %s: %s\n", #call,                    \
                    exr_get_default_error_message(rv_));                     \
            return -1;                                                       \
        }                                                                    \
    } while (0)

/* Encodes one chunk; every sample holds 1 + its index (any type: the
 * low bytes of that number suffice for a seed). */
static int write_chunk(exr_context_t c, int p, const exr_chunk_info_t *ci,
                       exr_encode_pipeline_t *enc, int *started)
{
    unsigned char *bufs[8] = {NULL};
    int i, rc = 0;

    if (!*started)
        TRY(exr_encoding_initialize(c, p, ci, enc));
    else
        TRY(exr_encoding_update(c, p, ci, enc));
    for (i = 0; i < enc->channel_count && i < 8; i++) {
        exr_coding_channel_info_t *ch = &enc->channels[i];
        size_t n = (size_t)ch->width * (size_t)ch->height, k;
        bufs[i] = calloc(n + 1, (size_t)ch->bytes_per_element);
        if (!bufs[i])
            return -1;
        for (k = 0; k < n * (size_t)ch->bytes_per_element; k++)
            bufs[i][k] = (unsigned char)(k % 7 == 0 ? 0x3c : k + (size_t)i);
        ch->encode_from_ptr = bufs[i];
        ch->user_pixel_stride = ch->bytes_per_element;
        ch->user_line_stride = ch->width * ch->bytes_per_element;
        ch->user_bytes_per_element = ch->bytes_per_element;
        ch->user_data_type = ch->data_type;
    }
    if (!*started)
        TRY(exr_encoding_choose_default_routines(c, p, enc));
    *started = 1;
    if (exr_encoding_run(c, p, enc) != EXR_ERR_SUCCESS)
        rc = -1;
    for (i = 0; i < 8; i++)
        free(bufs[i]);
    return rc;
}

static int write_part(exr_context_t c, int p, const seed_part *sp)
{
    exr_encode_pipeline_t enc = EXR_ENCODE_PIPELINE_INITIALIZER;
    int started = 0, rc = 0;

    if (sp->storage == EXR_STORAGE_SCANLINE) {
        int32_t lines, y;
        TRY(exr_get_scanlines_per_chunk(c, p, &lines));
        for (y = 0; rc == 0 && y < sp->height; y += lines) {
            exr_chunk_info_t ci;
            TRY(exr_write_scanline_chunk_info(c, p, y, &ci));
            rc = write_chunk(c, p, &ci, &enc, &started);
        }
    } else {
        int32_t levels, ly, l, tx, ty, lw, lh;
        TRY(exr_get_tile_levels(c, p, &levels, &ly));
        for (l = 0; rc == 0 && l < levels; l++) {
            TRY(exr_get_level_sizes(c, p, l, l, &lw, &lh));
            for (ty = 0; rc == 0 && ty * sp->tile < lh; ty++)
                for (tx = 0; rc == 0 && tx * sp->tile < lw; tx++) {
                    exr_chunk_info_t ci;
                    TRY(exr_write_tile_chunk_info(c, p, tx, ty, l, l, &ci));
                    rc = write_chunk(c, p, &ci, &enc, &started);
                }
        }
    }
    if (started)
        exr_encoding_destroy(c, &enc);
    return rc;
}

static int write_seed(const char *dir, const seed *s)
{
    static const char *names[] = {"A", "B", "G", "R"};
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    exr_attr_box2i_t display;
    exr_context_t c;
    char path[4096];
    int p, i, rc = 0;

    display.min.arr[0] = display.min.arr[1] = 0;
    display.max.arr[0] = display.max.arr[1] = 3;
    snprintf(path, sizeof path, "%s/exr_%s", dir, s->file);
    TRY(exr_start_write(&c, path, EXR_WRITE_FILE_DIRECTLY, &init));
    for (p = 0; p < s->parts; p++) {
        const seed_part *sp = &s->part[p];
        int idx;
        TRY(exr_add_part(c, sp->name, sp->storage, &idx));
        TRY(exr_initialize_required_attr_simple(c, p, sp->width, sp->height,
                                                sp->compression));
        /* One display window for all parts, as C++ readers require. */
        TRY(exr_set_display_window(c, p, &display));
        if (sp->storage == EXR_STORAGE_TILED)
            TRY(exr_set_tile_descriptor(
                c, p, (uint32_t)sp->tile, (uint32_t)sp->tile,
                sp->mipmap ? EXR_TILE_MIPMAP_LEVELS : EXR_TILE_ONE_LEVEL,
                EXR_TILE_ROUND_DOWN));
        for (i = 0; i < 4; i++)
            TRY(exr_add_channel(c, p, names[i], sp->type,
                                EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1));
        if (sp->chroma)
            TRY(exr_add_channel(c, p, "C", EXR_PIXEL_HALF,
                                EXR_PERCEPTUALLY_LOGARITHMIC, 2, 2));
        TRY(exr_attr_set_string(c, p, "comment", "seed"));
    }
    TRY(exr_write_header(c));
    for (p = 0; rc == 0 && p < s->parts; p++)
        rc = write_part(c, p, &s->part[p]);
    if (rc == 0)
        TRY(exr_finish(&c));
    else
        exr_finish(&c);
    return rc;
}

int main(int argc, char **argv)
{
    size_t i;

    if (argc != 2) {
        fputs("usage: exr_seeds DIR\n", stderr);
        return 2;
    }
    for (i = 0; i < sizeof seeds / sizeof seeds[0]; i++)
        if (write_seed(argv[1], &seeds[i]) != 0)
            return 1;
    return 0;
}
