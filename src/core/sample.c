/* sample.c - importance sampling of eq. (12): tsb_sample_dir() draws w_o for a
 * given w_i, tsb_pdf() gives the density of what it draws. The two sit
 * side by side (as in Mitsuba 3's microfacet.h) so that their agreement can
 * be read on one screen; tests/core/test_sample.c holds them together with a
 * chi-square test.
 *
 * Two lobes, mixed:
 *
 *   facet lobe (on when some s > 0): the facet normal h is drawn from a
 *     proposal close to D(alpha) sin(alpha) d(alpha), with k = c 180 / pi
 *     (c per degree, k per radian, so D = exp(-k^2 alpha^2)):
 *         p(alpha) = 2 k^2 alpha exp(-k^2 alpha^2) / T   on [0, pi/2],
 *         T = 1 - exp(-K),  K = k^2 (pi/2)^2,
 *     whose CDF (1 - exp(-k^2 alpha^2)) / T inverts in closed form,
 *         alpha = sqrt(-log1p(-u T)) / k       (alpha = pi/2 sqrt(u), c = 0),
 *     and phi_h = 2 pi u uniform. Per unit solid angle of h that is
 *         p_h(h) = p(alpha) / (2 pi sin alpha)
 *                = 4 / pi^3 (K / T) D(alpha) (alpha / sin alpha),
 *     exactly (K / T -> 1 as c -> 0). w_o = 2 (w_i . h) h - w_i, and the
 *     Jacobian of h -> w_o is 1 / (4 |w_o . h|), with |w_o . h| =
 *     |w_i + w_o| / 2 for unit vectors. Reflection about h and about -h give
 *     the same w_o, so the density of w_o is p_h of whichever of
 *     +-(w_i + w_o) points up: every w_o (also below the horizon, where
 *     rho = 0) comes from exactly one sampled h.
 *   cosine lobe (on with the diffuse effect and some rho_d > 0; also the
 *     only lobe when rho is 0 everywhere): cos(th) / pi on the upper
 *     hemisphere.
 *
 * Lobe weights follow a cheap estimate of each lobe's albedo at this w_i:
 * 4 Z mean(s) F(cos psi; mean n, mean k) for the facets (the normalized form
 * with G = 1 and F at the mirror's facet angle, by Schlick's approximation
 * F0 + (1 - F0) (1 - cos psi)^5), pi mean(rho_d) for the
 * diffuse term, clamped to [0.1, 0.9] when both are on (G and the masking-off
 * divergence near grazing are not in the estimate). The weights depend on
 * the model and w_i only, and sample and pdf compute them with the same
 * function, so they change the variance, never the density. */
#include "core.h"
#include "fast.h"

#include <math.h>

/* The mixture for one model and w_i: probability of the facet lobe. */
typedef struct lobes {
    double p_spec;   /* in [0, 1]                                       */
    double k2;       /* k^2, per radian^2 (0: D = 1)                    */
    double T;        /* 1 - exp(-K)                                     */
    double KT;       /* K / T                                           */
} lobes;

TSB_FAST_INLINE void lobes_of(const tsb_model *m, double cos_i, lobes *l)
{
    int spec = 0, diff = 0;
    double ms = 0.0, md = 0.0, mn = 0.0, mk = 0.0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        ms += m->mat.s[c];
        md += m->mat.rho_d[c];
        mn += m->mat.n[c];
        mk += m->mat.k[c];
        if (m->mat.s[c] > 0.0) spec = 1;
    }
    if ((m->mat.effects & TSB_EFFECT_DIFFUSE) && md > 0.0) diff = 1;
    if (spec && diff) {
        /* F at the mirror's facet angle by Schlick's form from the mean
         * index: an estimate for a weight, one division */
        double F = 1.0;
        if (m->mat.effects & TSB_EFFECT_FRESNEL) {
            double n = mn / TSB_CHANNELS, k = mk / TSB_CHANNELS, x = 1.0 - cos_i;
            double F0 = ((n - 1.0) * (n - 1.0) + k * k) / ((n + 1.0) * (n + 1.0) + k * k);
            F = F0 + (1.0 - F0) * (x * x) * (x * x) * x;
        }
        double ws = 4.0 * m->norm * ms * F, wd = TSB_PI * md;
        double p = ws / (ws + wd);
        l->p_spec = !(p >= 0.1) ? 0.1 : (p > 0.9 ? 0.9 : p);
    } else {
        l->p_spec = spec ? 1.0 : 0.0;
    }
    double k = m->mat.c / TSB_DEG;
    double K = k * k * (0.25 * TSB_PI * TSB_PI);
    l->k2 = k * k;
    if (K > 0.0) {
        /* 1 - exp(-K) loses nothing for K > 1 and costs less than expm1 */
        l->T = K > 1.0 ? 1.0 - exp(-K) : -expm1(-K);
        l->KT = K / l->T;
    } else {
        l->k2 = 0.0;
        l->T = 0.0;
        l->KT = 1.0;
    }
}

/* What the density computed of the pair, for rho (tsb_sample_dir): set
 * when the facet lobe is on and both directions are above 1e-100 with
 * |w_i + w_o|^2 > 0.01 (fast.h's conditions). */
typedef struct pair_geom {
    int ok;
    double ss, sz, ls, alpha, D;
} pair_geom;

/* The density of the mixture at unit w_o (whole sphere), times scale (1,
 * except for the test hook). Floored at DBL_MIN where the facet lobe can
 * reach w_o, so that pdf > 0 wherever a sample can land. g (if not NULL)
 * receives the facet geometry. */
TSB_FAST_INLINE double mixture_pdf(const lobes *l, const double i[3],
                          const double o[3], pair_geom *g)
{
    double pd = 0.0, ps = 0.0;
    if (g) g->ok = 0;
    if (l->p_spec < 1.0 && o[2] > 0.0) pd = o[2] / TSB_PI;
    if (l->p_spec > 0.0) {
        double s[3] = { i[0] + o[0], i[1] + o[1], i[2] + o[2] };
        double sxy = s[0] * s[0] + s[1] * s[1], ss = sxy + s[2] * s[2];
        double ls, lxy;
        if (ss > 1e-280) {
            ls = sqrt(ss);
            lxy = sqrt(sxy);
        } else { /* w_o ~ -w_i: keep the tiny sum from underflowing */
            ls = hypot(hypot(s[0], s[1]), s[2]);
            lxy = hypot(s[0], s[1]);
        }
        if (ls > 0.0) {
            double alpha = tsb_fast_alpha(lxy, fabs(s[2])); /* of the upward h */
            double D = exp(-l->k2 * alpha * alpha);
            /* p_h / (4 |w_o . h|) = p_h / (2 |s|), with alpha / sin(alpha) =
             * alpha |s| / |s_xy|: one division */
            double C = 4.0 / (TSB_PI * TSB_PI * TSB_PI) * l->KT * D;
            ps = lxy > 0.0 ? C * alpha / (2.0 * lxy) : C / (2.0 * ls);
            if (!(ps >= DBL_MIN)) ps = DBL_MIN;
            if (!(ps <= DBL_MAX)) ps = DBL_MAX;
            if (g && i[2] > 1e-100 && o[2] > 1e-100 && ss > 0.01) {
                g->ok = 1;
                g->ss = ss;
                g->sz = s[2];
                g->ls = ls;
                g->alpha = alpha;
                g->D = D;
            }
        }
    }
    return l->p_spec * ps + (1.0 - l->p_spec) * pd;
}

/* rho at the sampled pair from the density's geometry, along fast.h's
 * path (tsb_eval()'s first path, on the same quantities): 1 when its bound
 * holds, else 0 (the caller asks tsb_eval()). */
TSB_FAST_INLINE int rho_of_geom(const tsb_model *m, const lobes *l, const double i[3],
                       const double o[3], const pair_geom *g,
                       double rho[TSB_CHANNELS])
{
    if (!g->ok) return 0;
    double t2 = l->k2 * g->alpha * g->alpha;
    int masking = (m->mat.effects & TSB_EFFECT_MASKING) != 0;
    double inv_ss;
    double q = tsb_fast_q(masking, i[2], o[2], g->sz, g->ss, &inv_ss);
    if (!(t2 < 600.0) || !(q < 1e290)) return 0;
    double err = tsb_fast_err(l->k2, g->alpha, t2, g->ls * inv_ss);
    return tsb_fast_channels(m, 0.5 * g->ls, g->D * q, err, rho);
}

/* sin a and cos a for |a| <= pi/2 by their Taylor series to a^23 and a^22
 * (the first term left out is below 2e-17 there): the range needs none of
 * libm's argument reduction, and the two sincos calls were 15% of a
 * sample. */
TSB_FAST_INLINE void sincos_half(double a, double *s, double *c)
{
    double x = a * a;
    *c = 1.0 + x * (-1.0 / 2 + x * (1.0 / 24 + x * (-1.0 / 720 + x * (1.0 / 40320 +
         x * (-1.0 / 3628800 + x * (1.0 / 479001600 + x * (-1.0 / 87178291200.0 +
         x * (1.0 / 20922789888000.0 + x * (-1.0 / 6402373705728000.0 +
         x * (1.0 / 2432902008176640000.0 + x * (-1.0 / 1.1240007277776077e21)))))))))));
    *s = a * (1.0 + x * (-1.0 / 6 + x * (1.0 / 120 + x * (-1.0 / 5040 + x * (1.0 / 362880 +
         x * (-1.0 / 39916800 + x * (1.0 / 6227020800.0 + x * (-1.0 / 1307674368000.0 +
         x * (1.0 / 355687428096000.0 + x * (-1.0 / 121645100408832000.0 +
         x * (1.0 / 51090942171709440000.0 + x * (-1.0 / 2.585201673888498e22))))))))))));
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

/* The facet lobe: h from (u2, u3), w_o its reflection of w_i. */
TSB_FAST_INLINE void sample_facet(const lobes *l, const double i[3], double u2,
                         double u3, double o[3])
{
    double alpha;
    if (l->k2 > 0.0)
        alpha = sqrt(-log1p(-u2 * l->T) / l->k2);
    else
        alpha = 0.5 * TSB_PI * sqrt(u2);
    if (!(alpha <= 0.5 * TSB_PI)) alpha = 0.5 * TSB_PI;
    double sa, ca, sp, cp;
    sincos_half(alpha, &sa, &ca);
    sincos_turn(u3, &sp, &cp);
    double h[3] = { sa * cp, sa * sp, ca };
    double d = i[0] * h[0] + i[1] * h[1] + i[2] * h[2];
    for (int c = 0; c < 3; ++c) o[c] = 2.0 * d * h[c] - i[c];
}

/* The cosine lobe. u2 < 1, so cos th > 0. */
TSB_FAST_INLINE void sample_cosine(double u2, double u3, double o[3])
{
    double r = sqrt(u2), sp, cp;
    sincos_turn(u3, &sp, &cp);
    o[0] = r * cp;
    o[1] = r * sp;
    o[2] = sqrt(1.0 - u2);
}

/* u in [0, 1] (1 is taken as the largest double below 1), else 0. */
TSB_FAST_INLINE int unit_u(double u, double *out)
{
    if (!(u >= 0.0 && u <= 1.0)) return 0;
    *out = u < 1.0 ? u : 1.0 - 0x1p-53;
    return 1;
}

/* tsb_sample_pdf_scaled and tsb_sample_dir are written once each (the
 * _body functions) and compiled in two forms (fast.h's TSB_DISPATCH): with
 * FMA, a * b + c fused, and the baseline; one pair at a time waits on the
 * chains of the series and polynomials. Both entry points pick the same
 * form, so that a sample's pdf is tsb_pdf's. */
TSB_FAST_INLINE tsb_status pdf_body(const tsb_model *m, tsb_vec3 w_i, tsb_vec3 w_o,
                                    double scale, double *pdf)
{
    if (!m || !pdf) return TSB_ERR_NULL;
    *pdf = 0.0;
    if (tsb_model_check(m) != TSB_OK) return TSB_ERR_RANGE;
    double i[3], o[3];
    if (!tsb_fast_unit(w_i, i) || !tsb_fast_unit(w_o, o)) return TSB_ERR_DIRECTION;
    if (!(i[2] > 0.0)) return TSB_ERR_RANGE;
    lobes l;
    lobes_of(m, i[2], &l);
    *pdf = scale * mixture_pdf(&l, i, o, NULL);
    return TSB_OK;
}

TSB_FAST_INLINE tsb_status sample_body(const tsb_model *m, tsb_vec3 w_i, double u1,
                                       double u2, double u3, tsb_vec3 *w_o,
                                       double *pdf, double rho[TSB_CHANNELS])
{
    if (!m || !w_o || !pdf || !rho) return TSB_ERR_NULL;
    w_o->x = w_o->y = w_o->z = 0.0;
    *pdf = 0.0;
    rho[0] = rho[1] = rho[2] = 0.0;
    if (tsb_model_check(m) != TSB_OK) return TSB_ERR_RANGE;
    double i[3], o[3];
    if (!tsb_fast_unit(w_i, i)) return TSB_ERR_DIRECTION;
    if (!(i[2] > 0.0)) return TSB_ERR_RANGE;
    if (!unit_u(u1, &u1) || !unit_u(u2, &u2) || !unit_u(u3, &u3))
        return TSB_ERR_RANGE;
    lobes l;
    lobes_of(m, i[2], &l);
    if (u1 < l.p_spec)
        sample_facet(&l, i, u2, u3, o);
    else
        sample_cosine(u2, u3, o);
    tsb_vec3 v = { o[0], o[1], o[2] };
    if (!tsb_fast_unit(v, o)) { /* cannot happen: |w_o| = 1 to rounding */
        o[0] = o[1] = 0.0;
        o[2] = 1.0;
    }
    w_o->x = o[0];
    w_o->y = o[1];
    w_o->z = o[2];
    pair_geom g;
    *pdf = mixture_pdf(&l, i, o, &g);
    if (!(o[2] >= 0.0)) return TSB_OK; /* below the horizon: rho = 0 */
    if (rho_of_geom(m, &l, i, o, &g, rho)) return TSB_OK;
    /* the caller's w_i, not its unit vector here: near w_i = -w_o the
     * value hangs on the last bits of the normalization, which must be
     * tsb_eval()'s own. Where the density formed the facet geometry the
     * fast path has had its try (its conditions are the same): the careful
     * path at once. */
    return l.p_spec > 0.0 ? tsb_eval_careful(m, w_i, *w_o, rho)
                          : tsb_eval(m, w_i, *w_o, rho);
}

#ifdef TSB_DISPATCH
#define TSB_FMA_FORM __attribute__((target("fma"), optimize("fp-contract=fast")))
TSB_FMA_FORM static tsb_status pdf_fma(const tsb_model *m, tsb_vec3 w_i, tsb_vec3 w_o,
                                       double scale, double *pdf)
{
    return pdf_body(m, w_i, w_o, scale, pdf);
}

TSB_FMA_FORM static tsb_status sample_fma(const tsb_model *m, tsb_vec3 w_i,
                                          double u1, double u2, double u3,
                                          tsb_vec3 *w_o, double *pdf,
                                          double rho[TSB_CHANNELS])
{
    return sample_body(m, w_i, u1, u2, u3, w_o, pdf, rho);
}
#endif

tsb_status tsb_sample_pdf_scaled(const tsb_model *m, tsb_vec3 w_i, tsb_vec3 w_o,
                                 double scale, double *pdf)
{
#ifdef TSB_DISPATCH
    if (TSB_HAS_FMA()) return pdf_fma(m, w_i, w_o, scale, pdf);
#endif
    return pdf_body(m, w_i, w_o, scale, pdf);
}

tsb_status tsb_pdf(const tsb_model *m, tsb_vec3 w_i, tsb_vec3 w_o, double *pdf)
{
    return tsb_sample_pdf_scaled(m, w_i, w_o, 1.0, pdf);
}

tsb_status tsb_sample_dir(const tsb_model *m, tsb_vec3 w_i, double u1, double u2,
                          double u3, tsb_vec3 *w_o, double *pdf,
                          double rho[TSB_CHANNELS])
{
#ifdef TSB_DISPATCH
    if (TSB_HAS_FMA()) return sample_fma(m, w_i, u1, u2, u3, w_o, pdf, rho);
#endif
    return sample_body(m, w_i, u1, u2, u3, w_o, pdf, rho);
}
