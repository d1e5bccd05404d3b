/* canon.inc - paper angles reduced once, with the sines and cosines of
 * the half-angle identities (template: see real_double.h, real_ld.h). */
/* Reduces a zenith angle to [0, 180] degrees; returns 1 if the direction's
 * azimuth flipped by 180 degrees. */
static int RNAME(canon_zenith)(REAL *z)
{
    int flip = 0;
    REAL r = RFN(fmod)(*z, RLIT(360.0)); /* exact, in (-360, 360) */
    if (r < 0) { r = -r; flip = !flip; }
    if (r > RLIT(180.0)) { r = RLIT(360.0) - r; flip = !flip; } /* exact (Sterbenz) */
    *z = r;
    return flip;
}

tsb_status RNAME(tsb_canon_angles)(REAL psi_deg, REAL theta_deg,
                                   REAL phi_deg, RNAME(tsb_canon) *a)
{
    if (!a) return TSB_ERR_NULL;
    if (!isfinite(psi_deg) || !isfinite(theta_deg) || !isfinite(phi_deg))
        return TSB_ERR_RANGE;
    int flip = RNAME(canon_zenith)(&psi_deg) ^ RNAME(canon_zenith)(&theta_deg);
    a->psi = psi_deg;
    a->theta = theta_deg;
    RNAME(tsb_sincos_deg)(psi_deg, &a->sp, &a->cp);
    RNAME(tsb_sincos_deg)(theta_deg, &a->st, &a->ct);
    RNAME(tsb_sincos_deg)(phi_deg, &a->sf, &a->cf);
    REAL hs, hc;
    RNAME(tsb_sincos_deg)(RLIT(0.5) * phi_deg, &hs, &hc);
    a->sf2 = hs * hs;
    a->cf2 = hc * hc;
    if (flip) {
        REAL t = a->sf2;
        a->sf = -a->sf;
        a->cf = -a->cf;
        a->sf2 = a->cf2;
        a->cf2 = t;
    }
    if (theta_deg >= RLIT(45.0) && psi_deg >= RLIT(45.0)) {
        /* Both near grazing: (th + psi) / 2 near 90 would round to an ulp of
         * 90, a large relative error of its small cosine; 90 - th and
         * 90 - psi are exact here (Sterbenz), so take the complement. */
        REAL u = RLIT(0.5) * ((RLIT(90.0) - theta_deg) + (RLIT(90.0) - psi_deg));
        RNAME(tsb_sincos_deg)(u, &a->cm, &a->sm);
    } else {
        RNAME(tsb_sincos_deg)(RLIT(0.5) * (theta_deg + psi_deg), &a->sm, &a->cm);
    }
    RNAME(tsb_sincos_deg)(RLIT(0.5) * (theta_deg - psi_deg), &a->sh, &a->ch);
    return TSB_OK;
}

