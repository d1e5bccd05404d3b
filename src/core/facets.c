/* facets.c - D, the distribution of facet slopes (eq. 5), and its
 * normalization.
 *
 * Eq. (5) is P(alpha) = b exp(-c^2 alpha^2) with alpha in degrees and c per
 * degree (the paper's c = 0.05). The constant b is folded into s = b f / 4,
 * so D here is the shape alone. The normalized form of the model divides by
 *     Z = 2 pi int_0^{pi/2} D(a) cos a sin a da
 * so that int D/Z cos(alpha) d(omega) = 1 over the hemisphere of normals.
 *
 * Compiled twice (real.h): in double, the library's own functions, and with
 * TSB_REAL_LD in long double, the reference (names ending in _ld).
 */
#include "core.h"

#include <math.h>

REAL RNAME(tsb_facet_D)(REAL c_per_deg, REAL alpha_deg)
{
    REAL t = c_per_deg * alpha_deg;
    return RFN(exp)(-t * t);
}

#ifndef TSB_REAL_LD
/* 8-point Gauss-Legendre nodes (+-x) and weights on [-1, 1], shared with
 * the albedo quadrature (core.h). */
const double tsb_gl8_x[4] = {
    0.1834346424956498049394761, 0.5255324099163289858177390,
    0.7966664774136267395915539, 0.9602898564975362316835609 };
const double tsb_gl8_w[4] = {
    0.3626837833783619829651504, 0.3137066458778872873379622,
    0.2223810344533744705443560, 0.1012285362903762591525314 };

static double z_integrand(double c_per_deg, double a)
{
    return tsb_facet_D(c_per_deg, a / TSB_DEG) * cos(a) * sin(a);
}

double tsb_facet_norm(double c_per_deg)
{
    if (!(c_per_deg > 0.0)) return TSB_PI; /* D = 1: 2 pi * 1/2 */
    /* Beyond a = 7 / k (k = c per radian) the integrand is below e^-49 of
     * its scale: integrate up to there in 256 panels of 8 points, which is
     * exact to rounding for this smooth integrand. */
    double k = c_per_deg / TSB_DEG;
    double top = 7.0 / k < 0.5 * TSB_PI ? 7.0 / k : 0.5 * TSB_PI;
    const int panels = 256;
    double h = top / panels, sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        double mid = (p + 0.5) * h, half = 0.5 * h, part = 0.0;
        for (int q = 0; q < 4; ++q) {
            part += tsb_gl8_w[q] * (z_integrand(c_per_deg, mid - half * tsb_gl8_x[q]) +
                               z_integrand(c_per_deg, mid + half * tsb_gl8_x[q]));
        }
        sum += part * half;
    }
    return 2.0 * TSB_PI * sum;
}
#endif
