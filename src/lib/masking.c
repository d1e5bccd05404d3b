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

/* Eqs. (21) in closed form, and divided by |cos b|. */
/* |cos b|, exactly 0 at b = +-pi/2 (where cos(M_PI/2) would be 6e-17). */
static double abs_cos(double b)
{
    return fabs(b) >= 0.5 * TSB_PI ? 0.0 : fabs(cos(b));
}

/* G <= 1 holds exactly; rounding may overshoot by an ulp, so clamp. */
static double eq21_closed(double a, double b)
{
    double x = 0.5 * (b - a);
    double p = fabs(cos(x)) * abs_cos(b), q = fabs(sin(x) * sin(b));
    double g = p + q > 0.0 ? 2.0 * p / (p + q) : 0.0;
    return g < 1.0 ? g : 1.0;
}

static double eq21_closed_over_cos(double a, double b)
{
    double x = 0.5 * (b - a);
    double cx = fabs(cos(x)), cb = abs_cos(b);
    double p = cx * cb, q = fabs(sin(x) * sin(b));
    double v = p + q > 0.0 ? 2.0 * cx / (p + q) : 0.0;
    return cb > 0.0 && v * cb > 1.0 ? 1.0 / cb : v;
}

static double clamp_half_pi(double v)
{
    const double h = 0.5 * TSB_PI;
    return v > h ? h : (v < -h ? -h : v);
}

/* Which row of Table I holds (psi_p, th_p). */
enum g_region { G_ONE, G_MASK, G_SHADOW };

static enum g_region table1_region(double psi_p, double theta_p)
{
    const double pi = TSB_PI;
    if (theta_p >= (psi_p + pi) / 3.0) return G_MASK;      /* eq. (17) */
    if (psi_p <= 0.25 * pi) {
        if (theta_p <= (psi_p - pi) / 3.0) return G_MASK;  /* eq. (18) */
        return G_ONE;
    }
    if (theta_p <= -psi_p) return G_MASK;
    if (theta_p <= 3.0 * psi_p - pi) return G_SHADOW;      /* eq. (19) */
    return G_ONE;
}

double tsb_g_table1(double psi_p, double theta_p)
{
    psi_p = fabs(clamp_half_pi(psi_p));
    theta_p = clamp_half_pi(theta_p);
    switch (table1_region(psi_p, theta_p)) {
    case G_MASK: return eq21_closed(psi_p, theta_p);
    case G_SHADOW: return eq21_closed(theta_p, psi_p); /* interchanged */
    default: return 1.0;
    }
}

double tsb_g_table1_over_cos(double psi_p, double theta_p)
{
    psi_p = fabs(clamp_half_pi(psi_p));
    theta_p = clamp_half_pi(theta_p);
    switch (table1_region(psi_p, theta_p)) {
    case G_MASK: return eq21_closed_over_cos(psi_p, theta_p);
    /* In the shadowing and G = 1 rows |th_p| < pi/2, so cos th_p > 0. */
    case G_SHADOW: return eq21_closed(theta_p, psi_p) / cos(theta_p);
    default: return 1.0 / cos(theta_p);
    }
}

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
