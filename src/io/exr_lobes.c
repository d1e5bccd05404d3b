/* exr_lobes.c - lobe images and image slices as multi-part EXR files through
 * OpenEXR's C API (OpenEXRCore 3.1; formats/exr-lobes.md is the layout).
 *
 * How the file is made, and why:
 *   - Bytes go through our own write function (a pwrite at the offset
 *     OpenEXR asks for) into a tsb_safe_file, the temporary beside the
 *     target that is renamed over it only when the file is complete. So
 *     OpenEXR never creates, renames or deletes a file itself: its own
 *     temporary would be left behind by an interrupt, and exr_finish() on
 *     an incomplete write deletes the file it was given and still returns
 *     success, so completeness is our bookkeeping, not its status.
 *   - OpenEXR enforces the order of chunks: parts 0..N-1, and within a
 *     part increasing y. All chunks of all parts form one sequence, cut
 *     into units (runs of about 1 MiB of pixels of one part). Threads take
 *     units in order; each evaluates the rows of its unit and compresses
 *     its chunks with its own encode pipeline (yield and write functions
 *     NULL, so exr_encoding_run() only packs and compresses), straight into
 *     the place each chunk will have in the file; then whichever thread
 *     finds the next unit ready hands its chunks to
 *     exr_write_scanline_chunk() in order and writes the unit with one
 *     pwrite (see "Scheduling" below). Evaluation and compression run in
 *     parallel, OpenEXR's bookkeeping in sequence; a chunk's bytes depend
 *     on nothing but its pixels, so the file is the same for every number
 *     of threads.
 *   - Memory: what is in flight is bounded by the work there is and by a
 *     budget. Each thread costs its buffers and encode pipeline (for PIZ
 *     and ZIP, OpenEXR's scratch is several times a chunk: PIZ alone
 *     keeps 2 MiB of Huffman tables per thread), each slot one unit of
 *     uncompressed bytes (the most a compressed unit can take). The rule:
 *     threads x thread cost + slots x unit <= max(64 MiB, 2 x the
 *     expected output) - the program's baseline, where the expected
 *     output is the file's size without compression and 0 with it (a
 *     compressed size is known only at the end), so that the peak stays
 *     within twice the file or 64 MiB, whichever is larger. Within that,
 *     the threads are as many as asked but never more than the units, with
 *     one slot each plus a spare, and then up to 2 x threads + 1 slots
 *     (never more than the units); at least one thread and one slot
 *     whatever the budget (plan_memory()). Uncompressed output at two
 *     threads is never held back: its budget is the file's own size.
 *   - OpenEXR's error handler prints to stderr by default; ours stays
 *     silent. It cannot record OpenEXR's detailed text either: in 3.1.5
 *     the only way from a context to our data, exr_get_user_data(), takes
 *     the context's mutex while the header is being defined, and the
 *     handler is called with that mutex held (a deadlock, tried). So every
 *     call is checked here, and the message says which call failed on
 *     which part, with OpenEXR's name for the code. */
#include "io.h"
#include "exr_pixels.h"

#include <float.h>
#include <sched.h>
#include <math.h>
#include <openexr.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Our compression values are OpenEXR's. */
typedef char tsb_exr_rle_is_1[(int)TSB_EXR_RLE == (int)EXR_COMPRESSION_RLE ? 1 : -1];
typedef char tsb_exr_piz_is_4[(int)TSB_EXR_PIZ == (int)EXR_COMPRESSION_PIZ ? 1 : -1];

/* Bumped whenever the layout of formats/exr-lobes.md changes. */
#define FORMAT_VERSION 1

/* R, G, B, A in our buffers; the file sorts them by name (A, B, G, R). */
static const char *const channel_names[4] = { "R", "G", "B", "A" };

/* ------------------------------------------------------------------ */
/* Pixel values as stored.                                             */
/* ------------------------------------------------------------------ */

/* A double as the nearest float (ties to even), and the largest float
 * for a finite value beyond it (where an IEEE conversion would give inf:
 * a file holds the largest finite value of its type there, as rho is never
 * inf), without relying on the undefined behaviour of C's conversion out
 * of range. */
static float to_float(double v)
{
    const double limit = 0x1.ffffffp127; /* FLT_MAX + half an ulp */
    if (isinf(v)) return (float)v;
    if (v >= limit) return FLT_MAX;
    if (v <= -limit) return -FLT_MAX;
    return (float)v;
}

/* Halves: tsb_half_from_double (numbers.c). */

/* ------------------------------------------------------------------ */
/* The job.                                                            */
/* ------------------------------------------------------------------ */

/* Bytes for the file at offset start, gathered so that they reach it in
 * one system call (write_at()). */
typedef struct byte_run {
    unsigned char *data;
    size_t len, cap;
    uint64_t start;
} byte_run;

typedef struct exr_job {
    const tsb_model *model;
    const tsb_image *images;   /* one per part                           */
    int count;
    int width, height;
    int half;                  /* channels HALF, else FLOAT              */
    exr_compression_t compression;
    tsb_progress_fn progress;
    void *progress_user;
    exr_context_t ctxt;
    tsb_safe_file file;
    byte_run *stage;           /* where the writing thread gathers the
                                  bytes of the unit it writes, or NULL   */
    byte_run pending;          /* other writes not yet in the file       */
    int lines;                 /* scanlines per chunk                    */
    int chunks;                /* chunks per part                        */
    int cancel;                /* shared: stop (user, or a failure); atomic */
    tsb_status error;          /* first failure: only in tsb_exr_error   */
    tsb_diag why;              /* its detail                             */
} exr_job;

static int stopped(exr_job *job)
{
    int v;
    TSB_OMP(omp atomic read)
    v = job->cancel;
    return v;
}

/* Records the first failure of any thread (with its detail, printf-style)
 * and stops the others. Returns st. */
static tsb_status fail(exr_job *job, tsb_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static tsb_status fail(exr_job *job, tsb_status st, const char *fmt, ...)
{
    TSB_OMP(omp critical(tsb_exr_error))
    {
        if (job->error == TSB_OK) {
            job->error = st;
            va_list ap;
            va_start(ap, fmt);
            int n = vsnprintf(job->why.message, sizeof job->why.message, fmt, ap);
            va_end(ap);
            if (n < 0) job->why.message[0] = '\0';
        }
    }
    TSB_OMP(omp atomic write)
    job->cancel = 1;
    return st;
}

/* An OpenEXR result as ours: "OpenEXR: WHAT: CODE (text)". An I/O error of
 * our write function has already been recorded with its system error, and
 * stays the reported one. */
static tsb_status exr_check(exr_job *job, exr_result_t rv, const char *what,
                            int part)
{
    if (rv == EXR_ERR_SUCCESS) return TSB_OK;
    tsb_status st = rv == EXR_ERR_OUT_OF_MEMORY ? TSB_ERR_NOMEM : TSB_ERR_EXR;
    if (part >= 0)
        return fail(job, st, "OpenEXR: %s (part %d): %s (%s)", what, part,
                    exr_get_error_code_as_string(rv),
                    exr_get_default_error_message(rv));
    return fail(job, st, "OpenEXR: %s: %s (%s)", what,
                exr_get_error_code_as_string(rv),
                exr_get_default_error_message(rv));
}

/* OpenEXR's error handler: silent (see the top of this file). */
static void quiet_handler(exr_const_context_t ctxt, exr_result_t code,
                          const char *msg)
{
    (void)ctxt;
    (void)code;
    (void)msg;
}

/* OpenEXR writes a chunk as two small writes (its 12-byte header, then
 * the data: 4 KiB for a 256-pixel FLOAT scanline), which as system calls
 * would cost more than computing the pixels. So writes are gathered into
 * runs of consecutive bytes: the chunks of a unit into its stage, where
 * their data already is (one pwrite per unit), everything else (the
 * header, the offset tables) into job->pending, up to PENDING_BYTES at a
 * time. Every byte has its place in the file, so the order of the pwrites
 * does not matter. */
#define PENDING_BYTES ((size_t)1 << 20)

/* Takes the bytes if they continue the run (or it is empty) and fit.
 * Bytes that are already in the run's buffer (a chunk placed where it
 * belongs) are not copied; bytes placed beyond their spot are moved down,
 * never up (which could overwrite a chunk not yet written). */
static int run_append(byte_run *r, const void *data, size_t size,
                      uint64_t offset)
{
    if (!r->data || size > r->cap - r->len) return 0;
    if (r->len == 0) r->start = offset;
    else if (offset != r->start + r->len) return 0;
    /* Compared as integers: pointers into different objects have no
     * order in C. */
    uintptr_t src = (uintptr_t)data, dst = (uintptr_t)(r->data + r->len);
    int inside = src >= (uintptr_t)r->data && src < (uintptr_t)(r->data + r->cap);
    if (inside && src < dst) return 0;
    if (src != dst) memmove(r->data + r->len, data, size);
    r->len += size;
    return 1;
}

static tsb_status put_bytes(exr_job *job, const void *data, size_t size,
                            uint64_t offset)
{
    tsb_diag why;
    tsb_status st = tsb_safe_write_at(&job->file, data, size,
                                      (long long)offset, &why);
    if (st != TSB_OK) fail(job, st, "%s", why.message);
    return st;
}

static tsb_status run_flush(exr_job *job, byte_run *r)
{
    tsb_status st = TSB_OK;
    if (r->len > 0) st = put_bytes(job, r->data, r->len, r->start);
    r->len = 0;
    return st;
}

/* OpenEXR's write function: the bytes at their offset in our temporary.
 * OpenEXR calls it from one thread at a time (under its context lock). */
static int64_t write_at(exr_const_context_t ctxt, void *user, const void *buf,
                        uint64_t size, uint64_t offset,
                        exr_stream_error_func_ptr_t error_cb)
{
    exr_job *job = user;
    (void)ctxt;
    (void)error_cb;
    if (offset > (uint64_t)INT64_MAX - size || size > SIZE_MAX) return -1;
    if ((job->stage && run_append(job->stage, buf, (size_t)size, offset)) ||
        run_append(&job->pending, buf, (size_t)size, offset))
        return (int64_t)size;
    if (run_flush(job, &job->pending) != TSB_OK) return -1;
    if (!run_append(&job->pending, buf, (size_t)size, offset) &&
        put_bytes(job, buf, (size_t)size, offset) != TSB_OK)
        return -1;
    return (int64_t)size;
}

/* ------------------------------------------------------------------ */
/* Header.                                                             */
/* ------------------------------------------------------------------ */

static const char model_text[] =
    "Torrance-Sparrow 1967: rho = rho_d + s F(psi') G D(alpha) / "
    "(cos psi cos theta), D = exp(-(c alpha_deg)^2)";
static const char units_text[] =
    "R, G, B: rho in 1/sr, no cosine factor; A: 1 valid, 0 outside the "
    "parameterization, below the horizon or without a finite value "
    "(R = G = B = 0 there)";
static const char lobe_param[] =
    "half-vector disk: (u, v) = (2 (x + 0.5) / N - 1, 1 - 2 (y + 0.5) / N), "
    "valid where u^2 + v^2 < 1; h = (u, v, sqrt(1 - u^2 - v^2)), "
    "w_i = (-sin psi, 0, cos psi), w_o = 2 (w_i . h) h - w_i";
static const char slice_param[] =
    "image slice: theta_h = (x + 0.5) / W * 90 deg (spacing square: "
    "((x + 0.5) / W)^2 * 90 deg), theta_d = (y + 0.5) / H * 90 deg; "
    "h = (sin theta_h, 0, cos theta_h), w_i = R_y(theta_h) (sin theta_d "
    "cos phi_d, sin theta_d sin phi_d, cos theta_d), w_o = 2 (w_i . h) h - w_i";

/* "R,G,B" of a per-channel parameter, each value the shortest decimal
 * that reads back as the same double (tsb_format_double), so nothing is
 * lost and every EXR tool shows it (exrheader prints no v3d values). */
static exr_result_t set_rgb(exr_context_t c, int part, const char *name,
                            const double v[TSB_CHANNELS])
{
    char text[3 * 32];
    size_t used = 0;
    for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
        if (ch > 0) text[used++] = ',';
        tsb_format_double(v[ch], TSB_NUMBER_ATTRIBUTE, text + used,
                          sizeof text - used);
        used += strlen(text + used);
    }
    return exr_attr_set_string(c, part, name, text);
}

/* The attributes that make a part explain itself (formats/exr-lobes.md). */
static tsb_status set_attributes(exr_job *job, int part)
{
    exr_context_t c = job->ctxt;
    const tsb_material *m = &job->model->mat;
    const tsb_image *im = &job->images[part];
    char effects[64];
    tsb_effects_format(m->effects, effects, sizeof effects);
    exr_result_t rv = exr_attr_set_int(c, part, "tsbrdf:format_version",
                                       FORMAT_VERSION);
    if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:layout",
                                      im->slice ? "slice" : "lobes");
    if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:model", model_text);
    if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:units", units_text);
    if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:param",
                                      im->slice ? slice_param : lobe_param);
    if (!rv && im->slice) {
        rv = exr_attr_set_double(c, part, "tsbrdf:phi_d_deg", im->angle_deg);
        if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:spacing",
                                          im->square ? "square" : "linear");
    } else if (!rv) {
        rv = exr_attr_set_double(c, part, "tsbrdf:psi_deg", im->angle_deg);
    }
    if (!rv) rv = exr_attr_set_double(c, part, "tsbrdf:c_per_deg", m->c);
    if (!rv) rv = set_rgb(c, part, "tsbrdf:n", m->n);
    if (!rv) rv = set_rgb(c, part, "tsbrdf:k", m->k);
    if (!rv) rv = set_rgb(c, part, "tsbrdf:rho_d_per_sr", m->rho_d);
    if (!rv) rv = set_rgb(c, part, "tsbrdf:s_per_sr", m->s);
    if (!rv) rv = exr_attr_set_double(c, part, "tsbrdf:facet_norm_sr",
                                      job->model->norm);
    if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:effects", effects);
    if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:path",
                                      job->model->path == TSB_PATH_PAPER
                                          ? "paper" : "vector");
    if (!rv) rv = exr_attr_set_string(c, part, "tsbrdf:version", tsb_version());
    return exr_check(job, rv, "setting the tsbrdf attributes", part);
}

/* "psi_45", "phid_90": the part name of an image. */
static void part_name(const tsb_image *im, char *buf, size_t len)
{
    snprintf(buf, len, "%s_%g", im->slice ? "phid" : "psi", im->angle_deg);
    tsb_point_decimal(buf);
}

static tsb_status define_parts(exr_job *job)
{
    exr_pixel_type_t type = job->half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT;
    for (int p = 0; p < job->count; ++p) {
        char name[64];
        int index;
        part_name(&job->images[p], name, sizeof name);
        tsb_status st = exr_check(job, exr_add_part(job->ctxt, name,
                                                    EXR_STORAGE_SCANLINE, &index),
                                  "exr_add_part", p);
        if (st != TSB_OK) return st;
        /* Same data and display window for every part: C++ readers reject
         * a multi-part file whose display windows differ. */
        st = exr_check(job, exr_initialize_required_attr_simple(
                                job->ctxt, index, job->width, job->height,
                                job->compression),
                       "exr_initialize_required_attr_simple", p);
        for (int c = 0; st == TSB_OK && c < 4; ++c)
            st = exr_check(job, exr_add_channel(job->ctxt, index,
                                                channel_names[c], type,
                                                EXR_PERCEPTUALLY_LOGARITHMIC,
                                                1, 1),
                           "exr_add_channel", p);
        if (st == TSB_OK) st = set_attributes(job, index);
        if (st != TSB_OK) return st;
    }
    tsb_status st = exr_check(job, exr_write_header(job->ctxt),
                              "exr_write_header", -1);
    int32_t lines = 0, chunks = 0;
    if (st == TSB_OK)
        st = exr_check(job, exr_get_scanlines_per_chunk(job->ctxt, 0, &lines),
                       "exr_get_scanlines_per_chunk", 0);
    if (st == TSB_OK)
        st = exr_check(job, exr_get_chunk_count(job->ctxt, 0, &chunks),
                       "exr_get_chunk_count", 0);
    if (st == TSB_OK && (lines < 1 || chunks < 1))
        st = fail(job, TSB_ERR_EXR, "OpenEXR: %d scanlines per chunk, %d chunks",
                  (int)lines, (int)chunks);
    job->lines = lines;
    job->chunks = chunks;
    return st;
}

/* ------------------------------------------------------------------ */
/* Chunks.                                                             */
/* ------------------------------------------------------------------ */

/* A unit of work: a run of chunks of one part that one thread evaluates
 * and compresses, laid out as it will be in the file, then written in one
 * turn. Units rather than single chunks, so that a turn (OpenEXR's
 * bookkeeping, the chunk headers, one pwrite) is short next to the
 * evaluation of a unit. */
#define UNIT_BYTES ((size_t)1 << 20) /* raw pixel bytes of a unit */

/* Where a unit waits between its evaluation and its turn. */
typedef struct unit_slot {
    byte_run stage;            /* the unit's chunks, each after a gap for
                                  the chunk header OpenEXR writes first  */
    int *y;                    /* each chunk's first row,                */
    size_t *at, *size;         /* and where its data is in stage.data    */
    int n;                     /* chunks                                 */
    int unit;                  /* the unit it holds, -1: free            */
    int ready;                 /* evaluated: waiting for its turn        */
} unit_slot;

/* What each thread owns: the pixels of one chunk and its encode pipeline. */
typedef struct worker {
    double *row;               /* 4 * width doubles, one row             */
    unsigned char *planes;     /* 4 planes of lines * width values       */
    size_t plane_bytes;
    exr_encode_pipeline_t enc;
    int part;                  /* the pipeline's part, -1: none yet      */
} worker;

static tsb_status worker_init(worker *w, const exr_job *job)
{
    size_t esize = job->half ? 2 : 4, width = (size_t)job->width;
    memset(w, 0, sizeof *w);
    w->part = -1;
    w->plane_bytes = esize * width * (size_t)job->lines;
    w->row = malloc(sizeof *w->row * 4 * width);
    w->planes = malloc(4 * w->plane_bytes);
    return w->row && w->planes ? TSB_OK : TSB_ERR_NOMEM;
}

static void worker_free(worker *w, const exr_job *job)
{
    if (w->part >= 0) exr_encoding_destroy(job->ctxt, &w->enc);
    free(w->row);
    free(w->planes);
}

/* Evaluates rows y0 .. y0 + n - 1 of a part into the worker's planes. */
static void eval_rows(const exr_job *job, worker *w, int part, int y0, int n)
{
    const tsb_image *im = &job->images[part];
    const size_t width = (size_t)job->width;
    for (int r = 0; r < n; ++r) {
        tsb_image_row(job->model, im, y0 + r, 0, job->width, w->row);
        size_t at = (size_t)r * width;
        for (int c = 0; c < 4; ++c) {
            unsigned char *plane = w->planes + (size_t)c * w->plane_bytes;
            if (job->half) {
                uint16_t *out = (uint16_t *)(void *)plane + at;
                for (size_t x = 0; x < width; ++x)
                    out[x] = tsb_half_from_double(w->row[4 * x + (size_t)c]);
            } else {
                float *out = (float *)(void *)plane + at;
                for (size_t x = 0; x < width; ++x)
                    out[x] = to_float(w->row[4 * x + (size_t)c]);
            }
        }
    }
}

/* Points the pipeline's channels (in the file's order) at our planes;
 * needed again for every chunk. */
static void bind_channels(const exr_job *job, worker *w)
{
    const int esize = job->half ? 2 : 4;
    for (int i = 0; i < w->enc.channel_count; ++i) {
        exr_coding_channel_info_t *ch = &w->enc.channels[i];
        int c = 0;
        while (c < 3 && strcmp(ch->channel_name, channel_names[c]) != 0) ++c;
        ch->encode_from_ptr = w->planes + (size_t)c * w->plane_bytes;
        ch->user_pixel_stride = esize;
        ch->user_line_stride = esize * job->width;
        ch->user_bytes_per_element = (int16_t)esize;
        ch->user_data_type = (uint16_t)(job->half ? EXR_PIXEL_HALF
                                                  : EXR_PIXEL_FLOAT);
    }
}

/* Makes r->data hold at least need bytes (never during a turn: it may
 * move). */
static tsb_status reserve(exr_job *job, byte_run *r, size_t need)
{
    if (need <= r->cap) return TSB_OK;
    size_t more = need + need / 2;
    unsigned char *p = realloc(r->data, more);
    if (!p)
        return fail(job, TSB_ERR_NOMEM, "cannot allocate %zu bytes for "
                    "the chunks of a part", more);
    r->data = p;
    r->cap = more;
    return TSB_OK;
}

/* Bytes OpenEXR writes before a scanline chunk's data: part number (of a
 * multi-part file), first row, data size, each int32. */
static size_t chunk_header_bytes(const exr_job *job)
{
    return job->count > 1 ? 12 : 8;
}

/* Evaluates and compresses chunk k of a part as chunk i of a slot, its
 * bytes placed in the stage where they will sit in the file, a chunk
 * header's room after the previous chunk. Without compression the pipeline
 * packs straight into that place (the buffer is lent to it for the run and
 * taken back, so OpenEXR neither reuses nor frees it). */
static tsb_status encode_chunk(exr_job *job, worker *w, unit_slot *s,
                               int part, int k, int i)
{
    exr_chunk_info_t ci;
    exr_context_t c = job->ctxt;
    tsb_status st = exr_check(job, exr_write_scanline_chunk_info(
                                       c, part, k * job->lines, &ci),
                              "exr_write_scanline_chunk_info", part);
    if (st != TSB_OK) return st;
    eval_rows(job, w, part, ci.start_y, ci.height);
    if (w->part != part) {
        /* A pipeline belongs to one part. */
        if (w->part >= 0) exr_encoding_destroy(c, &w->enc);
        w->part = -1;
        st = exr_check(job, exr_encoding_initialize(c, part, &ci, &w->enc),
                       "exr_encoding_initialize", part);
        if (st != TSB_OK) return st;
        w->part = part;
        bind_channels(job, w);
        st = exr_check(job, exr_encoding_choose_default_routines(c, part, &w->enc),
                       "exr_encoding_choose_default_routines", part);
        if (st != TSB_OK) return st;
        /* Compress only: the write happens in order, in write_ready(). */
        w->enc.yield_until_ready_fn = NULL;
        w->enc.write_fn = NULL;
    } else {
        st = exr_check(job, exr_encoding_update(c, part, &ci, &w->enc),
                       "exr_encoding_update", part);
        if (st != TSB_OK) return st;
        bind_channels(job, w);
    }
    size_t pos = (i > 0 ? s->at[i - 1] + s->size[i - 1] : 0) +
                 chunk_header_bytes(job);
    const int in_place = job->compression == EXR_COMPRESSION_NONE;
    if (in_place) {
        if (reserve(job, &s->stage, pos + ci.unpacked_size) != TSB_OK)
            return TSB_ERR_NOMEM;
        w->enc.packed_buffer = s->stage.data + pos;
        w->enc.packed_alloc_size = ci.unpacked_size;
    }
    st = exr_check(job, exr_encoding_run(c, part, &w->enc), "exr_encoding_run",
                   part);
    size_t n = w->enc.compressed_bytes;
    const void *bytes = w->enc.compressed_buffer;
    if (in_place) {
        if (st == TSB_OK && (bytes != s->stage.data + pos || n > ci.unpacked_size))
            st = fail(job, TSB_ERR_EXR, "OpenEXR: exr_encoding_run (part %d): "
                      "the chunk was not packed in place", part);
        w->enc.packed_buffer = w->enc.compressed_buffer = NULL;
        w->enc.packed_alloc_size = w->enc.compressed_alloc_size = 0;
    } else if (st == TSB_OK) {
        if (reserve(job, &s->stage, pos + n) != TSB_OK) return TSB_ERR_NOMEM;
        memcpy(s->stage.data + pos, bytes, n);
    }
    s->y[i] = ci.start_y;
    s->at[i] = pos;
    s->size[i] = n;
    return st;
}

/* ------------------------------------------------------------------ */
/* Scheduling: units evaluated in parallel, written strictly in order.  */
/*                                                                     */
/* Threads take units in increasing order, each evaluates its unit into */
/* a free slot and marks it ready; then whoever finds the next unit to  */
/* write ready (and the writer lock free) writes every ready unit in    */
/* order, including other threads' units, and goes back to evaluating.  */
/* No thread waits for a turn, so a thread the system pauses stalls     */
/* nobody (OpenMP's ordered construct made the others spin behind it); */
/* a thread waits only when every slot is full, which bounds memory to  */
/* the slots (plan_memory(): 1 to 2 per thread + 1, within the budget). */
/* Any number of slots from one works: the slot of the unit next to be  */
/* written is always free for it (see take_unit()). A chunk's bytes     */
/* depend on its pixels alone, so the file is the same for every number */
/* of threads.                                                          */
/* ------------------------------------------------------------------ */

#ifdef _OPENMP
typedef omp_lock_t tsb_lock;
static void lock_init(tsb_lock *l) { omp_init_lock(l); }
static void lock_destroy(tsb_lock *l) { omp_destroy_lock(l); }
static void lock_take(tsb_lock *l) { omp_set_lock(l); }
static int lock_try(tsb_lock *l) { return omp_test_lock(l); }
static void lock_give(tsb_lock *l) { omp_unset_lock(l); }
#else
typedef int tsb_lock; /* one thread: nothing to exclude */
static void lock_init(tsb_lock *l) { *l = 0; }
static void lock_destroy(tsb_lock *l) { (void)l; }
static void lock_take(tsb_lock *l) { (void)l; }
static int lock_try(tsb_lock *l) { (void)l; return 1; }
static void lock_give(tsb_lock *l) { (void)l; }
#endif

typedef struct schedule {
    unit_slot *slots;
    int nslots;
    int unit;                  /* chunks per unit (the last may have fewer) */
    int per_part;              /* units per part                          */
    int units;                 /* in all                                  */
    int next_take;             /* the next unit to evaluate   } under     */
    int next_write;            /* the next unit to write      } state     */
    tsb_lock state;            /* slots' unit and ready, the two above    */
    tsb_lock writer;           /* held by the thread writing units        */
} schedule;

/* Whether the next unit to write is ready (and which slot holds it). */
static unit_slot *next_ready(schedule *sc)
{
    unit_slot *s = NULL;
    lock_take(&sc->state);
    if (sc->next_write < sc->units) {
        unit_slot *t = &sc->slots[sc->next_write % sc->nslots];
        if (t->unit == sc->next_write && t->ready) s = t;
    }
    lock_give(&sc->state);
    return s;
}

/* One unit's turn: its chunks handed to OpenEXR in order (which writes
 * their headers into the gaps and finds their data in place), then the
 * whole unit in one pwrite. */
static void write_unit(exr_job *job, schedule *sc, unit_slot *s)
{
    const int part = s->unit / sc->per_part;
    const int k0 = (s->unit % sc->per_part) * sc->unit;
    const double total = (double)job->count * job->chunks;
    s->stage.len = 0;
    job->stage = &s->stage;
    for (int i = 0; i < s->n && !stopped(job); ++i) {
        exr_check(job, exr_write_scanline_chunk(job->ctxt, part, s->y[i],
                                                s->stage.data + s->at[i],
                                                s->size[i]),
                  "exr_write_scanline_chunk", part);
        double done = (double)part * job->chunks + k0 + i + 1;
        if (!stopped(job) && job->progress &&
            job->progress(job->progress_user, done / total)) {
            TSB_OMP(omp atomic write)
            job->cancel = 1;
        }
    }
    job->stage = NULL;
    run_flush(job, &s->stage);
}

/* Writes every ready unit in order, if no other thread is doing so. The
 * check after giving the lock back catches a unit that became ready while
 * it was held (its thread found the lock taken and went on). */
static void write_ready(exr_job *job, schedule *sc)
{
    while (!stopped(job) && lock_try(&sc->writer)) {
        unit_slot *s;
        while (!stopped(job) && (s = next_ready(sc)) != NULL) {
            write_unit(job, sc, s);
            lock_take(&sc->state);
            s->unit = -1;
            s->ready = 0;
            sc->next_write++;
            lock_give(&sc->state);
        }
        lock_give(&sc->writer);
        if (!next_ready(sc)) break;
    }
}

/* Takes the next unit and a slot for it; NULL when none is left (or on a
 * stop). Waits, helping to write, while the unit's slot still holds the
 * unit nslots before it. */
static unit_slot *take_unit(exr_job *job, schedule *sc)
{
    int g;
    lock_take(&sc->state);
    g = sc->next_take < sc->units ? sc->next_take++ : -1;
    lock_give(&sc->state);
    if (g < 0) return NULL;
    unit_slot *s = &sc->slots[g % sc->nslots];
    while (!stopped(job)) {
        int free_now;
        lock_take(&sc->state);
        /* Free for g once unit g - nslots, the slot's previous user, is
         * written: an empty slot alone is not enough, or a later unit
         * g + nslots taken meanwhile could seize it first and wait
         * forever behind g (both threads then spin here). */
        free_now = s->unit < 0 && sc->next_write > g - sc->nslots;
        if (free_now) {
            s->unit = g;
            s->ready = 0;
        }
        lock_give(&sc->state);
        if (free_now) {
            int k0 = (g % sc->per_part) * sc->unit;
            s->n = job->chunks - k0 < sc->unit ? job->chunks - k0 : sc->unit;
            return s;
        }
        write_ready(job, sc);
        sched_yield();
    }
    return NULL;
}

/* ------------------------------------------------------------------ */
/* Memory: how many threads and slots the budget allows.                */
/* ------------------------------------------------------------------ */

/* The budget is max(MEMORY_FLOOR, 2 x the expected output) for the whole
 * process; what the program holds besides threads and slots (code,
 * libraries, OpenEXR's context with its headers and offset tables, the
 * pending run) is estimated as BASELINE_BYTES plus a little per part and
 * per chunk and taken off first. */
#define MEMORY_FLOOR ((double)(64u << 20))
#define BASELINE_BYTES ((double)(8u << 20))

/* The bytes one thread holds whatever its unit: its stack and malloc
 * arena, one row of doubles, the planes of one chunk (chunk bytes) and
 * its encode pipeline, whose buffers are OpenEXR's: the packed chunk, the
 * compressed chunk and the compressor's scratch. Measured with 3.1.5
 * (ru_maxrss at 1 to 1024 threads, every compression, widths 256 to
 * 16384), rounded up:
 *   NONE  packs into our stage (nothing of its own);
 *   RLE   packed + compressed + a scratch chunk;
 *   ZIPS, ZIP  the same, plus zlib's deflate state (256 KiB window and
 *         hash, allocated by every compress2() call);
 *   PIZ   the same, plus a 2 MiB table (bitmap, lut and the Huffman
 *         coder's 1.75 MiB of frequencies and heap), whatever the chunk. */
static double thread_bytes(const exr_job *job, double chunk)
{
    double b = (double)(256u << 10) + 32.0 * job->width + chunk;
    switch (job->compression) {
    case EXR_COMPRESSION_NONE: break;
    case EXR_COMPRESSION_RLE: b += 3 * chunk; break;
    case EXR_COMPRESSION_ZIPS:
    case EXR_COMPRESSION_ZIP: b += 3 * chunk + (double)(384u << 10); break;
    default: b += 3 * chunk + (double)(2u << 20); break; /* PIZ */
    }
    return b;
}

/* The file without compression: what the budget doubles. Compressed, the
 * size is not known before the end (dense floats shrink by 5 %, zeros to
 * nothing), so only the floor counts. */
static double expected_output(const exr_job *job, double chunk_headers)
{
    if (job->compression != EXR_COMPRESSION_NONE) return 0;
    return (double)job->count *
           ((double)job->height * job->width * 4 * (job->half ? 2 : 4) +
            (double)job->chunks * (8 + chunk_headers));
}

/* Threads (at most want, never more than the units) and slots such that
 * threads x thread_bytes + slots x unit bytes fits the budget: the most
 * threads for which one slot each and a spare fit, then up to 2 x threads
 * + 1 slots (no more than the units) as the rest allows. At least one
 * thread and one slot, whatever the budget: one thread with one slot
 * evaluates, writes and reuses it, and that is the least any file needs. */
static void plan_memory(const exr_job *job, const schedule *sc, int want,
                        int *threads, int *slots)
{
    double chunk = (double)job->lines * job->width * 4 * (job->half ? 2 : 4);
    double header = (double)chunk_header_bytes(job);
    double unit = (double)sc->unit * (chunk + header);
    double per_thread = thread_bytes(job, chunk);
    double budget = 2 * expected_output(job, header);
    if (budget < MEMORY_FLOOR) budget = MEMORY_FLOOR;
    budget -= BASELINE_BYTES + (double)job->count * (8192 + 16.0 * job->chunks);
    int t = want < sc->units ? want : sc->units;
    if (t < 1) t = 1;
    while (t > 1) {
        int need = t + 1 < sc->units ? t + 1 : sc->units;
        if (t * per_thread + need * unit <= budget) break;
        --t;
    }
    double room = (budget - t * per_thread) / unit;
    int s = 2 * t + 1 < sc->units ? 2 * t + 1 : sc->units;
    if (room < s) s = room < t ? t : (int)room;
    if (s < 1) s = 1;
    *threads = t;
    *slots = s;
}

/* Every chunk of every part, in the order OpenEXR requires. */
static void write_chunks(exr_job *job, int threads)
{
    schedule sc;
    size_t chunk_bytes = (size_t)job->lines * (size_t)job->width * 4u *
                         (job->half ? 2u : 4u);
    memset(&sc, 0, sizeof sc);
    sc.unit = (int)(UNIT_BYTES / chunk_bytes);
    if (sc.unit < 1) sc.unit = 1;
    if (sc.unit > job->chunks) sc.unit = job->chunks;
    sc.per_part = (job->chunks + sc.unit - 1) / sc.unit;
    sc.units = job->count * sc.per_part;
#ifdef _OPENMP
    if (threads <= 0) threads = omp_get_max_threads();
#else
    threads = 1;
#endif
    plan_memory(job, &sc, threads, &threads, &sc.nslots);
    sc.slots = calloc((size_t)sc.nslots, sizeof *sc.slots);
    int ok = sc.slots != NULL;
    for (int i = 0; ok && i < sc.nslots; ++i) {
        unit_slot *s = &sc.slots[i];
        s->unit = -1;
        s->y = malloc(sizeof *s->y * (size_t)sc.unit);
        s->at = malloc(sizeof *s->at * (size_t)sc.unit);
        s->size = malloc(sizeof *s->size * (size_t)sc.unit);
        ok = s->y && s->at && s->size;
    }
    if (!ok) {
        fail(job, TSB_ERR_NOMEM, "cannot allocate the slots of %d units",
             sc.nslots);
    } else {
        lock_init(&sc.state);
        lock_init(&sc.writer);
        TSB_OMP(omp parallel num_threads(threads))
        {
            worker w;
            unit_slot *s;
            if (worker_init(&w, job) != TSB_OK)
                fail(job, TSB_ERR_NOMEM, "cannot allocate the buffers of a chunk");
            while (!stopped(job) && (s = take_unit(job, &sc)) != NULL) {
                const int part = s->unit / sc.per_part;
                const int k0 = (s->unit % sc.per_part) * sc.unit;
                int i = 0;
                while (i < s->n && !stopped(job) &&
                       encode_chunk(job, &w, s, part, k0 + i, i) == TSB_OK)
                    ++i;
                if (i == s->n) {
                    lock_take(&sc.state);
                    s->ready = 1;
                    lock_give(&sc.state);
                }
                write_ready(job, &sc);
            }
            worker_free(&w, job);
        }
        lock_destroy(&sc.state);
        lock_destroy(&sc.writer);
        if (!stopped(job) && sc.next_write != sc.units)
            fail(job, TSB_ERR_EXR, "%d of %d units of chunks were written",
                 sc.next_write, sc.units);
    }
    for (int i = 0; sc.slots && i < sc.nslots; ++i) {
        free(sc.slots[i].stage.data);
        free(sc.slots[i].y);
        free(sc.slots[i].at);
        free(sc.slots[i].size);
    }
    free(sc.slots);
}

/* ------------------------------------------------------------------ */
/* Checks and the two entry points.                                    */
/* ------------------------------------------------------------------ */

static tsb_status check_options(const tsb_exr_options *o, int slice,
                                tsb_diag *diag)
{
    if (o->width < 0 || o->width > TSB_EXR_MAX_SIZE ||
        o->height < 0 || o->height > TSB_EXR_MAX_SIZE) {
        tsb_diag_set(diag, "image size %d x %d: each side must be 1 to %d "
                     "(0: the default)", o->width, o->height, TSB_EXR_MAX_SIZE);
        return TSB_ERR_RANGE;
    }
    if (!slice && (o->height != 0 || o->square_theta_h != 0)) {
        tsb_diag_set(diag, "lobes are N x N over the half-vector disk: "
                     "height and square_theta_h must be 0");
        return TSB_ERR_RANGE;
    }
    if (o->pixel != TSB_EXR_FLOAT && o->pixel != TSB_EXR_HALF) {
        tsb_diag_set(diag, "pixel type %d is neither FLOAT nor HALF", (int)o->pixel);
        return TSB_ERR_RANGE;
    }
    switch (o->compression) {
    case TSB_EXR_NONE: case TSB_EXR_RLE: case TSB_EXR_ZIPS: case TSB_EXR_ZIP:
    case TSB_EXR_PIZ:
        break;
    default:
        tsb_diag_set(diag, "compression %d is not one of NONE, RLE, ZIPS, "
                     "ZIP, PIZ", (int)o->compression);
        return TSB_ERR_RANGE;
    }
    if (o->threads < 0 || o->threads > TSB_MAX_THREADS) {
        tsb_diag_set(diag, "threads %d: must be 0 to %d", o->threads,
                     TSB_MAX_THREADS);
        return TSB_ERR_RANGE;
    }
    return TSB_OK;
}

/* Checks the angles and makes one image per angle: each in range, no two
 * equal, and no two with the same part name (which %g could give to
 * angles that differ beyond its six digits; C++ readers reject a file with
 * duplicate part names). */
static tsb_status make_images(const double *angles, int count, int slice,
                              const tsb_exr_options *o, tsb_image *images,
                              tsb_diag *diag)
{
    const char *what = slice ? "phi_d" : "psi";
    int width = o->width ? o->width : TSB_EXR_DEFAULT_SIZE;
    int height = slice && o->height ? o->height : width;
    for (int i = 0; i < count; ++i) {
        char a[32], b[32], name[64];
        tsb_format_double(angles[i], TSB_NUMBER_ATTRIBUTE, a, sizeof a);
        tsb_status st = slice ? tsb_image_slice(&images[i], angles[i], width,
                                                height, o->square_theta_h)
                              : tsb_image_lobe(&images[i], angles[i], width);
        if (st != TSB_OK) {
            tsb_diag_set(diag, "%s is out of range: each %s must be in %s "
                         "degrees", a, what, slice ? "[0, 180]" : "[0, 90)");
            return st;
        }
        part_name(&images[i], name, sizeof name);
        for (int j = 0; j < i; ++j) {
            char other[64];
            part_name(&images[j], other, sizeof other);
            tsb_format_double(angles[j], TSB_NUMBER_ATTRIBUTE, b, sizeof b);
            if (images[j].angle_deg == images[i].angle_deg) {
                if (strcmp(a, b) == 0)
                    tsb_diag_set(diag, "%s is given twice", a);
                else
                    tsb_diag_set(diag, "%s and %s are the same angle", b, a);
                return TSB_ERR_RANGE;
            }
            if (strcmp(name, other) == 0) {
                tsb_diag_set(diag, "%s and %s would both be part '%s' (part "
                             "names print %s with %%g)", b, a, name, what);
                return TSB_ERR_RANGE;
            }
        }
    }
    return TSB_OK;
}

static tsb_status write_file(const tsb_model *model, const double *angles,
                             int count, const tsb_exr_options *opt, int slice,
                             const char *path, tsb_diag *diag)
{
    tsb_diag_set(diag, "%s", "");
    if (!model || !angles || !path) return TSB_ERR_NULL;
    static const tsb_exr_options defaults;
    if (!opt) opt = &defaults;
    if (tsb_model_check(model) != TSB_OK) {
        tsb_diag_set(diag, "the model was not made by tsb_model_init()");
        return TSB_ERR_RANGE;
    }
    if (count < 1 || count > TSB_EXR_MAX_PARTS) {
        tsb_diag_set(diag, "%d values of %s: give 1 to %d", count,
                     slice ? "phi_d" : "psi", TSB_EXR_MAX_PARTS);
        return TSB_ERR_RANGE;
    }
    tsb_status st = check_options(opt, slice, diag);
    if (st != TSB_OK) return st;
    tsb_image *images = malloc(sizeof *images * (size_t)count);
    if (!images) return TSB_ERR_NOMEM;
    st = make_images(angles, count, slice, opt, images, diag);
    if (st != TSB_OK) {
        free(images);
        return st;
    }

    exr_job job;
    memset(&job, 0, sizeof job);
    job.model = model;
    job.images = images;
    job.count = count;
    job.width = images[0].width;
    job.height = images[0].height;
    job.half = opt->pixel == TSB_EXR_HALF;
    job.compression = (exr_compression_t)opt->compression;
    job.progress = opt->progress;
    job.progress_user = opt->progress_user;
    job.error = TSB_OK;

    st = tsb_safe_open(&job.file, path, diag);
    if (st != TSB_OK) {
        free(images);
        return st;
    }
    job.pending.data = malloc(PENDING_BYTES); /* none: slower but right */
    job.pending.cap = job.pending.data ? PENDING_BYTES : 0;
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = quiet_handler;
    init.user_data = &job;
    init.write_fn = write_at; /* OpenEXR touches no file itself */
    /* The name is only for OpenEXR's messages: the temporary's. */
    st = exr_check(&job, exr_start_write(&job.ctxt, job.file.temp_path,
                                         EXR_WRITE_FILE_DIRECTLY, &init),
                   "exr_start_write", -1);
    if (st == TSB_OK) st = define_parts(&job);
    if (st == TSB_OK) write_chunks(&job, opt->threads);
    if (job.ctxt) {
        exr_result_t rv = exr_finish(&job.ctxt);
        if (job.error == TSB_OK && !job.cancel)
            exr_check(&job, rv, "exr_finish", -1);
    }
    if (job.error == TSB_OK && !job.cancel) run_flush(&job, &job.pending);
    free(job.pending.data);
    free(images);
    st = job.error != TSB_OK ? job.error
                             : job.cancel ? TSB_ERR_CANCELLED : TSB_OK;
    if (st != TSB_OK) {
        if (st != TSB_ERR_CANCELLED) tsb_diag_set(diag, "%s", job.why.message);
        tsb_safe_abort(&job.file);
        return st;
    }
    return tsb_safe_commit(&job.file, diag);
}

tsb_status tsb_lobes_write(const tsb_model *model, const double *psi_deg,
                           int count, const tsb_exr_options *opt,
                           const char *path, tsb_diag *diag)
{
    return write_file(model, psi_deg, count, opt, 0, path, diag);
}

tsb_status tsb_slices_write(const tsb_model *model, const double *phi_d_deg,
                            int count, const tsb_exr_options *opt,
                            const char *path, tsb_diag *diag)
{
    return write_file(model, phi_d_deg, count, opt, 1, path, diag);
}
