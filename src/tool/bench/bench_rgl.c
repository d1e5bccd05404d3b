/* bench_rgl.c - "tsbrdf bench": the RGL .bsdf bake row (rgl-bake). */
#include "bench.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* rgl-bake: tsb_rgl_bake_file at the default resolution (64 theta_i nodes,
 * a 160 x 160 half-vector grid), --repeat times, into the temporary
 * directory: the median seconds of the whole bake (evaluation and write)
 * and the bytes of the file. No error columns: the file's accuracy is what
 * Mitsuba's reader makes of it (docs/performance.md, tests/io). */
int bench_task_rgl(bench *b)
{
    const bench_plan *p = b->plan;
    size_t len = strlen(b->dir) + 16;
    char *path = malloc(len);
    char setting[32];
    tsb_rgl_options ro;
    long long bytes = -1;
    int r;

    if (!path)
        return bench_failed(b, "rgl", TSB_ERR_NOMEM, NULL);
    snprintf(path, len, "%s/table.bsdf", b->dir);
    memset(&ro, 0, sizeof ro);
    ro.progress = cli_progress_report;
    ro.progress_user = b->progress;
    for (r = 0; r < p->repeat; r++) {
        tsb_diag diag;
        tsb_status st;
        double t0;

        diag.message[0] = '\0';
        t0 = bench_now();
        st = tsb_rgl_bake_file(&b->model, &ro, path, &diag);
        b->times[r] = bench_now() - t0;
        if (st == TSB_OK)
            bytes = bench_file_bytes(path);
        remove(path);
        if (st != TSB_OK) {
            free(path);
            return bench_failed(b, "rgl bake", st, &diag);
        }
    }
    free(path);
    snprintf(setting, sizeof setting, "%dx%d", TSB_RGL_DEFAULT_THETA,
             TSB_RGL_DEFAULT_GRID);
    bench_put_row(b, "rgl-bake", setting, bench_median(b->times, p->repeat),
                  bytes, NULL);
    return CLI_OK;
}
