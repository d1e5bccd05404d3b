/* fast.h - eq. (12) along vectors, the fast path (internal): what tsb_eval()
 * computes first for a vector-path model, one pair at a time (model.c), and
 * what tsb_eval_n() computes for many pairs at a time (batch.c), whose
 * loops the compiler vectorizes. One code for both, inline.
 *
 * The careful path (pair.c, masking.c, fresnel.c, model.c) forms every
 * cosine and sine of the pair with hypot and divisions, so that it holds
 * its digits to the horizon, at w_i ~ -w_o and at the ends of the range;
 * it costs some 25 divisions and square roots a pair and 10 calls of
 * hypot. Away from those places the same quantities come from fewer
 * operations (8 divisions and square roots, 6 for unit vectors, plus 4
 * for each distinct (n, k)) at a few ulp each. So the fast path computes the pair's value
 * together with a bound on its relative difference from the careful path,
 * and a pair whose bound exceeds TSB_FAST_TOL, or that needs the careful
 * path's care, goes the careful way (the callers do that).
 *
 * With l_i = |w_i|, l_o = |w_o| and unit i, o, s = i + o:
 *   1 / l_i = l_o / (l_i l_o), 1 / l_o = l_i / (l_i l_o)   (one division)
 *   |s|^2 + |o - i|^2 = 4, so cos psi' = |s| / 2
 *   m = 2 cos(alpha) / cos(psi') = 4 s_z / |s|^2
 *   q = G / (cos psi cos th) = min(1, m lo) / (lo hi)  (masking.c)
 *   alpha = atan2(|s_xy|, s_z) inline (tsb_fast_alpha),
 *   D q = exp(-(k alpha)^2) q
 * and the Fresnel factor (fresnel.c's form) with one division instead of
 * four: below. */
#ifndef TSB_FAST_H
#define TSB_FAST_H

#include <math.h>

/* Inlined whatever its size, so that the batch loops see its body and
 * vectorize it. */
#if defined(__GNUC__)
#define TSB_FAST_INLINE static inline __attribute__((always_inline))
#else
#define TSB_FAST_INLINE static inline
#endif

/* A pair whose fast value may differ from the careful one by more than
 * this (relative, per channel) goes the careful way. tsb_eval_n()
 * promises 1e-13; the tests hold both paths to it on 10^6 random pairs and
 * the hard cases. */
#define TSB_FAST_TOL 2e-14

/* alpha = atan2(y, x) for y >= 0, x > 0, within ~1 ulp, with one division
 * and no branches: the argument goes to |z| <= tan(pi/8) by
 *     y <= x tan(pi/8):       alpha = atan(y / x)
 *     y >= x / tan(pi/8):     alpha = pi/2 + atan(-x / y)
 *     else:                   alpha = pi/4 + atan((y - x) / (y + x))
 * (pi/4, pi/2 as high and low parts), and atan(z) = z - z (s1 + s2) there
 * is fdlibm's polynomial (s_atan.c), good to 1 ulp for |z| < 7/16:
 *   ====================================================
 *   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
 *
 *   Developed at SunSoft, a Sun Microsystems, Inc. business.
 *   Permission to use, copy, modify, and distribute this
 *   software is freely granted, provided that this notice
 *   is preserved.
 *   ====================================================
 * The call of libm's atan2 cost a fifth of tsb_eval, and libmvec's a
 * sixth of tsb_eval_n. */
TSB_FAST_INLINE double tsb_fast_alpha(double y, double x)
{
    const double t8 = 0.41421356237309503; /* tan(pi/8), rounded down */
    int lo = y <= t8 * x, hi = t8 * y >= x;
    double num = lo ? y : (hi ? -x : y - x);
    double den = lo ? x : (hi ? y : y + x);
    double base_hi = lo ? 0.0 : (hi ? 1.57079632679489655800e+00 : 7.85398163397448278999e-01);
    double base_lo = lo ? 0.0 : (hi ? 6.12323399573676603587e-17 : 3.06161699786838301793e-17);
    double z = num / den, z2 = z * z, w = z2 * z2;
    double s1 = z2 * (3.33333333333329318027e-01 +
                w * (1.42857142725034663711e-01 +
                w * (9.09088713343650656196e-02 +
                w * (6.66107313738753120669e-02 +
                w * (4.97687799461593236017e-02 +
                w * 1.62858201153657823623e-02)))));
    double s2 = w * (-1.99999999998764832476e-01 +
                w * (-1.11111104054623557880e-01 +
                w * (-7.69187620504482999495e-02 +
                w * (-5.83357013379057348645e-02 +
                w * -3.65315727442169155270e-02))));
    return base_hi + (base_lo + (z - z * (s1 + s2)));
}

/* q = G / (cos psi cos th) from the two cosines and m = 2 cos(alpha) /
 * cos(psi') (masking.c's tsb_q_of, with one division and no branch). */
TSB_FAST_INLINE double tsb_fast_q(int masking, double iz, double oz, double m)
{
    double lo_c = iz < oz ? iz : oz, hi_c = iz < oz ? oz : iz;
    double ml = m * lo_c;
    return ((masking & (ml < 1.0)) ? ml : 1.0) / (lo_c * hi_c);
}

/* The bound on the relative difference of D q from the careful path, for
 * unit vectors rounded to the last bit: a few ulp in q and exp (2e-15);
 * the last bits of the unit vectors, which reach s as an absolute error
 * of ~8e-16 and so |s| relatively as 8e-16 / |s| and alpha as 8e-16 / |s|
 * radians, that is 2 k^2 alpha 8e-16 / |s| in D; alpha's own few ulp
 * times 2 (k alpha)^2 = 2 t2 in D. inv_ls = 1 / |s|. */
TSB_FAST_INLINE double tsb_fast_err(double k2, double alpha, double t2, double inv_ls)
{
    return 2e-15 + 1e-15 * inv_ls + 1e-15 * t2 + 1.6e-15 * k2 * alpha * inv_ls;
}

/* The pair's geometry and D q. k2 = (c per radian)^2. newton = 1 (for one
 * pair at a time: a branch) normalizes a vector with |l^2 - 1| < 1e-8 by
 * one Newton step from 1 for 1 / l, 1.5 - l^2 / 2, whose error
 * (3/8) (l^2 - 1)^2 is below 4e-17, instead of two square roots and a
 * division; the batch loops pass 0 (there the square roots are not what
 * limits the loop, and a per-block length check cost more than it saved).
 * Returns 1 when the
 * fast path holds for the pair: both lengths in [1e-100, 1e100], both
 * directions above 1e-100 (in z of the unit vector), |w_i + w_o|^2 > 0.01
 * (near w_i = -w_o the last bits of the unit vectors become relative
 * errors of s), (k alpha)^2 < 600 (D not near the bottom of the range) and
 * q < 1e290. Then *cos_d = cos psi', *dq = D q and *err the bound on the
 * relative difference of D q from the careful path (tsb_fast_fresnel
 * bounds F's). Else *below = 1 when a direction is clearly below the
 * horizon (rho = 0 without more work). */
TSB_FAST_INLINE int tsb_fast_pair(double k2, int masking, int newton, double ix,
                                  double iy, double iz, double ox, double oy,
                                  double oz, double *cos_d, double *dq,
                                  double *err, int *below)
{
    const double tiny = 1e-100;
    double li2 = ix * ix + iy * iy + iz * iz;
    double lo2 = ox * ox + oy * oy + oz * oz;
    /* & not &&: no branches, so that the batch loop vectorizes */
    int good = (li2 > 1e-200) & (li2 < 1e200) & (lo2 > 1e-200) & (lo2 < 1e200);
    double ri, ro;
    if (newton && fabs(li2 - 1.0) < 1e-8 && fabs(lo2 - 1.0) < 1e-8) {
        ri = 1.5 - 0.5 * li2;
        ro = 1.5 - 0.5 * lo2;
    } else {
        double li = sqrt(li2), lo = sqrt(lo2), inv = 1.0 / (li * lo);
        ri = lo * inv;
        ro = li * inv;
    }
    ix *= ri; iy *= ri; iz *= ri;
    ox *= ro; oy *= ro; oz *= ro;
    *below = good & ((iz < -tiny) | (oz < -tiny));
    good = good & (iz > tiny) & (oz > tiny);
    double sx = ix + ox, sy = iy + oy, sz = iz + oz;
    double sxy2 = sx * sx + sy * sy, ss = sxy2 + sz * sz;
    good = good & (ss > 0.01);
    double ls = sqrt(ss), inv_ss = 1.0 / ss;
    *cos_d = 0.5 * ls;
    double q = tsb_fast_q(masking, iz, oz, 4.0 * sz * inv_ss);
    double alpha = tsb_fast_alpha(sqrt(sxy2), sz);
    double t2 = k2 * alpha * alpha;
    good = good & (t2 < 600.0) & (q < 1e290);
    *dq = exp(-t2) * q;
    *err = tsb_fast_err(k2, alpha, t2, ls * inv_ss); /* 1 / |s| = |s| / |s|^2 */
    return good;
}

/* 1 when channel (n, k) may use tsb_fast_fresnel: its products stay far
 * inside the range for n, k <= TSB_MAX_INDEX (1e6) and n, k not tiny. */
TSB_FAST_INLINE int tsb_fast_fresnel_ok(double n, double k)
{
    return n >= 1e-50 && (k == 0.0 || k >= 1e-50);
}

/* F(psi', n - ik) of fresnel.c for cos psi' = c in [0.05, 1], with one
 * division, and in *err a bound on its relative difference from
 * fresnel.c's value at the careful path's cos psi'. fresnel.c takes a and
 * b from a^2 + b^2 = w, a^2 - b^2 = t0, a b = n k; here with P = w + |t0|
 * (no cancellation),
 *     t0 >= 0: a^2 = P / 2, b^2 = 2 n^2 k^2 / P;  t0 < 0: the other way,
 * and F = (Rs + Rp) / 2 = Ns (Dp + Np) / (2 Ds Dp) over the common
 * denominators: Rs = Ns / Ds, Rp = Rs Np / Dp, Ds = (a + c)^2 ((a + c)^2
 * + b^2) and Ns = ((a - c)^2 + b^2) (a + c)^2, or, where a ~ c would
 * cancel, Ns = (a^2 - c^2)^2 + b^2 (a + c)^2 with a^2 - c^2 = (n - 1)
 * (n + 1) - k^2 + b^2 (as fresnel.c). n = 1, k = 0 gives 0 there; the
 * callers never call this for that channel.
 *
 * The bound: a few ulp of the arithmetic, and the few ulp by which c
 * differs from the careful path's cos psi', amplified where F is
 * ill-conditioned: near a dielectric's critical angle (t0 -> 0 with n k
 * small) a = sqrt(t0) has the slope c / a, and F changes by ~1.6e-15 c / a
 * relatively for c's few ulp (3.5e-13 at n = 0.5, cos psi' 1e-5 from
 * critical). sqrt(P) ~ sqrt(2) min(a, b) there, and sqrt(x) <= 1 + x, so
 * 2e-15 (1 + c^2 / P) bounds it without another square root. */
TSB_FAST_INLINE double tsb_fast_fresnel(double c, double n, double k, double *err)
{
    c = c < 1.0 ? c : 1.0; /* |s| / 2 may round above 1 */
    double s2 = (1.0 - c) * (1.0 + c);
    double nn = (n - 1.0) * (n + 1.0) - k * k;
    double t0 = nn + c * c, nk = n * k;
    double w = sqrt(t0 * t0 + 4.0 * nk * nk);
    double P = w + fabs(t0);
    /* P = 0 only at the critical angle of a dielectric (k = 0, t0 = 0) */
    double inv_P = P > 0.0 ? 1.0 / P : 0.0;
    double R = 2.0 * nk * nk * inv_P;
    double a2 = t0 >= 0.0 ? 0.5 * P : R, b2 = t0 >= 0.0 ? R : 0.5 * P;
    double a = sqrt(a2), ap = a + c, ap2 = ap * ap;
    double am = a - c, x = nn + b2; /* x = a^2 - c^2 */
    double Ns = (a >= 0.5 * c && a <= 2.0 * c) ? x * x + b2 * ap2
                                                : (am * am + b2) * ap2;
    double Ds = ap2 * (ap2 + b2);
    double u = a * c - s2, v = a * c + s2, bc2 = b2 * c * c;
    double Np = u * u + bc2, Dp = v * v + bc2;
    *err = P > 0.0 ? 2e-15 * (1.0 + c * c * inv_P) : 1.0;
    return Ns * (Dp + Np) / (2.0 * Ds * Dp);
}

#endif
