/* svg.h - a small line-plot writer: one self-contained SVG file with a
 * title, two axes (linear or log10) with ticks, labels and a light grid,
 * any number of series of (x, y) points drawn as a polyline with markers
 * (each point optionally labelled with a short text), dashed reference
 * lines, a legend and notes under it. Used by "tsbrdf bench" (error
 * against time) and "tsbrdf plot" (the paper's figures).
 *
 * The output is well-formed XML: every text is escaped (& < > " '), every
 * series is exactly one <polyline> (axes, ticks and reference lines are
 * <line>, markers <circle>, <rect> or <polygon>), and its legend entry one
 * <text>. Points that cannot be drawn (NaN or infinite, or <= 0 on a log
 * axis) are left out of the line and of the automatic range.
 *
 * Use: svg_plot_begin, then any number of svg_plot_add_* calls, then
 * svg_plot_write (to a stream) or svg_plot_save (to a file, atomically),
 * then svg_plot_free. Every function that takes strings or arrays copies
 * them. Nothing here prints diagnostics. */
#ifndef TSB_CLI_SVG_H
#define TSB_CLI_SVG_H

#include <stddef.h>
#include <stdio.h>

typedef enum svg_scale {
    SVG_LINEAR = 0, /* ticks at 1, 2 or 5 times a power of ten          */
    SVG_LOG = 1     /* log10; ticks at the powers of ten, labelled 10^k */
} svg_scale;

typedef enum svg_axis { SVG_X = 0, SVG_Y = 1 } svg_axis;

/* The narrowest range a linear axis spans (hi - lo), so that its tick
 * step, a tenth of it or more, is a normal double whose multiples print
 * as short distinct labels (1e-300, 2e-300, ...). A fixed range narrower
 * than this is refused; an automatic one is widened to it. */
#define SVG_MIN_SPAN 1e-300

typedef struct svg_plot svg_plot;

/* A new, empty plot, or NULL when memory is short. Any text may be NULL
 * (nothing is drawn for it). */
svg_plot *svg_plot_begin(const char *title, const char *x_label,
                         svg_scale x_scale, const char *y_label,
                         svg_scale y_scale);

/* Fixes the range of one axis (lo < hi, both > 0 on a log axis) instead of
 * the automatic one, which spans every drawable point and reference line
 * (widened to whole decades on a log axis, to whole ticks on a linear
 * one). Points outside are clipped. Returns 0, or -1 for a bad range
 * (on a linear axis, one narrower than SVG_MIN_SPAN). */
int svg_plot_set_range(svg_plot *p, svg_axis axis, double lo, double hi);

/* Makes the automatic range of a linear axis reach v too (a plot that
 * must start at 0, say). Returns 0, or -1 when v cannot be drawn. */
int svg_plot_include(svg_plot *p, svg_axis axis, double v);

/* Major ticks of a linear axis at the multiples of step (> 0) instead of
 * about 5 nice steps; the automatic range is then widened to whole steps.
 * Returns 0, or -1 for a bad step or a log axis. */
int svg_plot_set_step(svg_plot *p, svg_axis axis, double step);

/* Markers on every k-th point of each series only, from the first (k = 0:
 * none, in the legend neither); the default, k = 1, marks every point. */
void svg_plot_set_markers(svg_plot *p, size_t every);

/* With on != 0, each series' <polyline> holds a <title> child with its
 * name (a browser shows it on hover) and a <desc> child with all its points
 * as space-separated "x,y" pairs printed with %.17g, so that a reader gets
 * the plotted doubles back exactly. Off by default (an empty element). */
void svg_plot_set_exact(svg_plot *p, int on);

/* A line of text under the legend (parameters, say), in the order added.
 * Returns 0, or -1 when memory is short. */
int svg_plot_add_note(svg_plot *p, const char *text);

/* Adds a series named name (its legend text) of n points; labels may be
 * NULL, or hold n texts (each may be NULL) drawn small beside the points,
 * skipping a label that would overlap another. Colours and marker shapes
 * go round a palette of 10 colours and 4 shapes. Returns 0, or -1 when
 * memory is short. */
int svg_plot_add_series(svg_plot *p, const char *name, size_t n,
                        const double *x, const double *y,
                        const char *const *labels);

/* A dashed horizontal (add_hline: at y) or vertical (add_vline: at x)
 * reference line across the plot, with label in the legend (may be NULL).
 * Returns 0, or -1 when memory is short or the value cannot be drawn. */
int svg_plot_add_hline(svg_plot *p, double y, const char *label);
int svg_plot_add_vline(svg_plot *p, double x, const char *label);

/* Writes the whole document to out. Returns 0, or -1 if a write failed
 * (errno as the stream left it). */
int svg_plot_write(const svg_plot *p, FILE *out);

/* Writes the document to a temporary file beside path (path.tmp.XXXXXX,
 * mode 0644 less the umask) and renames it over path once complete, with
 * the io layer's writer (tsb_safe_file, atomic_file.h; no fsync): on
 * failure nothing is left and a file at path is unchanged; a path that is
 * a directory or a device is refused.
 * Returns 0, or -1 with why (if not NULL) filled as "cannot create
 * 'path.tmp.x1Y2z3': Permission denied". */
int svg_plot_save(const svg_plot *p, const char *path, char *why,
                  size_t why_len);

/* Frees the plot (NULL is fine). */
void svg_plot_free(svg_plot *p);

#endif
