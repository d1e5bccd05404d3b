/* masking.c - G, the geometrical attenuation factor (masking and shadowing
 * by V-groove facets): Table I with eqs. (16)-(21), and the vector form.
 *
 * Eqs. (21), for incidence a = psi_p and reflection b = th_p, x = (b - a)/2:
 *     G = 1 - [1 - sqrt(1 - A^2)] / A                               (21a)
 *     A = (sin^2 b - cos^2 x) / (cos^2 x - cos 2x sin^2 b)           (21b)
 * Since cos^2 x - cos 2x sin^2 b = cos^2 x cos^2 b + sin^2 x sin^2 b,
 *     1 - A = 2 cos^2 x cos^2 b / den,   1 + A = 2 sin^2 x sin^2 b / den,
 * and (21a) becomes, after clearing the fraction, the closed form
 *     G = 2 |cos x cos b| / (|cos x cos b| + |sin x sin b|)
 * which has no 0/0 at A = 0 (eqs. 17-19, G = 1) and no cancellation as
 * b -> +-pi/2 (G -> 0), and gives G / cos b directly. The printed form and
 * the design note's rationalized form are kept for reading and checking. */
#include "internal.h"

#include <math.h>

#include "real_double.h"
#include "paper_real.h"
#include "masking_table1.inc"
#include "real_undef.h"

static double eq21b_A(double a, double b)
{
    double x = 0.5 * (b - a);
    double c2 = cos(x) * cos(x), s2b = sin(b) * sin(b);
    return (s2b - c2) / (c2 - cos(2.0 * x) * s2b);
}

double tsb_g_eq21_printed(double psi_p, double theta_p)
{
    double A = eq21b_A(psi_p, theta_p);
    return 1.0 - (1.0 - sqrt(1.0 - A * A)) / A;
}

double tsb_g_eq21_rationalized(double psi_p, double theta_p)
{
    double A = eq21b_A(psi_p, theta_p);
    return 1.0 - A / (1.0 + sqrt(1.0 - A * A));
}

double tsb_g_vector(const tsb_pair *p)
{
    if (!p || !p->above || !(p->cos_d > 0.0)) return 0.0;
    double m = 2.0 * p->cos_h / p->cos_d;
    double lo = p->cos_o < p->cos_i ? p->cos_o : p->cos_i;
    double g = m * lo;
    return g < 1.0 ? g : 1.0;
}
