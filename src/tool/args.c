/* args.c - the command-line scanner (rules in args.h). */
#include "args.h"

#include "progress.h"

#include <stdlib.h>
#include <string.h>

void cli_args_init(cli_args *a, const cli_command *cmd, int argc, char **argv,
                   const cli_option *options, cli_material_args *material,
                   int max_words)
{
    a->cmd = cmd;
    a->argc = argc;
    a->argv = argv;
    a->next = 1;
    a->options_done = 0;
    a->options = options;
    a->material = material;
    a->max_words = max_words < CLI_MAX_WORDS ? max_words : CLI_MAX_WORDS;
    a->nwords = 0;
}

const cli_option *cli_option_find(const cli_option *table, const char *name,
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

cli_arg_kind cli_args_next(cli_args *a, const cli_option **opt,
                           const char **value)
{
    const char *cmd = a->cmd->name;

    for (;;) {
        const char *word, *eq;
        const cli_option *o;
        size_t len;
        int material = 0;

        if (a->next >= a->argc)
            return CLI_ARG_END;
        word = a->argv[a->next++];
        if (a->options_done || word[0] != '-' || word[1] == '\0' ||
            is_number(word)) {
            if (a->nwords == a->max_words) {
                cli_usage(cmd, "unexpected argument '%s'", word);
                return CLI_ARG_ERROR;
            }
            a->words[a->nwords++] = word;
            continue;
        }
        if (strcmp(word, "--") == 0) {
            a->options_done = 1;
            continue;
        }
        if (strcmp(word, "-h") == 0 || strcmp(word, "--help") == 0) {
            cli_help_print(a->cmd, stdout);
            return CLI_ARG_HELP;
        }
        /* Only long options carry "=VALUE"; "-o=x" would be ambiguous. */
        eq = word[1] == '-' ? strchr(word, '=') : NULL;
        len = eq ? (size_t)(eq - word) : strlen(word);
        o = cli_option_find(a->options, word, len);
        if (!o)
            o = cli_option_find(cli_report_options, word, len);
        if (!o && a->material) {
            o = cli_option_find(cli_material_options, word, len);
            material = o != NULL;
        }
        if (!o) {
            cli_usage(cmd, "unknown option '%.*s'", (int)len, word);
            return CLI_ARG_ERROR;
        }
        if (!o->arg && eq) {
            cli_usage(cmd, "%s takes no value (got '%s')", o->name, word);
            return CLI_ARG_ERROR;
        }
        *value = NULL;
        if (o->arg) {
            if (eq) {
                *value = eq + 1;
            } else if (a->next < a->argc) {
                *value = a->argv[a->next++];
            } else {
                cli_usage(cmd, "%s needs a value (%s %s)", o->name, o->name,
                          o->arg);
                return CLI_ARG_ERROR;
            }
        }
        if (o->id == CLI_OPT_QUIET || o->id == CLI_OPT_VERBOSE ||
            o->id == CLI_OPT_PROGRESS) {
            cli_report_take(o->id); /* for the whole run (progress.h) */
            continue;
        }
        if (!material) {
            *opt = o;
            return CLI_ARG_OPTION;
        }
        if (cli_material_take(a->material, cmd, o, *value) != 0) {
            cli_hint(cmd);
            return CLI_ARG_ERROR;
        }
    }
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
    cli_error(cmd, "%s: '%s' is not one of %s", what, text, list);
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
