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
 * Compiled twice (real.h): in double, the library's own functions, and with
 * TSB_REAL_LD in long double, the reference (names ending in _ld).
 */
#include "real.h"

#include <math.h>

#include "fresnel.h"

REAL RNAME(tsb_fresnel)(REAL cos_i, REAL n, REAL k)
{
    return RNAME(tsb_fresnel_inline)(cos_i, n, k);
}
