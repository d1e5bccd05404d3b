/* geometry.c - direction pairs: half vector, alpha, psi' (eq. 14 quantities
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
 *     psi' = atan2(|d|, |s|)  (half the angle between w_i and w_o). */
#include "geometry.h"
#include "internal.h"

#include <math.h>
#include <string.h>

#include "real_double.h"
#include "canon.inc"
#include "real_undef.h"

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

static int unit(tsb_vec3 v, double out[3])
{
    double l = hypot(hypot(v.x, v.y), v.z);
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
    if (!unit(w_i, i) || !unit(w_o, o)) return TSB_ERR_DIRECTION;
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
    if (!unit(w_i, i) || !unit(w_o, o)) return TSB_ERR_DIRECTION;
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
