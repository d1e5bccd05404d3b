/* rgl_bsdf.c - RGL .bsdf files (Dupuy & Jakob 2018), the `measured`
 * material of Mitsuba 3 (formats/rgl-bsdf.md is the
 * byte-level description).
 *
 * The file is a "tensor_file" container of nine fields. The RGL format
 * stores a measured BRDF through a warp of the unit square onto the
 * half-vector hemisphere; we write the identity warp: the rgb table is
 * sampled directly on the reader's half-vector grid
 *     u = (u_x, u_y) in [0, 1]^2,  theta_m = pi/2 u_x^2,
 *     phi_m = (2 u_y - 1) pi (relative to the viewer's azimuth),
 * at theta_i nodes that crowd toward grazing. The reader returns
 *     f cos = rgb(u) * ndf(u) / (4 sigma(theta_i))
 * (bilinear in u, linear in theta_i), so we store at each node
 *     rgb = f cos(theta_light) * 4 sigma / ndf
 * with ndf = D(theta_m) + a floor and sigma = max(cos theta_i, 1e-4),
 * both exactly as the reader interpolates them at that node: the ratio
 * removes the steep part of the lobe (D) and the 1 / cos theta_i before
 * the bilinear interpolation sees them. The luminance table is the
 * sampling density over u: f cos times the Jacobian of u -> light
 * direction, plus a floor scaled by the same Jacobian (a constant floor
 * spikes the pdf at the mirror direction).
 *
 * Each value comes from the model's one evaluator (tsb_eval_pair on a
 * pair built from the grid's cosines, or tsb_eval on vectors for the paper
 * path); a theta_i slice is computed by one thread in a fixed order and
 * written at its offset, so the file is the same byte for byte whatever
 * the number of threads. */
#include "io.h"
#include "work.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef char tsb_rgl_float_is_4_bytes[sizeof(float) == 4 ? 1 : -1];

#define RGL_NDF_SIZE 4096        /* entries of ndf and sigma per row     */
#define RGL_THETA_MAX_DEG 89.9   /* the last theta_i node                */
#define RGL_SIGMA_MIN 1e-4       /* sigma's floor                        */
#define RGL_LUM_FLOOR 1e-3       /* luminance floor / Jacobian-weighted mean */
#define RGL_FIELDS 9
#define RGL_DTYPE_U8 1
#define RGL_DTYPE_F32 10

static const tsb_rgl_options default_rgl = { 0, 0, 0, NULL, NULL };

/* ------------------------------------------------------------------ */
/* The container.                                                      */
/* ------------------------------------------------------------------ */

typedef struct rgl_field {
    const char *name;
    int dtype;
    int ndim;
    uint64_t shape[5];
    uint64_t offset;
    uint64_t bytes;
} rgl_field;

enum { F_DESC, F_JAC, F_PHI, F_THETA, F_NDF, F_SIGMA, F_VNDF, F_LUM, F_RGB };

static void put_le16(unsigned char *p, unsigned v)
{
    p[0] = (unsigned char)(v & 0xffu);
    p[1] = (unsigned char)((v >> 8) & 0xffu);
}

static void put_le32(unsigned char *p, uint32_t v)
{
    for (int b = 0; b < 4; ++b) p[b] = (unsigned char)((v >> (8 * b)) & 0xffu);
}

static void put_le64(unsigned char *p, uint64_t v)
{
    for (int b = 0; b < 8; ++b) p[b] = (unsigned char)((v >> (8 * b)) & 0xffu);
}

/* A float as 4 little-endian bytes, whatever the host. */
static void put_f32(unsigned char *p, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_le32(p, u);
}

static int host_is_little_endian(void)
{
    const union { uint32_t u; unsigned char b[4]; } probe = { 1u };
    return probe.b[0] == 1;
}

static uint64_t align8(uint64_t v) { return (v + 7u) & ~(uint64_t)7u; }

/* Fills the fields' shapes and offsets; returns the header's size. */
static uint64_t layout(rgl_field *f, size_t desc_len, int T, int N)
{
    static const char *const names[RGL_FIELDS] = {
        "description", "jacobian", "phi_i", "theta_i", "ndf",
        "sigma", "vndf", "luminance", "rgb"
    };
    memset(f, 0, sizeof *f * RGL_FIELDS);
    for (int i = 0; i < RGL_FIELDS; ++i) {
        f[i].name = names[i];
        f[i].dtype = RGL_DTYPE_F32;
    }
    f[F_DESC].dtype = RGL_DTYPE_U8;
    f[F_DESC].ndim = 1;
    f[F_DESC].shape[0] = desc_len;
    f[F_JAC].dtype = RGL_DTYPE_U8;
    f[F_JAC].ndim = 1;
    f[F_JAC].shape[0] = 1;
    f[F_PHI].ndim = 1;
    f[F_PHI].shape[0] = 1;
    f[F_THETA].ndim = 1;
    f[F_THETA].shape[0] = (uint64_t)T;
    f[F_NDF].ndim = f[F_SIGMA].ndim = 2;
    f[F_NDF].shape[0] = f[F_SIGMA].shape[0] = 2;
    f[F_NDF].shape[1] = f[F_SIGMA].shape[1] = RGL_NDF_SIZE;
    f[F_VNDF].ndim = 4;
    f[F_VNDF].shape[0] = 1;
    f[F_VNDF].shape[1] = (uint64_t)T;
    f[F_VNDF].shape[2] = f[F_VNDF].shape[3] = 2;
    f[F_LUM].ndim = 4;
    f[F_LUM].shape[0] = 1;
    f[F_LUM].shape[1] = (uint64_t)T;
    f[F_LUM].shape[2] = f[F_LUM].shape[3] = (uint64_t)N;
    f[F_RGB].ndim = 5;
    f[F_RGB].shape[0] = 1;
    f[F_RGB].shape[1] = (uint64_t)T;
    f[F_RGB].shape[2] = 3;
    f[F_RGB].shape[3] = f[F_RGB].shape[4] = (uint64_t)N;

    uint64_t pos = 12 + 2 + 4;
    for (int i = 0; i < RGL_FIELDS; ++i)
        pos += 2 + strlen(f[i].name) + 2 + 1 + 8 + 8 * (uint64_t)f[i].ndim;
    uint64_t header = pos;
    for (int i = 0; i < RGL_FIELDS; ++i) {
        uint64_t n = 1;
        for (int d = 0; d < f[i].ndim; ++d) n *= f[i].shape[d];
        f[i].bytes = n * (f[i].dtype == RGL_DTYPE_U8 ? 1u : 4u);
        f[i].offset = align8(pos);
        pos = f[i].offset + f[i].bytes;
    }
    return header;
}

/* The header bytes into p (header size from layout()). */
static void put_header(unsigned char *p, const rgl_field *f)
{
    memcpy(p, "tensor_file", 12); /* with its NUL */
    p[12] = 1;
    p[13] = 0;
    put_le32(p + 14, RGL_FIELDS);
    p += 18;
    for (int i = 0; i < RGL_FIELDS; ++i) {
        size_t len = strlen(f[i].name);
        put_le16(p, (unsigned)len);
        memcpy(p + 2, f[i].name, len);
        p += 2 + len;
        put_le16(p, (unsigned)f[i].ndim);
        p[2] = (unsigned char)f[i].dtype;
        put_le64(p + 3, f[i].offset);
        p += 11;
        for (int d = 0; d < f[i].ndim; ++d, p += 8) put_le64(p, f[i].shape[d]);
    }
}

/* ------------------------------------------------------------------ */
/* The description: what the file holds, in the file.                  */
/* ------------------------------------------------------------------ */

static size_t put_text(char *buf, size_t cap, size_t at, const char *s)
{
    size_t n = strlen(s);
    if (at < cap) {
        size_t room = cap - 1 - at;
        memcpy(buf + at, s, n < room ? n : room);
        buf[at + (n < room ? n : room)] = '\0';
    }
    return at + n;
}

static size_t put_triple(char *buf, size_t cap, size_t at, const char *name,
                         const double v[TSB_CHANNELS], const char *unit)
{
    char num[40];
    at = put_text(buf, cap, at, name);
    at = put_text(buf, cap, at, " = (");
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        tsb_format_double(v[c], TSB_NUMBER_SHORTEST, num, sizeof num);
        at = put_text(buf, cap, at, num);
        at = put_text(buf, cap, at, c + 1 < TSB_CHANNELS ? ", " : ")");
    }
    return put_text(buf, cap, at, unit);
}

/* The text of the description field (cap >= 1024 is always enough). */
static size_t describe(const tsb_model *m, int T, int N, char *buf, size_t cap)
{
    char num[40], effects[64];
    size_t at = 0;
    buf[0] = '\0';
    at = put_text(buf, cap, at, "Torrance-Sparrow (1967) BRDF, tsbrdf ");
    at = put_text(buf, cap, at, tsb_version());
    at = put_text(buf, cap, at, ": c = ");
    tsb_format_double(m->mat.c, TSB_NUMBER_SHORTEST, num, sizeof num);
    at = put_text(buf, cap, at, num);
    at = put_text(buf, cap, at, " per degree; ");
    at = put_triple(buf, cap, at, "n", m->mat.n, "; ");
    at = put_triple(buf, cap, at, "k", m->mat.k, "; ");
    at = put_triple(buf, cap, at, "rho_d", m->mat.rho_d, " 1/sr; ");
    at = put_triple(buf, cap, at, "s", m->mat.s, " 1/sr; effects ");
    tsb_effects_format(m->mat.effects, effects, sizeof effects);
    at = put_text(buf, cap, at, effects);
    at = put_text(buf, cap, at, m->path == TSB_PATH_PAPER ? "; paper path"
                                                          : "; vector path");
    snprintf(num, sizeof num, "; %d theta_i x %d x %d", T, N, N);
    at = put_text(buf, cap, at, num);
    at = put_text(buf, cap, at, ", isotropic, identity warp, RGB");
    return at;
}

/* ------------------------------------------------------------------ */
/* The tables.                                                         */
/* ------------------------------------------------------------------ */

typedef struct col_sample {   /* one u_x node: theta_m */
    double cos_m, sin_m, alpha_deg, D, ndf, jac; /* jac: 2 pi^2 u_x sin th_m */
} col_sample;

/* F of the three channels over cos psi' in [0, 1]: tsb_model_fresnel3 at
 * FRESNEL_NODES + 1 equally spaced nodes, read back with the cubic through
 * the four nearest nodes. F is a smooth function of cos psi' for every
 * index with k > 0 or n >= 1, and the cubic's error (h^4 / 24 |F''''|,
 * h = 1/4096) is then far below the float rounding of the file (test_rgl
 * holds every stored value to the exact model within 1e-6); an index with
 * k = 0 and n < 1 has a kink (total reflection from vacuum): the bake
 * then evaluates F at each cell. Exact F per cell costs ~20 ns a channel,
 * three times what the rest of a cell costs. */
#define FRESNEL_NODES 4096
typedef struct fresnel_node {
    double F[TSB_CHANNELS];
} fresnel_node;

static int fresnel_tabulable(const tsb_model *m)
{
    if (!(m->mat.effects & TSB_EFFECT_FRESNEL)) return 1;
    for (int c = 0; c < TSB_CHANNELS; ++c)
        if (m->mat.k[c] == 0.0 && m->mat.n[c] < 1.0) return 0;
    return 1;
}

static fresnel_node *fresnel_table(const tsb_model *m)
{
    if (!fresnel_tabulable(m)) return NULL;
    fresnel_node *t = malloc(sizeof *t * (FRESNEL_NODES + 1));
    if (!t) return NULL;
    for (int k = 0; k <= FRESNEL_NODES; ++k)
        tsb_model_fresnel3(m, (double)k / FRESNEL_NODES, t[k].F);
    return t;
}

static void fresnel_at(const fresnel_node *t, const int *src, double cos_d,
                       double F[TSB_CHANNELS])
{
    double x = cos_d * FRESNEL_NODES;
    int k = (int)x;
    if (k > FRESNEL_NODES - 1) k = FRESNEL_NODES - 1;
    int s = k - 1;
    if (s < 0) s = 0;
    if (s > FRESNEL_NODES - 3) s = FRESNEL_NODES - 3;
    double u = x - s; /* in [0, 3] */
    double w0 = -(u - 1.0) * (u - 2.0) * (u - 3.0) / 6.0;
    double w1 = u * (u - 2.0) * (u - 3.0) / 2.0;
    double w2 = -u * (u - 1.0) * (u - 3.0) / 2.0;
    double w3 = u * (u - 1.0) * (u - 2.0) / 6.0;
    for (int c = 0; c < TSB_CHANNELS; ++c) /* each distinct (n, k) once */
        F[c] = src[c] >= 0 && src[c] < c
                   ? F[src[c]]
                   : w0 * t[s].F[c] + w1 * t[s + 1].F[c] +
                         w2 * t[s + 2].F[c] + w3 * t[s + 3].F[c];
}

typedef struct row_sample {   /* one u_y node: phi_m */
    double cos_p, sin_p;
} row_sample;

typedef struct rgl_job {
    const tsb_model *model;
    int T, N;
    const double *theta;      /* T theta_i nodes (radians, as stored)    */
    const double *sigma4;     /* T: 4 sigma as the reader interpolates it */
    const col_sample *col;    /* N */
    const fresnel_node *fresnel; /* NULL: F per cell (tsb_eval)         */
    const row_sample *row;    /* N */
    tsb_safe_file *file;
    uint64_t lum_offset, rgb_offset;
    tsb_work work;            /* progress (theta_i slices), cancel, the
                                 first failure (work.h)                  */
} rgl_job;

/* The reader's linear interpolation of a row of n entries at u in [0, 1]
 * (Marginal2D: nodes at i / (n - 1)). */
static double interp(const float *t, int n, double u)
{
    double x = u * (n - 1);
    if (!(x > 0.0)) return t[0];
    int i = (int)x;
    if (i >= n - 1) return t[n - 1];
    double w = x - i;
    return (1.0 - w) * t[i] + w * t[i + 1];
}

/* The ndf's floor: where D underflows (a sharp lobe at large theta_m) or
 * the diffuse term dominates, ndf must not be far below what f itself
 * varies by, or the bilinear interpolation of rgb = f cos 4 sigma / ndf
 * between nodes would distort the diffuse part. */
static double ndf_floor(const tsb_model *m)
{
    double rd = 0.0, s = 0.0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        rd += m->mat.rho_d[c];
        s += m->mat.s[c];
    }
    if (!(m->mat.effects & TSB_EFFECT_DIFFUSE)) rd = 0.0;
    if (!(s > 0.0)) return 1.0; /* no lobe: ndf constant */
    double f = rd / s;
    return f > 1e-30 ? f : 1e-30;
}

static int cancelled(rgl_job *job) { return tsb_work_cancelled(&job->work); }



static float to_f32(double v)
{
    if (!(v >= 0.0)) return 0.0f;
    return v < FLT_MAX ? (float)v : FLT_MAX;
}

/* Slice t: rgb[3][N][N] (phi_m row j, theta_m column i) then luminance
 * [N][N] into out (4 N^2 floats, little-endian when done), with val (N^2
 * doubles) for the luminance before its floor and scale. Rows j and
 * N - 1 - j are mirror images (phi_m -> -phi_m): computed once. */
static void bake_slice(rgl_job *job, int t, double *val, float *out)
{
    const tsb_model *m = job->model;
    const int N = job->N;
    const size_t NN = (size_t)N * N;
    const int general = m->path != TSB_PATH_VECTOR || !job->fresnel;
    const int masking = (m->mat.effects & TSB_EFFECT_MASKING) != 0;
    const double sv = sin(job->theta[t]), cv = cos(job->theta[t]);
    const double s4 = job->sigma4[t];
    double *lum = val, *jacs = val + NN; /* y J; J (0 below the horizon) */
    double a[TSB_RGL_MAX_GRID], b[TSB_RGL_MAX_GRID], k[TSB_RGL_MAX_GRID];
    double sum_yj = 0.0, sum_j = 0.0;
    for (int i = 0; i < N; ++i) { /* what depends on theta_m alone */
        a[i] = sv * job->col[i].sin_m;
        b[i] = cv * job->col[i].cos_m;
        k[i] = s4 / job->col[i].ndf;
    }
    for (int j = 0; j <= (N - 1) / 2; ++j) {
        if (cancelled(job)) return;
        const row_sample *r = &job->row[j];
        const double w = (j == N - 1 - j) ? 1.0 : 2.0;
        const size_t row = (size_t)j * N, mirror = (size_t)(N - 1 - j) * N;
        for (int i = 0; i < N; ++i) {
            const col_sample *c = &job->col[i];
            double rho[TSB_CHANNELS] = { 0.0, 0.0, 0.0 };
            double cos_d = a[i] * r->cos_p + b[i];
            double cos_l = 2.0 * cos_d * c->cos_m - cv;
            double y = 0.0, jac = 0.0;
            if (cos_d > 0.0 && cos_l > 0.0) {
                if (!general) {
                    /* tsb_eval_pair's terms, D per column and F from
                     * the bake's table (see fresnel_table) */
                    double F[TSB_CHANNELS];
                    fresnel_at(job->fresnel, m->fresnel_src, cos_d, F);
                    int divergent;
                    double lo = cos_l < cv ? cos_l : cv;
                    double hi = cos_l < cv ? cv : cos_l;
                    double q = tsb_q_of(lo, hi, 2.0 * c->cos_m / cos_d,
                                        masking, &divergent);
                    if (!divergent) tsb_model_combine(m, F, c->D, q, rho);
                } else {
                    tsb_vec3 h = { c->sin_m * r->cos_p, c->sin_m * r->sin_p,
                                   c->cos_m };
                    tsb_vec3 v = { sv, 0.0, cv };
                    tsb_vec3 l = { 2.0 * cos_d * h.x - v.x,
                                   2.0 * cos_d * h.y - v.y, cos_l };
                    if (tsb_eval(m, l, v, rho) == TSB_ERR_DIVERGENT)
                        rho[0] = rho[1] = rho[2] = 0.0;
                }
                for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
                    rho[ch] *= cos_l;
                    y += rho[ch];
                }
                /* y: the sum of the channels (the luminance is
                 * normalized and its floor relative: no need to divide) */
                if (!(y <= DBL_MAX)) y = DBL_MAX;
                jac = c->jac * 4.0 * cos_d;
            }
            for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
                float v = to_f32(rho[ch] * k[i]);
                out[ch * NN + row + i] = v;
                out[ch * NN + mirror + i] = v;
            }
            lum[row + i] = y * jac;
            jacs[row + i] = jac;
            sum_yj += w * y * jac;
            sum_j += w * jac;
        }
    }
    /* The floor, then the slice scaled to mean 1 (the reader normalizes
     * it; this keeps it in float range). An all-zero slice samples by the
     * Jacobian alone. */
    double floor_w = sum_yj > 0.0 && sum_j > 0.0 ? RGL_LUM_FLOOR * sum_yj / sum_j
                                                 : 1.0;
    double total = 0.0;
    for (int j = 0; j <= (N - 1) / 2; ++j) {
        double rt = 0.0;
        for (int i = 0; i < N; ++i) {
            double *l = &lum[(size_t)j * N + i];
            *l += floor_w * jacs[(size_t)j * N + i]; /* 0 below the horizon */
            rt += *l;
        }
        total += (j == N - 1 - j ? 1.0 : 2.0) * rt;
    }
    double scale = total > 0.0 ? (double)NN / total : 1.0;
    float *lo = out + 3 * NN;
    for (int j = 0; j <= (N - 1) / 2; ++j) {
        for (int i = 0; i < N; ++i) {
            float v = to_f32(lum[(size_t)j * N + i] * scale);
            lo[(size_t)j * N + i] = v;
            lo[(size_t)(N - 1 - j) * N + i] = v;
        }
    }
    if (!host_is_little_endian()) {
        for (size_t k = 0; k < 4 * NN; ++k) {
            unsigned char b[4];
            put_f32(b, out[k]);
            memcpy(&out[k], b, 4);
        }
    }
}

static void write_slice(rgl_job *job, int t, const float *out)
{
    const size_t NN = (size_t)job->N * job->N;
    tsb_diag why;
    tsb_status st = tsb_safe_write_at(
        job->file, out, 12 * NN,
        (long long)(job->rgb_offset + (uint64_t)t * 12 * NN), &why);
    if (st == TSB_OK)
        st = tsb_safe_write_at(job->file, out + 3 * NN, 4 * NN,
                               (long long)(job->lum_offset +
                                           (uint64_t)t * 4 * NN), &why);
    if (st != TSB_OK) tsb_work_fail(&job->work, st, &why);
}

static tsb_status check_options(const tsb_rgl_options *o)
{
    if (o->theta_count != 0 &&
        (o->theta_count < 2 || o->theta_count > TSB_RGL_MAX_THETA))
        return TSB_ERR_RANGE;
    if (o->grid != 0 && (o->grid < 2 || o->grid > TSB_RGL_MAX_GRID))
        return TSB_ERR_RANGE;
    if (o->threads < 0 || o->threads > TSB_MAX_THREADS) return TSB_ERR_RANGE;
    return TSB_OK;
}

/* The small fields (everything before luminance) after the header, and
 * the per-node tables of the job. */
static tsb_status small_fields(const tsb_model *m, const rgl_field *f,
                               int T, int N, const char *desc,
                               unsigned char *p, double *theta,
                               double *sigma4, col_sample *col,
                               row_sample *row)
{
    float *ndf = malloc(sizeof *ndf * RGL_NDF_SIZE);
    float *sig = malloc(sizeof *sig * RGL_NDF_SIZE);
    if (!ndf || !sig) {
        free(ndf);
        free(sig);
        return TSB_ERR_NOMEM;
    }
    const double fl = ndf_floor(m);
    for (int k = 0; k < RGL_NDF_SIZE; ++k) {
        double u = (double)k / (RGL_NDF_SIZE - 1);
        double s, c;
        tsb_sincos_deg(90.0 * u * u, &s, &c);
        ndf[k] = (float)(tsb_facet_D(m->mat.c, 90.0 * u * u) + fl);
        sig[k] = (float)(c > RGL_SIGMA_MIN ? c : RGL_SIGMA_MIN);
    }
    memcpy(p + f[F_DESC].offset, desc, f[F_DESC].bytes);
    p[f[F_JAC].offset] = 1;
    put_f32(p + f[F_PHI].offset, 0.0f);
    for (int t = 0; t < T; ++t) {
        double x = (double)t / (T - 1);
        float th = (float)(RGL_THETA_MAX_DEG * TSB_DEG * sin(TSB_PI / 2 * x));
        put_f32(p + f[F_THETA].offset + 4 * (size_t)t, th);
        theta[t] = th;
        sigma4[t] = 4.0 * interp(sig, RGL_NDF_SIZE, sqrt(theta[t] * 2.0 / TSB_PI));
    }
    for (int r = 0; r < 2; ++r) {
        for (int k = 0; k < RGL_NDF_SIZE; ++k) {
            put_f32(p + f[F_NDF].offset + 4 * (size_t)(r * RGL_NDF_SIZE + k), ndf[k]);
            put_f32(p + f[F_SIGMA].offset + 4 * (size_t)(r * RGL_NDF_SIZE + k), sig[k]);
        }
    }
    for (size_t k = 0; k < (size_t)T * 4; ++k)
        put_f32(p + f[F_VNDF].offset + 4 * k, 1.0f);
    for (int i = 0; i < N; ++i) {
        double u = (double)i / (N - 1);
        col_sample *c = &col[i];
        c->alpha_deg = 90.0 * u * u;
        tsb_sincos_deg(c->alpha_deg, &c->sin_m, &c->cos_m);
        c->ndf = interp(ndf, RGL_NDF_SIZE, u);
        c->D = tsb_facet_D(m->mat.c, c->alpha_deg); /* eq. (5) */
        c->jac = 2.0 * TSB_PI * TSB_PI * u * c->sin_m;
    }
    /* The reader's pdf is luminance / J, J ~ u_x^3 near the pole, and
     * luminance is bilinear: a nonzero value at the first node off the pole
     * makes the pdf grow as 1 / u_x^2 toward it (a spike at the mirror
     * direction of any lobe that peaks there). With the first two columns
     * 0 the pdf stays bounded; the cap left unsampled is theta_m < 90 /
     * (N - 1)^2 deg (4e-9 sr by default). */
    if (N >= 4) col[1].jac = 0.0;
    for (int j = 0; j < N; ++j) {
        double u = (double)j / (N - 1);
        tsb_sincos_deg((2.0 * u - 1.0) * 180.0, &row[j].sin_p, &row[j].cos_p);
    }
    free(ndf);
    free(sig);
    return TSB_OK;
}

tsb_status tsb_rgl_bake_file(const tsb_model *model,
                             const tsb_rgl_options *opt, const char *path,
                             tsb_diag *diag)
{
    tsb_diag_set(diag, "%s", "");
    if (!model || !path) return TSB_ERR_NULL;
    if (!opt) opt = &default_rgl;
    tsb_status st = check_options(opt);
    if (st != TSB_OK) return st;
    st = tsb_model_check(model);
    if (st != TSB_OK) return st;
    const int T = opt->theta_count ? opt->theta_count : TSB_RGL_DEFAULT_THETA;
    const int N = opt->grid ? opt->grid : TSB_RGL_DEFAULT_GRID;

    char desc[1024];
    size_t desc_len = describe(model, T, N, desc, sizeof desc);
    if (desc_len >= sizeof desc) desc_len = sizeof desc - 1;
    rgl_field f[RGL_FIELDS];
    layout(f, desc_len, T, N);
    const size_t head_bytes = (size_t)f[F_LUM].offset;

    unsigned char *head = calloc(1, head_bytes);
    double *theta = malloc(sizeof *theta * (size_t)T);
    double *sigma4 = malloc(sizeof *sigma4 * (size_t)T);
    col_sample *col = malloc(sizeof *col * (size_t)N);
    row_sample *row = malloc(sizeof *row * (size_t)N);
    fresnel_node *fresnel = fresnel_table(model);
    st = head && theta && sigma4 && col && row &&
                 (fresnel || !fresnel_tabulable(model))
             ? TSB_OK
             : TSB_ERR_NOMEM;
    if (st == TSB_OK) {
        put_header(head, f);
        st = small_fields(model, f, T, N, desc, head, theta, sigma4, col, row);
    }

    /* The temporary first, so that a missing directory fails before the
     * bake; then the slices, each written at its place as it is done. */
    tsb_safe_file file;
    int open = 0;
    if (st == TSB_OK) {
        st = tsb_safe_open(&file, path, diag);
        open = st == TSB_OK;
    }
    if (st == TSB_OK) st = tsb_safe_write_at(&file, head, head_bytes, 0, diag);
    if (st == TSB_OK) {
        rgl_job job;
        memset(&job, 0, sizeof job);
        job.model = model;
        job.T = T;
        job.N = N;
        job.theta = theta;
        job.sigma4 = sigma4;
        job.col = col;
        job.fresnel = fresnel;
        job.row = row;
        job.file = &file;
        job.lum_offset = f[F_LUM].offset;
        job.rgb_offset = f[F_RGB].offset;
        tsb_work_init(&job.work, opt->progress, opt->progress_user, T, diag);
#ifdef _OPENMP
        int threads = opt->threads > 0 ? opt->threads : omp_get_max_threads();
        if (threads > T) threads = T;
#endif
        const size_t NN = (size_t)N * N;
        TSB_OMP(omp parallel num_threads(threads))
        {
            double *val = malloc(sizeof *val * 2 * NN);
            float *out = malloc(sizeof *out * 4 * NN);
            if (!val || !out) tsb_work_fail(&job.work, TSB_ERR_NOMEM, NULL);
            TSB_OMP(omp for schedule(dynamic, 1))
            for (int t = 0; t < T; ++t) {
                if (cancelled(&job) || !val || !out) continue;
                bake_slice(&job, t, val, out);
                if (!cancelled(&job)) write_slice(&job, t, out);
                tsb_work_unit_done(&job.work);
            }
            free(val);
            free(out);
        }
        st = tsb_work_result(&job.work);
    }
    free(head);
    free(theta);
    free(sigma4);
    free(col);
    free(row);
    free(fresnel);
    if (st != TSB_OK) {
        if (open) tsb_safe_abort(&file);
        if (st == TSB_ERR_NOMEM && diag && !diag->message[0])
            tsb_diag_set(diag, "cannot allocate the tables for '%s'", path);
        return st;
    }
    return tsb_safe_commit(&file, diag);
}
