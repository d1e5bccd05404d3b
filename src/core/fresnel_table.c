/* fresnel_table.c - F(psi', n - ik) of eq. (7) as a table of polynomials
 * in c = cos psi', fitted once per model for the fast path (fast.h).
 *
 * The formula (fresnel.c, and fast.h's tsb_fast_fresnel) costs two square
 * roots and a division per channel and pair, in one chain: one pair at a
 * time (tsb_eval, tsb_sample_dir) waits on it, three times for a metal
 * whose channels have three indices. Over the fast path's range of c,
 * [TSB_FRESNEL_LO, 1] (|w_i + w_o| > 0.1), F is an analytic function of c
 * wherever t0 = n^2 - k^2 - sin^2 psi' stays away from 0 (k > 0, or n > 1):
 * its singularities lie off the real axis, but some close to c = 0 (Rp's
 * and Rs's poles at small negative c: equal pieces on [0.05, 1] missed
 * 1e-14 by far near 0.05). So each binade of c from 2^-5 is cut into
 * TSB_FRESNEL_SUB equal pieces, pieces as wide as a quarter of their c,
 * and F interpolated on each at the TSB_FRESNEL_TERMS Chebyshev points,
 * written as a polynomial in the piece's own variable x in [-1/2, 1/2]
 * (tsb_fast_fresnel_table evaluates it by Estrin's scheme: a chain of 5
 * steps; the piece comes from c's bits, x from c exactly).
 *
 * The table carries a bound on its relative difference from the careful
 * path's F (tsb_fresnel at the careful path's c), measured when it is made:
 *   - the largest relative difference from tsb_fresnel seen on a grid of
 *     TSB_CHECKS points a piece (ends included), the evaluator's own code
 *     and roundings, taken twice (between the points an interpolant's error
 *     is as smooth as the function);
 *   - the rounding of the polynomial where its terms exceed its value;
 *   - c's few ulp of difference from the careful path's, amplified by
 *     F's condition |c F' / F|.
 * A channel whose bound exceeds TSB_TABLE_TOL (a dielectric with n < 1,
 * whose critical angle is a branch point of F on the range; n near 1, where
 * F is tiny at normal incidence) gets no table: the fast path takes the
 * formula there, as before. */
#include "core.h"
#include "fast.h"

#include <math.h>
#include <string.h>

#define PIECES TSB_FRESNEL_PIECES
#define TERMS TSB_FRESNEL_TERMS
#define TSB_CHECKS 33         /* points of the check on each piece       */
#define TSB_TABLE_TOL 1e-14   /* the largest bound a table is kept with  */

/* The Chebyshev points u_m = cos(pi (m + 1/2) / TERMS) in [-1, 1], and
 * t[j][m] = T_j(u_m) by T_{j+1} = 2 u T_j - T_{j-1}: what every piece's
 * interpolation takes, made once a fit (cosl is slow). */
typedef struct cheb_basis {
    long double u[TERMS], t[TERMS][TERMS];
} cheb_basis;

static void cheb_basis_of(cheb_basis *b)
{
    const long double pi = 3.141592653589793238462643383279502884L;
    for (int m = 0; m < TERMS; ++m) {
        b->u[m] = cosl(pi * (m + 0.5L) / TERMS);
        b->t[0][m] = 1.0L;
        b->t[1][m] = b->u[m];
        for (int j = 2; j < TERMS; ++j)
            b->t[j][m] = 2.0L * b->u[m] * b->t[j - 1][m] - b->t[j - 2][m];
    }
}

/* The interpolant of f_m = F at x_m = u_m / 2 as monomials in x:
 * Chebyshev coefficients a_j of T_j(2 x), then the sum of a_j T_j(2 x) in
 * powers of x, in long double (where it is available) so that the change
 * of basis adds no rounding of its own that counts. */
static void piece_coefficients(const cheb_basis *cb, const double f[TERMS],
                               double coef[TERMS])
{
    long double a[TERMS], p[TERMS], t_prev[TERMS], t_cur[TERMS], t_next[TERMS];
    for (int j = 0; j < TERMS; ++j) {
        long double sum = 0.0L;
        for (int m = 0; m < TERMS; ++m) sum += f[m] * cb->t[j][m];
        a[j] = (j == 0 ? 1.0L : 2.0L) * sum / TERMS;
    }
    /* T_0 = 1, T_1 = u, T_{j+1} = 2 u T_j - T_{j-1}, as coefficients of u */
    memset(p, 0, sizeof p);
    memset(t_prev, 0, sizeof t_prev);
    memset(t_cur, 0, sizeof t_cur);
    t_prev[0] = 1.0L;
    t_cur[1] = 1.0L;
    p[0] = a[0];
    for (int i = 0; i < TERMS; ++i) p[i] += a[1] * t_cur[i];
    for (int j = 2; j < TERMS; ++j) {
        for (int i = 0; i < TERMS; ++i)
            t_next[i] = (i > 0 ? 2.0L * t_cur[i - 1] : 0.0L) - t_prev[i];
        for (int i = 0; i < TERMS; ++i) {
            p[i] += a[j] * t_next[i];
            t_prev[i] = t_cur[i];
            t_cur[i] = t_next[i];
        }
    }
    /* u = 2 x */
    long double scale = 1.0L;
    for (int i = 0; i < TERMS; ++i, scale *= 2.0L) coef[i] = (double)(p[i] * scale);
}

/* Piece j: its lowest c, and its width (a power of 2). */
static double piece_lo(int j, double *width)
{
    double binade = ldexp(1.0, -5 + (j >> TSB_FRESNEL_SUB_BITS));
    *width = binade / TSB_FRESNEL_SUB;
    return binade + (j & (TSB_FRESNEL_SUB - 1)) * *width;
}

int tsb_fresnel_table_fit(double n, double k, tsb_fresnel_table *t)
{
    memset(t, 0, sizeof *t);
    t->n = n;
    t->k = k;
    if (!tsb_fast_fresnel_ok(n, k) || (n == 1.0 && k == 0.0)) return 0;
    double fit = 0.0, terms = 0.0, slope = 0.0;
    cheb_basis cb;
    cheb_basis_of(&cb);
    for (int j = 0; j < PIECES; ++j) {
        double w, lo = piece_lo(j, &w), f[TERMS];
        double *r = t->piece[j];
        if (lo + w <= TSB_FRESNEL_LO) continue; /* below the range */
        r[0] = lo + 0.5 * w;
        r[1] = 1.0 / w;
        for (int m = 0; m < TERMS; ++m)
            f[m] = tsb_fresnel(r[0] + w * 0.5 * (double)cb.u[m], n, k);
        piece_coefficients(&cb, f, r + 2);
    }
    /* the check, through the evaluator itself, on each piece's part of
     * [TSB_FRESNEL_LO, 1], its ends included */
    for (int j = 0; j < PIECES; ++j) {
        double w, lo = piece_lo(j, &w);
        const double *r = t->piece[j];
        if (lo + w <= TSB_FRESNEL_LO) continue;
        for (int i = 0; i < TSB_CHECKS; ++i) {
            double c = lo + w * i / (TSB_CHECKS - 1);
            c = c > TSB_FRESNEL_LO ? (c < 1.0 ? c : 1.0) : TSB_FRESNEL_LO;
            double F = tsb_fresnel(c, n, k), v = tsb_fast_fresnel_table(t, c);
            if (!(F > 0.0) || !(v > 0.0) || !isfinite(v)) return t->err = 0.0, 0;
            double e = fabs(v - F) / F;
            fit = e > fit ? e : fit;
            double x = (c - r[0]) * r[1], abs_sum = 0.0, d = 0.0, xp = 1.0;
            for (int m = 0; m < TERMS; ++m, xp *= x) {
                abs_sum += fabs(r[2 + m] * xp);
                if (m + 1 < TERMS) d += (m + 1) * r[3 + m] * xp;
            }
            terms = abs_sum / F > terms ? abs_sum / F : terms;
            double g = c * fabs(d * r[1]) / F; /* |c F' / F| */
            slope = g > slope ? g : slope;
        }
    }
    double err = 2.0 * fit + 1.2e-15 * terms + 1.6e-15 * slope + 5e-16;
    t->err = err <= TSB_TABLE_TOL ? err : 0.0;
    return t->err > 0.0;
}
