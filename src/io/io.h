/* io.h - what the file writers and readers share (internal: shared with
 * the program and the tests, never installed). */
#ifndef TSB_IO_H
#define TSB_IO_H

#include "tsbrdf.h"
#include "core.h"
#include "atomic_file.h"

/* OpenMP directives that vanish when the compiler has no OpenMP, so every
 * parallel loop is also a plain serial one. Only src/io runs threads: the
 * model in src/core is serial and reentrant. */
#ifdef _OPENMP
#include <omp.h>
#define TSB_OMP(directive) _Pragma(#directive)
#else
#define TSB_OMP(directive)
#endif

/* Fills diag (if not NULL) with printf-style text (atomic_file.c). */
void tsb_diag_set(tsb_diag *diag, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* The text of a system error number, written into buf (strerror_r: the
 * library is reentrant, strerror need not be); returns buf (atomic_file.c). */
const char *tsb_errno_text(int errnum, char *buf, size_t len);

/* 1 if the 12 bytes h are a MERL table's header, 90 90 180 as
 * little-endian int32, else 0 (merl.c; tsb_merl_read checks the rest). */
int tsb_merl_header_ok(const unsigned char *h);

#endif
