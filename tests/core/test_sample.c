/* test_sample.c - tsb_sample_dir against tsb_pdf (issue 12, item 3), by the
 * method of Mitsuba 3's mitsuba.chi2: a histogram of 10^6 samples of w_o
 * over a grid in (cos th, phi) on the whole sphere, the expected count of
 * each cell from the pdf integrated over it (adaptive 2-D Gauss-Legendre),
 * cells expecting fewer than 5 pooled (mitsuba.chi2's rule), Pearson's
 * chi-square and its p-value (the regularized upper incomplete gamma
 * function, implemented here), each test at the Sidak-corrected level
 * 1 - (1 - 0.01)^(1 / tests) over all of them.
 *
 * The sweep: every preset, a sharp (c = 0.5) and a broad (c = 0.02) lobe,
 * each of the 8 effects settings, psi = 0, 30, 60, 85, 89.9: 360 cases of
 * 10^6 samples each, every case's samples binned on two grids, so 720
 * tests (level 1.4e-5 each):
 *   64 x 128 cells (cos th x phi): mitsuba.chi2 bins its default 10^6
 *     samples on the sphere into 101 x 50 cells (res = 101 rows, res /
 *     aspect columns), ~200 a cell for a uniform density; the 24 x 48 used
 *     with 5 10^4 samples here before would leave the sharp lobe in a
 *     few cells. 8192 cells (~120 samples each, uniform) of 1.8 x 2.8 deg
 *     at the equator resolve the sharp lobe (~3 deg wide) while most
 *     populated cells still expect > 5; an even row count puts the horizon
 *     on a cell edge, and powers of 2 make the integrator's 2 x 2 blocks
 *     and the coarse grid exact. Rows of equal cos th are tall at the
 *     poles: at psi = 0 the sharp lobe (within ~8 deg of the normal) lies
 *     in the top row (14.4 deg), so there the grid sees its phi profile and
 *     its mass, not its radial shape (psi = 30 and up see that).
 *   4 x 8 cells, each 16 x 16 of the fine ones: the same samples, for
 *     errors spread over the sphere (a lobe weight, a normalization),
 *     which a fine grid dilutes into thousands of degrees of freedom.
 *
 * A density 1% too large (the internal hook tsb_sample_pdf_scaled, scale
 * s = 1.01) must fail, on the sweep's own samples and grids: 90 of its
 * cases (each material and psi, facets alone and all effects), each of
 * which passes with the right density. Scaling every expectation by s
 * makes Pearson's statistic exactly X^2 = X0^2 / s + (s - 1)^2 N / s
 * (X0^2 that of the right density: sum(o - N p) = 0), so a uniform 1%
 * excess adds 99 at N = 10^6 and shrinks the rest by 1%. On the fine grid,
 * with up to 8191 degrees of freedom, that moves the statistic by about
 * 99 - 0.0099 * 8191 = 18 against a noise of sqrt(2 * 8191) = 128: the
 * fine grid alone cannot see it (it does only where the sharp lobe leaves
 * few degrees of freedom, 5 of the 90 cases). On the coarse grid (at most
 * 31) the 99 alone is past the critical value (75.5 at 31), so there every
 * such case fails whatever its samples; that is what the coarse grid buys.
 *
 * Also: the pdf integrates to 1 over the sphere (the part below the
 * horizon printed) and the sweep's cells add up to 1 within 10^-5;
 * mean(rho cos / pdf) over the sweep's own 10^6 samples agrees with
 * tsb_albedo_deg within 4 standard errors (plus 3 times the quadrature's
 * own error estimate) in 64 cases (every material with all effects,
 * paper-al with each subset, psi = 0 to 85); samples are deterministic,
 * finite at the edges of u and of w_i, and errors are reported.
 *
 * Cost: sampling is ~80% of it (3.6 10^8 calls of tsb_sample_dir, ~0.47 us
 * each here with the binning), integrating the 450 densities ~10%, tsb_albedo_deg ~10%.
 * The cases run on OpenMP threads when there are any, seeded per case, so
 * the results are the same for any thread count; cmocka's assertions are
 * not thread-safe, so threads record faults and results per case and the
 * tests assert afterwards. The sweep runs once, for whichever of its three
 * tests (chi2_sweep, chi2_catches_wrong_pdf, estimator_matches_albedo)
 * comes first, also under TSB_TEST_FILTER. */
#include "tsb_test.h"

#include <tsbrdf.h>
#include "core.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#define LEVEL 0.01 /* for all the chi-square tests together */

/* ------------------------------------------------------------------ */
/* The regularized incomplete gamma function Q(a, x) = 1 - P(a, x).     */
/* ------------------------------------------------------------------ */
static double gamma_q(double a, double x)
{
    if (x <= 0.0) return 1.0;
    double lg = lgamma(a);
    if (x < a + 1.0) { /* series for P */
        double ap = a, del = 1.0 / a, sum = del;
        for (int n = 0; n < 100000; ++n) {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if (fabs(del) < fabs(sum) * 1e-16) break;
        }
        return 1.0 - sum * exp(-x + a * log(x) - lg);
    }
    /* continued fraction for Q (modified Lentz) */
    double b = x + 1.0 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (fabs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (fabs(c) < 1e-300) c = 1e-300;
        d = 1.0 / d;
        double del = d * c;
        h *= del;
        if (fabs(del - 1.0) < 1e-16) break;
    }
    return exp(-x + a * log(x) - lg) * h;
}

static void gamma_q_known(void **state)
{
    (void)state;
    /* chi-square survival values: Q(k/2, x/2) */
    assert_close(gamma_q(0.5, 0.5 * 3.841458820694124), 0.05, 1e-9, 0);
    assert_close(gamma_q(5.0, 0.5 * 23.20925115665), 0.01, 1e-9, 0);
    assert_close(gamma_q(50.0, 50.0), 0.4811916845279568, 1e-12, 0); /* e^-x sum x^k/k! */
    assert_close(gamma_q(1.0, 2.0), exp(-2.0), 1e-12, 0);
    assert_close(gamma_q(50.0, 0.5 * 124.3421134), 0.05, 1e-6, 0);
}

/* ------------------------------------------------------------------ */
/* Models and directions.                                              */
/* ------------------------------------------------------------------ */
#define NMAT 9 /* the presets, then sharp, broad */

static int nmat(void) { return (int)tsb_preset_count() + 2; }

static void model_of(tsb_model *m, int which, unsigned effects)
{
    tsb_material mat;
    int np = (int)tsb_preset_count();
    const tsb_preset *p = tsb_preset_at(which < np ? (size_t)which : 0);
    if (which >= np) p = tsb_preset_find("paper-al");
    assert_non_null(p);
    assert_int_equal(tsb_preset_material(p, &mat), TSB_OK);
    if (which == np) mat.c = 0.5;
    if (which == np + 1) mat.c = 0.02;
    mat.effects = effects;
    assert_int_equal(tsb_model_init(m, &mat, TSB_PATH_VECTOR), TSB_OK);
}

static const char *mat_name(int which)
{
    int np = (int)tsb_preset_count();
    if (which == np) return "sharp c=0.5";
    if (which == np + 1) return "broad c=0.02";
    return tsb_preset_at((size_t)which)->name;
}

static tsb_vec3 wi_of(double psi_deg)
{
    double s = sin(psi_deg * M_PI / 180.0), c = cos(psi_deg * M_PI / 180.0);
    tsb_vec3 v = { -s, 0.0, c };
    return v;
}

/* ------------------------------------------------------------------ */
/* The density integrated over a cell of (mu = cos th, phi).           */
/* ------------------------------------------------------------------ */
/* Faults outside the statistics, recorded by the thread that meets them
 * (cmocka's assertions are not thread-safe) and asserted afterwards. */
enum { F_NONE, F_ALLOC, F_SAMPLE, F_SAMPLE_PDF, F_PDF, F_ESTIMATE, F_ALBEDO };
static const char *const fault_text[] = {
    "none", "out of memory", "tsb_sample_dir failed", "tsb_sample_dir gave a pdf "
    "not in (0, DBL_MAX]", "tsb_pdf failed or gave a NaN or negative density",
    "tsb_sample_dir failed or gave a NaN estimate", "tsb_albedo_deg failed"
};

typedef struct integrand {
    const tsb_model *m;
    tsb_vec3 wi;
    double scale;
    int fault; /* F_PDF once a call has failed */
    /* mapped (cell_alone): (x, y) in [0, 1]^2 stand for mu = mu0 + dmu x^mp,
     * phi = phi0 + dphi y^pp; else (x, y) = (mu, phi) */
    int mapped, mp, pp;
    double mu0, dmu, phi0, dphi;
} integrand;

static const double gx[4] = { -0.8611363115940526, -0.3399810435848563,
                              0.3399810435848563, 0.8611363115940526 };
static const double gw[4] = { 0.3478548451374538, 0.6521451548625461,
                              0.6521451548625461, 0.3478548451374538 };

static double ipow(double t, int k)
{
    double r = 1.0;
    while (k-- > 0) r *= t;
    return r;
}

static double pdf_at(void *ctx, double x, double y)
{
    integrand *f = ctx;
    double mu = x, phi = y, jac = 1.0;
    if (f->mapped) {
        mu = f->mu0 + f->dmu * ipow(x, f->mp);
        phi = f->phi0 + f->dphi * ipow(y, f->pp);
        jac = fabs(f->dmu) * f->mp * ipow(x, f->mp - 1) * fabs(f->dphi) * f->pp *
              ipow(y, f->pp - 1);
    }
    double s = sqrt(fmax(0.0, (1.0 - mu) * (1.0 + mu)));
    tsb_vec3 wo = { s * cos(phi), s * sin(phi), mu };
    double p;
    if (tsb_sample_pdf_scaled(f->m, f->wi, wo, f->scale, &p) != TSB_OK || !(p >= 0.0)) {
        f->fault = F_PDF;
        return 0.0;
    }
    return p * jac;
}

/* A density over a rectangle of two coordinates (pdf_at, polar_at). */
typedef double (*field_fn)(void *ctx, double x, double y);

/* 4 x 4 Gauss-Legendre over [m0, m1] x [p0, p1]. */
static double gl_cell(field_fn fn, void *f, double m0, double m1, double p0, double p1)
{
    double hm = 0.5 * (m1 - m0), hp = 0.5 * (p1 - p0), sum = 0.0;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            sum += gw[a] * gw[b] *
                   fn(f, m0 + hm * (1.0 + gx[a]), p0 + hp * (1.0 + gx[b]));
    return sum * hm * hp;
}

static double adapt(field_fn fn, void *f, double m0, double m1, double p0,
                    double p1, double whole, double tol, int depth)
{
    double mm = 0.5 * (m0 + m1), pm = 0.5 * (p0 + p1);
    double q[4] = { gl_cell(fn, f, m0, mm, p0, pm), gl_cell(fn, f, mm, m1, p0, pm),
                    gl_cell(fn, f, m0, mm, pm, p1), gl_cell(fn, f, mm, m1, pm, p1) };
    double fine = q[0] + q[1] + q[2] + q[3];
    if (depth <= 0 || fabs(fine - whole) <= tol) return fine;
    /* tol halves per level, not quarters: the cell holding w_o = -w_i,
     * where the density has an integrable 1/r singularity (the Jacobian
     * 1 / (4 |w_o . h|) with w_i . h -> 0), converges only linearly in the
     * cell size and needs many levels, while its smooth neighbours stop */
    return adapt(fn, f, m0, mm, p0, pm, q[0], 0.5 * tol, depth - 1) +
           adapt(fn, f, mm, m1, p0, pm, q[1], 0.5 * tol, depth - 1) +
           adapt(fn, f, m0, mm, pm, p1, q[2], 0.5 * tol, depth - 1) +
           adapt(fn, f, mm, m1, pm, p1, q[3], 0.5 * tol, depth - 1);
}

/* One cell by itself, in coordinates that flatten what the density is
 * known to have there. On the plane of incidence (phi = 0, the edge of the
 * first and last columns) lie both the singular point w_o = -w_i and, at
 * grazing w_i, a sliver: facets tilted by d out of the plane turn w_o by
 * only 2 d cot(psi) in phi, so at psi = 89.9 the sharp lobe is 0.005 deg
 * wide in phi, far narrower than the gaps between the nodes of a 2.8 deg
 * cell, where no adaptive rule can see it (it lost 0.16% of the mass);
 * phi = edge + dphi y^4 puts the nodes there. At psi = 0, -w_i is the
 * pole mu = -1, along the whole bottom edge of the first row, where the
 * density goes as 1 / sqrt(1 + mu): mu = -1 + dmu x^2 makes that smooth
 * (adapting towards a whole edge costs 2^depth rules a cell). */
static double cell_alone(integrand *f, int nt, int np, int i, int j, double tol)
{
    double dm = 2.0 / nt, dp = 2.0 * M_PI / np;
    f->mapped = 1;
    f->mp = i == 0 ? 2 : 1;
    f->mu0 = -1.0 + dm * i;
    f->dmu = dm;
    f->pp = j == 0 || j == np - 1 ? 4 : 1;
    f->phi0 = j == np - 1 ? 2.0 * M_PI : dp * j;
    f->dphi = j == np - 1 ? -dp : dp;
    double v = adapt(pdf_at, f, 0.0, 1.0, 0.0, 1.0,
                     gl_cell(pdf_at, f, 0.0, 1.0, 0.0, 1.0), tol, 8);
    f->mapped = 0;
    return v;
}

/* The probability of each of nt x np cells (mu from -1, phi from 0; nt
 * and np even), each within about tol. Adapting each cell on its own
 * (a 4 x 4 rule on it, checked against its four quarters) costs 80 pdf
 * calls a cell even where the density is smooth, which at 8192 cells and
 * ~0.2 us a call made the integration cost about as much as the 10^6
 * samples. So the check runs one level up: a 4 x 4 rule on each 2 x 2
 * block of cells against the sum of its four cells' rules, 20 calls a
 * cell; only a block that fails the check has its cells adapted. An
 * accepted cell keeps the finer of the two rules compared, as adapt()
 * does, and the tolerance is that of the whole block, so this is no
 * looser. The blocks on the first two rows and columns and the last two
 * columns go cell by cell (cell_alone). */
static void cell_probs(integrand *f, int nt, int np, double tol, double *prob)
{
    for (int i = 0; i < nt; i += 2)
        for (int j = 0; j < np; j += 2) {
            if (i == 0 || j == 0 || j + 2 == np) {
                for (int c = 0; c < 4; ++c)
                    prob[(i + (c & 1)) * np + j + (c >> 1)] =
                        cell_alone(f, nt, np, i + (c & 1), j + (c >> 1), tol);
                continue;
            }
            double m[3], p[3], q[4], sum = 0.0;
            for (int k = 0; k < 3; ++k) {
                m[k] = -1.0 + 2.0 * (i + k) / nt;
                p[k] = 2.0 * M_PI * (j + k) / np;
            }
            double whole = gl_cell(pdf_at, f, m[0], m[2], p[0], p[2]);
            for (int c = 0; c < 4; ++c) {
                int a = c & 1, b = c >> 1;
                q[c] = gl_cell(pdf_at, f, m[a], m[a + 1], p[b], p[b + 1]);
                sum += q[c];
            }
            int ok = fabs(sum - whole) <= tol;
            for (int c = 0; c < 4; ++c) {
                int a = c & 1, b = c >> 1;
                prob[(i + a) * np + j + b] =
                    ok ? q[c] : adapt(pdf_at, f, m[a], m[a + 1], p[b], p[b + 1], q[c], tol, 8);
            }
        }
}

/* ------------------------------------------------------------------ */
/* Pearson's chi-square of one histogram against its expectation.      */
/* ------------------------------------------------------------------ */
typedef struct chi2_out {
    double chsq, p;
    int dof, pooled_in, pooled_out;
    int zero_hit; /* samples in a cell of expected count 0: fails */
} chi2_out;

typedef struct cell { double e; long o; int idx; } cell;

static int by_expectation(const void *a, const void *b)
{
    const cell *x = a, *y = b;
    if (x->e != y->e) return x->e < y->e ? -1 : 1;
    return (x->idx > y->idx) - (x->idx < y->idx); /* the same order always */
}

/* Cells sorted by expected count; those expecting < 5 pooled in that
 * order, a pool closed once it expects >= 5 (mitsuba.chi2's rule, which
 * keeps the tails' shape where one pool of everything small would not).
 * Mitsuba drops a last pool still under 5; here it joins the next cell
 * instead, so no sample goes uncounted (a stray sample in the tail is
 * what a wrong sampler may produce). Returns 0 if out of memory. */
static int chi2_of(const double *prob, const long *obs, int cells, long n,
                   chi2_out *out)
{
    cell *c = malloc((size_t)cells * sizeof *c);
    if (!c) return 0;
    for (int k = 0; k < cells; ++k) {
        c[k].e = prob[k] * (double)n;
        c[k].o = obs[k];
        c[k].idx = k;
    }
    qsort(c, (size_t)cells, sizeof *c, by_expectation);
    double chsq = 0.0, pe = 0.0, po = 0.0;
    int dof = 0, pin = 0, pout = 0, zero_hit = 0;
    for (int k = 0; k < cells; ++k) {
        double e = c[k].e, o = (double)c[k].o;
        if (e == 0.0 && o > 0.0) zero_hit = 1;
        if (e == 0.0 && o == 0.0) continue;
        if (e < 5.0 || pe > 0.0) {
            pe += e;
            po += o;
            ++pin;
            if (pe >= 5.0) {
                chsq += (po - pe) * (po - pe) / pe;
                ++dof;
                ++pout;
                pe = po = 0.0;
            }
        } else {
            chsq += (o - e) * (o - e) / e;
            ++dof;
        }
    }
    if (pe > 0.0) { /* every cell expects < 5 in all: one last pool */
        chsq += (po - pe) * (po - pe) / pe;
        ++dof;
        ++pout;
    }
    free(c);
    out->chsq = chsq;
    out->dof = dof - 1;
    out->pooled_in = pin;
    out->pooled_out = pout;
    out->zero_hit = zero_hit;
    out->p = zero_hit || out->dof < 1 ? 0.0 : gamma_q(0.5 * out->dof, 0.5 * chsq);
    return 1;
}

/* ------------------------------------------------------------------ */
/* The sweep: every case sampled once, its samples used three times.   */
/* ------------------------------------------------------------------ */
#define SAMPLES 1000000L
#define NT 64 /* the fine grid: cos th rows over [-1, 1]   */
#define NP 128 /*               phi columns over [0, 2 pi) */
#define CT 4  /* the coarse grid: blocks of NT / CT x NP / CP fine cells */
#define CP 8
#define WRONG 1.01 /* the deliberately wrong density's scale */
#define NPSI 5
static const double psis[NPSI] = { 0.0, 30.0, 60.0, 85.0, 89.9 };

typedef struct sweep_case {
    int w, a;          /* material (model_of), psi index      */
    unsigned effects;
    int estimate;      /* the albedo estimator too            */
    int wrong;         /* and the density WRONG times too big */
    tsb_model m;       /* made on the main thread (model_of asserts) */
    /* written by the thread that runs the case */
    int fault;
    chi2_out fine, coarse, wrong_fine, wrong_coarse;
    double total;      /* the sum of the fine cells' probabilities */
    double mean[3], se[3], albedo[3], albedo_err[3];
    double t_sample, t_integrate, t_albedo; /* thread CPU seconds */
} sweep_case;

static double cpu_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double wall_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void coarsen(const double *prob, const long *obs, double *cprob, long *cobs)
{
    for (int k = 0; k < CT * CP; ++k) {
        cprob[k] = 0.0;
        cobs[k] = 0;
    }
    for (int i = 0; i < NT; ++i)
        for (int j = 0; j < NP; ++j) {
            int k = (i / (NT / CT)) * CP + j / (NP / CP);
            cprob[k] += prob[i * NP + j];
            cobs[k] += obs[i * NP + j];
        }
}

/* Both grids' tests of one density (scale 1: tsb_pdf; else the hook). */
static int test_density(sweep_case *sc, tsb_vec3 wi, double scale, const long *obs,
                        chi2_out *fine, chi2_out *coarse)
{
    double *prob = malloc((size_t)NT * NP * sizeof *prob), cprob[CT * CP];
    long cobs[CT * CP];
    if (!prob) return F_ALLOC;
    integrand f = { &sc->m, wi, scale, F_NONE, 0, 1, 1, 0, 0, 0, 0 };
    /* 0.01 count a cell: an error d in an expectation e moves that cell's
     * term by about 2 z d / sqrt(e) (z its standard deviate) + d^2 / e,
     * under 0.01 at e >= 5, and in sum far under the statistic's noise.
     * Against cells integrated 1000 times tighter, the worst case seen
     * was 0.27 counts in one cell (e = 141, by the singular point, broad
     * lobe at psi = 89.9) and sum d^2 / e = 0.002. (The old way, adapt()
     * on each cell to 0.001 count, cost 4 times as much here, 0.27 s a
     * density, and still missed the sliver of cell_alone().) */
    cell_probs(&f, NT, NP, 0.01 / (double)SAMPLES, prob);
    if (scale == 1.0) {
        sc->total = 0.0;
        for (int k = 0; k < NT * NP; ++k) sc->total += prob[k];
    }
    coarsen(prob, obs, cprob, cobs);
    int ok = chi2_of(prob, obs, NT * NP, SAMPLES, fine) &&
             chi2_of(cprob, cobs, CT * CP, SAMPLES, coarse);
    free(prob);
    return f.fault ? f.fault : (ok ? F_NONE : F_ALLOC);
}

static int run_case(sweep_case *sc, uint64_t seed)
{
    tsb_vec3 wi = wi_of(psis[sc->a]);
    long *obs = calloc((size_t)NT * NP, sizeof *obs);
    if (!obs) return F_ALLOC;
    double t0 = cpu_now(), sum[3] = { 0, 0, 0 }, sq[3] = { 0, 0, 0 };
    int fault = F_NONE;
    tsb_rng r = { seed };
    for (long s = 0; s < SAMPLES && !fault; ++s) {
        double u1 = tsb_rng_unit(&r), u2 = tsb_rng_unit(&r), u3 = tsb_rng_unit(&r);
        tsb_vec3 wo;
        double pdf, rho[3];
        tsb_status st = tsb_sample_dir(&sc->m, wi, u1, u2, u3, &wo, &pdf, rho);
        if (st != TSB_OK && st != TSB_ERR_OVERFLOW) fault = F_SAMPLE;
        else if (!(pdf > 0.0 && pdf <= DBL_MAX)) fault = F_SAMPLE_PDF;
        double mu = wo.z, phi = atan2(wo.y, wo.x);
        if (phi < 0.0) phi += 2.0 * M_PI;
        int i = (int)((mu + 1.0) * 0.5 * NT), j = (int)(phi / (2.0 * M_PI) * NP);
        i = i < 0 ? 0 : (i >= NT ? NT - 1 : i);
        j = j < 0 ? 0 : (j >= NP ? NP - 1 : j);
        obs[i * NP + j]++;
        if (sc->estimate) { /* mean(rho cos / pdf), rho = 0 below */
            if (st != TSB_OK) fault = F_ESTIMATE;
            for (int c = 0; c < 3; ++c) {
                double v = wo.z > 0.0 ? rho[c] * wo.z / pdf : 0.0;
                if (isnan(v)) fault = F_ESTIMATE;
                sum[c] += v;
                sq[c] += v * v;
            }
        }
    }
    double t1 = cpu_now();
    if (!fault) fault = test_density(sc, wi, 1.0, obs, &sc->fine, &sc->coarse);
    if (!fault && sc->wrong)
        fault = test_density(sc, wi, WRONG, obs, &sc->wrong_fine, &sc->wrong_coarse);
    double t2 = cpu_now();
    if (!fault && sc->estimate) {
        for (int c = 0; c < 3; ++c) {
            double mean = sum[c] / SAMPLES, var = sq[c] / SAMPLES - mean * mean;
            sc->mean[c] = mean;
            sc->se[c] = sqrt(fmax(var, 0.0) / (SAMPLES - 1));
        }
        if (tsb_albedo_deg(&sc->m, psis[sc->a], 1024, sc->albedo, sc->albedo_err) != TSB_OK)
            fault = F_ALBEDO;
    }
    sc->t_sample = t1 - t0;
    sc->t_integrate = t2 - t1;
    sc->t_albedo = cpu_now() - t2;
    free(obs);
    return fault;
}

static sweep_case *sweep_cases;
static int sweep_n;

static void case_name(const sweep_case *sc, char *buf, size_t len)
{
    snprintf(buf, len, "%s effects %u psi %g", mat_name(sc->w), sc->effects, psis[sc->a]);
}

/* The 2 x 360 chi-square tests (fine and coarse grid of each case) share
 * one Sidak level. */
static double sweep_level(void)
{
    return 1.0 - pow(1.0 - LEVEL, 1.0 / (2.0 * sweep_n));
}

/* Runs the sweep once, for whichever of its tests comes first. */
static const sweep_case *sweep(void)
{
    if (sweep_cases) return sweep_cases;
    int n = nmat() * (int)(TSB_EFFECTS_ALL + 1) * NPSI;
    sweep_case *cs = calloc((size_t)n, sizeof *cs);
    assert_non_null(cs);
    for (int w = 0, k = 0; w < nmat(); ++w)
        for (unsigned e = 0; e <= TSB_EFFECTS_ALL; ++e)
            for (int a = 0; a < NPSI; ++a, ++k) {
                sweep_case *sc = &cs[k];
                sc->w = w;
                sc->effects = e;
                sc->a = a;
                model_of(&sc->m, w, e);
                /* the estimator: every material with all effects, and
                 * paper-al with each subset, below psi = 89.9 */
                sc->estimate = a < 4 && (e == TSB_EFFECTS_ALL || w == 1);
                /* the wrong density: each material and psi, facets alone
                 * and all effects (an integration more each) */
                sc->wrong = e == 0 || e == TSB_EFFECTS_ALL;
            }
    int threads = 1;
    double t0 = wall_now();
#ifdef _OPENMP
    threads = omp_get_max_threads();
#pragma omp parallel for schedule(dynamic)
#endif
    for (int k = 0; k < n; ++k)
        cs[k].fault = run_case(&cs[k], 1 + (uint64_t)k); /* seed by case: any thread count */
    double wall = wall_now() - t0, ts = 0, ti = 0, ta = 0;
    for (int k = 0; k < n; ++k) {
        ts += cs[k].t_sample;
        ti += cs[k].t_integrate;
        ta += cs[k].t_albedo;
    }
    printf("sweep: %d cases x %ld samples in %.1f s on %d thread(s); CPU seconds: "
           "sampling and binning %.1f, integrating the pdf %.1f, tsb_albedo_deg %.1f\n",
           n, SAMPLES, wall, threads, ts, ti, ta);
    sweep_cases = cs;
    sweep_n = n;
    return cs;
}

static void chi2_sweep(void **state)
{
    (void)state;
    const sweep_case *cs = sweep();
    double level = sweep_level(), worst_f = 1.0, worst_c = 1.0, worst_total = 0.0;
    int kf = 0, kc = 0, failed = 0, dmin = 1 << 30, dmax = 0;
    char name[96];
    for (int k = 0; k < sweep_n; ++k) {
        const sweep_case *sc = &cs[k];
        case_name(sc, name, sizeof name);
        if (sc->fault) {
            print_error("%s: %s\n", name, fault_text[sc->fault]);
            failed = 1;
            continue;
        }
        if (sc->fine.p < worst_f) { worst_f = sc->fine.p; kf = k; }
        if (sc->coarse.p < worst_c) { worst_c = sc->coarse.p; kc = k; }
        if (sc->fine.dof < dmin) dmin = sc->fine.dof;
        if (sc->fine.dof > dmax) dmax = sc->fine.dof;
        if (fabs(sc->total - 1.0) > worst_total) worst_total = fabs(sc->total - 1.0);
        const chi2_out *g[2] = { &sc->fine, &sc->coarse };
        for (int t = 0; t < 2; ++t)
            if (!(g[t]->p >= level)) {
                print_error("chi2 fails: %s, %s grid: chi2 = %.1f, dof %d, p = %.3g < %.3g%s\n",
                            name, t ? "4 x 8" : "64 x 128", g[t]->chsq, g[t]->dof, g[t]->p,
                            level, g[t]->zero_hit ? " (samples where pdf = 0)" : "");
                failed = 1;
            }
        /* the cells cover the sphere: their sum is the pdf's integral */
        if (!(fabs(sc->total - 1.0) < 1e-5)) { /* 10 counts in 10^6 */
            print_error("%s: the cells' probabilities add up to %.8f\n", name, sc->total);
            failed = 1;
        }
    }
    case_name(&cs[kf], name, sizeof name);
    printf("chi2: %d cases, fine grid %d x %d (dof %d to %d): smallest p = %.3g (%s)\n",
           sweep_n, NT, NP, dmin, dmax, worst_f, name);
    case_name(&cs[kc], name, sizeof name);
    printf("chi2: coarse grid %d x %d: smallest p = %.3g (%s); level %.3g per test "
           "(Sidak, %d tests); largest |sum of cells - 1| = %.2g\n",
           CT, CP, worst_c, name, level, 2 * sweep_n, worst_total);
    assert_false(failed);
}

/* The hook: the density 1% too large, on the sweep's own samples. */
static void chi2_catches_wrong_pdf(void **state)
{
    (void)state;
    const sweep_case *cs = sweep();
    double level = sweep_level(), right_min = 1.0, fine_max = 0.0, coarse_max = 0.0;
    int n = 0, missed = 0, fine_caught = 0;
    char name[96];
    for (int k = 0; k < sweep_n; ++k) {
        const sweep_case *sc = &cs[k];
        if (!sc->wrong) continue;
        case_name(sc, name, sizeof name);
        assert_int_equal(sc->fault, F_NONE);
        ++n;
        double right = fmin(sc->fine.p, sc->coarse.p);
        if (right < right_min) right_min = right;
        if (sc->wrong_coarse.p > coarse_max) coarse_max = sc->wrong_coarse.p;
        if (sc->wrong_fine.p > fine_max) fine_max = sc->wrong_fine.p;
        if (sc->wrong_fine.p < level) ++fine_caught;
        if (!(sc->wrong_coarse.p < level)) {
            print_error("1%% too large passes: %s: 4 x 8 chi2 = %.1f, dof %d, p = %.3g\n",
                        name, sc->wrong_coarse.chsq, sc->wrong_coarse.dof,
                        sc->wrong_coarse.p);
            missed = 1;
        }
        assert_true(right >= level); /* the right density passes there */
    }
    printf("1%% too large, %d cases: 4 x 8 grid p <= %.3g (all fail), 64 x 128 grid "
           "p up to %.3g (%d of %d fail); the right pdf p >= %.3g; level %.3g\n",
           n, coarse_max, fine_max, fine_caught, n, right_min, level);
    assert_true(n > 0);
    assert_false(missed);
}

/* int pdf over the sphere = 1, and the part below the horizon. The
 * density has an integrable 1/r singularity at w_o = -w_i (the Jacobian
 * 1 / (4 |w_o . h|) as w_i . h -> 0, strong at grazing w_i, where facets
 * near the normal send w_i on backwards), so the whole sphere is
 * integrated in polar coordinates (t, p) about -w_i, where d(omega) =
 * sin t dt dp cancels it; the upper hemisphere in (cos th, phi), where the
 * singular point is outside (or, at psi = 89.9, just beyond the edge). */
typedef struct polar {
    integrand *f;
    double a[3], b1[3], b2[3]; /* pole -w_i and two axes about it */
} polar;

static double polar_at(void *ctx, double t, double p)
{
    const polar *P = ctx;
    double st = sin(t), ct = cos(t), cp = cos(p), sp = sin(p), v[3];
    for (int c = 0; c < 3; ++c) v[c] = ct * P->a[c] + st * (cp * P->b1[c] + sp * P->b2[c]);
    tsb_vec3 wo = { v[0], v[1], v[2] };
    double pdf;
    if (tsb_sample_pdf_scaled(P->f->m, P->f->wi, wo, 1.0, &pdf) != TSB_OK || !(pdf >= 0.0)) {
        P->f->fault = F_PDF;
        return 0.0;
    }
    return pdf * st;
}

static double sphere_integral(integrand *f)
{
    polar P;
    P.f = f;
    P.a[0] = -f->wi.x; P.a[1] = -f->wi.y; P.a[2] = -f->wi.z;
    /* b1 = the unit vector of y x a (a has no y part), b2 = a x b1 */
    double l = hypot(P.a[0], P.a[2]);
    P.b1[0] = P.a[2] / l; P.b1[1] = 0.0; P.b1[2] = -P.a[0] / l;
    P.b2[0] = P.a[1] * P.b1[2] - P.a[2] * P.b1[1];
    P.b2[1] = P.a[2] * P.b1[0] - P.a[0] * P.b1[2];
    P.b2[2] = P.a[0] * P.b1[1] - P.a[1] * P.b1[0];
    const int nt = 16, np = 32;
    double sum = 0.0;
    for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
            double t0 = M_PI * i / nt, t1 = M_PI * (i + 1) / nt;
            double p0 = 2.0 * M_PI * j / np, p1 = 2.0 * M_PI * (j + 1) / np;
            sum += adapt(polar_at, &P, t0, t1, p0, p1, gl_cell(polar_at, &P, t0, t1, p0, p1),
                         1e-9, 10);
        }
    return sum;
}

typedef struct norm_case {
    int w, a;
    unsigned effects;
    tsb_model m;
    double total, upper;
    int fault;
} norm_case;

static void pdf_integrates_to_one(void **state)
{
    (void)state;
    const unsigned effs[2] = { TSB_EFFECTS_ALL, TSB_EFFECT_FRESNEL };
    int n = nmat() * 2 * NPSI;
    norm_case *cs = calloc((size_t)n, sizeof *cs);
    assert_non_null(cs);
    for (int w = 0, k = 0; w < nmat(); ++w)
        for (int e = 0; e < 2; ++e)
            for (int a = 0; a < NPSI; ++a, ++k) {
                cs[k].w = w;
                cs[k].a = a;
                cs[k].effects = effs[e];
                model_of(&cs[k].m, w, effs[e]);
            }
#ifdef _OPENMP
#pragma omp parallel for schedule(dynamic)
#endif
    for (int k = 0; k < n; ++k) {
        norm_case *c = &cs[k];
        integrand f = { &c->m, wi_of(psis[c->a]), 1.0, F_NONE, 0, 1, 1, 0, 0, 0, 0 };
        c->total = sphere_integral(&f);
        c->upper = 0.0;
        for (int j = 0; j < 32; ++j) {
            double p0 = 2.0 * M_PI * j / 32, p1 = 2.0 * M_PI * (j + 1) / 32;
            for (int i = 0; i < 8; ++i) {
                double m0 = i / 8.0, m1 = (i + 1) / 8.0;
                c->upper += adapt(pdf_at, &f, m0, m1, p0, p1,
                                  gl_cell(pdf_at, &f, m0, m1, p0, p1), 1e-8, 6);
            }
        }
        c->fault = f.fault;
    }
    double worst = 0.0;
    int failed = 0;
    for (int k = 0; k < n; ++k) {
        const norm_case *c = &cs[k];
        const char *name = mat_name(c->w);
        double psi = psis[c->a];
        if (c->fault) {
            print_error("%s effects %u psi %g: %s\n", name, c->effects, psi,
                        fault_text[c->fault]);
            failed = 1;
            continue;
        }
        if (fabs(c->total - 1.0) > worst) worst = fabs(c->total - 1.0);
        if (c->w == 1 || c->w >= nmat() - 2)
            printf("%-13s effects %u psi %4g: int pdf = %.9f, below the horizon %.6f\n",
                   name, c->effects, psi, c->total, c->total - c->upper);
        if (!(fabs(c->total - 1.0) < 2e-6)) {
            print_error("%s effects %u psi %g: int pdf = %.10f\n", name, c->effects, psi,
                        c->total);
            failed = 1;
        }
    }
    printf("largest |int pdf - 1| = %.3g\n", worst);
    free(cs);
    assert_false(failed);
}

/* mean(rho cos / pdf) over the sweep's samples against tsb_albedo_deg. */
static void estimator_matches_albedo(void **state)
{
    (void)state;
    const sweep_case *cs = sweep();
    int n = 0, failed = 0;
    double worst = 0.0; /* the largest |estimate - albedo| / tolerance */
    char name[96];
    for (int k = 0; k < sweep_n; ++k) {
        const sweep_case *sc = &cs[k];
        if (!sc->estimate) continue;
        case_name(sc, name, sizeof name);
        assert_int_equal(sc->fault, F_NONE);
        ++n;
        for (int c = 0; c < 3; ++c) {
            /* plus the quadrature's own error estimate */
            double tol = 4.0 * sc->se[c] + 3.0 * sc->albedo_err[c] + 1e-12;
            double d = fabs(sc->mean[c] - sc->albedo[c]);
            if (d / tol > worst) worst = d / tol;
            if (!(d <= tol)) {
                print_error("%s ch %d: estimate %.8g +- %.2g, albedo %.8g (+- %.2g)\n",
                            name, c, sc->mean[c], sc->se[c], sc->albedo[c],
                            sc->albedo_err[c]);
                failed = 1;
            }
        }
        if (sc->effects == TSB_EFFECTS_ALL && sc->a == 1)
            printf("%-13s psi %4g: estimate %.6f +- %.6f, tsb_albedo_deg %.6f\n",
                   mat_name(sc->w), psis[sc->a], sc->mean[0], sc->se[0], sc->albedo[0]);
    }
    printf("estimator: %d cases x %ld samples, largest |estimate - albedo| = %.2f of "
           "the tolerance\n", n, SAMPLES, worst);
    assert_int_equal(n, 9 * 4 + 7 * 4);
    assert_false(failed);
}

static void deterministic_and_finite(void **state)
{
    (void)state;
    const double us[5] = { 0.0, 0x1p-53, 0.5, 1.0 - 0x1p-53, 1.0 };
    const double psis[4] = { 0.0, 45.0, 89.9999, 90.0 - 1e-12 };
    for (int w = 0; w < nmat(); ++w)
        for (unsigned e = 0; e <= TSB_EFFECTS_ALL; ++e) {
            tsb_model m;
            model_of(&m, w, e);
            for (int a = 0; a < 4; ++a) {
                tsb_vec3 wi = wi_of(psis[a]);
                for (int i = 0; i < 5; ++i)
                    for (int j = 0; j < 5; ++j)
                        for (int k = 0; k < 5; ++k) {
                            tsb_vec3 o1, o2;
                            double p1, p2, r1[3], r2[3], pp;
                            tsb_status s1 = tsb_sample_dir(&m, wi, us[i], us[j], us[k], &o1, &p1, r1);
                            tsb_status s2 = tsb_sample_dir(&m, wi, us[i], us[j], us[k], &o2, &p2, r2);
                            assert_int_equal(s1, s2);
                            assert_true(s1 == TSB_OK || s1 == TSB_ERR_OVERFLOW ||
                                        s1 == TSB_ERR_DIVERGENT);
                            assert_memory_equal(&o1, &o2, sizeof o1);
                            assert_true(p1 == p2);
                            assert_memory_equal(r1, r2, sizeof r1);
                            assert_true(isfinite(o1.x) && isfinite(o1.y) && isfinite(o1.z));
                            assert_close(o1.x * o1.x + o1.y * o1.y + o1.z * o1.z, 1.0, 1e-14, 0);
                            assert_true(p1 > 0.0 && p1 <= DBL_MAX);
                            for (int c = 0; c < 3; ++c)
                                assert_true(r1[c] >= 0.0 && r1[c] <= DBL_MAX);
                            /* rho > 0 only where pdf > 0, and the pdf is
                             * tsb_pdf's to 1e-13 (a facet sample's from
                             * its h: 1.0e-14 the worst of these; the
                             * others' but for the last bit) */
                            assert_int_equal(tsb_pdf(&m, wi, o1, &pp), TSB_OK);
                            assert_true(fabs(pp - p1) <= 1e-13 * pp);
                            if (o1.z < 0.0) assert_true(r1[0] == 0.0);
                        }
            }
        }
}

static void errors(void **state)
{
    (void)state;
    tsb_model m;
    model_of(&m, 1, TSB_EFFECTS_ALL);
    tsb_vec3 wo, up = { 0, 0, 1 }, below = { 0.1, 0, -0.5 }, flat = { 1, 0, 0 };
    tsb_vec3 zero = { 0, 0, 0 }, nan3 = { NAN, 0, 1 };
    double pdf = 1, rho[3] = { 1, 1, 1 };
    assert_int_equal(tsb_sample_dir(&m, below, 0.5, 0.5, 0.5, &wo, &pdf, rho), TSB_ERR_RANGE);
    assert_true(pdf == 0.0 && rho[0] == 0.0 && wo.z == 0.0);
    assert_int_equal(tsb_sample_dir(&m, flat, 0.5, 0.5, 0.5, &wo, &pdf, rho), TSB_ERR_RANGE);
    assert_int_equal(tsb_sample_dir(&m, zero, 0.5, 0.5, 0.5, &wo, &pdf, rho), TSB_ERR_DIRECTION);
    assert_int_equal(tsb_sample_dir(&m, nan3, 0.5, 0.5, 0.5, &wo, &pdf, rho), TSB_ERR_DIRECTION);
    assert_int_equal(tsb_sample_dir(&m, up, NAN, 0.5, 0.5, &wo, &pdf, rho), TSB_ERR_RANGE);
    assert_int_equal(tsb_sample_dir(&m, up, 0.5, -0.1, 0.5, &wo, &pdf, rho), TSB_ERR_RANGE);
    assert_int_equal(tsb_sample_dir(&m, up, 0.5, 0.5, 1.5, &wo, &pdf, rho), TSB_ERR_RANGE);
    assert_int_equal(tsb_sample_dir(NULL, up, 0.5, 0.5, 0.5, &wo, &pdf, rho), TSB_ERR_NULL);
    assert_int_equal(tsb_sample_dir(&m, up, 0.5, 0.5, 0.5, NULL, &pdf, rho), TSB_ERR_NULL);
    assert_int_equal(tsb_pdf(&m, below, up, &pdf), TSB_ERR_RANGE);
    assert_int_equal(tsb_pdf(&m, up, zero, &pdf), TSB_ERR_DIRECTION);
    assert_int_equal(tsb_pdf(&m, up, up, NULL), TSB_ERR_NULL);
    /* w_o = -w_i: finite */
    tsb_vec3 wi = wi_of(30.0), anti = { -wi.x, -wi.y, -wi.z };
    assert_int_equal(tsb_pdf(&m, wi, anti, &pdf), TSB_OK);
    assert_true(isfinite(pdf) && pdf >= 0.0);
    /* a model tsb_model_init did not make */
    tsb_model bad = m;
    bad.fresnel_src[2] = 7;
    assert_int_equal(tsb_pdf(&bad, up, up, &pdf), TSB_ERR_RANGE);
    assert_int_equal(tsb_sample_dir(&bad, up, 0.5, 0.5, 0.5, &wo, &pdf, rho), TSB_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(gamma_q_known),
        cmocka_unit_test(errors),
        cmocka_unit_test(deterministic_and_finite),
        cmocka_unit_test(pdf_integrates_to_one),
        cmocka_unit_test(chi2_sweep),
        cmocka_unit_test(chi2_catches_wrong_pdf),
        cmocka_unit_test(estimator_matches_albedo),
    };
    /* TSB_TEST_FILTER=name runs one test (while iterating) */
    if (getenv("TSB_TEST_FILTER")) cmocka_set_test_filter(getenv("TSB_TEST_FILTER"));
    int failed = cmocka_run_group_tests(tests, NULL, NULL);
    free(sweep_cases);
    return failed;
}
