/* numbers.c - the one place text becomes a number (see numbers.h). */
#include "numbers.h"

#include "cli.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* strtod and strtol skip leading blanks; an option value " 5" or a field
 * with a stray control character is more likely a mistake than meant. */
static int starts_blank(const char *text)
{
    return isspace((unsigned char)text[0]) != 0;
}

int cli_double(const char *cmd, const char *what, const char *text,
               cli_bound bound, double *out)
{
    char *end;
    double v;

    errno = 0;
    v = strtod(text, &end);
    if (end == text || *end != '\0' || starts_blank(text)) {
        cli_error(cmd, "%s: '%s' is not a number", what, CLI_Q(text));
        return -1;
    }
    /* ERANGE with a finite result is an underflow: the nearest double is
     * the right reading of "1e-400". An overflow returns HUGE_VAL. */
    if (!isfinite(v)) {
        cli_error(cmd, "%s: '%s' is not a finite number", what, CLI_Q(text));
        return -1;
    }
    if ((bound == CLI_NONNEG && v < 0) || (bound == CLI_POSITIVE && v <= 0)) {
        cli_error(cmd, "%s: %s is out of range (must be %s)", what, CLI_Q(text),
                  bound == CLI_NONNEG ? ">= 0" : "> 0");
        return -1;
    }
    /* "-0" passes ">= 0"; store +0 so that no -0 reaches the output. */
    *out = (bound != CLI_ANY && v == 0) ? 0.0 : v;
    return 0;
}

int cli_int(const char *cmd, const char *what, const char *text, long lo,
            long hi, int *out)
{
    char *end;
    long v;

    errno = 0;
    v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || starts_blank(text)) {
        /* Integers are decimal only (reals take C99 hex, as strtod):
         * say so when hex is what was tried. */
        const char *t = text + (text[0] == '-' || text[0] == '+');
        cli_error(cmd, "%s: '%s' is not an integer%s", what, CLI_Q(text),
                  t[0] == '0' && (t[1] == 'x' || t[1] == 'X')
                      ? " (integers are decimal; 0x is for reals)"
                      : "");
        return -1;
    }
    if (errno == ERANGE || v < lo || v > hi) {
        cli_error(cmd, "%s: %s is out of range (must be %ld to %ld)", what,
                  text, lo, hi);
        return -1;
    }
    *out = (int)v;
    return 0;
}

/* Splits a copy of text at commas into at most max items (non-empty).
 * *copy is to be freed by the caller whatever the result. */
static int split_list(const char *cmd, const char *what, const char *text,
                      char **copy, char **items, int max, int *count)
{
    char *p;
    int n = 0;

    *copy = malloc(strlen(text) + 1);
    if (!*copy) {
        cli_error(cmd, "%s: out of memory", what);
        return -1;
    }
    strcpy(*copy, text);
    for (p = *copy;; p++) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        if (*p == '\0') {
            cli_error(cmd, "%s: '%s' has an empty item", what, CLI_Q(text));
            return -1;
        }
        if (n == max) {
            /* quote the list only while it is short: a list of 10^5
             * values should not come back as a 1 MB message */
            if (strlen(text) <= 60)
                cli_error(cmd, "%s: '%s' has more than %d values", what, CLI_Q(text), max);
            else
                cli_error(cmd, "%s: the list has more than %d values", what, max);
            return -1;
        }
        items[n++] = p;
        if (!comma)
            break;
        p = comma;
    }
    *count = n;
    return 0;
}

/* The most items any list takes (a thread list of the bench). */
#define LIST_MAX 64

int cli_double_rgb(const char *cmd, const char *what, const char *text,
                   cli_bound bound, double out[3])
{
    char *copy, *items[3];
    int n = 0, i, rc;
    double v[3];

    rc = split_list(cmd, what, text, &copy, items, 3, &n);
    if (rc == 0 && n == 2) {
        cli_error(cmd,
                  "%s: '%s' has 2 values (give one for all channels, or "
                  "three: R,G,B)",
                  what, CLI_Q(text));
        rc = -1;
    }
    for (i = 0; rc == 0 && i < n; i++)
        rc = cli_double(cmd, what, items[i], bound, &v[i]);
    free(copy);
    if (rc != 0)
        return -1;
    for (i = 0; i < 3; i++)
        out[i] = v[n == 1 ? 0 : i];
    return 0;
}

int cli_int_list(const char *cmd, const char *what, const char *text,
                 long lo, long hi, int *out, int max, int *count)
{
    char *copy, *items[LIST_MAX];
    int n = 0, i, rc;

    if (max > LIST_MAX)
        max = LIST_MAX;
    rc = split_list(cmd, what, text, &copy, items, max, &n);
    for (i = 0; rc == 0 && i < n; i++)
        rc = cli_int(cmd, what, items[i], lo, hi, &out[i]);
    free(copy);
    if (rc != 0)
        return -1;
    *count = n;
    return 0;
}

int cli_double_list(const char *cmd, const char *what, const char *text,
                    cli_bound bound, double *out, int max, int *count)
{
    char *copy = NULL, **items = malloc(sizeof *items * (size_t)(max > 0 ? max : 1));
    int n = 0, i, rc;

    if (!items) {
        cli_error(cmd, "%s: out of memory", what);
        return -1;
    }
    rc = split_list(cmd, what, text, &copy, items, max, &n);
    for (i = 0; rc == 0 && i < n; i++)
        rc = cli_double(cmd, what, items[i], bound, &out[i]);
    free(copy);
    free(items);
    if (rc != 0)
        return -1;
    *count = n;
    return 0;
}
