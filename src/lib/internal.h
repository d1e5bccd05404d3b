/* internal.h - what the library's files share and users never see. */
#ifndef TSB_INTERNAL_H
#define TSB_INTERNAL_H

#include "tsbrdf.h"

#include <stdio.h>

#define TSB_PI 3.14159265358979323846264338327950288
#define TSB_DEG (TSB_PI / 180.0)   /* radians per degree */

/* OpenMP directives that vanish when the compiler has no OpenMP, so every
 * parallel loop is also a plain serial one. */
#ifdef _OPENMP
#include <omp.h>
#define TSB_OMP(directive) _Pragma(#directive)
#else
#define TSB_OMP(directive)
#endif

/* sin and cos of an angle in degrees, reduced exactly in degrees first so
 * that multiples of 90 give exact 0 and +-1 (angles.c). */
void tsb_sincos_deg(double deg, double *s, double *c);

/* 8-point Gauss-Legendre rule on [-1, 1]: nodes +-tsb_gl8_x[i] with
 * weights tsb_gl8_w[i] (facets.c). */
extern const double tsb_gl8_x[4], tsb_gl8_w[4];

/* Fills diag (if not NULL) with printf-style text. */
void tsb_diag_set(tsb_diag *diag, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The text of a system error number, written into buf (strerror_r: the
 * library is reentrant, strerror need not be); returns buf (safe_file.c). */
const char *tsb_errno_text(int errnum, char *buf, size_t len);

/* 1 if the 12 bytes h are a MERL table's header, 90 90 180 as
 * little-endian int32, else 0 (merl.c; tsb_merl_read checks the rest). */
int tsb_merl_header_ok(const unsigned char *h);

/* Safe output files (safe_file.c): a temporary beside the target, renamed
 * over it on success, removed on any failure, so the target is either the
 * complete new file or unchanged. */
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
/* Flushes, fsyncs, closes and renames over the target. On failure the
 * temporary is removed. */
tsb_status tsb_safe_commit(tsb_safe_file *f, tsb_diag *diag);
/* Closes and removes the temporary (after a failure or a cancel). */
void tsb_safe_abort(tsb_safe_file *f);

#endif
