/* work.c - progress, cancel and the first failure of a long call's
 * threads (work.h). One named critical section serves every work: they
 * are short, and a work never waits inside one for another. */
#include "work.h"
#include "io.h"

#include <string.h>

void tsb_work_init(tsb_work *w, tsb_progress_fn progress, void *user,
                   int units, tsb_diag *diag)
{
    memset(w, 0, sizeof *w);
    w->progress = progress;
    w->progress_user = user;
    w->units = units;
    w->error = TSB_OK;
    w->diag = diag;
}

int tsb_work_cancelled(tsb_work *w)
{
    int v;
    TSB_OMP(omp atomic read)
    v = w->cancel;
    return v;
}

void tsb_work_fail(tsb_work *w, tsb_status st, const tsb_diag *why)
{
    TSB_OMP(omp critical(tsb_work))
    {
        if (w->error == TSB_OK) {
            w->error = st;
            if (why && w->diag) *w->diag = *why;
        }
    }
    TSB_OMP(omp atomic write)
    w->cancel = 1;
}

void tsb_work_unit_done(tsb_work *w)
{
    if (!w->progress) return;
    TSB_OMP(omp critical(tsb_work))
    {
        w->units_done++;
        if (!tsb_work_cancelled(w) &&
            w->progress(w->progress_user, (double)w->units_done / w->units)) {
            TSB_OMP(omp atomic write)
            w->cancel = 1;
        }
    }
}

tsb_status tsb_work_result(const tsb_work *w)
{
    if (w->error != TSB_OK) return w->error;
    return w->cancel ? TSB_ERR_CANCELLED : TSB_OK;
}
