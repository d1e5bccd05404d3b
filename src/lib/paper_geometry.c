/* paper_geometry.c - the spherical triangle of reflection, eq. (14).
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
#include "geometry.h"
#include "internal.h"

#include <math.h>

tsb_status tsb_paper_angles_deg(double psi_deg, double theta_deg,
                                double phi_deg, tsb_paper_angles *out)
{
    if (!out) return TSB_ERR_NULL;
    tsb_canon a;
    tsb_status st = tsb_canon_angles(psi_deg, theta_deg, phi_deg, &a);
    if (st != TSB_OK) return st;
    double sst = a.st * a.sp;

    /* psi' (eq. 14a). */
    double s2 = a.sh * a.sh + sst * a.cf2;
    double c2 = a.cm * a.cm + sst * a.sf2;
    double psi_d = atan2(sqrt(s2), sqrt(c2));
    double sd = sin(psi_d), cd = cos(psi_d);

    /* beta_1 (eq. 14e): cos th sin psi + cos psi sin th cos ph without
     * cancellation, as sin(psi+th) - 2 cos psi sin th sin^2(ph/2) or
     * sin(psi-th) + 2 cos psi sin th cos^2(ph/2). */
    double bx = a.cf >= 0.0
        ? 2.0 * a.sm * a.cm - 2.0 * a.cp * a.st * a.sf2
        : -2.0 * a.sh * a.ch + 2.0 * a.cp * a.st * a.cf2;
    double by = a.sf * a.st;
    double beta1 = (bx == 0.0 && by == 0.0) ? 0.0 : atan2(by, bx);
    double sb1 = sin(0.5 * beta1);

    /* alpha (eq. 14b), haversine form. */
    double psi = a.psi * TSB_DEG;
    double shalf = sin(0.5 * (psi - psi_d));
    double hav = shalf * shalf + a.sp * sd * sb1 * sb1;
    double alpha = 2.0 * asin(sqrt(hav < 1.0 ? hav : 1.0));

    /* gamma = pi - beta_2 (eq. 14f), from the laws of sines and cosines in
     * the triangle Z Q V; the cosine part written as
     * sin(psi - psi') + 2 cos psi sin psi' sin^2(beta_1/2). */
    double gy = sin(beta1) * sd;
    double gx = sin(psi - psi_d) + 2.0 * a.cp * sd * sb1 * sb1;
    double gr = hypot(gx, gy);
    double cos_g = 1.0, sin_g = 0.0;  /* alpha = 0: any plane; take ph's */
    if (gr > 0.0) { cos_g = gx / gr; sin_g = gy / gr; }
    double beta2 = TSB_PI - atan2(sin_g, cos_g);
    double cos_b2 = -cos_g;

    /* Projections (eq. 14c). */
    double psi_p = atan2(a.sp * fabs(cos_b2), a.cp);
    double theta_p = psi_p + (cos_b2 >= 0.0 ? 2.0 : -2.0) * alpha;
    /* |w_o projected on the plane (z, h)|: w_o . u' = sin th cos(ph - beta_2)
     * and cos(ph - beta_2) = -cos ph cos gamma + sin ph sin gamma. */
    double cpb = -a.cf * cos_g + a.sf * sin_g;
    double proj = hypot(a.ct, a.st * cpb);

    out->psi = psi;
    out->psi_d = psi_d;
    out->alpha = alpha;
    out->beta1 = beta1;
    out->beta2 = beta2;
    out->psi_p = psi_p;
    out->theta_p = theta_p;
    out->proj_o = proj;
    (void)cd;
    return TSB_OK;
}
