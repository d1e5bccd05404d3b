/* batch_speed.c - evaluations per second on one thread: the careful path
 * alone (tsb_eval_careful: what tsb_eval was before its fast path), tsb_eval
 * pair by pair, tsb_eval_n in one call, tsb_sample_dir sample by sample and
 * tsb_sample_dir_n in one call, on 10^6 random
 * pairs (both directions uniform over the upper hemisphere) for paper-al
 * and gold. A program, not a test: it measures and asserts nothing. Rows
 * run interleaved in rounds; it prints the medians over the rounds of
 * millions per second of wall time and of the thread's CPU time (the
 * latter is what matters on a loaded machine), and of each row's CPU rate
 * over tsb_eval's in the same round.
 *     batch_speed [pairs [rounds]]  */
#include <tsbrdf.h>
#include "core.h" /* tsb_eval_careful */

#include "bench_pairs.h"

#include <stdio.h>

/* tsb_sample_dir_n's outputs */
static tsb_vec3 *sampled;
static double *pdfs;

#define ROUNDS_MAX 99
#define WHATS 5
#define ROWS (2 * WHATS) /* what x material */
static const char *whats[WHATS] = { "careful", "eval", "eval_n", "sample", "sample_n" };

/* One timed run of row `what` for model m: millions per second of wall
 * and of CPU time into *wall, *cpu; the checksum into *sink. */
static void run(int what, const tsb_model *m, size_t n, const tsb_vec3 *wi,
                const tsb_vec3 *wo, double (*u)[3], double *rho, double *wall,
                double *cpu, double *sink)
{
    double sum = 0.0;
    stamp t0 = now(), t1;
    if (what == 0 || what == 1) {
        for (size_t j = 0; j < n; ++j) {
            if (what == 0)
                tsb_eval_careful(m, wi[j], wo[j], rho + 3 * j);
            else
                tsb_eval(m, wi[j], wo[j], rho + 3 * j);
            sum += rho[3 * j];
        }
        t1 = now();
    } else if (what == 2) {
        tsb_eval_n(m, n, wi, wo, rho);
        t1 = now(); /* the checksum after the call is not its time */
        for (size_t j = 0; j < n; ++j) sum += rho[3 * j];
    } else if (what == 3) {
        for (size_t j = 0; j < n; ++j) {
            tsb_vec3 o;
            double pdf, r[3];
            tsb_sample_dir(m, wi[j], u[j][0], u[j][1], u[j][2], &o, &pdf, r);
            sum += r[0] * o.z / pdf;
        }
        t1 = now();
    } else {
        tsb_sample_dir_n(m, n, wi, &u[0][0], sampled, pdfs, rho);
        t1 = now();
        for (size_t j = 0; j < n; ++j) sum += rho[3 * j] * sampled[j].z / pdfs[j];
    }
    *wall = n / (t1.wall - t0.wall) * 1e-6;
    *cpu = n / (t1.cpu - t0.cpu) * 1e-6;
    *sink = sum;
}

int main(int argc, char **argv)
{
    size_t n = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 1000000;
    int rounds = argc > 2 ? atoi(argv[2]) : 7;
    if (n < 1 || rounds < 1 || rounds > ROUNDS_MAX) {
        fprintf(stderr, "usage: batch_speed [pairs [rounds (1-%d)]]\n", ROUNDS_MAX);
        return 2;
    }
    tsb_vec3 *wi = malloc(n * sizeof *wi), *wo = malloc(n * sizeof *wo);
    double *rho = malloc(3 * n * sizeof *rho), (*u)[3] = malloc(n * sizeof *u);
    sampled = malloc(n * sizeof *sampled);
    pdfs = malloc(n * sizeof *pdfs);
    if (!wi || !wo || !rho || !u || !sampled || !pdfs) return 1;
    for (size_t j = 0; j < n; ++j) {
        wi[j] = dir();
        wo[j] = dir();
        u[j][0] = unit(); u[j][1] = unit(); u[j][2] = unit();
    }
    const char *mats[2] = { "paper-al", "gold" };
    tsb_model models[2];
    for (int mi = 0; mi < 2; ++mi) {
        tsb_material mat;
        if (tsb_preset_material(tsb_preset_find(mats[mi]), &mat) != TSB_OK ||
            tsb_model_init(&models[mi], &mat, TSB_PATH_VECTOR) != TSB_OK) return 1;
    }
    /* rounds of every row, interleaved, so that a change of the machine's
     * load reaches every row alike; medians over the rounds */
    static double wall[ROWS][ROUNDS_MAX], cpu[ROWS][ROUNDS_MAX], ratio[ROWS][ROUNDS_MAX];
    double sink[ROWS];
    for (int r = 0; r < rounds; ++r)
        for (int row = 0; row < ROWS; ++row) {
            run(row % WHATS, &models[row / WHATS], n, wi, wo, u, rho, &wall[row][r],
                &cpu[row][r], &sink[row]);
            if (row % WHATS == WHATS - 1)
                for (int k = row - (WHATS - 1); k <= row; ++k)
                    ratio[k][r] = cpu[k][r] / cpu[row - (WHATS - 2)][r]; /* over eval */
        }
    printf("%zu random pairs, one thread, medians of %d rounds (M/s)\n", n, rounds);
    printf("%-8s %-9s %8s %8s %10s  %s\n", "what", "material", "wall", "cpu",
           "cpu/eval", "checksum");
    for (int row = 0; row < ROWS; ++row)
        printf("%-8s %-9s %8.2f %8.2f %10.2f  %.6g\n", whats[row % WHATS],
               mats[row / WHATS], median(wall[row], rounds), median(cpu[row], rounds),
               median(ratio[row], rounds), sink[row]);
    free(wi); free(wo); free(rho); free(u); free(sampled); free(pdfs);
    return 0;
}
