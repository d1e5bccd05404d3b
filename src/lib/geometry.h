/* geometry.h - paper angles reduced once, shared by the vector and the paper
 * paths (internal). */
#ifndef TSB_GEOMETRY_H
#define TSB_GEOMETRY_H

#include "tsbrdf.h"

/* Paper angles with their sines and cosines, zeniths reduced to [0, 180]
 * degrees (a zenith outside it is the same direction seen from the other
 * azimuth, which flips phi by 180 degrees, exactly, by sign changes). */
typedef struct tsb_canon {
    double psi, theta;   /* degrees, in [0, 180]                          */
    double sp, cp;       /* sin, cos psi                                  */
    double st, ct;       /* sin, cos theta                                */
    double sf, cf;       /* sin, cos phi                                  */
    double sf2, cf2;     /* sin^2(phi / 2), cos^2(phi / 2)                */
    double sm, cm;       /* sin, cos of (theta + psi) / 2                 */
    double sh, ch;       /* sin, cos of (theta - psi) / 2                 */
} tsb_canon;

/* TSB_ERR_RANGE for a non-finite angle. */
tsb_status tsb_canon_angles(double psi_deg, double theta_deg, double phi_deg,
                            tsb_canon *a);

/* Fills a pair from s = w_i + w_o, d = w_o - w_i and the two cosines. */
void tsb_pair_finish(const double s[3], const double d[3], double cos_i,
                     double cos_o, tsb_pair *p);

#endif
