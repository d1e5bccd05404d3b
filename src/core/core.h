/* core.h - what the model's files share, and what the writers call per
 * sample (internal: shared with src/io, the program and the tests, never
 * installed), so that no writer repeats the model's logic. */
#ifndef TSB_CORE_H
#define TSB_CORE_H

#include "tsbrdf.h"
#include "real.h"

#include <float.h>

#define TSB_PI 3.14159265358979323846264338327950288
#define TSB_DEG (TSB_PI / 180.0)   /* radians per degree */

#ifndef TSB_REAL_LD
/* 8-point Gauss-Legendre rule on [-1, 1]: nodes +-tsb_gl8_x[i] with
 * weights tsb_gl8_w[i] (facets.c). */
extern const double tsb_gl8_x[4], tsb_gl8_w[4];

/* out = v / |v|, 1; or 0 for a zero or non-finite v (pair.c): the one
 * normalization of the careful path and the sampler. */
int tsb_unit_vector(tsb_vec3 v, double out[3]);

/* Fills a pair from s = w_i + w_o, d = w_o - w_i and the two cosines
 * (pair.c). */
void tsb_pair_finish(const double s[3], const double d[3], double cos_i,
                     double cos_o, tsb_pair *p);

/* q = G / (cos psi cos th) along the vector path (masking.c explains it),
 * the one computation of q for every caller: from the smaller and larger
 * of cos psi, cos th and m = 2 cos(alpha) / cos(psi'), G = min(1, m lo), so
 * q = 1 / (lo hi) if m lo >= 1, else m / hi. With masking off q = 1 /
 * (lo hi), with no finite value at lo = 0 (*divergent = 1, result 0).
 * Where both cosines are below ~1e-154 q exceeds the range of a double and
 * is +inf: tsb_log_q gives its logarithm, and the model's product D q
 * handles it (model.c). Inline: the bakers call it per cell. */
static inline double tsb_q_of(double lo, double hi, double m, int masking,
                              int *divergent)
{
    *divergent = 0;
    if (!masking) {
        if (!(lo > 0.0)) {
            *divergent = 1;
            return 0.0;
        }
        return 1.0 / lo / hi;
    }
    return (m * lo >= 1.0 ? 1.0 / lo : m) / hi;
}

/* log q for the same arguments (lo > 0), finite where q itself overflows. */
double tsb_log_q(double lo, double hi, double m, int masking);

/* model.c: */
/* TSB_OK if m is one tsb_model_init() made, else TSB_ERR_RANGE: the
 * bakers index channels by fresnel_src, so a stray value would read out of
 * bounds. */
tsb_status tsb_model_check(const tsb_model *m);

/* q of a pair (tsb_q_of), after the masking effect. 0 below the horizon.
 * Sets *divergent (if not NULL) to 1 when masking is off and a direction is
 * grazing, where there is no finite value (the result is then 0). */
double tsb_model_q(const tsb_model *m, const tsb_pair *p, int *divergent);

/* F for channel ch at facet angle cos psi', or 1 with fresnel off. */
double tsb_model_fresnel(const tsb_model *m, int ch, double cos_d);

/* F for all channels, each distinct (n, k) evaluated once. */
void tsb_model_fresnel3(const tsb_model *m, double cos_d,
                        double F[TSB_CHANNELS]);

/* rho = rho_d + s F D q per channel, the diffuse term only when on. A
 * channel whose value exceeds the largest double (D q = +inf included)
 * holds DBL_MAX, and the function returns 1; else 0. */
int tsb_model_combine(const tsb_model *m, const double F[TSB_CHANNELS],
                      double D, double q, double rho[TSB_CHANNELS]);

/* tsb_eval() without its fast path (fast.h): the careful path alone, to
 * which the fast path is held (tests) and to which tsb_eval() and
 * tsb_eval_n() turn where the fast path does not hold. */
tsb_status tsb_eval_careful(const tsb_model *model, tsb_vec3 w_i, tsb_vec3 w_o,
                            double rho[TSB_CHANNELS]);

/* fresnel_table.c: fits t to F(psi', n - ik) (tsb_fresnel) on [TSB_FRESNEL_LO,
 * 1] with its bound; 1 when the bound is small enough for the fast path
 * (t->err > 0), else 0 (t->err = 0: no table). */
int tsb_fresnel_table_fit(double n, double k, tsb_fresnel_table *t);

/* sample.c: tsb_pdf() times scale, the same code (scale 1 is tsb_pdf);
 * the tests' hook for a deliberately wrong density. */
tsb_status tsb_sample_pdf_scaled(const tsb_model *m, tsb_vec3 w_i, tsb_vec3 w_o,
                                 double scale, double *pdf);
#endif /* !TSB_REAL_LD */

#endif
