/* paper_geometry.inc - the spherical triangle of reflection, eq. (14), in
 * one precision (template: see real_double.h, real_ld.h; the derivation is
 * in paper_geometry.c). */
tsb_status RNAME(tsb_paper_angles_canon)(const RNAME(tsb_canon) *a,
                                         RNAME(tsb_paper_angles) *out)
{
    REAL sst = a->st * a->sp;

    /* psi' (eq. 14a). */
    REAL s2 = a->sh * a->sh + sst * a->cf2;
    REAL c2 = a->cm * a->cm + sst * a->sf2;
    REAL rs2 = RFN(sqrt)(s2), rc2 = RFN(sqrt)(c2), r2 = RFN(hypot)(rs2, rc2);
    REAL psi_d = RFN(atan2)(rs2, rc2);
    /* sin and cos from the same two numbers, not from the angle: near
     * 90 deg cos(psi') of the angle would lose its relative digits */
    REAL sd = rs2 / r2, cd = rc2 / r2;

    /* beta_1 (eq. 14e): cos th sin psi + cos psi sin th cos ph without
     * cancellation, as sin(psi+th) - 2 cos psi sin th sin^2(ph/2) or
     * sin(psi-th) + 2 cos psi sin th cos^2(ph/2). */
    REAL bx = a->cf >= RLIT(0.0)
        ? RLIT(2.0) * a->sm * a->cm - RLIT(2.0) * a->cp * a->st * a->sf2
        : -RLIT(2.0) * a->sh * a->ch + RLIT(2.0) * a->cp * a->st * a->cf2;
    REAL by = a->sf * a->st;
    REAL beta1 = (bx == RLIT(0.0) && by == RLIT(0.0)) ? RLIT(0.0) : RFN(atan2)(by, bx);
    REAL sb1 = RFN(sin)(RLIT(0.5) * beta1);

    /* alpha (eq. 14b), haversine form. */
    REAL psi = a->psi * (REAL_PI / RLIT(180.0));
    /* sin and cos of psi - psi' from the sines and cosines: where psi and
     * psi' both near 90 deg their difference as angles keeps only an
     * absolute ulp of pi/2 */
    REAL sdiff = a->sp * cd - a->cp * sd, cdiff = a->cp * cd + a->sp * sd;
    REAL shalf = sdiff / RFN(sqrt)(RLIT(2.0) * (RLIT(1.0) + cdiff));
    REAL hav = shalf * shalf + a->sp * sd * sb1 * sb1;
    REAL alpha = RLIT(2.0) * RFN(asin)(RFN(sqrt)(hav < RLIT(1.0) ? hav : RLIT(1.0)));

    /* gamma = pi - beta_2 (eq. 14f), from the laws of sines and cosines in
     * the triangle Z Q V; the cosine part written as
     * sin(psi - psi') + 2 cos psi sin psi' sin^2(beta_1/2). */
    REAL gy = RFN(sin)(beta1) * sd;
    REAL gx = sdiff + RLIT(2.0) * a->cp * sd * sb1 * sb1;
    REAL gr = RFN(hypot)(gx, gy);
    REAL cos_g = RLIT(1.0), sin_g = RLIT(0.0);  /* alpha = 0: any plane; take ph's */
    if (gr > RLIT(0.0)) { cos_g = gx / gr; sin_g = gy / gr; }
    REAL beta2 = REAL_PI - RFN(atan2)(sin_g, cos_g);
    REAL cos_b2 = -cos_g;

    /* Projections (eq. 14c). */
    REAL py = a->sp * RFN(fabs)(cos_b2), pr = RFN(hypot)(py, a->cp);
    REAL psi_p = RFN(atan2)(py, a->cp);
    REAL sign = cos_b2 >= RLIT(0.0) ? RLIT(1.0) : -RLIT(1.0);
    REAL theta_p = psi_p + RLIT(2.0) * sign * alpha;
    /* their cosines from the same quantities, not from the angles: near
     * 90 deg cos(angle) would lose the relative digits G needs */
    REAL cpp = pr > RLIT(0.0) ? a->cp / pr : RLIT(1.0);
    REAL spp = pr > RLIT(0.0) ? py / pr : RLIT(0.0);
    REAL sa = RFN(sin)(alpha), ca = RFN(cos)(alpha);
    REAL ctp = cpp * (RLIT(1.0) - RLIT(2.0) * sa * sa) - spp * sign * RLIT(2.0) * sa * ca;
    /* |w_o projected on the plane (z, h)|: w_o . u' = sin th cos(ph - beta_2)
     * and cos(ph - beta_2) = -cos ph cos gamma + sin ph sin gamma. */
    REAL cpb = -a->cf * cos_g + a->sf * sin_g;
    REAL proj = RFN(hypot)(a->ct, a->st * cpb);

    out->psi = psi;
    out->psi_d = psi_d;
    out->alpha = alpha;
    out->beta1 = beta1;
    out->beta2 = beta2;
    out->psi_p = psi_p;
    out->theta_p = theta_p;
    out->proj_o = proj;
    out->cos_psi_d = cd;
    out->cos_psi_p = cpp;
    out->cos_theta_p = RFN(fabs)(ctp);
    return TSB_OK;
}
