/* angles.c - trigonometry in degrees, exact at multiples of 90 degrees, and
 * paper angles reduced once, with the sines and cosines of the half-angle
 * identities that the pair and eq. (14) are built from.
 *
 * The paper and the CLI speak degrees. Converting to radians first would
 * make cos(90 deg) = 6.1e-17 instead of 0, and th = 90 deg exactly is where
 * G / cos th must take its finite limit (eq. 22). So the angle is reduced in
 * degrees, where the reduction is exact, and only the remainder in
 * [-45, 45] is converted.
 *
 * Compiled twice (real.h): in double, the library's own functions, and with
 * TSB_REAL_LD in long double, the reference (names ending in _ld).
 */
#include "real.h"

#include <math.h>

void RNAME(tsb_sincos_deg)(REAL deg, REAL *s, REAL *c)
{
    REAL r = RFN(fmod)(deg, RLIT(360.0));     /* exact */
    if (r > RLIT(180.0)) r -= RLIT(360.0);    /* exact (Sterbenz) */
    else if (r < RLIT(-180.0)) r += RLIT(360.0);
    REAL q = RFN(nearbyint)(r / RLIT(90.0));  /* quadrant in -2..2 */
    /* r - 90 q is exact, |.| <= 45 */
    REAL x = (r - RLIT(90.0) * q) * (REAL_PI / RLIT(180.0));
    REAL sx = RFN(sin)(x), cx = RFN(cos)(x);
    switch (((int)q % 4 + 4) % 4) {
    case 0: *s = sx;  *c = cx;  break;
    case 1: *s = cx;  *c = -sx; break;
    case 2: *s = -sx; *c = -cx; break;
    default: *s = -cx; *c = sx; break;
    }
    /* Avoid -0 in cosines: a direction exactly on the horizon has cos = +0. */
    if (*c == 0) *c = 0;
}

/* Paper angles reduced once. */
/* Reduces a zenith angle to [0, 180] degrees; returns 1 if the direction's
 * azimuth flipped by 180 degrees. */
static int RNAME(canon_zenith)(REAL *z)
{
    int flip = 0;
    REAL r = RFN(fmod)(*z, RLIT(360.0)); /* exact, in (-360, 360) */
    if (r < 0) { r = -r; flip = !flip; }
    if (r > RLIT(180.0)) { r = RLIT(360.0) - r; flip = !flip; } /* exact (Sterbenz) */
    *z = r;
    return flip;
}

tsb_status RNAME(tsb_canon_angles)(REAL psi_deg, REAL theta_deg,
                                   REAL phi_deg, RNAME(tsb_canon) *a)
{
    if (!a) return TSB_ERR_NULL;
    if (!isfinite(psi_deg) || !isfinite(theta_deg) || !isfinite(phi_deg))
        return TSB_ERR_RANGE;
    int flip = RNAME(canon_zenith)(&psi_deg) ^ RNAME(canon_zenith)(&theta_deg);
    a->psi = psi_deg;
    a->theta = theta_deg;
    RNAME(tsb_sincos_deg)(psi_deg, &a->sp, &a->cp);
    RNAME(tsb_sincos_deg)(theta_deg, &a->st, &a->ct);
    RNAME(tsb_sincos_deg)(phi_deg, &a->sf, &a->cf);
    REAL hs, hc;
    RNAME(tsb_sincos_deg)(RLIT(0.5) * phi_deg, &hs, &hc);
    a->sf2 = hs * hs;
    a->cf2 = hc * hc;
    if (flip) {
        REAL t = a->sf2;
        a->sf = -a->sf;
        a->cf = -a->cf;
        a->sf2 = a->cf2;
        a->cf2 = t;
    }
    if (theta_deg >= RLIT(45.0) && psi_deg >= RLIT(45.0)) {
        /* Both near grazing: (th + psi) / 2 near 90 would round to an ulp of
         * 90, a large relative error of its small cosine; 90 - th and
         * 90 - psi are exact here (Sterbenz), so take the complement. */
        REAL u = RLIT(0.5) * ((RLIT(90.0) - theta_deg) + (RLIT(90.0) - psi_deg));
        RNAME(tsb_sincos_deg)(u, &a->cm, &a->sm);
    } else {
        RNAME(tsb_sincos_deg)(RLIT(0.5) * (theta_deg + psi_deg), &a->sm, &a->cm);
    }
    RNAME(tsb_sincos_deg)(RLIT(0.5) * (theta_deg - psi_deg), &a->sh, &a->ch);
    return TSB_OK;
}

#ifndef TSB_REAL_LD
tsb_vec3 tsb_dir_deg(double theta_deg, double phi_deg)
{
    double st, ct, sp, cp;
    tsb_sincos_deg(theta_deg, &st, &ct);
    tsb_sincos_deg(phi_deg, &sp, &cp);
    tsb_vec3 v = { st * cp, st * sp, ct };
    return v;
}
#endif
