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
 * operations (7 divisions and square roots, 4 for unit vectors, plus 3
 * for each distinct (n, k), or none where one pair at a time takes F from
 * the model's table: fresnel_table.c) at a few ulp each. So the
 * fast path computes the pair's value
 * together with a bound on its relative difference from the careful path,
 * and a pair whose bound exceeds TSB_FAST_TOL, or that needs the careful
 * path's care, goes the careful way (the callers do that).
 *
 * With l_i = |w_i|, l_o = |w_o| and unit i, o, s = i + o:
 *   1 / l_i = l_o / (l_i l_o), 1 / l_o = l_i / (l_i l_o)   (one division)
 *   |s|^2 + |o - i|^2 = 4, so cos psi' = |s| / 2
 *   m = 2 cos(alpha) / cos(psi') = 4 s_z / |s|^2
 *   q = G / (cos psi cos th) = min(1, m lo) / (lo hi)  (masking.c; q and
 *       1 / |s|^2 from one division, tsb_fast_q)
 *   alpha = atan2(|s_xy|, s_z) inline (tsb_fast_alpha),
 *   D q = exp(-(k alpha)^2) q, exp inline too (tsb_fast_exp)
 * and the Fresnel factor (fresnel.c's form) with one division instead of
 * four and two square roots: below. Inline code, not calls of libm, so that the batch loops
 * vectorize without libmvec and keep their values in registers. */
#ifndef TSB_FAST_H
#define TSB_FAST_H

#include "core.h"

#include <math.h>
#include <string.h>

/* Inlined whatever its size, so that the batch loops see its body and
 * vectorize it. */
#if defined(__GNUC__)
#define TSB_FAST_INLINE static inline __attribute__((always_inline))
#else
#define TSB_FAST_INLINE static inline
#endif

/* Forms of the fast path's callers for what the processor has: GCC on
 * x86-64 compiles them for FMA (and the batch kernel for AVX2 and
 * AVX-512 too) beside the baseline, and picks one per call by
 * __builtin_cpu_supports (libgcc's table, filled before main; no state of
 * the library's). GCC's target_clones cannot ask for AVX2 and FMA together
 * in one clone (a comma separates clones, and its "arch=x86-64-v3" clone
 * was not chosen on an AMD Zen 3 that has both), and without FMA the AVX2
 * kernel ran ~20% slower; so the forms are written out. TSB_NO_CLONES
 * builds the baseline alone. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    !defined(TSB_NO_CLONES)
#define TSB_DISPATCH 1
#define TSB_HAS_FMA() __builtin_cpu_supports("fma")
/* The one-pair FMA forms (tsb_eval, tsb_sample_dir, tsb_pdf): FMA, and
 * a * b + c fused, which -std=c99 leaves off */
#define TSB_FMA_FORM __attribute__((target("fma"), optimize("fp-contract=fast")))
#endif

/* 1 when what the one-pair sampler indexes by is as tsb_model_init()
 * makes it: the path, and each channel's fresnel_src a channel at or
 * before it that is its own source. The values it trusts, as tsb_eval
 * does: checked as tsb_model_check does (one & of comparisons, no
 * branch), they took 12% of a sample (A/B in one process, Zen 5). */
TSB_FAST_INLINE int tsb_model_indices_ok(const tsb_model *m)
{
    int ok = (m->path == TSB_PATH_VECTOR) | (m->path == TSB_PATH_PAPER);
    for (int c = 0; c < TSB_CHANNELS; ++c)
        ok &= (unsigned)m->fresnel_src[c] <= (unsigned)c;
    if (!ok) return 0;
    for (int c = 0; c < TSB_CHANNELS; ++c)
        if (m->fresnel_src[m->fresnel_src[c]] != m->fresnel_src[c]) return 0;
    return 1;
}

/* A pair whose fast value may differ from the careful one by more than
 * this (relative, per channel) goes the careful way. tsb_eval_n()
 * promises 1e-13; the tests hold both paths to it on 10^6 random pairs and
 * the hard cases, and the worst seen is 1.6e-14. At 2e-14, 0.5% of random
 * pairs for paper-al and 1.6% for gold went the careful way (most where
 * |w_i + w_o| is small and the last bits of the unit vectors move alpha);
 * at 5e-14, 0.04% and 0.08%, and tsb_eval_n for gold ran 23% faster. */
#define TSB_FAST_TOL 5e-14

/* p[0] + p[1] x + ... + p[9] x^9 + top x^10 by Estrin's scheme, given
 * x^2, x^4 and x^8: pairs, then x^2, x^4, x^8. One chain of 5 steps where
 * Horner's has 10: one pair at a time (tsb_eval, tsb_sample_dir) waits on
 * its chains. top is p[10] for degree 10 (tsb_fast_estrin10: fdlibm's atan
 * in tsb_fast_alpha, the sampler's sin and cos in sample.h) and p[10] +
 * x p[11] for degree 11 (the Fresnel table's pieces). */
TSB_FAST_INLINE double tsb_fast_estrin(double x, double x2, double x4, double x8,
                                       const double *p, double top)
{
    return ((p[0] + x * p[1]) + x2 * (p[2] + x * p[3])) +
           x4 * ((p[4] + x * p[5]) + x2 * (p[6] + x * p[7])) +
           x8 * ((p[8] + x * p[9]) + x2 * top);
}

TSB_FAST_INLINE double tsb_fast_estrin10(double x, double x2, double x4, double x8,
                                         const double p[11])
{
    return tsb_fast_estrin(x, x2, x4, x8, p, p[10]);
}

/* alpha = atan2(y, x) for y >= 0, x > 0, within ~1 ulp, with one division
 * and no branches: the argument goes to |z| <= tan(pi/8) by
 *     y <= x tan(pi/8):       alpha = atan(y / x)
 *     y >= x / tan(pi/8):     alpha = pi/2 + atan(-x / y)
 *     else:                   alpha = pi/4 + atan((y - x) / (y + x))
 * (pi/4, pi/2 as high and low parts), and atan(z) there is fdlibm's
 * polynomial (s_atan.c), good to 1 ulp for |z| < 7/16:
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
    /* selects on the comparisons themselves (see tsb_fast_fresnel) */
    double num = t8 * y >= x ? -x : y - x, den = t8 * y >= x ? y : y + x;
    double base_hi = t8 * y >= x ? 1.57079632679489655800e+00 : 7.85398163397448278999e-01;
    double base_lo = t8 * y >= x ? 6.12323399573676603587e-17 : 3.06161699786838301793e-17;
    num = y <= t8 * x ? y : num;
    den = y <= t8 * x ? x : den;
    base_hi = y <= t8 * x ? 0.0 : base_hi;
    base_lo = y <= t8 * x ? 0.0 : base_lo;
    /* fdlibm's polynomial, z - z w P(w) with w = z^2 and P of degree 10
     * (fdlibm's aT[]), by Estrin's scheme instead of fdlibm's two Horner
     * chains: tsb_eval 5-7% faster, tsb_eval_n where it was (+-2%; A/B in
     * one process). */
    static const double aT[11] = {
        3.33333333333329318027e-01, -1.99999999998764832476e-01,
        1.42857142725034663711e-01, -1.11111104054623557880e-01,
        9.09088713343650656196e-02, -7.69187620504482999495e-02,
        6.66107313738753120669e-02, -5.83357013379057348645e-02,
        4.97687799461593236017e-02, -3.65315727442169155270e-02,
        1.62858201153657823623e-02
    };
    double z = num / den, w = z * z, w2 = w * w, w4 = w2 * w2, w8 = w4 * w4;
    double P = tsb_fast_estrin10(w, w2, w4, w8, aT);
    return base_hi + (base_lo + (z - (z * w) * P));
}

/* exp(-t) for 0 <= t <= 708, within 2 ulp of libm's exp (test_batch
 * holds it to 3 ulp): t = j ln 2 - r with j an integer and |r| <= ln(2) / 2
 * (ln 2 in a high part whose products with j below 2^11 are exact, and a
 * low part), exp(-t) = 2^-j exp(r), and exp(r) by its Taylor
 * polynomial of degree 13 (the rest is below 4e-18 relative). j comes
 * from adding 1.5 2^52, which rounds -t / ln 2 to an integer in the low
 * bits of the sum, and 2^-j is those bits moved to the exponent field: no
 * conversion of a double to an integer, which AVX2 has no vector form of.
 * j <= 1022, so 2^-j stays normal. libmvec's vector exp took a sixth of
 * tsb_eval_n, and inline the values of the batch loop stay in registers.
 * The polynomial by Estrin's scheme, below. */
TSB_FAST_INLINE double tsb_fast_exp(double t)
{
    const double shift = 0x1.8p52, inv_ln2 = 1.4426950408889634074;
    const double ln2_hi = 6.93147180369123816490e-01; /* 32 bits */
    const double ln2_lo = 1.90821492927058770002e-10;
    double jd = -t * inv_ln2 + shift;
    unsigned long long jbits, sbits;
    memcpy(&jbits, &jd, sizeof jbits);
    jd -= shift;
    /* j ln2_hi is exact, and -t - j ln2_hi too (Sterbenz: the two are
     * within a factor 2 for j != 0) */
    double r = (-t - jd * ln2_hi) - jd * ln2_lo;
    /* Estrin's scheme for the terms from r^2 / 2! on, 1 + (r + r^2 E)
     * with E = (c2 + r^2 c4) + r^4 ((c6 + r^2 c8) + r^4 (c10 + r^2 c12)),
     * c_i = 1 / i! + r / (i + 1)!, and 1 and r added last, where their
     * roundings are small (1 ulp seen, against Horner's 2): a chain of 7
     * steps instead of Horner's 13, and tsb_eval_n 1-2% faster (A/B in
     * one process). */
    double r2 = r * r, r4 = r2 * r2;
    double c2 = 0.5 + r * (1.0 / 6.0), c4 = 1.0 / 24.0 + r * (1.0 / 120.0);
    double c6 = 1.0 / 720.0 + r * (1.0 / 5040.0);
    double c8 = 1.0 / 40320.0 + r * (1.0 / 362880.0);
    double c10 = 1.0 / 3628800.0 + r * (1.0 / 39916800.0);
    double c12 = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0); /* 1/13! */
    double E = (c2 + r2 * c4) + r4 * ((c6 + r2 * c8) + r4 * (c10 + r2 * c12));
    double p = 1.0 + (r + r2 * E);
    sbits = (jbits + 1023ull) << 52; /* the low bits of jbits: -j */
    double scale;
    memcpy(&scale, &sbits, sizeof scale);
    return p * scale;
}

/* log(1 + x) for -1 < x <= 0 (the sampler's -log1p(-u T)), within 4 ulp
 * of libm's log1p (test_batch holds it to 6 ulp), with no branch and no
 * call: u = 1 + x rounded, c = (u - 1) - x its rounding error, and
 * log1p(x) = log(u) - c / u to first order in c; log(u) = e ln 2 +
 * log(m) with u = 2^e m, m in [sqrt(1/2), sqrt(2)), and log(m) =
 * 2 atanh(f), f = (m - 1) / (m + 1), |f| <= 0.1716, by its series to f^23
 * (the rest is below 1e-18 relative). e comes from the exponent field by
 * adding the bits to 2^52 as a double: no conversion of an integer, which
 * AVX2 has no vector form of. */
TSB_FAST_INLINE double tsb_fast_log1p(double x)
{
    const double ln2_hi = 6.93147180369123816490e-01; /* 32 bits */
    const double ln2_lo = 1.90821492927058770002e-10;
    double u = 1.0 + x, c = (u - 1.0) - x;
    unsigned long long bits, mbits, ebits;
    memcpy(&bits, &u, sizeof bits);
    mbits = (bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull; /* [1, 2) */
    ebits = (bits >> 52) | 0x4330000000000000ull; /* 2^52 + biased exponent */
    double m, e;
    memcpy(&m, &mbits, sizeof m);
    memcpy(&e, &ebits, sizeof e);
    e -= 0x1p52 + 1023.0;
    int big = m > 1.41421356237309504880;
    m = big ? 0.5 * m : m;
    e = big ? e + 1.0 : e;
    double f = (m - 1.0) / (m + 1.0), f2 = f * f;
    double p = 2.0 / 23.0;
    p = p * f2 + 2.0 / 21.0;
    p = p * f2 + 2.0 / 19.0;
    p = p * f2 + 2.0 / 17.0;
    p = p * f2 + 2.0 / 15.0;
    p = p * f2 + 2.0 / 13.0;
    p = p * f2 + 2.0 / 11.0;
    p = p * f2 + 2.0 / 9.0;
    p = p * f2 + 2.0 / 7.0;
    p = p * f2 + 2.0 / 5.0;
    p = p * f2 + 2.0 / 3.0;
    double logm = 2.0 * f + f * f2 * p;
    return e * ln2_hi + ((e * ln2_lo + logm) - c / u);
}

/* 1 / l for a vector of squared length l2 within 1e-8 of 1: one Newton
 * step from 1, 1.5 - l2 / 2, whose error (3/8) (l2 - 1)^2 is below 4e-17:
 * no square root and no division. */
TSB_FAST_INLINE double tsb_fast_inv_len(double l2)
{
    return 1.5 - 0.5 * l2;
}

/* 1 when a squared length l2 is within 1e-8 of 1: where tsb_fast_inv_len
 * holds. */
TSB_FAST_INLINE int tsb_fast_near_unit(double l2)
{
    return fabs(l2 - 1.0) < 1e-8;
}

/* out = v / |v|, 1, or 0 for a zero or non-finite v, as tsb_unit_vector
 * (core.h), which it calls unless |v|^2 is within 1e-8 of 1: the sampler's
 * normalizer, whose vectors are unit but for their last bits. */
TSB_FAST_INLINE int tsb_fast_unit(tsb_vec3 v, double out[3])
{
    double l2 = v.x * v.x + v.y * v.y + v.z * v.z;
    if (!tsb_fast_near_unit(l2)) return tsb_unit_vector(v, out);
    double r = tsb_fast_inv_len(l2);
    out[0] = v.x * r;
    out[1] = v.y * r;
    out[2] = v.z * r;
    return 1;
}

/* q = G / (cos psi cos th) from the two cosines, s_z and |s|^2, with
 * m = 2 cos(alpha) / cos(psi') = 4 s_z / |s|^2 (masking.c's tsb_q_of), and
 * *inv_ss = 1 / |s|^2, both from one division: r = 1 / (|s|^2 lo hi),
 *     q = (m lo < 1 ? 4 s_z lo : |s|^2) r,   1 / |s|^2 = lo hi r,
 * where m lo < 1 is 4 s_z lo < |s|^2. No branch. */
TSB_FAST_INLINE double tsb_fast_q(int masking, double iz, double oz, double sz,
                                  double ss, double *inv_ss)
{
    double lo_c = iz < oz ? iz : oz, hi_c = iz < oz ? oz : iz;
    double lh = lo_c * hi_c, r = 1.0 / (ss * lh), ml4 = 4.0 * sz * lo_c;
    *inv_ss = lh * r;
    return ((masking & (ml4 < ss)) ? ml4 : ss) * r;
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

/* How tsb_fast_pair() takes the lengths of w_i and w_o, and exp:
 *   TSB_FAST_ONE   one pair at a time (tsb_eval), where branches and calls
 *                  are cheap and the latency of one long chain of
 *                  operations is what counts: a vector with |l^2 - 1| <
 *                  1e-8 by tsb_fast_inv_len instead of two square roots
 *                  and a division;
 *   TSB_FAST_UNIT  the batch loop, for a block whose vectors the caller
 *                  found all unit to 1e-8: tsb_fast_inv_len, no branch;
 *   TSB_FAST_ANY   the batch loop, for any other block: square roots and a
 *                  division.
 * In the loops, three of the pair's seven divisions and square roots are
 * the lengths; a call would keep the loop scalar. All three take
 * tsb_fast_exp: since its Estrin form, tsb_eval is 3-4% faster with it
 * than with libm's exp, a call and a table (2.6% paper-al, 4.4% gold, A/B
 * in one process). */
enum { TSB_FAST_ONE, TSB_FAST_UNIT, TSB_FAST_ANY };

/* 1 when both squared lengths are within 1e-8 of 1 (TSB_FAST_UNIT). */
TSB_FAST_INLINE int tsb_fast_unit_pair(double li2, double lo2)
{
    return tsb_fast_near_unit(li2) & tsb_fast_near_unit(lo2);
}

/* The pair's geometry and D q. k2 = (c per radian)^2, form one of the
 * three above. Returns 1 when the
 * fast path holds for the pair: both lengths in [1e-100, 1e100], both
 * directions above 1e-100 (in z of the unit vector), |w_i + w_o|^2 > 0.01
 * (near w_i = -w_o the last bits of the unit vectors become relative
 * errors of s), (k alpha)^2 < 600 (D not near the bottom of the range) and
 * q < 1e290. Then *cos_d = cos psi', *dq = D q and *err the bound on the
 * relative difference of D q from the careful path (tsb_fast_fresnel
 * bounds F's). Else *below = 1 when a direction is clearly below the
 * horizon (rho = 0 without more work). */
TSB_FAST_INLINE int tsb_fast_pair(double k2, int masking, int form, double ix,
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
    if (form == TSB_FAST_UNIT ||
        (form == TSB_FAST_ONE && tsb_fast_unit_pair(li2, lo2))) {
        ri = tsb_fast_inv_len(li2);
        ro = tsb_fast_inv_len(lo2);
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
    double ls = sqrt(ss), inv_ss;
    *cos_d = 0.5 * ls;
    double q = tsb_fast_q(masking, iz, oz, sz, ss, &inv_ss);
    double alpha = tsb_fast_alpha(sqrt(sxy2), sz);
    double t2 = k2 * alpha * alpha;
    good = good & (t2 < 600.0) & (q < 1e290);
    *dq = tsb_fast_exp(t2) * q;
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
 * division and two square roots, and in *err a bound on its relative
 * difference from fresnel.c's value at the careful path's cos psi'.
 * fresnel.c takes a and b from a^2 + b^2 = w, a^2 - b^2 = t0, a b = n k;
 * with P = w + |t0| (no cancellation) and B = 2 n^2 k^2,
 *     t0 >= 0: a^2 = P / 2, b^2 = B / P;   t0 < 0: a^2 = B / P, b^2 = P / 2,
 * and F = (Rs + Rp) / 2 = Ns (Dp + Np) / (2 Ds Dp) over the common
 * denominators: Rs = Ns / Ds, Rp = Rs Np / Dp, Ds = (a + c)^2 ((a + c)^2
 * + b^2), Ns = ((a - c)^2 + b^2) (a + c)^2, or, where a ~ c would
 * cancel, Ns = (a^2 - c^2)^2 + b^2 (a + c)^2 with a^2 - c^2 = n^2 - 1 -
 * k^2 + b^2 (as fresnel.c); Np = (a c - sin^2)^2 + b^2 c^2 and Dp the same
 * with +. Rs is homogeneous in (a, b, c) and Rp's numerator and
 * denominator in (a, b, sin^2) at fixed c, so all of them may be taken
 * times sqrt(P) = sg (a, b, c, sin^2 to a sg, b sg, c sg, sin^2 sg):
 *     t0 >= 0: a sg = P / sqrt(2), (b sg)^2 = B;
 *     t0 <  0: a sg = sqrt(B),     (b sg)^2 = P^2 / 2,
 * and (a^2 - c^2) P = (n^2 - 1 - k^2) P + (b sg)^2: no division but the
 * last. n = 1, k = 0 gives 0 there; the callers never call this for that
 * channel.
 *
 * The bound: a few ulp of the arithmetic, and the few ulp by which c
 * differs from the careful path's cos psi', amplified where F is
 * ill-conditioned: near a dielectric's critical angle (t0 -> 0 with n k
 * small) a = sqrt(t0) has the slope c / a, and F changes by ~1.6e-15 c / a
 * relatively for c's few ulp (3.5e-13 at n = 0.5, cos psi' 1e-5 from
 * critical). sqrt(P) ~ sqrt(2) min(a, b) there, and sqrt(x) <= 1 + x, so
 * 2e-15 (1 + c^2 / P) bounds it; here in steps, by comparisons of c^2
 * with P instead of a division, and 1 (the careful way) beyond 8 P. The
 * products are of degree 6 in sg: P in [1e-30, ~1e13] (n, k <= 1e6)
 * keeps them inside the range. */
TSB_FAST_INLINE double tsb_fast_fresnel(double c, double n, double k, double *err)
{
    c = c < 1.0 ? c : 1.0; /* |s| / 2 may round above 1 */
    double c2 = c * c, s2 = (1.0 - c) * (1.0 + c);
    double nn = (n - 1.0) * (n + 1.0) - k * k;
    double t0 = nn + c2, nk = n * k, B = 2.0 * nk * nk;
    double P = sqrt(t0 * t0 + 2.0 * B) + fabs(t0);
    double sg = sqrt(P);
    /* selects on the comparisons themselves: an int of them made GCC 12
     * pack and unpack masks, and the Fresnel loop ran 20% slower */
    double a = t0 >= 0.0 ? P * 0.70710678118654752440 : sqrt(B); /* a sg */
    double b2 = t0 >= 0.0 ? B : 0.5 * P * P;                     /* (b sg)^2 */
    double cs = c * sg, s2s = s2 * sg;
    double ap = a + cs, ap2 = ap * ap, am = a - cs;
    double x = nn * P + b2; /* (a^2 - c^2) P */
    double Ns = (a >= 0.5 * cs && a <= 2.0 * cs) ? x * x + b2 * ap2
                                                  : (am * am + b2) * ap2;
    double Ds = ap2 * (ap2 + b2);
    double u = a * c - s2s, v = a * c + s2s, bc2 = b2 * c2;
    double Np = u * u + bc2, Dp = v * v + bc2;
    double e = c2 <= 8.0 * P ? 1.8e-14 : 1.0;
    e = c2 <= P ? 4e-15 : e;
    e = c2 <= 0.125 * P ? 2.25e-15 : e;
    /* P below 1e-30 (at a dielectric's critical angle P = 0) would take
     * the products times sg^6 toward underflow: the careful way */
    *err = P >= 1e-30 ? e : 1.0;
    return P >= 1e-30 ? Ns * (Dp + Np) / (2.0 * Ds * Dp) : 1.0;
}

/* F of a channel from its table (fresnel_table.c) for c = cos psi' in
 * [TSB_FRESNEL_LO, 1] (above 1 taken as 1): the piece from c's exponent
 * and its first TSB_FRESNEL_SUB_BITS bits of mantissa (c = 1 in the last
 * piece), x = (c - centre) / width in [-1/2, 1/2] exactly (c and the
 * centre are within a factor 2, and the width is a power of 2), and the
 * piece's polynomial in x by Estrin's scheme. No square root, no
 * division: for one pair at a time, where the formula's chain of two
 * square roots and a division is what tsb_eval waits on. */
#define TSB_FRESNEL_J0 (0x3faull << TSB_FRESNEL_SUB_BITS) /* 2^-5's piece */
TSB_FAST_INLINE double tsb_fast_fresnel_table(const tsb_fresnel_table *t, double c)
{
    c = c < 1.0 ? c : 1.0;
    unsigned long long bits;
    memcpy(&bits, &c, sizeof bits);
    int j = (int)((bits >> (52 - TSB_FRESNEL_SUB_BITS)) - TSB_FRESNEL_J0);
    j = j < TSB_FRESNEL_PIECES - 1 ? j : TSB_FRESNEL_PIECES - 1;
    const double *r = t->piece[j], *p = r + 2;
    double x = (c - r[0]) * r[1], x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
#if TSB_FRESNEL_TERMS != 12
#error "tsb_fast_fresnel_table is written for 12 terms"
#endif
    return tsb_fast_estrin(x, x2, x4, x8, p, p[10] + x * p[11]);
}

/* 1 when channel table t holds for (n, k) at c: fitted for this index (a
 * model changed after tsb_model_init has a table of another) and c in its
 * range. */
TSB_FAST_INLINE int tsb_fast_table_holds(const tsb_fresnel_table *t, double n,
                                         double k, double c)
{
    return t->err > 0.0 && t->n == n && t->k == k && c >= TSB_FRESNEL_LO;
}

/* The channels of the fast path: rho = rho_d + s F D q from cos psi', D q
 * and the bound err on D q, each distinct (n, k) once, F from the channel's
 * table where it has one, else by tsb_fast_fresnel. 1 when every
 * channel's bound stays within TSB_FAST_TOL (rho set), else 0: the careful
 * way. For one pair at a time (tsb_eval, tsb_sample_dir). */
TSB_FAST_INLINE int tsb_fast_channels(const tsb_model *m, double cos_d, double dq,
                                      double err, double rho[TSB_CHANNELS])
{
    unsigned eff = m->mat.effects;
    double F[TSB_CHANNELS], ef[TSB_CHANNELS], v[TSB_CHANNELS];
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        int src = m->fresnel_src[c];
        double n = m->mat.n[c], k = m->mat.k[c];
        if (src >= 0 && src < c) {
            F[c] = F[src];
            ef[c] = ef[src];
        } else if (!(eff & TSB_EFFECT_FRESNEL) || (n == 1.0 && k == 0.0)) {
            F[c] = (eff & TSB_EFFECT_FRESNEL) ? 0.0 : 1.0;
            ef[c] = 0.0;
        } else if (tsb_fast_table_holds(&m->fresnel[c], n, k, cos_d)) {
            F[c] = tsb_fast_fresnel_table(&m->fresnel[c], cos_d);
            ef[c] = m->fresnel[c].err;
        } else if (tsb_fast_fresnel_ok(n, k)) {
            F[c] = tsb_fast_fresnel(cos_d, n, k, &ef[c]);
        } else {
            return 0; /* n or k below 1e-50: the careful way */
        }
        double spec = m->mat.s[c] * F[c] * dq;
        v[c] = ((eff & TSB_EFFECT_DIFFUSE) ? m->mat.rho_d[c] : 0.0) + spec;
        if (!(v[c] <= 1e300) || !(spec * (err + ef[c]) <= TSB_FAST_TOL * v[c]))
            return 0;
    }
    rho[0] = v[0];
    rho[1] = v[1];
    rho[2] = v[2];
    return 1;
}

#endif
