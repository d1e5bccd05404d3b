/* facets.inc - D of eq. (5) in one precision (template: see real_double.h,
 * real_ld.h). */
REAL RNAME(tsb_facet_D)(REAL c_per_deg, REAL alpha_deg)
{
    REAL t = c_per_deg * alpha_deg;
    return RFN(exp)(-t * t);
}
