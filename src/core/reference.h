/* reference.h - checking aids: what the tests and `tsbrdf bench` hold the
 * library against (internal, not exported: a renderer has no use for
 * them, and keeping them out of tsbrdf.h keeps them free to change).
 *
 *   - eq. (21a) as printed and as rationalized (masking.c), to show where
 *     the paper's form is fragile: 0/0 at A = 0, cancellation near A = 0;
 *   - the paper's path in long double (reference.c, the same source as the
 *     double path compiled with TSB_REAL_LD; real.h). */
#ifndef TSB_REFERENCE_H
#define TSB_REFERENCE_H

#include "tsbrdf.h"

/* G of eq. (21a) exactly as printed, with A of eq. (21b): NaN at A = 0. */
double tsb_g_eq21_printed(double psi_p, double theta_p);
/* The same as 1 - A / (1 + sqrt(1 - A^2)) (design note). */
double tsb_g_eq21_rationalized(double psi_p, double theta_p);

/* rho along the paper path, every step in long double (the same angles,
 * effects and horizon rule as tsb_eval_deg). */
tsb_status tsb_eval_reference_deg(const tsb_model *model, double psi_deg,
                                  double theta_deg, double phi_deg,
                                  long double rho[TSB_CHANNELS]);
/* G / cos th along the paper path in long double. */
tsb_status tsb_g_over_cos_reference_deg(double psi_deg, double theta_deg,
                                        double phi_deg, long double *value);

#endif
