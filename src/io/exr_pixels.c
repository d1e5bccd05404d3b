/* exr_pixels.c - the pixels of the EXR images (formats/exr-lobes.md): lobes over
 * the half-vector disk at one incidence angle psi, and Burley's image slices
 * (theta_h x theta_d) at one phi_d.
 *
 * Each pixel is one direction pair, and its tsb_pair is filled directly
 * from the quantities the parameterization gives exactly (the half vector
 * of a lobe pixel, the half and difference angles of a slice pixel) rather
 * than rebuilt from w_i and w_o, then handed to the model's own kernel
 * (tsb_eval_pair: q, F, D and their combination, effects included). The
 * paper path needs the eq. (14) angles of each pair, so there the pixel goes
 * through tsb_eval() with its two directions instead. */
#include "exr_pixels.h"

#include "io.h"
#include "merl.h"

#include <math.h>
#include <string.h>

tsb_status tsb_image_lobe(tsb_image *im, double psi_deg, int size)
{
    if (!(psi_deg >= 0.0 && psi_deg < 90.0)) return TSB_ERR_RANGE; /* NaN too */
    if (size < 1 || size > TSB_EXR_MAX_SIZE) return TSB_ERR_RANGE;
    memset(im, 0, sizeof *im);
    im->width = im->height = size;
    im->angle_deg = psi_deg + 0.0; /* -0 -> +0 */
    tsb_sincos_deg(im->angle_deg, &im->sin_a, &im->cos_a);
    return TSB_OK;
}

tsb_status tsb_image_slice(tsb_image *im, double phi_d_deg, int width,
                           int height, int square)
{
    if (!(phi_d_deg >= 0.0 && phi_d_deg <= 180.0)) return TSB_ERR_RANGE;
    if (width < 1 || width > TSB_EXR_MAX_SIZE) return TSB_ERR_RANGE;
    if (height < 1 || height > TSB_EXR_MAX_SIZE) return TSB_ERR_RANGE;
    memset(im, 0, sizeof *im);
    im->slice = 1;
    im->width = width;
    im->height = height;
    im->square = square != 0;
    im->angle_deg = phi_d_deg + 0.0;
    tsb_sincos_deg(im->angle_deg, &im->sin_a, &im->cos_a);
    return TSB_OK;
}

/* rho of a pair that is above the horizon into px[0..2], A into px[3]; no
 * finite value (masking off, exactly grazing) counts as not valid. */
static void finish_pixel(const tsb_model *m, const tsb_pair *p, tsb_vec3 w_i,
                         tsb_vec3 w_o, double px[4])
{
    tsb_status st = m->path == TSB_PATH_VECTOR ? tsb_eval_pair(m, p, px)
                                               : tsb_eval(m, w_i, w_o, px);
    if (st == TSB_OK) {
        px[3] = 1.0;
    } else {
        px[0] = px[1] = px[2] = px[3] = 0.0;
    }
}

/* A lobe pixel. With w_i = (-sin psi, 0, cos psi) and the unit half vector
 * h = (u, v, h_z), h_z = sqrt(1 - u^2 - v^2) (evaluated left to right;
 * positive wherever u^2 + v^2 < 1, as pixel centres keep 1 - u^2 - v^2 >=
 * 1 / N^2):
 *     cos psi' = w_i . h = cos psi h_z - sin psi u,
 *     w_o = 2 (w_i . h) h - w_i,  cos th = 2 cos psi' h_z - cos psi,
 *     alpha = atan2(sqrt(u^2 + v^2), h_z),
 *     sin psi' = |w_i x h|.
 * cos th >= 0 implies cos psi' > 0 (as cos psi > 0), so every pixel that
 * passes the horizon test has its facet facing the source. */
static void lobe_pixel(const tsb_model *m, const tsb_image *im, double u,
                       double v, double px[4])
{
    const double sp = im->sin_a, cp = im->cos_a;
    double r2 = u * u + v * v;
    px[0] = px[1] = px[2] = px[3] = 0.0;
    if (!(r2 < 1.0)) return; /* outside the disk */
    double hz = sqrt(1.0 - u * u - v * v); /* as written; > 0 here */
    double cos_d = cp * hz - sp * u;
    double cos_o = 2.0 * cos_d * hz - cp;
    if (!(cos_o >= 0.0)) return; /* w_o below the horizon */
    double r = sqrt(r2);
    double cx = cp * v, cy = cp * u + sp * hz, cz = sp * v; /* w_i x h, |.| */
    tsb_pair p;
    p.cos_i = cp;
    p.cos_o = cos_o;
    p.cos_h = hz;
    p.sin_h = r;
    p.alpha_deg = atan2(r, hz) / TSB_DEG;
    p.cos_d = cos_d;
    p.sin_d = sqrt(cx * cx + cy * cy + cz * cz);
    p.above = 1;
    tsb_vec3 w_i = { -sp, 0.0, cp };
    tsb_vec3 w_o = { 2.0 * cos_d * u + sp, 2.0 * cos_d * v, cos_o };
    finish_pixel(m, &p, w_i, w_o, px);
}

/* A slice pixel: the MERL frame (phi_h = 0), where alpha = theta_h and
 * psi' = theta_d exactly, and the cosines of the pair are those of the
 * MERL bake (tsb_merl_cosines), so a slice and a MERL table agree on which
 * samples are above the horizon. */
static void slice_pixel(const tsb_model *m, const tsb_image *im, double th,
                        double td, double sd, double cd, double px[4])
{
    double sh, ch, ci, co;
    px[0] = px[1] = px[2] = px[3] = 0.0;
    tsb_sincos_deg(th, &sh, &ch);
    if (im->angle_deg == 0.0 || im->angle_deg == 180.0) {
        /* In the plane of the half vector the cosines are those of the
         * sum and the difference of the angles: cos psi = cos(theta_h +
         * theta_d) at phi_d = 0 (cos th at 180), exactly 0 where the sum
         * is 90 (formats/exr-lobes.md: validity from the angles, the sum
         * in double precision), and without the cancellation of cos cos -
         * sin sin near the edge. */
        double s_sum, c_sum, s_dif, c_dif;
        tsb_sincos_deg(th + td, &s_sum, &c_sum);
        tsb_sincos_deg(th - td, &s_dif, &c_dif);
        ci = im->angle_deg == 0.0 ? c_sum : c_dif;
        co = im->angle_deg == 0.0 ? c_dif : c_sum;
    } else {
        tsb_merl_cosines(ch, sh, cd, sd, im->cos_a, &ci, &co);
    }
    if (!(ci > 0.0) || !(co >= 0.0)) return; /* a direction below */
    tsb_pair p;
    p.cos_i = ci;
    p.cos_o = co;
    p.cos_h = ch;
    p.sin_h = sh;
    p.alpha_deg = th;
    p.cos_d = cd;
    p.sin_d = sd;
    p.above = 1;
    tsb_vec3 w_i = { 0.0, 0.0, 1.0 }, w_o = w_i;
    if (m->path != TSB_PATH_VECTOR)
        tsb_merl_dirs(th, td, im->angle_deg, &w_i, &w_o);
    finish_pixel(m, &p, w_i, w_o, px);
}

/* theta_h of slice column x, degrees. */
static double slice_theta_h(const tsb_image *im, int x)
{
    double t = (x + 0.5) / im->width;
    return im->square ? t * t * 90.0 : t * 90.0;
}

void tsb_image_row(const tsb_model *model, const tsb_image *im, int y, int x0,
                   int count, double *rgba)
{
    if (!im->slice) {
        const double n = im->width;
        double v = 1.0 - 2.0 * (y + 0.5) / n;
        for (int i = 0; i < count; ++i) {
            double u = 2.0 * (x0 + i + 0.5) / n - 1.0;
            lobe_pixel(model, im, u, v, rgba + 4 * i);
        }
        return;
    }
    double td = (y + 0.5) / im->height * 90.0, sd, cd;
    tsb_sincos_deg(td, &sd, &cd);
    for (int i = 0; i < count; ++i)
        slice_pixel(model, im, slice_theta_h(im, x0 + i), td, sd, cd,
                    rgba + 4 * i);
}

tsb_status tsb_lobe_pixel(const tsb_model *model, double psi_deg, int size,
                          int x, int y, double rgba[4])
{
    if (!model || !rgba) return TSB_ERR_NULL;
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
    tsb_image im;
    if (tsb_model_check(model) != TSB_OK ||
        tsb_image_lobe(&im, psi_deg, size) != TSB_OK)
        return TSB_ERR_RANGE;
    if (x < 0 || x >= size || y < 0 || y >= size) return TSB_ERR_RANGE;
    tsb_image_row(model, &im, y, x, 1, rgba);
    return TSB_OK;
}

tsb_status tsb_slice_pixel(const tsb_model *model, double phi_d_deg,
                           int width, int height, int square_theta_h, int x,
                           int y, double rgba[4])
{
    if (!model || !rgba) return TSB_ERR_NULL;
    rgba[0] = rgba[1] = rgba[2] = rgba[3] = 0.0;
    tsb_image im;
    if (tsb_model_check(model) != TSB_OK ||
        tsb_image_slice(&im, phi_d_deg, width, height, square_theta_h) != TSB_OK)
        return TSB_ERR_RANGE;
    if (x < 0 || x >= width || y < 0 || y >= height) return TSB_ERR_RANGE;
    tsb_image_row(model, &im, y, x, 1, rgba);
    return TSB_OK;
}
