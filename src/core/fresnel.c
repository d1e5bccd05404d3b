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
 * would cancel.
 *
 * The fast path of eq. (12) (fast.h) has the same form over common
 * denominators, with one division instead of four; the tests hold the two
 * together.
 *
 * Compiled twice (real.h): in double, the library's own functions, and with
 * TSB_REAL_LD in long double, the reference (names ending in _ld).
 */
#include "real.h"

#include <math.h>

REAL RNAME(tsb_fresnel)(REAL cos_i, REAL n, REAL k)
{
    if (n == RLIT(1.0) && k == RLIT(0.0)) return RLIT(0.0); /* matched index: nothing reflects */
    REAL c = cos_i > RLIT(1.0) ? RLIT(1.0) : (cos_i > RLIT(0.0) ? cos_i : RLIT(0.0));
    REAL s2 = (RLIT(1.0) - c) * (RLIT(1.0) + c);
    /* t0 = n^2 - k^2 - s^2 written with c^2 = 1 - s^2, so that n near 1
     * at grazing does not cancel n^2 against s^2. */
    REAL t0 = ((n - RLIT(1.0)) * (n + RLIT(1.0)) - k * k) + c * c;
    REAL a2b2 = RFN(sqrt)(t0 * t0 + RLIT(4.0) * n * n * k * k);
    REAL a, b;
    if (t0 >= RLIT(0.0)) {
        a = RFN(sqrt)(RLIT(0.5) * (a2b2 + t0));
        b = a > RLIT(0.0) ? n * k / a : RLIT(0.0);
    } else {
        b = RFN(sqrt)(RLIT(0.5) * (a2b2 - t0));
        a = b > RLIT(0.0) ? n * k / b : RLIT(0.0);
    }
    /* a - c cancels when a ~ c (n near 1, k small): there use
     * a - c = (a^2 - c^2) / (a + c) with a^2 - c^2 = (n-1)(n+1) - k^2 + b^2. */
    REAL ap = a + c, b2 = b * b;
    REAL am = (a >= RLIT(0.5) * c && a <= RLIT(2.0) * c && ap > RLIT(0.0))
                    ? ((n - RLIT(1.0)) * (n + RLIT(1.0)) - k * k + b2) / ap
                    : a - c;
    REAL rs_den = ap * ap + b2;
    REAL rs = rs_den > RLIT(0.0) ? (am * am + b2) / rs_den : RLIT(1.0);
    REAL u = a * c - s2, v = a * c + s2, bc2 = b2 * c * c;
    REAL rp_den = v * v + bc2;
    REAL rp = rp_den > RLIT(0.0) ? rs * (u * u + bc2) / rp_den : rs;
    return RLIT(0.5) * (rs + rp);
}
