/* pair.c - direction pairs: half vector, alpha, psi' (eq. 14 quantities
 * by vectors), from paper angles or from direction vectors.
 *
 * From angles, the sum s = w_i + w_o and the difference d = w_o - w_i are
 * formed with half-angle identities,
 *     sin th - sin psi = 2 cos((th+psi)/2) sin((th-psi)/2)
 *     cos th + cos psi = 2 cos((th+psi)/2) cos((th-psi)/2)
 *     cos th - cos psi = -2 sin((th+psi)/2) sin((th-psi)/2)
 *     1 - cos ph = 2 sin^2(ph/2),  1 + cos ph = 2 cos^2(ph/2)
 * so that grazing pairs (sin psi ~ sin th ~ 1) and the specular peak keep
 * all their digits (the naive half vector at psi = 89.999999 deg,
 * th = 89.9999 deg is wrong in the 5th digit). Then
 *     cos alpha = s_z / |s|,  sin alpha = |s_xy| / |s|,
 *     psi' = atan2(|d|, |s|)  (half the angle between w_i and w_o).
 *
 * Beside it, the paper's own path to the same angles, eq. (14), which the
 * paper path of the model and the long double reference use.
 *
 * Compiled twice (real.h): in double, the library's own functions, and with
 * TSB_REAL_LD in long double, the reference (names ending in _ld).
 */
#include "core.h"

#include <math.h>
#include <string.h>

#ifndef TSB_REAL_LD
/* The stable path: the pair from vectors. */
static double norm3(const double v[3])
{
    /* hypot keeps tiny vectors (w_i ~ -w_o) from underflowing. */
    return hypot(hypot(v[0], v[1]), v[2]);
}

void tsb_pair_finish(const double s[3], const double d[3], double cos_i,
                     double cos_o, tsb_pair *p)
{
    memset(p, 0, sizeof *p);
    double ls = norm3(s);
    if (!(cos_i > 0.0) || !(cos_o >= 0.0) || !(ls > 0.0))
        return; /* below the horizon: every field 0 */
    double lxy = hypot(s[0], s[1]);
    double ld = norm3(d);
    double r = hypot(ls, ld);           /* 2 in exact arithmetic */
    p->cos_i = cos_i;
    p->cos_o = cos_o;
    p->cos_h = s[2] / ls;
    p->sin_h = lxy / ls;
    p->alpha_deg = atan2(lxy, s[2]) / TSB_DEG;
    p->cos_d = ls / r;
    p->sin_d = ld / r;
    p->above = 1;
}

tsb_status tsb_pair_from_angles(double psi_deg, double theta_deg,
                                double phi_deg, tsb_pair *pair)
{
    if (!pair) return TSB_ERR_NULL;
    tsb_canon a;
    tsb_status st = tsb_canon_angles(psi_deg, theta_deg, phi_deg, &a);
    if (st != TSB_OK) return st;
    double s[3], d[3];
    /* s_x = sin th cos ph - sin psi; d_x = sin th cos ph + sin psi: each is
     * rewritten where it would cancel. */
    if (a.cf >= 0.0)
        s[0] = 2.0 * a.cm * a.sh - 2.0 * a.st * a.sf2;
    else
        s[0] = a.st * a.cf - a.sp;
    if (a.cf <= 0.0)
        d[0] = -2.0 * a.cm * a.sh + 2.0 * a.st * a.cf2;
    else
        d[0] = a.st * a.cf + a.sp;
    s[1] = d[1] = a.st * a.sf;
    s[2] = 2.0 * a.cm * a.ch;
    d[2] = -2.0 * a.sm * a.sh;
    tsb_pair_finish(s, d, a.cp, a.ct, pair);
    return TSB_OK;
}

int tsb_unit_vector(tsb_vec3 v, double out[3])
{
    /* sqrt of the sum of squares where that cannot overflow or lose digits
     * to underflow (the common case, and 4 times cheaper), hypot beyond */
    double ss = v.x * v.x + v.y * v.y + v.z * v.z;
    double l = ss > 1e-280 && ss < 1e280 ? sqrt(ss) : hypot(hypot(v.x, v.y), v.z);
    if (!isfinite(l) || !(l > 0.0)) return 0;
    out[0] = v.x / l;
    out[1] = v.y / l;
    out[2] = v.z / l;
    return 1;
}

tsb_status tsb_pair_from_vectors(tsb_vec3 w_i, tsb_vec3 w_o, tsb_pair *pair)
{
    if (!pair) return TSB_ERR_NULL;
    double i[3], o[3], s[3], d[3];
    if (!tsb_unit_vector(w_i, i) || !tsb_unit_vector(w_o, o)) return TSB_ERR_DIRECTION;
    for (int c = 0; c < 3; ++c) {
        s[c] = i[c] + o[c];
        d[c] = o[c] - i[c];
    }
    tsb_pair_finish(s, d, i[2], o[2], pair);
    return TSB_OK;
}

tsb_status tsb_angles_from_vectors(tsb_vec3 w_i, tsb_vec3 w_o, double *psi_deg,
                                   double *theta_deg, double *phi_deg)
{
    if (!psi_deg || !theta_deg || !phi_deg) return TSB_ERR_NULL;
    double i[3], o[3];
    if (!tsb_unit_vector(w_i, i) || !tsb_unit_vector(w_o, o)) return TSB_ERR_DIRECTION;
    double li = hypot(i[0], i[1]), lo = hypot(o[0], o[1]);
    *psi_deg = atan2(li, i[2]) / TSB_DEG;
    *theta_deg = atan2(lo, o[2]) / TSB_DEG;
    /* The forward side is opposite the source's azimuth; at normal
     * incidence it is +x. */
    double fx = 1.0, fy = 0.0;
    if (li > 0.0) { fx = -i[0] / li; fy = -i[1] / li; }
    *phi_deg = lo > 0.0 ? atan2(fx * o[1] - fy * o[0], fx * o[0] + fy * o[1]) / TSB_DEG
                        : 0.0;
    return TSB_OK;
}
#endif /* !TSB_REAL_LD */

/* The paper's path: the spherical triangle of reflection, eq. (14).
 *
 * The paper gives, for the triangle Z (normal), Q (source), T (viewer) and
 * V (facet normal, the bisector of QT):
 *     psi'  = 1/2 acos[cos th cos psi - sin th sin psi cos ph]
 *     alpha = acos[cos psi cos psi' + sin psi sin psi' cos beta_1]
 *     psi_p = atan[cos beta_2 tan psi],  th_p = psi_p + 2 alpha
 *     beta_1 = asin[sin ph sin th / sin 2psi']
 *     beta_2 = pi - asin[sin beta_1 sin psi' / sin alpha]
 * Taken literally the principal-value asin puts beta_1 and beta_2 in the
 * wrong quadrant for part of the hemisphere (psi = 75, ph = 150 deg gives the
 * wrong alpha), and the acos forms lose digits near 0. Here every angle
 * comes from atan2 of its sine and cosine, both taken from the same laws of
 * sines and cosines the paper used:
 *   sin^2 psi' = sin^2((th-psi)/2) + sin th sin psi cos^2(ph/2)
 *   cos^2 psi' = cos^2((th+psi)/2) + sin th sin psi sin^2(ph/2)
 *   beta_1 = atan2(sin ph sin th, cos th sin psi + cos psi sin th cos ph)
 *   sin^2(alpha/2) = sin^2((psi-psi')/2) + sin psi sin psi' sin^2(beta_1/2)
 *                                                       (haversine law)
 *   gamma  = angle QZV = atan2(sin beta_1 sin psi',
 *                              sin psi cos psi' - cos psi sin psi' cos beta_1)
 *   beta_2 = pi - gamma (the azimuth of the facet normal)
 * The projections onto the plane of z and the facet normal follow: psi_p =
 * atan2(sin psi |cos beta_2|, cos psi) >= 0, and th_p = psi_p + 2 alpha with
 * alpha signed by the side of the facet normal, as in Fig. 3(b). */
tsb_status RNAME(tsb_paper_angles_canon)(const RNAME(tsb_canon) *a,
                                         RNAME(tsb_paper_angles) *out)
{
    REAL sst = a->st * a->sp;

    /* psi' (eq. 14a). */
    REAL s2 = a->sh * a->sh + sst * a->cf2;
    REAL c2 = a->cm * a->cm + sst * a->sf2;
    REAL rs2 = RFN(sqrt)(s2), rc2 = RFN(sqrt)(c2), r2 = RFN(hypot)(rs2, rc2);
    REAL psi_d = RFN(atan2)(rs2, rc2);
    /* sin and cos from the same two numbers, not from the angle: near
     * 90 deg cos(psi') of the angle would lose its relative digits */
    REAL sd = rs2 / r2, cd = rc2 / r2;

    /* beta_1 (eq. 14e): cos th sin psi + cos psi sin th cos ph without
     * cancellation, as sin(psi+th) - 2 cos psi sin th sin^2(ph/2) or
     * sin(psi-th) + 2 cos psi sin th cos^2(ph/2). */
    REAL bx = a->cf >= RLIT(0.0)
        ? RLIT(2.0) * a->sm * a->cm - RLIT(2.0) * a->cp * a->st * a->sf2
        : -RLIT(2.0) * a->sh * a->ch + RLIT(2.0) * a->cp * a->st * a->cf2;
    REAL by = a->sf * a->st;
    REAL beta1 = (bx == RLIT(0.0) && by == RLIT(0.0)) ? RLIT(0.0) : RFN(atan2)(by, bx);
    REAL sb1 = RFN(sin)(RLIT(0.5) * beta1);

    /* alpha (eq. 14b), haversine form. */
    REAL psi = a->psi * (REAL_PI / RLIT(180.0));
    /* sin and cos of psi - psi' from the sines and cosines: where psi and
     * psi' both near 90 deg their difference as angles keeps only an
     * absolute ulp of pi/2 */
    REAL sdiff = a->sp * cd - a->cp * sd, cdiff = a->cp * cd + a->sp * sd;
    REAL shalf = sdiff / RFN(sqrt)(RLIT(2.0) * (RLIT(1.0) + cdiff));
    REAL hav = shalf * shalf + a->sp * sd * sb1 * sb1;
    REAL alpha = RLIT(2.0) * RFN(asin)(RFN(sqrt)(hav < RLIT(1.0) ? hav : RLIT(1.0)));

    /* gamma = pi - beta_2 (eq. 14f), from the laws of sines and cosines in
     * the triangle Z Q V; the cosine part written as
     * sin(psi - psi') + 2 cos psi sin psi' sin^2(beta_1/2). */
    REAL gy = RFN(sin)(beta1) * sd;
    REAL gx = sdiff + RLIT(2.0) * a->cp * sd * sb1 * sb1;
    REAL gr = RFN(hypot)(gx, gy);
    REAL cos_g = RLIT(1.0), sin_g = RLIT(0.0);  /* alpha = 0: any plane; take ph's */
    if (gr > RLIT(0.0)) { cos_g = gx / gr; sin_g = gy / gr; }
    REAL beta2 = REAL_PI - RFN(atan2)(sin_g, cos_g);
    REAL cos_b2 = -cos_g;

    /* Projections (eq. 14c). */
    REAL py = a->sp * RFN(fabs)(cos_b2), pr = RFN(hypot)(py, a->cp);
    REAL psi_p = RFN(atan2)(py, a->cp);
    REAL sign = cos_b2 >= RLIT(0.0) ? RLIT(1.0) : -RLIT(1.0);
    REAL theta_p = psi_p + RLIT(2.0) * sign * alpha;
    /* their cosines from the same quantities, not from the angles: near
     * 90 deg cos(angle) would lose the relative digits G needs */
    REAL cpp = pr > RLIT(0.0) ? a->cp / pr : RLIT(1.0);
    REAL spp = pr > RLIT(0.0) ? py / pr : RLIT(0.0);
    REAL sa = RFN(sin)(alpha), ca = RFN(cos)(alpha);
    REAL ctp = cpp * (RLIT(1.0) - RLIT(2.0) * sa * sa) - spp * sign * RLIT(2.0) * sa * ca;
    /* |w_o projected on the plane (z, h)|: w_o . u' = sin th cos(ph - beta_2)
     * and cos(ph - beta_2) = -cos ph cos gamma + sin ph sin gamma. */
    REAL cpb = -a->cf * cos_g + a->sf * sin_g;
    REAL proj = RFN(hypot)(a->ct, a->st * cpb);

    out->psi = psi;
    out->psi_d = psi_d;
    out->alpha = alpha;
    out->beta1 = beta1;
    out->beta2 = beta2;
    out->psi_p = psi_p;
    out->theta_p = theta_p;
    out->proj_o = proj;
    out->cos_psi_d = cd;
    out->cos_psi_p = cpp;
    out->cos_theta_p = RFN(fabs)(ctp);
    return TSB_OK;
}

#ifndef TSB_REAL_LD
tsb_status tsb_paper_angles_deg(double psi_deg, double theta_deg,
                                double phi_deg, tsb_paper_angles *out)
{
    if (!out) return TSB_ERR_NULL;
    tsb_canon a;
    tsb_status st = tsb_canon_angles(psi_deg, theta_deg, phi_deg, &a);
    if (st != TSB_OK) return st;
    return tsb_paper_angles_canon(&a, out);
}
#endif
