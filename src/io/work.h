/* work.h - what the threads of one long library call share (internal):
 * the progress callback and its count, the cancel flag a callback or a
 * failure raises, and the first failure with its detail. The MERL and RGL
 * bakes use it (work.c), so that cancelling and failing work one way. */
#ifndef TSB_WORK_H
#define TSB_WORK_H

#include "tsbrdf.h"

typedef struct tsb_work {
    tsb_progress_fn progress; /* may be NULL                                */
    void *progress_user;
    int units;                /* progress steps in all                      */
    int units_done;           /* shared: only in the critical section       */
    int cancel;               /* shared: stop (user, or a failure); atomic  */
    tsb_status error;         /* first failure: only in the critical section */
    tsb_diag *diag;           /* its detail, or NULL                        */
} tsb_work;

/* A fresh work of units steps reporting to progress (may be NULL). */
void tsb_work_init(tsb_work *w, tsb_progress_fn progress, void *user,
                   int units, tsb_diag *diag);
/* 1 once the work is to stop (any thread may ask). */
int tsb_work_cancelled(tsb_work *w);
/* Records the first failure of any thread (why, if not NULL, goes to the
 * diag) and stops the others. */
void tsb_work_fail(tsb_work *w, tsb_status st, const tsb_diag *why);
/* One step done, by whichever thread finished it, one at a time, so the
 * fraction only grows; a callback that returns nonzero cancels. */
void tsb_work_unit_done(tsb_work *w);
/* The outcome: the first failure, else TSB_ERR_CANCELLED if cancelled,
 * else TSB_OK. */
tsb_status tsb_work_result(const tsb_work *w);

#endif
