/* paper_real.h - the paper's path in one precision (internal): declared
 * for REAL as set by real_double.h or real_ld.h. Included once per
 * precision. */
#include "tsbrdf.h"

#ifdef TSB_REAL_IS_LD
#ifdef TSB_PAPER_REAL_LD
#define TSB_PAPER_REAL_SKIP
#else
#define TSB_PAPER_REAL_LD
#endif
#else
#ifdef TSB_PAPER_REAL_D
#define TSB_PAPER_REAL_SKIP
#else
#define TSB_PAPER_REAL_D
#endif
#endif

#ifndef TSB_PAPER_REAL_SKIP

/* Paper angles reduced once: zeniths in [0, 180] degrees (a zenith outside
 * it is the same direction seen from the other azimuth, which flips phi by
 * 180 degrees exactly, by sign changes), with the sines and cosines the
 * half-angle identities need. */
typedef struct RNAME(tsb_canon) {
    REAL psi, theta;   /* degrees, in [0, 180]                          */
    REAL sp, cp;       /* sin, cos psi                                  */
    REAL st, ct;       /* sin, cos theta                                */
    REAL sf, cf;       /* sin, cos phi                                  */
    REAL sf2, cf2;     /* sin^2(phi / 2), cos^2(phi / 2)                */
    REAL sm, cm;       /* sin, cos of (theta + psi) / 2                 */
    REAL sh, ch;       /* sin, cos of (theta - psi) / 2                 */
} RNAME(tsb_canon);

#ifdef TSB_REAL_IS_LD
/* tsb_paper_angles in long double. */
typedef struct tsb_paper_angles_ld {
    REAL psi, psi_d, alpha, beta1, beta2, psi_p, theta_p, proj_o;
    REAL cos_psi_d, cos_psi_p, cos_theta_p;
} tsb_paper_angles_ld;
#endif

void RNAME(tsb_sincos_deg)(REAL deg, REAL *s, REAL *c);       /* angles.inc */
tsb_status RNAME(tsb_canon_angles)(REAL psi_deg, REAL theta_deg,
                                   REAL phi_deg, RNAME(tsb_canon) *a);
tsb_status RNAME(tsb_paper_angles_canon)(const RNAME(tsb_canon) *a,
                                         RNAME(tsb_paper_angles) *out);
REAL RNAME(tsb_g_table1)(REAL psi_p, REAL theta_p);           /* masking_table1.inc */
REAL RNAME(tsb_g_table1_over_cos)(REAL psi_p, REAL theta_p);
REAL RNAME(tsb_g_table1_over_cos_c)(REAL psi_p, REAL theta_p, REAL cos_psi_p,
                                    REAL cos_theta_p);
REAL RNAME(tsb_fresnel)(REAL cos_i, REAL n, REAL k);           /* fresnel.inc */
REAL RNAME(tsb_facet_D)(REAL c_per_deg, REAL alpha_deg);       /* facets.inc */

#endif /* TSB_PAPER_REAL_SKIP */
#undef TSB_PAPER_REAL_SKIP
