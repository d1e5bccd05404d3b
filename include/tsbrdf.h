/*
 * tsbrdf.h - the public interface of libtsbrdf, and its manual.
 *
 * libtsbrdf evaluates the Torrance-Sparrow (1967) model of reflection from
 * rough surfaces in double precision and bakes it into the files renderers
 * already read (MERL-style .binary tables, RGL .bsdf files for Mitsuba 3).
 * The paper is
 *
 *   K. E. Torrance and E. M. Sparrow, "Theory for Off-Specular Reflection
 *   From Roughened Surfaces", J. Opt. Soc. Am. 57(9), 1105-1114 (1967).
 *
 * Equation and table numbers below are the paper's.
 *
 * Conventions (used by every function):
 *   - Local frame: +z is the mean-surface normal. Paper angles map to
 *     directions as
 *         w_i = (-sin psi, 0, cos psi)                     toward the source
 *         w_o = (sin th cos ph, sin th sin ph, cos th)     toward the viewer
 *     so ph = 0 is the forward (specular) side and the mirror direction is
 *     (th, ph) = (psi, 0). Angles in parameters and fields named *_deg
 *     are in DEGREES (the paper's unit; c is per degree), as are the
 *     angles of tsb_pair_from_angles, tsb_angles_from_vectors and the
 *     lobe and slice functions; all others are radians.
 *   - The half vector is h = (w_i + w_o)/|w_i + w_o|, alpha = angle(h, z),
 *     psi' = angle(w_i, h) (the facet incidence angle of eq. 7).
 *   - The BRDF rho is absolute, in 1/sr, without any cosine factor:
 *         rho = rho_d + s F(psi') G D(alpha) / (cos psi cos th)      (eq. 12)
 *         D(alpha) = exp(-(c alpha_deg)^2)                            (eq. 5)
 *     with rho_d = a / d(omega_i) and s = b f / 4 in the paper's symbols. The
 *     paper's adjustable constant is g = s / rho_d (eq. 13), channel by
 *     channel. The normalized form k_s F G D_n / (4 cos psi cos th), with
 *     D_n = D / Z and Z = tsb_facet_norm(c), is the same model with
 *     s = k_s / (4 Z); with fresnel off, k_s <= 1 keeps the facet term's
 *     albedo <= 1 at normal incidence and, with masking on, at every psi
 *     (checked for c from 0.001 to 100); with masking off it grows
 *     toward grazing (1.7 at psi = 85 deg for c = 0.05).
 *   - Below the horizon (cos psi <= 0 or cos th < 0) rho is exactly 0. At
 *     th = 90 deg exactly (with psi < 90 deg) rho is the finite limit of
 *     eq. (22) (G / cos th -> 2 cos(alpha) / cos(psi')). rho is never NaN,
 *     never infinite and never negative: where the exact value exceeds
 *     the largest double (both cosines below ~1e-154, reachable only with
 *     vectors), a channel holds DBL_MAX and the evaluators return
 *     TSB_ERR_OVERFLOW. With subnormal cosines the pair itself carries
 *     fewer digits (relative error ~ 4.9e-324 / cos). Because psi = 90 deg is below the
 *     horizon but th = 90 deg is not, reciprocity rho(w_i, w_o) =
 *     rho(w_o, w_i) holds everywhere except on that exact boundary.
 *   - Colour: three channels R, G, B, each with its own complex index
 *     n - ik, rho_d and s; the geometry is computed once per direction pair
 *     and channels that share (n, k) evaluate F once.
 *
 * Errors: every function that can fail returns a tsb_status; tsb_strerror()
 * gives its text. Functions that touch files also fill an optional tsb_diag
 * with the detail (file name, system error).
 *
 * Thread safety: the library keeps no global mutable state, never prints,
 * exits or aborts. Every function is reentrant; a tsb_model may be shared by
 * any number of threads once tsb_model_init() has returned.
 */
#ifndef TSBRDF_H
#define TSBRDF_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Marks what the shared library exports: the library is built with hidden
 * visibility, so the functions declared here are all it exports. */
#if defined(__GNUC__) && __GNUC__ >= 4
#define TSB_API __attribute__((visibility("default")))
#else
#define TSB_API
#endif

/* ------------------------------------------------------------------ */
/* Version. CMake reads these three macros from this file.             */
/* ------------------------------------------------------------------ */
#define TSB_VERSION_MAJOR 0
#define TSB_VERSION_MINOR 2
#define TSB_VERSION_PATCH 0
#define TSB_VERSION_STRING "0.2.0"

/* The library's version string ("0.2.0"); never NULL. */
TSB_API const char *tsb_version(void);

/* ------------------------------------------------------------------ */
/* Status codes. Values are never renumbered; new codes go at the end. */
/* ------------------------------------------------------------------ */
typedef enum tsb_status {
    TSB_OK = 0,
    TSB_ERR_NULL = 1,         /* a required pointer argument is NULL */
    TSB_ERR_RANGE = 2,        /* a parameter is NaN, infinite or outside its domain */
    TSB_ERR_NOMEM = 3,        /* memory could not be allocated */
    TSB_ERR_IO = 4,           /* a file could not be opened, read, written or renamed */
    TSB_ERR_FORMAT = 5,       /* a file is not of the expected format */
    TSB_ERR_CANCELLED = 6,    /* the progress callback asked to stop */
    TSB_ERR_DIVERGENT = 7,    /* the value has no finite limit (masking off, grazing) */
    TSB_ERR_UNKNOWN = 8,      /* no such preset or name */
    TSB_ERR_EXR = 9,          /* the OpenEXR library reported an error */
    TSB_ERR_DIRECTION = 10,   /* a direction vector is zero or not finite */
    TSB_ERR_OVERFLOW = 11     /* rho exceeds the largest double: DBL_MAX returned */
} tsb_status;
#define TSB_STATUS_COUNT 12

/* A one-line, static description of a status; never NULL, also for values
 * outside the enum ("unknown status"). */
TSB_API const char *tsb_strerror(tsb_status status);

/* Detail of a failure in a function that touches files: which file and why
 * (for instance "cannot create 'out.binary.tmp.x1Y2z3': Permission denied").
 * Always NUL-terminated; empty when there is nothing to add. */
typedef struct tsb_diag {
    char message[512];
} tsb_diag;

/* ------------------------------------------------------------------ */
/* Effects: which terms of eq. (12) a material calls for.               */
/* ------------------------------------------------------------------ */
#define TSB_EFFECT_FRESNEL 1u  /* F(psi'; n - ik); off: F = 1 (as in Fig. 8)      */
#define TSB_EFFECT_MASKING 2u  /* G of Table I; off: G = 1 (Pokrowski-Schulz)     */
#define TSB_EFFECT_DIFFUSE 4u  /* rho_d; off: rho_d = 0                           */
#define TSB_EFFECTS_ALL 7u

/* Writes the effects as a comma-separated list in the order fresnel,
 * masking, diffuse ("fresnel,masking,diffuse"), or "none". Returns the
 * length the full text needs (as snprintf does); buf may be NULL if len is 0. */
TSB_API size_t tsb_effects_format(unsigned effects, char *buf, size_t len);

/* Parses such a list ("none", or names separated by commas, each at most
 * once). TSB_ERR_UNKNOWN on an unknown or repeated name, an empty item or an
 * empty string. */
TSB_API tsb_status tsb_effects_parse(const char *text, unsigned *effects);

/* ------------------------------------------------------------------ */
/* Vectors and the geometry of one direction pair.                      */
/* ------------------------------------------------------------------ */
typedef struct tsb_vec3 {
    double x, y, z;
} tsb_vec3;

/* Everything the terms of eq. (12) need from a direction pair, computed
 * once and shared by all channels. Filled by tsb_pair_from_angles() or
 * tsb_pair_from_vectors(). */
typedef struct tsb_pair {
    double cos_i;     /* n . w_i = cos psi                                  */
    double cos_o;     /* n . w_o = cos th                                   */
    double cos_h;     /* n . h = cos alpha                                  */
    double sin_h;     /* sin alpha                                          */
    double cos_d;     /* w_i . h = cos psi' (>= 0)                          */
    double sin_d;     /* sin psi'                                           */
    double alpha_deg; /* alpha in degrees, in [0, 90]                       */
    int above;        /* 1 when cos psi > 0 and cos th >= 0, else 0 and the
                         other fields are 0                                 */
} tsb_pair;

/* The pair for paper angles (degrees; any finite value, reduced exactly in
 * degrees so that 90 deg gives cos = 0 exactly). Sums and differences of
 * the two directions are formed with half-angle identities, so grazing
 * pairs keep their digits. TSB_ERR_RANGE for a non-finite angle. */
TSB_API tsb_status tsb_pair_from_angles(double psi_deg, double theta_deg,
                                double phi_deg, tsb_pair *pair);

/* The pair for two directions (any length > 0; they are normalized).
 * TSB_ERR_DIRECTION for a zero or non-finite vector. */
TSB_API tsb_status tsb_pair_from_vectors(tsb_vec3 w_i, tsb_vec3 w_o, tsb_pair *pair);

/* Paper angles (degrees) of a direction pair: psi = angle(w_i, z),
 * th = angle(w_o, z), ph = azimuth of w_o measured from the forward side
 * of the plane of incidence, in (-180, 180]. Vectors need not be unit. */
TSB_API tsb_status tsb_angles_from_vectors(tsb_vec3 w_i, tsb_vec3 w_o, double *psi_deg,
                                   double *theta_deg, double *phi_deg);

/* Unit direction of zenith theta and azimuth phi (degrees). */
TSB_API tsb_vec3 tsb_dir_deg(double theta_deg, double phi_deg);

/* The angles of the spherical triangle of reflection, eq. (14), with every
 * inverse function taken in its correct quadrant (atan2 forms). Radians.
 * psi_p >= 0 and theta_p = psi_p + 2 alpha_signed as in the paper. */
typedef struct tsb_paper_angles {
    double psi;       /* psi                                                  */
    double psi_d;     /* psi' (eq. 14a)                                       */
    double alpha;     /* alpha (eq. 14b), >= 0                                */
    double beta1;     /* beta_1: angle at the source point of the triangle    */
    double beta2;     /* beta_2: azimuth of h measured from ph = 0            */
    double psi_p;     /* projection of psi on the plane (z, h), eq. (14c)     */
    double theta_p;   /* projection of th on that plane                       */
    double proj_o;    /* |projection of w_o on that plane|: cos th_p / cos th */
    double cos_psi_d; /* cos psi', cos psi_p, cos th_p, from the quantities */
    double cos_psi_p; /* the angles come from, not from the angles: they    */
    double cos_theta_p; /* keep their digits where the angles near 90 deg */
} tsb_paper_angles;

/* Eq. (14) for paper angles in degrees. For w_i above the horizon and w_o
 * at or above it. TSB_ERR_RANGE for non-finite angles. */
TSB_API tsb_status tsb_paper_angles_deg(double psi_deg, double theta_deg,
                                double phi_deg, tsb_paper_angles *angles);

/* ------------------------------------------------------------------ */
/* The terms.                                                           */
/* ------------------------------------------------------------------ */

/* Eq. (5) without the constant b: D(alpha) = exp(-(c alpha_deg)^2), c per
 * degree, alpha in degrees. */
TSB_API double tsb_facet_D(double c_per_deg, double alpha_deg);

/* Z = 2 pi int_0^{pi/2} D(a) cos a sin a da (sr): the normalization that
 * makes D / Z a distribution of facet normals (int D_n cos alpha dw = 1).
 * Z = pi for c = 0. Accurate to a few ulp for any c >= 0. */
TSB_API double tsb_facet_norm(double c_per_deg);

/* Unpolarized Fresnel reflectance F(psi', n - ik) from vacuum (eq. 7), for
 * cos_i = cos psi' (clamped to [0, 1]), n > 0, k >= 0. The form needs no tan
 * and has no cancellation for n < 1 (b is taken first, a = n k / b). The
 * matched index n = 1, k = 0 reflects nothing: F = 0 at every angle. */
TSB_API double tsb_fresnel(double cos_i, double n, double k);

/* G of Table I (the V-groove masking and shadowing factor, eqs. 16-21) for
 * projected angles in radians, psi_p in [0, pi/2], theta_p in [-pi/2, pi/2].
 * Eqs. (21) are evaluated in the closed form
 *   G = 2 |cos x cos b| / (|cos x cos b| + |sin x sin b|),  x = (b - a)/2,
 * algebraically equal to eq. (21a) with eq. (21b) (a = psi_p, b = theta_p;
 * interchanged in the shadowing region), exact at A = 0 (G = 1) and at
 * theta_p = +-pi/2 (G = 0). */
TSB_API double tsb_g_table1(double psi_p, double theta_p);

/* G / cos theta_p of Table I, finite at theta_p = +-pi/2 (where it is
 * 2 cos x / |sin x|). */
TSB_API double tsb_g_table1_over_cos(double psi_p, double theta_p);

/* The closed vector form of G (Blinn 1977; equal to Table I):
 * G = min(1, 2 cos_h cos_o / cos_d, 2 cos_h cos_i / cos_d). */
TSB_API double tsb_g_vector(const tsb_pair *pair);

/* Which computation gives G / (cos psi cos th). */
typedef enum tsb_path {
    TSB_PATH_VECTOR = 0, /* the vector form, no inverse trigonometry (default) */
    TSB_PATH_PAPER = 1   /* eq. (14) angles, Table I, eqs. (21)               */
} tsb_path;

/* G / cos th for paper angles (degrees) along the chosen path: the factor
 * of Fig. 7 and Fig. 10, finite at th = 90 deg. 0 below the horizon. */
TSB_API tsb_status tsb_g_over_cos_deg(tsb_path path, double psi_deg, double theta_deg,
                              double phi_deg, double *value);

/* ------------------------------------------------------------------ */
/* Materials.                                                           */
/* ------------------------------------------------------------------ */
#define TSB_CHANNELS 3

typedef struct tsb_material {
    double c;              /* facet slope constant of eq. (5), per degree, >= 0 */
    double n[TSB_CHANNELS];/* real index, > 0, per channel R, G, B              */
    double k[TSB_CHANNELS];/* absorption index, >= 0 (the index is n - ik)      */
    double rho_d[TSB_CHANNELS]; /* diffuse reflectance, 1/sr, >= 0              */
    double s[TSB_CHANNELS];     /* specular constant s = b f / 4, 1/sr, >= 0    */
    unsigned effects;      /* TSB_EFFECT_* flags that are on                   */
} tsb_material;

/* Upper limits of the material parameters. */
#define TSB_MAX_C 1e4       /* c, per degree                                */
#define TSB_MAX_INDEX 1e6   /* n and k                                      */
#define TSB_MAX_LEVEL 1e12  /* rho_d and s, 1/sr                            */

/* Checks every parameter: finite, c in [0, TSB_MAX_C], n in
 * (0, TSB_MAX_INDEX], k in [0, TSB_MAX_INDEX], rho_d and s in
 * [0, TSB_MAX_LEVEL], no unknown effect bits.
 * TSB_ERR_RANGE names nothing; use tsb_material_problem() for the field. */
TSB_API tsb_status tsb_material_check(const tsb_material *m);

/* The name of the first invalid field ("c", "n", "k", "diffuse",
 * "specular", "effects"), "material" if m is NULL, or NULL if the
 * material is valid. */
TSB_API const char *tsb_material_problem(const tsb_material *m);

/* How a specular level is given. */
typedef enum tsb_spec_mode {
    TSB_SPEC_ABSOLUTE = 0, /* s itself, 1/sr                               */
    TSB_SPEC_G = 1,        /* the paper's g: s = g * rho_d (eq. 13)        */
    TSB_SPEC_KS = 2        /* the normalized form: s = k_s / (4 Z(c))      */
} tsb_spec_mode;

/* Sets m->s from a level given in one of the forms above, using m->c and
 * m->rho_d as they are now (so set those first). */
TSB_API tsb_status tsb_material_set_specular(tsb_material *m, tsb_spec_mode mode,
                                     const double value[TSB_CHANNELS]);

/* A named material. Presets are constant data. */
typedef struct tsb_preset {
    const char *name;        /* "paper-al"                                  */
    const char *summary;     /* one line                                    */
    const char *source;      /* where the constants come from               */
    tsb_material material;   /* s is 0 here: tsb_preset_material() resolves it */
    tsb_spec_mode spec_mode; /* how the preset defines its specular level   */
    double spec_value[TSB_CHANNELS]; /* in that form                        */
    double wavelength_um[TSB_CHANNELS]; /* wavelength of n, k per channel   */
} tsb_preset;

TSB_API size_t tsb_preset_count(void);
/* The i-th preset (0 <= i < tsb_preset_count()), else NULL. */
TSB_API const tsb_preset *tsb_preset_at(size_t i);
/* The preset of that name, or NULL. The default material is "paper-al". */
TSB_API const tsb_preset *tsb_preset_find(const char *name);
/* The preset's material with s resolved from spec_mode and spec_value. */
TSB_API tsb_status tsb_preset_material(const tsb_preset *preset, tsb_material *m);
#define TSB_DEFAULT_PRESET "paper-al"

/* ------------------------------------------------------------------ */
/* The model: a checked material ready to evaluate.                     */
/* ------------------------------------------------------------------ */
/* F(psi', n - ik) of one channel as polynomials in cos psi' over
 * [TSB_FRESNEL_LO, 1]: what tsb_eval() and tsb_sample_dir() take for F
 * along their fast path instead of the formula's two square roots and a
 * division (fitted by tsb_model_init(); prepared data, which only the
 * library reads). Piece j covers 1/TSB_FRESNEL_SUB of a binade of cos psi'
 * and holds its centre, the inverse of its width and TSB_FRESNEL_TERMS
 * coefficients. */
#define TSB_FRESNEL_LO 0.05
#define TSB_FRESNEL_SUB_BITS 2
#define TSB_FRESNEL_SUB (1 << TSB_FRESNEL_SUB_BITS)
#define TSB_FRESNEL_TERMS 12
#define TSB_FRESNEL_PIECES (TSB_FRESNEL_SUB * 5)
typedef struct tsb_fresnel_table {
    double n, k;        /* the index it was fitted for                      */
    double err;         /* bound on its relative difference from
                           tsb_fresnel(); 0 when there is no table          */
    double piece[TSB_FRESNEL_PIECES][TSB_FRESNEL_TERMS + 2];
} tsb_fresnel_table;

/* What tsb_sample_dir() and tsb_pdf() need of the model apart from w_i
 * (sample.c): which lobes are on, the constants of their weights and of
 * the facet lobe's proposal; prepared by tsb_model_init(). */
typedef struct tsb_lobes {
    int spec;      /* the facet lobe is on: some s > 0                      */
    int diff;      /* the cosine lobe is on: diffuse on and some rho_d > 0  */
    int fresnel;   /* Schlick's F in the facet lobe's weight                */
    double ws0;    /* 4 Z mean(s): the facet lobe's albedo before F         */
    double wd;     /* pi mean(rho_d): the cosine lobe's                     */
    double F0;     /* Schlick's F0 of the mean index                        */
    double k2;     /* k^2, k = c 180 / pi per radian (0 when c = 0)          */
    double inv_k;  /* 1 / k (0 when c = 0)                                  */
    double T;      /* 1 - exp(-K), K = k^2 (pi/2)^2: the proposal's mass     */
    double KT;     /* K / T (1 when c = 0)                                  */
} tsb_lobes;

/* Made by tsb_model_init() and only read after: a model whose fields are
 * changed afterwards is not one tsb_model_init() made (make a new one).
 * The evaluators and the one-pair sampler trust its values (a Fresnel
 * table fitted for another index they notice and leave unused); the
 * bakers and the writers check them (TSB_ERR_RANGE), and the batch
 * functions go pair by pair for a model that fails the check. About 7 KB;
 * a copy of a model is a model. Its size is part of the ABI (0.2.0 added
 * lobes and fresnel; the soname is libtsbrdf.so.0.2). */
typedef struct tsb_model {
    tsb_material mat;   /* a copy of the material                           */
    tsb_path path;      /* how G / (cos psi cos th) is computed             */
    double norm;        /* Z = tsb_facet_norm(mat.c)                        */
    int fresnel_src[TSB_CHANNELS]; /* channel whose F this channel reuses   */
    tsb_lobes lobes;    /* the sampler's lobes                              */
    tsb_fresnel_table fresnel[TSB_CHANNELS]; /* per channel that is its own
                                                fresnel_src                 */
} tsb_model;

/* Checks the material and prepares the model. TSB_ERR_RANGE for an invalid
 * material or path. About 0.1 ms for each distinct index (its Fresnel
 * table). */
TSB_API tsb_status tsb_model_init(tsb_model *model, const tsb_material *material,
                          tsb_path path);

/* The terms of eq. (12) at one pair, after effects are applied (an effect
 * that is off shows its neutral value: F = 1, G = 1, rho_d = 0). */
typedef struct tsb_terms {
    double F[TSB_CHANNELS];
    double G;
    double D;
    double g_over_cos;   /* G / (cos psi cos th), finite where rho is    */
    double rho[TSB_CHANNELS];
} tsb_terms;

/* rho for a prepared pair; the kernel behind every other evaluator.
 * 0 for a pair below the horizon. TSB_ERR_DIVERGENT (rho set to 0) when
 * masking is off and a direction is exactly grazing, where the
 * Pokrowski-Schulz form has no finite value. TSB_ERR_OVERFLOW (DBL_MAX in
 * the channels concerned) where the exact value exceeds the largest
 * double. */
TSB_API tsb_status tsb_eval_pair(const tsb_model *model, const tsb_pair *pair,
                         double rho[TSB_CHANNELS]);

/* Same with every term reported. terms->rho equals tsb_eval_pair's rho. */
TSB_API tsb_status tsb_eval_terms(const tsb_model *model, const tsb_pair *pair,
                          tsb_terms *terms);

/* rho (1/sr) for two directions (normalized internally). Along the vector
 * path most pairs take a fast path (some 4 divisions and square roots, no
 * hypot, and F from the model's table: tsb_fresnel_table) that carries a
 * bound on its difference from the careful path
 * (tsb_eval_deg's and the bakers' arithmetic, which holds its digits to the
 * horizon); a pair whose bound exceeds 5e-14 relative, or that lies near
 * the horizon, near w_i = -w_o or at the ends of the range, is evaluated
 * the careful way. So the value is the careful one to 1e-13 relative (the
 * tests hold it there on 10^6 random pairs and the hard cases). */
TSB_API tsb_status tsb_eval(const tsb_model *model, tsb_vec3 w_i, tsb_vec3 w_o,
                    double rho[TSB_CHANNELS]);

/* rho (1/sr) for paper angles in degrees: (psi; th, ph). */
TSB_API tsb_status tsb_eval_deg(const tsb_model *model, double psi_deg,
                        double theta_deg, double phi_deg,
                        double rho[TSB_CHANNELS]);

/* Eq. (23): rho(psi; th, ph) / rho(psi; psi, 0). TSB_ERR_RANGE when
 * psi >= 90 deg (the specular reference is not defined there); 0 where the
 * reflected direction is below the horizon; TSB_ERR_DIVERGENT as above, or
 * when the reference itself is 0 (all terms off). */
TSB_API tsb_status tsb_eval_ratio_deg(const tsb_model *model, double psi_deg,
                              double theta_deg, double phi_deg,
                              double ratio[TSB_CHANNELS]);

/* The directional-hemispherical reflectance (albedo) for light from psi
 * (degrees, in [0, 90)): A = int rho cos th d(omega_o) over the outgoing
 * hemisphere, per channel, with error[c] an estimate of its quadrature
 * error (the larger difference between the rules with N, N/2 and N/4
 * samples). The diffuse
 * term contributes pi rho_d exactly; the specular term is integrated over
 * the facet normal with `samples` Gauss-Legendre points per axis (0: the
 * default; else 16 to TSB_ALBEDO_MAX_SAMPLES). Cost: about 1.3 samples^2
 * evaluations. The vector path is used whatever model->path says. */
#define TSB_ALBEDO_DEFAULT_SAMPLES 256
#define TSB_ALBEDO_MAX_SAMPLES 8192
TSB_API tsb_status tsb_albedo_deg(const tsb_model *model, double psi_deg, int samples,
                          double albedo[TSB_CHANNELS],
                          double error[TSB_CHANNELS]);

/* ------------------------------------------------------------------ */
/* Importance sampling, for renderers (Monte Carlo estimators).         */
/* ------------------------------------------------------------------ */

/* (Named tsb_sample_dir because tsb_sample is the MERL bin-position type
 * below.) Draws an outgoing direction for light from w_i (normalized internally;
 * it must point above the horizon, w_i.z > 0) from three numbers u1, u2, u3
 * uniform in [0, 1) (1 is accepted and taken as the largest double below
 * it). Gives the unit direction *w_o, its density *pdf per unit solid angle
 * of w_o (the value tsb_pdf() gives for it to 1e-13 relative: a facet
 * sample's density comes from the facet normal it drew, not from the
 * rounded w_o) and rho, the
 * BRDF at the pair (tsb_eval()'s value to 1e-13 relative: the same fast
 * path, on the quantities the density already formed), so that a renderer
 * weights the sample by rho cos(th) / pdf. The same u give the same sample.
 *
 * The density is a mixture of a facet lobe (the facet normal h drawn from
 * p(alpha) ~ exp(-k^2 alpha^2) alpha on [0, pi/2], k = c per radian,
 * a closed-form inverse; phi_h uniform; w_o the mirror of w_i about h) and
 * the cosine lobe cos(th) / pi for the diffuse term; each lobe only when
 * the material calls for it (no facet lobe where s = 0, no cosine lobe with
 * the diffuse effect off), weighted after an estimate of its albedo at
 * w_i. pdf > 0 wherever rho > 0; never NaN or infinite.
 *
 * The facet lobe can reflect w_i about h to below the horizon: such a
 * sample is returned with TSB_OK, *w_o (w_o.z < 0) and *pdf set and
 * rho = 0 (weight 0: the renderer counts it as absorbed).
 * Errors (w_o = 0, pdf = 0, rho = 0): TSB_ERR_NULL, TSB_ERR_DIRECTION for
 * a zero or non-finite w_i, TSB_ERR_RANGE for w_i at or below the horizon,
 * a u outside [0, 1] or NaN, or a model whose path or fresnel_src
 * tsb_model_init() could not have made (its values it trusts, as
 * tsb_eval() does: see tsb_model).
 * tsb_eval()'s statuses pass through with the sample set: TSB_ERR_OVERFLOW
 * (DBL_MAX in a channel), TSB_ERR_DIVERGENT (masking off and w_o exactly
 * on the horizon; rho = 0). */
TSB_API tsb_status tsb_sample_dir(const tsb_model *model, tsb_vec3 w_i, double u1,
                                  double u2, double u3, tsb_vec3 *w_o, double *pdf,
                              double rho[TSB_CHANNELS]);

/* The density (per unit solid angle of w_o, over the whole sphere) with
 * which tsb_sample_dir() draws w_o for w_i, for multiple importance sampling.
 * It integrates to 1 over the sphere; the part below the horizon is the
 * probability of a weight-0 sample. Errors (pdf = 0): TSB_ERR_NULL,
 * TSB_ERR_DIRECTION (a zero or non-finite vector), TSB_ERR_RANGE (w_i at
 * or below the horizon, or a model as tsb_sample_dir() refuses). */
TSB_API tsb_status tsb_pdf(const tsb_model *model, tsb_vec3 w_i, tsb_vec3 w_o,
                           double *pdf);

/* tsb_sample_dir() for n samples at once, for wavefront renderers: sample
 * j takes w_i[j] and u1, u2, u3 = u[3 j], u[3 j + 1], u[3 j + 2], and gives
 * w_o[j], pdf[j] and rho[3 j + c]. The samples are drawn several at a time
 * with the widest vector instructions the processor has (chosen at run
 * time), by tsb_sample_dir()'s formulas: w_o is tsb_sample_dir()'s for the
 * same u but for its last bits (inline forms of log1p and exp and fused
 * multiply-adds round their own way; the difference grows where the
 * inverse CDF is steep, as u2 -> 1, and stays below 1e-11), and pdf[j] and
 * rho are tsb_pdf()'s and tsb_eval()'s at (w_i[j], w_o[j]) to 1e-13
 * relative. A sample those forms do not hold for (near w_o = -w_i, a w_i
 * not of unit length to 1e-8, a material without the facet lobe or with
 * c = 0, an error) is drawn by tsb_sample_dir() itself, at its speed. Every sample is drawn
 * whatever the others give; the status is the first non-OK status in
 * sample order that tsb_sample_dir() returns for a sample (that sample
 * holds what it gives: zeros for an error), else TSB_OK. n = 0 is TSB_OK;
 * the arrays may then be NULL. The output arrays must not overlap w_i or
 * u. */
TSB_API tsb_status tsb_sample_dir_n(const tsb_model *model, size_t n,
                                    const tsb_vec3 *w_i, const double *u,
                                    tsb_vec3 *w_o, double *pdf, double *rho);

/* ------------------------------------------------------------------ */
/* Batch evaluation.                                                    */
/* ------------------------------------------------------------------ */

/* rho for n pairs: rho[3 j + c] is channel c of pair (w_i[j], w_o[j]), the
 * value tsb_eval() gives for it (to 1e-13 relative; the same horizon rule:
 * 0 below it), computed several pairs at a time with the widest vector
 * instructions the processor has (chosen at run time): tsb_eval()'s fast
 * path, with the pairs it does not hold for evaluated the careful way. The paper path
 * (model->path = TSB_PATH_PAPER) is evaluated pair by pair with
 * tsb_eval(). Every pair is evaluated whatever the others give; the status
 * is the first non-OK status in pair order that tsb_eval() would return
 * for a pair (TSB_ERR_DIRECTION: that pair's rho 0; TSB_ERR_DIVERGENT:
 * rho 0; TSB_ERR_OVERFLOW: DBL_MAX), else TSB_OK. n = 0 is TSB_OK; the
 * arrays may then be NULL. */
TSB_API tsb_status tsb_eval_n(const tsb_model *model, size_t n,
                              const tsb_vec3 *w_i, const tsb_vec3 *w_o,
                              double *rho);

/* tsb_eval_n() for pairs and values held as structure of arrays, as
 * wavefront renderers and array libraries hold them: pair j is w_i =
 * (w_i[0][j], w_i[1][j], w_i[2][j]) and w_o = (w_o[0][j], w_o[1][j],
 * w_o[2][j]), and channel c of its value goes to rho[c][j]. The same
 * values, bit for bit, and the same status as tsb_eval_n() for the same
 * pairs; it runs faster (no interleaving of x, y, z and of the channels:
 * docs/performance.md). NULL for any of the nine arrays is TSB_ERR_NULL
 * (unless n = 0, which is TSB_OK); the rho arrays must not overlap each
 * other or the inputs. A caller's arrays declared double *w[3] need a cast
 * to (const double *const *): C, unlike C++, does not add the inner const
 * itself. */
TSB_API tsb_status tsb_eval_soa(const tsb_model *model, size_t n,
                                const double *const w_i[3],
                                const double *const w_o[3],
                                double *const rho[TSB_CHANNELS]);

/* ------------------------------------------------------------------ */
/* Progress and cancellation (for long bakes).                          */
/* ------------------------------------------------------------------ */

/* Called with the fraction done in [0, 1], from one thread at a time but
 * not always the caller's (it may be an OpenMP worker). Return 0 to go on,
 * nonzero to cancel: the function then stops, removes any file it was
 * writing and returns TSB_ERR_CANCELLED. Where a function takes a pointer
 * to options, NULL means all defaults. */
typedef int (*tsb_progress_fn)(void *user, double fraction);

/* ------------------------------------------------------------------ */
/* MERL .binary tables (formats/merl-binary.md).                        */
/* ------------------------------------------------------------------ */
#define TSB_MERL_THETA_H 90
#define TSB_MERL_THETA_D 90
#define TSB_MERL_PHI_D 180
#define TSB_MERL_CELLS (90 * 90 * 180)           /* per channel: 1,458,000 */
#define TSB_MERL_VALUES (3 * TSB_MERL_CELLS)     /* 4,374,000 doubles      */
#define TSB_MERL_FILE_SIZE (12 + 8 * TSB_MERL_VALUES) /* 34,992,012 bytes  */
#define TSB_MERL_SCALE_R (1.0 / 1500.0)
#define TSB_MERL_SCALE_G (1.15 / 1500.0)
#define TSB_MERL_SCALE_B (1.66 / 1500.0)

/* Where in a bin the BRDF is sampled. */
typedef enum tsb_sample {
    TSB_SAMPLE_CENTRE = 0, /* bin centre in index space (default)          */
    TSB_SAMPLE_EDGE = 1    /* exact lower edge (some bins then read back
                              through the reader's floor as the bin below) */
} tsb_sample;

/* What a bin that straddles the horizon holds (some of its points are
 * above the horizon, some below). Bins wholly above or below are the same
 * under both rules. */
typedef enum tsb_horizon {
    TSB_HORIZON_ABOVE = 0,  /* the mean over the part of the bin above the
                               horizon, from a finer sampling of that part
                               (default): a reader is asked only about
                               pairs above it, and gets the BRDF there    */
    TSB_HORIZON_POINTS = 1  /* the bin's sample points as for every bin,
                               those below counting as 0 (the rule of
                               tsbrdf 0.1): a pair just above the horizon
                               may read 0, and supersampling pulls the
                               mean down by up to 7/8                     */
} tsb_horizon;

/* Options of a bake. All zero means the defaults. */
typedef struct tsb_bake_options {
    tsb_sample sample;       /* TSB_SAMPLE_CENTRE by default                */
    int supersample;         /* N: average N^3 stratified points per bin;
                                0 or 1 = one point; at most 16             */
    int threads;             /* 0: OpenMP's default; else at most 1024     */
    tsb_progress_fn progress;/* may be NULL                                */
    void *progress_user;
    tsb_horizon horizon;     /* TSB_HORIZON_ABOVE by default               */
} tsb_bake_options;
#define TSB_MAX_SUPERSAMPLE 16
#define TSB_MAX_THREADS 1024

/* The directions of bin (i, j, k) = (theta_h, theta_d, phi_d) sampled at
 * sub-bin point (a, b, c) of an N x N x N stratification (N = 1, a = b = c
 * = 0 for the plain sample), by the inverse of the MERL mapping:
 * w_in = R_y(theta_h) d, d = (sin td cos pd, sin td sin pd, cos td),
 * w_out = 2 (h . w_in) h - w_in. TSB_ERR_RANGE for an index out of range. */
TSB_API tsb_status tsb_merl_sample_dirs(int i, int j, int k, tsb_sample sample,
                                int n, int a, int b, int c, tsb_vec3 *w_in,
                                tsb_vec3 *w_out);

/* Bakes the model into table[TSB_MERL_VALUES] (planar R, G, B, index
 * phi_d + 180 (theta_d + 90 theta_h), stored value = rho / scale of the
 * channel, 0 below the horizon). Parallel over theta_h with OpenMP. */
TSB_API tsb_status tsb_merl_bake(const tsb_model *model, const tsb_bake_options *opt,
                         double *table);

/* Writes a table as a MERL file: a temporary file beside path, renamed over
 * path at the end. On failure or cancellation nothing is left and an
 * existing file at path is unchanged. */
TSB_API tsb_status tsb_merl_write(const char *path, const double *table,
                          tsb_progress_fn progress, void *progress_user,
                          tsb_diag *diag);

/* Bake and write in one call, with the same guarantees. */
TSB_API tsb_status tsb_merl_bake_file(const tsb_model *model,
                              const tsb_bake_options *opt, const char *path,
                              tsb_diag *diag);

/* Reads a MERL file into a newly allocated table of TSB_MERL_VALUES
 * doubles (free it with tsb_free). TSB_ERR_IO if it cannot be read or is
 * not a regular file (a directory, a FIFO, a device: refused without
 * waiting on it), TSB_ERR_FORMAT if the header is not 90 90 180 (little-endian int32) or
 * the size is not exactly TSB_MERL_FILE_SIZE. */
TSB_API tsb_status tsb_merl_read(const char *path, double **table, tsb_diag *diag);

/* The bin of a (theta_half, theta_diff, phi_diff) triple (radians), exactly
 * as MERL's reader (BRDFRead.cpp) computes it, floor and clamp included. */
TSB_API void tsb_merl_bins(double theta_half, double theta_diff, double phi_diff,
                   int *i, int *j, int *k);

/* MERL's std_coords_to_half_diff_coords, radians, operation for operation. */
TSB_API void tsb_merl_half_diff(double theta_in, double phi_in, double theta_out,
                        double phi_out, double *theta_half, double *phi_half,
                        double *theta_diff, double *phi_diff);

/* MERL's lookup_brdf_val: the nearest-bin value per channel (stored value
 * times the scale), for standard coordinates in radians. Like MERL's code
 * it knows no horizon: a direction below it still maps to some bin (the
 * CLI's lookup prints 0 there, as the model does). */
TSB_API void tsb_merl_lookup(const double *table, double theta_in, double phi_in,
                     double theta_out, double phi_out, double rgb[3]);

/* ------------------------------------------------------------------ */
/* RGL .bsdf files (formats/rgl-bsdf.md): Mitsuba 3 `measured`.        */
/* ------------------------------------------------------------------ */
#define TSB_RGL_DEFAULT_THETA 64   /* theta_i nodes                       */
#define TSB_RGL_DEFAULT_GRID 160   /* N: the N x N half-vector grid       */
#define TSB_RGL_MAX_THETA 256
#define TSB_RGL_MAX_GRID 1024

/* Options of an RGL bake. All zero means the defaults. */
typedef struct tsb_rgl_options {
    int theta_count;         /* T theta_i nodes; 0: 64; else 2 to 256      */
    int grid;                /* N; 0: 160; else 2 to 1024                  */
    int threads;             /* 0: OpenMP's default; else at most 1024     */
    tsb_progress_fn progress;/* may be NULL                                */
    void *progress_user;
} tsb_rgl_options;

/* Bakes the model into an RGL .bsdf file (the "tensor_file" container of
 * Dupuy and Jakob's RGL material database, RGB, isotropic) that Mitsuba 3's
 * `measured` material loads in its RGB variants (pbrt-v4's `measured`
 * reads only spectral files: not these). The table is written with the
 * identity warp: rgb holds f cos(theta) of the light direction times
 * 4 sigma / ndf at the nodes of the reader's half-vector grid, for T
 * theta_i nodes (0 to 89.9 deg, denser toward grazing), 0 below the
 * horizon; luminance is the sampling density. About 16 (T N^2 + 4096)
 * bytes (26 MB by default). Parallel over theta_i with OpenMP, the file
 * the same byte for byte for any thread count; written to a temporary
 * beside path and renamed at the end: on failure or cancel nothing is left
 * and an existing file is unchanged. TSB_ERR_RANGE for an option out of
 * range or a model tsb_model_init() did not make; TSB_ERR_IO,
 * TSB_ERR_NOMEM, TSB_ERR_CANCELLED, each with its detail in diag. */
TSB_API tsb_status tsb_rgl_bake_file(const tsb_model *model,
                             const tsb_rgl_options *opt, const char *path,
                             tsb_diag *diag);

/* ------------------------------------------------------------------ */
/* EXR lobe images and image slices (formats/exr-lobes.md).            */
/* ------------------------------------------------------------------ */

/* Lobes: one part per incidence angle psi, named "psi_<%g of psi>", each
 * N x N pixels over the half-vector disk. Pixel (x, y), x to the right and
 * y down from the top-left corner, has its centre at
 *     (u, v) = (2 (x + 0.5) / N - 1, 1 - 2 (y + 0.5) / N);
 * where u^2 + v^2 < 1 the half vector is h = (u, v, sqrt(1 - u^2 - v^2)),
 * w_i = (-sin psi, 0, cos psi) and w_o = 2 (w_i . h) h - w_i. Channels R, G,
 * B hold rho (1/sr, no cosine factor); A is 1 where the pixel is inside the
 * disk and w_o is above the horizon, else 0 with R = G = B = 0.
 *
 * Slices (Burley's image slice, as Disney BRDF Explorer shows it): one part
 * per phi_d, named "phid_<%g>", W x H pixels, theta_h along x and theta_d
 * along y (growing downward), at pixel centres, both from 0 to 90 degrees:
 *     theta_h = (x + 0.5) / W * 90 deg   (or ((x + 0.5) / W)^2 * 90 deg
 *                                         with the MERL spacing),
 *     theta_d = (y + 0.5) / H * 90 deg,
 * directions from the inverse of the MERL mapping (tsb_merl_sample_dirs).
 * Same channels as the lobes. */
typedef enum tsb_exr_pixel {
    TSB_EXR_FLOAT = 0, /* 32-bit float channels (default)                 */
    TSB_EXR_HALF = 1   /* 16-bit half channels                            */
} tsb_exr_pixel;

/* Lossless compressions only. Values are the OpenEXR ones. */
typedef enum tsb_exr_compression {
    TSB_EXR_NONE = 0,
    TSB_EXR_RLE = 1,
    TSB_EXR_ZIPS = 2,
    TSB_EXR_ZIP = 3,
    TSB_EXR_PIZ = 4
} tsb_exr_compression;

#define TSB_EXR_MAX_SIZE 16384  /* largest N, W or H                      */
#define TSB_EXR_MAX_PARTS 1024  /* most psi or phi_d values in one file   */
#define TSB_EXR_DEFAULT_SIZE 256

/* Options of an EXR bake. All zero means the defaults. */
typedef struct tsb_exr_options {
    int width;               /* N (lobes) or W (slices); 0: 256             */
    int height;              /* slices only: H; 0: equal to W; lobes: 0    */
    tsb_exr_pixel pixel;     /* FLOAT by default                           */
    tsb_exr_compression compression; /* NONE by default                    */
    int square_theta_h;      /* slices: theta_h = ((x + 0.5)/W)^2 * 90 deg  */
    int threads;             /* 0: OpenMP's default; at most 1024          */
    tsb_progress_fn progress;/* may be NULL                                */
    void *progress_user;
} tsb_exr_options;

/* One lobe pixel: rgba[0..2] = rho (1/sr), rgba[3] = A (0 or 1), exactly
 * the doubles the writer rounds into the file (the same code). A is 0 also
 * where rho has no finite value (masking off, cos th exactly 0).
 * TSB_ERR_RANGE (rgba all 0) for psi outside [0, 90), size outside 1 ..
 * TSB_EXR_MAX_SIZE, (x, y) outside the image, or a model that
 * tsb_model_init() did not make. */
TSB_API tsb_status tsb_lobe_pixel(const tsb_model *model, double psi_deg, int size,
                          int x, int y, double rgba[4]);

/* One slice pixel, same channels; width and height 1 .. TSB_EXR_MAX_SIZE
 * each, phi_d in [0, 180], square_theta_h nonzero for the MERL spacing. */
TSB_API tsb_status tsb_slice_pixel(const tsb_model *model, double phi_d_deg,
                           int width, int height, int square_theta_h, int x,
                           int y, double rgba[4]);

/* Writes the lobes of psi[0..count-1] (degrees, each in [0, 90), no two
 * equal) as a multi-part EXR file: parallel across psi with OpenMP, chunks
 * compressed in parallel and written in order, so the file is
 * byte-identical for every thread count. Written to a temporary file beside
 * path and renamed at the end; on failure or cancel nothing is left and an
 * existing file is unchanged. Header attributes record the model, every
 * parameter with its unit, the effects, the parameterization, psi and the
 * tool's version (formats/exr-lobes.md). FLOAT stores each value rounded
 * to the nearest float, HALF rounded once to the nearest half; a value
 * beyond the type's range holds its largest finite value (65504 for half),
 * never inf. Memory is a few chunks per thread, whatever count.
 * Errors, each with its detail in diag: TSB_ERR_RANGE before anything is
 * created (an angle out of range or given twice, two angles whose part
 * names print alike with %g, count outside 1 .. TSB_EXR_MAX_PARTS, an
 * option out of range: lobes need height = 0 and square_theta_h = 0),
 * TSB_ERR_IO (the file), TSB_ERR_EXR (OpenEXR), TSB_ERR_NOMEM,
 * TSB_ERR_CANCELLED. */
TSB_API tsb_status tsb_lobes_write(const tsb_model *model, const double *psi_deg,
                           int count, const tsb_exr_options *opt,
                           const char *path, tsb_diag *diag);

/* The same for image slices at phi_d[0..count-1] (degrees, each in
 * [0, 180], no two equal). */
TSB_API tsb_status tsb_slices_write(const tsb_model *model, const double *phi_d_deg,
                            int count, const tsb_exr_options *opt,
                            const char *path, tsb_diag *diag);

/* Frees memory returned by the library (NULL is fine). */
TSB_API void tsb_free(void *p);

#ifdef __cplusplus
}
#endif

#endif /* TSBRDF_H */
