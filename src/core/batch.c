/* batch.c - tsb_eval_n: eq. (12) along the vector path for many pairs,
 * several at a time.
 *
 * Pairs go through in blocks of BLOCK, structure of arrays: one loop forms
 * the geometry of every pair of the block and D q (tsb_fast_pair, fast.h,
 * the fast path tsb_eval() itself takes first), one loop per distinct
 * (n, k) the Fresnel factor, one loop the sum rho_d + s F D q and the
 * check of each pair's error bound. The loops are written for the
 * vectorizer: no calls but sqrt and exp (glibc's libmvec has the vector
 * form of exp, declared here as an OpenMP simd function; -fopenmp-simd, no
 * threads; alpha is fast.h's own polynomial), no branches but selects.
 * The kernel is compiled for AVX-512, AVX2 and the baseline, and the
 * processor picks one at run time (target_clones).
 *
 * The vector exp is within 4 ulp, not within one as the scalar one; the
 * bound of fast.h allows for that. Every pair the fast path does not hold
 * for (its bound above TSB_FAST_TOL, or a place that needs the careful
 * path: a direction near the horizon or below ~1e-100 or above ~1e100 in
 * length, |w_i + w_o| < 0.1, D near the bottom of the range, q near
 * overflow) is evaluated again along the careful path. */
#include "core.h"

#include <math.h>
#include <string.h>

/* libmvec's vector exp (glibc >= 2.22);
 * glibc's own header declares it only under -ffast-math. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(TSB_OPENMP_SIMD)
__attribute__((simd("notinbranch"))) double exp(double);
#endif

#include "fast.h"

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(TSB_NO_CLONES)
#define TSB_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define TSB_CLONES
#endif

#if defined(_OPENMP) || defined(TSB_OPENMP_SIMD)
#define TSB_SIMD _Pragma("omp simd")
#else
#define TSB_SIMD
#endif

#define BLOCK 128

/* What the kernel needs of the model, flat. */
typedef struct kconst {
    double k2;                 /* (c per radian)^2                      */
    int masking, diffuse, fresnel;
    int src[TSB_CHANNELS];     /* fresnel_src                           */
    int fast_f[TSB_CHANNELS];  /* tsb_fast_fresnel_ok                   */
    double n[TSB_CHANNELS], k[TSB_CHANNELS];
    double s[TSB_CHANNELS], rho_d[TSB_CHANNELS];
} kconst;

/* One block's intermediate values. */
typedef struct kblock {
    double cos_d[BLOCK];
    double dq[BLOCK];          /* D q                                    */
    double err[BLOCK];         /* bound on the difference from careful  */
    double F[TSB_CHANNELS][BLOCK];
    double err_F[TSB_CHANNELS][BLOCK]; /* F's bound (tsb_fast_fresnel)   */
    double rho[TSB_CHANNELS][BLOCK];
    /* 64-bit flags, as wide as the doubles they are selected with, so that
     * the vector code does not pack and unpack masks */
    long long ok[BLOCK];       /* 1: the fast path holds; 0: careful    */
    long long zero[BLOCK];     /* 1: below the horizon, rho = 0         */
} kblock;

/* Pair j of the block: its geometry and D q into b. */
TSB_FAST_INLINE void geometry(const kconst *kc, const tsb_vec3 *wi,
                              const tsb_vec3 *wo, kblock *b, int j)
{
    double cos_d, dq, err;
    int below;
    int good = tsb_fast_pair(kc->k2, kc->masking, 0, wi[j].x, wi[j].y, wi[j].z,
                             wo[j].x, wo[j].y, wo[j].z, &cos_d, &dq, &err, &below);
    b->cos_d[j] = good ? cos_d : 1.0;
    b->dq[j] = good ? dq : 0.0;
    b->err[j] = err;
    b->ok[j] = good;
    b->zero[j] = below;
}

TSB_CLONES
static void kernel(const kconst *kc, int nb, const tsb_vec3 *wi,
                   const tsb_vec3 *wo, kblock *b, double *rho)
{
    TSB_SIMD
    for (int j = 0; j < nb; ++j) geometry(kc, wi, wo, b, j);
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
    for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
        const double *F = b->F[kc->src[ch]], *ef = b->err_F[kc->src[ch]];
        const double s = kc->s[ch], rd = kc->diffuse ? kc->rho_d[ch] : 0.0;
        TSB_SIMD
        for (int j = 0; j < nb; ++j) {
            double spec = s * F[j] * b->dq[j];
            double v = rd + spec;
            double err = spec * (b->err[j] + ef[j]);
            long long ok = b->ok[j] & (v <= 1e300) & (err <= TSB_FAST_TOL * v);
            b->ok[j] = ok | b->zero[j];
            b->rho[ch][j] = b->zero[j] ? 0.0 : v;
        }
    }
    for (int j = 0; j < nb; ++j) { /* back to the caller's layout */
        rho[3 * j] = b->rho[0][j];
        rho[3 * j + 1] = b->rho[1][j];
        rho[3 * j + 2] = b->rho[2][j];
    }
}

tsb_status tsb_eval_n(const tsb_model *model, size_t n, const tsb_vec3 *w_i,
                      const tsb_vec3 *w_o, double *rho)
{
    if (n == 0) return TSB_OK;
    if (!model || !w_i || !w_o || !rho) return TSB_ERR_NULL;
    tsb_status first = TSB_OK;
    if (model->path != TSB_PATH_VECTOR || tsb_model_check(model) != TSB_OK) {
        for (size_t j = 0; j < n; ++j) {
            tsb_status st = tsb_eval(model, w_i[j], w_o[j], rho + 3 * j);
            if (st != TSB_OK && first == TSB_OK) first = st;
        }
        return first;
    }
    kconst kc;
    double kr = model->mat.c / TSB_DEG;
    kc.k2 = kr * kr;
    kc.masking = (model->mat.effects & TSB_EFFECT_MASKING) != 0;
    kc.diffuse = (model->mat.effects & TSB_EFFECT_DIFFUSE) != 0;
    kc.fresnel = (model->mat.effects & TSB_EFFECT_FRESNEL) != 0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        kc.src[c] = model->fresnel_src[c];
        kc.fast_f[c] = tsb_fast_fresnel_ok(model->mat.n[c], model->mat.k[c]);
        kc.n[c] = model->mat.n[c];
        kc.k[c] = model->mat.k[c];
        kc.s[c] = model->mat.s[c];
        kc.rho_d[c] = model->mat.rho_d[c];
    }
    kblock b;
    for (size_t base = 0; base < n; base += BLOCK) {
        int nb = n - base < BLOCK ? (int)(n - base) : BLOCK;
        kernel(&kc, nb, w_i + base, w_o + base, &b, rho + 3 * base);
        for (int j = 0; j < nb; ++j) {
            if (b.ok[j]) continue;
            size_t p = base + (size_t)j;
            tsb_status st = tsb_eval_careful(model, w_i[p], w_o[p], rho + 3 * p);
            if (st != TSB_OK && first == TSB_OK) first = st;
        }
    }
    return first;
}
