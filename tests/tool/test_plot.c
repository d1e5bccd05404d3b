/* test_plot.c - "tsbrdf plot" from the outside: every figure is well-formed
 * XML with one root <svg> in the SVG namespace, one <polyline> per curve
 * whose <title> is its legend text, axis labels, x ticks every 15 degrees,
 * the dashed line at 1 for eq. 23; the <desc> of each curve holds exactly
 * the library's values at exactly the documented thetas, and the drawn
 * points are those values mapped through the axes. Fig. 8 looks as the
 * paper describes it; the out-of-plane curves at phi = 0 and 180 are the
 * two halves of the plane of incidence; bad input is refused with the
 * documented status and leaves no file. */
#include "cli_run.h"
#include "tsb_files.h"

#include "tsbrdf.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>

/* The labels' UTF-8, as cmd_plot.c writes them. */
#define U_PSI "\xcf\x88"
#define U_THETA "\xce\xb8"
#define U_PHI "\xcf\x86"
#define U_RHO "\xcf\x81"
#define U_DEG "\xc2\xb0"

/* Drawn coordinates are printed with 2 decimals, tick positions too. */
#define PX_TOL 0.011

static char dir[512];

/* ------------------------------------------------------------------ */
/* A small XML reader for the files the program writes.                */
/* ------------------------------------------------------------------ */

#define MAX_CURVES 32
#define MAX_TICKS 64
#define MAX_LINES 16

typedef struct curve {
    char title[128];
    size_t n;              /* samples in <desc>          */
    double *theta, *value;
    size_t np;             /* points of the polyline     */
    double *px, *py;
} curve;

typedef struct tick {
    double pixel, value;
} tick;

typedef struct svg_doc {
    char *raw;
    curve c[MAX_CURVES];
    int ncurves;
    char texts[16384];     /* contents of every <text>, one a line */
    double fx, fy, fw, fh; /* the frame of the plot area           */
    int frame;
    tick xt[MAX_TICKS], yt[MAX_TICKS]; /* tick marks, in order       */
    int nxt, nyt, nxl, nyl;            /* marks and labels seen      */
    double xl[MAX_TICKS], yl[MAX_TICKS]; /* tick label values        */
    double dashed_y[MAX_LINES];          /* dashed lines across the frame */
    int ndashed;
} svg_doc;

/* The value of attribute name in the tag [p, end), or NULL; out holds it. */
static const char *attr(const char *p, const char *end, const char *name,
                        char *out, size_t len)
{
    size_t n = strlen(name);
    while ((p = strstr(p, name)) != NULL && p < end) {
        if (isspace((unsigned char)p[-1]) && p[n] == '=' && p[n + 1] == '"') {
            const char *v = p + n + 2, *q = strchr(v, '"');
            size_t k;
            assert_non_null(q);
            assert_true(q < end);
            k = (size_t)(q - v) < len - 1 ? (size_t)(q - v) : len - 1;
            memcpy(out, v, k);
            out[k] = '\0';
            return out;
        }
        p += n;
    }
    return NULL;
}

static double attr_num(const char *p, const char *end, const char *name)
{
    char v[64], *e;
    double d;
    assert_non_null(attr(p, end, name, v, sizeof v));
    d = strtod(v, &e);
    assert_true(*e == '\0' && e != v);
    return d;
}

/* Every attribute of a tag is name="value" with no '<' in the value. */
static void check_attributes(const char *p, const char *end)
{
    while (p < end) {
        while (p < end && isspace((unsigned char)*p))
            p++;
        if (p >= end || *p == '/' || *p == '?')
            break;
        while (p < end && (isalnum((unsigned char)*p) || *p == '-' ||
                           *p == ':'))
            p++;
        assert_true(p < end && *p == '=');
        assert_true(p[1] == '"');
        p = strchr(p + 2, '"');
        assert_non_null(p);
        assert_true(p < end);
        p++;
    }
}

static double *parse_points(const char *text, size_t *n, double **ys)
{
    double *xs = NULL;
    const char *p = text;
    size_t cap = 0;

    *n = 0;
    *ys = NULL;
    for (;;) {
        char *e;
        double x, y;
        while (*p == ' ')
            p++;
        if (!*p)
            break;
        x = strtod(p, &e);
        assert_true(e != p && *e == ',');
        y = strtod(e + 1, &e);
        assert_true(*e == ' ' || *e == '\0');
        if (*n == cap) {
            cap = cap ? 2 * cap : 64;
            xs = realloc(xs, cap * sizeof *xs);
            *ys = realloc(*ys, cap * sizeof **ys);
            assert_non_null(xs);
            assert_non_null(*ys);
        }
        xs[*n] = x;
        (*ys)[(*n)++] = y;
        p = e;
    }
    return xs;
}

/* Reads and checks path: XML declaration, then elements that nest and
 * close, one root <svg> in the SVG namespace, only the five predefined
 * entities, no text outside the root. Fills d. */
static void read_svg(const char *path, svg_doc *d)
{
    char stack[64][32], text[65536], points[65536];
    int depth = 0, roots = 0, intext = 0;
    size_t tl = 0, xl = 0, n;
    const char *p;
    curve *cur = NULL;

    memset(d, 0, sizeof *d);
    d->raw = read_whole(path, &n);
    assert_true(n > 0);
    p = d->raw;
    assert_true(strncmp(p, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>", 38) == 0);
    p += 38;
    text[0] = '\0';
    while (*p) {
        if (*p == '<') {
            const char *end = strchr(p, '>'), *q;
            char name[32], v[64];
            size_t k = 0;
            int closing = p[1] == '/', empty;
            assert_non_null(end);
            q = p + 1 + closing;
            while (q < end && (isalnum((unsigned char)*q) || *q == '-' ||
                               *q == ':') && k < sizeof name - 1)
                name[k++] = *q++;
            name[k] = '\0';
            assert_true(k > 0);
            if (closing) {
                assert_true(depth > 0);
                assert_string_equal(stack[depth - 1], name);
                depth--;
                text[tl] = '\0';
                if (strcmp(name, "text") == 0) {
                    assert_true(xl + tl + 2 < sizeof d->texts);
                    memcpy(d->texts + xl, text, tl);
                    xl += tl;
                    d->texts[xl++] = '\n';
                    d->texts[xl] = '\0';
                    intext = 0;
                } else if (cur && strcmp(name, "title") == 0) {
                    snprintf(cur->title, sizeof cur->title, "%s", text);
                } else if (cur && strcmp(name, "desc") == 0) {
                    cur->theta = parse_points(text, &cur->n, &cur->value);
                } else if (strcmp(name, "polyline") == 0) {
                    cur = NULL;
                }
                if (strcmp(name, "tspan") != 0)
                    tl = 0;
                p = end + 1;
                continue;
            }
            check_attributes(q, end);
            empty = end[-1] == '/';
            if (strcmp(name, "tspan") != 0)
                tl = 0; /* a text is what follows its start tag */
            if (depth == 0) {
                roots++;
                assert_string_equal(name, "svg");
                assert_non_null(attr(q, end, "xmlns", v, sizeof v));
                assert_string_equal(v, "http://www.w3.org/2000/svg");
            }
            if (strcmp(name, "polyline") == 0) {
                assert_true(d->ncurves < MAX_CURVES);
                cur = &d->c[d->ncurves++];
                assert_non_null(attr(q, end, "points", points, sizeof points));
                cur->px = parse_points(points, &cur->np, &cur->py);
                assert_false(empty); /* it holds its title and desc */
            } else if (strcmp(name, "rect") == 0 &&
                       attr(q, end, "fill", v, sizeof v) &&
                       strcmp(v, "none") == 0) {
                d->frame = 1;
                d->fx = attr_num(q, end, "x");
                d->fy = attr_num(q, end, "y");
                d->fw = attr_num(q, end, "width");
                d->fh = attr_num(q, end, "height");
            } else if (strcmp(name, "line") == 0 && d->frame == 0) {
                /* Before the frame: grid lines and tick marks. */
                double x1 = attr_num(q, end, "x1"), x2 = attr_num(q, end, "x2");
                double y1 = attr_num(q, end, "y1"), y2 = attr_num(q, end, "y2");
                if (x1 == x2 && y2 - y1 > 0 && y2 - y1 < 10) {
                    assert_true(d->nxt < MAX_TICKS);
                    d->xt[d->nxt++].pixel = x1;
                } else if (y1 == y2 && x2 - x1 > 0 && x2 - x1 < 10) {
                    assert_true(d->nyt < MAX_TICKS);
                    d->yt[d->nyt++].pixel = y1;
                }
            } else if (strcmp(name, "line") == 0 &&
                       attr(q, end, "stroke-dasharray", v, sizeof v)) {
                double x1 = attr_num(q, end, "x1"), x2 = attr_num(q, end, "x2");
                double y1 = attr_num(q, end, "y1"), y2 = attr_num(q, end, "y2");
                if (y1 == y2 && x1 == d->fx && x2 == d->fx + d->fw) {
                    assert_true(d->ndashed < MAX_LINES);
                    d->dashed_y[d->ndashed++] = y1;
                }
            } else if (strcmp(name, "text") == 0 && !d->frame) {
                /* Before the frame: the tick labels. */
                assert_non_null(attr(q, end, "text-anchor", v, sizeof v));
                intext = strcmp(v, "middle") == 0 ? 1 : 2;
            }
            if (!empty) {
                assert_true(depth < 64);
                strcpy(stack[depth++], name);
            }
            p = end + 1;
            continue;
        }
        if (*p == '&') {
            static const char *const ent[] = {"&amp;", "&lt;", "&gt;",
                                              "&quot;", "&apos;"};
            static const char plain[] = "&<>\"'";
            int i;
            for (i = 0; i < 5 && strncmp(p, ent[i], strlen(ent[i])); i++)
                ;
            assert_true(i < 5);
            p += strlen(ent[i]);
            if (tl + 1 < sizeof text)
                text[tl++] = plain[i];
            continue;
        }
        assert_true(*p != '>');
        if (depth == 0)
            assert_true(isspace((unsigned char)*p));
        else if (tl + 1 < sizeof text)
            text[tl++] = *p;
        p++;
        if (intext && *p == '<' && p[1] == '/') {
            /* The end of a tick label: its value. */
            char *e;
            double v;
            text[tl] = '\0';
            v = strtod(text, &e);
            assert_true(*e == '\0');
            if (intext == 1) {
                assert_true(d->nxl < MAX_TICKS);
                d->xl[d->nxl++] = v;
            } else {
                assert_true(d->nyl < MAX_TICKS);
                d->yl[d->nyl++] = v;
            }
        }
    }
    assert_int_equal(depth, 0);
    assert_int_equal(roots, 1);
    assert_true(d->frame);
    /* Each tick mark has its label, in the same order. */
    assert_int_equal(d->nxt, d->nxl);
    assert_int_equal(d->nyt, d->nyl);
    assert_true(d->nxt >= 2 && d->nyt >= 2);
}

static void free_svg(svg_doc *d)
{
    int i;
    for (i = 0; i < d->ncurves; i++) {
        free(d->c[i].theta);
        free(d->c[i].value);
        free(d->c[i].px);
        free(d->c[i].py);
    }
    free(d->raw);
}

/* The pixel of v along an axis, from its first and last tick. */
static double to_pixel(const tick *t, const double *labels, int n, double v)
{
    double p0 = t[0].pixel, p1 = t[n - 1].pixel;
    double v0 = labels[0], v1 = labels[n - 1];
    return p0 + (p1 - p0) * (v - v0) / (v1 - v0);
}

/* The curve titled title. */
static const curve *find_curve(const svg_doc *d, const char *title)
{
    int i;
    for (i = 0; i < d->ncurves; i++)
        if (strcmp(d->c[i].title, title) == 0)
            return &d->c[i];
    print_error("no curve titled '%s'\n", title);
    fail();
    return NULL;
}

/* psi and phi (-1: the plane of incidence) from "ψ = 60°, φ = 45°". */
static void parse_title(const char *t, double *psi, double *phi)
{
    char *e;
    assert_true(strncmp(t, U_PSI " = ", strlen(U_PSI " = ")) == 0);
    *psi = strtod(t + strlen(U_PSI " = "), &e);
    assert_true(strncmp(e, U_DEG, strlen(U_DEG)) == 0);
    e += strlen(U_DEG);
    *phi = -1.0;
    if (*e) {
        assert_true(strncmp(e, ", " U_PHI " = ", strlen(", " U_PHI " = ")) == 0);
        *phi = strtod(e + strlen(", " U_PHI " = "), &e);
        assert_string_equal(e, U_DEG);
    }
}

/* ------------------------------------------------------------------ */
/* The engine's side.                                                  */
/* ------------------------------------------------------------------ */

typedef enum { FIG_RATIO, FIG_G, FIG_RHO } figure;

typedef struct expect {
    figure fig;
    tsb_model model;
    int channel;
} expect;

static expect make_expect(figure fig, const char *preset, tsb_path path,
                          int channel)
{
    expect x;
    tsb_material m;
    x.fig = fig;
    x.channel = channel;
    assert_int_equal(tsb_preset_material(tsb_preset_find(preset), &m), TSB_OK);
    assert_int_equal(tsb_model_init(&x.model, &m, path), TSB_OK);
    return x;
}

static double engine(const expect *x, double psi, double th, double ph)
{
    double rgb[TSB_CHANNELS], v;
    switch (x->fig) {
    case FIG_G:
        assert_int_equal(tsb_g_over_cos_deg(x->model.path, psi, th, ph, &v), TSB_OK);
        return v;
    case FIG_RATIO:
        assert_int_equal(tsb_eval_ratio_deg(&x->model, psi, th, ph, rgb), TSB_OK);
        return rgb[x->channel];
    default:
        assert_int_equal(tsb_eval_deg(&x->model, psi, th, ph, rgb), TSB_OK);
        return rgb[x->channel];
    }
}

/* A curve clipped at the top of its axis: every point drawn is a sample
 * mapped through the axes, in order, or lies on one horizontal border a
 * little above the frame (outside the clip path's 6 units, within 100):
 * no sample inside the frame is lost and no coordinate is long. */
static void check_clipped(const svg_doc *d, const curve *c)
{
    size_t j = 0, k;
    double border = NAN;

    for (k = 0; k < c->n; k++) {
        double want_y;
        if (!isfinite(c->value[k]))
            continue;
        want_y = to_pixel(d->yt, d->yl, d->nyt, c->value[k]);
        while (j < c->np && fabs(c->py[j] - want_y) > PX_TOL &&
               c->py[j] < d->fy - 6.0) {
            if (isnan(border))
                border = c->py[j];
            assert_close(c->py[j], border, 0, PX_TOL);
            assert_true(border > d->fy - 100.0);
            j++;
        }
        if (want_y < d->fy - 6.0 && (j == c->np ||
                                     fabs(c->px[j] - to_pixel(d->xt, d->xl, d->nxt, c->theta[k])) > PX_TOL))
            continue; /* a sample far above the frame: left out */
        assert_true(j < c->np);
        assert_close(c->px[j], to_pixel(d->xt, d->xl, d->nxt, c->theta[k]), 0, PX_TOL);
        assert_close(c->py[j], want_y, 0, PX_TOL);
        j++;
    }
    for (; j < c->np; j++)
        assert_true(c->py[j] < d->fy - 6.0 && c->py[j] > d->fy - 100.0);
}

/* Every curve of the file against the library and against its axes:
 *  - its title is a legend text and names psi (and phi);
 *  - <desc> holds theta = -90, -89.5, ..., 90 (0 .. 90 with phi), and at
 *    each exactly the library's value: %.17g gives a double back exactly;
 *  - the polyline is those values through the axes' mapping, x strictly
 *    increasing, every point inside the frame. */
static void check_curves(const svg_doc *d, const expect *x, int want)
{
    int i;
    size_t k;

    assert_int_equal(d->ncurves, want);
    for (i = 0; i < d->ncurves; i++) {
        const curve *c = &d->c[i];
        double psi, phi, first;
        char line[140];
        size_t count;
        parse_title(c->title, &psi, &phi);
        snprintf(line, sizeof line, "\n%s\n", c->title);
        assert_contains(d->texts, line);
        first = phi < 0 ? -90.0 : 0.0;
        count = phi < 0 ? 361 : 181;
        assert_int_equal(c->n, count);
        /* Clipped above the axis: the drawn points are the samples in
         * the band around the frame plus, where the line crosses its top
         * border, a point on that border (check_clipped). */
        if (c->np != count) {
            check_clipped(d, c);
            continue;
        }
        for (k = 0; k < count; k++) {
            double th = first + 0.5 * (double)k, want_v;
            assert_true(c->theta[k] == th);
            want_v = phi < 0 ? engine(x, psi, fabs(th), th < 0 ? 180.0 : 0.0)
                             : engine(x, psi, th, phi);
            if (c->value[k] != want_v) {
                print_error("%s theta %g: file %.17g, library %.17g\n",
                            c->title, th, c->value[k], want_v);
                fail();
            }
            assert_close(c->px[k], to_pixel(d->xt, d->xl, d->nxt, th), 0, PX_TOL);
            if (k > 0)
                assert_true(c->px[k] > c->px[k - 1]);
            assert_true(c->px[k] >= d->fx - PX_TOL &&
                        c->px[k] <= d->fx + d->fw + PX_TOL);
            if (c->value[k] <= d->yl[d->nyl - 1]) /* else clipped */
                assert_close(c->py[k],
                             to_pixel(d->yt, d->yl, d->nyt, c->value[k]), 0,
                             PX_TOL);
            assert_true(c->py[k] >= d->fy - PX_TOL || c->value[k] > d->yl[d->nyl - 1]);
            assert_true(c->py[k] <= d->fy + d->fh + PX_TOL);
        }
    }
}

/* The axes: x ticks every 15 degrees over the whole range, a y axis from
 * 0, both ending on the frame; the labels of the axes. */
static void check_axes(const svg_doc *d, int in_plane, const char *y_label)
{
    int i;
    const double x0 = in_plane ? -90.0 : 0.0;

    assert_int_equal(d->nxl, in_plane ? 13 : 7);
    for (i = 0; i < d->nxl; i++)
        assert_true(d->xl[i] == x0 + 15.0 * i);
    assert_close(d->xt[0].pixel, d->fx, 0, PX_TOL);
    assert_close(d->xt[d->nxt - 1].pixel, d->fx + d->fw, 0, PX_TOL);
    assert_true(d->yl[0] == 0.0);
    assert_close(d->yt[0].pixel, d->fy + d->fh, 0, PX_TOL);
    assert_contains(d->texts, in_plane ? "\n" U_THETA ", degrees (negative: " U_PHI
                                         " = 180" U_DEG ", positive: " U_PHI
                                         " = 0" U_DEG ")\n"
                                       : "\n" U_THETA ", degrees\n");
    {
        char want[160];
        snprintf(want, sizeof want, "\n%s\n", y_label);
        assert_contains(d->texts, want);
    }
}

#define Y_RATIO U_RHO "(" U_PSI "; " U_THETA ", " U_PHI ") / " U_RHO "(" U_PSI "; " U_PSI ", 0)"
#define Y_G "G / cos " U_THETA
#define Y_RHO U_RHO "(" U_PSI "; " U_THETA ", " U_PHI "), 1/sr"

/* Runs the program, which must succeed silently and write path. */
static void plot_ok(const char *const *args)
{
    run_result r;
    run_v(&r, NULL, args);
    assert_ok(&r);
    assert_string_equal(r.out, "");
    run_free(&r);
}

static void path_in_dir(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", dir, name);
}

/* ------------------------------------------------------------------ */
/* The figures.                                                        */
/* ------------------------------------------------------------------ */

static double curve_max(const curve *c, double lo, double hi, double *at)
{
    double m = -HUGE_VAL;
    size_t k;
    for (k = 0; k < c->n; k++)
        if (c->theta[k] >= lo && c->theta[k] <= hi && c->value[k] > m) {
            m = c->value[k];
            *at = c->theta[k];
        }
    return m;
}

/* Fig. 8: c = 0.05, g = 2/3, F = 1, psi = 10, 45, 60, 75. */
static void test_fig8(void **state)
{
    char path[700];
    svg_doc d;
    expect x = make_expect(FIG_RATIO, "paper-fig8", TSB_PATH_PAPER, 0);
    static const char *const names[] = {U_PSI " = 10" U_DEG, U_PSI " = 45" U_DEG,
                                        U_PSI " = 60" U_DEG, U_PSI " = 75" U_DEG};
    static const double psis[] = {10, 45, 60, 75};
    double last_peak = 0.0, at = 0.0, one;
    size_t k;
    int i;
    (void)state;

    path_in_dir(path, sizeof path, "fig8.svg");
    plot_ok(ARGS("plot", "--material", "paper-fig8", "--figure", "ratio",
                 "--psi", "10,45,60,75", "-o", path));
    read_svg(path, &d);
    check_axes(&d, 1, Y_RATIO);
    check_curves(&d, &x, 4);
    assert_contains(d.raw, "<title>Eq. 23 in the plane of incidence (Figs. 8, 9)</title>");
    /* The paper's dashed reference line at 1, and its legend entry. */
    assert_int_equal(d.ndashed, 1);
    one = to_pixel(d.yt, d.yl, d.nyt, 1.0);
    assert_close(d.dashed_y[0], one, 0, PX_TOL);
    assert_contains(d.texts, "\n1: ideal diffuse\n");
    /* Notes: the caption's parameters. */
    assert_contains(d.texts, "\nmaterial paper-fig8\n");
    assert_contains(d.texts, "\nc = 0.05 per degree\n");
    assert_contains(d.texts, "\ng = s / " U_RHO "d = 0.6667\n");
    assert_contains(d.texts, "\nF = 1 (fresnel off)\n");
    for (i = 0; i < 4; i++) {
        const curve *c = find_curve(&d, names[i]);
        double peak = curve_max(c, 0.0, 90.0, &at);
        /* eq. 23 is 1 at the specular direction theta = psi. */
        for (k = 0; k < c->n; k++)
            if (c->theta[k] == psis[i])
                assert_close(c->value[k], 1.0, 4 * DBL_EPSILON, 0);
        /* The off-specular peaks grow with psi. */
        assert_true(peak > last_peak);
        last_peak = peak;
    }
    {
        /* psi = 75: the off-specular peak, between 80 and 90, above 2. */
        const curve *c = find_curve(&d, names[3]);
        double peak = curve_max(c, -90.0, 90.0, &at);
        assert_true(at >= 80.0 && at <= 90.0);
        assert_true(peak > 2.0);
        /* psi = 10: near the diffuse limit. */
        c = find_curve(&d, names[0]);
        for (k = 0; k < c->n; k++)
            if (fabs(c->theta[k]) <= 80.0)
                assert_true(c->value[k] >= 0.5 && c->value[k] <= 1.5);
    }
    free_svg(&d);
}

/* Fig. 7: G / cos theta; the default psi; no material in it: the file is
 * the same byte for byte whatever the material options. */
static void test_fig7(void **state)
{
    char path[700], other[700], *a, *b;
    size_t na, nb;
    svg_doc d;
    expect x = make_expect(FIG_G, "paper-fig8", TSB_PATH_PAPER, 0);
    (void)state;

    path_in_dir(path, sizeof path, "fig7.svg");
    path_in_dir(other, sizeof other, "fig7-gold.svg");
    plot_ok(ARGS("plot", "--figure", "g-over-cos", "-o", path));
    plot_ok(ARGS("plot", "--figure=g-over-cos", "--material", "gold", "--c",
                 "0.2", "--output", other));
    read_svg(path, &d);
    check_axes(&d, 1, Y_G);
    check_curves(&d, &x, 4);
    find_curve(&d, U_PSI " = 10" U_DEG);
    find_curve(&d, U_PSI " = 75" U_DEG);
    assert_int_equal(d.ndashed, 0); /* the line at 1 is eq. 23's alone */
    assert_contains(d.texts, "\ngeometry alone: the same for\n");
    a = read_whole(path, &na);
    b = read_whole(other, &nb);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    free(a);
    free(b);
    free_svg(&d);
}

/* Figs. 10 and 11: one curve per psi and phi over theta in [0, 90]; at
 * phi = 0 and 180 they are the halves of the plane of incidence. */
static void test_out_of_plane(void **state)
{
    char p11[700], p8[700], p10[700];
    svg_doc d, plane;
    expect x = make_expect(FIG_RATIO, "paper-fig8", TSB_PATH_PAPER, 0);
    expect g = make_expect(FIG_G, "paper-fig8", TSB_PATH_PAPER, 0);
    size_t k;
    (void)state;

    path_in_dir(p11, sizeof p11, "fig11.svg");
    path_in_dir(p8, sizeof p8, "fig8-60.svg");
    path_in_dir(p10, sizeof p10, "fig10.svg");
    plot_ok(ARGS("plot", "--material", "paper-fig8", "--figure", "ratio",
                 "--psi", "30,60", "--phi", "0,90,180", "-o", p11));
    plot_ok(ARGS("plot", "--material", "paper-fig8", "--figure", "ratio",
                 "--psi", "60", "-o", p8));
    read_svg(p11, &d);
    read_svg(p8, &plane);
    check_axes(&d, 0, Y_RATIO);
    check_curves(&d, &x, 6);
    assert_contains(d.raw, "(Fig. 11)</title>");
    assert_int_equal(d.ndashed, 1);
    {
        const curve *c0 = find_curve(&d, U_PSI " = 60" U_DEG ", " U_PHI " = 0" U_DEG);
        const curve *c180 = find_curve(&d, U_PSI " = 60" U_DEG ", " U_PHI " = 180" U_DEG);
        const curve *in = find_curve(&plane, U_PSI " = 60" U_DEG);
        find_curve(&d, U_PSI " = 30" U_DEG ", " U_PHI " = 90" U_DEG);
        for (k = 0; k <= 180; k++) {
            assert_true(c0->value[k] == in->value[180 + k]);
            assert_true(c180->value[k] == in->value[180 - k]);
        }
    }
    free_svg(&d);
    free_svg(&plane);

    /* Fig. 10: the default psi with --phi is the paper's 30, 60, 75. */
    plot_ok(ARGS("plot", "--figure", "g-over-cos", "--phi", "0,45,90,135,180",
                 "-o", p10));
    read_svg(p10, &d);
    check_axes(&d, 0, Y_G);
    check_curves(&d, &g, 15);
    find_curve(&d, U_PSI " = 30" U_DEG ", " U_PHI " = 45" U_DEG);
    find_curve(&d, U_PSI " = 75" U_DEG ", " U_PHI " = 135" U_DEG);
    assert_contains(d.raw, "(Fig. 10)</title>");
    free_svg(&d);
}

/* rho in 1/sr, another channel and the vector path, and --ymax. */
static void test_rho_channel_path_ymax(void **state)
{
    char path[700];
    svg_doc d;
    expect x = make_expect(FIG_RHO, "gold", TSB_PATH_VECTOR, 2);
    (void)state;

    path_in_dir(path, sizeof path, "rho.svg");
    plot_ok(ARGS("plot", "--material", "gold", "--figure", "rho", "--channel",
                 "B", "--path", "vector", "--psi", "0,30,80", "--ymax", "5",
                 "-o", path));
    read_svg(path, &d);
    check_axes(&d, 1, Y_RHO);
    check_curves(&d, &x, 3);
    assert_true(d.yl[d.nyl - 1] == 5.0); /* the top of the axis is --ymax */
    assert_close(d.yt[d.nyt - 1].pixel, d.fy, 0, PX_TOL);
    assert_contains(d.texts, "\nchannel B\n");
    assert_contains(d.texts, "\nG: the closed vector form\n");
    assert_int_equal(d.ndashed, 0);
    free_svg(&d);
}

/* Masking off: eq. 23 has no finite value at theta = +-90 exactly; those
 * samples are "nan" in <desc> and not drawn. */
static void test_divergent_samples(void **state)
{
    char path[700];
    svg_doc d;
    size_t want_points = 359;
    (void)state;

    path_in_dir(path, sizeof path, "nomask.svg");
    plot_ok(ARGS("plot", "--material", "paper-fig8", "--effects", "diffuse",
                 "--figure", "ratio", "--psi", "45", "-o", path));
    read_svg(path, &d);
    assert_int_equal(d.ncurves, 1);
    assert_int_equal(d.c[0].n, 361);
    assert_true(isnan(d.c[0].value[0]) && isnan(d.c[0].value[360]));
    assert_true(isfinite(d.c[0].value[1]) && isfinite(d.c[0].value[359]));
    assert_int_equal(d.c[0].np, want_points);
    free_svg(&d);
}

/* Every number of every points="..." in the file is finite and short
 * (a coordinate of the 980 x 640 page, printed %.2f, near it). */
static void check_points_short(const char *raw)
{
    const char *p = raw;
    while ((p = strstr(p, " points=\"")) != NULL) {
        const char *end;
        p += strlen(" points=\"");
        end = strchr(p, '"');
        assert_non_null(end);
        while (p < end) {
            char *e;
            double v;
            size_t len = strcspn(p, ", \"");
            if (len == 0) {
                p++;
                continue;
            }
            if (len > 8) {
                print_error("coordinate '%.*s' is long\n", (int)(len > 60 ? 60 : len), p);
                fail();
            }
            v = strtod(p, &e);
            assert_true(e == p + len && isfinite(v));
            assert_true(v > -200.0 && v < 1200.0);
            p += len;
        }
    }
}

/* --ymax from far below to DBL_MAX: each either a usage error saying
 * what is wrong, or a valid SVG with short coordinates and y tick labels
 * that are distinct, increasing, from 0 to about ymax. */
static void test_ymax_range(void **state)
{
    static const struct {
        const char *ymax;
        int status;
    } cases[] = {{"1e-320", 2}, {"1e-308", 2}, {"9.9e-301", 2},
                 {"1e-300", 0}, {"1e-100", 0}, {"1e-12", 0},
                 {"1e-3", 0},   {"1", 0},      {"1e6", 0},
                 {"1e300", 0},  {"1.7976931348623157e308", 0}};
    static const char *const figs[] = {"rho", "ratio"};
    char path[700];
    size_t i, f;
    (void)state;

    path_in_dir(path, sizeof path, "ymax.svg");
    for (f = 0; f < 2; f++) {
        for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
            run_result r;
            svg_doc d;
            int k;
            double top = strtod(cases[i].ymax, NULL);
            RUN(&r, "plot", "--figure", figs[f], "--psi", "10,75", "--ymax",
                cases[i].ymax, "-o", path);
            if (cases[i].status == 2) {
                assert_failed(&r, 2, "tsbrdf: plot: --ymax: ");
                assert_contains(r.err, "is below 1e-300");
                run_free(&r);
                continue;
            }
            assert_ok(&r);
            run_free(&r);
            read_svg(path, &d);
            check_points_short(d.raw);
            assert_true(d.nyl >= 2);
            assert_true(d.yl[0] == 0.0);
            for (k = 1; k < d.nyl; k++)
                assert_true(d.yl[k] > d.yl[k - 1]);
            assert_true(d.yl[d.nyl - 1] <= top * (1 + 1e-12));
            assert_true(d.yl[d.nyl - 1] >= top * 0.5);
            free_svg(&d);
        }
    }
    /* Values all below 1e-300 (a subnormal specular level), no --ymax:
     * the axis is 1e-300 tall, labelled 0, 2e-301, ... */
    plot_ok(ARGS("plot", "--figure", "rho", "--diffuse", "0", "--specular",
                 "1e-310", "-o", path));
    {
        svg_doc d;
        read_svg(path, &d);
        check_points_short(d.raw);
        assert_true(d.yl[d.nyl - 1] == 1e-300 && d.yl[1] == 2e-301);
        free_svg(&d);
    }
}

/* ------------------------------------------------------------------ */
/* Failures.                                                           */
/* ------------------------------------------------------------------ */

/* A failed run leaves the directory as it was. */
static void fails(int status, const char *needle, const char *const *args)
{
    int before = count_entries(dir);
    run_result r;
    run_v(&r, NULL, args);
    assert_failed(&r, status, needle);
    run_free(&r);
    assert_int_equal(count_entries(dir), before);
}

static void test_bad_input(void **state)
{
    char out[700], missing[700];
    (void)state;
    path_in_dir(out, sizeof out, "bad.svg");
    path_in_dir(missing, sizeof missing, "no/such/dir/p.svg");

    fails(2, "tsbrdf: plot: --figure: 'fig8' is not one of ratio, g-over-cos, rho",
          ARGS("plot", "--figure", "fig8", "-o", out));
    fails(2, "tsbrdf: plot: no figure (give --figure",
          ARGS("plot", "-o", out));
    fails(2, "tsbrdf: plot: no output file (give -o FILE.svg)",
          ARGS("plot", "--figure", "ratio"));
    fails(2, "-o: the file name is empty", ARGS("plot", "--figure", "ratio", "--output="));
    fails(2, "--psi: 90 is out of range (must be in [0, 90))",
          ARGS("plot", "--figure", "ratio", "--psi", "10,90", "-o", out));
    fails(2, "--psi", ARGS("plot", "--figure", "rho", "--psi", "-5", "-o", out));
    fails(2, "--psi: 45 is given twice",
          ARGS("plot", "--figure", "ratio", "--psi", "45,30,45", "-o", out));
    fails(2, "--psi: 10 is given twice", /* two curves named alike */
          ARGS("plot", "--figure", "ratio", "--psi", "10,10.0000001", "-o", out));
    fails(2, "--phi: 180.5 is out of range (must be in [0, 180])",
          ARGS("plot", "--figure", "ratio", "--phi", "0,180.5", "-o", out));
    fails(2, "--phi", ARGS("plot", "--figure", "ratio", "--phi", "-1", "-o", out));
    fails(2, "--phi: 'nan' is not a finite number",
          ARGS("plot", "--figure", "ratio", "--phi", "nan", "-o", out));
    fails(2, "more than 20 curves",
          ARGS("plot", "--figure", "ratio", "--psi", "10,20,30,40,50", "--phi",
               "0,45,90,135,180", "-o", out));
    fails(2, "--channel: 'A' is not one of R, G, B",
          ARGS("plot", "--figure", "ratio", "--channel", "A", "-o", out));
    fails(2, "--path: 'exact' is not one of paper, vector",
          ARGS("plot", "--figure", "ratio", "--path", "exact", "-o", out));
    fails(2, "--ymax", ARGS("plot", "--figure", "ratio", "--ymax", "0", "-o", out));
    fails(2, "unknown material 'unobtainium'",
          ARGS("plot", "--figure", "ratio", "--material", "unobtainium", "-o", out));
    fails(2, "tsbrdf: plot:", ARGS("plot", "--figure", "ratio", "-o", out, "extra"));
    /* Runtime failures: the file cannot be made, or there is nothing to
     * draw (eq. 23 whose reference is 0). */
    fails(1, "tsbrdf: plot: cannot create '", ARGS("plot", "--figure", "ratio", "-o", missing));
    fails(1, "Is a directory", ARGS("plot", "--figure", "ratio", "-o", dir));
    fails(1, "eq. 23 has no value at any theta: the reference rho(psi; psi, 0) is 0",
          ARGS("plot", "--figure", "ratio", "--effects", "masking", "--specular",
               "0", "-o", out));
}

/* A failure leaves an existing file as it was. */
static void test_existing_file_kept(void **state)
{
    char path[700];
    run_result r;
    (void)state;
    path_in_dir(path, sizeof path, "kept.svg");
    write_file(path, "old", 3);
    RUN(&r, "plot", "--figure", "ratio", "--psi", "95", "-o", path);
    assert_failed(&r, 2, "--psi");
    run_free(&r);
    assert_file_is(path, "old");
    /* and success replaces it */
    plot_ok(ARGS("plot", "--figure", "ratio", "--psi", "30", "-o", path));
    assert_true(file_size(path) > 1000);
}

static void test_help(void **state)
{
    static const char *const words[] = {
        "-o, --output FILE.svg", "--figure NAME", "--psi LIST", "--phi LIST",
        "--channel R|G|B", "--path paper|vector", "--ymax Y", "ratio",
        "g-over-cos", "rho", "paper-fig8", "Fig. 8", "Figs. 10 and 11",
        "phi = 180", "0.5 degree", "<desc>", "Exit status:", "--material"};
    run_result r;
    size_t i;
    (void)state;
    RUN(&r, "plot", "--help");
    assert_ok(&r);
    for (i = 0; i < sizeof words / sizeof words[0]; i++)
        assert_contains(r.out, words[i]);
    run_free(&r);
    RUN(&r, "--help");
    assert_ok(&r);
    assert_contains(r.out, "  plot        draw the paper's figures as SVG\n");
    run_free(&r);
}

static int group_setup(void **state)
{
    (void)state;
    make_temp_dir(dir, sizeof dir, "test-plot");
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    /* Nothing but the plots the tests asked for. */
    remove_tree(dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fig8),
        cmocka_unit_test(test_fig7),
        cmocka_unit_test(test_out_of_plane),
        cmocka_unit_test(test_rho_channel_path_ymax),
        cmocka_unit_test(test_divergent_samples),
        cmocka_unit_test(test_ymax_range),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_existing_file_kept),
        cmocka_unit_test(test_help),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
