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
 *     rho = 0) comes from exactly one sampled h. tsb_sample_dir() takes a
 *     facet sample's density from the h it drew, where that is
 *     well-conditioned (facet_pdf_h), and tsb_pdf() from w_o: the same to
 *     1e-13 relative.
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
#include "sample.h"

#include <math.h>

/* The mixture for one model and w_i: probability of the facet lobe. */
typedef struct lobes {
    const tsb_lobes *m; /* the model's part (tsbrdf.h)                    */
    double p_spec; /* in [0, 1]                                           */
} lobes;

TSB_FAST_INLINE void lobes_of(const tsb_model *m, double cos_i, lobes *l)
{
    l->m = &m->lobes;
    l->p_spec = lobe_weight(l->m, cos_i);
}

/* What the density computed of the pair, for rho (tsb_sample_dir): set
 * when the facet lobe is on and both directions are above 1e-100 with
 * |w_i + w_o|^2 > 0.01 (fast.h's conditions). */
typedef struct pair_geom {
    int ok;
    double ss, sz, ls, alpha, D;
    double err; /* added to fast.h's bound (from h: its sin and cos's few ulp) */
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
            double alpha, D;
            ps = facet_density(l->m->k2, l->m->KT, lxy, ls, fabs(s[2]), 1, &alpha, &D);
            if (g && i[2] > 1e-100 && o[2] > 1e-100 && ss > 0.01) {
                g->ok = 1;
                g->ss = ss;
                g->sz = s[2];
                g->ls = ls;
                g->alpha = alpha;
                g->D = D;
                g->err = 0.0;
            }
        }
    }
    return l->p_spec * ps + (1.0 - l->p_spec) * pd;
}

/* rho at the sampled pair from the density's geometry, along fast.h's
 * path (tsb_eval()'s first path, on the same quantities): 1 when its bound
 * holds, else 0 (the caller asks tsb_eval()). */
TSB_FAST_INLINE int rho_of_geom(const tsb_model *m, const lobes *l,
                                const double i[3], const double o[3],
                                const pair_geom *g, double rho[TSB_CHANNELS])
{
    if (!g->ok) return 0;
    double t2 = l->m->k2 * g->alpha * g->alpha;
    int masking = (m->mat.effects & TSB_EFFECT_MASKING) != 0;
    double inv_ss;
    double q = tsb_fast_q(masking, i[2], o[2], g->sz, g->ss, &inv_ss);
    if (!(t2 < 600.0) || !(q < 1e290)) return 0;
    double err = tsb_fast_err(l->m->k2, g->alpha, t2, g->ls * inv_ss) + g->err;
    return tsb_fast_channels(m, 0.5 * g->ls, g->D * q, err, rho);
}

/* The facet normal a sample drew: alpha, sin alpha, w_i . h. */
typedef struct facet_draw {
    double alpha, sa, d;
} facet_draw;

/* The facet lobe: h from (u2, u3), w_o its reflection of w_i. */
TSB_FAST_INLINE void sample_facet(const lobes *l, const double i[3], double u2,
                                  double u3, double o[3], facet_draw *f)
{
    double sa, ca, sp, cp;
    f->alpha = facet_alpha(l->m, u2, 1);
    sincos_half(f->alpha, &sa, &ca);
    sincos_turn(u3, &sp, &cp);
    f->sa = sa;
    f->d = facet_dir(i[0], i[1], i[2], sa, ca, sp, cp, &o[0], &o[1], &o[2]);
}

/* The mixture's density at the w_o a facet sample drew, from its h
 * (facet_density_h), and the geometry of rho in *g, where that is
 * well-conditioned: ad = |w_i . h| > 0.05 (fast.h's |w_i + w_o|^2 >
 * 0.01) and k^2 alpha <= 30 ad, so that the density differs from
 * tsb_pdf()'s at the rounded w_o by less than 7e-14 relative (D's slope
 * 2 k^2 alpha times the angle by which the drawn h and the returned w_o
 * differ: sin and cos's 7e-16, and w_o's rounding, 4e-16 / ad). 0 where
 * not (the caller goes the general way). */
TSB_FAST_INLINE int facet_pdf_h(const lobes *l, const double i[3], const double o[3],
                                const facet_draw *f, double *pdf, pair_geom *g)
{
    double ad = fabs(f->d);
    if (!(ad > 0.05) || !(l->m->k2 * f->alpha <= 30.0 * ad)) return 0;
    double t2 = l->m->k2 * f->alpha * f->alpha, D = exp(-t2);
    double ps = facet_density_h(l->m->KT, f->alpha, f->sa, D, ad);
    double pd = l->p_spec < 1.0 && o[2] > 0.0 ? o[2] / TSB_PI : 0.0;
    *pdf = l->p_spec * ps + (1.0 - l->p_spec) * pd;
    g->ok = i[2] > 1e-100 && o[2] > 1e-100;
    g->ss = 4.0 * ad * ad;
    g->sz = i[2] + o[2];
    g->ls = 2.0 * ad;
    g->alpha = f->alpha;
    g->D = D;
    g->err = 1.6e-15 * l->m->k2 * f->alpha; /* h's angle, 7e-16 off alpha */
    return 1;
}

/* The mixture's density at any w_o drawn, the general way: w_o as drawn
 * (unit to rounding; normalized once more it cost 4-6% of a sample) into
 * *w_o, and o made its unit vector as tsb_pdf() takes it, since near w_o =
 * -w_i the density hangs on the last bits of o. pdf is then tsb_pdf()'s
 * but for its last bit where GCC fuses the density's products differently
 * in the two (1 ulp in 8% of samples; the density out of line and shared
 * gave the same bits at 11% of a sample). */
TSB_FAST_INLINE void general_pdf(const lobes *l, const double i[3], double o[3],
                                 tsb_vec3 *w_o, double *pdf, pair_geom *g)
{
    tsb_vec3 v = { o[0], o[1], o[2] };
    if (!tsb_fast_unit(v, o)) { /* cannot happen: |w_o| = 1 to rounding */
        v.x = v.y = o[0] = o[1] = 0.0;
        v.z = o[2] = 1.0;
    }
    *w_o = v;
    *pdf = mixture_pdf(l, i, o, g);
}

/* The cosine lobe. */
TSB_FAST_INLINE void sample_cosine(double u2, double u3, double o[3])
{
    double sp, cp;
    sincos_turn(u3, &sp, &cp);
    cosine_dir(u2, sp, cp, &o[0], &o[1], &o[2]);
}

/* tsb_sample_pdf_scaled and tsb_sample_dir are written once each (the
 * _body functions) and compiled in two forms (fast.h's TSB_DISPATCH): with
 * FMA, a * b + c fused, and the baseline; one pair at a time waits on the
 * chains of the series and polynomials. Both entry points pick the same
 * form, so that the two compute alike where they compute the same. The
 * vectors go by address: a
 * tsb_vec3 copied for the call stalls store forwarding (see model.c). */
TSB_FAST_INLINE tsb_status pdf_body(const tsb_model *m, const tsb_vec3 *w_i,
                                    const tsb_vec3 *w_o, double scale, double *pdf)
{
    if (!m || !pdf) return TSB_ERR_NULL;
    *pdf = 0.0;
    if (!tsb_model_indices_ok(m)) return TSB_ERR_RANGE;
    double i[3], o[3];
    if (!tsb_fast_unit(*w_i, i) || !tsb_fast_unit(*w_o, o)) return TSB_ERR_DIRECTION;
    if (!(i[2] > 0.0)) return TSB_ERR_RANGE;
    lobes l;
    lobes_of(m, i[2], &l);
    *pdf = scale * mixture_pdf(&l, i, o, NULL);
    return TSB_OK;
}

TSB_FAST_INLINE tsb_status sample_body(const tsb_model *m, const tsb_vec3 *w_i,
                                       double u1, double u2, double u3, tsb_vec3 *w_o,
                                       double *pdf, double rho[TSB_CHANNELS])
{
    if (!m || !w_o || !pdf || !rho) return TSB_ERR_NULL;
    w_o->x = w_o->y = w_o->z = 0.0;
    *pdf = 0.0;
    rho[0] = rho[1] = rho[2] = 0.0;
    if (!tsb_model_indices_ok(m)) return TSB_ERR_RANGE;
    double i[3], o[3];
    if (!tsb_fast_unit(*w_i, i)) return TSB_ERR_DIRECTION;
    if (!(i[2] > 0.0)) return TSB_ERR_RANGE;
    if (!unit_u(u1, &u1) || !unit_u(u2, &u2) || !unit_u(u3, &u3))
        return TSB_ERR_RANGE;
    lobes l;
    lobes_of(m, i[2], &l);
    facet_draw f;
    int facet = u1 < l.p_spec;
    if (facet)
        sample_facet(&l, i, u2, u3, o, &f);
    else
        sample_cosine(u2, u3, o);
    pair_geom g = { 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0 };
    if (facet && facet_pdf_h(&l, i, o, &f, pdf, &g)) {
        /* w_o as drawn, and pdf and rho from its h */
        w_o->x = o[0];
        w_o->y = o[1];
        w_o->z = o[2];
    } else {
        general_pdf(&l, i, o, w_o, pdf, &g);
    }
    if (!(o[2] >= 0.0)) return TSB_OK; /* below the horizon: rho = 0 */
    if (rho_of_geom(m, &l, i, o, &g, rho)) return TSB_OK;
    /* the caller's w_i, not its unit vector here: near w_i = -w_o the
     * value hangs on the last bits of the normalization, which must be
     * tsb_eval()'s own. Where the density formed the facet geometry the
     * fast path has had its try (its conditions are the same): the careful
     * path at once. */
    return l.p_spec > 0.0 ? tsb_eval_careful(m, *w_i, *w_o, rho)
                          : tsb_eval(m, *w_i, *w_o, rho);
}

#ifdef TSB_DISPATCH
TSB_FMA_FORM static tsb_status pdf_fma(const tsb_model *m, const tsb_vec3 *w_i,
                                       const tsb_vec3 *w_o, double scale, double *pdf)
{
    return pdf_body(m, w_i, w_o, scale, pdf);
}

TSB_FMA_FORM static tsb_status sample_fma(const tsb_model *m, const tsb_vec3 *w_i,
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
    if (TSB_HAS_FMA()) return pdf_fma(m, &w_i, &w_o, scale, pdf);
#endif
    return pdf_body(m, &w_i, &w_o, scale, pdf);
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
    if (TSB_HAS_FMA()) return sample_fma(m, &w_i, u1, u2, u3, w_o, pdf, rho);
#endif
    return sample_body(m, &w_i, u1, u2, u3, w_o, pdf, rho);
}
