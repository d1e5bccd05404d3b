/* io.h - what the file writers and readers share (internal: shared with
 * the program and the tests, never installed). */
#ifndef TSB_IO_H
#define TSB_IO_H

#include "tsbrdf.h"
#include "core.h"
#include "atomic_file.h"

#include <stddef.h>
#include <stdint.h>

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

/* Opens path to read, a regular file only, without ever blocking on a FIFO
 * or a device (input.c): the descriptor, or -1 with the reason in diag
 * ("cannot open 'P': ..." or "cannot read 'P': not a regular file"). The
 * caller reports TSB_ERR_IO. */
int tsb_open_input(const char *path, tsb_diag *diag);

/* 1 if the 12 bytes h are a MERL table's header, 90 90 180 as
 * little-endian int32, else 0 (merl.c; tsb_merl_read checks the rest). */
int tsb_merl_header_ok(const unsigned char *h);

/* The decimal texts of tsb_format_double (numbers.c). */
typedef enum tsb_number_form {
    /* The fewest significant digits (%.1g up to %.17g) that read back as
     * the same double; whole numbers below 1e15 written out ("3600", not
     * "3.6e+03"); "nan", "inf", "-inf". Reports (tsbrdf info). */
    TSB_NUMBER_SHORTEST = 0,
    /* The same, read back as the same float (whole numbers below 1e7): a
     * float or half value of a file, 0.1f as "0.1", not its double. */
    TSB_NUMBER_FLOAT = 1,
    /* The first of %.15g, %.16g, %.17g that reads back as the same double:
     * what the EXR attributes and the lobes' messages hold. The same text
     * as TSB_NUMBER_SHORTEST for normal doubles; subnormals get 15 digits
     * or more, and NaN is as printf writes it. */
    TSB_NUMBER_ATTRIBUTE = 2
} tsb_number_form;

/* v as decimal text in buf (len bytes, 32 are always enough), with a
 * decimal point whatever the locale (numbers.c). */
void tsb_format_double(double v, tsb_number_form form, char *buf, size_t len);

/* Every ',' in text made a '.': printf's decimal comma under LC_NUMERIC
 * (%g writes no other comma), so file text does not depend on the locale
 * (numbers.c). */
void tsb_point_decimal(char *text);

/* A double as the nearest IEEE binary16 (ties to even), in one rounding
 * (converting through float would round twice): +-inf from 65520 up, the
 * subnormals below 2^-14, NaN as the quiet NaN 0x7e00 (numbers.c). */
uint16_t tsb_half_from_double(double v);

/* IEEE 754 binary16 to binary32, exactly (every half is a float): NaN
 * payloads and the sign of zero are kept, subnormals normalized
 * (numbers.c). */
float tsb_half_to_float(uint16_t h);

#endif
