/* exr_pixels.h - the pixels of the EXR lobe images and image slices
 * (formats/exr-lobes.md), shared by the public pixel functions and the EXR
 * writer so that both compute every pixel by the same code (internal). */
#ifndef TSB_LOBES_H
#define TSB_LOBES_H

#include "tsbrdf.h"

/* One image: a lobe at incidence psi, or a slice at phi_d. */
typedef struct tsb_image {
    int slice;           /* 0: lobe over the half-vector disk; 1: slice    */
    int width, height;   /* pixels; a lobe is width x width                */
    int square;          /* slices: theta_h = ((x + 0.5) / W)^2 * 90 deg   */
    double angle_deg;    /* psi (lobes) or phi_d (slices), degrees, no -0  */
    double sin_a, cos_a; /* their sine and cosine (tsb_sincos_deg)         */
} tsb_image;

/* A lobe at psi (degrees, [0, 90)) of size x size pixels (1 ..
 * TSB_EXR_MAX_SIZE). TSB_ERR_RANGE otherwise. */
tsb_status tsb_image_lobe(tsb_image *im, double psi_deg, int size);

/* A slice at phi_d (degrees, [0, 180]) of width x height pixels (each 1 ..
 * TSB_EXR_MAX_SIZE); square: nonzero for the MERL spacing of theta_h.
 * TSB_ERR_RANGE otherwise. */
tsb_status tsb_image_slice(tsb_image *im, double phi_d_deg, int width,
                           int height, int square);

/* Pixels x0 .. x0 + count - 1 of row y (all inside the image) into
 * rgba[4 * i + c], c = R, G, B, A: rho in 1/sr, and A = 1 where the pixel
 * has a direction pair above the horizon with a finite rho, else A = 0 and
 * R = G = B = 0. The model must be valid (tsb_model_check). */
void tsb_image_row(const tsb_model *model, const tsb_image *im, int y, int x0,
                   int count, double *rgba);

#endif
