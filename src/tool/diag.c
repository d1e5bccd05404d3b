/* diag.c - the program's diagnostics: one format for every message,
 * "tsbrdf: CMD: what: why" on stderr, so scripts can grep them and data on
 * stdout stays clean. */
#include "cli.h"

#include <stdarg.h>

static void (*before_message)(void) = NULL;

void cli_diag_before(void (*fn)(void))
{
    before_message = fn;
}

void cli_verror(const char *cmd, const char *fmt, va_list ap)
{
    if (before_message)
        before_message();
    /* Whatever the command already printed reaches the reader first, so a
     * message about line 3 of the input follows the output of lines 1-2. */
    fflush(stdout);
    if (cmd)
        fprintf(stderr, "tsbrdf: %s: ", cmd);
    else
        fputs("tsbrdf: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

void cli_error(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_verror(cmd, fmt, ap);
    va_end(ap);
}

int cli_hint(const char *cmd)
{
    if (before_message)
        before_message();
    if (cmd)
        fprintf(stderr, "tsbrdf: try 'tsbrdf %s --help'\n", cmd);
    else
        fputs("tsbrdf: try 'tsbrdf --help'\n", stderr);
    return CLI_USAGE;
}

int cli_usage(const char *cmd, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_verror(cmd, fmt, ap);
    va_end(ap);
    return cli_hint(cmd);
}

int cli_status(const char *cmd, const char *what, tsb_status st,
               const tsb_diag *diag)
{
    if (diag && diag->message[0])
        cli_error(cmd, "%s: %s: %s", what, tsb_strerror(st), diag->message);
    else
        cli_error(cmd, "%s: %s", what, tsb_strerror(st));
    return CLI_FAIL;
}
