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

#include "real_double.h"
#include "paper_geometry.inc"
#include "real_undef.h"

tsb_status tsb_paper_angles_deg(double psi_deg, double theta_deg,
                                double phi_deg, tsb_paper_angles *out)
{
    if (!out) return TSB_ERR_NULL;
    tsb_canon a;
    tsb_status st = tsb_canon_angles(psi_deg, theta_deg, phi_deg, &a);
    if (st != TSB_OK) return st;
    return tsb_paper_angles_canon(&a, out);
}
