/* sample.h - the sampler's formulas (internal), written once and inline:
 * tsb_sample_dir() and tsb_pdf() take them one pair at a time (sample.c,
 * whose header comment derives them), tsb_sample_dir_n() several at a
 * time (batch.c, whose loops the compiler vectorizes). single = 1 is the
 * one-pair form (libm's exp and log, faster there); 0 the vector form
 * (fast.h's inline polynomials, no calls). */
#ifndef TSB_SAMPLE_H
#define TSB_SAMPLE_H

#include "core.h"
#include "fast.h"

#include <math.h>

/* What the lobe weights need of the model (its w_i-independent part):
 * the model's lobes (tsb_lobes, tsbrdf.h), which tsb_model_init() fills
 * once, so that no sample pays for its exp and divisions. */
TSB_FAST_INLINE void tsb_lobes_of(const tsb_model *m, tsb_lobes *lm)
{
    double ms = 0.0, md = 0.0, mn = 0.0, mk = 0.0;
    lm->spec = 0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        ms += m->mat.s[c];
        md += m->mat.rho_d[c];
        mn += m->mat.n[c];
        mk += m->mat.k[c];
        if (m->mat.s[c] > 0.0) lm->spec = 1;
    }
    lm->diff = (m->mat.effects & TSB_EFFECT_DIFFUSE) && md > 0.0;
    lm->fresnel = (m->mat.effects & TSB_EFFECT_FRESNEL) != 0;
    /* F at the mirror's facet angle by Schlick's form from the mean index:
     * an estimate for a weight */
    double n = mn / TSB_CHANNELS, k = mk / TSB_CHANNELS;
    lm->F0 = ((n - 1.0) * (n - 1.0) + k * k) / ((n + 1.0) * (n + 1.0) + k * k);
    lm->ws0 = 4.0 * m->norm * ms;
    lm->wd = TSB_PI * md;
    double kr = m->mat.c / TSB_DEG;
    double K = kr * kr * (0.25 * TSB_PI * TSB_PI);
    lm->k2 = kr * kr;
    lm->inv_k = 1.0 / kr;
    if (K > 0.0) {
        /* 1 - exp(-K) loses nothing for K > 1 and costs less than expm1 */
        lm->T = K > 1.0 ? 1.0 - exp(-K) : -expm1(-K);
        lm->KT = K / lm->T;
    } else {
        lm->k2 = 0.0;
        lm->inv_k = 0.0;
        lm->T = 0.0;
        lm->KT = 1.0;
    }
}

/* The facet lobe's probability at cos psi = cos_i: the two albedo
 * estimates' ratio, clamped to [0.1, 0.9], when both lobes are on (both),
 * with Schlick's F when fres. both and fres are lm's, as arguments so that
 * the batch loop can be written once for each (GCC 12 does not vectorize
 * a select on a condition that is the same for every lane). */
TSB_FAST_INLINE double lobe_weight_as(const tsb_lobes *lm, double cos_i, int both,
                                      int fres)
{
    if (!both) return lm->spec ? 1.0 : 0.0;
    double x = 1.0 - cos_i;
    double F = fres ? lm->F0 + (1.0 - lm->F0) * (x * x) * (x * x) * x : 1.0;
    double ws = lm->ws0 * F;
    double p = ws / (ws + lm->wd);
    return !(p >= 0.1) ? 0.1 : (p > 0.9 ? 0.9 : p);
}

TSB_FAST_INLINE double lobe_weight(const tsb_lobes *lm, double cos_i)
{
    return lobe_weight_as(lm, cos_i, lm->spec && lm->diff, lm->fresnel);
}

/* sin a and cos a for |a| <= pi/2 by their Taylor series to a^23 and a^22
 * (the first term left out is below 2e-17 there): the range needs none of
 * libm's argument reduction, and the two sincos calls were 15% of a
 * sample. By Estrin's scheme (tsb_fast_estrin10): tsb_sample_dir 3%
 * faster for paper-al than by Horner's (A/B in one process, Zen 5),
 * within 3.1 ulp of sin and 3.5 2^-53 of cos (Horner's: 2.8 and 2.1). */
TSB_FAST_INLINE void sincos_half(double a, double *s, double *c)
{
    /* the terms from x = a^2 on, over x: cos = 1 + x C(x), sin = a (1 + x S(x)) */
    static const double C[11] = {
        -1.0 / 2, 1.0 / 24, -1.0 / 720, 1.0 / 40320, -1.0 / 3628800,
        1.0 / 479001600, -1.0 / 87178291200.0, 1.0 / 20922789888000.0,
        -1.0 / 6402373705728000.0, 1.0 / 2432902008176640000.0,
        -1.0 / 1.1240007277776077e21
    };
    static const double S[11] = {
        -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880, -1.0 / 39916800,
        1.0 / 6227020800.0, -1.0 / 1307674368000.0, 1.0 / 355687428096000.0,
        -1.0 / 121645100408832000.0, 1.0 / 51090942171709440000.0,
        -1.0 / 2.585201673888498e22
    };
    double x = a * a, x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    *c = 1.0 + x * tsb_fast_estrin10(x, x2, x4, x8, C);
    *s = a + a * (x * tsb_fast_estrin10(x, x2, x4, x8, S));
}

/* sin and cos of phi = 2 pi u, u in [0, 1): of b = pi u - pi/2 in
 * [-pi/2, pi/2), then sin(pi u) = cos b, cos(pi u) = -sin b and the double
 * angle. */
TSB_FAST_INLINE void sincos_turn(double u, double *s, double *c)
{
    double sb, cb;
    sincos_half(TSB_PI * u - 0.5 * TSB_PI, &sb, &cb);
    double sh = cb, ch = -sb; /* of pi u */
    *s = 2.0 * sh * ch;
    *c = (ch - sh) * (ch + sh);
}

/* log1p(x) for -1 < x <= 0 as log(1 + x) less the rounding of 1 + x
 * over 1 + x (as tsb_fast_log1p has it): libm's log is table-driven and
 * short, its log1p a long chain that one sample at a time waits on. */
TSB_FAST_INLINE double sample_log1p(double x)
{
    double u = 1.0 + x;
    return log(u) - ((u - 1.0) - x) / u;
}

/* The facet normal's alpha from u2 (the closed-form inverse of its CDF).
 * The vector form (single = 0) is for k2 > 0 only. */
TSB_FAST_INLINE double facet_alpha(const tsb_lobes *lm, double u2, int single)
{
    double alpha;
    if (!single || lm->k2 > 0.0) {
        double x = -u2 * lm->T;
        /* times 1 / k, not a division by k^2 under the root: one pair at a
         * time waits on this chain */
        alpha = sqrt(-(single ? sample_log1p(x) : tsb_fast_log1p(x))) * lm->inv_k;
    } else {
        alpha = 0.5 * TSB_PI * sqrt(u2);
    }
    return !(alpha <= 0.5 * TSB_PI) ? 0.5 * TSB_PI : alpha;
}

/* The facet lobe's w_o: the mirror of w_i about h = (sin alpha cos phi,
 * sin alpha sin phi, cos alpha). Components apart, so that the batch loop
 * vectorizes. Returns w_i . h. */
TSB_FAST_INLINE double facet_dir(double ix, double iy, double iz, double sa,
                               double ca, double sp, double cp, double *ox,
                               double *oy, double *oz)
{
    double hx = sa * cp, hy = sa * sp, hz = ca;
    double d = ix * hx + iy * hy + iz * hz;
    *ox = 2.0 * d * hx - ix;
    *oy = 2.0 * d * hy - iy;
    *oz = 2.0 * d * hz - iz;
    return d;
}

/* The cosine lobe's w_o. u2 < 1, so cos th > 0. */
TSB_FAST_INLINE void cosine_dir(double u2, double sp, double cp, double *ox,
                                double *oy, double *oz)
{
    double r = sqrt(u2);
    *ox = r * cp;
    *oy = r * sp;
    *oz = sqrt(1.0 - u2);
}

/* The facet lobe's density p_h / (4 |w_o . h|), p_h = 4 / pi^3 K / T D
 * alpha / sin(alpha) per unit solid angle of h, from D = D(alpha) and
 * alpha / sin(alpha) / (4 |w_o . h|) given as num / den; floored at
 * DBL_MIN and capped at DBL_MAX. For both ways to it below. */
TSB_FAST_INLINE double facet_density_of(double KT, double D, double num, double den)
{
    double ps = 4.0 / (TSB_PI * TSB_PI * TSB_PI) * KT * D * num / den;
    ps = !(ps >= DBL_MIN) ? DBL_MIN : ps;
    return !(ps <= DBL_MAX) ? DBL_MAX : ps;
}

/* The facet lobe's density at w_o from s = w_i + w_o (|s| = ls > 0,
 * |s_xy| = lxy, |s_z| = sz): |w_o . h| = |s| / 2, and alpha / sin(alpha)
 * = alpha |s| / |s_xy| (one division). *alpha and *D (D(alpha)) for
 * rho. */
TSB_FAST_INLINE double facet_density(double k2, double KT, double lxy, double ls,
                                     double sz, int single, double *alpha,
                                     double *D)
{
    double a = tsb_fast_alpha(lxy, sz); /* of the upward h */
    double t2 = k2 * a * a;
    double d = single ? exp(-t2) : (t2 <= 708.0 ? tsb_fast_exp(t2) : 0.0);
    *alpha = a;
    *D = d;
    return facet_density_of(KT, d, lxy > 0.0 ? a : 1.0, 2.0 * (lxy > 0.0 ? lxy : ls));
}

/* The same density from the facet normal the sample drew: alpha, sin
 * alpha = sa and ad = |w_i . h| = |w_i + w_o| / 2, with D = D(alpha):
 * p_h / (4 ad), alpha / sin(alpha) as alpha / sa. No square root and no
 * arc tangent (tsb_sample_dir, where the geometry is well-conditioned). */
TSB_FAST_INLINE double facet_density_h(double KT, double alpha, double sa, double D,
                                       double ad)
{
    return facet_density_of(KT, D, sa > 0.0 ? alpha : 1.0, 4.0 * ad * (sa > 0.0 ? sa : 1.0));
}

/* u in [0, 1] (1 is taken as the largest double below 1), else 0. */
TSB_FAST_INLINE int unit_u(double u, double *out)
{
    int ok = u >= 0.0 && u <= 1.0;
    *out = u < 1.0 ? u : 1.0 - 0x1p-53;
    return ok;
}

#endif
