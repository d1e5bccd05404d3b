/* model.h - the pieces of the model that the bakers call per sample
 * (internal), so that no baker repeats the model's logic. */
#ifndef TSB_MODEL_H
#define TSB_MODEL_H

#include "tsbrdf.h"

/* G / (cos psi cos th) along the vector path, after the masking effect
 * (masking off: 1 / (cos psi cos th)). 0 below the horizon. Sets *divergent
 * (if not NULL) to 1 when masking is off and a direction is grazing, where
 * there is no finite value (the result is then 0). */
double tsb_model_q(const tsb_model *m, const tsb_pair *p, int *divergent);

/* F for channel ch at facet angle cos psi', or 1 with fresnel off. */
double tsb_model_fresnel(const tsb_model *m, int ch, double cos_d);

/* F for all channels, each distinct (n, k) evaluated once. */
void tsb_model_fresnel3(const tsb_model *m, double cos_d,
                        double F[TSB_CHANNELS]);

/* rho = rho_d + s F D q per channel, the diffuse term only when on. */
void tsb_model_combine(const tsb_model *m, const double F[TSB_CHANNELS],
                       double D, double q, double rho[TSB_CHANNELS]);

#endif
