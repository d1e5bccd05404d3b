/* args.c - the command-line parser (rules in args.h): one loop for every
 * command, reading each value by the type its row gives. */
#include "args.h"

#include "numbers.h"

#include <stdlib.h>
#include <string.h>

/* help.c prints -v with the command's own cli_help.verbose instead. */
const cli_opt cli_report_options[] = {
    {.name = "-q", .alias = "--quiet", .type = CLI_FLAG,
     .field = offsetof(cli_base, quiet),
     .help = "print nothing on standard error but errors: no\n"
     "progress, no details (it wins over -v)"},
    {.name = "-v", .alias = "--verbose", .type = CLI_FLAG,
     .field = offsetof(cli_base, verbose),
     .help = "print details on standard error, each line\n"
     "'tsbrdf: CMD: ...'"},
    CLI_OPT_END};

const cli_opt *cli_option_find(const cli_opt *table, const char *name,
                               size_t len)
{
    for (; table && table->name; table++) {
        if (strlen(table->name) == len && strncmp(table->name, name, len) == 0)
            return table;
        if (table->alias && strlen(table->alias) == len &&
            strncmp(table->alias, name, len) == 0)
            return table;
    }
    return NULL;
}

/* A word like "-30", "-.5" or "-inf" is a (negative) number, not an
 * option: strtod reads all of it. */
static int is_number(const char *word)
{
    char *end;
    (void)strtod(word, &end);
    return end != word && *end == '\0';
}

/* The row of word[0..len) among the tables b's command takes. */
static const cli_opt *find(const cli_base *b, const char *word, size_t len)
{
    const cli_opt *o = NULL;
    int i;

    for (i = 0; !o && i < CLI_MAX_TABLES && b->self->options[i]; i++)
        o = cli_option_find(b->self->options[i], word, len);
    if (!o)
        o = cli_option_find(cli_report_options, word, len);
    if (!o && b->self->material)
        o = cli_option_find(cli_material_options, word, len);
    return o;
}

/* Stores value as o's type says. 0, or -1 after printing what is wrong
 * with it. */
static int take(cli_base *b, const cli_opt *o, const char *value)
{
    char *base = (char *)b;
    void *field = base + o->field;
    int *count = o->count ? (int *)(void *)(base + o->count) : NULL;
    const char *cmd = b->cmd;
    int one, rc = 0;

    switch (o->type) {
    case CLI_FLAG:
        *(int *)field = 1;
        break;
    case CLI_INT:
        rc = cli_int(cmd, o->name, value, o->lo, o->hi, field);
        break;
    case CLI_REAL:
        rc = cli_double(cmd, o->name, value, (cli_bound)o->lo, field);
        break;
    case CLI_RGB:
        rc = cli_double_rgb(cmd, o->name, value, (cli_bound)o->lo, field);
        break;
    case CLI_REALS:
        return cli_double_list(cmd, o->name, value, (cli_bound)o->lo, field,
                               o->max, count ? count : &one);
    case CLI_INTS:
        return cli_int_list(cmd, o->name, value, o->lo, o->hi, field, o->max,
                            count ? count : &one);
    case CLI_FILE:
        if (value[0] == '\0') {
            cli_error(cmd, "%s: the file name is empty", o->name);
            return -1;
        }
        *(const char **)field = value;
        break;
    case CLI_STRING:
        *(const char **)field = value;
        break;
    case CLI_ENUM:
        rc = cli_choice(cmd, o->name, value, o->names, field);
        break;
    case CLI_CALL:
        rc = o->set(b, cmd, o, value);
        break;
    }
    if (rc == 0 && count)
        *count = 1;
    return rc != 0 ? -1 : 0;
}

int cli_parse(cli_base *b, int argc, char **argv)
{
    const char *cmd = b->cmd;
    int next = 1, options_done = 0;

    while (next < argc) {
        const char *word = argv[next++], *eq, *value = NULL;
        const cli_opt *o;
        size_t len;

        if (options_done || word[0] != '-' || word[1] == '\0' ||
            is_number(word)) {
            if (b->nwords == b->self->words || b->nwords == CLI_MAX_WORDS)
                return cli_usage(cmd, "unexpected argument '%s'", CLI_Q(word));
            b->words[b->nwords++] = word;
            continue;
        }
        if (strcmp(word, "--") == 0) {
            options_done = 1;
            continue;
        }
        if (strcmp(word, "-h") == 0 || strcmp(word, "--help") == 0) {
            cli_help_print(b->self, stdout);
            return -1;
        }
        /* Only long options carry "=VALUE"; "-o=x" would be ambiguous. */
        eq = word[1] == '-' ? strchr(word, '=') : NULL;
        len = eq ? (size_t)(eq - word) : strlen(word);
        o = find(b, word, len);
        if (!o)
        {
            char name[CLI_QUOTE_SIZE * 2];
            snprintf(name, sizeof name, "%.*s", (int)len, word);
            return cli_usage(cmd, "unknown option '%s'", CLI_Q(name));
        }
        if (!o->arg && eq)
            return cli_usage(cmd, "%s takes no value (got '%s')", o->name,
                             CLI_Q(word));
        if (o->arg) {
            if (eq)
                value = eq + 1;
            else if (next < argc)
                value = argv[next++];
            else
                return cli_usage(cmd, "%s needs a value (%s %s)", o->name,
                                 o->name, o->arg);
        }
        if (take(b, o, value) != 0)
            return cli_hint(cmd);
    }
    return CLI_OK;
}

int cli_choice(const char *cmd, const char *what, const char *text,
               const char *const *names, int *index)
{
    char list[256] = "";
    int i;

    for (i = 0; names[i]; i++) {
        if (strcmp(text, names[i]) == 0) {
            *index = i;
            return 0;
        }
    }
    for (i = 0; names[i]; i++) {
        if (i > 0)
            strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, names[i], sizeof list - strlen(list) - 1);
    }
    cli_error(cmd, "%s: '%s' is not one of %s", what, CLI_Q(text), list);
    return -1;
}

int cli_output_check(const char *cmd, const char *output, const char *ext)
{
    if (!output)
        return cli_usage(cmd, "no output file (give -o FILE%s)", ext);
    if (output[0] == '\0')
        return cli_usage(cmd, "-o: the file name is empty");
    return CLI_OK;
}
