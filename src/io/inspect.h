/* inspect.h - what a file holds, behind `tsbrdf info`: a MERL table or
 * any EXR file (internal: the program's job, not a BRDF library's, so it
 * is not in tsbrdf.h and libtsbrdf does not export it). */
#ifndef TSB_INSPECT_H
#define TSB_INSPECT_H

#include "tsbrdf.h"

typedef enum tsb_info_kind {
    TSB_INFO_MERL = 1,
    TSB_INFO_EXR = 2,
    TSB_INFO_RGL = 3          /* an RGL .bsdf (tensor_file) container      */
} tsb_info_kind;

typedef struct tsb_info_channel {
    char name[64];
    char type[16];            /* "half", "float", "uint", "double"         */
    int x_sampling, y_sampling; /* EXR subsampling; MERL: 1, 1             */
    unsigned long long count; /* cells counted: MERL 1,458,000; EXR the
                                 full-resolution level (0 for deep parts) */
    unsigned long long zeros, negatives, nonfinite; /* -0 counts as zero;
                                 negatives and zeros are finite cells     */
    double min, max;          /* over the finite cells; 0 if there are none */
} tsb_info_channel;

typedef struct tsb_info_attr {
    char name[64];
    char type[32];            /* the EXR attribute type name               */
    char value[512];          /* the value as text (may be cut short)      */
} tsb_info_attr;

typedef struct tsb_info_part {
    char name[64];            /* EXR part name ("" if none); MERL: "table" */
    int width, height;        /* EXR data window size; MERL: 180 x 8100    */
    char storage[16];         /* "scanline", "tiled", "deepscanline",
                                 "deeptile"; MERL: "planar"                */
    char compression[16];     /* "none", "zip", ... (OpenEXR's names)      */
    int channel_count;
    tsb_info_channel *channels;
    int attr_count;
    tsb_info_attr *attrs;
} tsb_info_part;

typedef struct tsb_info {
    tsb_info_kind kind;
    long long file_size;      /* bytes                                     */
    int dims[3];              /* MERL: 90 90 180; EXR: 0                   */
    int part_count;
    tsb_info_part *parts;
} tsb_info;

/* Reads the file at path and fills a newly allocated description (free it
 * with tsb_info_free; *info is NULL on failure). The kind is told by
 * content, not by name: an RGL .bsdf by its magic "tensor_file\0"; an EXR
 * file by its magic number 76 2f 31 01; a MERL
 * table by its header 90 90 180 or its size, then checked as
 * tsb_merl_read() does (so a table of the wrong size is a truncated or
 * oversized table, with that said in diag).
 *   MERL: one part "table", channels R, G, B of type "double", with the
 *   statistics of the values a reader sees: stored value times the
 *   channel's scale (the -1 "no data" of measured tables is negative).
 *   RGL: one part "fields" (width x height = luminance's N x N), dims =
 *   (phi_i, theta_i, N) counts; one channel per field in file order (name,
 *   type "uint8", "float32", ..., count = elements, statistics of the
 *   values); attributes: "version" ("1.0"), "description" (its text,
 *   quoted and escaped), then per field its name, type "float32[1, 64, 3,
 *   160, 160]" and value "offset O, B bytes". Malformed containers (see
 *   formats/rgl-bsdf.md) and files that lack or mistype a field Mitsuba's
 *   measured needs are TSB_ERR_FORMAT with the reason.
 *   EXR: every part with its attributes (sorted by name, values as text:
 *   shortest round-trip numbers, strings quoted, other types "<N
 *   bytes>") and channels. Names and strings from the file are printable
 *   text: valid UTF-8 of printable characters as it is; '\\', '"', \n, \t
 *   escaped; the other C0 controls and DEL as \xHH; C1 controls (U+009B
 *   is a terminal's CSI), line separators, bidi controls, BOM and
 *   noncharacters as \uXXXX; bytes that are not valid UTF-8 as \xHH; a cut text ends in
 *   "..." on a character boundary. Every chunk of every
 *   part and level is read and decoded, one chunk in memory at a time; the
 *   statistics cover the full-resolution level; deep parts are listed and
 *   their chunks located, but their values are not read (count 0).
 * TSB_ERR_IO if the file cannot be opened or read, or is not a regular
 * file (a directory, a pipe); TSB_ERR_FORMAT if it is neither kind, or is
 * truncated or damaged anywhere, or a chunk decodes to more than 1 GiB;
 * TSB_ERR_NOMEM. Reentrant: OpenEXR's messages go to diag, never to
 * stderr. */
tsb_status tsb_info_read(const char *path, tsb_info **info, tsb_diag *diag);
/* Frees a description (NULL is fine). */
void tsb_info_free(tsb_info *info);

#endif
