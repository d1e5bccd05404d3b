/* numbers.c - numbers as files and reports store them: the shortest
 * decimal text that reads back as the same value (EXR attributes, part
 * names' messages, tsbrdf info), and IEEE 754 binary16 (EXR half pixels,
 * the bench's error of a half file). One implementation of each, so the
 * writer, the inspector and the bench cannot drift apart (io.h). */
#include "io.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Text in a file does not depend on the locale of the program that writes
 * it: printf's decimal comma (LC_NUMERIC) becomes a point. %g writes no
 * other comma. */
void tsb_point_decimal(char *text)
{
    for (; *text; ++text)
        if (*text == ',') *text = '.';
}

void tsb_format_double(double v, tsb_number_form form, char *buf, size_t len)
{
    if (!buf || len == 0) return;
    int is_float = form == TSB_NUMBER_FLOAT;
    /* The EXR attributes have always been written with at least 15
     * digits: the same text as the shortest form for every normal double,
     * but not for subnormals (4.94065645841247e-324, not 5e-324) nor for
     * NaN (printf's "-nan"), so their form starts there to stay as it was. */
    int prec = form == TSB_NUMBER_ATTRIBUTE ? 15 : 1;
    if (form != TSB_NUMBER_ATTRIBUTE && isnan(v)) {
        snprintf(buf, len, "nan");
        return;
    }
    if (form != TSB_NUMBER_ATTRIBUTE && isinf(v)) {
        snprintf(buf, len, "%s", v < 0 ? "-inf" : "inf");
        return;
    }
    /* The round trip is checked before the point is fixed: strtod reads
     * in the same locale as snprintf wrote. */
    for (; prec < 17; ++prec) {
        snprintf(buf, len, "%.*g", prec, v);
        if (is_float ? strtof(buf, NULL) == (float)v : strtod(buf, NULL) == v)
            break;
    }
    if (prec == 17) snprintf(buf, len, "%.17g", v);
    /* %g writes 3600 as "3.6e+03" at 2 digits: whole numbers of up to 7
     * (float) or 15 digits are written out. (From 15 digits on, %g has
     * already written them out.) */
    const char *e = strchr(buf, 'e');
    int x = e ? atoi(e + 1) : 0;
    if (e && x >= prec && x < (is_float ? 7 : 15))
        snprintf(buf, len, "%.*g", x + 1, v);
    tsb_point_decimal(buf);
}

/* Rounds a nonnegative q < 2^53 to the nearest integer, ties to even,
 * whatever the floating-point rounding mode. */
static double round_even(double q)
{
    double f = floor(q), r = q - f; /* both exact */
    if (r > 0.5 || (r == 0.5 && fmod(f, 2.0) != 0.0)) f += 1.0;
    return f;
}

uint16_t tsb_half_from_double(double v)
{
    uint16_t sign = signbit(v) ? 0x8000u : 0u;
    double a = fabs(v);
    if (isnan(v)) return 0x7e00u;
    /* beyond the largest half (65504, and what rounds to inf): the
     * largest half, as every file holds the largest finite value of its
     * type for a value beyond it (rho itself is never inf) */
    if (isinf(v)) return (uint16_t)(sign | 0x7c00u);
    if (a >= 65520.0) return (uint16_t)(sign | 0x7bffu);
    if (a < 0x1p-14) /* subnormal: units of 2^-24, exact scaling */
        return (uint16_t)(sign | (uint16_t)round_even(a * 0x1p24));
    int e;
    double m = frexp(a, &e);            /* a = m 2^e, m in [0.5, 1) */
    double q = (2.0 * m - 1.0) * 1024.0; /* mantissa bits, exact    */
    /* A carry out of the mantissa (q rounds to 1024) moves into the
     * exponent field, which is the next binade: still right. */
    unsigned bits = (unsigned)(e - 1 + 15) << 10;
    return (uint16_t)(sign | (bits + (unsigned)round_even(q)));
}

float tsb_half_to_float(uint16_t h)
{
    uint32_t sign = (uint32_t)(h & 0x8000u) << 16;
    uint32_t exp = (h >> 10) & 0x1fu, mant = h & 0x3ffu, bits;
    if (exp == 0x1f) {
        bits = sign | 0x7f800000u | (mant << 13);
    } else if (exp != 0) {
        bits = sign | ((exp + 112u) << 23) | (mant << 13);
    } else if (mant == 0) {
        bits = sign;
    } else {
        /* mant * 2^-24 = 1.f * 2^(-14 - s) once shifted left s times so
         * that bit 10 is set. */
        uint32_t s = 0;
        while (!(mant & 0x400u)) {
            mant <<= 1;
            ++s;
        }
        bits = sign | ((113u - s) << 23) | ((mant & 0x3ffu) << 13);
    }
    float f;
    memcpy(&f, &bits, sizeof f);
    return f;
}
