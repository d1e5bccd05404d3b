/* angles.c - trigonometry in degrees, exact at multiples of 90 degrees
 * (the formula is in angles.inc, shared with the long double path). */
#include "internal.h"

#include <math.h>

#include "real_double.h"
#include "paper_real.h"
#include "angles.inc"
#include "real_undef.h"

tsb_vec3 tsb_dir_deg(double theta_deg, double phi_deg)
{
    double st, ct, sp, cp;
    tsb_sincos_deg(theta_deg, &st, &ct);
    tsb_sincos_deg(phi_deg, &sp, &cp);
    tsb_vec3 v = { st * cp, st * sp, ct };
    return v;
}
