/* numbers.h - numbers and comma lists from text, with full checks: the
 * whole text is a number, it is finite, it is in range. On failure each
 * function prints "tsbrdf: CMD: WHAT: why" (WHAT names the option or the
 * input line) and returns -1; on success it returns 0. None prints the
 * usage hint: whether a bad number is a usage error (an option) or a
 * runtime one (a line of input) is the caller's to say. */
#ifndef TSB_CLI_NUMBERS_H
#define TSB_CLI_NUMBERS_H

/* The lower bound a real value must respect. */
typedef enum cli_bound {
    CLI_ANY = 0,      /* any finite value (angles)  */
    CLI_NONNEG = 1,   /* >= 0                       */
    CLI_POSITIVE = 2  /* > 0                        */
} cli_bound;

/* A finite double (strtod: decimal or hex; no surrounding blanks; NaN,
 * infinities and overflow are rejected; an underflow to a subnormal or
 * zero is accepted as the nearest double). */
int cli_double(const char *cmd, const char *what, const char *text,
               cli_bound bound, double *out);

/* A decimal integer in [lo, hi]. */
int cli_int(const char *cmd, const char *what, const char *text, long lo,
            long hi, int *out);

/* "V" or "R,G,B": one value is given to all three channels. */
int cli_double_rgb(const char *cmd, const char *what, const char *text,
                   cli_bound bound, double out[3]);

/* One to max integers in [lo, hi], comma-separated. */
int cli_int_list(const char *cmd, const char *what, const char *text,
                 long lo, long hi, int *out, int max, int *count);

/* One to max finite doubles (each as cli_double), comma-separated; the
 * list may be long (max is not limited). */
int cli_double_list(const char *cmd, const char *what, const char *text,
                    cli_bound bound, double *out, int max, int *count);

#endif
