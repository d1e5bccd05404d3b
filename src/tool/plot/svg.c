/* svg.c - the line-plot writer (see svg.h). */
#include "svg.h"

#include "io.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The page, in SVG user units (pixels): the plot area and, to its right,
 * the legend. */
#define PAGE_W 980.0
#define PAGE_H 640.0
#define AREA_L 90.0
#define AREA_R 700.0
#define AREA_T 56.0
#define AREA_B 570.0
#define LEGEND_X 722.0

#define PALETTE 10
#define SHAPES 4
#define MAX_LABELS 4096 /* point labels placed; more are left out */

/* Dash patterns of the reference lines, in turn. */
#define DASHES 3
static const char *const dashes[DASHES] = {"6,4", "2,3", "10,3,2,3"};

static const char *const palette[PALETTE] = {
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

typedef struct series {
    char *name;
    size_t n;
    double *x, *y;
    char **labels; /* NULL, or n entries each NULL or a text */
} series;

typedef struct refline {
    svg_axis axis; /* SVG_Y: horizontal line at value; SVG_X: vertical */
    double value;
    char *label;
} refline;

typedef struct axis {
    char *label;
    svg_scale scale;
    int fixed; /* range set by svg_plot_set_range */
    double lo, hi;
    int included;          /* svg_plot_include was called            */
    double inc_lo, inc_hi; /* the values it was given                */
    double step;           /* svg_plot_set_step, 0: about 5 nice steps */
} axis;

struct svg_plot {
    char *title;
    axis ax[2];
    series *s;
    size_t ns;
    refline *r;
    size_t nr;
    char **notes;
    size_t nnotes;
    size_t marker_every; /* svg_plot_set_markers; 1 by default */
    int exact;           /* svg_plot_set_exact                  */
};

/* A label's box, for the overlap test. */
typedef struct box {
    double x0, y0, x1, y1;
} box;

static char *copy_text(const char *text, int *failed)
{
    char *c;
    if (!text)
        return NULL;
    c = malloc(strlen(text) + 1);
    if (!c)
        *failed = 1;
    else
        strcpy(c, text);
    return c;
}

svg_plot *svg_plot_begin(const char *title, const char *x_label,
                         svg_scale x_scale, const char *y_label,
                         svg_scale y_scale)
{
    svg_plot *p = calloc(1, sizeof *p);
    int failed = 0;

    if (!p)
        return NULL;
    p->title = copy_text(title, &failed);
    p->ax[SVG_X].label = copy_text(x_label, &failed);
    p->ax[SVG_Y].label = copy_text(y_label, &failed);
    p->ax[SVG_X].scale = x_scale == SVG_LOG ? SVG_LOG : SVG_LINEAR;
    p->ax[SVG_Y].scale = y_scale == SVG_LOG ? SVG_LOG : SVG_LINEAR;
    p->marker_every = 1;
    if (failed) {
        svg_plot_free(p);
        return NULL;
    }
    return p;
}

void svg_plot_free(svg_plot *p)
{
    size_t i, j;

    if (!p)
        return;
    for (i = 0; i < p->ns; i++) {
        series *s = &p->s[i];
        free(s->name);
        free(s->x);
        free(s->y);
        if (s->labels)
            for (j = 0; j < s->n; j++)
                free(s->labels[j]);
        free(s->labels);
    }
    for (i = 0; i < p->nr; i++)
        free(p->r[i].label);
    for (i = 0; i < p->nnotes; i++)
        free(p->notes[i]);
    free(p->notes);
    free(p->s);
    free(p->r);
    free(p->title);
    free(p->ax[0].label);
    free(p->ax[1].label);
    free(p);
}

/* A value that can be placed on an axis of this scale. */
static int drawable(const axis *a, double v)
{
    return isfinite(v) && (a->scale == SVG_LINEAR || v > 0.0);
}

int svg_plot_set_range(svg_plot *p, svg_axis which, double lo, double hi)
{
    axis *a = &p->ax[which == SVG_Y];

    if (!drawable(a, lo) || !drawable(a, hi) || !(lo < hi))
        return -1;
    if (a->scale == SVG_LINEAR && !(hi / 2.0 - lo / 2.0 >= SVG_MIN_SPAN / 2.0))
        return -1;
    a->fixed = 1;
    a->lo = lo;
    a->hi = hi;
    return 0;
}

int svg_plot_include(svg_plot *p, svg_axis which, double v)
{
    axis *a = &p->ax[which == SVG_Y];

    if (a->scale != SVG_LINEAR || !drawable(a, v))
        return -1;
    a->inc_lo = a->included ? fmin(a->inc_lo, v) : v;
    a->inc_hi = a->included ? fmax(a->inc_hi, v) : v;
    a->included = 1;
    return 0;
}

int svg_plot_set_step(svg_plot *p, svg_axis which, double step)
{
    axis *a = &p->ax[which == SVG_Y];

    if (a->scale != SVG_LINEAR || !isfinite(step) ||
        !(step >= SVG_MIN_SPAN / 10.0))
        return -1;
    a->step = step;
    return 0;
}

void svg_plot_set_markers(svg_plot *p, size_t every)
{
    p->marker_every = every;
}

void svg_plot_set_exact(svg_plot *p, int on)
{
    p->exact = on != 0;
}

int svg_plot_add_note(svg_plot *p, const char *text)
{
    char **grown = realloc(p->notes, sizeof *p->notes * (p->nnotes + 1));
    int failed = 0;

    if (!grown)
        return -1;
    p->notes = grown;
    p->notes[p->nnotes] = copy_text(text ? text : "", &failed);
    if (failed)
        return -1;
    p->nnotes++;
    return 0;
}

int svg_plot_add_series(svg_plot *p, const char *name, size_t n,
                        const double *x, const double *y,
                        const char *const *labels)
{
    series *grown, *s;
    size_t i;
    int failed = 0;

    grown = realloc(p->s, sizeof *p->s * (p->ns + 1));
    if (!grown)
        return -1;
    p->s = grown;
    s = &p->s[p->ns];
    memset(s, 0, sizeof *s);
    s->n = n;
    s->name = copy_text(name ? name : "", &failed);
    s->x = malloc(sizeof *s->x * (n ? n : 1));
    s->y = malloc(sizeof *s->y * (n ? n : 1));
    if (labels)
        s->labels = calloc(n ? n : 1, sizeof *s->labels);
    if (!s->x || !s->y || (labels && !s->labels))
        failed = 1;
    for (i = 0; !failed && i < n; i++) {
        s->x[i] = x[i];
        s->y[i] = y[i];
        if (labels)
            s->labels[i] = copy_text(labels[i], &failed);
    }
    p->ns++; /* counted even when incomplete, so that free releases it */
    if (failed) {
        /* Left as an empty series: drawn as nothing, freed with the plot. */
        for (i = 0; s->labels && i < n; i++)
            free(s->labels[i]);
        free(s->labels);
        s->labels = NULL;
        s->n = 0;
        return -1;
    }
    return 0;
}

static int add_line(svg_plot *p, svg_axis which, double value,
                    const char *label)
{
    refline *grown;
    int failed = 0;

    if (!drawable(&p->ax[which == SVG_Y], value))
        return -1;
    grown = realloc(p->r, sizeof *p->r * (p->nr + 1));
    if (!grown)
        return -1;
    p->r = grown;
    p->r[p->nr].axis = which;
    p->r[p->nr].value = value;
    p->r[p->nr].label = copy_text(label, &failed);
    if (failed)
        return -1;
    p->nr++;
    return 0;
}

int svg_plot_add_hline(svg_plot *p, double y, const char *label)
{
    return add_line(p, SVG_Y, y, label);
}

int svg_plot_add_vline(svg_plot *p, double x, const char *label)
{
    return add_line(p, SVG_X, x, label);
}

/* ------------------------------------------------------------------ */
/* Ranges and ticks.                                                   */
/* ------------------------------------------------------------------ */

/* 1, 2 or 5 times a power of ten, near raw (at least SVG_MIN_SPAN / 10,
 * so that a step is a normal double and its multiples print exactly). */
static double nice_step(double raw)
{
    double e, f;
    if (!(raw >= SVG_MIN_SPAN / 10.0))
        raw = SVG_MIN_SPAN / 10.0;
    if (!isfinite(raw))
        raw = DBL_MAX / 10.0;
    e = pow(10.0, floor(log10(raw)));
    f = raw / e;
    return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * e;
}

/* (hi - lo) / 5 without overflow at +-DBL_MAX. */
static double fifth(double lo, double hi)
{
    return hi / 5.0 - lo / 5.0;
}

/* The range of one axis: fixed, else from the drawable data and lines. */
static void find_range(const svg_plot *p, svg_axis which, double *lo,
                       double *hi)
{
    const axis *a = &p->ax[which];
    double mn = HUGE_VAL, mx = -HUGE_VAL;
    size_t i, j;

    if (a->fixed) {
        *lo = a->lo;
        *hi = a->hi;
        return;
    }
    for (i = 0; i < p->ns; i++) {
        const series *s = &p->s[i];
        for (j = 0; j < s->n; j++) {
            double v = which == SVG_X ? s->x[j] : s->y[j];
            if (drawable(&p->ax[SVG_X], s->x[j]) &&
                drawable(&p->ax[SVG_Y], s->y[j])) {
                mn = fmin(mn, v);
                mx = fmax(mx, v);
            }
        }
    }
    for (i = 0; i < p->nr; i++) {
        if (p->r[i].axis == which) {
            mn = fmin(mn, p->r[i].value);
            mx = fmax(mx, p->r[i].value);
        }
    }
    if (a->included) {
        mn = fmin(mn, a->inc_lo);
        mx = fmax(mx, a->inc_hi);
    }
    if (a->scale == SVG_LOG) {
        if (!(mn <= mx)) {
            mn = 1.0;
            mx = 10.0;
        }
        *lo = pow(10.0, floor(log10(mn)));
        *hi = pow(10.0, ceil(log10(mx)));
        if (!(*hi > *lo))
            *hi = *lo * 10.0;
    } else {
        double step;
        if (!(mn <= mx)) {
            mn = 0.0;
            mx = 1.0;
        }
        if (mx == mn) {
            double d = mn != 0.0 ? 0.1 * fabs(mn) : 1.0;
            mn -= d;
            mx += d;
        }
        /* Values all within SVG_MIN_SPAN of each other (subnormal, say):
         * the axis spans SVG_MIN_SPAN from the smallest. */
        if (!(mx - mn >= SVG_MIN_SPAN))
            mx = mn + SVG_MIN_SPAN;
        step = a->step > 0.0 ? a->step : nice_step(fifth(mn, mx));
        *lo = floor(mn / step) * step;
        *hi = ceil(mx / step) * step;
        /* Whole steps beyond +-DBL_MAX: the axis ends at DBL_MAX. */
        if (!isfinite(*lo))
            *lo = -DBL_MAX;
        if (!isfinite(*hi))
            *hi = DBL_MAX;
    }
}

/* How far outside the axis a position may go, in axis lengths: far
 * beyond the plot area (a line clipped there leaves it at the same place
 * as the exact one, to about 1e-6 pixel) yet a short number. */
#define FRAC_LIMIT 1e6

/* Position of v along an axis from lo to hi, in [0, 1] inside, limited to
 * [-FRAC_LIMIT, FRAC_LIMIT] (a value far outside a tiny range would be
 * infinite, or have hundreds of digits). Halves: no overflow at DBL_MAX. */
static double frac(const axis *a, double lo, double hi, double v)
{
    double t;
    if (a->scale == SVG_LOG)
        t = (log10(v) - log10(lo)) / (log10(hi) - log10(lo));
    else
        t = (v / 2.0 - lo / 2.0) / (hi / 2.0 - lo / 2.0);
    if (!(t > -FRAC_LIMIT)) /* NaN too: out of the way */
        return -FRAC_LIMIT;
    return t < FRAC_LIMIT ? t : FRAC_LIMIT;
}

typedef struct frame {
    const svg_plot *p;
    double lo[2], hi[2];
    int digits; /* significant digits of the tick labels being drawn */
} frame;

/* Lines are clipped this far outside the plot area (in user units): out
 * of the clip path's rectangle (6 beyond the area), so a part of a line
 * that runs along this border is never seen. */
#define CLIP_BAND 20.0
#define BAND_L (AREA_L - CLIP_BAND)
#define BAND_R (AREA_R + CLIP_BAND)
#define BAND_T (AREA_T - CLIP_BAND)
#define BAND_B (AREA_B + CLIP_BAND)

static double clamp_band(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static double px(const frame *f, double x)
{
    return AREA_L + (AREA_R - AREA_L) * frac(&f->p->ax[SVG_X], f->lo[0],
                                             f->hi[0], x);
}

static double py(const frame *f, double y)
{
    return AREA_B - (AREA_B - AREA_T) * frac(&f->p->ax[SVG_Y], f->lo[1],
                                             f->hi[1], y);
}

/* ------------------------------------------------------------------ */
/* Output.                                                             */
/* ------------------------------------------------------------------ */

static void put_escaped(FILE *out, const char *text)
{
    for (; text && *text; text++) {
        switch (*text) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        case '\'': fputs("&apos;", out); break;
        default:
            /* Control characters are not allowed in XML 1.0. */
            fputc((unsigned char)*text < 0x20 ? ' ' : *text, out);
        }
    }
}

static void put_text(FILE *out, double x, double y, const char *attrs,
                     const char *text)
{
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" %s>", x, y, attrs);
    put_escaped(out, text);
    fputs("</text>\n", out);
}

/* A tick label: 10^k on a log axis (plain for 0.01 to 1000), %g on a
 * linear one. */
static void put_tick_label(FILE *out, const axis *a, double v, double x,
                           double y, const char *anchor, int digits)
{
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"%s\" "
                 "font-size=\"12\">", x, y, anchor);
    if (a->scale == SVG_LOG) {
        int k = (int)lround(log10(v));
        if (k >= -2 && k <= 3)
            fprintf(out, "%g", pow(10.0, k));
        else
            fprintf(out, "10<tspan dy=\"-5\" font-size=\"9\">%d</tspan>", k);
    } else {
        /* v is a whole multiple of the step (0 exactly at 0), printed
         * with the digits that tell neighbours apart: 1e-300, 2e-300. */
        fprintf(out, "%.*g", digits, v);
    }
    fputs("</text>\n", out);
}

/* One tick at v: a grid line if major, the tick mark, and the label. */
static void put_tick(FILE *out, const frame *f, svg_axis which, double v,
                     int major, int labelled)
{
    const axis *a = &f->p->ax[which];
    const double len = major ? 7.0 : 4.0;
    double t = which == SVG_X ? px(f, v) : py(f, v);
    double gx0 = t, gy0 = AREA_T, gx1 = t, gy1 = AREA_B;  /* grid */
    double mx0 = t, my0 = AREA_B, mx1 = t, my1 = AREA_B + len; /* mark */

    if (which == SVG_Y) {
        gx0 = AREA_L;
        gx1 = AREA_R;
        gy0 = gy1 = my0 = my1 = t;
        mx0 = AREA_L - len;
        mx1 = AREA_L;
    }
    if (major)
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                     "stroke=\"#e4e4e4\"/>\n", gx0, gy0, gx1, gy1);
    fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                 "stroke=\"#000\"/>\n", mx0, my0, mx1, my1);
    if (!labelled)
        return;
    if (which == SVG_X)
        put_tick_label(out, a, v, t, AREA_B + 22.0, "middle", f->digits);
    else
        put_tick_label(out, a, v, AREA_L - 10.0, t + 4.0, "end", f->digits);
}

/* Ticks, grid and tick labels of one axis: on a log axis every decade
 * (labelled every few when there are more than 12) with minor ticks at
 * 2..9 while there are at most 6; on a linear one about 5 nice steps. */
static void put_axis_ticks(FILE *out, frame *f, svg_axis which)
{
    double lo = f->lo[which], hi = f->hi[which];

    f->digits = 6;

    if (f->p->ax[which].scale == SVG_LOG) {
        int k0 = (int)ceil(log10(lo) - 1e-9), k1 = (int)floor(log10(hi) + 1e-9);
        int decades = k1 - k0, every = decades > 12 ? (decades + 11) / 12 : 1;
        int k, m;
        for (k = k0 - 1; k <= k1; k++) {
            for (m = 1; m <= (decades > 6 ? 1 : 9); m++) {
                double v = pow(10.0, k) * m;
                if (v < lo * (1 - 1e-9) || v > hi * (1 + 1e-9))
                    continue;
                put_tick(out, f, which, v, m == 1,
                         m == 1 && (k - k0) % every == 0);
            }
        }
    } else {
        double step = f->p->ax[which].step > 0.0 ? f->p->ax[which].step
                                                  : nice_step(fifth(lo, hi));
        long i, n0 = (long)ceil(lo / step - 1e-9), n1 = (long)floor(hi / step + 1e-9);
        /* Enough digits that neighbouring labels differ (1000001 after
         * 1000000 needs 7); at least %g's 6. */
        int need = (int)ceil(log10(fmax(fabs(lo), fabs(hi)) / step)) + 1;
        if (need > f->digits)
            f->digits = need < 17 ? need : 17;
        for (i = n0; i <= n1; i++)
            put_tick(out, f, which, (double)i * step, 1, 1);
    }
}

/* Marker number `shape` of colour at (x, y). */
static void put_marker(FILE *out, int shape, const char *colour, double x,
                       double y)
{
    switch (shape % SHAPES) {
    case 0:
        fprintf(out, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"4\" fill=\"%s\"/>\n",
                x, y, colour);
        break;
    case 1:
        fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"7\" height=\"7\" "
                     "fill=\"%s\"/>\n", x - 3.5, y - 3.5, colour);
        break;
    case 2:
        fprintf(out, "<polygon points=\"%.2f,%.2f %.2f,%.2f %.2f,%.2f\" "
                     "fill=\"%s\"/>\n",
                x, y - 5.0, x - 4.5, y + 3.5, x + 4.5, y + 3.5, colour);
        break;
    default:
        fprintf(out, "<polygon points=\"%.2f,%.2f %.2f,%.2f %.2f,%.2f "
                     "%.2f,%.2f\" fill=\"%s\"/>\n",
                x, y - 5.0, x + 5.0, y, x, y + 5.0, x - 5.0, y, colour);
    }
}

static int overlaps(const box *a, const box *b)
{
    return a->x0 < b->x1 && b->x0 < a->x1 && a->y0 < b->y1 && b->y0 < a->y1;
}

/* Places a small label beside (x, y): right, left, above or below,
 * whichever first overlaps no label placed before and stays on the plot
 * area; none of them: the label is left out. */
static void put_point_label(FILE *out, box *placed, size_t *nplaced,
                            const char *colour, double x, double y,
                            const char *text)
{
    /* Font size 9: about 5 units a character, 9 high. */
    double w = 5.0 * (double)strlen(text) + 2.0, h = 10.0;
    const double dx[4] = {7.0, -7.0 - w, -w / 2, -w / 2};
    const double dy[4] = {-h / 2, -h / 2, -7.0 - h, 7.0};
    int i;

    if (*nplaced >= MAX_LABELS)
        return;
    for (i = 0; i < 4; i++) {
        box b;
        size_t j;
        b.x0 = x + dx[i];
        b.y0 = y + dy[i];
        b.x1 = b.x0 + w;
        b.y1 = b.y0 + h;
        if (b.x0 < AREA_L || b.x1 > AREA_R || b.y0 < AREA_T || b.y1 > AREA_B)
            continue;
        for (j = 0; j < *nplaced && !overlaps(&b, &placed[j]); j++)
            ;
        if (j < *nplaced)
            continue;
        placed[(*nplaced)++] = b;
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" font-size=\"9\" "
                     "fill=\"%s\">", b.x0 + 1.0, b.y1 - 2.0, colour);
        put_escaped(out, text);
        fputs("</text>\n", out);
        return;
    }
}

static int point_ok(const frame *f, const series *s, size_t j)
{
    return drawable(&f->p->ax[SVG_X], s->x[j]) &&
           drawable(&f->p->ax[SVG_Y], s->y[j]);
}

/* Whether point j of a series carries a marker. */
static int marked(const frame *f, size_t j)
{
    return f->p->marker_every > 0 && j % f->p->marker_every == 0;
}

/* A polyline clipped to the band around the plot area, one axis after the
 * other: a point outside is left out, and where a segment crosses a border
 * of the band the crossing is a point, so the line is the exact one inside
 * the band and runs along its (unseen) border outside. Every coordinate
 * printed is then a short number, however far a value is off the axis. */
typedef struct clipper {
    int axis;               /* 0: clips x, 1: y                    */
    double lo, hi;          /* the band along that axis            */
    int have;               /* a previous point                    */
    double x, y;            /* it                                  */
    struct clipper *next;   /* the next stage; NULL: print         */
    FILE *out;
} clipper;

static void clip_point(clipper *c, double x, double y);

static void clip_emit(clipper *c, double x, double y)
{
    if (c->next)
        clip_point(c->next, x, y);
    else
        fprintf(c->out, "%.2f,%.2f ", x, y);
}

static void clip_point(clipper *c, double x, double y)
{
    const double u = c->axis ? y : x;

    if (c->have) {
        const double pu = c->axis ? c->y : c->x;
        const double b[2] = {u > pu ? c->lo : c->hi, u > pu ? c->hi : c->lo};
        int i;
        for (i = 0; i < 2; i++) {
            if ((pu - b[i]) * (u - b[i]) < 0.0) {
                double t = (b[i] - pu) / (u - pu);
                double cx = c->x + t * (x - c->x), cy = c->y + t * (y - c->y);
                if (c->axis)
                    cy = b[i];
                else
                    cx = b[i];
                clip_emit(c, cx, cy);
            }
        }
    }
    if (u >= c->lo && u <= c->hi)
        clip_emit(c, x, y);
    c->have = 1;
    c->x = x;
    c->y = y;
}

/* Whether a marker at (x, y) could show: in the band. */
static int in_band(double x, double y)
{
    return x >= BAND_L && x <= BAND_R && y >= BAND_T && y <= BAND_B;
}

/* Every series: its polyline (with its name and exact points when asked
 * for), then its markers. */
static void put_series(FILE *out, const frame *f, box *placed,
                       size_t *nplaced)
{
    size_t i, j;

    fputs("<g clip-path=\"url(#area)\" fill=\"none\" stroke-width=\"1.6\">\n",
          out);
    for (i = 0; i < f->p->ns; i++) {
        const series *s = &f->p->s[i];
        clipper cx = {0, BAND_L, BAND_R, 0, 0.0, 0.0, NULL, NULL};
        clipper cy = {1, BAND_T, BAND_B, 0, 0.0, 0.0, NULL, NULL};
        cx.out = out;
        cy.next = &cx;
        fprintf(out, "<polyline stroke=\"%s\" points=\"", palette[i % PALETTE]);
        for (j = 0; j < s->n; j++)
            if (point_ok(f, s, j))
                clip_point(&cy, px(f, s->x[j]), py(f, s->y[j]));
        if (!f->p->exact) {
            fputs("\"/>\n", out);
            continue;
        }
        fputs("\"><title>", out);
        put_escaped(out, s->name);
        fputs("</title><desc>", out);
        for (j = 0; j < s->n; j++)
            fprintf(out, "%s%.17g,%.17g", j ? " " : "", s->x[j], s->y[j]);
        fputs("</desc></polyline>\n", out);
    }
    fputs("</g>\n<g clip-path=\"url(#area)\">\n", out);
    for (i = 0; i < f->p->ns; i++) {
        const series *s = &f->p->s[i];
        for (j = 0; j < s->n; j++)
            if (point_ok(f, s, j) && marked(f, j) &&
                in_band(px(f, s->x[j]), py(f, s->y[j])))
                put_marker(out, (int)(i % SHAPES), palette[i % PALETTE],
                           px(f, s->x[j]), py(f, s->y[j]));
    }
    fputs("</g>\n", out);
    /* Labels after every marker, so that no marker covers one. */
    for (i = 0; i < f->p->ns; i++) {
        const series *s = &f->p->s[i];
        for (j = 0; s->labels && j < s->n; j++)
            if (s->labels[j] && s->labels[j][0] && point_ok(f, s, j))
                put_point_label(out, placed, nplaced, palette[i % PALETTE],
                                px(f, s->x[j]), py(f, s->y[j]), s->labels[j]);
    }
}

static void put_reflines(FILE *out, const frame *f)
{
    size_t i;

    fputs("<g clip-path=\"url(#area)\" stroke=\"#555\" stroke-width=\"1\">\n",
          out);
    for (i = 0; i < f->p->nr; i++) {
        const refline *r = &f->p->r[i];
        if (r->axis == SVG_Y)
            fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                         "stroke-dasharray=\"%s\"/>\n",
                    AREA_L, clamp_band(py(f, r->value), BAND_T, BAND_B), AREA_R,
                    clamp_band(py(f, r->value), BAND_T, BAND_B),
                    dashes[i % DASHES]);
        else
            fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                         "stroke-dasharray=\"%s\"/>\n",
                    clamp_band(px(f, r->value), BAND_L, BAND_R), AREA_T,
                    clamp_band(px(f, r->value), BAND_L, BAND_R), AREA_B,
                    dashes[i % DASHES]);
    }
    fputs("</g>\n", out);
}

static void put_legend(FILE *out, const frame *f)
{
    double y = AREA_T + 12.0;
    size_t i;

    fprintf(out, "<g font-size=\"12\">\n");
    for (i = 0; i < f->p->ns; i++, y += 20.0) {
        const char *colour = palette[i % PALETTE];
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                     "stroke=\"%s\" stroke-width=\"1.6\"/>\n",
                LEGEND_X, y, LEGEND_X + 24.0, y, colour);
        if (f->p->marker_every > 0)
            put_marker(out, (int)(i % SHAPES), colour, LEGEND_X + 12.0, y);
        put_text(out, LEGEND_X + 32.0, y + 4.0, "", f->p->s[i].name);
    }
    for (i = 0; i < f->p->nr; i++, y += 20.0) {
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" "
                     "stroke=\"#555\" stroke-dasharray=\"%s\"/>\n",
                LEGEND_X, y, LEGEND_X + 24.0, y, dashes[i % DASHES]);
        put_text(out, LEGEND_X + 32.0, y + 4.0, "", f->p->r[i].label);
    }
    y += 8.0; /* the notes a little apart from the entries */
    for (i = 0; i < f->p->nnotes; i++, y += 16.0)
        put_text(out, LEGEND_X, y + 4.0, "font-size=\"11\" fill=\"#333\"",
                 f->p->notes[i]);
    fputs("</g>\n", out);
}

int svg_plot_write(const svg_plot *p, FILE *out)
{
    frame f;
    box *placed = malloc(sizeof *placed * MAX_LABELS);
    size_t nplaced = 0;

    f.p = p;
    find_range(p, SVG_X, &f.lo[0], &f.hi[0]);
    find_range(p, SVG_Y, &f.lo[1], &f.hi[1]);
    fprintf(out,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
            "width=\"%.0f\" height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" "
            "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n",
            PAGE_W, PAGE_H, PAGE_W, PAGE_H);
    if (p->title) {
        fputs("<title>", out);
        put_escaped(out, p->title);
        fputs("</title>\n", out);
    }
    fprintf(out,
            "<defs><clipPath id=\"area\"><rect x=\"%.2f\" y=\"%.2f\" "
            "width=\"%.2f\" height=\"%.2f\"/></clipPath></defs>\n"
            "<rect x=\"0\" y=\"0\" width=\"%.0f\" height=\"%.0f\" "
            "fill=\"#fff\"/>\n",
            AREA_L - 6.0, AREA_T - 6.0, AREA_R - AREA_L + 12.0,
            AREA_B - AREA_T + 12.0, PAGE_W, PAGE_H);
    put_axis_ticks(out, &f, SVG_X);
    put_axis_ticks(out, &f, SVG_Y);
    fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" "
                 "fill=\"none\" stroke=\"#000\"/>\n",
            AREA_L, AREA_T, AREA_R - AREA_L, AREA_B - AREA_T);
    put_reflines(out, &f);
    if (placed)
        put_series(out, &f, placed, &nplaced);
    if (p->title)
        put_text(out, (AREA_L + AREA_R) / 2, 30.0,
                 "text-anchor=\"middle\" font-size=\"16\"", p->title);
    if (p->ax[SVG_X].label)
        put_text(out, (AREA_L + AREA_R) / 2, AREA_B + 48.0,
                 "text-anchor=\"middle\" font-size=\"14\"",
                 p->ax[SVG_X].label);
    if (p->ax[SVG_Y].label) {
        fprintf(out, "<text transform=\"translate(24 %.2f) rotate(-90)\" "
                     "text-anchor=\"middle\" font-size=\"14\">",
                (AREA_T + AREA_B) / 2);
        put_escaped(out, p->ax[SVG_Y].label);
        fputs("</text>\n", out);
    }
    put_legend(out, &f);
    fputs("</svg>\n", out);
    free(placed);
    if (!placed) {
        errno = ENOMEM;
        return -1;
    }
    return fflush(out) != 0 || ferror(out) ? -1 : 0;
}

/* ------------------------------------------------------------------ */
/* The file.                                                           */
/* ------------------------------------------------------------------ */

/* The file goes through the io layer's atomic writer (atomic_file.h), the
 * project's only temp+rename writer: a temporary beside path, renamed over
 * it once complete and removed on any failure, and a target that is not a
 * regular file refused. Like every other output it is not fsynced (see
 * tsb_safe_commit: the rename makes the file appear whole or not at all to
 * every process, which is what svg.h promises; durability across a power
 * failure is the file system's). No signal handler knows the temporary:
 * signals only set a flag (signals.c), and a write they interrupt fails
 * here, which removes it. */
int svg_plot_save(const svg_plot *p, const char *path, char *why,
                  size_t why_len)
{
    tsb_safe_file f;
    tsb_diag diag;
    tsb_status st;

    if (why && why_len)
        why[0] = '\0';
    diag.message[0] = '\0';
    st = tsb_safe_open(&f, path, &diag);
    if (st == TSB_OK) {
        errno = 0;
        if (svg_plot_write(p, f.fp) != 0) {
            char text[128];
            int e = errno ? errno : EIO;
            tsb_safe_abort(&f);
            tsb_diag_set(&diag, "cannot write '%s': %s", path,
                         tsb_errno_text(e, text, sizeof text));
            st = TSB_ERR_IO;
        } else {
            st = tsb_safe_commit(&f, &diag);
        }
    }
    if (st == TSB_OK)
        return 0;
    if (why && why_len) {
        char text[128];
        if (diag.message[0])
            snprintf(why, why_len, "%s", diag.message);
        else /* memory (or a NULL path): the writer says nothing */
            snprintf(why, why_len, "cannot write '%s': %s",
                     path ? path : "(null)",
                     tsb_errno_text(ENOMEM, text, sizeof text));
    }
    return -1;
}
