/* geometry.h - paper angles reduced once, shared by the vector and the paper
 * paths (internal). */
#ifndef TSB_GEOMETRY_H
#define TSB_GEOMETRY_H

#include "tsbrdf.h"

/* tsb_canon, tsb_canon_angles and the rest of the paper's path in double
 * (paper_real.h). */
#include "real_double.h"
#include "paper_real.h"
#include "real_undef.h"

/* Fills a pair from s = w_i + w_o, d = w_o - w_i and the two cosines. */
void tsb_pair_finish(const double s[3], const double d[3], double cos_i,
                     double cos_o, tsb_pair *p);

#endif
