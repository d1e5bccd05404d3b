/* fresnel.c - F(psi', n - ik), the Fresnel reflectance of a facet (eq. 7).
 *
 * Unpolarized, from vacuum onto an absorbing medium of index n - ik, in the
 * form that needs no tangent (as pbrt-v3's FrConductor and Mitsuba's
 * fresnel_conductor): with s = sin psi', c = cos psi',
 *     t0 = n^2 - k^2 - s^2,  a^2 + b^2 = sqrt(t0^2 + 4 n^2 k^2),
 *     a^2 - b^2 = t0,  a b = n k,
 *     Rs = ((a - c)^2 + b^2) / ((a + c)^2 + b^2)
 *     Rp = Rs ((a c - s^2)^2 + b^2 c^2) / ((a c + s^2)^2 + b^2 c^2)
 *     F  = (Rs + Rp) / 2.
 * Written as sums of squares the numerators never cancel; a and b are taken
 * so that neither cancels either: a first when t0 >= 0, else b first (n < 1
 * with small k), the other from a b = n k; and a - c is rewritten where it
 * would cancel. */
#include "internal.h"

#include <math.h>

double tsb_fresnel(double cos_i, double n, double k)
{
    if (n == 1.0 && k == 0.0) return 0.0; /* matched index: nothing reflects */
    double c = cos_i > 1.0 ? 1.0 : (cos_i > 0.0 ? cos_i : 0.0);
    double s2 = (1.0 - c) * (1.0 + c);
    /* t0 = n^2 - k^2 - s^2 written with c^2 = 1 - s^2, so that n near 1
     * at grazing does not cancel n^2 against s^2. */
    double t0 = ((n - 1.0) * (n + 1.0) - k * k) + c * c;
    double a2b2 = sqrt(t0 * t0 + 4.0 * n * n * k * k);
    double a, b;
    if (t0 >= 0.0) {
        a = sqrt(0.5 * (a2b2 + t0));
        b = a > 0.0 ? n * k / a : 0.0;
    } else {
        b = sqrt(0.5 * (a2b2 - t0));
        a = b > 0.0 ? n * k / b : 0.0;
    }
    /* a - c cancels when a ~ c (n near 1, k small): there use
     * a - c = (a^2 - c^2) / (a + c) with a^2 - c^2 = (n-1)(n+1) - k^2 + b^2. */
    double ap = a + c, b2 = b * b;
    double am = (a >= 0.5 * c && a <= 2.0 * c && ap > 0.0)
                    ? ((n - 1.0) * (n + 1.0) - k * k + b2) / ap
                    : a - c;
    double rs_den = ap * ap + b2;
    double rs = rs_den > 0.0 ? (am * am + b2) / rs_den : 1.0;
    double u = a * c - s2, v = a * c + s2, bc2 = b2 * c * c;
    double rp_den = v * v + bc2;
    double rp = rp_den > 0.0 ? rs * (u * u + bc2) / rp_den : rs;
    return 0.5 * (rs + rp);
}
