/* model.h - the pieces of the model that the bakers call per sample
 * (internal), so that no baker repeats the model's logic. */
#ifndef TSB_MODEL_H
#define TSB_MODEL_H

#include "tsbrdf.h"

#include <float.h>

/* G / (cos psi cos th) from the smaller and larger of cos psi, cos th and
 * m = 2 cos(alpha) / cos(psi') (vector form of G, see model.c): G =
 * min(1, m lo), so q = 1 / (lo hi) if m lo >= 1, else m / hi. With masking
 * off q = 1 / (lo hi), with no finite value at lo = 0 (*divergent = 1,
 * result 0). Inline: the bakers call it per cell. */
static inline double tsb_q_of(double lo, double hi, double m, int masking,
                              int *divergent)
{
    *divergent = 0;
    if (!masking) {
        double q = lo > 0.0 ? 1.0 / lo / hi : 0.0;
        if (!(lo > 0.0) || !(q <= DBL_MAX)) {
            *divergent = 1;
            return 0.0;
        }
        return q;
    }
    return (m * lo >= 1.0 ? 1.0 / lo : m) / hi;
}

/* TSB_OK if m is one tsb_model_init() made, else TSB_ERR_RANGE: the
 * bakers index channels by fresnel_src, so a stray value would read out of
 * bounds. */
tsb_status tsb_model_check(const tsb_model *m);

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
