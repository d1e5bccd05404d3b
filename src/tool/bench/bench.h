/* bench.h - what the files of "tsbrdf bench" share (cmd_bench.c is the
 * command; bench_run.c the rows, timing and temporary files; bench_paths.c,
 * bench_merl.c, bench_lobes.c, bench_effects.c, bench_rgl.c, bench_batch.c the tasks; bench_report.c
 * the references text and the plot). */
#ifndef TSB_CLI_BENCH_H
#define TSB_CLI_BENCH_H

#include "cli.h"
#include "rng.h"
#include "progress.h"

#include <tsbrdf.h>

#include <stddef.h>
#include <stdint.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define BENCH_LIST_MAX 16
#define BENCH_REPEAT_MAX 1000
#define BENCH_SEED 1967u         /* the paper's year; pairs use it, bins */
#define BENCH_BIN_SUB 16         /* +1, lobe points +2                    */
#define BENCH_ALBEDO_PSI 45.0
#define BENCH_LOBE_PSI_COUNT 4

/* Points between two looks at the signal flag. */
#define BENCH_CHECK_EVERY 4096

/* The lobes' incidence angles: tsbrdf lobes' default (the paper's Fig. 2). */
extern const double bench_lobe_psi[BENCH_LOBE_PSI_COUNT];

typedef cli_rng rng; /* rng.h */

typedef struct err_acc {
    double max, sum2;
    long long n;
} err_acc;

typedef struct bench_plan {
    int threads[BENCH_LIST_MAX], nthreads;
    int supersample[BENCH_LIST_MAX], nsupersample;
    int repeat, csv, quick;
    const char *plot;
    long eval_pairs;     /* G and rho                                */
    long merl_pairs;     /* the first of them, for merl-lookup       */
    int merl_bins;       /* merl-binmean                             */
    int lobe_sizes[4], nlobe_sizes;
    int lobe_size;       /* lobes-pixel, -compression, effects-lobes  */
    long lobe_points;    /* bilinear error points per psi            */
    int albedo_max, albedo_ref;
} bench_plan;

typedef struct bench_row {
    const char *task;
    char setting[32];
    double seconds;          /* NaN: empty */
    long long bytes;         /* < 0: empty */
    double max_err, rms_err; /* NaN: empty */
} bench_row;

typedef struct bench {
    const char *cmd;
    const bench_plan *plan;
    tsb_model model;  /* the material, vector path */
    tsb_model paper;  /* the same, paper path      */
    char *dir;        /* the temporary directory, NULL until made */
    char *merl_path, *lobes_path;
    double *times;    /* plan->repeat timings      */
    bench_row *rows;
    size_t nrows, printed;
    int out_errno;    /* errno of the first failed write to stdout, 0 */
    int bins_used;    /* merl-binmean bins with a mean > 0 */
    const char *tmp_base;
    cli_progress *progress;  /* by rows: rows_done of rows_total        */
    int rows_done, rows_total;
} bench;

#define BENCH_MAX_ROWS 512 /* 16 x 16 merl-threads rows and all the others */
typedef struct paper_pair {
    double psi, theta, phi; /* degrees */
} paper_pair;

typedef struct merl_bin {
    size_t cell;                /* phi_d + 180 (theta_d + 90 theta_h) */
    double mean[TSB_CHANNELS];
} merl_bin;


double bench_now(void);
double bench_median(double *v, int n);
tsb_vec3 bench_rng_hemisphere(rng *r);
void bench_err_add(err_acc *e, double value, long double ref);
void bench_set_errors(bench_row *r, const err_acc *e);
void bench_advance(bench *b, int n);
void bench_flush_rows(bench *b);

/* fflush(stdout), keeping in b->out_errno the errno of the first flush
 * that failed (the run goes on; it fails at the end with one message). */
void bench_flush_stdout(bench *b);
void bench_put_row(bench *b, const char *task, const char *setting,
                   double seconds, long long bytes, const err_acc *e);
int bench_failed(const bench *b, const char *what, tsb_status st,
                 const tsb_diag *diag);
int bench_stopped(void);
long long bench_file_bytes(const char *path);
int bench_make_dir(bench *b);
int bench_remove_dir(bench *b);
paper_pair *bench_draw_pairs(long count, tsb_vec3 *wi, tsb_vec3 *wo,
                             long nvec);
int bench_task_paths(bench *b, const paper_pair *p, int rho);
int bench_time_bake(bench *b, const tsb_model *m, int threads, int n,
                    tsb_horizon horizon, double *table, double *seconds);
int bench_task_merl(bench *b, const tsb_vec3 *wi, const tsb_vec3 *wo);
int bench_lobe_image(const tsb_model *m, double psi, int size,
                     double (*store)(double), double *img);
int bench_lobes_measure(bench *b, const tsb_model *m, int size,
                        tsb_exr_pixel pixel, tsb_exr_compression compression,
                        double *seconds, long long *bytes);
int bench_task_lobes(bench *b);
int bench_task_albedo(bench *b);
int bench_task_effects_merl(bench *b);
int bench_task_effects_lobes(bench *b);
int bench_task_rgl(bench *b);
int bench_task_batch(bench *b, const tsb_vec3 *wi, const tsb_vec3 *wo);
void bench_put_references(const bench *b);
int bench_write_plot(bench *b, const char *material);
int bench_plot_target_ok(const char *cmd, const char *path);

#endif
