/* model.c - the absolute BRDF of eq. (12), the ratio of eq. (23), and the
 * effects that switch its terms.
 *
 *     rho = rho_d + s F(psi') [G / (cos psi cos th)] D(alpha)
 *
 * G / (cos psi cos th) is one quantity q, never G then a division, so that
 * th = 90 deg gives the finite limit of eq. (22), 2 cos(alpha) / cos(psi')
 * over cos psi. Along the vector path, with m = 2 cos(alpha) / cos(psi') and
 * lo, hi the smaller and larger of cos psi, cos th,
 *     G = min(1, m lo)  =>  q = 1 / (lo hi) if m lo >= 1, else m / hi. */
#include "core.h"
#include "fast.h"
#include "sample.h"

#include <float.h>
#include <math.h>
#include <string.h>

tsb_status tsb_model_init(tsb_model *model, const tsb_material *material,
                          tsb_path path)
{
    if (!model || !material) return TSB_ERR_NULL;
    tsb_status st = tsb_material_check(material);
    if (st != TSB_OK) return st;
    if (path != TSB_PATH_VECTOR && path != TSB_PATH_PAPER) return TSB_ERR_RANGE;
    memset(model, 0, sizeof *model);
    model->mat = *material;
    model->path = path;
    model->norm = tsb_facet_norm(material->c);
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        model->fresnel_src[c] = c;
        for (int p = 0; p < c; ++p) {
            if (material->n[p] == material->n[c] &&
                material->k[p] == material->k[c]) {
                model->fresnel_src[c] = p;
                break;
            }
        }
        /* the fast path's table of F, for each distinct index that reflects */
        if (model->fresnel_src[c] == c && (material->effects & TSB_EFFECT_FRESNEL))
            tsb_fresnel_table_fit(material->n[c], material->k[c], &model->fresnel[c]);
    }
    tsb_lobes_of(model, &model->lobes);
    return TSB_OK;
}

tsb_status tsb_model_check(const tsb_model *m)
{
    if (tsb_material_check(&m->mat) != TSB_OK) return TSB_ERR_RANGE;
    return tsb_model_indices_ok(m) ? TSB_OK : TSB_ERR_RANGE;
}

double tsb_model_q(const tsb_model *m, const tsb_pair *p, int *divergent)
{
    int div;
    double q = 0.0;
    if (p->above) {
        double lo = p->cos_i < p->cos_o ? p->cos_i : p->cos_o;
        double hi = p->cos_i < p->cos_o ? p->cos_o : p->cos_i;
        q = tsb_q_of(lo, hi, 2.0 * p->cos_h / p->cos_d,
                     (m->mat.effects & TSB_EFFECT_MASKING) != 0, &div);
    } else {
        div = 0;
    }
    if (divergent) *divergent = div;
    return q;
}

double tsb_model_fresnel(const tsb_model *m, int ch, double cos_d)
{
    if (!(m->mat.effects & TSB_EFFECT_FRESNEL)) return 1.0;
    return tsb_fresnel(cos_d, m->mat.n[ch], m->mat.k[ch]);
}

void tsb_model_fresnel3(const tsb_model *m, double cos_d,
                        double F[TSB_CHANNELS])
{
    /* 0 <= fresnel_src[c] <= c (tsb_model_init), so F[src] is set before it
     * is read; written so that the compiler sees it too. */
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        int src = m->fresnel_src[c];
        F[c] = (src >= 0 && src < c) ? F[src] : tsb_model_fresnel(m, c, cos_d);
    }
}

int tsb_model_combine(const tsb_model *m, const double F[TSB_CHANNELS],
                      double D, double q, double rho[TSB_CHANNELS])
{
    int diffuse = (m->mat.effects & TSB_EFFECT_DIFFUSE) != 0, over = 0;
    double dq = D * q;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        double sf = m->mat.s[c] * F[c];
        /* D q first: D may be near the bottom of the range (1e-307 at
         * c alpha = 26.6) while q is large near grazing; F D alone could
         * underflow to a subnormal and lose the digits of a normal rho */
        double v = (diffuse ? m->mat.rho_d[c] : 0.0) + sf * dq;
        /* beyond the range (D q = inf with s F > 0, or the sum): the
         * largest double, said by the status (TSB_ERR_OVERFLOW) */
        if (!(v <= DBL_MAX) || (sf > 0.0 && !(dq <= DBL_MAX))) {
            v = DBL_MAX;
            over = 1;
        }
        rho[c] = v;
    }
    return over;
}

double tsb_log_q(double lo, double hi, double m, int masking)
{
    if (masking && m * lo < 1.0) return log(m) - log(hi);
    return -log(lo) - log(hi);
}

/* q along the paper path, from eq. (14) angles and Table I:
 * G / cos th = (G / cos th_p) / |w_o projected on the plane (z, h)|. */
static double paper_q(const tsb_model *m, double psi, double theta,
                      double phi, const tsb_pair *p, int *divergent)
{
    if (!(m->mat.effects & TSB_EFFECT_MASKING)) return tsb_model_q(m, p, divergent);
    *divergent = 0;
    tsb_paper_angles a;
    if (tsb_paper_angles_deg(psi, theta, phi, &a) != TSB_OK || !p->above) return 0.0;
    return tsb_q_table1(&a, p->cos_i, NULL);
}

/* D q of eq. (12), in range: where D itself is subnormal (c alpha > 26.6
 * degrees) but q is large (directions within ~1e-6 deg of the horizon) the
 * product is a normal number that D alone cannot carry the digits of; and
 * where q overflows (both cosines below ~1e-154) the product may still be
 * an ordinary number, or +inf, which tsb_model_combine turns into DBL_MAX
 * and TSB_ERR_OVERFLOW. Both through log q. */
static double d_times_q(const tsb_model *m, const tsb_pair *p, double D, double q)
{
    if (q <= DBL_MAX && (D >= DBL_MIN || !(q > 1.0))) return D * q;
    double t = m->mat.c * p->alpha_deg, lq;
    if (q <= DBL_MAX) {
        lq = log(q);
    } else {
        double lo = p->cos_i < p->cos_o ? p->cos_i : p->cos_o;
        double hi = p->cos_i < p->cos_o ? p->cos_o : p->cos_i;
        lq = tsb_log_q(lo, hi, 2.0 * p->cos_h / p->cos_d,
                       (m->mat.effects & TSB_EFFECT_MASKING) != 0);
    }
    return exp(lq - t * t);
}

/* Everything after the pair: the terms and their sum. */
static tsb_status eval_terms(const tsb_model *m, const tsb_pair *p, double q,
                             int divergent, tsb_terms *t)
{
    memset(t, 0, sizeof *t);
    t->G = (m->mat.effects & TSB_EFFECT_MASKING) ? tsb_g_vector(p) : 1.0;
    if (divergent) return TSB_ERR_DIVERGENT;
    if (!p->above) {
        for (int c = 0; c < TSB_CHANNELS; ++c) t->F[c] = 1.0;
        return TSB_OK;
    }
    tsb_model_fresnel3(m, p->cos_d, t->F);
    t->D = tsb_facet_D(m->mat.c, p->alpha_deg);
    t->g_over_cos = q <= DBL_MAX ? q : DBL_MAX;
    if (tsb_model_combine(m, t->F, d_times_q(m, p, t->D, q), 1.0, t->rho))
        return TSB_ERR_OVERFLOW;
    return TSB_OK;
}

tsb_status tsb_eval_terms(const tsb_model *model, const tsb_pair *pair,
                          tsb_terms *terms)
{
    if (!model || !pair || !terms) return TSB_ERR_NULL;
    int divergent;
    double q = tsb_model_q(model, pair, &divergent);
    return eval_terms(model, pair, q, divergent, terms);
}

tsb_status tsb_eval_pair(const tsb_model *model, const tsb_pair *pair,
                         double rho[TSB_CHANNELS])
{
    if (!model || !pair || !rho) return TSB_ERR_NULL;
    int divergent;
    double q = tsb_model_q(model, pair, &divergent);
    if (divergent || !pair->above) {
        rho[0] = rho[1] = rho[2] = 0.0;
        return divergent ? TSB_ERR_DIVERGENT : TSB_OK;
    }
    double F[TSB_CHANNELS];
    tsb_model_fresnel3(model, pair->cos_d, F);
    double D = tsb_facet_D(model->mat.c, pair->alpha_deg);
    if (tsb_model_combine(model, F, d_times_q(model, pair, D, q), 1.0, rho))
        return TSB_ERR_OVERFLOW;
    return TSB_OK;
}

/* The pair and q of paper angles along the model's path. */
static tsb_status deg_pair(const tsb_model *m, double psi, double theta,
                           double phi, tsb_pair *p, double *q, int *divergent)
{
    tsb_status st = tsb_pair_from_angles(psi, theta, phi, p);
    if (st != TSB_OK) return st;
    *q = m->path == TSB_PATH_PAPER ? paper_q(m, psi, theta, phi, p, divergent)
                                   : tsb_model_q(m, p, divergent);
    return TSB_OK;
}

tsb_status tsb_eval_deg(const tsb_model *model, double psi_deg,
                        double theta_deg, double phi_deg,
                        double rho[TSB_CHANNELS])
{
    if (!model || !rho) return TSB_ERR_NULL;
    rho[0] = rho[1] = rho[2] = 0.0;
    tsb_pair p;
    double q;
    int divergent;
    tsb_status st = deg_pair(model, psi_deg, theta_deg, phi_deg, &p, &q, &divergent);
    if (st != TSB_OK) return st;
    tsb_terms t;
    st = eval_terms(model, &p, q, divergent, &t);
    memcpy(rho, t.rho, sizeof t.rho);
    return st;
}

tsb_status tsb_eval_careful(const tsb_model *model, tsb_vec3 w_i, tsb_vec3 w_o,
                            double rho[TSB_CHANNELS])
{
    if (!model || !rho) return TSB_ERR_NULL;
    rho[0] = rho[1] = rho[2] = 0.0;
    if (model->path == TSB_PATH_PAPER) {
        double psi, theta, phi;
        tsb_status st = tsb_angles_from_vectors(w_i, w_o, &psi, &theta, &phi);
        if (st != TSB_OK) return st;
        return tsb_eval_deg(model, psi, theta, phi, rho);
    }
    tsb_pair p;
    tsb_status st = tsb_pair_from_vectors(w_i, w_o, &p);
    if (st != TSB_OK) return st;
    return tsb_eval_pair(model, &p, rho);
}

/* The fast path of fast.h for one pair: 1 when it holds (rho set), else
 * 0 (rho untouched). */
TSB_FAST_INLINE int eval_fast(const tsb_model *m, double ix, double iy, double iz,
                              double ox, double oy, double oz,
                              double rho[TSB_CHANNELS])
{
    double kr = m->mat.c / TSB_DEG, cos_d, dq, err;
    int below;
    if (!tsb_fast_pair(kr * kr, (m->mat.effects & TSB_EFFECT_MASKING) != 0,
                       TSB_FAST_ONE, ix, iy, iz, ox, oy, oz, &cos_d, &dq, &err, &below)) {
        if (!below) return 0;
        rho[0] = rho[1] = rho[2] = 0.0;
        return 1;
    }
    return tsb_fast_channels(m, cos_d, dq, err, rho);
}

/* eval_fast in two forms (fast.h's TSB_DISPATCH): with FMA, a * b + c
 * fused (the polynomials of alpha and F are chains of them, and one pair
 * at a time waits on each), and the baseline. The components go as six
 * doubles, in registers: a tsb_vec3 by value goes through memory, and its
 * copy for the call, 16 bytes read where 8 were written, stalled the store
 * forwarding (tsb_eval was ~10% slower). */
#ifdef TSB_DISPATCH
TSB_FMA_FORM static int eval_fast_fma(const tsb_model *m, double ix, double iy,
                                      double iz, double ox, double oy, double oz,
                                      double rho[TSB_CHANNELS])
{
    return eval_fast(m, ix, iy, iz, ox, oy, oz, rho);
}
#endif

#if defined(__GNUC__)
__attribute__((noinline)) /* as careful_way, below */
#endif
static int eval_fast_base(const tsb_model *m, double ix, double iy, double iz,
                          double ox, double oy, double oz, double rho[TSB_CHANNELS])
{
    return eval_fast(m, ix, iy, iz, ox, oy, oz, rho);
}

/* tsb_eval_careful, not inlined into tsb_eval: its frame (six saved
 * registers, 300 bytes of stack) would be every call's (tsb_eval was 4%
 * slower). */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static tsb_status careful_way(const tsb_model *model, tsb_vec3 w_i, tsb_vec3 w_o,
                              double rho[TSB_CHANNELS])
{
    return tsb_eval_careful(model, w_i, w_o, rho);
}

tsb_status tsb_eval(const tsb_model *model, tsb_vec3 w_i, tsb_vec3 w_o,
                    double rho[TSB_CHANNELS])
{
    if (!model || !rho) return TSB_ERR_NULL;
    if (model->path == TSB_PATH_VECTOR) {
#ifdef TSB_DISPATCH
        int held = TSB_HAS_FMA()
                       ? eval_fast_fma(model, w_i.x, w_i.y, w_i.z, w_o.x, w_o.y, w_o.z, rho)
                       : eval_fast_base(model, w_i.x, w_i.y, w_i.z, w_o.x, w_o.y, w_o.z, rho);
#else
        int held = eval_fast_base(model, w_i.x, w_i.y, w_i.z, w_o.x, w_o.y, w_o.z, rho);
#endif
        if (held) return TSB_OK;
    }
    return careful_way(model, w_i, w_o, rho);
}

tsb_status tsb_eval_ratio_deg(const tsb_model *model, double psi_deg,
                              double theta_deg, double phi_deg,
                              double ratio[TSB_CHANNELS])
{
    if (!model || !ratio) return TSB_ERR_NULL;
    ratio[0] = ratio[1] = ratio[2] = 0.0;
    if (!isfinite(psi_deg) || !isfinite(theta_deg) || !isfinite(phi_deg))
        return TSB_ERR_RANGE;
    tsb_canon a;
    tsb_canon_angles(psi_deg, 0.0, 0.0, &a);
    if (!(a.cp > 0.0)) return TSB_ERR_RANGE;
    double rho[TSB_CHANNELS], ref[TSB_CHANNELS];
    tsb_status st = tsb_eval_deg(model, a.psi, a.psi, 0.0, ref);
    if (st != TSB_OK) return st;
    st = tsb_eval_deg(model, psi_deg, theta_deg, phi_deg, rho);
    if (st != TSB_OK) return st;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        if (!(ref[c] > 0.0)) {
            ratio[0] = ratio[1] = ratio[2] = 0.0;
            return TSB_ERR_DIVERGENT;
        }
        ratio[c] = rho[c] / ref[c]; /* eq. (23) */
    }
    return TSB_OK;
}

tsb_status tsb_g_over_cos_deg(tsb_path path, double psi_deg, double theta_deg,
                              double phi_deg, double *value)
{
    if (!value) return TSB_ERR_NULL;
    *value = 0.0;
    tsb_model m;
    tsb_material mat;
    memset(&mat, 0, sizeof mat);
    mat.n[0] = mat.n[1] = mat.n[2] = 1.0;
    mat.effects = TSB_EFFECT_MASKING;
    tsb_status st = tsb_model_init(&m, &mat, path);
    if (st != TSB_OK) return st;
    tsb_pair p;
    double q;
    int divergent;
    st = deg_pair(&m, psi_deg, theta_deg, phi_deg, &p, &q, &divergent);
    if (st != TSB_OK) return st;
    *value = q * p.cos_i; /* G / cos th */
    return TSB_OK;
}
