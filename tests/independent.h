/* independent.h - an independent long double evaluation for the tests: the
 * textbook formulas taken straight, complex Fresnel, normalized half vector,
 * the vector form of G. It shares no code with the library. */
#ifndef TSB_TEST_INDEPENDENT_H
#define TSB_TEST_INDEPENDENT_H

#include <complex.h>
#include <math.h>

#define REF_PI 3.141592653589793238462643383279502884L

/* sin and cos of degrees, exact at multiples of 90. */
static inline void ref_sincos_deg(long double d, long double *s, long double *c)
{
    long double r = fmodl(d, 360.0L);
    /* into [-180, 180] without adding 360 to a small negative angle, which
     * would round away its digits */
    if (r > 180.0L) r -= 360.0L;
    else if (r < -180.0L) r += 360.0L;
    int q = (int)floorl(r / 90.0L + 0.5L);
    long double x = (r - 90.0L * q) * (REF_PI / 180.0L);
    long double sx = sinl(x), cx = cosl(x);
    switch (((q % 4) + 4) % 4) {
    case 0: *s = sx; *c = cx; break;
    case 1: *s = cx; *c = -sx; break;
    case 2: *s = -sx; *c = -cx; break;
    default: *s = -cx; *c = sx; break;
    }
}

/* Fresnel from vacuum onto n - ik by complex amplitudes. */
static inline long double ref_fresnel(long double cos_i, long double n, long double k)
{
    long double complex N = n - k * I;
    long double s2 = 1.0L - cos_i * cos_i;
    /* cos of the refracted angle, 1 - s^2/N^2 written as
     * ((N-1)(N+1) + cos^2) / N^2 so that N near 1 does not cancel */
    long double complex ct = csqrtl(((N - 1.0L) * (N + 1.0L) + cos_i * cos_i) / (N * N));
    /* the numerators rewritten so that n near 1 does not cancel:
     * c - N ct = (1 - N^2) / (c + N ct),
     * N c - ct = (N^2 - 1)(N^2 c^2 - s^2) / (N^2 (N c + ct)) */
    long double complex n2m1 = (N - 1.0L) * (N + 1.0L);
    long double complex rs = -n2m1 / ((cos_i + N * ct) * (cos_i + N * ct));
    long double complex rp = n2m1 * (N * N * cos_i * cos_i - s2) /
                             (N * N * (N * cos_i + ct) * (N * cos_i + ct));
    long double a = cabsl(rs), b = cabsl(rp);
    return 0.5L * (a * a + b * b);
}

typedef struct { long double rho[3], g_over_cos_o, G, D, F[3]; } ref_result;

/* rho for paper angles in degrees, parameters as in tsb_material. */
static inline ref_result ref_rho(long double psi, long double th, long double ph,
                                 long double c, const double n[3], const double k[3],
                                 const double rho_d[3], const double s[3], unsigned effects)
{
    ref_result r = { {0, 0, 0}, 0, 0, 0, {0, 0, 0} };
    long double sp, cp, st, ct, sf, cf;
    ref_sincos_deg(psi, &sp, &cp);
    ref_sincos_deg(th, &st, &ct);
    ref_sincos_deg(ph, &sf, &cf);
    long double wi[3] = { -sp, 0, cp };
    if (!(cp > 0) || ct < 0) return r;
    /* h = w_i + w_o, its x and z formed with the half-angle identities
     * (sin th - sin psi = 2 cos m sin d, cos th + cos psi = 2 cos m cos d,
     * m = (th + psi)/2, d = (th - psi)/2, cos ph = 1 - 2 sin^2(ph/2)) so
     * that grazing pairs keep their digits here too */
    long double sm, cm, sd, cd2, sh2, ch2;
    ref_sincos_deg(0.5L * (th + psi), &sm, &cm);
    if (th >= 45 && psi >= 45) ref_sincos_deg(0.5L * ((90 - th) + (90 - psi)), &cm, &sm);
    ref_sincos_deg(0.5L * (th - psi), &sd, &cd2);
    ref_sincos_deg(0.5L * ph, &sh2, &ch2);
    long double h[3], l = 0;
    h[0] = cf >= 0 ? 2 * cm * sd - 2 * st * sh2 * sh2 : st * cf - sp;
    h[1] = st * sf;
    h[2] = 2 * cm * cd2;
    for (int i = 0; i < 3; ++i) l += h[i] * h[i];
    l = sqrtl(l);
    for (int i = 0; i < 3; ++i) h[i] /= l;
    long double cd = 0.5L * l; /* |w_i + w_o| = 2 cos psi' */
    (void)wi;
    long double ch = h[2];
    long double alpha = atan2l(sqrtl(h[0] * h[0] + h[1] * h[1]), h[2]) * 180.0L / REF_PI;
    long double G = 1.0L, q;
    if (effects & 2u) {
        long double m1 = 2 * ch * ct / cd, m2 = 2 * ch * cp / cd;
        G = fminl(1.0L, fminl(m1, m2));
        /* G / cos th without dividing 0 by 0 */
        long double goc = fminl(1.0L / ct, fminl(2 * ch / cd, 2 * ch * cp / (cd * ct)));
        if (ct == 0) goc = 2 * ch / cd;
        q = goc / cp;
    } else {
        q = 1.0L / (cp * ct);
    }
    r.G = G;
    r.g_over_cos_o = q * cp;
    r.D = expl(-(c * alpha) * (c * alpha));
    for (int i = 0; i < 3; ++i) {
        r.F[i] = (effects & 1u) ? ref_fresnel(cd, n[i], k[i]) : 1.0L;
        r.rho[i] = ((effects & 4u) ? rho_d[i] : 0) + s[i] * r.F[i] * r.D * q;
    }
    return r;
}

#endif
