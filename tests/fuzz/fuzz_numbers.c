/* fuzz_numbers.c - the program's number and list parsing (src/tool/numbers.c)
 * on any text. An input is three bytes of settings, then texts separated by
 * NUL bytes (as argv strings are), each given to all five parsers:
 *   byte 0  the bound of the real values (CLI_ANY, CLI_NONNEG, CLI_POSITIVE);
 *   byte 1  max of the lists, 1 to 70 (above the parser's own cap of 64);
 *   byte 2  the integer range [lo, hi], one of a few;
 * at most 8 texts, each in an allocation of its own, exactly sized, so
 * that a read past its end is caught. Contracts checked: 0 or -1 only; on
 * success the whole text was one number (strtod/strtol agree), in range
 * and bound, no -0 under a bound, and a list counts its commas plus one, at
 * most max. Their diagnostics on stderr are sent to /dev/null meanwhile. */
#include "fuzz.h"

#include "numbers.h"

#include <limits.h>
#include <math.h>
#include <string.h>

#define TEXTS_MAX 8
#define LIST_CAP 64 /* the most items numbers.c takes in an int list */

static const long ranges[][2] = {
    {0, 100}, {1, 1024}, {INT_MIN, INT_MAX}, {-1, 1}, {0, 0}, {5, 3}};

static int in_bound(double v, cli_bound b)
{
    if (!isfinite(v))
        return 0;
    if (b == CLI_NONNEG)
        return v >= 0 && !signbit(v);
    if (b == CLI_POSITIVE)
        return v > 0;
    return 1;
}

static int commas(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == ',';
    return n;
}

static const char *check_double(const char *text, cli_bound b)
{
    double v = -1, want;
    char *end;
    int rc = cli_double("fuzz", "value", text, b, &v);
    if (rc != 0 && rc != -1)
        return "cli_double: a result other than 0 or -1";
    if (rc != 0)
        return NULL;
    want = strtod(text, &end);
    if (*end != '\0' || end == text)
        return "cli_double: accepted a text that is not one number";
    if (!in_bound(v, b))
        return "cli_double: accepted a value out of its bound";
    if (v != want)
        return "cli_double: the value is not the text's";
    return NULL;
}

static const char *check_int(const char *text, long lo, long hi)
{
    int v = -1;
    char *end;
    long want;
    int rc = cli_int("fuzz", "value", text, lo, hi, &v);
    if (rc != 0 && rc != -1)
        return "cli_int: a result other than 0 or -1";
    if (rc != 0)
        return NULL;
    want = strtol(text, &end, 10);
    if (*end != '\0' || end == text)
        return "cli_int: accepted a text that is not one integer";
    if (v < lo || v > hi || v != want)
        return "cli_int: the value is out of range or not the text's";
    return NULL;
}

static const char *check_rgb(const char *text, cli_bound b)
{
    double v[3] = {-1, -1, -1};
    int rc = cli_double_rgb("fuzz", "value", text, b, v), i;
    if (rc != 0 && rc != -1)
        return "cli_double_rgb: a result other than 0 or -1";
    if (rc != 0)
        return NULL;
    if (commas(text) != 0 && commas(text) != 2)
        return "cli_double_rgb: accepted other than one or three values";
    for (i = 0; i < 3; i++)
        if (!in_bound(v[i], b))
            return "cli_double_rgb: a value out of its bound";
    return NULL;
}

static const char *check_int_list(const char *text, long lo, long hi, int max)
{
    int *out = malloc(sizeof *out * (size_t)max), count = -1, rc, i;
    const char *why = NULL;
    if (!out)
        return NULL;
    rc = cli_int_list("fuzz", "value", text, lo, hi, out, max, &count);
    if (rc != 0 && rc != -1)
        why = "cli_int_list: a result other than 0 or -1";
    else if (rc == 0 && (count < 1 || count > max || count > LIST_CAP ||
                         count != commas(text) + 1))
        why = "cli_int_list: a count that is not the list's";
    for (i = 0; rc == 0 && !why && i < count; i++)
        if (out[i] < lo || out[i] > hi)
            why = "cli_int_list: a value out of range";
    free(out);
    return why;
}

static const char *check_double_list(const char *text, cli_bound b, int max)
{
    double *out = malloc(sizeof *out * (size_t)max);
    int count = -1, rc, i;
    const char *why = NULL;
    if (!out)
        return NULL;
    rc = cli_double_list("fuzz", "value", text, b, out, max, &count);
    if (rc != 0 && rc != -1)
        why = "cli_double_list: a result other than 0 or -1";
    else if (rc == 0 && (count < 1 || count > max ||
                         count != commas(text) + 1))
        why = "cli_double_list: a count that is not the list's";
    for (i = 0; rc == 0 && !why && i < count; i++)
        if (!in_bound(out[i], b))
            why = "cli_double_list: a value out of its bound";
    free(out);
    return why;
}

const char *fuzz_numbers_one(const uint8_t *data, size_t size)
{
    static FILE *quiet;
    FILE *saved = stderr;
    cli_bound b;
    long lo, hi;
    int max, texts = 0;
    size_t at = 3;
    const char *why = NULL;

    if (size < 3)
        return NULL;
    b = (cli_bound)(data[0] % 3);
    max = 1 + data[1] % 70;
    lo = ranges[data[2] % (sizeof ranges / sizeof ranges[0])][0];
    hi = ranges[data[2] % (sizeof ranges / sizeof ranges[0])][1];
    if (!quiet)
        quiet = fopen("/dev/null", "w");
    /* glibc's stderr is a plain variable: the parsers' messages (through
     * stdio) go nowhere, while the sanitizers, which write to fd 2
     * directly, are still heard. */
    if (quiet)
        stderr = quiet;
    while (!why && at <= size && texts < TEXTS_MAX) {
        const uint8_t *nul = memchr(data + at, 0, size - at);
        size_t len = nul ? (size_t)(nul - (data + at)) : size - at;
        char *text = malloc(len + 1);
        if (!text)
            break;
        memcpy(text, data + at, len);
        text[len] = '\0';
        why = check_double(text, b);
        if (!why)
            why = check_int(text, lo, hi);
        if (!why)
            why = check_rgb(text, b);
        if (!why)
            why = check_int_list(text, lo, hi, max);
        if (!why)
            why = check_double_list(text, b, max);
        free(text);
        texts++;
        at += len + 1;
    }
    stderr = saved;
    return why;
}

FUZZ_ENTRY(fuzz_numbers_one)
