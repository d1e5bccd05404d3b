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
 * the design note's rationalized form are kept for reading and checking.
 *
 * Compiled twice (real.h): in double, the library's own functions, and with
 * TSB_REAL_LD in long double, the reference (names ending in _ld).
 */
#include "core.h"
#include "reference.h"

#include <math.h>

/* Table I with eqs. (21) in closed form: the paper's path. */
/* Eqs. (21) in closed form, and divided by |cos b|.
 * |cos b|, exactly 0 at b = +-pi/2 (where cos(M_PI/2) would be 6e-17). */
static REAL RNAME(abs_cos)(REAL b)
{
    return RFN(fabs)(b) >= RLIT(0.5) * REAL_PI ? RLIT(0.0) : RFN(fabs)(RFN(cos)(b));
}

/* G <= 1 holds exactly; rounding may overshoot by an ulp, so clamp.
 * cb = |cos b|, given by the caller: near b = +-pi/2 cos(b) of the angle
 * has an absolute error of an ulp of pi/2, which is a large relative error
 * of a small cosine, and G is proportional to it. */
static REAL RNAME(eq21_closed)(REAL a, REAL b, REAL cb)
{
    REAL x = RLIT(0.5) * (b - a);
    REAL p = RFN(fabs)(RFN(cos)(x)) * cb, q = RFN(fabs)(RFN(sin)(x) * RFN(sin)(b));
    REAL g = p + q > RLIT(0.0) ? RLIT(2.0) * p / (p + q) : RLIT(0.0);
    return g < RLIT(1.0) ? g : RLIT(1.0);
}

static REAL RNAME(eq21_closed_over_cos)(REAL a, REAL b, REAL cb)
{
    REAL x = RLIT(0.5) * (b - a);
    REAL cx = RFN(fabs)(RFN(cos)(x));
    REAL p = cx * cb, q = RFN(fabs)(RFN(sin)(x) * RFN(sin)(b));
    REAL v = p + q > RLIT(0.0) ? RLIT(2.0) * cx / (p + q) : RLIT(0.0);
    return cb > RLIT(0.0) && v * cb > RLIT(1.0) ? RLIT(1.0) / cb : v;
}

static REAL RNAME(clamp_half_pi)(REAL v)
{
    const REAL h = RLIT(0.5) * REAL_PI;
    return v > h ? h : (v < -h ? -h : v);
}

/* Which row of Table I holds (psi_p, th_p). */
#ifndef TSB_G_REGION_DEFINED
#define TSB_G_REGION_DEFINED
enum g_region { G_ONE, G_MASK, G_SHADOW };
#endif

static enum g_region RNAME(table1_region)(REAL psi_p, REAL theta_p)
{
    const REAL pi = REAL_PI;
    if (theta_p >= (psi_p + pi) / RLIT(3.0)) return G_MASK;      /* eq. (17) */
    if (psi_p <= RLIT(0.25) * pi) {
        if (theta_p <= (psi_p - pi) / RLIT(3.0)) return G_MASK;  /* eq. (18) */
        return G_ONE;
    }
    if (theta_p <= -psi_p) return G_MASK;
    if (theta_p <= RLIT(3.0) * psi_p - pi) return G_SHADOW;      /* eq. (19) */
    return G_ONE;
}

/* G / cos th_p with |cos psi_p| and |cos th_p| given accurately by the
 * caller (the paper path has them from the projections themselves). */
REAL RNAME(tsb_g_table1_over_cos_c)(REAL psi_p, REAL theta_p, REAL cos_psi_p,
                                    REAL cos_theta_p)
{
    psi_p = RFN(fabs)(RNAME(clamp_half_pi)(psi_p));
    theta_p = RNAME(clamp_half_pi)(theta_p);
    switch (RNAME(table1_region)(psi_p, theta_p)) {
    case G_MASK: return RNAME(eq21_closed_over_cos)(psi_p, theta_p, cos_theta_p);
    /* In the shadowing and G = 1 rows |th_p| < pi/2, so cos th_p > 0. */
    case G_SHADOW:
        return RNAME(eq21_closed)(theta_p, psi_p, cos_psi_p) / cos_theta_p;
    default: return RLIT(1.0) / cos_theta_p;
    }
}

REAL RNAME(tsb_g_table1)(REAL psi_p, REAL theta_p)
{
    psi_p = RFN(fabs)(RNAME(clamp_half_pi)(psi_p));
    theta_p = RNAME(clamp_half_pi)(theta_p);
    switch (RNAME(table1_region)(psi_p, theta_p)) {
    case G_MASK: return RNAME(eq21_closed)(psi_p, theta_p, RNAME(abs_cos)(theta_p));
    case G_SHADOW: /* interchanged */
        return RNAME(eq21_closed)(theta_p, psi_p, RNAME(abs_cos)(psi_p));
    default: return RLIT(1.0);
    }
}

REAL RNAME(tsb_g_table1_over_cos)(REAL psi_p, REAL theta_p)
{
    return RNAME(tsb_g_table1_over_cos_c)(psi_p, theta_p, RNAME(abs_cos)(psi_p),
                                          RNAME(abs_cos)(theta_p));
}

REAL RNAME(tsb_q_table1)(const RNAME(tsb_paper_angles) *p, REAL cos_psi,
                         REAL *g_over_cos)
{
    REAL goc = RNAME(tsb_g_table1_over_cos_c)(p->psi_p, p->theta_p, p->cos_psi_p,
                                              p->cos_theta_p) / p->proj_o;
    if (g_over_cos) *g_over_cos = goc;
    return goc / cos_psi;
}

#ifndef TSB_REAL_LD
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
#endif
