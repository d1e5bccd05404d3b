/* atomic_file.h - the project's one atomic writer (internal): every file
 * the library or the program writes goes to a temporary beside the target
 * that is renamed over it on success and removed on any failure, so the
 * target is either the complete new file or unchanged (atomic_file.c). */
#ifndef TSB_ATOMIC_FILE_H
#define TSB_ATOMIC_FILE_H

#include "tsbrdf.h"

#include <stdio.h>

typedef struct tsb_safe_file {
    FILE *fp;
    char *final_path;
    char *temp_path;
} tsb_safe_file;

/* Creates the temporary (mkstemp "<path>.tmp.XXXXXX", mode 0644 & ~umask). */
tsb_status tsb_safe_open(tsb_safe_file *f, const char *path, tsb_diag *diag);
/* Writes n bytes; TSB_ERR_IO with the system error in diag. */
tsb_status tsb_safe_write(tsb_safe_file *f, const void *data, size_t n,
                          tsb_diag *diag);
/* Writes n bytes at a byte offset without moving the file position
 * (pwrite), so that threads may write their parts in any order. */
tsb_status tsb_safe_write_at(tsb_safe_file *f, const void *data, size_t n,
                             long long offset, tsb_diag *diag);
/* Flushes, closes and renames over the target (no fsync: see
 * atomic_file.c). On failure the temporary is removed. */
tsb_status tsb_safe_commit(tsb_safe_file *f, tsb_diag *diag);
/* Closes and removes the temporary (after a failure or a cancel). */
void tsb_safe_abort(tsb_safe_file *f);

#endif
