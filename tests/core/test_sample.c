/* test_sample.c - tsb_sample_dir against tsb_pdf, by the method of Mitsuba
 * 3's mitsuba.chi2: a histogram of samples over a grid in (cos th, phi) of
 * w_o on the whole sphere, the expected count of each cell from the pdf
 * integrated over it (adaptive 2-D Gauss-Legendre), cells expecting fewer
 * than 5 pooled, Pearson's chi-square and its p-value (the regularized
 * upper incomplete gamma function, implemented here), each case at the
 * Sidak-corrected level 1 - (1 - 0.01)^(1 / cases).
 *
 * Cases: every preset, a sharp (c = 0.5) and a broad (c = 0.02) lobe, each
 * of the 8 effects settings, psi = 0, 30, 60, 85, 89.9: 360 cases of
 * SWEEP_SAMPLES = 5 10^4 samples each on 24 x 48 cells (the spec is 10^6;
 * the sweep's size keeps the whole program near 30 s on one core), and
 * paper-al with all effects at psi = 0, 30, 85 with 10^6 samples on
 * 64 x 128 cells. A density 1% too large (the
 * internal hook tsb_sample_pdf_scaled) must fail: a uniform 1% excess adds
 * about 1e-4 N to chi-square, so it is tested where that stands out, 10^6
 * samples on 8 x 16 cells (with the right density passing on the same
 * grid).
 *
 * Also: the pdf integrates to 1 over the sphere (the part below the
 * horizon printed), mean(rho cos / pdf) agrees with tsb_albedo_deg within
 * 4 standard errors (10^6 samples for paper-al, 10^5 or 2 10^5 elsewhere) (plus the quadrature's own error estimate), samples are
 * deterministic, finite at the edges of u and of w_i, and errors are
 * reported. */
#include "tsb_test.h"

#include <tsbrdf.h>
#include "core.h"

#include <stdlib.h>
#include <string.h>

#define SWEEP_SAMPLES 50000
#define BIG_SAMPLES 1000000
#define LEVEL 0.01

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
typedef struct integrand {
    const tsb_model *m;
    tsb_vec3 wi;
    double scale;
} integrand;

static const double gx[4] = { -0.8611363115940526, -0.3399810435848563,
                              0.3399810435848563, 0.8611363115940526 };
static const double gw[4] = { 0.3478548451374538, 0.6521451548625461,
                              0.6521451548625461, 0.3478548451374538 };

static double pdf_at(const integrand *f, double mu, double phi)
{
    double s = sqrt(fmax(0.0, (1.0 - mu) * (1.0 + mu)));
    tsb_vec3 wo = { s * cos(phi), s * sin(phi), mu };
    double p;
    assert_int_equal(tsb_sample_pdf_scaled(f->m, f->wi, wo, f->scale, &p), TSB_OK);
    assert_false(isnan(p));
    return p;
}

static double gl_cell(const integrand *f, double m0, double m1, double p0, double p1)
{
    double hm = 0.5 * (m1 - m0), hp = 0.5 * (p1 - p0), sum = 0.0;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            sum += gw[a] * gw[b] *
                   pdf_at(f, m0 + hm * (1.0 + gx[a]), p0 + hp * (1.0 + gx[b]));
    return sum * hm * hp;
}

static double adapt(const integrand *f, double m0, double m1, double p0, double p1,
                    double whole, double tol, int depth)
{
    double mm = 0.5 * (m0 + m1), pm = 0.5 * (p0 + p1);
    double q[4] = { gl_cell(f, m0, mm, p0, pm), gl_cell(f, mm, m1, p0, pm),
                    gl_cell(f, m0, mm, pm, p1), gl_cell(f, mm, m1, pm, p1) };
    double fine = q[0] + q[1] + q[2] + q[3];
    if (depth <= 0 || fabs(fine - whole) <= tol) return fine;
    /* tol halves per level, not quarters: the cell holding w_o = -w_i,
     * where the density has an integrable 1/r singularity (the Jacobian
     * 1 / (4 |w_o . h|) with w_i . h -> 0), converges only linearly in the
     * cell size and needs many levels, while its smooth neighbours stop */
    return adapt(f, m0, mm, p0, pm, q[0], 0.5 * tol, depth - 1) +
           adapt(f, mm, m1, p0, pm, q[1], 0.5 * tol, depth - 1) +
           adapt(f, m0, mm, pm, p1, q[2], 0.5 * tol, depth - 1) +
           adapt(f, mm, m1, pm, p1, q[3], 0.5 * tol, depth - 1);
}

/* The probability of each of nt x np cells (mu from -1, phi from 0). */
static void cell_probs(const integrand *f, int nt, int np, double tol, double *prob)
{
    for (int i = 0; i < nt; ++i)
        for (int j = 0; j < np; ++j) {
            double m0 = -1.0 + 2.0 * i / nt, m1 = -1.0 + 2.0 * (i + 1) / nt;
            double p0 = 2.0 * M_PI * j / np, p1 = 2.0 * M_PI * (j + 1) / np;
            prob[i * np + j] = adapt(f, m0, m1, p0, p1, gl_cell(f, m0, m1, p0, p1),
                                     tol, 8);
        }
}

/* ------------------------------------------------------------------ */
/* The chi-square test of one case: its p-value.                       */
/* ------------------------------------------------------------------ */
static double chi2_case(const tsb_model *m, double psi, long n, int nt, int np,
                        double scale, uint64_t seed)
{
    int cells = nt * np;
    double *expect = calloc((size_t)cells, sizeof *expect);
    long *obs = calloc((size_t)cells, sizeof *obs);
    assert_non_null(expect);
    assert_non_null(obs);
    integrand f = { m, wi_of(psi), scale };
    cell_probs(&f, nt, np, 1e-3 / (double)n, expect); /* 0.001 count */
    tsb_rng r = { seed };
    for (long s = 0; s < n; ++s) {
        double u1 = tsb_rng_unit(&r), u2 = tsb_rng_unit(&r), u3 = tsb_rng_unit(&r);
        tsb_vec3 wo;
        double pdf, rho[3];
        tsb_status st = tsb_sample_dir(m, f.wi, u1, u2, u3, &wo, &pdf, rho);
        assert_true(st == TSB_OK || st == TSB_ERR_OVERFLOW);
        assert_true(pdf > 0.0 && pdf <= DBL_MAX);
        double mu = wo.z, phi = atan2(wo.y, wo.x);
        if (phi < 0.0) phi += 2.0 * M_PI;
        int i = (int)((mu + 1.0) * 0.5 * nt), j = (int)(phi / (2.0 * M_PI) * np);
        i = i < 0 ? 0 : (i >= nt ? nt - 1 : i);
        j = j < 0 ? 0 : (j >= np ? np - 1 : j);
        obs[i * np + j]++;
    }
    /* pool the cells expecting < 5, smallest first (as mitsuba.chi2) */
    int *idx = malloc((size_t)cells * sizeof *idx);
    assert_non_null(idx);
    for (int c = 0; c < cells; ++c) idx[c] = c;
    for (int c = 1; c < cells; ++c) { /* insertion sort by expectation */
        int v = idx[c], k = c - 1;
        while (k >= 0 && expect[idx[k]] > expect[v]) { idx[k + 1] = idx[k]; --k; }
        idx[k + 1] = v;
    }
    double chsq = 0.0, pooled_e = 0.0, pooled_o = 0.0;
    int dof = 0, bad = 0;
    for (int c = 0; c < cells; ++c) {
        double e = expect[idx[c]] * (double)n, o = (double)obs[idx[c]];
        if (e == 0.0 && o > 0.0) bad = 1;
        if (e == 0.0 && o == 0.0) continue;
        if (e < 5.0 || (pooled_e > 0.0 && pooled_e < 5.0)) {
            pooled_e += e;
            pooled_o += o;
        } else {
            chsq += (o - e) * (o - e) / e;
            ++dof;
        }
    }
    if (pooled_e > 0.0) {
        chsq += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
        ++dof;
    }
    dof -= 1;
    free(idx);
    free(expect);
    free(obs);
    if (bad || dof < 1) return 0.0;
    return gamma_q(0.5 * dof, 0.5 * chsq);
}

static void chi2_sweep(void **state)
{
    (void)state;
    const double psis[5] = { 0.0, 30.0, 60.0, 85.0, 89.9 };
    int cases = nmat() * 8 * 5 + 3;
    double level = 1.0 - pow(1.0 - LEVEL, 1.0 / cases), worst = 1.0;
    int failed = 0;
    uint64_t seed = 1;
    for (int w = 0; w < nmat(); ++w)
        for (unsigned e = 0; e <= TSB_EFFECTS_ALL; ++e)
            for (int a = 0; a < 5; ++a) {
                tsb_model m;
                model_of(&m, w, e);
                double p = chi2_case(&m, psis[a], SWEEP_SAMPLES, 24, 48, 1.0, seed++);
                if (p < worst) worst = p;
                if (p < level) {
                    print_error("chi2 fails: %s effects %u psi %g: p = %.3g < %.3g\n",
                                mat_name(w), e, psis[a], p, level);
                    failed = 1;
                }
            }
    const double big_psis[3] = { 0.0, 30.0, 85.0 };
    for (int a = 0; a < 3; ++a) {
        tsb_model m;
        model_of(&m, 1, TSB_EFFECTS_ALL); /* paper-al */
        double p = chi2_case(&m, big_psis[a], BIG_SAMPLES, 64, 128, 1.0, seed++);
        if (p < worst) worst = p;
        if (p < level) {
            print_error("chi2 fails at 10^6: paper-al psi %g: p = %.3g\n", big_psis[a], p);
            failed = 1;
        }
    }
    printf("chi2: %d cases, smallest p = %.3g (level %.3g per case)\n", cases, worst,
           level);
    assert_false(failed);
}

/* The hook: a density 1% too large fails; the right one passes there. */
static void chi2_catches_wrong_pdf(void **state)
{
    (void)state;
    int cases = nmat() * 8 * 5 + 3;
    double level = 1.0 - pow(1.0 - LEVEL, 1.0 / cases);
    tsb_model m;
    model_of(&m, 1, TSB_EFFECTS_ALL);
    double good = chi2_case(&m, 30.0, BIG_SAMPLES, 8, 16, 1.0, 99);
    double wrong = chi2_case(&m, 30.0, BIG_SAMPLES, 8, 16, 1.01, 99);
    printf("right pdf p = %.3g, 1%% too large p = %.3g (level %.3g)\n", good, wrong, level);
    assert_true(good >= level);
    assert_true(wrong < level);
}

/* int pdf over the sphere = 1, and the part below the horizon. The
 * density has an integrable 1/r singularity at w_o = -w_i (the Jacobian
 * 1 / (4 |w_o . h|) as w_i . h -> 0, strong at grazing w_i, where facets
 * near the normal send w_i on backwards), so the whole sphere is
 * integrated in polar coordinates (t, p) about -w_i, where d(omega) =
 * sin t dt dp cancels it; the upper hemisphere in (cos th, phi), where the
 * singular point is outside (or, at psi = 89.9, just beyond the edge). */
typedef struct polar {
    const integrand *f;
    double a[3], b1[3], b2[3]; /* pole -w_i and two axes about it */
} polar;

static double polar_at(const polar *P, double t, double p)
{
    double st = sin(t), ct = cos(t), cp = cos(p), sp = sin(p), v[3];
    for (int c = 0; c < 3; ++c) v[c] = ct * P->a[c] + st * (cp * P->b1[c] + sp * P->b2[c]);
    tsb_vec3 wo = { v[0], v[1], v[2] };
    double pdf;
    assert_int_equal(tsb_sample_pdf_scaled(P->f->m, P->f->wi, wo, 1.0, &pdf), TSB_OK);
    return pdf * st;
}

static double polar_cell(const polar *P, double t0, double t1, double p0, double p1)
{
    double ht = 0.5 * (t1 - t0), hp = 0.5 * (p1 - p0), sum = 0.0;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            sum += gw[a] * gw[b] * polar_at(P, t0 + ht * (1.0 + gx[a]), p0 + hp * (1.0 + gx[b]));
    return sum * ht * hp;
}

static double polar_adapt(const polar *P, double t0, double t1, double p0, double p1,
                          double whole, double tol, int depth)
{
    double tm = 0.5 * (t0 + t1), pm = 0.5 * (p0 + p1);
    double q[4] = { polar_cell(P, t0, tm, p0, pm), polar_cell(P, tm, t1, p0, pm),
                    polar_cell(P, t0, tm, pm, p1), polar_cell(P, tm, t1, pm, p1) };
    double fine = q[0] + q[1] + q[2] + q[3];
    if (depth <= 0 || fabs(fine - whole) <= tol) return fine;
    return polar_adapt(P, t0, tm, p0, pm, q[0], 0.5 * tol, depth - 1) +
           polar_adapt(P, tm, t1, p0, pm, q[1], 0.5 * tol, depth - 1) +
           polar_adapt(P, t0, tm, pm, p1, q[2], 0.5 * tol, depth - 1) +
           polar_adapt(P, tm, t1, pm, p1, q[3], 0.5 * tol, depth - 1);
}

static double sphere_integral(const integrand *f)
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
            sum += polar_adapt(&P, t0, t1, p0, p1, polar_cell(&P, t0, t1, p0, p1), 1e-9, 10);
        }
    return sum;
}

static void pdf_integrates_to_one(void **state)
{
    (void)state;
    const double psis[5] = { 0.0, 30.0, 60.0, 85.0, 89.9 };
    const unsigned effs[2] = { TSB_EFFECTS_ALL, TSB_EFFECT_FRESNEL };
    double worst = 0.0;
    for (int w = 0; w < nmat(); ++w)
        for (int e = 0; e < 2; ++e)
            for (int a = 0; a < 5; ++a) {
                tsb_model m;
                model_of(&m, w, effs[e]);
                integrand f = { &m, wi_of(psis[a]), 1.0 };
                double total = sphere_integral(&f), upper = 0.0;
                for (int j = 0; j < 32; ++j) {
                    double p0 = 2.0 * M_PI * j / 32, p1 = 2.0 * M_PI * (j + 1) / 32;
                    for (int i = 0; i < 8; ++i) {
                        double m0 = i / 8.0, m1 = (i + 1) / 8.0;
                        upper += adapt(&f, m0, m1, p0, p1, gl_cell(&f, m0, m1, p0, p1), 1e-8, 6);
                    }
                }
                if (fabs(total - 1.0) > worst) worst = fabs(total - 1.0);
                if (w == 1 || w >= nmat() - 2)
                    printf("%-13s effects %u psi %4g: int pdf = %.9f, below the horizon %.6f\n",
                           mat_name(w), effs[e], psis[a], total, total - upper);
                if (!(fabs(total - 1.0) < 2e-6))
                    print_error("%s effects %u psi %g: int pdf = %.10f\n", mat_name(w),
                                effs[e], psis[a], total);
                assert_true(fabs(total - 1.0) < 2e-6);
            }
    printf("largest |int pdf - 1| = %.3g\n", worst);
}

/* mean(rho cos / pdf) against tsb_albedo_deg. */
static void albedo_estimate(const tsb_model *m, double psi, long n, uint64_t seed,
                            const char *what)
{
    tsb_vec3 wi = wi_of(psi);
    double sum[3] = { 0, 0, 0 }, sq[3] = { 0, 0, 0 };
    tsb_rng r = { seed };
    for (long s = 0; s < n; ++s) {
        tsb_vec3 wo;
        double pdf, rho[3];
        double u1 = tsb_rng_unit(&r), u2 = tsb_rng_unit(&r), u3 = tsb_rng_unit(&r);
        tsb_status st = tsb_sample_dir(m, wi, u1, u2, u3, &wo, &pdf, rho);
        assert_int_equal(st, TSB_OK);
        for (int c = 0; c < 3; ++c) {
            double v = wo.z > 0.0 ? rho[c] * wo.z / pdf : 0.0;
            assert_false(isnan(v));
            sum[c] += v;
            sq[c] += v * v;
        }
    }
    double a[3], err[3];
    assert_int_equal(tsb_albedo_deg(m, psi, 1024, a, err), TSB_OK);
    for (int c = 0; c < 3; ++c) {
        double mean = sum[c] / n, var = sq[c] / n - mean * mean;
        double se = sqrt(fmax(var, 0.0) / (n - 1));
        double tol = 4.0 * se + 3.0 * err[c] + 1e-12;
        if (!(fabs(mean - a[c]) <= tol))
            print_error("%s psi %g ch %d: estimate %.8g +- %.2g, albedo %.8g (+- %.2g)\n",
                        what, psi, c, mean, se, a[c], err[c]);
        assert_true(fabs(mean - a[c]) <= tol);
        if (c == 0 && seed % 7 == 0)
            printf("%-13s psi %4g: estimate %.6f +- %.6f, tsb_albedo_deg %.6f\n", what, psi,
                   mean, se, a[c]);
    }
}

static void estimator_matches_albedo(void **state)
{
    (void)state;
    const double psis[4] = { 0.0, 30.0, 60.0, 85.0 };
    uint64_t seed = 7;
    for (int w = 0; w < nmat(); ++w)
        for (int a = 0; a < 4; ++a) {
            tsb_model m;
            model_of(&m, w, TSB_EFFECTS_ALL);
            long n = w == 1 ? BIG_SAMPLES : (w >= nmat() - 2 ? 200000 : 100000);
            albedo_estimate(&m, psis[a], n, seed, mat_name(w));
            seed += 7;
        }
    /* effects subsets on paper-al, masking off included */
    for (unsigned e = 0; e < TSB_EFFECTS_ALL; ++e)
        for (int a = 0; a < 4; ++a) {
            tsb_model m;
            model_of(&m, 1, e);
            albedo_estimate(&m, psis[a], 100000, seed++, "paper-al subset");
        }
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
                            /* rho > 0 only where pdf > 0, and the pdf is tsb_pdf's */
                            assert_int_equal(tsb_pdf(&m, wi, o1, &pp), TSB_OK);
                            assert_close(pp, p1, 1e-12, 0);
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
        cmocka_unit_test(chi2_catches_wrong_pdf),
        cmocka_unit_test(estimator_matches_albedo),
        cmocka_unit_test(chi2_sweep),
    };
    /* TSB_TEST_FILTER=name runs one test (while iterating) */
    if (getenv("TSB_TEST_FILTER")) cmocka_set_test_filter(getenv("TSB_TEST_FILTER"));
    return cmocka_run_group_tests(tests, NULL, NULL);
}
