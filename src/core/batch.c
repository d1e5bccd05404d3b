/* batch.c - tsb_eval_n and tsb_sample_dir_n: eq. (12) along the vector
 * path, and its sampling, for many pairs, several at a time.
 *
 * Pairs go through in blocks of BLOCK, structure of arrays: one loop forms
 * the geometry of every pair of the block and D q (tsb_fast_pair, fast.h,
 * the fast path tsb_eval() itself takes first; by a Newton step for unit
 * vectors, by square roots for others: kernel_body), one loop per distinct
 * (n, k) the Fresnel factor, and one loop the sum rho_d + s F D q of the
 * three channels, the check of each pair's error bound, and the store in
 * the caller's layout. The loops are written for the vectorizer: no calls
 * but sqrt (an instruction; alpha and exp are fast.h's own polynomials),
 * no branches but selects; -fopenmp-simd, no threads. The kernel is
 * compiled for AVX-512 and AVX2, each with FMA, and the baseline, and the
 * processor picks one at run time (form_pick).
 *
 * Every pair the fast path does not hold for (its bound above
 * TSB_FAST_TOL, or a place that needs the careful path: a direction near
 * the horizon or below ~1e-100 or above ~1e100 in length, |w_i + w_o| <
 * 0.1, D near the bottom of the range, q near overflow) is evaluated again
 * along the careful path.
 *
 * tsb_eval_soa is tsb_eval_n for pairs and values as structure of arrays:
 * the same loops, which read and write the caller's arrays in either
 * layout (kernel_body's soa, a constant where it is inlined).
 *
 * tsb_sample_dir_n draws a block of samples in two loops (w_i and its lobe
 * weight; then u to w_o, its density and the pair's geometry), and shares
 * the channel loops with tsb_eval_n; a sample they do not hold for is
 * drawn again by tsb_sample_dir(). */
#include "core.h"

#include <math.h>
#include <string.h>

#include "fast.h"
#include "sample.h"

/* The kernel's forms (fast.h's TSB_DISPATCH): for x86-64 with AVX-512 or
 * AVX2, each with FMA, and the baseline; form_pick() chooses. */

#if defined(_OPENMP) || defined(TSB_OPENMP_SIMD)
#define TSB_SIMD _Pragma("omp simd")
#define TSB_SIMD_ALL _Pragma("omp simd reduction(&:all)")
#else
#define TSB_SIMD
#define TSB_SIMD_ALL
#endif

#define BLOCK 128

/* the channel loop below is written out for three */
typedef char tsb_batch_three_channels[TSB_CHANNELS == 3 ? 1 : -1];

/* Pair p of a structure of arrays: (w[0][p], w[1][p], w[2][p]). */
static tsb_vec3 tsb_vec3_of(const double *const *w, size_t p)
{
    tsb_vec3 v = { w[0][p], w[1][p], w[2][p] };
    return v;
}

/* What the kernel needs of the model, flat. */
typedef struct kconst {
    double k2;                 /* (c per radian)^2                      */
    int masking, diffuse, fresnel;
    int src[TSB_CHANNELS];     /* fresnel_src                           */
    int fast_f[TSB_CHANNELS];  /* tsb_fast_fresnel_ok                   */
    double n[TSB_CHANNELS], k[TSB_CHANNELS];
    double s[TSB_CHANNELS], rho_d[TSB_CHANNELS];
} kconst;

/* One block's intermediate values, aligned for the vector loads. */
#if defined(__GNUC__)
#define TSB_ALIGN64 __attribute__((aligned(64)))
#else
#define TSB_ALIGN64
#endif
typedef struct TSB_ALIGN64 kblock {
    double cos_d[BLOCK];
    double dq[BLOCK];          /* D q                                    */
    double err[BLOCK];         /* bound on the difference from careful  */
    double F[TSB_CHANNELS][BLOCK];
    double err_F[TSB_CHANNELS][BLOCK]; /* F's bound (tsb_fast_fresnel)   */
    /* 64-bit flags, as wide as the doubles they are selected with, so that
     * the vector code does not pack and unpack masks */
    long long ok[BLOCK];       /* 1: the fast path holds; 0: careful    */
    long long zero[BLOCK];     /* 1: below the horizon, rho = 0         */
    double i[3][BLOCK];        /* the sampler's unit w_i                */
    double p_spec[BLOCK];      /* and its lobe weight                   */
    long long unit;            /* the last block's vectors were all unit
                                  to 1e-8: try TSB_FAST_UNIT (kernel_body) */
} kblock;

/* Pair j of the block, w_i = (ix, iy, iz) and w_o = (ox, oy, oz): its
 * geometry and D q into b, the lengths taken as form says (fast.h's
 * TSB_FAST_UNIT or TSB_FAST_ANY). Returns 1 when both vectors are unit to
 * 1e-8 (what TSB_FAST_UNIT needs). */
TSB_FAST_INLINE long long geometry(const kconst *kc, int form, double ix, double iy,
                                   double iz, double ox, double oy, double oz,
                                   kblock *b, int j)
{
    double cos_d, dq, err;
    int below;
    int good = tsb_fast_pair(kc->k2, kc->masking, form, ix, iy, iz, ox, oy, oz,
                             &cos_d, &dq, &err, &below);
    b->cos_d[j] = good ? cos_d : 1.0;
    b->dq[j] = good ? dq : 0.0;
    b->err[j] = err;
    b->ok[j] = good;
    b->zero[j] = below;
    return tsb_fast_unit_pair(ix * ix + iy * iy + iz * iz, ox * ox + oy * oy + oz * oz);
}

/* Where a block's pairs come from and its values go: tsb_vec3 pairs and
 * rho[3 j + c] (tsb_eval_n), or six arrays of components and three of
 * channels (tsb_eval_soa), each pointer at the block's first pair. */
typedef struct kio {
    const tsb_vec3 *wi, *wo;   /* tsb_eval_n                              */
    const double *w[6];        /* tsb_eval_soa: x, y, z of w_i, of w_o    */
    double *rho[TSB_CHANNELS]; /* channel c of pair j at rho[c][step j]   */
} kio;

/* The channels of the block's pairs from their geometry in b: F for each
 * distinct (n, k), then rho_d + s F D q of the three channels in the
 * caller's layout (soa, a constant where inlined): rho[c][j] for arrays of
 * channels, rho[0][3 j + c] for tsb_vec3's interleaved ones (through the
 * one pointer: written through rho[c] = rho[0] + c with a stride of 3,
 * GCC 12 stored them element by element, and tsb_eval_n was 9% slower),
 * and b->ok[j] 1 where the fast path held (or the pair is below the
 * horizon: rho 0). Returns 1 when it held for every pair, so
 * that the caller looks for the others only in the few blocks that have
 * them (the scan of b->ok was 8% of tsb_eval_n). */
TSB_FAST_INLINE int channels(const kconst *kc, int nb, kblock *b,
                             double *const rho[TSB_CHANNELS], int soa)
{
    for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
        if (kc->src[ch] != ch) continue;
        double *F = b->F[ch], *ef = b->err_F[ch];
        const double n = kc->n[ch], k = kc->k[ch];
        if (!kc->fresnel || (n == 1.0 && k == 0.0)) {
            for (int j = 0; j < nb; ++j) {
                F[j] = kc->fresnel ? 0.0 : 1.0;
                ef[j] = 0.0;
            }
        } else if (kc->fast_f[ch]) {
            TSB_SIMD
            for (int j = 0; j < nb; ++j)
                F[j] = tsb_fast_fresnel(b->cos_d[j], n, k, &ef[j]);
        } else { /* n or k below 1e-50: every pair the careful way */
            for (int j = 0; j < nb; ++j) {
                F[j] = 1.0;
                ef[j] = 1.0;
            }
        }
    }
    /* the three channels in one loop, written where the caller wants them */
    const double *F0 = b->F[kc->src[0]], *F1 = b->F[kc->src[1]], *F2 = b->F[kc->src[2]];
    const double *e0 = b->err_F[kc->src[0]], *e1 = b->err_F[kc->src[1]];
    const double *e2 = b->err_F[kc->src[2]];
    const double s0 = kc->s[0], s1 = kc->s[1], s2 = kc->s[2];
    const double r0 = kc->diffuse ? kc->rho_d[0] : 0.0;
    const double r1 = kc->diffuse ? kc->rho_d[1] : 0.0;
    const double r2 = kc->diffuse ? kc->rho_d[2] : 0.0;
    double *const o0 = rho[0], *const o1 = rho[1], *const o2 = rho[2];
    long long all = 1;
    TSB_SIMD_ALL
    for (int j = 0; j < nb; ++j) {
        double dq = b->dq[j], ed = b->err[j];
        double p0 = s0 * F0[j] * dq, v0 = r0 + p0, x0 = p0 * (ed + e0[j]);
        double p1 = s1 * F1[j] * dq, v1 = r1 + p1, x1 = p1 * (ed + e1[j]);
        double p2 = s2 * F2[j] * dq, v2 = r2 + p2, x2 = p2 * (ed + e2[j]);
        long long z = b->zero[j];
        long long ok = b->ok[j] & (v0 <= 1e300) & (x0 <= TSB_FAST_TOL * v0) &
                       (v1 <= 1e300) & (x1 <= TSB_FAST_TOL * v1) &
                       (v2 <= 1e300) & (x2 <= TSB_FAST_TOL * v2);
        b->ok[j] = ok | z;
        all &= ok | z;
        if (soa) {
            o0[j] = z ? 0.0 : v0;
            o1[j] = z ? 0.0 : v1;
            o2[j] = z ? 0.0 : v2;
        } else {
            o0[3 * j] = z ? 0.0 : v0;
            o0[3 * j + 1] = z ? 0.0 : v1;
            o0[3 * j + 2] = z ? 0.0 : v2;
        }
    }
    return all != 0;
}

/* Pair j of the block in its layout (soa: a constant where inlined), from
 * kernel_body's copies of io's pointers. */
#define KPAIR(soa, j)                                                         \
    (soa) ? ix[j] : wi[j].x, (soa) ? iy[j] : wi[j].y, (soa) ? iz[j] : wi[j].z, \
        (soa) ? ox[j] : wo[j].x, (soa) ? oy[j] : wo[j].y, (soa) ? oz[j] : wo[j].z

TSB_FAST_INLINE int kernel_body(const kconst *kc, int nb, const kio *io, int soa,
                                kblock *b)
{
    /* copies, so that the loops see pointers the stores cannot change */
    const tsb_vec3 *const wi = io->wi, *const wo = io->wo;
    const double *const ix = io->w[0], *const iy = io->w[1], *const iz = io->w[2];
    const double *const ox = io->w[3], *const oy = io->w[4], *const oz = io->w[5];
    /* unit vectors (a renderer's) without square roots; a block with any
     * other length again with them. Whether the last block was all unit
     * decides how the next one starts, so that a caller whose vectors are
     * not unit does not pay for the geometry twice (it had cost such a
     * caller a third of tsb_eval_n's speed). */
    long long all = 1;
    if (b->unit) {
        TSB_SIMD_ALL
        for (int j = 0; j < nb; ++j)
            all &= geometry(kc, TSB_FAST_UNIT, KPAIR(soa, j), b, j);
    }
    if (!b->unit || !all) {
        all = 1;
        TSB_SIMD_ALL
        for (int j = 0; j < nb; ++j)
            all &= geometry(kc, TSB_FAST_ANY, KPAIR(soa, j), b, j);
    }
    b->unit = all;
    return channels(kc, nb, b, io->rho, soa);
}

/* The first loop of a block of samples: w_i normalized, its checks, and
 * the lobe weight, into the block's arrays (the weight's clamp, seen by
 * the drawing loop, kept GCC 12 from vectorizing it). */
TSB_FAST_INLINE void incoming(const tsb_lobes *lm, int both, int fres,
                              const tsb_vec3 *wi, kblock *b, int j)
{
    double ix = wi[j].x, iy = wi[j].y, iz = wi[j].z;
    double li2 = ix * ix + iy * iy + iz * iz;
    /* unit to 1e-8 (tsb_fast_unit's Newton step); other lengths the
     * one-pair way, whose division by the length the pdf's last bits
     * follow */
    long long fine = tsb_fast_near_unit(li2);
    double ri = tsb_fast_inv_len(li2);
    iz *= ri;
    b->i[0][j] = ix * ri;
    b->i[1][j] = iy * ri;
    b->i[2][j] = iz;
    b->ok[j] = fine & (iz > 0.0);
    b->p_spec[j] = lobe_weight_as(lm, iz, both, fres);
}

/* The second loop: sample j of the block, w_o and its pdf as
 * tsb_sample_dir() draws them (sample.h's formulas, their vector form),
 * and the pair's geometry and D q into b for channels(). b->ok[j] = 0
 * sends the sample the one-pair way: a w_i not of unit length to 1e-8,
 * a u outside [0, 1] or w_i at or below the horizon (an error status),
 * |w_i + w_o|^2 <= 0.01 (where the density hangs on the last bits of s) or
 * a D below exp(-708), and where fast.h's path does not hold. */
TSB_FAST_INLINE void draw(int masking, const tsb_lobes *lm, const double *u,
                          tsb_vec3 *wo, double *pdf, kblock *b, int j)
{
    double ix = b->i[0][j], iy = b->i[1][j], iz = b->i[2][j];
    long long fine = b->ok[j];
    double p_spec = b->p_spec[j];
    double u1, u2, u3;
    fine &= unit_u(u[3 * j], &u1) & unit_u(u[3 * j + 1], &u2) & unit_u(u[3 * j + 2], &u3);
    double sa, ca, sp, cp, fx, fy, fz, cx, cy, cz;
    sincos_half(facet_alpha(lm, u2, 0), &sa, &ca);
    sincos_turn(u3, &sp, &cp);
    facet_dir(ix, iy, iz, sa, ca, sp, cp, &fx, &fy, &fz);
    cosine_dir(u2, sp, cp, &cx, &cy, &cz);
    /* selects on the comparison itself, not on an int of it: GCC 12 would
     * not vectorize the int's select with the clamp of p_spec */
    double ox = u1 < p_spec ? fx : cx, oy = u1 < p_spec ? fy : cy;
    double oz = u1 < p_spec ? fz : cz;
    double lo2 = ox * ox + oy * oy + oz * oz;
    fine &= tsb_fast_near_unit(lo2); /* tsb_fast_unit's Newton step */
    double ro = tsb_fast_inv_len(lo2);
    ox *= ro;
    oy *= ro;
    oz *= ro;
    wo[j].x = ox;
    wo[j].y = oy;
    wo[j].z = oz;
    ro = tsb_fast_inv_len(ox * ox + oy * oy + oz * oz); /* as tsb_pdf() takes w_o */
    ox *= ro;
    oy *= ro;
    oz *= ro;
    /* the density (sample.c's mixture_pdf) */
    double pd = oz > 0.0 ? oz / TSB_PI : 0.0; /* times 1 - p_spec = 0 if p_spec = 1 */
    double sx = ix + ox, sy = iy + oy, sz = iz + oz;
    double sxy = sx * sx + sy * sy, ss = sxy + sz * sz;
    long long spec = p_spec > 0.0;
    double ls = sqrt(ss), alpha, D;
    double ps = facet_density(lm->k2, lm->KT, sqrt(sxy), ls, fabs(sz), 0, &alpha, &D);
    double t2 = lm->k2 * alpha * alpha;
    /* near w_o = -w_i the density hangs on the last bits of s: the
     * one-pair way, so that pdf stays tsb_pdf's there */
    fine &= spec & (ss > 0.01) & (t2 <= 708.0);
    pdf[j] = p_spec * (spec ? ps : 0.0) + (1.0 - p_spec) * pd;
    /* rho's geometry (sample.c's rho_of_geom) */
    long long below = !(oz >= 0.0);
    long long geo = (iz > 1e-100) & (oz > 1e-100) & (ss > 0.01);
    double inv_ss, q = tsb_fast_q(masking, iz, oz, sz, ss, &inv_ss);
    geo &= (t2 < 600.0) & (q < 1e290);
    b->err[j] = tsb_fast_err(lm->k2, alpha, t2, ls * inv_ss);
    b->cos_d[j] = geo ? 0.5 * ls : 1.0;
    b->dq[j] = geo ? D * q : 0.0;
    b->ok[j] = fine & geo;
    b->zero[j] = fine & below;
}

TSB_FAST_INLINE int sampler_body(const kconst *kc, const tsb_lobes *lm, int nb,
                                 const tsb_vec3 *wi, const double *u,
                                 tsb_vec3 *wo, double *pdf, kblock *b,
                                 double *rho)
{
    /* copies, so that the loop's stores cannot be taken to change them */
    const tsb_lobes l = *lm;
    const int masking = kc->masking;
    /* one loop for each way the lobe weights go */
    if (l.spec && l.diff && l.fresnel) {
        TSB_SIMD
        for (int j = 0; j < nb; ++j) incoming(&l, 1, 1, wi, b, j);
    } else if (l.spec && l.diff) {
        TSB_SIMD
        for (int j = 0; j < nb; ++j) incoming(&l, 1, 0, wi, b, j);
    } else {
        TSB_SIMD
        for (int j = 0; j < nb; ++j) incoming(&l, 0, 0, wi, b, j);
    }
    TSB_SIMD
    for (int j = 0; j < nb; ++j) draw(masking, &l, u, wo, pdf, b, j);
    double *const out[TSB_CHANNELS] = { rho, rho + 1, rho + 2 };
    return channels(kc, nb, b, out, 0);
}

/* The kernel's forms for each layout: kernel_aos_* (tsb_eval_n) and
 * kernel_soa_* (tsb_eval_soa). */
#define TSB_KERNEL_FORM(name, soa)                                            \
    static int name(const kconst *kc, int nb, const kio *io, kblock *b)       \
    {                                                                         \
        return kernel_body(kc, nb, io, soa, b);                               \
    }
#ifdef TSB_DISPATCH
__attribute__((target("avx512f,fma"))) TSB_KERNEL_FORM(kernel_aos_avx512, 0)
__attribute__((target("avx2,fma"))) TSB_KERNEL_FORM(kernel_aos_avx2, 0)
__attribute__((target("avx512f,fma"))) TSB_KERNEL_FORM(kernel_soa_avx512, 1)
__attribute__((target("avx2,fma"))) TSB_KERNEL_FORM(kernel_soa_avx2, 1)
#endif
TSB_KERNEL_FORM(kernel_aos_base, 0)
TSB_KERNEL_FORM(kernel_soa_base, 1)

#ifdef TSB_DISPATCH
__attribute__((target("avx512f,fma"))) static int
sampler_avx512(const kconst *kc, const tsb_lobes *lm, int nb, const tsb_vec3 *wi,
               const double *u, tsb_vec3 *wo, double *pdf, kblock *b, double *rho)
{
    return sampler_body(kc, lm, nb, wi, u, wo, pdf, b, rho);
}

__attribute__((target("avx2,fma"))) static int
sampler_avx2(const kconst *kc, const tsb_lobes *lm, int nb, const tsb_vec3 *wi,
             const double *u, tsb_vec3 *wo, double *pdf, kblock *b, double *rho)
{
    return sampler_body(kc, lm, nb, wi, u, wo, pdf, b, rho);
}
#endif

static int sampler_base(const kconst *kc, const tsb_lobes *lm, int nb,
                        const tsb_vec3 *wi, const double *u, tsb_vec3 *wo,
                        double *pdf, kblock *b, double *rho)
{
    return sampler_body(kc, lm, nb, wi, u, wo, pdf, b, rho);
}

typedef int (*kernel_fn)(const kconst *, int, const kio *, kblock *);

typedef int (*sampler_fn)(const kconst *, const tsb_lobes *, int,
                          const tsb_vec3 *, const double *, tsb_vec3 *,
                          double *, kblock *, double *);

/* The forms, by form_pick(). */
#ifdef TSB_DISPATCH
static const kernel_fn kernels[2][3] = {
    { kernel_aos_base, kernel_aos_avx2, kernel_aos_avx512 },
    { kernel_soa_base, kernel_soa_avx2, kernel_soa_avx512 },
};
static const sampler_fn samplers[3] = { sampler_base, sampler_avx2, sampler_avx512 };
#else
static const kernel_fn kernels[2][1] = { { kernel_aos_base }, { kernel_soa_base } };
static const sampler_fn samplers[1] = { sampler_base };
#endif

/* The widest form this processor runs: 2 AVX-512, 1 AVX2, 0 the baseline. */
static int form_pick(void)
{
#ifdef TSB_DISPATCH
    if (__builtin_cpu_supports("avx512f") && TSB_HAS_FMA()) return 2;
    if (__builtin_cpu_supports("avx2") && TSB_HAS_FMA()) return 1;
#endif
    return 0;
}

static void kconst_of(const tsb_model *model, kconst *kc)
{
    double kr = model->mat.c / TSB_DEG;
    kc->k2 = kr * kr;
    kc->masking = (model->mat.effects & TSB_EFFECT_MASKING) != 0;
    kc->diffuse = (model->mat.effects & TSB_EFFECT_DIFFUSE) != 0;
    kc->fresnel = (model->mat.effects & TSB_EFFECT_FRESNEL) != 0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        kc->src[c] = model->fresnel_src[c];
        kc->fast_f[c] = tsb_fast_fresnel_ok(model->mat.n[c], model->mat.k[c]);
        kc->n[c] = model->mat.n[c];
        kc->k[c] = model->mat.k[c];
        kc->s[c] = model->mat.s[c];
        kc->rho_d[c] = model->mat.rho_d[c];
    }
}

/* Pairs [base, base + nb) of a call into io, in its layout. */
static void kio_at(kio *io, int soa, const tsb_vec3 *w_i, const tsb_vec3 *w_o,
                   const double *const *wi3, const double *const *wo3,
                   double *rho, double *const *rho3, size_t base)
{
    for (int c = 0; c < 3; ++c) {
        io->w[c] = soa ? wi3[c] + base : NULL;
        io->w[3 + c] = soa ? wo3[c] + base : NULL;
    }
    io->wi = soa ? NULL : w_i + base;
    io->wo = soa ? NULL : w_o + base;
    for (int c = 0; c < TSB_CHANNELS; ++c)
        io->rho[c] = soa ? rho3[c] + base : rho + 3 * base + c;
}

/* tsb_eval_n (soa 0: w_i, w_o, rho) and tsb_eval_soa (soa 1: wi3, wo3,
 * rho3): the blocks through the kernel, and the pairs it does not hold
 * for, or every pair of a model it cannot take, the careful way. */
static tsb_status eval_batch(const tsb_model *model, size_t n, int soa,
                             const tsb_vec3 *w_i, const tsb_vec3 *w_o,
                             const double *const *wi3, const double *const *wo3,
                             double *rho, double *const *rho3)
{
    tsb_status first = TSB_OK;
    int vector = model->path == TSB_PATH_VECTOR && tsb_model_check(model) == TSB_OK;
    kconst kc;
    kblock b;
    kio io;
    kernel_fn kernel = kernels[soa][form_pick()];
    if (vector) kconst_of(model, &kc);
    b.unit = 1;
    for (size_t base = 0; base < n; base += BLOCK) {
        int nb = n - base < BLOCK ? (int)(n - base) : BLOCK;
        kio_at(&io, soa, w_i, w_o, wi3, wo3, rho, rho3, base);
        if (vector && kernel(&kc, nb, &io, &b)) continue;
        for (int j = 0; j < nb; ++j) {
            if (vector && b.ok[j]) continue;
            size_t p = base + (size_t)j;
            tsb_vec3 a = soa ? tsb_vec3_of(wi3, p) : w_i[p];
            tsb_vec3 o = soa ? tsb_vec3_of(wo3, p) : w_o[p];
            double r[TSB_CHANNELS] = { 0.0, 0.0, 0.0 };
            /* the paper path, or a model tsb_model_init did not make:
             * tsb_eval, which says so */
            tsb_status st = vector ? tsb_eval_careful(model, a, o, r)
                                   : tsb_eval(model, a, o, r);
            for (int c = 0; c < TSB_CHANNELS; ++c) io.rho[c][(soa ? 1 : 3) * j] = r[c];
            if (st != TSB_OK && first == TSB_OK) first = st;
        }
    }
    return first;
}

tsb_status tsb_eval_n(const tsb_model *model, size_t n, const tsb_vec3 *w_i,
                      const tsb_vec3 *w_o, double *rho)
{
    if (n == 0) return TSB_OK;
    if (!model || !w_i || !w_o || !rho) return TSB_ERR_NULL;
    return eval_batch(model, n, 0, w_i, w_o, NULL, NULL, rho, NULL);
}

tsb_status tsb_eval_soa(const tsb_model *model, size_t n, const double *const w_i[3],
                        const double *const w_o[3], double *const rho[TSB_CHANNELS])
{
    if (n == 0) return TSB_OK;
    if (!model || !w_i || !w_o || !rho) return TSB_ERR_NULL;
    for (int c = 0; c < 3; ++c)
        if (!w_i[c] || !w_o[c] || !rho[c]) return TSB_ERR_NULL;
    return eval_batch(model, n, 1, NULL, NULL, w_i, w_o, NULL, rho);
}

tsb_status tsb_sample_dir_n(const tsb_model *model, size_t n, const tsb_vec3 *w_i,
                            const double *u, tsb_vec3 *w_o, double *pdf,
                            double *rho)
{
    if (n == 0) return TSB_OK;
    if (!model || !w_i || !u || !w_o || !pdf || !rho) return TSB_ERR_NULL;
    tsb_status first = TSB_OK;
    int vector = model->path == TSB_PATH_VECTOR && tsb_model_check(model) == TSB_OK;
    kconst kc;
    tsb_lobes lm;
    kblock b;
    sampler_fn sampler = samplers[form_pick()];
    if (vector) {
        kconst_of(model, &kc);
        lm = model->lobes;
        /* c = 0 (D = 1, alpha uniform in sqrt) and no facet lobe: one at a
         * time */
        vector = lm.k2 > 0.0 && lm.spec;
    }
    for (size_t base = 0; base < n; base += BLOCK) {
        int nb = n - base < BLOCK ? (int)(n - base) : BLOCK;
        if (vector && sampler(&kc, &lm, nb, w_i + base, u + 3 * base, w_o + base,
                              pdf + base, &b, rho + 3 * base))
            continue;
        for (int j = 0; j < nb; ++j) {
            if (vector && b.ok[j]) continue;
            size_t p = base + (size_t)j;
            tsb_status st = tsb_sample_dir(model, w_i[p], u[3 * p], u[3 * p + 1],
                                           u[3 * p + 2], w_o + p, pdf + p, rho + 3 * p);
            if (st != TSB_OK && first == TSB_OK) first = st;
        }
    }
    return first;
}
