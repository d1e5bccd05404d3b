/* merl.h - the inverse of the MERL mapping, shared by the MERL bake and the
 * EXR image slices (internal). */
#ifndef TSB_MERL_H
#define TSB_MERL_H

#include "tsbrdf.h"

/* cos psi and cos th of the pair with half vector h = (sin th_h, 0,
 * cos th_h) and difference vector d = (sin td cos pd, ., cos td):
 * w_in = R_y(th_h) d and w_out = R_y(th_h) (-d_x, -d_y, d_z), which is
 * 2 (h . w_in) h - w_in written without its cancellation. */
void tsb_merl_cosines(double cos_h, double sin_h, double cos_d, double sin_d,
                      double cos_p, double *cos_i, double *cos_o);

/* The directions of (theta_h, theta_d, phi_d) in degrees (phi_h = 0):
 * w_in = R_y(theta_h) d, d = (sin td cos pd, sin td sin pd, cos td),
 * w_out = R_y(theta_h) (-d_x, -d_y, d_z); their z components are exactly
 * tsb_merl_cosines() of the same angles. */
void tsb_merl_dirs(double theta_h_deg, double theta_d_deg, double phi_d_deg,
                   tsb_vec3 *w_in, tsb_vec3 *w_out);

#endif
