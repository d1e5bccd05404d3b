/* triples.c - PSI THETA PHI from the command line or standard input
 * (rules in triples.h, told to the user by CLI_TRIPLES_HELP). */
#include "triples.h"

#include "cli.h"
#include "numbers.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

static const char *const angle_names[3] = {"PSI", "THETA", "PHI"};

int cli_triple_parse(const char *cmd, const char *const words[3],
                     double angles[3])
{
    int i;
    for (i = 0; i < 3; i++)
        if (cli_double(cmd, angle_names[i], words[i], CLI_ANY, &angles[i]))
            return cli_hint(cmd);
    return CLI_OK;
}

/* Blanks between fields; '\r' too, so files with CRLF line ends work. */
static const char blanks[] = " \t\r\v\f";

/* Parses one line (NUL-terminated, newline removed) in place. Returns 1 for
 * a line to skip, 0 for a triple, -1 after printing why it is malformed. */
static int parse_line(const char *cmd, char *text, long line, double a[3])
{
    char what[48], *words[4], *p;
    int n = 0;

    snprintf(what, sizeof what, "standard input line %ld", line);
    p = text + strspn(text, blanks);
    if (*p == '\0' || *p == '#')
        return 1;
    while (*p != '\0' && n < 4) {
        words[n++] = p;
        p += strcspn(p, blanks);
        if (*p != '\0')
            *p++ = '\0';
        p += strspn(p, blanks);
    }
    if (n != 3) {
        cli_error(cmd, "%s: expected 3 numbers (PSI THETA PHI), found %s",
                  what, n > 3 ? "more than 3" : n == 2 ? "2" : "1");
        return -1;
    }
    for (n = 0; n < 3; n++)
        if (cli_double(cmd, what, words[n], CLI_ANY, &a[n]) != 0)
            return -1;
    return 0;
}

/* Reads one line of at most CLI_MAX_LINE bytes into buf (NUL-terminated,
 * newline dropped). Returns its length, -1 at the end of input, -2 for a
 * line too long (the rest of it is skipped), -3 for a NUL byte in it. A
 * fixed buffer: no input can make us allocate without bound. */
static long read_line(char *buf)
{
    long len = 0;
    int c, nul = 0;

    while ((c = getchar()) != EOF && c != '\n') {
        if (c == '\0') nul = 1;
        if (len < CLI_MAX_LINE) buf[len] = (char)c;
        len++;
    }
    if (c == EOF && len == 0) return -1;
    if (len > CLI_MAX_LINE) return -2;
    buf[len] = '\0';
    return nul ? -3 : len;
}

int cli_triples_stdin(const char *cmd, cli_triple_fn each, void *ctx)
{
    static char buf[CLI_MAX_LINE + 1]; /* the program's own, one caller */
    long len, line = 0;
    int rc = CLI_OK;

    while (rc == CLI_OK && (len = read_line(buf)) != -1) {
        double a[3];
        int kind;

        line++;
        if (len == -2) {
            cli_error(cmd, "standard input line %ld: longer than %d bytes",
                      line, CLI_MAX_LINE);
            rc = CLI_FAIL;
            break;
        }
        if (len == -3) {
            cli_error(cmd, "standard input line %ld: contains a NUL byte",
                      line);
            rc = CLI_FAIL;
            break;
        }
        kind = parse_line(cmd, buf, line, a);
        if (kind < 0)
            rc = CLI_FAIL;
        else if (kind == 0)
            rc = each(ctx, a, line);
    }
    if (rc == CLI_OK && ferror(stdin)) {
        cli_error(cmd, "cannot read standard input: %s", strerror(errno));
        rc = CLI_FAIL;
    }
    return rc;
}

int cli_triple_print(const double rgb[3])
{
    printf("%.17g %.17g %.17g\n", rgb[0], rgb[1], rgb[2]);
    return ferror(stdout) ? CLI_FAIL : CLI_OK;
}

void cli_triple_where(char *buf, size_t len, const double a[3], long line)
{
    if (line > 0)
        snprintf(buf, len, "standard input line %ld: at (%.17g, %.17g, %.17g)",
                 line, a[0], a[1], a[2]);
    else
        snprintf(buf, len, "at (%.17g, %.17g, %.17g)", a[0], a[1], a[2]);
}
