/* rgl_bake.c - the C side of tests/io/rgl_mitsuba.py (until `tsbrdf bake
 * --format rgl` exists), and the side-by-side timing of the RGL and MERL
 * bakes:
 *
 *   rgl_bake list                      the materials, one a line
 *   rgl_bake bake MATERIAL PATH [T N THREADS]
 *   rgl_bake eval MATERIAL < pairs > values
 *       pairs: little-endian float64 (light x y z, viewer x y z) each;
 *       values: float64 f cos(theta_light) per channel R, G, B (0 below
 *       the horizon), from tsb_eval
 *   rgl_bake time MATERIAL DIR [REPS]  median wall clock of
 *       tsb_rgl_bake_file (defaults) and tsb_merl_bake_file into DIR
 *
 * MATERIAL is a preset name, "sharp" (gold with c = 0.5 per degree) or
 * "broad" (paper-al with c = 0.02 per degree). */
#include <tsbrdf.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static int material(const char *name, tsb_model *model)
{
    const char *base = name;
    double c = -1.0;
    if (strcmp(name, "sharp") == 0) {
        base = "gold";
        c = 0.5;
    } else if (strcmp(name, "broad") == 0) {
        base = "paper-al";
        c = 0.02;
    }
    const tsb_preset *p = tsb_preset_find(base);
    tsb_material m;
    if (!p || tsb_preset_material(p, &m) != TSB_OK) {
        fprintf(stderr, "rgl_bake: unknown material '%s'\n", name);
        return 0;
    }
    if (c >= 0.0) {
        m.c = c;
        if (tsb_material_set_specular(&m, p->spec_mode, p->spec_value) != TSB_OK)
            return 0;
    }
    return tsb_model_init(model, &m, TSB_PATH_VECTOR) == TSB_OK;
}

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

int main(int argc, char **argv)
{
    tsb_model model;
    tsb_diag diag;
    if (argc == 2 && strcmp(argv[1], "list") == 0) {
        for (size_t i = 0; i < tsb_preset_count(); ++i)
            printf("%s\n", tsb_preset_at(i)->name);
        printf("sharp\nbroad\n");
        return 0;
    }
    if (argc >= 4 && strcmp(argv[1], "bake") == 0) {
        tsb_rgl_options opt;
        memset(&opt, 0, sizeof opt);
        if (argc >= 5) opt.theta_count = atoi(argv[4]);
        if (argc >= 6) opt.grid = atoi(argv[5]);
        if (argc >= 7) opt.threads = atoi(argv[6]);
        if (!material(argv[2], &model)) return 1;
        tsb_status st = tsb_rgl_bake_file(&model, &opt, argv[3], &diag);
        if (st != TSB_OK) {
            fprintf(stderr, "rgl_bake: %s: %s\n", tsb_strerror(st), diag.message);
            return 1;
        }
        return 0;
    }
    if (argc == 3 && strcmp(argv[1], "eval") == 0) {
        if (!material(argv[2], &model)) return 1;
        double in[6];
        while (fread(in, sizeof in, 1, stdin) == 1) {
            tsb_vec3 l = { in[0], in[1], in[2] }, v = { in[3], in[4], in[5] };
            double rho[3] = { 0.0, 0.0, 0.0 }, out[3];
            if (tsb_eval(&model, l, v, rho) != TSB_OK && rho[0] == 0.0)
                rho[0] = rho[1] = rho[2] = 0.0;
            double len = l.x * l.x + l.y * l.y + l.z * l.z;
            double cos_l = len > 0.0 ? l.z / sqrt(len) : 0.0;
            for (int c = 0; c < 3; ++c) out[c] = cos_l > 0.0 ? rho[c] * cos_l : 0.0;
            if (fwrite(out, sizeof out, 1, stdout) != 1) return 1;
        }
        return 0;
    }
    if (argc >= 4 && strcmp(argv[1], "time") == 0) {
        int reps = argc >= 5 ? atoi(argv[4]) : 11;
        if (reps < 1 || reps > 1000 || !material(argv[2], &model)) return 1;
        char rgl[4096], merl[4096];
        snprintf(rgl, sizeof rgl, "%s/time.bsdf", argv[3]);
        snprintf(merl, sizeof merl, "%s/time.binary", argv[3]);
        double *tr = malloc(sizeof *tr * (size_t)reps);
        double *tm = malloc(sizeof *tm * (size_t)reps);
        double *cr = malloc(sizeof *cr * (size_t)reps);
        double *cm = malloc(sizeof *cm * (size_t)reps);
        if (!tr || !tm || !cr || !cm) return 1;
        for (int r = 0; r < reps; ++r) { /* interleaved: same machine load */
            double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
            if (tsb_rgl_bake_file(&model, NULL, rgl, &diag) != TSB_OK) return 1;
            double t1 = clock_s(CLOCK_MONOTONIC), c1 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
            if (tsb_merl_bake_file(&model, NULL, merl, &diag) != TSB_OK) return 1;
            double t2 = clock_s(CLOCK_MONOTONIC), c2 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
            tr[r] = t1 - t0;
            tm[r] = t2 - t1;
            cr[r] = c1 - c0;
            cm[r] = c2 - c1;
        }
        qsort(tr, (size_t)reps, sizeof *tr, cmp_double);
        qsort(tm, (size_t)reps, sizeof *tm, cmp_double);
        qsort(cr, (size_t)reps, sizeof *cr, cmp_double);
        qsort(cm, (size_t)reps, sizeof *cm, cmp_double);
        printf("%s: rgl median %.1f ms (min %.1f, max %.1f); merl median %.1f ms "
               "(min %.1f, max %.1f); %d runs each\n",
               argv[2], 1e3 * tr[reps / 2], 1e3 * tr[0], 1e3 * tr[reps - 1],
               1e3 * tm[reps / 2], 1e3 * tm[0], 1e3 * tm[reps - 1], reps);
        printf("%s: cpu (all threads) median rgl %.1f ms, merl %.1f ms\n",
               argv[2], 1e3 * cr[reps / 2], 1e3 * cm[reps / 2]);
        remove(rgl);
        remove(merl);
        free(tr);
        free(tm);
        free(cr);
        free(cm);
        return 0;
    }
    fprintf(stderr, "usage: rgl_bake list | bake MATERIAL PATH [T N THREADS] | "
                    "eval MATERIAL | time MATERIAL DIR [REPS]\n");
    return 2;
}
