/* real.h - the one precision switch of the paper's path (internal).
 *
 * The paper's path (angles, eq. 14, Table I, F, D) is written once with
 * REAL for its type, RFN(f) for its libm functions, RLIT(x) for its
 * constants and RNAME(n) for its names. CMake compiles those files twice:
 * as they are, in double, giving the library's own functions, and with
 * -DTSB_REAL_LD, in long double, giving the reference the tests and the
 * bench hold the double paths against (names ending in _ld). So the two
 * differ by rounding only, never by a second reading of the paper. A file
 * compiled twice fences its double-only parts with #ifndef TSB_REAL_LD. */
#ifndef TSB_REAL_H
#define TSB_REAL_H

#include "tsbrdf.h"

#ifdef TSB_REAL_LD
#define REAL long double
#define RNAME(n) n##_ld
#define RFN(f) f##l
#define RLIT(x) x##L
#else
#define REAL double
#define RNAME(n) n
#define RFN(f) f
#define RLIT(x) x
#endif
#define REAL_PI RLIT(3.14159265358979323846264338327950288)

/* Paper angles reduced once: zeniths in [0, 180] degrees (a zenith outside
 * it is the same direction seen from the other azimuth, which flips phi by
 * 180 degrees exactly, by sign changes), with the sines and cosines the
 * half-angle identities need (angles.c). */
typedef struct RNAME(tsb_canon) {
    REAL psi, theta;   /* degrees, in [0, 180]                          */
    REAL sp, cp;       /* sin, cos psi                                  */
    REAL st, ct;       /* sin, cos theta                                */
    REAL sf, cf;       /* sin, cos phi                                  */
    REAL sf2, cf2;     /* sin^2(phi / 2), cos^2(phi / 2)                */
    REAL sm, cm;       /* sin, cos of (theta + psi) / 2                 */
    REAL sh, ch;       /* sin, cos of (theta - psi) / 2                 */
} RNAME(tsb_canon);

#ifdef TSB_REAL_LD
/* tsb_paper_angles (tsbrdf.h) in long double. */
typedef struct tsb_paper_angles_ld {
    REAL psi, psi_d, alpha, beta1, beta2, psi_p, theta_p, proj_o;
    REAL cos_psi_d, cos_psi_p, cos_theta_p;
} tsb_paper_angles_ld;
#endif

/* angles.c */
void RNAME(tsb_sincos_deg)(REAL deg, REAL *s, REAL *c);
tsb_status RNAME(tsb_canon_angles)(REAL psi_deg, REAL theta_deg,
                                   REAL phi_deg, RNAME(tsb_canon) *a);
/* pair.c: eq. (14) */
tsb_status RNAME(tsb_paper_angles_canon)(const RNAME(tsb_canon) *a,
                                         RNAME(tsb_paper_angles) *out);
/* masking.c: Table I */
REAL RNAME(tsb_g_table1)(REAL psi_p, REAL theta_p);
REAL RNAME(tsb_g_table1_over_cos)(REAL psi_p, REAL theta_p);
REAL RNAME(tsb_g_table1_over_cos_c)(REAL psi_p, REAL theta_p, REAL cos_psi_p,
                                    REAL cos_theta_p);
/* q = G / (cos psi cos th) along the paper's path: (G / cos th_p) over the
 * projection of w_o on the plane (z, h), over cos psi; *g_over_cos (if not
 * NULL) gets G / cos th. */
REAL RNAME(tsb_q_table1)(const RNAME(tsb_paper_angles) *p, REAL cos_psi,
                         REAL *g_over_cos);
/* fresnel.c */
REAL RNAME(tsb_fresnel)(REAL cos_i, REAL n, REAL k);
/* facets.c: eq. (5) */
REAL RNAME(tsb_facet_D)(REAL c_per_deg, REAL alpha_deg);

#endif
