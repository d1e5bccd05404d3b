/* render_loop.c - the loop a renderer writes around libtsbrdf: at a
 * shading point, light arrives from w_i (the local frame: +z the surface
 * normal); draw outgoing directions with tsb_sample_dir, weight each by
 * rho cos(th) / pdf, and, where a second strategy (here: uniform
 * hemisphere sampling, standing in for light sampling) could have made the
 * same direction, combine them with the balance heuristic, which needs
 * tsb_pdf. Both estimates of the directional albedo are printed beside
 * tsb_albedo_deg's quadrature.
 *
 *     render_loop [preset [psi_deg [samples]]]
 * prints one line per estimate: "name value stderr" (green channel), then
 * "albedo value error". */
#include <tsbrdf.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

/* Any uniform generator in [0, 1) will do; this one is splitmix64. */
static double next_u(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return (double)((z ^ (z >> 31)) >> 11) * (1.0 / 9007199254740992.0);
}

int main(int argc, char **argv)
{
    const char *name = argc > 1 ? argv[1] : TSB_DEFAULT_PRESET;
    double psi = argc > 2 ? atof(argv[2]) : 30.0;
    long n = argc > 3 ? atol(argv[3]) : 1000000;
    const double pi = 3.14159265358979323846;
    tsb_material mat;
    tsb_model model;
    tsb_status st = tsb_preset_material(tsb_preset_find(name), &mat);
    if (st == TSB_OK) st = tsb_model_init(&model, &mat, TSB_PATH_VECTOR);
    if (st != TSB_OK || n < 2 || !(psi >= 0.0 && psi < 90.0)) {
        fprintf(stderr, "render_loop: %s\n", st != TSB_OK ? tsb_strerror(st) : "bad arguments");
        return 1;
    }
    tsb_vec3 wi = { -sin(psi * pi / 180.0), 0.0, cos(psi * pi / 180.0) };
    uint64_t seed = 1;
    double bsdf_sum = 0.0, bsdf_sq = 0.0, mis_sum = 0.0, mis_sq = 0.0;
    for (long s = 0; s < n; ++s) {
        /* 1. the BRDF's own strategy */
        tsb_vec3 wo;
        double pdf, rho[TSB_CHANNELS];
        double u1 = next_u(&seed), u2 = next_u(&seed), u3 = next_u(&seed);
        st = tsb_sample_dir(&model, wi, u1, u2, u3, &wo, &pdf, rho);
        double w = 0.0, w_mis = 0.0;
        if ((st == TSB_OK || st == TSB_ERR_OVERFLOW) && wo.z > 0.0) {
            w = rho[1] * wo.z / pdf;               /* rho cos / pdf */
            double p_other = 1.0 / (2.0 * pi);      /* uniform hemisphere */
            w_mis = w * pdf / (pdf + p_other);      /* balance heuristic */
        }
        /* 2. the other strategy: a uniform direction, weighted with the
         *    BRDF's pdf from tsb_pdf */
        double z = next_u(&seed), ph = 2.0 * pi * next_u(&seed);
        double r = sqrt(fmax(0.0, 1.0 - z * z));
        tsb_vec3 wl = { r * cos(ph), r * sin(ph), z };
        double p_brdf, rl[TSB_CHANNELS];
        if (z > 0.0 && tsb_eval(&model, wi, wl, rl) == TSB_OK &&
            tsb_pdf(&model, wi, wl, &p_brdf) == TSB_OK) {
            double p_light = 1.0 / (2.0 * pi);
            w_mis += rl[1] * z / p_light * p_light / (p_light + p_brdf);
        }
        bsdf_sum += w;
        bsdf_sq += w * w;
        mis_sum += w_mis;
        mis_sq += w_mis * w_mis;
    }
    double bm = bsdf_sum / n, mm = mis_sum / n;
    double bse = sqrt(fmax(0.0, bsdf_sq / n - bm * bm) / (n - 1));
    double mse = sqrt(fmax(0.0, mis_sq / n - mm * mm) / (n - 1));
    double a[TSB_CHANNELS], e[TSB_CHANNELS];
    st = tsb_albedo_deg(&model, psi, 0, a, e);
    if (st != TSB_OK) {
        fprintf(stderr, "render_loop: %s\n", tsb_strerror(st));
        return 1;
    }
    printf("brdf-sampling %.8f %.8f\n", bm, bse);
    printf("mis %.8f %.8f\n", mm, mse);
    printf("albedo %.8f %.2g\n", a[1], e[1]);
    return 0;
}
