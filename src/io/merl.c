/* merl.c - MERL .binary tables: bake, write, read and look up
 * (formats/merl-binary.md is the byte-level description).
 *
 * A table holds rho at 90 x 90 x 180 bins of (theta_h, theta_d, phi_d), the
 * half/difference angles of Rusinkiewicz, with phi_h dropped (isotropy).
 * The bake does not evaluate each bin from scratch: in the MERL frame
 * (phi_h = 0) every term of eq. (12) factors over the three axes,
 *     alpha = theta_h            so D depends on theta_h alone,
 *     psi'  = theta_d            so F depends on theta_d alone,
 *     cos psi, cos th = cos td cos th_h -+ sin td cos pd sin th_h,
 * so D, F and the sines and cosines are tabulated once per axis sample and
 * each bin costs a few multiplications and the model's q = G / (cos psi
 * cos th) (core.h), the only term that needs all three angles. */
#include "io.h"
#include "merl.h"
#include "work.h"

#include <errno.h>
#include <float.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

/* The file stores IEEE-754 binary64; a host without 8-byte doubles cannot
 * use it byte for byte. */
typedef char tsb_merl_double_is_8_bytes[sizeof(double) == 8 ? 1 : -1];

#define NH TSB_MERL_THETA_H
#define ND TSB_MERL_THETA_D
#define NP TSB_MERL_PHI_D
#define HEADER_BYTES 12

static const double merl_scale[TSB_CHANNELS] = {
    TSB_MERL_SCALE_R, TSB_MERL_SCALE_G, TSB_MERL_SCALE_B
};

static size_t merl_index(int i, int j, int k)
{
    return (size_t)k + (size_t)NP * ((size_t)j + (size_t)ND * (size_t)i);
}

/* ------------------------------------------------------------------ */
/* Sample points.                                                      */
/* ------------------------------------------------------------------ */

/* Position in index space of sub-point a (of n per axis) of bin i: the
 * centre of the sub-bin, or its lower edge. */
static double sub_position(int i, tsb_sample sample, int n, int a)
{
    if (sample == TSB_SAMPLE_EDGE) return i + (double)a / n;
    return i + (a + 0.5) / n;
}

/* theta_h in degrees at index-space position u: the inverse of the
 * readers' i = floor(90 sqrt(theta_h / 90 deg)). */
static double theta_h_deg(double u)
{
    double r = u / NH;
    return r * r * 90.0;
}

/* The bake, tsb_merl_sample_dirs and the EXR slices share this (merl.h),
 * so that all put a sample on the same side of the horizon. */
void tsb_merl_cosines(double cos_h, double sin_h, double cos_d, double sin_d,
                      double cos_p, double *cos_i, double *cos_o)
{
    double dx = sin_d * cos_p;
    *cos_i = cos_d * cos_h - dx * sin_h;
    *cos_o = cos_d * cos_h + dx * sin_h;
}

static int index_ok(int i, int j, int k)
{
    return i >= 0 && i < NH && j >= 0 && j < ND && k >= 0 && k < NP;
}

tsb_status tsb_merl_sample_dirs(int i, int j, int k, tsb_sample sample,
                                int n, int a, int b, int c, tsb_vec3 *w_in,
                                tsb_vec3 *w_out)
{
    if (!w_in || !w_out) return TSB_ERR_NULL;
    if (n == 0) n = 1; /* as in tsb_bake_options: 0 means one point */
    if (!index_ok(i, j, k) || n < 1 || n > TSB_MAX_SUPERSAMPLE)
        return TSB_ERR_RANGE;
    if (sample != TSB_SAMPLE_CENTRE && sample != TSB_SAMPLE_EDGE)
        return TSB_ERR_RANGE;
    if (a < 0 || a >= n || b < 0 || b >= n || c < 0 || c >= n)
        return TSB_ERR_RANGE;
    tsb_merl_dirs(theta_h_deg(sub_position(i, sample, n, a)),
                  sub_position(j, sample, n, b), sub_position(k, sample, n, c),
                  w_in, w_out);
    return TSB_OK;
}

void tsb_merl_dirs(double theta_h_deg, double theta_d_deg, double phi_d_deg,
                   tsb_vec3 *w_in, tsb_vec3 *w_out)
{
    double sh, ch, sd, cd, sp, cp;
    tsb_sincos_deg(theta_h_deg, &sh, &ch);
    tsb_sincos_deg(theta_d_deg, &sd, &cd);
    tsb_sincos_deg(phi_d_deg, &sp, &cp);
    double dx = sd * cp, dy = sd * sp;
    double ci, co;
    tsb_merl_cosines(ch, sh, cd, sd, cp, &ci, &co);
    w_in->x = dx * ch + cd * sh;
    w_in->y = dy;
    w_in->z = ci;
    w_out->x = cd * sh - dx * ch;
    w_out->y = -dy;
    w_out->z = co;
}

/* ------------------------------------------------------------------ */
/* Bytes on disk: little-endian whatever the host.                     */
/* ------------------------------------------------------------------ */

static int host_is_little_endian(void)
{
    const union { uint32_t u; unsigned char b[4]; } probe = { 1u };
    return probe.b[0] == 1;
}

static void put_le32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v & 0xffu);
    p[1] = (unsigned char)((v >> 8) & 0xffu);
    p[2] = (unsigned char)((v >> 16) & 0xffu);
    p[3] = (unsigned char)((v >> 24) & 0xffu);
}

static int32_t get_le32(const unsigned char *p)
{
    uint32_t v = (uint32_t)p[0] | (uint32_t)p[1] << 8 |
                 (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    /* Two's complement without implementation-defined conversion. */
    return v <= INT32_MAX ? (int32_t)v : -(int32_t)(UINT32_MAX - v) - 1;
}

/* The 12 header bytes: the table's dimensions, 90 90 180. */
static void put_header(unsigned char h[HEADER_BYTES])
{
    put_le32(h, NH);
    put_le32(h + 4, ND);
    put_le32(h + 8, NP);
}

/* Reverses the bytes of each double in place (big-endian hosts only). */
static void swap_doubles(void *data, size_t count)
{
    unsigned char *p = data;
    for (size_t i = 0; i < count; ++i, p += 8) {
        for (int b = 0; b < 4; ++b) {
            unsigned char t = p[b];
            p[b] = p[7 - b];
            p[7 - b] = t;
        }
    }
}

/* ------------------------------------------------------------------ */
/* Bake.                                                               */
/* ------------------------------------------------------------------ */

typedef struct half_sample {  /* one theta_h sample */
    double cos_h, sin_h, alpha_deg, D;
} half_sample;

typedef struct diff_sample {  /* one theta_d sample */
    double cos_d, sin_d, F[TSB_CHANNELS];
} diff_sample;

typedef struct bake_job {
    const tsb_model *model;
    tsb_sample sample;
    tsb_horizon horizon;
    int n;                    /* sub-points per axis                      */
    const half_sample *half;  /* NH * n, bin-major                        */
    const diff_sample *diff;  /* ND * n                                   */
    const double *phi;        /* NP * n cosines of phi_d                  */
    const struct straddle_axis *sth, *std; /* straddling bins' sub-samples */
    double *table;            /* the whole table, or NULL to stream...    */
    tsb_safe_file *file;      /* ...each slab into this file as it is done */
    tsb_work work;            /* progress (slabs, or rows if slow), cancel,
                                 the first failure (work.h)               */
} bake_job;

static tsb_status check_options(const tsb_bake_options *opt)
{
    if (!opt) return TSB_OK;
    if (opt->sample != TSB_SAMPLE_CENTRE && opt->sample != TSB_SAMPLE_EDGE)
        return TSB_ERR_RANGE;
    if (opt->supersample < 0 || opt->supersample > TSB_MAX_SUPERSAMPLE)
        return TSB_ERR_RANGE;
    if (opt->threads < 0 || opt->threads > TSB_MAX_THREADS)
        return TSB_ERR_RANGE;
    if (opt->horizon != TSB_HORIZON_ABOVE && opt->horizon != TSB_HORIZON_POINTS)
        return TSB_ERR_RANGE;
    return TSB_OK;
}

static int cancelled(bake_job *job) { return tsb_work_cancelled(&job->work); }

/* Adds rho of the sample points (h, d, phi[k * n + c]) of one row to the
 * accumulators acc[ch * NP + k]: everything that depends only on theta_h
 * and theta_d (D, F, s F D, m = 2 cos(alpha) / cos(psi')) is taken once per
 * row. Nothing is added below the horizon, nor where masking is off and a
 * point is exactly grazing (no finite value: the bin stores 0, see
 * formats/merl-binary.md). */
static void add_row(const tsb_model *m, const half_sample *h,
                    const diff_sample *d, const double *phi, int n,
                    double *acc)
{
    const int masking = (m->mat.effects & TSB_EFFECT_MASKING) != 0;
    const int diffuse = (m->mat.effects & TSB_EFFECT_DIFFUSE) != 0;
    const double mm = 2.0 * h->cos_h / d->cos_d;
    double rd[TSB_CHANNELS], sfd[TSB_CHANNELS];
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        rd[c] = diffuse ? m->mat.rho_d[c] : 0.0;
        /* tsb_model_combine takes D q first against underflow; at a bin
         * centre q <= ~1e5, so s F D underflows only where rho ~ 0 */
        sfd[c] = m->mat.s[c] * d->F[c] * h->D;
    }
    for (int k = 0; k < NP; ++k) {
        for (int c = 0; c < n; ++c) {
            double ci, co;
            tsb_merl_cosines(h->cos_h, h->sin_h, d->cos_d, d->sin_d,
                             phi[k * n + c], &ci, &co);
            if (!(ci > 0.0) || !(co >= 0.0)) continue;
            int divergent;
            double q = tsb_q_of(ci < co ? ci : co, ci < co ? co : ci, mm,
                                masking, &divergent);
            if (divergent) continue;
            for (int ch = 0; ch < TSB_CHANNELS; ++ch)
                acc[ch * NP + k] += rd[ch] + sfd[ch] * q;
        }
    }
}

/* The same through the model's general evaluator, for the paper path,
 * whose q needs the eq. (14) angles of each pair (slow, but it is what
 * that path means). */
static void add_point_general(const bake_job *job, int i, int j, int k,
                              int a, int b, int c, double acc[TSB_CHANNELS])
{
    tsb_vec3 w_in, w_out;
    double rho[TSB_CHANNELS];
    if (tsb_merl_sample_dirs(i, j, k, job->sample, job->n, a, b, c, &w_in,
                             &w_out) != TSB_OK)
        return;
    if (!(w_in.z > 0.0) || !(w_out.z >= 0.0)) return;
    if (tsb_eval(job->model, w_in, w_out, rho) != TSB_OK) return;
    for (int ch = 0; ch < TSB_CHANNELS; ++ch) acc[ch] += rho[ch];
}

/* ------------------------------------------------------------------ */
/* Bins that straddle the horizon (TSB_HORIZON_ABOVE).                 */
/* ------------------------------------------------------------------ */

/* In the MERL frame the pair (theta_h, theta_d, phi_d) is above the
 * horizon, cos_i > 0 and cos_o >= 0 (tsb_merl_cosines), exactly where
 *     -X <= cos phi_d < X,   X = cot theta_h cot theta_d,
 * that is for phi_d in (p, 180 - p] degrees with p = acos(min(X, 1)); all
 * phi_d when theta_h or theta_d is 0. X falls as either angle grows, so
 * over a bin it lies between its values at the bin's two far corners. */
static double horizon_p(double th_deg, double td_deg)
{
    if (th_deg <= 0.0 || td_deg <= 0.0) return 0.0;
    double sh, ch, sd, cd;
    tsb_sincos_deg(th_deg, &sh, &ch);
    tsb_sincos_deg(td_deg, &sd, &cd);
    double x = (ch * cd) / (sh * sd);
    return x >= 1.0 ? 0.0 : acos(x) / TSB_DEG;
}

/* 1 if bin k of a row whose p lies within [p_near, p_far] (the values at
 * the row's nearest and farthest corners) may have points on both sides
 * of the horizon: the exact test is finer (straddle_value); this one only
 * rules bins out, at the cost of two comparisons. */
static int may_straddle(int k, double p_near, double p_far)
{
    if (k >= p_far && k + 1 <= 180.0 - p_far) return 0;  /* wholly above */
    if (k + 1 <= p_near || k >= 180.0 - p_near) return 0; /* wholly below */
    return 1;
}

/* A straddling bin is sampled over its part above the horizon with s
 * points per axis, s = max(2, N) for --supersample N: as many as the
 * other bins get, and at least 2 x 2 x 2. */
#define STRADDLE_MAX TSB_MAX_SUPERSAMPLE
static int straddle_split(int n) { return n > 2 ? n : 2; }

/* One (theta_h, theta_d) sub-sample of a row of bins, with what every
 * phi_d of it shares: the horizon's p, D, F, the sines and cosines. */
typedef struct straddle_sample {
    double th, td, p, sh, ch, sd, cd, D, F[TSB_CHANNELS];
} straddle_sample;

/* The s sub-sample positions of each theta_h bin and each theta_d bin,
 * with what depends on one axis alone (D on theta_h, F on theta_d), made
 * once per bake. */
typedef struct straddle_axis {
    double deg, s, c, D, F[TSB_CHANNELS];
} straddle_axis;

static tsb_status straddle_axes(const tsb_model *m, int s, straddle_axis **th,
                                straddle_axis **td)
{
    *th = malloc(sizeof **th * (size_t)(NH * s));
    *td = malloc(sizeof **td * (size_t)(ND * s));
    if (!*th || !*td) {
        free(*th);
        free(*td);
        *th = *td = NULL;
        return TSB_ERR_NOMEM;
    }
    for (int i = 0; i < NH * s; ++i) {
        straddle_axis *x = &(*th)[i];
        x->deg = theta_h_deg(i / s + (i % s + 0.5) / s);
        tsb_sincos_deg(x->deg, &x->s, &x->c);
        x->D = tsb_facet_D(m->mat.c, x->deg); /* alpha = theta_h, eq. (5) */
    }
    for (int j = 0; j < ND * s; ++j) {
        straddle_axis *x = &(*td)[j];
        x->deg = j / s + (j % s + 0.5) / s;
        tsb_sincos_deg(x->deg, &x->s, &x->c);
        tsb_model_fresnel3(m, x->c, x->F);      /* psi' = theta_d, eq. (7) */
    }
    return TSB_OK;
}

/* The sub-sample at index-space position (i + u, j + v) of row (i, j). */
static void straddle_sample_at(const tsb_model *m, int i, int j, double u,
                               double v, straddle_sample *x)
{
    x->th = theta_h_deg(i + u);
    x->td = j + v;
    x->p = horizon_p(x->th, x->td);
    tsb_sincos_deg(x->th, &x->sh, &x->ch);
    tsb_sincos_deg(x->td, &x->sd, &x->cd);
    x->D = tsb_facet_D(m->mat.c, x->th);   /* alpha = theta_h, eq. (5) */
    tsb_model_fresnel3(m, x->cd, x->F);     /* psi' = theta_d, eq. (7) */
}

/* The s x s sub-samples of the row (i, j), made when its first
 * straddling bin needs them and shared by the others. */
typedef struct straddle_row {
    int ready;
    int s;                     /* points per axis (straddle_split)     */
    straddle_sample at[STRADDLE_MAX * STRADDLE_MAX];
} straddle_row;

/* rho at phi_d (degrees) of a sub-sample: the bake's own factored path (D
 * from theta_h, F from theta_d, q from the cosines, as add_row) on the
 * vector path, the model's evaluator on the paper path. 0 below the
 * horizon. */
static void straddle_point(const tsb_model *m, const straddle_sample *x,
                           double pd, double rho[TSB_CHANNELS])
{
    double ci, co;
    rho[0] = rho[1] = rho[2] = 0.0;
    /* cos phi_d in radians: no exact multiples of 90 are needed inside
     * the interval, and it is the cost that matters here */
    tsb_merl_cosines(x->ch, x->sh, x->cd, x->sd, cos(pd * TSB_DEG), &ci, &co);
    if (!(ci > 0.0) || !(co >= 0.0)) return;
    if (m->path != TSB_PATH_VECTOR) {
        tsb_vec3 w_in, w_out;
        tsb_merl_dirs(x->th, x->td, pd, &w_in, &w_out);
        if (!(w_in.z > 0.0) || !(w_out.z >= 0.0) ||
            (tsb_eval(m, w_in, w_out, rho) != TSB_OK &&
             !(rho[0] > 0.0 || rho[1] > 0.0 || rho[2] > 0.0)))
            rho[0] = rho[1] = rho[2] = 0.0;
        return;
    }
    int divergent;
    double q = tsb_q_of(ci < co ? ci : co, ci < co ? co : ci, 2.0 * x->ch / x->cd,
                        (m->mat.effects & TSB_EFFECT_MASKING) != 0, &divergent);
    if (divergent) return;
    tsb_model_combine(m, x->F, x->D, q, rho);
}

/* Adds sub-sample x's share of bin k: the phi_d interval of the bin above
 * the horizon, at s midpoints, weighted by its length. Sets
 * *full to 0 if the interval is not the whole bin. */
static void straddle_add(const tsb_model *m, const straddle_sample *x, int k,
                         int s, double sum[TSB_CHANNELS], double *weight,
                         int *full)
{
    double lo = k > x->p ? k : x->p;
    double hi = k + 1 < 180.0 - x->p ? k + 1 : 180.0 - x->p;
    if (!(hi > lo)) {
        *full = 0;
        return;
    }
    if (lo > k || hi < k + 1) *full = 0;
    double len = hi - lo;
    for (int c = 0; c < s; ++c) {
        double v[TSB_CHANNELS];
        straddle_point(m, x, lo + (c + 0.5) * len / s, v);
        for (int q = 0; q < TSB_CHANNELS; ++q) sum[q] += v[q] * len;
    }
    *weight += len * s;
}

/* The mean of rho over the part of bin (i, j, k) above the horizon, in
 * index space like every bin's sampling: theta_h and theta_d at the
 * centres of s sub-intervals each (s = straddle_split), and for each such
 * pair phi_d at s midpoints of the part of the bin's phi_d interval that
 * lies above the horizon (found exactly, horizon_p). The part above always
 * reaches the bin's corner of smallest theta_h and theta_d (p grows with
 * both); where it is a sliver there that the s x s grid misses, the same
 * grid is laid over a corner box s, s^2, ... times smaller until it is
 * found (down to 1e-6 of the bin), so that a pair above the horizon does
 * not read 0.
 * Returns 0 and leaves rho alone when the bin is wholly above or below
 * after all: the usual rule then stands, byte for byte. */
static int straddle_value(const tsb_model *m, const straddle_axis *th,
                          const straddle_axis *td, straddle_row *r, int i,
                          int j, int k, double rho[TSB_CHANNELS])
{
    const int s = r->s;
    double sum[TSB_CHANNELS] = { 0.0, 0.0, 0.0 }, weight = 0.0;
    int full = 1;
    if (!r->ready) {
        for (int a = 0; a < s; ++a) {
            const straddle_axis *h = &th[i * s + a];
            for (int b = 0; b < s; ++b) {
                const straddle_axis *d = &td[j * s + b];
                straddle_sample *x = &r->at[a * s + b];
                double c = (h->c * d->c) / (h->s * d->s); /* as horizon_p */
                x->th = h->deg;
                x->sh = h->s;
                x->ch = h->c;
                x->D = h->D;
                x->td = d->deg;
                x->sd = d->s;
                x->cd = d->c;
                memcpy(x->F, d->F, sizeof x->F);
                x->p = c >= 1.0 ? 0.0 : acos(c) / TSB_DEG;
            }
        }
        r->ready = 1;
    }
    for (int n = 0; n < s * s; ++n) straddle_add(m, &r->at[n], k, s, sum, &weight, &full);
    for (double box = 1.0 / s; !(weight > 0.0) && box > 1e-6; box /= s) {
        full = 0;
        for (int a = 0; a < s; ++a) {
            for (int b = 0; b < s; ++b) {
                straddle_sample x;
                straddle_sample_at(m, i, j, box * (a + 0.5) / s, box * (b + 0.5) / s, &x);
                straddle_add(m, &x, k, s, sum, &weight, &full);
            }
        }
    }
    if (full || !(weight > 0.0)) return 0;
    for (int c = 0; c < TSB_CHANNELS; ++c) rho[c] = sum[c] / weight;
    return 1;
}


/* Bakes the theta_h slab i: ND * NP bins per channel, channel ch of bin
 * (j, k) at out[ch * stride + j * NP + k]. */
static void bake_slab(bake_job *job, int i, double *out, size_t stride)
{
    const int n = job->n;
    const double points = (double)n * n * n;
    const int general = job->model->path != TSB_PATH_VECTOR;
    double acc[TSB_CHANNELS * NP];
    for (int j = 0; j < ND; ++j) {
        if (cancelled(job)) return; /* stop within a row of the cancel */
        memset(acc, 0, sizeof acc);
        for (int a = 0; a < n; ++a) {
            for (int b = 0; b < n; ++b) {
                if (!general) {
                    add_row(job->model, &job->half[i * n + a],
                            &job->diff[j * n + b], job->phi, n, acc);
                    continue;
                }
                for (int k = 0; k < NP; ++k) {
                    for (int c = 0; c < n; ++c) {
                        double rho[TSB_CHANNELS] = { 0.0, 0.0, 0.0 };
                        add_point_general(job, i, j, k, a, b, c, rho);
                        for (int ch = 0; ch < TSB_CHANNELS; ++ch)
                            acc[ch * NP + k] += rho[ch];
                    }
                }
            }
        }
        if (job->horizon == TSB_HORIZON_ABOVE) {
            straddle_row sr;
            sr.ready = 0;
            sr.s = straddle_split(n);
            double p_near = horizon_p(theta_h_deg(i), j);
            double p_far = horizon_p(theta_h_deg(i + 1), j + 1);
            for (int k = 0; k < NP; ++k) {
                double rho[TSB_CHANNELS];
                if (!may_straddle(k, p_near, p_far) ||
                    !straddle_value(job->model, job->sth, job->std, &sr, i, j,
                                    k, rho))
                    continue;
                for (int ch = 0; ch < TSB_CHANNELS; ++ch)
                    acc[ch * NP + k] = n == 1 ? rho[ch] : rho[ch] * points;
            }
        }
        double *row = out + (size_t)j * NP;
        for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
            for (int k = 0; k < NP; ++k) {
                double rho = n == 1 ? acc[ch * NP + k] : acc[ch * NP + k] / points;
                /* beyond the range of a double (never at these sample
                 * points): the largest one, as the evaluators give */
                double v = rho / merl_scale[ch];
                row[(size_t)ch * stride + (size_t)k] = v <= DBL_MAX ? v : DBL_MAX;
            }
        }
        if (job->work.units > NH) tsb_work_unit_done(&job->work);
    }
}

/* The per-axis tables of one bake: D per theta_h sample, F per theta_d
 * sample (each distinct (n, k) once, none with fresnel off), cos phi_d. */
static tsb_status make_tables(const tsb_model *m, tsb_sample sample, int n,
                              half_sample **half, diff_sample **diff,
                              double **phi)
{
    *half = malloc(sizeof **half * (size_t)(NH * n));
    *diff = malloc(sizeof **diff * (size_t)(ND * n));
    *phi = malloc(sizeof **phi * (size_t)(NP * n));
    if (!*half || !*diff || !*phi) {
        free(*half);
        free(*diff);
        free(*phi);
        *half = NULL;
        *diff = NULL;
        *phi = NULL;
        return TSB_ERR_NOMEM;
    }
    for (int i = 0; i < NH; ++i) {
        for (int a = 0; a < n; ++a) {
            half_sample *h = &(*half)[i * n + a];
            h->alpha_deg = theta_h_deg(sub_position(i, sample, n, a));
            tsb_sincos_deg(h->alpha_deg, &h->sin_h, &h->cos_h);
            h->D = tsb_facet_D(m->mat.c, h->alpha_deg); /* eq. (5) */
        }
    }
    for (int j = 0; j < ND; ++j) {
        for (int b = 0; b < n; ++b) {
            diff_sample *d = &(*diff)[j * n + b];
            tsb_sincos_deg(sub_position(j, sample, n, b), &d->sin_d, &d->cos_d);
            tsb_model_fresnel3(m, d->cos_d, d->F); /* eq. (7) */
        }
    }
    for (int k = 0; k < NP; ++k) {
        for (int c = 0; c < n; ++c) {
            double s;
            tsb_sincos_deg(sub_position(k, sample, n, c), &s, &(*phi)[k * n + c]);
        }
    }
    return TSB_OK;
}


/* Writes slab i (three runs of ND * NP doubles, one per plane) at its
 * place in the file. The slab buffer is the thread's own, so it may be
 * byte-swapped in place. */
static void stream_slab(bake_job *job, int i, double *buf)
{
    const size_t cells = (size_t)ND * NP;
    if (!host_is_little_endian()) swap_doubles(buf, TSB_CHANNELS * cells);
    for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
        size_t value = (size_t)ch * TSB_MERL_CELLS + merl_index(i, 0, 0);
        tsb_diag why;
        tsb_status st = tsb_safe_write_at(job->file, buf + ch * cells,
                                          cells * sizeof *buf,
                                          HEADER_BYTES + 8 * (long long)value,
                                          &why);
        if (st != TSB_OK) {
            tsb_work_fail(&job->work, st, &why);
            return;
        }
    }
}

/* Runs a bake: slabs of theta_h in parallel, into job->table or streamed
 * into job->file. Each slab is computed by one thread in a fixed order, so
 * the result is the same bit for bit whatever the number of threads.
 * Dynamic scheduling because slabs differ in cost (near grazing theta_h
 * most bins are below the horizon). */
static tsb_status run_bake(bake_job *job, const tsb_bake_options *opt)
{
    half_sample *half;
    diff_sample *diff;
    double *phi;
    tsb_status st = make_tables(job->model, job->sample, job->n, &half,
                                &diff, &phi);
    if (st != TSB_OK) return st;
    job->half = half;
    job->diff = diff;
    job->phi = phi;
    straddle_axis *sth = NULL, *std = NULL;
    if (job->horizon == TSB_HORIZON_ABOVE &&
        (st = straddle_axes(job->model, straddle_split(job->n), &sth, &std)) != TSB_OK) {
        free(half);
        free(diff);
        free(phi);
        return st;
    }
    job->sth = sth;
    job->std = std;
#ifdef _OPENMP
    /* More threads than slabs would only idle (and, streaming, each holds
     * a slab buffer). */
    int threads = opt->threads > 0 ? opt->threads : omp_get_max_threads();
    if (threads > NH) threads = NH;
#else
    (void)opt;
#endif
    TSB_OMP(omp parallel num_threads(threads))
    {
        double *buf = NULL;
        if (!job->table) {
            buf = malloc(sizeof *buf * TSB_CHANNELS * ND * NP);
            if (!buf) tsb_work_fail(&job->work, TSB_ERR_NOMEM, NULL);
        }
        TSB_OMP(omp for schedule(dynamic, 1))
        for (int i = 0; i < NH; ++i) {
            if (cancelled(job)) continue; /* an OpenMP loop cannot break */
            if (job->table) {
                bake_slab(job, i, job->table + merl_index(i, 0, 0),
                          TSB_MERL_CELLS);
            } else if (buf) {
                bake_slab(job, i, buf, (size_t)ND * NP);
                if (!cancelled(job)) stream_slab(job, i, buf);
            }
            if (job->work.units == NH) tsb_work_unit_done(&job->work); /* after its write, if any */
        }
        free(buf);
    }
    free(half);
    free(diff);
    free(phi);
    free(sth);
    free(std);
    return tsb_work_result(&job->work);
}

static const tsb_bake_options default_options = {
    TSB_SAMPLE_CENTRE, 0, 0, NULL, NULL, TSB_HORIZON_ABOVE
};

/* Checks everything and sets up a job (no allocation yet). */
static tsb_status start_job(bake_job *job, const tsb_model *model,
                            const tsb_bake_options **opt)
{
    tsb_status st = check_options(*opt);
    if (st != TSB_OK) return st;
    st = tsb_model_check(model);
    if (st != TSB_OK) return st;
    if (!*opt) *opt = &default_options;
    memset(job, 0, sizeof *job);
    job->model = model;
    job->sample = (*opt)->sample;
    job->horizon = (*opt)->horizon;
    job->n = (*opt)->supersample > 1 ? (*opt)->supersample : 1;
    /* A one-point slab takes a fraction of a millisecond, an N^3-point
     * one N^3 times that (seconds at N = 16): then report rows. */
    tsb_work_init(&job->work, (*opt)->progress, (*opt)->progress_user,
                  job->n > 1 ? NH * ND : NH, NULL);
    return TSB_OK;
}

tsb_status tsb_merl_bake(const tsb_model *model, const tsb_bake_options *opt,
                         double *table)
{
    if (!model || !table) return TSB_ERR_NULL;
    bake_job job;
    tsb_status st = start_job(&job, model, &opt);
    if (st != TSB_OK) return st;
    job.table = table;
    return run_bake(&job, opt);
}

/* ------------------------------------------------------------------ */
/* Write.                                                              */
/* ------------------------------------------------------------------ */

/* Values per write: 4 MiB, so that a cancel is seen within a few ms and
 * the progress moves during the write. */
#define WRITE_CHUNK ((size_t)1 << 19)

/* Writes header and planes into an open safe file. */
static tsb_status write_body(tsb_safe_file *f, const double *table,
                             tsb_progress_fn progress, void *user,
                             tsb_diag *diag)
{
    unsigned char header[HEADER_BYTES];
    put_header(header);
    tsb_status st = tsb_safe_write(f, header, sizeof header, diag);
    if (st != TSB_OK) return st;

    const int swap = !host_is_little_endian();
    double *buf = NULL;
    if (swap) {
        buf = malloc(WRITE_CHUNK * sizeof *buf);
        if (!buf) return TSB_ERR_NOMEM;
    }
    for (size_t done = 0; done < TSB_MERL_VALUES;) {
        size_t n = TSB_MERL_VALUES - done;
        if (n > WRITE_CHUNK) n = WRITE_CHUNK;
        const double *src = table + done;
        if (swap) {
            memcpy(buf, src, n * sizeof *buf);
            swap_doubles(buf, n);
            src = buf;
        }
        st = tsb_safe_write(f, src, n * sizeof *src, diag);
        if (st != TSB_OK) break;
        done += n;
        if (progress && progress(user, (double)done / TSB_MERL_VALUES)) {
            st = TSB_ERR_CANCELLED;
            break;
        }
    }
    free(buf);
    return st;
}

tsb_status tsb_merl_write(const char *path, const double *table,
                          tsb_progress_fn progress, void *progress_user,
                          tsb_diag *diag)
{
    tsb_diag_set(diag, "%s", "");
    if (!path || !table) return TSB_ERR_NULL;
    tsb_safe_file f;
    tsb_status st = tsb_safe_open(&f, path, diag);
    if (st != TSB_OK) return st;
    st = write_body(&f, table, progress, progress_user, diag);
    if (st != TSB_OK) {
        tsb_safe_abort(&f);
        return st;
    }
    return tsb_safe_commit(&f, diag);
}

tsb_status tsb_merl_bake_file(const tsb_model *model,
                              const tsb_bake_options *opt, const char *path,
                              tsb_diag *diag)
{
    tsb_diag_set(diag, "%s", "");
    if (!model || !path) return TSB_ERR_NULL;
    bake_job job;
    tsb_status st = start_job(&job, model, &opt);
    if (st != TSB_OK) return st;

    /* The table is never held whole: each thread writes its slabs where
     * they belong in the file as soon as they are done, so the write
     * overlaps the computation and memory stays at one slab per thread.
     * The temporary is created first, so that a missing directory fails
     * before a long bake, not after. */
    tsb_safe_file f;
    st = tsb_safe_open(&f, path, diag);
    if (st != TSB_OK) return st;
    unsigned char header[HEADER_BYTES];
    put_header(header);
    st = tsb_safe_write_at(&f, header, sizeof header, 0, diag);
    if (st == TSB_OK) {
        job.file = &f;
        job.work.diag = diag;
        st = run_bake(&job, opt);
    }
    if (st != TSB_OK) {
        tsb_safe_abort(&f);
        return st;
    }
    return tsb_safe_commit(&f, diag);
}

/* ------------------------------------------------------------------ */
/* Read.                                                               */
/* ------------------------------------------------------------------ */

/* Reads up to n bytes, through EINTR and short reads; the count read, or
 * -1 with errno set. */
static long long read_full(int fd, void *data, size_t n)
{
    unsigned char *p = data;
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, p + got, n - got);
        if (r < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        if (r == 0) break;
        got += (size_t)r;
    }
    return (long long)got;
}

static void diag_size(tsb_diag *diag, const char *path, long long size)
{
    tsb_diag_set(diag, "'%s': size %lld bytes is %s than a MERL table (%lld bytes)",
                 path, size, size < TSB_MERL_FILE_SIZE ? "shorter" : "longer",
                 (long long)TSB_MERL_FILE_SIZE);
}

static tsb_status read_error(tsb_diag *diag, const char *path, int errnum)
{
    char text[128];
    tsb_diag_set(diag, "cannot read '%s': %s", path,
                 tsb_errno_text(errnum, text, sizeof text));
    return TSB_ERR_IO;
}

int tsb_merl_header_ok(const unsigned char *h)
{
    return get_le32(h) == NH && get_le32(h + 4) == ND && get_le32(h + 8) == NP;
}

/* Checks the 12 header bytes: 90 90 180 as little-endian int32. */
static tsb_status check_header(const unsigned char *h, const char *path,
                               tsb_diag *diag)
{
    if (tsb_merl_header_ok(h)) return TSB_OK;
    int32_t d[3] = { get_le32(h), get_le32(h + 4), get_le32(h + 8) };
    /* A table written big-endian shows the right dimensions reversed. */
    unsigned char r[HEADER_BYTES];
    for (int t = 0; t < HEADER_BYTES; ++t) r[t] = h[(t / 4) * 4 + 3 - t % 4];
    int swapped = tsb_merl_header_ok(r);
    tsb_diag_set(diag, "'%s': header is %ld %ld %ld, a MERL table has 90 90 180%s",
                 path, (long)d[0], (long)d[1], (long)d[2],
                 swapped ? " (this file is big-endian)" : "");
    return TSB_ERR_FORMAT;
}

tsb_status tsb_merl_read(const char *path, double **table, tsb_diag *diag)
{
    tsb_diag_set(diag, "%s", "");
    if (table) *table = NULL;
    if (!path || !table) return TSB_ERR_NULL;

    int fd = tsb_open_input(path, diag);
    if (fd < 0) return TSB_ERR_IO;
    struct stat st;
    if (fstat(fd, &st) != 0) {
        tsb_status s = read_error(diag, path, errno);
        close(fd);
        return s;
    }
    /* A regular file (tsb_open_input) is judged by its size before 35 MB
     * are allocated. */
    if ((long long)st.st_size != TSB_MERL_FILE_SIZE) {
        close(fd);
        diag_size(diag, path, (long long)st.st_size);
        return TSB_ERR_FORMAT;
    }

    unsigned char header[HEADER_BYTES];
    long long got = read_full(fd, header, sizeof header);
    if (got < 0) {
        tsb_status s = read_error(diag, path, errno);
        close(fd);
        return s;
    }
    if (got < HEADER_BYTES) {
        close(fd);
        diag_size(diag, path, got);
        return TSB_ERR_FORMAT;
    }
    tsb_status s = check_header(header, path, diag);
    if (s != TSB_OK) {
        close(fd);
        return s;
    }

    double *t = malloc(sizeof *t * TSB_MERL_VALUES);
    if (!t) {
        close(fd);
        tsb_diag_set(diag, "cannot allocate the table for '%s'", path);
        return TSB_ERR_NOMEM;
    }
    const size_t body = sizeof *t * TSB_MERL_VALUES;
    got = read_full(fd, t, body);
    unsigned char extra;
    long long more = got == (long long)body ? read_full(fd, &extra, 1) : 0;
    if (got < 0 || more < 0) {
        s = read_error(diag, path, errno);
    } else if (more > 0) {
        /* Not a regular file (or it grew while being read). */
        tsb_diag_set(diag, "'%s': longer than a MERL table (%lld bytes)", path,
                     (long long)TSB_MERL_FILE_SIZE);
        s = TSB_ERR_FORMAT;
    } else if (got < (long long)body) {
        diag_size(diag, path, HEADER_BYTES + got);
        s = TSB_ERR_FORMAT;
    }
    close(fd);
    if (s != TSB_OK) {
        free(t);
        return s;
    }
    /* Any double is accepted, the -1 "no data" of measured tables and
     * NaN included: the reader reports the file, it does not judge it. */
    if (!host_is_little_endian()) swap_doubles(t, TSB_MERL_VALUES);
    *table = t;
    return TSB_OK;
}

void tsb_free(void *p) { free(p); }

/* ------------------------------------------------------------------ */
/* Lookup, as MERL's reader does it.                                   */
/*                                                                     */
/* What follows re-implements, operation for operation, the index and  */
/* coordinate code of BRDFRead.cpp (Matusik et al., MERL BRDF database, */
/* 2005), so that a value looked up here is the value a renderer using  */
/* that reader gets: same constants, same order of floating-point      */
/* operations, same truncation and clamping. Where the original is     */
/* undefined (casting a NaN or a huge value to int) we define it: such */
/* inputs go to bin 0 (NaN, negative) or to the last bin (too large).   */
/* ------------------------------------------------------------------ */

/* MERL's pi, as the reader spells it (the same double as TSB_PI). */
#define MERL_PI 3.1415926535897932384626433832795

static void merl_normalize(double v[3])
{
    double len = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    v[0] = v[0] / len;
    v[1] = v[1] / len;
    v[2] = v[2] / len;
}

/* Rodrigues' rotation of v about a unit axis, term by term as the reader
 * accumulates it: v cos + axis (axis . v)(1 - cos) + (axis x v) sin. */
static void merl_rotate(const double v[3], const double axis[3], double angle,
                        double out[3])
{
    double c = cos(angle), s = sin(angle);
    double along = axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2];
    along = along * (1.0 - c);
    double cross[3] = { axis[1] * v[2] - axis[2] * v[1],
                        axis[2] * v[0] - axis[0] * v[2],
                        axis[0] * v[1] - axis[1] * v[0] };
    for (int t = 0; t < 3; ++t) {
        out[t] = v[t] * c;
        out[t] += axis[t] * along;
        out[t] += cross[t] * s;
    }
}

void tsb_merl_half_diff(double theta_in, double phi_in, double theta_out,
                        double phi_out, double *theta_half, double *phi_half,
                        double *theta_diff, double *phi_diff)
{
    double in_z = cos(theta_in), in_r = sin(theta_in);
    double in_x = in_r * cos(phi_in), in_y = in_r * sin(phi_in);
    double in[3] = { in_x, in_y, in_z };
    merl_normalize(in);
    double out_z = cos(theta_out), out_r = sin(theta_out);
    double out_x = out_r * cos(phi_out), out_y = out_r * sin(phi_out);

    /* The reader averages the components as computed, before
     * normalization (its divisor is the float 2.0f, exactly 2). */
    double half[3] = { (in_x + out_x) / 2.0, (in_y + out_y) / 2.0,
                       (in_z + out_z) / 2.0 };
    merl_normalize(half);
    double th = acos(half[2]);
    double ph = atan2(half[1], half[0]);

    /* Rotate w_in into the frame where the half vector is the pole. */
    static const double normal[3] = { 0.0, 0.0, 1.0 };
    static const double bi_normal[3] = { 0.0, 1.0, 0.0 };
    double tmp[3], diff[3];
    merl_rotate(in, normal, -ph, tmp);
    merl_rotate(tmp, bi_normal, -th, diff);

    if (theta_half) *theta_half = th;
    if (phi_half) *phi_half = ph;
    if (theta_diff) *theta_diff = acos(diff[2]);
    if (phi_diff) *phi_diff = atan2(diff[1], diff[0]);
}

/* The reader's theta_half_index: the non-linear map
 * floor(sqrt(theta_h / (pi/2) * 90 * 90)). */
static int merl_theta_half_bin(double theta_half)
{
    if (!(theta_half > 0.0)) return 0; /* the reader: <= 0; ours: NaN too */
    double deg = (theta_half / (MERL_PI / 2.0)) * NH;
    double t = sqrt(deg * NH);
    return t < NH ? (int)t : NH - 1;
}

/* The reader's theta_diff_index: floor(theta_d / (pi/2) * 90). */
static int merl_theta_diff_bin(double theta_diff)
{
    double t = theta_diff / (MERL_PI * 0.5) * ND;
    if (!(t >= 0.0)) return 0;          /* negative, or NaN */
    return t < ND - 1 ? (int)t : ND - 1;
}

/* The reader's phi_diff_index: phi_d folded into [0, pi] by reciprocity,
 * then floor(phi_d / pi * 360 / 2). */
static int merl_phi_diff_bin(double phi_diff)
{
    if (phi_diff < 0.0) phi_diff += MERL_PI;
    double t = phi_diff / MERL_PI * (2 * NP) / 2;
    if (!(t >= 0.0)) return 0;
    return t < NP - 1 ? (int)t : NP - 1;
}

void tsb_merl_bins(double theta_half, double theta_diff, double phi_diff,
                   int *i, int *j, int *k)
{
    if (i) *i = merl_theta_half_bin(theta_half);
    if (j) *j = merl_theta_diff_bin(theta_diff);
    if (k) *k = merl_phi_diff_bin(phi_diff);
}

void tsb_merl_lookup(const double *table, double theta_in, double phi_in,
                     double theta_out, double phi_out, double rgb[3])
{
    if (!rgb) return;
    if (!table) {
        rgb[0] = rgb[1] = rgb[2] = 0.0;
        return;
    }
    double th, ph, td, pd;
    tsb_merl_half_diff(theta_in, phi_in, theta_out, phi_out, &th, &ph, &td, &pd);
    int i, j, k;
    tsb_merl_bins(th, td, pd, &i, &j, &k);
    size_t ind = merl_index(i, j, k);
    for (int c = 0; c < TSB_CHANNELS; ++c)
        rgb[c] = table[ind + (size_t)c * TSB_MERL_CELLS] * merl_scale[c];
}
