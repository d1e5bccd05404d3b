/* cmd_plot.c - "tsbrdf plot": the paper's figures as SVG line plots, one
 * curve per incidence angle psi (and azimuth phi), drawn by svg.c with
 * every plotted value kept exactly in the file. Each point is one library
 * call: tsb_eval_ratio_deg (eq. 23; Figs. 8, 9, 11), tsb_g_over_cos_deg
 * (Figs. 7, 10) or tsb_eval_deg (eq. 12). */
#include "cli.h"

#include "driver.h"
#include "numbers.h"
#include "svg.h"

#include <tsbrdf.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* In the order of the names of --figure. */
typedef enum figure { FIG_RATIO = 0, FIG_G_OVER_COS, FIG_RHO } figure;

#define MAX_CURVES 20   /* what the legend has room for beside the plot  */
#define STEPS_90 180    /* theta every 90 / 180 = 0.5 degree             */
#define STEP_DEG (90.0 / STEPS_90)
#define MAX_SAMPLES (2 * STEPS_90 + 1) /* from -90 to 90                 */
#define MARK_EVERY 30   /* a marker every 15 degrees, on the ticks       */
#define TICK_DEG 15.0   /* theta ticks                                   */

#define TSB_STR_(x) #x
#define TSB_XSTR(x) TSB_STR_(x)

/* UTF-8 for the labels, as the paper writes them. */
#define U_PSI "\xcf\x88"
#define U_THETA "\xce\xb8"
#define U_PHI "\xcf\x86"
#define U_RHO "\xcf\x81"
#define U_DEG "\xc2\xb0"

/* What the command was asked for. */
typedef struct plot_job {
    cli_base base;
    figure fig;
    int fig_index;  /* --figure: an index of figures[], -1: not given */
    int path;       /* --path: an index of paths[]                    */
    double ymax;    /* --ymax, 0: from the data                       */
    tsb_model model;
    int channel;
    double psi[MAX_CURVES], phi[MAX_CURVES];
    int npsi, nphi; /* npsi = 0: not given; nphi = 0: the plane of
                       incidence */
} plot_job;

static const char *const figures[] = {"ratio", "g-over-cos", "rho", NULL};
static const char *const channels[] = {"R", "G", "B", NULL};
static const char *const paths[] = {"paper", "vector", NULL};

/* A list of angles; check_angles() checks them once all are read. */
#define PLOT_ANGLES(name_, field_, help_)                                    \
    {.name = name_, .type = CLI_REALS, .arg = "LIST", .lo = CLI_NONNEG,      \
     .max = MAX_CURVES, .field = offsetof(plot_job, field_),                 \
     .count = offsetof(plot_job, n##field_), .help = help_}

static const cli_opt plot_options[] = {
    CLI_OPT_OUTPUT("FILE.svg",
                   "write the plot to FILE.svg (required); it is\n"
                   "replaced only once the whole file is written"),
    {.name = "--figure", .type = CLI_ENUM, .arg = "NAME", .names = figures,
     .field = offsetof(plot_job, fig_index),
     .help = "what is plotted (required): 'ratio', eq. 23\n"
             "(Figs. 8, 9, 11); 'g-over-cos', G / cos theta\n"
             "(Figs. 7, 10); 'rho', the BRDF of eq. 12 in 1/sr"},
    PLOT_ANGLES("--psi", psi,
                "incidence angles in degrees, each in [0, 90), no\n"
                "two alike as %g prints them, one curve each\n"
                "(default 10,45,60,75, the set of Figs. 2 and 8;\n"
                "with --phi 30,60,75, that of Figs. 10 and 11)"),
    PLOT_ANGLES("--phi", phi,
                "azimuths in degrees, each in [0, 180], no two\n"
                "alike as %g prints them: theta from 0 to 90 at\n"
                "each, one curve per psi and phi (Figs. 10, 11);\n"
                "default: the plane of incidence, theta from -90\n"
                "to 90"),
    {.name = "--channel", .type = CLI_ENUM, .arg = "R|G|B", .names = channels,
     .field = offsetof(plot_job, channel),
     .help = "the colour channel of ratio and rho (default R)"},
    {.name = "--path", .type = CLI_ENUM, .arg = "paper|vector", .names = paths,
     .field = offsetof(plot_job, path),
     .help = "how G / (cos psi cos theta) is computed: 'paper',\n"
             "eq. 14 with Table I and eqs. 21, as the paper drew\n"
             "its figures (default), or 'vector', the closed form"},
    {.name = "--ymax", .type = CLI_REAL, .arg = "Y", .lo = CLI_POSITIVE,
     .field = offsetof(plot_job, ymax),
     .help = "the top of the y axis, Y >= 1e-300 (the narrowest\n"
             "axis drawn); curves are clipped there (default:\n"
             "from the data)"},
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] -o FILE.svg --figure ratio|g-over-cos|rho\n"
    "                   [--psi LIST] [--phi LIST] [--channel R|G|B]\n"
    "                   [--path paper|vector] [--ymax Y]",
    "Draws one of the paper's figures for the material as an SVG line plot:\n"
    "one curve per incidence angle PSI, theta sampled every 0.5 degree.\n"
    "Without --phi the curves lie in the plane of incidence, as Figs. 2, 7,\n"
    "8 and 9 draw them: theta from -90 to 90 degrees, negative values on\n"
    "the phi = 180 side and positive ones on the phi = 0 (specular) side.\n"
    "With --phi, theta runs from 0 to 90 at each azimuth, one curve per\n"
    "(psi, phi), as in Figs. 10 and 11 (the paper draws one panel per psi:\n"
    "give one psi for that).\n\n"
    "  ratio       eq. 23, rho(psi; theta, phi) / rho(psi; psi, 0), with\n"
    "              the paper's dashed line at 1 (an ideal diffuse surface);\n"
    "              '--material paper-fig8 --figure ratio' is Fig. 8,\n"
    "              paper-al and paper-mgo are Figs. 9(a) and 9(b)\n"
    "  g-over-cos  G / cos theta (Figs. 7 and 10): geometry alone, the same\n"
    "              for every material (material options are checked, then\n"
    "              not used)\n"
    "  rho         rho of eq. 12 in 1/sr, without a cosine factor\n\n"
    "Both axes carry ticks and labels, the y axis from 0; a legend names\n"
    "each curve (psi = 10 deg, or psi = 60 deg, phi = 45 deg) and notes\n"
    "below it give the parameters. The file is UTF-8 XML and self-contained\n"
    "(no scripts, no external references). Each curve is one <polyline>\n"
    "whose <title> is its legend text and whose <desc> lists every sample\n"
    "as 'theta,value' with 17 significant digits (theta signed in the plane\n"
    "of incidence). A sample with no finite value (masking off, theta =\n"
    "+-90) is 'nan' there and not drawn. The file is written to a temporary\n"
    "beside FILE.svg and renamed over it at the end: on failure nothing is\n"
    "left and a FILE.svg that existed is unchanged. Nothing is printed on\n"
    "success.",
    "  0  FILE.svg holds the plot\n"
    "  1  the file could not be written (its directory missing or not\n"
    "     writable, FILE.svg a directory, disk full, ...), or a curve has no\n"
    "     finite value at all (ratio with the reference rho(psi; psi, 0) = 0)\n"
    "  2  a usage error: an unknown or bad option or value, -o or --figure\n"
    "     missing, an angle out of range or given twice, more than "
    TSB_XSTR(MAX_CURVES) " curves,\n     --ymax below 1e-300",
    CLI_VERBOSE_MATERIAL("plot")};

/* The value plotted at (psi; theta, phi). */
static tsb_status value_at(const plot_job *j, double psi, double theta,
                           double phi, double *v)
{
    double rgb[TSB_CHANNELS];
    tsb_status st;

    switch (j->fig) {
    case FIG_G_OVER_COS:
        return tsb_g_over_cos_deg(j->model.path, psi, theta, phi, v);
    case FIG_RATIO:
        st = tsb_eval_ratio_deg(&j->model, psi, theta, phi, rgb);
        break;
    default:
        st = tsb_eval_deg(&j->model, psi, theta, phi, rgb);
        break;
    }
    *v = rgb[j->channel];
    return st;
}

/* One curve: theta from -90 to 90 in the plane of incidence (phi < 0),
 * else from 0 to 90 at azimuth phi. A sample with no finite value is NaN
 * (svg.c leaves it out); *finite counts the others. */
static int sample_curve(const plot_job *j, double psi, double phi,
                        double *x, double *y, size_t *n, size_t *finite)
{
    const double first = phi < 0.0 ? -90.0 : 0.0;
    const size_t count = phi < 0.0 ? MAX_SAMPLES : STEPS_90 + 1;
    size_t i;

    *n = count;
    *finite = 0;
    for (i = 0; i < count; i++) {
        /* i * STEP_DEG is exact, so theta hits 0 and +-90 exactly. */
        double theta = first + (double)i * STEP_DEG, v;
        tsb_status st =
            phi < 0.0 ? value_at(j, psi, fabs(theta), theta < 0.0 ? 180.0 : 0.0, &v)
                      : value_at(j, psi, theta, phi, &v);
        if (st == TSB_ERR_DIVERGENT) {
            v = NAN;
        } else if (st != TSB_OK) {
            char what[64];
            snprintf(what, sizeof what, "psi = %g, theta = %g", psi, theta);
            return cli_status(j->base.cmd, what, st, NULL);
        } else {
            (*finite)++;
        }
        x[i] = theta;
        y[i] = v;
    }
    return CLI_OK;
}

/* Checks an angle list: each in [0, hi) (closed: [0, hi]), no two alike
 * as the legend prints them (%g), so that no two curves share a name. */
static int check_angles(const char *cmd, const char *what, const double *v,
                        int n, double hi, int closed)
{
    int i, k;

    for (i = 0; i < n; i++) {
        char a[32], b[32];
        if (!(closed ? v[i] <= hi : v[i] < hi))
            return cli_usage(cmd, "%s: %g is out of range (must be in [0, %g%c)",
                             what, v[i], hi, closed ? ']' : ')');
        snprintf(a, sizeof a, "%g", v[i]);
        for (k = 0; k < i; k++) {
            snprintf(b, sizeof b, "%g", v[k]);
            if (strcmp(a, b) == 0)
                return cli_usage(cmd, "%s: %s is given twice", what, a);
        }
    }
    return CLI_OK;
}

static int add_note(svg_plot *p, int *bad, const char *fmt, ...)
    CLI_PRINTF(3, 4);

/* A note under the legend, formatted; *bad is set when memory is short. */
static int add_note(svg_plot *p, int *bad, const char *fmt, ...)
{
    char text[160];
    va_list ap;

    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    if (svg_plot_add_note(p, text) != 0)
        *bad = 1;
    return *bad;
}

/* Whether the three channels of the material are the same. */
static int channels_alike(const tsb_material *m)
{
    int c;
    for (c = 1; c < TSB_CHANNELS; c++)
        if (m->n[c] != m->n[0] || m->k[c] != m->k[0] ||
            m->rho_d[c] != m->rho_d[0] || m->s[c] != m->s[0])
            return 0;
    return 1;
}

/* The notes: what the curves were computed from, as the paper's captions
 * give it (F = 1, c = 0.05, g = 2/3). */
static int add_notes(svg_plot *p, const plot_job *j,
                     const cli_material_args *mat)
{
    static const char *const names[TSB_CHANNELS] = {"R", "G", "B"};
    const tsb_material *m = &j->model.mat;
    const int c = j->channel;
    int bad = 0, changed = cli_material_changed(mat);

    if (j->fig == FIG_G_OVER_COS) {
        add_note(p, &bad, "geometry alone: the same for");
        add_note(p, &bad, "every material");
    } else {
        char effects[64];
        tsb_effects_format(m->effects, effects, sizeof effects);
        add_note(p, &bad, "material %s%s",
                 mat->preset ? mat->preset : TSB_DEFAULT_PRESET,
                 changed ? " (changed)" : "");
        if (channels_alike(m))
            add_note(p, &bad, "channels R = G = B");
        else
            add_note(p, &bad, "channel %s", names[c]);
        add_note(p, &bad, "c = %g per degree", m->c);
        if (m->rho_d[c] > 0.0)
            add_note(p, &bad, "g = s / " U_RHO "d = %.4g", m->s[c] / m->rho_d[c]);
        add_note(p, &bad, U_RHO "d = %.4g/sr, s = %.4g/sr", m->rho_d[c], m->s[c]);
        if ((m->effects & TSB_EFFECT_FRESNEL) && m->k[c] == 0.0)
            add_note(p, &bad, "F for the index n = %.4g", m->n[c]);
        else if (m->effects & TSB_EFFECT_FRESNEL)
            add_note(p, &bad, "F for n - ik = %.4g - %.4gi", m->n[c], m->k[c]);
        else
            add_note(p, &bad, "F = 1 (fresnel off)");
        add_note(p, &bad, "effects: %s", effects);
    }
    add_note(p, &bad, "G: %s", j->model.path == TSB_PATH_PAPER
                                   ? "eq. 14, Table I, eqs. 21"
                                   : "the closed vector form");
    add_note(p, &bad, U_THETA " every %g" U_DEG, STEP_DEG);
    return bad;
}

/* The plot of every curve, with its axes, legend and notes; NULL after a
 * message when a value or memory failed (*rc tells the exit status). */
static svg_plot *make_plot(const plot_job *j, const cli_material_args *mat,
                           double ymax, int *rc)
{
    static const char *const titles[3][2] = {
        {"Eq. 23 in the plane of incidence (Figs. 8, 9)",
         "Eq. 23 out of the plane of incidence (Fig. 11)"},
        {"G / cos " U_THETA " in the plane of incidence (Fig. 7)",
         "G / cos " U_THETA " out of the plane of incidence (Fig. 10)"},
        {U_RHO " (eq. 12) in the plane of incidence",
         U_RHO " (eq. 12) out of the plane of incidence"}};
    static const char *const y_labels[3] = {
        U_RHO "(" U_PSI "; " U_THETA ", " U_PHI ") / " U_RHO "(" U_PSI "; " U_PSI ", 0)",
        "G / cos " U_THETA,
        U_RHO "(" U_PSI "; " U_THETA ", " U_PHI "), 1/sr"};
    const int in_plane = j->nphi == 0;
    const int nphi = in_plane ? 1 : j->nphi;
    double x[MAX_SAMPLES], y[MAX_SAMPLES];
    svg_plot *p;
    int a, b, bad;

    p = svg_plot_begin(titles[j->fig][!in_plane],
                       in_plane ? U_THETA ", degrees (negative: " U_PHI " = 180" U_DEG
                                  ", positive: " U_PHI " = 0" U_DEG ")"
                                : U_THETA ", degrees",
                       SVG_LINEAR, y_labels[j->fig], SVG_LINEAR);
    if (!p) {
        *rc = cli_status(j->base.cmd, "SVG", TSB_ERR_NOMEM, NULL);
        return NULL;
    }
    bad = svg_plot_set_range(p, SVG_X, in_plane ? -90.0 : 0.0, 90.0) != 0 ||
          svg_plot_set_step(p, SVG_X, TICK_DEG) != 0 ||
          (ymax > 0.0 ? svg_plot_set_range(p, SVG_Y, 0.0, ymax)
                      : svg_plot_include(p, SVG_Y, 0.0)) != 0;
    svg_plot_set_markers(p, MARK_EVERY);
    svg_plot_set_exact(p, 1);
    for (a = 0; a < j->npsi && !bad; a++) {
        for (b = 0; b < nphi && !bad; b++) {
            double phi = in_plane ? -1.0 : j->phi[b];
            char name[96];
            size_t n, finite;
            *rc = sample_curve(j, j->psi[a], phi, x, y, &n, &finite);
            if (*rc != CLI_OK) {
                svg_plot_free(p);
                return NULL;
            }
            if (finite == 0) {
                /* Only eq. 23 whose reference is 0 (no specular level and
                 * no diffuse term): no sample has a value, nothing to draw. */
                cli_error(j->base.cmd,
                          "psi = %g: eq. 23 has no value at any theta: the "
                          "reference rho(psi; psi, 0) is 0",
                          j->psi[a]);
                svg_plot_free(p);
                *rc = CLI_FAIL;
                return NULL;
            }
            if (in_plane)
                snprintf(name, sizeof name, U_PSI " = %g" U_DEG, j->psi[a]);
            else
                snprintf(name, sizeof name, U_PSI " = %g" U_DEG ", " U_PHI " = %g" U_DEG,
                         j->psi[a], phi);
            bad = svg_plot_add_series(p, name, n, x, y, NULL) != 0;
        }
    }
    if (!bad && j->fig == FIG_RATIO)
        bad = svg_plot_add_hline(p, 1.0, "1: ideal diffuse") != 0;
    if (!bad)
        bad = add_notes(p, j, mat);
    if (bad) {
        svg_plot_free(p);
        *rc = cli_status(j->base.cmd, "SVG", TSB_ERR_NOMEM, NULL);
        return NULL;
    }
    *rc = CLI_OK;
    return p;
}

static void init(cli_base *b)
{
    ((plot_job *)b)->fig_index = -1;
}

static int run(cli_base *b)
{
    static const double fig8[] = {10.0, 45.0, 60.0, 75.0};
    static const double fig11[] = {30.0, 60.0, 75.0};
    const char *cmd = b->cmd;
    plot_job *job = (plot_job *)b;
    svg_plot *plot;
    char why[600];
    int rc;

    if ((rc = cli_output_check(cmd, b->output, ".svg")) != CLI_OK)
        return rc;
    if (job->fig_index < 0)
        return cli_usage(cmd, "no figure (give --figure ratio, g-over-cos or rho)");
    job->fig = (figure)job->fig_index;
    if (job->npsi == 0) {
        const double *d = job->nphi ? fig11 : fig8;
        job->npsi = job->nphi ? 3 : 4;
        memcpy(job->psi, d, sizeof *d * (size_t)job->npsi);
    }
    if ((rc = check_angles(cmd, "--psi", job->psi, job->npsi, 90.0, 0)) != CLI_OK ||
        (rc = check_angles(cmd, "--phi", job->phi, job->nphi, 180.0, 1)) != CLI_OK)
        return rc;
    if (job->npsi * (job->nphi ? job->nphi : 1) > MAX_CURVES)
        return cli_usage(cmd, "%d psi times %d phi is more than %d curves",
                         job->npsi, job->nphi, MAX_CURVES);
    /* A narrower axis would need ticks finer than a normal double (or
     * its labels hundreds of digits): refused before any work. */
    if (job->ymax > 0.0 && !(job->ymax >= SVG_MIN_SPAN))
        return cli_usage(cmd, "--ymax: %g is below 1e-300, the narrowest y "
                         "axis the plot draws", job->ymax);
    rc = cli_model(b, job->path == 0 ? TSB_PATH_PAPER : TSB_PATH_VECTOR,
                   &job->model);
    if (rc != CLI_OK)
        return rc;

    plot = make_plot(job, &b->mat, job->ymax, &rc);
    if (!plot)
        return rc;
    rc = svg_plot_save(plot, b->output, why, sizeof why);
    svg_plot_free(plot);
    if (rc != 0) {
        cli_error(cmd, "%s", why);
        return CLI_FAIL;
    }
    return CLI_OK;
}

const cli_command cli_plot_command = {
    .name = "plot", .summary = "draw the paper's figures as SVG",
    .help = &help, .options = {plot_options}, .material = 1,
    .size = sizeof(plot_job), .init = init, .run = run};
