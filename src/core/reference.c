/* reference.c - the paper's path in long double: the reference the tests
 * and `tsbrdf bench` hold the double paths against (reference.h).
 *
 * Compiled only with TSB_REAL_LD, beside the long double compilation of
 * the same sources as the double path (angles.c, pair.c, masking.c,
 * fresnel.c, facets.c; real.h), REAL = long double (11 more bits on
 * x86-64), so any difference is rounding, not a second reading of the
 * paper. */
#include "core.h"
#include "reference.h"

#include <math.h>

/* G / (cos psi cos th) along the paper path; *divergent as tsb_model_q. */
static long double q_ld(const tsb_canon_ld *a, int masking, long double *g_over_cos,
                        long double *cos_psi_d, long double *alpha_deg, int *divergent)
{
    tsb_paper_angles_ld p;
    tsb_paper_angles_canon_ld(a, &p);
    *cos_psi_d = p.cos_psi_d;
    *alpha_deg = p.alpha * (180.0L / REAL_PI);
    *divergent = 0;
    long double goc;
    if (masking) {
        long double q = tsb_q_table1_ld(&p, a->cp, &goc);
        *g_over_cos = goc;
        return q;
    } else if (a->ct > 0) {
        goc = 1.0L / a->ct;
    } else {
        *divergent = 1;
        goc = 0;
    }
    *g_over_cos = goc;
    return goc / a->cp;
}

tsb_status tsb_eval_reference_deg(const tsb_model *model, double psi_deg,
                                  double theta_deg, double phi_deg,
                                  long double rho[TSB_CHANNELS])
{
    if (!model || !rho) return TSB_ERR_NULL;
    rho[0] = rho[1] = rho[2] = 0;
    tsb_canon_ld a;
    tsb_status st = tsb_canon_angles_ld(psi_deg, theta_deg, phi_deg, &a);
    if (st != TSB_OK) return st;
    if (!(a.cp > 0) || !(a.ct >= 0)) return TSB_OK; /* below the horizon */
    const tsb_material *m = &model->mat;
    long double goc, psi_d, alpha_deg;
    int divergent;
    long double q = q_ld(&a, (m->effects & TSB_EFFECT_MASKING) != 0, &goc,
                         &psi_d, &alpha_deg, &divergent);
    if (divergent) return TSB_ERR_DIVERGENT;
    long double D = tsb_facet_D_ld(m->c, alpha_deg);
    long double cd = psi_d; /* cos psi' */
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        long double F = (m->effects & TSB_EFFECT_FRESNEL)
                            ? tsb_fresnel_ld(cd, m->n[c], m->k[c]) : 1.0L;
        long double rd = (m->effects & TSB_EFFECT_DIFFUSE) ? m->rho_d[c] : 0.0L;
        rho[c] = rd + m->s[c] * F * D * q; /* eq. (12) */
    }
    return TSB_OK;
}

tsb_status tsb_g_over_cos_reference_deg(double psi_deg, double theta_deg,
                                        double phi_deg, long double *value)
{
    if (!value) return TSB_ERR_NULL;
    *value = 0;
    tsb_canon_ld a;
    tsb_status st = tsb_canon_angles_ld(psi_deg, theta_deg, phi_deg, &a);
    if (st != TSB_OK) return st;
    if (!(a.cp > 0) || !(a.ct >= 0)) return TSB_OK;
    long double goc, psi_d, alpha_deg;
    int divergent;
    q_ld(&a, 1, &goc, &psi_d, &alpha_deg, &divergent);
    *value = goc;
    return TSB_OK;
}
