/* batch.c - tsb_eval_n: eq. (12) along the vector path for many pairs,
 * several at a time.
 *
 * Pairs go through in blocks of BLOCK, structure of arrays: one loop forms
 * the geometry of every pair of the block (unit vectors, half vector,
 * alpha, psi', q = G / (cos psi cos th), D q), one loop per distinct (n, k)
 * the Fresnel factor (the body of tsb_fresnel itself, fresnel.h), one loop
 * the sum rho_d + s F D q. The loops are written for the vectorizer: no
 * calls but sqrt, atan2 and exp (glibc's libmvec has their vector forms,
 * declared here as OpenMP simd functions; -fopenmp-simd, no threads), no
 * branches but selects. The kernel is compiled for AVX-512, AVX2 and the
 * baseline, and the processor picks one at run time (target_clones).
 *
 * The vector forms of atan2 and exp are within 4 ulp, not within one as
 * the scalar ones, and alpha's error reaches D multiplied by 2 (c alpha)^2.
 * So each pair carries an estimate of its difference from tsb_eval, and
 * every pair whose estimate exceeds 2e-14 relative in a channel, or that
 * needs tsb_eval's care (a direction near the horizon or below ~1e-100 or
 * above ~1e100 in length, |w_i + w_o| < 0.1, D near the bottom of the range,
 * q near overflow, masking off at grazing), is evaluated again by tsb_eval
 * itself. */
#include "core.h"
#include "fresnel.h"

#include <math.h>
#include <string.h>

/* libmvec's vector variants (glibc >= 2.22 for exp, 2.35 for atan2);
 * glibc's own header declares them only under -ffast-math. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(TSB_OPENMP_SIMD)
__attribute__((simd("notinbranch"))) double exp(double);
__attribute__((simd("notinbranch"))) double atan2(double, double);
#endif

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

#define BLOCK 256

/* What the kernel needs of the model, flat. */
typedef struct kconst {
    double c;                  /* per degree                            */
    int masking, diffuse, fresnel;
    int src[TSB_CHANNELS];     /* fresnel_src                           */
    double n[TSB_CHANNELS], k[TSB_CHANNELS];
    double s[TSB_CHANNELS], rho_d[TSB_CHANNELS];
} kconst;

/* One block's intermediate values. */
typedef struct kblock {
    double v[6][BLOCK];        /* w_i x, y, z, w_o x, y, z               */
    double cos_d[BLOCK];
    double dq[BLOCK];          /* D q                                    */
    double err[BLOCK];         /* relative difference from tsb_eval      */
    double F[TSB_CHANNELS][BLOCK];
    int ok[BLOCK];             /* 1: the fast path holds; 0: tsb_eval   */
    int zero[BLOCK];           /* 1: below the horizon, rho = 0         */
} kblock;

TSB_CLONES
static void kernel(const kconst *kc, int nb, const tsb_vec3 *wi,
                   const tsb_vec3 *wo, kblock *b, double *rho)
{
    const double c = kc->c, tiny = 1e-100, big = 1e100;
    const double k2 = (c / TSB_DEG) * (c / TSB_DEG); /* k per radian, squared */
    const int masking = kc->masking;
    for (int j = 0; j < nb; ++j) { /* to structure of arrays */
        b->v[0][j] = wi[j].x;
        b->v[1][j] = wi[j].y;
        b->v[2][j] = wi[j].z;
        b->v[3][j] = wo[j].x;
        b->v[4][j] = wo[j].y;
        b->v[5][j] = wo[j].z;
    }
    /* & not &&: no branches, so that the loop vectorizes */
    TSB_SIMD
    for (int j = 0; j < nb; ++j) {
        double ix = b->v[0][j], iy = b->v[1][j], iz = b->v[2][j];
        double ox = b->v[3][j], oy = b->v[4][j], oz = b->v[5][j];
        double li = sqrt(ix * ix + iy * iy + iz * iz);
        double lo = sqrt(ox * ox + oy * oy + oz * oz);
        int good = (li > tiny) & (li < big) & (lo > tiny) & (lo < big);
        ix /= li; iy /= li; iz /= li;
        ox /= lo; oy /= lo; oz /= lo;
        int below = good & ((iz < -tiny) | (oz < -tiny));
        good = good & (iz > tiny) & (oz > tiny);
        double sx = ix + ox, sy = iy + oy, sz = iz + oz;
        double dx = ox - ix, dy = oy - iy, dz = oz - iz;
        double ss = sx * sx + sy * sy + sz * sz;
        double sxy = sx * sx + sy * sy;
        double dd = dx * dx + dy * dy + dz * dz;
        /* w_i ~ -w_o: s cancels, and the last bits of the unit vectors (sqrt
         * here, hypot in tsb_eval) become relative errors of |s| */
        good = good & (ss > 0.01);
        double ls = sqrt(ss), lxy = sqrt(sxy), r = sqrt(ss + dd);
        double cos_h = sz / ls, cos_d = ls / r;
        double alpha_deg = atan2(lxy, sz) / TSB_DEG;
        double lo_c = iz < oz ? iz : oz, hi_c = iz < oz ? oz : iz;
        double m = 2.0 * cos_h / cos_d;
        double q = masking ? (m * lo_c >= 1.0 ? 1.0 / lo_c : m) / hi_c
                           : 1.0 / lo_c / hi_c;
        double t = c * alpha_deg, t2 = t * t;
        good = good & (t2 < 600.0) & (q < 1e290);
        double D = exp(-t2);
        b->cos_d[j] = good ? cos_d : 1.0;
        b->dq[j] = good ? D * q : 0.0;
        /* the estimated relative difference from tsb_eval of the specular
         * term: a few ulp in q, F and exp; alpha's own few ulp times 2 t^2
         * in D; and the last bits of the unit vectors (sqrt here, hypot
         * there), which reach s = w_i + w_o as an absolute error and alpha
         * as ~8e-16 / |s| radians, that is 2 k^2 alpha 8e-16 / |s| in D */
        b->err[j] = 2e-15 + 1e-15 / ls + 1e-15 * t2 +
                    1.6e-15 * k2 * (alpha_deg * TSB_DEG) / ls;
        b->ok[j] = good;
        b->zero[j] = below;
    }
    for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
        if (kc->src[ch] != ch) continue;
        double *F = b->F[ch];
        if (!kc->fresnel) {
            for (int j = 0; j < nb; ++j) F[j] = 1.0;
            continue;
        }
        const double n = kc->n[ch], k = kc->k[ch];
        if (n == 1.0 && k == 0.0) {
            for (int j = 0; j < nb; ++j) F[j] = 0.0;
            continue;
        }
        TSB_SIMD
        for (int j = 0; j < nb; ++j) F[j] = tsb_fresnel_inline(b->cos_d[j], n, k);
    }
    for (int ch = 0; ch < TSB_CHANNELS; ++ch) {
        const double *F = b->F[kc->src[ch]];
        const double s = kc->s[ch], rd = kc->diffuse ? kc->rho_d[ch] : 0.0;
        TSB_SIMD
        for (int j = 0; j < nb; ++j) {
            double spec = s * F[j] * b->dq[j];
            double v = rd + spec;
            double err = spec * b->err[j];
            int ok = b->ok[j] & (v <= 1e300) & (err <= 2e-14 * v);
            b->ok[j] = ok | b->zero[j];
            rho[3 * j + ch] = b->zero[j] ? 0.0 : v;
        }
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
    kc.c = model->mat.c;
    kc.masking = (model->mat.effects & TSB_EFFECT_MASKING) != 0;
    kc.diffuse = (model->mat.effects & TSB_EFFECT_DIFFUSE) != 0;
    kc.fresnel = (model->mat.effects & TSB_EFFECT_FRESNEL) != 0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        kc.src[c] = model->fresnel_src[c];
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
            tsb_status st = tsb_eval(model, w_i[p], w_o[p], rho + 3 * p);
            if (st != TSB_OK && first == TSB_OK) first = st;
        }
    }
    return first;
}
