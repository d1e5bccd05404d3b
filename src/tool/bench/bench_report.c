/* bench_report.c - "tsbrdf bench": the references text and the plot of the bench. */
#include "bench.h"
#include "reference.h"

#include "args.h"
#include "numbers.h"
#include "options.h"
#include "signals.h"
#include "svg.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* ------------------------------------------------------------------ */
/* References, plot, command.                                          */
/* ------------------------------------------------------------------ */

/* "  head: text", wrapped at 78 columns, the lines after the first
 * indented by 4. */
static void put_wrapped(const char *head, const char *text)
{
    const int width = 78, indent = 4;
    int col = printf("  %s:", head);

    while (*text) {
        size_t len;
        while (*text == ' ')
            text++;
        len = strcspn(text, " ");
        if (len == 0)
            break;
        if (col + 1 + (int)len > width && col > indent) {
            printf("\n%*s", indent, "");
            col = indent;
        } else {
            putchar(' ');
            col++;
        }
        col += printf("%.*s", (int)len, text);
        text += len;
    }
    putchar('\n');
}

static int has_task(const bench *b, const char *task)
{
    size_t i;
    for (i = 0; i < b->nrows; i++)
        if (strcmp(b->rows[i].task, task) == 0)
            return 1;
    return 0;
}

void bench_put_references(const bench *b)
{
    const bench_plan *p = b->plan;
    char t[1024];

    printf("\nreferences:\n");
    snprintf(t, sizeof t,
             "%ld direction pairs: w_i and w_o independently uniform in solid "
             "angle over the upper hemisphere (cos theta uniform in [0, 1), "
             "phi uniform in [0, 2 pi)), splitmix64 seed %u, turned into paper "
             "angles by tsb_angles_from_vectors. Every error is |value - "
             "reference| / reference over the points and channels where the "
             "reference is > 0: max and root mean square.",
             p->eval_pairs, BENCH_SEED);
    put_wrapped("pairs", t);
    if (has_task(b, "G"))
        put_wrapped("G", "tsb_g_over_cos_deg (G / cos theta) along the paper "
                         "and the vector path, one thread, seconds per 10^6 "
                         "calls; reference: the long double paper path "
                         "(tsb_g_over_cos_reference_deg) at the same pairs.");
    if (has_task(b, "rho"))
        put_wrapped("rho", "tsb_eval_deg with the model's path set to paper "
                           "or vector, one thread, seconds per 10^6 calls; "
                           "reference: the long double paper path "
                           "(tsb_eval_reference_deg), per channel, at the "
                           "same pairs.");
    snprintf(t, sizeof t,
             "tsb_merl_bake in memory at the bin centre or with ssN (N^3 "
             "stratified points per bin), OpenMP's default threads, seconds "
             "of the bake alone; bytes: the file tsb_merl_write made of it "
             "(stat). Reference: the analytic BRDF tsb_eval(w_i, w_o) at the "
             "first %ld pairs, against what MERL's nearest-bin reader returns "
             "(tsb_merl_lookup, std coordinates theta = acos(z), phi = "
             "atan2(y, x), radians). Rows 'points' bake with --horizon points, "
             "the rule before: there a max of 1 is a reader getting 0 where "
             "the BRDF is not, a pair just above the horizon in a bin whose "
             "sample points all lie below it; the default fills such bins "
             "with the mean over their part above the horizon.",
             p->merl_pairs);
    put_wrapped("merl-lookup", t);
    snprintf(t, sizeof t,
             "the same bakes; reference: the bin mean, 16^3 stratified "
             "(tsb_merl_sample_dirs with n = 16 at every sub-bin centre: "
             "4096 tsb_eval per bin, the mean over those above the horizon "
             "as the default bake defines a bin), vs stored value times scale, at %d bins drawn uniformly "
             "from all %d (splitmix64 seed %u); %d of them have a mean > 0.",
             p->merl_bins, TSB_MERL_CELLS, BENCH_SEED + 1u, b->bins_used);
    put_wrapped("merl-binmean", t);
    snprintf(t, sizeof t,
             "tsb_merl_write of the last table to %s (temporary, then "
             "rename, as the library writes), not included in the bake rows; "
             "merl-threads: the bake per thread count tN and level, times "
             "only.",
             b->tmp_base);
    put_wrapped("merl-write", t);
    snprintf(t, sizeof t,
             "tsb_lobes_write of psi = 10, 45, 60, 75 deg (4 parts), N x N, "
             "OpenMP's default threads; bytes: the file. Reference: tsb_eval "
             "at the exact half vector h = (u, v, sqrt(1 - u^2 - v^2)), "
             "w_o = 2 (w_i . h) h - w_i, vs bilinear interpolation between "
             "the pixel centres of the image (tsb_lobe_pixel, values rounded "
             "to float, or to half for lobes-pixel half), at %ld points per "
             "psi: (u, v) uniform in the unit disk (r = sqrt(U), angle 2 pi "
             "V, splitmix64 seed %u), drawn again unless the 4 pixels around "
             "it are all in the disk with A = 1. lobes-pixel and "
             "lobes-compression use N = %d; compression is lossless, so it "
             "has no error.",
             p->lobe_points, BENCH_SEED + 2u, p->lobe_size);
    put_wrapped("lobes-*", t);
    snprintf(t, sizeof t,
             "tsb_albedo_deg at psi = %g deg with N Gauss-Legendre points per "
             "axis, one thread; reference: the same with N = %d (the "
             "converged value), total albedo per channel.",
             BENCH_ALBEDO_PSI, p->albedo_ref);
    put_wrapped("albedo", t);
    snprintf(t, sizeof t,
             "the material with every effect on (the reference), then with "
             "fresnel, masking or diffuse off: effects-merl the centre bake, "
             "error per cell and channel vs the all-on table; effects-lobes "
             "the lobes write at N = %d, error per pixel and channel vs the "
             "all-on image (tsb_lobe_pixel). The error is what leaving the "
             "effect out changes.",
             p->lobe_size);
    put_wrapped("effects-*", t);
    if (has_task(b, "rgl-bake"))
        put_wrapped("rgl-bake", "tsb_rgl_bake_file of an RGL .bsdf file at "
                                "the default 64 theta_i nodes x a 160 x 160 "
                                "grid, OpenMP's default threads, seconds of "
                                "the whole bake and write; bytes: the file. "
                                "No error: what a reader makes of the file is "
                                "measured against Mitsuba 3 in "
                                "docs/performance.md.");
    if (has_task(b, "batch"))
        put_wrapped("batch", "what a renderer calls per sample, one thread, at "
                             "the merl-lookup pairs: the careful path alone "
                             "(tsb_eval before its fast path), tsb_eval pair "
                             "by pair, tsb_eval_n over all of them and "
                             "tsb_eval_soa over all of them as structure of "
                             "arrays (max and rms relative error against the "
                             "careful path), "
                             "tsb_sample_dir sample by sample and "
                             "tsb_sample_dir_n over all of them (u from "
                             "splitmix64); seconds per 10^6 calls.");
}

/* The tasks that have errors, in table order, each one series. */
int bench_write_plot(bench *b, const char *material)
{
    const char *tasks[BENCH_MAX_ROWS];
    double x[BENCH_MAX_ROWS], y[BENCH_MAX_ROWS];
    const char *labels[BENCH_MAX_ROWS];
    char title[160], why[600];
    size_t nt = 0, i, j;
    svg_plot *plot;
    int bad = 0;

    snprintf(title, sizeof title,
             "tsbrdf bench: error against time (%s)", material);
    plot = svg_plot_begin(title, "seconds", SVG_LOG, "max relative error",
                          SVG_LOG);
    if (!plot)
        return bench_failed(b, "--plot", TSB_ERR_NOMEM, NULL);
    for (i = 0; i < b->nrows; i++) {
        for (j = 0; j < nt && strcmp(tasks[j], b->rows[i].task) != 0; j++)
            ;
        if (j == nt && !isnan(b->rows[i].max_err))
            tasks[nt++] = b->rows[i].task;
    }
    for (j = 0; j < nt && !bad; j++) {
        char name[64];
        size_t n = 0;
        for (i = 0; i < b->nrows; i++) {
            if (strcmp(b->rows[i].task, tasks[j]) != 0 ||
                isnan(b->rows[i].max_err))
                continue;
            x[n] = b->rows[i].seconds;
            y[n] = b->rows[i].max_err;
            labels[n++] = b->rows[i].setting;
        }
        snprintf(name, sizeof name, "%s%s", tasks[j],
                 strcmp(tasks[j], "G") == 0 || strcmp(tasks[j], "rho") == 0
                     ? " (s per 10^6 calls)"
                     : "");
        bad = svg_plot_add_series(plot, name, n, x, y, labels) != 0;
    }
    if (!bad)
        bad = svg_plot_add_hline(plot, DBL_EPSILON, "DBL_EPSILON") != 0 ||
              svg_plot_add_hline(plot, 0x1p-11, "half: 2^-11") != 0;
    if (bad) {
        svg_plot_free(plot);
        return bench_failed(b, "--plot", TSB_ERR_NOMEM, NULL);
    }
    bad = svg_plot_save(plot, b->plan->plot, why, sizeof why);
    svg_plot_free(plot);
    if (bad) {
        cli_error(b->cmd, "--plot: %s", why);
        return CLI_FAIL;
    }
    return CLI_OK;
}

/* Before a long run: can --plot's file be made where it is asked for?
 * (The save itself still reports any failure at the end.) */
int bench_plot_target_ok(const char *cmd, const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir;
    struct stat st;
    int ok;

    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        cli_error(cmd, "--plot: cannot replace '%s': %s", CLI_Q(path),
                  S_ISDIR(st.st_mode) ? strerror(EISDIR)
                                      : "not a regular file");
        return 0;
    }
    if (!slash) {
        dir = malloc(2);
        if (dir)
            strcpy(dir, ".");
    } else {
        size_t n = slash == path ? 1 : (size_t)(slash - path);
        dir = malloc(n + 1);
        if (dir) {
            memcpy(dir, path, n);
            dir[n] = '\0';
        }
    }
    if (!dir) {
        cli_error(cmd, "--plot: out of memory");
        return 0;
    }
    errno = 0;
    ok = stat(dir, &st) == 0 && S_ISDIR(st.st_mode) &&
         access(dir, W_OK | X_OK) == 0;
    if (!ok)
        cli_error(cmd, "--plot: cannot write in '%s': %s", CLI_Q(dir),
                  strerror(errno ? errno : ENOTDIR));
    free(dir);
    return ok;
}

