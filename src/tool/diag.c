/* diag.c - the program's diagnostics: one format for every message,
 * "tsbrdf: CMD: what: why" on stderr, so scripts can grep them and data on
 * stdout stays clean. */
#include "cli.h"

#include <stdarg.h>
#include <string.h>

static void (*before_message)(void) = NULL;

void cli_diag_before(void (*fn)(void))
{
    before_message = fn;
}

/* The length of the well-formed UTF-8 character (not a C1 control) at s,
 * or 0: a byte to escape. */
static size_t utf8_char(const unsigned char *s)
{
    size_t n, i;
    unsigned long c;

    if (s[0] >= 0x20 && s[0] < 0x7f)
        return 1;
    if (s[0] >= 0xc2 && s[0] <= 0xdf)
        n = 2, c = s[0] & 0x1fu;
    else if (s[0] >= 0xe0 && s[0] <= 0xef)
        n = 3, c = s[0] & 0x0fu;
    else if (s[0] >= 0xf0 && s[0] <= 0xf4)
        n = 4, c = s[0] & 0x07u;
    else
        return 0;
    for (i = 1; i < n; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        c = c << 6 | (s[i] & 0x3fu);
    }
    if ((n == 3 && c < 0x800) || (n == 4 && (c < 0x10000 || c > 0x10ffff)) ||
        (c >= 0xd800 && c <= 0xdfff) || (c >= 0x80 && c < 0xa0))
        return 0;
    return n;
}

/* Appends the escaped form of the character at *s to out[*len..] when it
 * fits within cap bytes: 1 on success (*s moves on), 0 when it does not
 * fit. quote: ' and \ are escaped too (user text, in quotes). */
static int put_char(const char **s, char *out, size_t *len, size_t cap,
                    int quote)
{
    const unsigned char *u = (const unsigned char *)*s;
    size_t n = utf8_char(u);
    char esc[8];
    size_t k;

    if (n == 0 || (quote && (*u == '\'' || *u == '\\'))) {
        if (*u == '\n')
            strcpy(esc, "\\n");
        else if (*u == '\t')
            strcpy(esc, "\\t");
        else if (*u == '\\')
            strcpy(esc, "\\\\");
        else
            snprintf(esc, sizeof esc, "\\x%02X", (unsigned)*u);
        k = strlen(esc);
        if (*len + k > cap)
            return 0;
        memcpy(out + *len, esc, k);
        *len += k;
        *s += 1;
        return 1;
    }
    if (*len + n > cap)
        return 0;
    memcpy(out + *len, *s, n);
    *len += n;
    *s += n;
    return 1;
}

const char *cli_quote(const char *text, char *buf, size_t size)
{
    size_t len = 0, cap;

    if (size < 4) {
        if (size)
            buf[0] = '\0';
        return buf;
    }
    /* Room for "..." after a whole character or escape. */
    cap = size - 4 < CLI_QUOTE_CUT ? size - 4 : CLI_QUOTE_CUT;
    while (text && *text && put_char(&text, buf, &len, cap, 1))
        ;
    if (text && *text) {
        memcpy(buf + len, "...", 3);
        len += 3;
    }
    buf[len] = '\0';
    return buf;
}

/* The last line of defence, for text the program did not quote (a
 * library's message naming a path, say): control characters and bytes
 * that are not UTF-8 escaped, so a message is one line; a run between
 * single quotes cut at CLI_QUOTE_CUT + 3 bytes, and the whole at
 * CLI_MESSAGE_MAX, so it stays short. */
static void put_message(const char *msg)
{
    char out[CLI_MESSAGE_MAX + 4];
    size_t len = 0, quoted = 0;
    int in_quote = 0, skipping = 0;

    while (*msg) {
        size_t before = len;
        if (*msg == '\'') {
            in_quote = !in_quote;
            quoted = 0;
            skipping = 0;
        } else if (skipping) {
            msg++;
            continue;
        }
        if (!put_char(&msg, out, &len, CLI_MESSAGE_MAX - 3, 0)) {
            memcpy(out + len, "...", 3);
            len += 3;
            break;
        }
        if (in_quote && out[before] != '\'') {
            quoted += len - before;
            if (quoted > CLI_QUOTE_CUT + 3) {
                len = before;
                memcpy(out + len, "...", 3);
                len += 3;
                skipping = 1;
            }
        }
    }
    out[len] = '\0';
    fputs(out, stderr);
}

void cli_verror(const char *cmd, const char *fmt, va_list ap)
{
    char msg[2048];

    if (before_message)
        before_message();
    /* Whatever the command already printed reaches the reader first, so a
     * message about line 3 of the input follows the output of lines 1-2. */
    fflush(stdout);
    vsnprintf(msg, sizeof msg, fmt, ap);
    if (cmd)
        fprintf(stderr, "tsbrdf: %s: ", cmd);
    else
        fputs("tsbrdf: ", stderr);
    put_message(msg);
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
    char q[CLI_QUOTE_SIZE];

    /* A file's failure says its specific reason ("cannot open 'x': No
     * such file or directory"), not "input/output error" before it too. */
    if (diag && diag->message[0] && st == TSB_ERR_IO)
        cli_error(cmd, "%s: %s", cli_quote(what, q, sizeof q), diag->message);
    else if (diag && diag->message[0])
        cli_error(cmd, "%s: %s: %s", cli_quote(what, q, sizeof q),
                  tsb_strerror(st), diag->message);
    else
        cli_error(cmd, "%s: %s", cli_quote(what, q, sizeof q), tsb_strerror(st));
    return CLI_FAIL;
}
