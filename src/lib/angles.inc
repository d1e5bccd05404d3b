/* angles.inc - trigonometry in degrees, exact at multiples of 90 degrees
 * (template: see real_double.h and real_ld.h).
 *
 * The paper and the CLI speak degrees. Converting to radians first would
 * make cos(90 deg) = 6.1e-17 instead of 0, and th = 90 deg exactly is where
 * G / cos th must take its finite limit (eq. 22). So the angle is reduced in
 * degrees, where the reduction is exact, and only the remainder in
 * [-45, 45] is converted. */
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
