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

#include "real_double.h"
#include "paper_real.h"
#include "fresnel.inc"
#include "real_undef.h"

