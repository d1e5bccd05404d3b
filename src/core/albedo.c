/* albedo.c - the directional-hemispherical reflectance
 *     A(psi) = int rho(psi; th, ph) cos th d(omega_o)
 * with an estimate of its quadrature error.
 *
 * The diffuse term integrates to pi rho_d exactly and is added as such. The
 * specular term is integrated over the facet normal h, where its lobe is
 * compact: d(omega_o) = 4 (w_i . h) d(omega_h) (the Jacobian behind
 * eq. 10), so
 *     A_s = int s F G D / cos psi * 4 (w_i . h) sin(alpha) d(alpha) d(phi_h)
 * over the h whose reflection w_o = 2 (w_i . h) h - w_i is above the
 * horizon. alpha runs to where D < e^-49 (7 / c degrees, or 90) or to the
 * horizon, whichever is first; phi_h over [0, pi] twice (the lobe is
 * symmetric in y). Both axes use composite
 * 8-point Gauss-Legendre panels. The error estimate is the larger of
 * |A(N) - A(N/2)| and |A(N/2) - A(N/4)|: G's kink and the cut-off make the
 * convergence low-order and uneven, and the larger difference is what
 * bounded the true error in our tests. */
#include "core.h"

#include <math.h>
#include <string.h>

/* The specular albedo with `panels` panels per axis. For each phi_h the
 * alpha range ends where w_o reaches the horizon, so that no panel holds
 * that edge: w_o . z = cos psi cos 2a - sin psi cos phi_h sin 2a
 * = R cos(2a + d) with d = atan2(sin psi cos phi_h, cos psi), which is >= 0
 * for a <= (pi/2 - d) / 2 (and then w_i . h > 0 too). */
static void spec_albedo(const tsb_model *m, double psi_deg, int panels,
                        double out[TSB_CHANNELS])
{
    double sp, cp;
    tsb_sincos_deg(psi_deg, &sp, &cp);
    double top = (m->mat.c > 0.0 && 7.0 / m->mat.c < 90.0 ? 7.0 / m->mat.c : 90.0) * TSB_DEG;
    double hp = TSB_PI / panels;
    double acc[TSB_CHANNELS] = { 0.0, 0.0, 0.0 };
    const tsb_vec3 wi = { -sp, 0.0, cp };
    for (int pf = 0; pf < panels; ++pf) {
        for (int qf = 0; qf < 8; ++qf) {
            double xf = tsb_gl8_x[qf & 3] * (qf < 4 ? -1.0 : 1.0);
            double phi = (pf + 0.5 + 0.5 * xf) * hp;
            double wf = tsb_gl8_w[qf & 3] * 0.5 * hp;
            double cf = cos(phi), sf = sin(phi);
            double edge = 0.5 * (0.5 * TSB_PI - atan2(sp * cf, cp));
            double amax = edge < top ? edge : top;
            double ha = amax / panels;
            for (int pa = 0; pa < panels; ++pa) {
                for (int qa = 0; qa < 8; ++qa) {
                    double xa = tsb_gl8_x[qa & 3] * (qa < 4 ? -1.0 : 1.0);
                    double alpha = (pa + 0.5 + 0.5 * xa) * ha;
                    double wa = tsb_gl8_w[qa & 3] * 0.5 * ha;
                    double sa = sin(alpha), ca = cos(alpha);
                    tsb_vec3 h = { sa * cf, sa * sf, ca };
                    double cd = wi.x * h.x + wi.z * h.z; /* w_i . h */
                    tsb_vec3 wo = { 2.0 * cd * h.x + sp, 2.0 * cd * h.y,
                                    2.0 * cd * h.z - cp };
                    tsb_pair pair;
                    double rho[TSB_CHANNELS];
                    if (tsb_pair_from_vectors(wi, wo, &pair) != TSB_OK) continue;
                    if (tsb_eval_pair(m, &pair, rho) != TSB_OK) continue;
                    /* 2: phi_h over [0, pi] stands for [0, 2 pi] */
                    double w = 2.0 * wa * wf * sa * 4.0 * cd * pair.cos_o;
                    for (int c = 0; c < TSB_CHANNELS; ++c) acc[c] += rho[c] * w;
                }
            }
        }
    }
    memcpy(out, acc, sizeof acc);
}

tsb_status tsb_albedo_deg(const tsb_model *model, double psi_deg, int samples,
                          double albedo[TSB_CHANNELS],
                          double error[TSB_CHANNELS])
{
    if (!model || !albedo || !error) return TSB_ERR_NULL;
    if (!isfinite(psi_deg) || psi_deg < 0.0 || !(psi_deg < 90.0))
        return TSB_ERR_RANGE;
    if (samples == 0) samples = TSB_ALBEDO_DEFAULT_SAMPLES;
    if (samples < 16 || samples > TSB_ALBEDO_MAX_SAMPLES) return TSB_ERR_RANGE;
    tsb_status st = tsb_material_check(&model->mat);
    if (st != TSB_OK) return st;
    /* The specular part alone: the diffuse part is pi rho_d exactly. */
    tsb_model spec = *model;
    spec.mat.effects &= ~TSB_EFFECT_DIFFUSE;
    spec.path = TSB_PATH_VECTOR;
    int panels = (samples + 7) / 8;
    double fine[TSB_CHANNELS], coarse[TSB_CHANNELS], coarser[TSB_CHANNELS];
    spec_albedo(&spec, psi_deg, panels, fine);
    spec_albedo(&spec, psi_deg, (panels + 1) / 2, coarse);
    spec_albedo(&spec, psi_deg, (panels + 3) / 4, coarser);
    int diffuse = (model->mat.effects & TSB_EFFECT_DIFFUSE) != 0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        albedo[c] = fine[c] + (diffuse ? TSB_PI * model->mat.rho_d[c] : 0.0);
        /* G's kink (its min) and the lobe's cut-off slow the rule to a low
         * order, unevenly: take the larger of the last two differences. */
        double d1 = fabs(fine[c] - coarse[c]), d2 = fabs(coarse[c] - coarser[c]);
        error[c] = d1 > d2 ? d1 : d2;
    }
    return TSB_OK;
}
