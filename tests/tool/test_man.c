/* test_man.c - the man pages against what they describe.
 *
 * man/tsbrdf.1 and man/libtsbrdf.3 are roff written by hand; nothing
 * generates them from the code, so this test is what keeps them whole:
 *   - groff -man -ww -z (and -Tutf8, the terminal's device) formats each
 *     page with exit status 0 and nothing on standard error;
 *   - every command that `tsbrdf --help` lists has its own subsection in
 *     COMMANDS and a line in the SYNOPSIS, and COMMANDS has no other;
 *   - every option that `tsbrdf --help` and `tsbrdf CMD --help` list (the
 *     help is printed from the same tables the option scanner reads, so it
 *     is what the program accepts) has an entry, the tag of a .TP: a
 *     command's own options in its subsection, the material options in
 *     MATERIAL OPTIONS, tsbrdf's own and those every command takes (-h,
 *     --help) in OPTIONS; a command with material options says so; and
 *     no long option is described that nothing takes;
 *   - every preset of the library has an entry in PRESETS, and every
 *     variable the sources read with getenv() one in ENVIRONMENT;
 *   - every function that include/tsbrdf.h declares has its prototype in
 *     FUNCTIONS of libtsbrdf.3, every type a subsection in TYPES, every
 *     status an entry in RETURN VALUES, every other TSB_ constant a
 *     mention; and neither page names a tsb_ or TSB_ identifier that the
 *     header does not declare.
 * So a new command, option, preset, function, type or constant without
 * its documentation fails here, and so does documentation left behind.
 *
 * Roff is compared after its escapes are removed (\- is '-', fonts and
 * comments go), and a name matches only as a whole word: "--k" is not
 * found in "--ks", nor "--threads" in "--threads-list". */
#include "cli_run.h"
#include "tsb_files.h"

#include <tsbrdf.h>

#include <ctype.h>
#include <dirent.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#ifndef TSB_SOURCE_DIR
#error "TSB_SOURCE_DIR is the source tree (set in tests/CMakeLists.txt)"
#endif

#define PROGRAM_PAGE "man/tsbrdf.1"
#define LIBRARY_PAGE "man/libtsbrdf.3"
#define HEADER "include/tsbrdf.h"

/* ------------------------------------------------------------------ */
/* Lists of names.                                                     */
/* ------------------------------------------------------------------ */

typedef struct names {
    char **v;
    size_t n, cap;
} names;

static int names_has(const names *l, const char *s, size_t len)
{
    size_t i;
    for (i = 0; i < l->n; i++)
        if (strlen(l->v[i]) == len && memcmp(l->v[i], s, len) == 0)
            return 1;
    return 0;
}

/* Adds s[0..len) unless it is there already. */
static void names_add(names *l, const char *s, size_t len)
{
    if (names_has(l, s, len))
        return;
    if (l->n == l->cap) {
        l->cap = l->cap ? 2 * l->cap : 16;
        l->v = realloc(l->v, l->cap * sizeof *l->v);
        assert_non_null(l->v);
    }
    l->v[l->n] = malloc(len + 1);
    assert_non_null(l->v[l->n]);
    memcpy(l->v[l->n], s, len);
    l->v[l->n][len] = '\0';
    l->n++;
}

static void names_free(names *l)
{
    size_t i;
    for (i = 0; i < l->n; i++)
        free(l->v[i]);
    free(l->v);
    memset(l, 0, sizeof *l);
}

/* What is missing, gathered so that one run reports all of it. */
typedef struct report {
    names lines;
} report;

static void report_add(report *r, const char *fmt, const char *a,
                       const char *b)
{
    char line[512];
    snprintf(line, sizeof line, fmt, a, b);
    names_add(&r->lines, line, strlen(line));
}

static void report_check(report *r, const char *what)
{
    size_t i;
    if (r->lines.n == 0) {
        names_free(&r->lines);
        return;
    }
    print_error("%s: %zu problem(s):\n", what, r->lines.n);
    for (i = 0; i < r->lines.n; i++)
        print_error("  %s\n", r->lines.v[i]);
    names_free(&r->lines);
    fail();
}

/* ------------------------------------------------------------------ */
/* Text.                                                               */
/* ------------------------------------------------------------------ */

/* A character that continues a name: "--k" must not match in "--ks". */
static int name_char(char c)
{
    return isalnum((unsigned char)c) || c == '_' || c == '-';
}

/* Whether word occurs in [begin, end) as a whole name. */
static int has_word(const char *begin, const char *end, const char *word)
{
    size_t len = strlen(word);
    const char *p;

    for (p = begin; p && p + len <= end; p++) {
        p = memchr(p, word[0], (size_t)(end - p));
        if (!p || p + len > end)
            return 0;
        if (memcmp(p, word, len) == 0 && (p == begin || !name_char(p[-1])) &&
            (p + len == end || !name_char(p[len])))
            return 1;
    }
    return 0;
}

/* The end of the line at p (its '\n', or the end of the text). */
static const char *line_end(const char *p)
{
    const char *e = strchr(p, '\n');
    return e ? e : p + strlen(p);
}

/* Whether word is in the tag of an entry in [begin, end): the line after
 * a ".TP" line, as in ".TP\n.BI \-\-psi " LIST"\ndescription". A word
 * the running text only mentions is not an entry. */
static int has_entry(const char *begin, const char *end, const char *word)
{
    const char *p;
    for (p = begin; p < end; p = line_end(p) + 1) {
        const char *tag, *tag_end;
        if (strncmp(p, ".TP", 3) != 0 || (p[3] != '\n' && p[3] != ' '))
            continue;
        tag = line_end(p);
        if (!*tag || tag + 1 >= end)
            return 0;
        tag++;
        tag_end = line_end(tag);
        if (has_word(tag, tag_end < end ? tag_end : end, word))
            return 1;
    }
    return 0;
}

/* Whether name is declared in [begin, end): written "name(" as in a
 * prototype (the running text writes "name ()" or "name"). */
static int has_prototype(const char *begin, const char *end,
                         const char *name)
{
    size_t len = strlen(name);
    const char *p;
    for (p = begin; p + len < end; p++)
        if (memcmp(p, name, len) == 0 && p[len] == '(' &&
            (p == begin || !name_char(p[-1])))
            return 1;
    return 0;
}

/* dir/name, allocated (free it). */
static char *join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *path = malloc(n);
    assert_non_null(path);
    snprintf(path, n, "%s/%s", dir, name);
    return path;
}

/* A file of the source tree, whole (free it). */
static char *read_source(const char *relative)
{
    char *path = join(TSB_SOURCE_DIR, relative), *text;
    size_t n;
    text = read_whole(path, &n);
    free(path);
    return text;
}

/* Roff without its escapes, line for line: \- and \e become '-' and
 * '\\'; fonts (\fB, \f(CW, \f[I]), \&, \%, \c and the like vanish; a
 * special character (\(aq, \[lq]) becomes a blank; a comment (\")
 * runs to the end of its line and goes too. */
static char *roff_plain(const char *in)
{
    char *out = malloc(strlen(in) + 1), *o = out;
    const char *p = in;

    assert_non_null(out);
    while (*p) {
        if (*p != '\\') {
            *o++ = *p++;
            continue;
        }
        p++;
        switch (*p) {
        case '\0':
            break;
        case '-':
            *o++ = '-';
            p++;
            break;
        case 'e':
            *o++ = '\\';
            p++;
            break;
        case '"':
            while (*p && *p != '\n')
                p++;
            break;
        case 'f':
        case '*':
            p++;
            if (*p == '(') {
                p++;
                if (*p) p++;
                if (*p) p++;
            } else if (*p == '[') {
                while (*p && *p != ']')
                    p++;
                if (*p) p++;
            } else if (*p) {
                p++;
            }
            break;
        case '(':
            p++;
            if (*p) p++;
            if (*p) p++;
            *o++ = ' ';
            break;
        case '[':
            while (*p && *p != ']')
                p++;
            if (*p) p++;
            *o++ = ' ';
            break;
        case '&': case '%': case ':': case '/': case ',': case 'c':
        case '^': case '|':
            p++;
            break;
        default: /* "\ " and the like: the character itself */
            *o++ = *p++;
            break;
        }
    }
    *o = '\0';
    return out;
}

/* A page, read and made plain. */
typedef struct page {
    const char *name;
    char *text;
    const char *end;
} page;

static void page_load(page *pg, const char *relative)
{
    char *raw = read_source(relative);
    pg->name = relative;
    pg->text = roff_plain(raw);
    pg->end = pg->text + strlen(pg->text);
    free(raw);
}

static void page_free(page *pg)
{
    free(pg->text);
    pg->text = NULL;
}

/* The title of a ".SH" or ".SS" line (quotes removed) equals title. */
static int heading_is(const char *line, const char *title)
{
    const char *p = line + 3, *e = strchr(line, '\n');
    size_t len = strlen(title);

    if (!e)
        e = line + strlen(line);
    while (p < e && (*p == ' ' || *p == '"'))
        p++;
    while (e > p && (e[-1] == ' ' || e[-1] == '"'))
        e--;
    return (size_t)(e - p) == len && memcmp(p, title, len) == 0;
}

static int starts_line(const char *text, const char *p)
{
    return p == text || p[-1] == '\n';
}

/* The section (macro ".SH") or subsection (".SS") called title: its
 * text from the heading to the next heading of the same or a higher
 * level, in [*begin, *end). Returns 0 if there is none. */
static int page_section(const page *pg, const char *macro, const char *title,
                        const char **begin, const char **end)
{
    const char *p;
    int sub = strcmp(macro, ".SS") == 0;

    for (p = pg->text; (p = strstr(p, macro)) != NULL; p++) {
        if (!starts_line(pg->text, p) || !heading_is(p, title))
            continue;
        *begin = p;
        for (p++; *p; p++) {
            if (!starts_line(pg->text, p))
                continue;
            if (strncmp(p, ".SH", 3) == 0 ||
                (sub && strncmp(p, ".SS", 3) == 0))
                break;
        }
        *end = p;
        return 1;
    }
    return 0;
}

/* A command's subsection: "tsbrdf CMD" or "CMD". */
static int command_section(const page *pg, const char *cmd,
                           const char **begin, const char **end)
{
    char title[128];
    snprintf(title, sizeof title, "tsbrdf %s", cmd);
    return page_section(pg, ".SS", title, begin, end) ||
           page_section(pg, ".SS", cmd, begin, end);
}

static void require_sections(const page *pg, const char *const *titles,
                             report *r)
{
    const char *b, *e;
    for (; *titles; titles++)
        if (!page_section(pg, ".SH", *titles, &b, &e))
            report_add(r, "%s: no section .SH %s", pg->name, *titles);
}

/* ------------------------------------------------------------------ */
/* What the program's help lists.                                      */
/* ------------------------------------------------------------------ */

typedef struct command {
    char name[64];
    names own;      /* the options of its "Options:" list         */
    names material; /* those of "Material options ...:", if any  */
} command;

typedef struct help {
    names global;   /* tsbrdf --help's own options                */
    size_t count;
    command cmd[64];
} help;

/* The option names at the head of an option line, "  -o, --output FILE
 * description": the words before the description (two blanks) that
 * start with '-'. */
static void option_names(const char *line, const char *eol, names *out)
{
    const char *p = line + 2;
    const char *left_end = p;

    while (left_end < eol && !(left_end[0] == ' ' && left_end + 1 < eol &&
                               left_end[1] == ' '))
        left_end++;
    while (p < left_end) {
        const char *w = p;
        while (p < left_end && *p != ' ' && *p != ',')
            p++;
        if (*w == '-' && p > w)
            names_add(out, w, (size_t)(p - w));
        while (p < left_end && (*p == ' ' || *p == ','))
            p++;
    }
}

/* Options of a help text, by section: a section starts at an unindented
 * line that ends with ':' and says "options" ("Options:", "Material
 * options (...):"), and ends at an empty line; its option lines are the
 * ones that start "  -". */
static void parse_options(const char *text, names *own, names *material)
{
    const char *line = text;
    names *into = NULL;

    while (*line) {
        const char *eol = strchr(line, '\n');
        size_t len;
        if (!eol)
            eol = line + strlen(line);
        len = (size_t)(eol - line);
        if (len == 0) {
            into = NULL;
        } else if (line[0] != ' ') {
            into = NULL;
            if (line[len - 1] == ':') {
                char head[256];
                size_t i, n = len < sizeof head - 1 ? len : sizeof head - 1;
                for (i = 0; i < n; i++)
                    head[i] = (char)tolower((unsigned char)line[i]);
                head[n] = '\0';
                if (strstr(head, "options"))
                    into = strncmp(head, "material", 8) == 0 ? material : own;
            }
        } else if (into && len > 3 && strncmp(line, "  -", 3) == 0) {
            option_names(line, eol, into);
        }
        line = *eol ? eol + 1 : eol;
    }
}

/* The command names of "Commands:" in tsbrdf --help. */
static void parse_commands(const char *text, help *h)
{
    const char *p = strstr(text, "\nCommands:\n");

    assert_non_null(p);
    p += strlen("\nCommands:\n");
    while (*p == ' ') {
        const char *w, *eol = strchr(p, '\n');
        size_t len;
        assert_non_null(eol);
        for (w = p; *w == ' '; w++)
            ;
        for (len = 0; w[len] && w[len] != ' ' && w[len] != '\n'; len++)
            ;
        assert_true(len > 0 && len < sizeof h->cmd[0].name);
        assert_true(h->count < sizeof h->cmd / sizeof h->cmd[0]);
        memcpy(h->cmd[h->count].name, w, len);
        h->cmd[h->count].name[len] = '\0';
        h->count++;
        p = eol + 1;
    }
}

static void help_load(help *h)
{
    names unused;
    run_result r;
    size_t i;

    memset(h, 0, sizeof *h);
    memset(&unused, 0, sizeof unused);
    RUN(&r, "--help");
    assert_ok(&r);
    parse_commands(r.out, h);
    parse_options(r.out, &h->global, &unused);
    run_free(&r);
    /* The parser found what is surely there, so an empty list below
     * means an empty list, not a help text it could not read. */
    assert_true(h->count > 0);
    assert_true(names_has(&h->global, "--help", 6));
    assert_int_equal(unused.n, 0);

    for (i = 0; i < h->count; i++) {
        const char *args[] = {h->cmd[i].name, "--help", NULL};
        run_v(&r, NULL, args);
        assert_ok(&r);
        parse_options(r.out, &h->cmd[i].own, &h->cmd[i].material);
        run_free(&r);
        if (!names_has(&h->cmd[i].own, "--help", 6)) {
            print_error("'tsbrdf %s --help': no --help in its Options\n",
                        h->cmd[i].name);
            fail();
        }
    }
}

static void help_free(help *h)
{
    size_t i;
    names_free(&h->global);
    for (i = 0; i < h->count; i++) {
        names_free(&h->cmd[i].own);
        names_free(&h->cmd[i].material);
    }
}

/* ------------------------------------------------------------------ */
/* What the header declares.                                           */
/* ------------------------------------------------------------------ */

typedef struct api {
    names functions; /* tsb_name( after a return type, at file scope */
    names types;     /* typedef names                                */
    names constants; /* every TSB_ name: macros and enum constants  */
    names statuses;  /* the constants of tsb_status                 */
    names all;       /* every tsb_ and TSB_ name                    */
} api;

static int c_ident(char c)
{
    return isalnum((unsigned char)c) || c == '_';
}

/* The header without comments (blanks instead, newlines kept), and a copy
 * without preprocessor lines either (continuations included). */
static void strip_header(const char *in, char **code, char **decls)
{
    size_t n = strlen(in);
    char *c = malloc(n + 1), *d = malloc(n + 1);
    size_t i;
    int in_line_start = 1, directive = 0;

    assert_non_null(c);
    assert_non_null(d);
    for (i = 0; i < n; i++) {
        if (in[i] == '/' && in[i + 1] == '*') {
            c[i] = c[i + 1] = ' ';
            for (i += 2; i < n && !(in[i] == '*' && in[i + 1] == '/'); i++)
                c[i] = in[i] == '\n' ? '\n' : ' ';
            if (i < n) {
                c[i] = c[i + 1] = ' ';
                i++;
            }
        } else if (in[i] == '/' && in[i + 1] == '/') {
            for (; i < n && in[i] != '\n'; i++)
                c[i] = ' ';
            if (i < n)
                c[i] = '\n';
        } else {
            c[i] = in[i];
        }
    }
    c[n] = '\0';
    for (i = 0; i < n; i++) {
        if (in_line_start && c[i] != ' ' && c[i] != '\t' && c[i] != '\n')
            directive = c[i] == '#';
        if (c[i] != ' ' && c[i] != '\t')
            in_line_start = 0;
        d[i] = directive && c[i] != '\n' ? ' ' : c[i];
        if (c[i] == '\n') {
            /* A directive goes on after a line that ends in '\'. */
            if (!(directive && i > 0 && c[i - 1] == '\\'))
                directive = 0;
            in_line_start = 1;
        }
    }
    d[n] = '\0';
    *code = c;
    *decls = d;
}

/* The last non-blank character before p, or 0. */
static char before(const char *text, const char *p)
{
    while (p > text && isspace((unsigned char)p[-1]))
        p--;
    return p > text ? p[-1] : 0;
}

static void api_load(api *a)
{
    char *raw = read_source(HEADER), *code, *decls;
    const char *p, *semi, *status;

    memset(a, 0, sizeof *a);
    strip_header(raw, &code, &decls);
    free(raw);

    /* Every tsb_ and TSB_ name; the TSB_ ones are the constants. */
    for (p = code; *p; p++) {
        const char *w = p;
        if ((p != code && c_ident(p[-1])) ||
            !(strncmp(p, "tsb_", 4) == 0 || strncmp(p, "TSB_", 4) == 0))
            continue;
        while (c_ident(*p))
            p++;
        names_add(&a->all, w, (size_t)(p - w));
        if (w[0] == 'T')
            names_add(&a->constants, w, (size_t)(p - w));
        p--;
    }

    /* Functions: "tsb_name (" after a type or a '*' ("(*tsb_fn)(" is a
     * pointer type, and a name after '(' or ',' would be a call). */
    for (p = decls; *p; p++) {
        const char *w = p, *q;
        char b;
        if ((p != decls && c_ident(p[-1])) || strncmp(p, "tsb_", 4) != 0)
            continue;
        while (c_ident(*p))
            p++;
        for (q = p; isspace((unsigned char)*q); q++)
            ;
        b = before(decls, w);
        if (*q == '(' && (c_ident(b) || b == '*'))
            names_add(&a->functions, w, (size_t)(p - w));
        p--;
    }

    /* Types: the name a typedef declares: the one after "(*" in a
     * pointer to a function, else the last one before its ';' (braces
     * skipped, so a struct's fields do not count). */
    for (p = decls; (p = strstr(p, "typedef")) != NULL; p = semi) {
        const char *q, *name = NULL, *name_end = NULL, *star;
        int depth = 0;
        for (semi = p; *semi && !(*semi == ';' && depth == 0); semi++)
            depth += *semi == '{' ? 1 : *semi == '}' ? -1 : 0;
        assert_true(*semi == ';');
        star = strstr(p, "(*");
        if (star && star < semi) {
            for (name = star + 2; isspace((unsigned char)*name); name++)
                ;
            for (name_end = name; c_ident(*name_end); name_end++)
                ;
        } else {
            for (q = p + 7, depth = 0; q < semi; q++) {
                depth += *q == '{' ? 1 : *q == '}' ? -1 : 0;
                if (depth == 0 && c_ident(*q) && !c_ident(q[-1]) &&
                    !isdigit((unsigned char)*q)) {
                    for (name = q, name_end = q; c_ident(*name_end); name_end++)
                        ;
                    q = name_end - 1;
                }
            }
        }
        assert_true(name != NULL && name_end > name);
        names_add(&a->types, name, (size_t)(name_end - name));
    }

    /* Statuses: the constants of "typedef enum tsb_status { ... }". */
    status = strstr(decls, "typedef enum tsb_status");
    assert_non_null(status);
    semi = strchr(status, '}');
    assert_non_null(semi);
    for (p = status; p < semi; p++) {
        const char *w = p;
        if ((p != status && c_ident(p[-1])) || strncmp(p, "TSB_", 4) != 0)
            continue;
        while (c_ident(*p))
            p++;
        names_add(&a->statuses, w, (size_t)(p - w));
        p--;
    }
    free(code);
    free(decls);

    /* What the parser must have found, so that it is known to work. */
    assert_true(names_has(&a->functions, "tsb_version", 11));
    assert_true(names_has(&a->functions, "tsb_free", 8));
    assert_false(names_has(&a->functions, "tsb_progress_fn", 15));
    assert_true(names_has(&a->types, "tsb_progress_fn", 15));
    assert_true(names_has(&a->types, "tsb_model", 9));
    assert_true(names_has(&a->statuses, "TSB_ERR_NULL", 12));
    assert_int_equal(a->statuses.n, TSB_STATUS_COUNT);
}

static void api_free(api *a)
{
    names_free(&a->functions);
    names_free(&a->types);
    names_free(&a->constants);
    names_free(&a->statuses);
    names_free(&a->all);
}

/* ------------------------------------------------------------------ */
/* groff                                                               */
/* ------------------------------------------------------------------ */

/* Runs args[0] from PATH with both outputs collected (cli_run.h). */
static void run_tool(const char *const *args, run_result *r)
{
    int in[2], out[2], err[2];
    child c;

    assert_int_equal(pipe(in), 0);
    assert_int_equal(pipe(out), 0);
    assert_int_equal(pipe(err), 0);
    c.pid = fork();
    assert_true(c.pid >= 0);
    if (c.pid == 0)
        child_exec((char *const *)args, NULL, in, out, err);
    close(in[0]);
    close(out[1]);
    close(err[1]);
    c.in = in[1];
    c.out = out[0];
    c.err = err[0];
    collect(&c, NULL, r);
}

static void groff_clean(const char *relative, const char *device)
{
    char *path = join(TSB_SOURCE_DIR, relative);
    const char *args[8];
    run_result r;
    int n = 0;

    args[n++] = "groff";
    args[n++] = "-man";
    args[n++] = "-ww";
    args[n++] = "-z";
    if (device)
        args[n++] = device;
    args[n++] = path;
    args[n] = NULL;
    run_tool(args, &r);
    free(path);
    if (r.status == 127)
        print_error("groff is not installed (Debian: groff-base)\n");
    if (r.status != 0 || r.err[0] != '\0') {
        print_error("groff -man -ww -z %s%s%s: exit status %d, stderr:\n%s\n",
                    device ? device : "", device ? " " : "", relative,
                    r.status, r.err);
        run_free(&r);
        fail();
    }
    run_free(&r);
}

static void test_groff_program_page(void **state)
{
    (void)state;
    groff_clean(PROGRAM_PAGE, NULL);
    groff_clean(PROGRAM_PAGE, "-Tutf8");
}

static void test_groff_library_page(void **state)
{
    (void)state;
    groff_clean(LIBRARY_PAGE, NULL);
    groff_clean(LIBRARY_PAGE, "-Tutf8");
}

/* ------------------------------------------------------------------ */
/* tsbrdf.1                                                            */
/* ------------------------------------------------------------------ */

static void test_program_page_sections(void **state)
{
    static const char *const titles[] = {
        "NAME", "SYNOPSIS", "DESCRIPTION", "OPTIONS", "COMMANDS",
        "MATERIAL OPTIONS", "PRESETS", "EXIT STATUS", "ENVIRONMENT", "FILES",
        "EXAMPLES", "SEE ALSO", NULL};
    report r = {{NULL, 0, 0}};
    page pg;
    const char *b, *e;

    (void)state;
    page_load(&pg, PROGRAM_PAGE);
    require_sections(&pg, titles, &r);
    if (page_section(&pg, ".SH", "SEE ALSO", &b, &e)) {
        if (!has_word(b, e, "libtsbrdf"))
            report_add(&r, "%s: SEE ALSO does not name %s", pg.name,
                       "libtsbrdf(3)");
    }
    page_free(&pg);
    report_check(&r, PROGRAM_PAGE);
}

static void test_every_command_documented(void **state)
{
    report r = {{NULL, 0, 0}};
    const char *b, *e, *sb, *se, *p;
    help h;
    page pg;
    size_t i;

    (void)state;
    help_load(&h);
    page_load(&pg, PROGRAM_PAGE);
    assert_true(page_section(&pg, ".SH", "SYNOPSIS", &sb, &se));
    for (i = 0; i < h.count; i++) {
        char line[128];
        snprintf(line, sizeof line, "tsbrdf %s", h.cmd[i].name);
        if (!command_section(&pg, h.cmd[i].name, &b, &e))
            report_add(&r, "command '%s': no subsection .SS \"tsbrdf %s\"",
                       h.cmd[i].name, h.cmd[i].name);
        if (!has_word(sb, se, line))
            report_add(&r, "command '%s': not in the SYNOPSIS (%s)",
                       h.cmd[i].name, line);
    }
    /* The other way: every subsection of COMMANDS is a command. */
    assert_true(page_section(&pg, ".SH", "COMMANDS", &b, &e));
    for (p = b; p < e; p++) {
        if (starts_line(pg.text, p) && strncmp(p, ".SS", 3) == 0) {
            const char *t = p + 3, *eol = strchr(p, '\n');
            char title[128];
            size_t k, len;
            int known = 0;
            while (*t == ' ' || *t == '"')
                t++;
            if (strncmp(t, "tsbrdf ", 7) == 0)
                t += 7;
            for (len = 0; t + len < eol && c_ident(t[len]); len++)
                ;
            snprintf(title, sizeof title, "%.*s", (int)len, t);
            for (k = 0; k < h.count; k++)
                known |= strcmp(h.cmd[k].name, title) == 0;
            if (!known)
                report_add(&r, "COMMANDS has '%s'%s, which is no command",
                           title, "");
        }
    }
    page_free(&pg);
    help_free(&h);
    report_check(&r, PROGRAM_PAGE);
}

/* Whether every command lists the option (-h and --help do). */
static int in_every_command(const help *h, const char *opt)
{
    size_t i;
    for (i = 0; i < h->count; i++)
        if (!names_has(&h->cmd[i].own, opt, strlen(opt)))
            return 0;
    return 1;
}

static void test_every_option_documented(void **state)
{
    report r = {{NULL, 0, 0}};
    const char *ob, *oe, *mb, *me, *b, *e;
    help h;
    page pg;
    size_t i, k;

    (void)state;
    help_load(&h);
    page_load(&pg, PROGRAM_PAGE);
    assert_true(page_section(&pg, ".SH", "OPTIONS", &ob, &oe));
    assert_true(page_section(&pg, ".SH", "MATERIAL OPTIONS", &mb, &me));

    for (k = 0; k < h.global.n; k++)
        if (!has_entry(ob, oe, h.global.v[k]))
            report_add(&r, "tsbrdf %s: no entry in OPTIONS%s", h.global.v[k],
                       "");

    for (i = 0; i < h.count; i++) {
        const command *c = &h.cmd[i];
        int section = command_section(&pg, c->name, &b, &e);
        for (k = 0; k < c->own.n; k++) {
            const char *o = c->own.v[k];
            if (!has_word(pg.text, pg.end, o)) {
                report_add(&r, "%s: option %s is not in the page", c->name, o);
            } else if (in_every_command(&h, o)) {
                /* Taken by every command (-h, --help): described once,
                 * in OPTIONS. */
                if (!has_entry(ob, oe, o))
                    report_add(&r, "option %s of every command has no entry "
                                   "in OPTIONS%s",
                               o, "");
            } else if (section && !has_entry(b, e, o)) {
                report_add(&r, "%s: option %s has no entry in its section",
                           c->name, o);
            }
        }
        for (k = 0; k < c->material.n; k++)
            if (!has_entry(mb, me, c->material.v[k]))
                report_add(&r, "material option %s (of %s) has no entry in "
                               "MATERIAL OPTIONS",
                           c->material.v[k], c->name);
        if (section && c->material.n > 0 &&
            !has_word(b, e, "MATERIAL OPTIONS"))
            report_add(&r, "%s takes the material options: its section "
                           "does not say so (MATERIAL OPTIONS)%s",
                       c->name, "");
    }
    page_free(&pg);
    help_free(&h);
    report_check(&r, PROGRAM_PAGE);
}

/* A long option in the page that no command and not tsbrdf takes. */
static void test_no_stale_options(void **state)
{
    report r = {{NULL, 0, 0}};
    names known;
    help h;
    page pg;
    const char *p;
    size_t i, k;

    (void)state;
    memset(&known, 0, sizeof known);
    help_load(&h);
    for (k = 0; k < h.global.n; k++)
        names_add(&known, h.global.v[k], strlen(h.global.v[k]));
    for (i = 0; i < h.count; i++) {
        for (k = 0; k < h.cmd[i].own.n; k++)
            names_add(&known, h.cmd[i].own.v[k], strlen(h.cmd[i].own.v[k]));
        for (k = 0; k < h.cmd[i].material.n; k++)
            names_add(&known, h.cmd[i].material.v[k],
                      strlen(h.cmd[i].material.v[k]));
    }
    page_load(&pg, PROGRAM_PAGE);
    for (p = pg.text; *p; p++) {
        const char *w = p;
        char word[128];
        if (!(p[0] == '-' && p[1] == '-' && islower((unsigned char)p[2])) ||
            (p != pg.text && name_char(p[-1])))
            continue;
        for (p += 2; name_char(*p) && *p != '_'; p++)
            ;
        if (names_has(&known, w, (size_t)(p - w))) {
            p--;
            continue;
        }
        snprintf(word, sizeof word, "%.*s", (int)(p - w), w);
        report_add(&r, "the page describes %s, which nothing accepts%s", word,
                   "");
        p--;
    }
    names_free(&known);
    page_free(&pg);
    help_free(&h);
    report_check(&r, PROGRAM_PAGE);
}

static void test_every_preset_documented(void **state)
{
    report r = {{NULL, 0, 0}};
    const char *b, *e;
    page pg;
    size_t i;

    (void)state;
    page_load(&pg, PROGRAM_PAGE);
    assert_true(page_section(&pg, ".SH", "PRESETS", &b, &e));
    assert_true(tsb_preset_count() > 0);
    for (i = 0; i < tsb_preset_count(); i++)
        if (!has_entry(b, e, tsb_preset_at(i)->name))
            report_add(&r, "preset %s is not in PRESETS%s",
                       tsb_preset_at(i)->name, "");
    page_free(&pg);
    report_check(&r, PROGRAM_PAGE);
}

/* Every getenv("NAME") of the sources in ENVIRONMENT. */
static void scan_getenv(const char *dir, names *vars)
{
    char *path = join(TSB_SOURCE_DIR, dir);
    DIR *d = opendir(path);
    struct dirent *ent;

    free(path);
    assert_non_null(d);
    while ((ent = readdir(d)) != NULL) {
        size_t len = strlen(ent->d_name);
        char *file, *text;
        const char *p;
        if (len < 3 || strcmp(ent->d_name + len - 2, ".c") != 0)
            continue;
        file = join(dir, ent->d_name);
        text = read_source(file);
        free(file);
        for (p = text; (p = strstr(p, "getenv(\"")) != NULL;) {
            const char *q;
            p += strlen("getenv(\"");
            q = strchr(p, '"');
            if (q)
                names_add(vars, p, (size_t)(q - p));
        }
        free(text);
    }
    closedir(d);
}

static void test_environment_documented(void **state)
{
    report r = {{NULL, 0, 0}};
    const char *b, *e;
    names vars;
    page pg;
    size_t i;

    (void)state;
    memset(&vars, 0, sizeof vars);
    scan_getenv("src/tool", &vars);
    scan_getenv("src/tool/bench", &vars);
    scan_getenv("src/tool/plot", &vars);
    scan_getenv("src/core", &vars);
    scan_getenv("src/io", &vars);
    page_load(&pg, PROGRAM_PAGE);
    assert_true(page_section(&pg, ".SH", "ENVIRONMENT", &b, &e));
    /* OpenMP's own variable, read by its runtime for the library. */
    names_add(&vars, "OMP_NUM_THREADS", 15);
    for (i = 0; i < vars.n; i++)
        if (!has_entry(b, e, vars.v[i]))
            report_add(&r, "environment variable %s is not in ENVIRONMENT%s",
                       vars.v[i], "");
    names_free(&vars);
    page_free(&pg);
    report_check(&r, PROGRAM_PAGE);
}

/* ------------------------------------------------------------------ */
/* libtsbrdf.3                                                         */
/* ------------------------------------------------------------------ */

static void test_library_page_sections(void **state)
{
    static const char *const titles[] = {
        "NAME", "SYNOPSIS", "DESCRIPTION", "TYPES", "CONSTANTS", "FUNCTIONS",
        "RETURN VALUES", "THREAD SAFETY", "EXAMPLES", "SEE ALSO", NULL};
    report r = {{NULL, 0, 0}};
    const char *b, *e;
    page pg;

    (void)state;
    page_load(&pg, LIBRARY_PAGE);
    require_sections(&pg, titles, &r);
    if (page_section(&pg, ".SH", "SYNOPSIS", &b, &e)) {
        if (!has_word(b, e, "#include <tsbrdf.h>"))
            report_add(&r, "%s: the SYNOPSIS has no %s", pg.name,
                       "#include <tsbrdf.h>");
        if (!has_word(b, e, "-ltsbrdf"))
            report_add(&r, "%s: the SYNOPSIS does not say %s", pg.name,
                       "-ltsbrdf");
    }
    if (page_section(&pg, ".SH", "SEE ALSO", &b, &e) &&
        !has_word(b, e, "tsbrdf"))
        report_add(&r, "%s: SEE ALSO does not name %s", pg.name, "tsbrdf(1)");
    page_free(&pg);
    report_check(&r, LIBRARY_PAGE);
}

/* How a name must be present in a section. */
typedef enum presence {
    MENTION,   /* anywhere                                   */
    PROTOTYPE, /* "name(" as in a prototype                  */
    ENTRY,     /* in the tag of a .TP entry                   */
    HEADING    /* as the title of a .SS subsection            */
} presence;

/* Every name of list in the section title (NULL: the whole page). */
static void require_names(const page *pg, const names *list,
                          const char *title, presence how, const char *what,
                          report *r)
{
    const char *b = pg->text, *e = pg->end, *sb, *se;
    size_t i;

    if (title && !page_section(pg, ".SH", title, &b, &e)) {
        report_add(r, "%s: no section %s", pg->name, title);
        return;
    }
    for (i = 0; i < list->n; i++) {
        const char *n = list->v[i];
        int ok = how == PROTOTYPE ? has_prototype(b, e, n)
                 : how == ENTRY   ? has_entry(b, e, n)
                 : how == HEADING ? page_section(pg, ".SS", n, &sb, &se) &&
                                        sb > b && sb < e
                                  : has_word(b, e, n);
        if (!ok)
            report_add(r, what, n, title ? title : "the page");
    }
}

/* Which names of the header must be where in libtsbrdf.3 (the state of
 * test_library_names). */
typedef struct name_rule {
    size_t list;         /* offsetof(api, the list)          */
    const char *section; /* the .SH title, NULL: anywhere    */
    presence how;
    const char *problem; /* "... %s ... %s": name, section   */
} name_rule;

static name_rule rules[] = {
    {offsetof(api, functions), "FUNCTIONS", PROTOTYPE,
     "function %s has no prototype in %s"},
    {offsetof(api, types), "TYPES", HEADING, "type %s has no subsection in %s"},
    {offsetof(api, statuses), "RETURN VALUES", ENTRY,
     "status %s has no entry in %s"},
    {offsetof(api, constants), NULL, MENTION, "constant %s is not in %s"},
};

static void test_library_names(void **state)
{
    const name_rule *rule = *state;
    report r = {{NULL, 0, 0}};
    page pg;
    api a;

    api_load(&a);
    page_load(&pg, LIBRARY_PAGE);
    require_names(&pg, (const names *)((const char *)&a + rule->list),
                  rule->section, rule->how, rule->problem, &r);
    page_free(&pg);
    api_free(&a);
    report_check(&r, LIBRARY_PAGE);
}

/* A tsb_ or TSB_ name in a page that the header does not declare (nor the
 * sources read as an environment variable); one that ends in '_'
 * ("TSB_EFFECT_*") must begin some name. */
static void stale_names(const char *relative, const api *a, const names *env,
                        report *r)
{
    page pg;
    const char *p;

    page_load(&pg, relative);
    for (p = pg.text; *p; p++) {
        const char *w = p;
        size_t len, i;
        int known;
        char word[128];
        if ((p != pg.text && c_ident(p[-1])) ||
            !(strncmp(p, "tsb_", 4) == 0 || strncmp(p, "TSB_", 4) == 0))
            continue;
        while (c_ident(*p))
            p++;
        len = (size_t)(p - w);
        known = names_has(&a->all, w, len) || names_has(env, w, len);
        for (i = 0; !known && w[len - 1] == '_' && i < a->all.n; i++)
            known = strncmp(a->all.v[i], w, len) == 0;
        if (!known) {
            snprintf(word, sizeof word, "%.*s", (int)len, w);
            report_add(r, "%s names %s, which tsbrdf.h does not declare",
                       relative, word);
        }
        p--;
    }
    page_free(&pg);
}

static void test_no_stale_names(void **state)
{
    report r = {{NULL, 0, 0}};
    api a;

    names env = {NULL, 0, 0};

    (void)state;
    api_load(&a);
    scan_getenv("src/tool", &env);
    scan_getenv("src/tool/bench", &env);
    scan_getenv("src/tool/plot", &env);
    scan_getenv("src/core", &env);
    scan_getenv("src/io", &env);
    stale_names(LIBRARY_PAGE, &a, &env, &r);
    stale_names(PROGRAM_PAGE, &a, &env, &r);
    names_free(&env);
    api_free(&a);
    report_check(&r, "man pages");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_groff_program_page),
        cmocka_unit_test(test_groff_library_page),
        cmocka_unit_test(test_program_page_sections),
        cmocka_unit_test(test_every_command_documented),
        cmocka_unit_test(test_every_option_documented),
        cmocka_unit_test(test_no_stale_options),
        cmocka_unit_test(test_every_preset_documented),
        cmocka_unit_test(test_environment_documented),
        cmocka_unit_test(test_library_page_sections),
        {"test_every_function_documented", test_library_names, NULL, NULL,
         &rules[0]},
        {"test_every_type_documented", test_library_names, NULL, NULL,
         &rules[1]},
        {"test_every_status_documented", test_library_names, NULL, NULL,
         &rules[2]},
        {"test_every_constant_documented", test_library_names, NULL, NULL,
         &rules[3]},
        cmocka_unit_test(test_no_stale_names),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
