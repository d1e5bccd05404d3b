/* angles.c - trigonometry in degrees, exact at multiples of 90 degrees.
 *
 * The paper and the CLI speak degrees. Converting to radians first would
 * make cos(90 deg) = 6.1e-17 instead of 0, and th = 90 deg exactly is where
 * G / cos th must take its finite limit (eq. 22). So the angle is reduced in
 * degrees, where the reduction is exact, and only the remainder in
 * [-45, 45] is converted. */
#include "internal.h"

#include <math.h>

void tsb_sincos_deg(double deg, double *s, double *c)
{
    double r = fmod(deg, 360.0);            /* exact */
    if (r > 180.0) r -= 360.0;              /* exact (Sterbenz) */
    else if (r < -180.0) r += 360.0;
    double q = nearbyint(r / 90.0);         /* quadrant in -2..2 */
    double x = (r - 90.0 * q) * TSB_DEG;    /* r - 90 q is exact, |.| <= 45 */
    double sx = sin(x), cx = cos(x);
    switch (((int)q % 4 + 4) % 4) {
    case 0: *s = sx;  *c = cx;  break;
    case 1: *s = cx;  *c = -sx; break;
    case 2: *s = -sx; *c = -cx; break;
    default: *s = -cx; *c = sx; break;
    }
    /* Avoid -0 in cosines: a direction exactly on the horizon has cos = +0. */
    if (*c == 0.0) *c = 0.0;
}

tsb_vec3 tsb_dir_deg(double theta_deg, double phi_deg)
{
    double st, ct, sp, cp;
    tsb_sincos_deg(theta_deg, &st, &ct);
    tsb_sincos_deg(phi_deg, &sp, &cp);
    tsb_vec3 v = { st * cp, st * sp, ct };
    return v;
}
