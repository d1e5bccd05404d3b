/* help.c - a command's --help, printed from the same option tables the
 * parser reads, so it lists exactly what the command accepts. */
#include "cli.h"

#include "args.h"
#include "options.h"

#include <string.h>

#define HELP_COLUMN 24 /* where the description of an option starts */

static void print_option(FILE *out, const cli_opt *o)
{
    char left[128];
    const char *text = o->help, *nl;
    int width;

    width = snprintf(left, sizeof left, "  %s%s%s%s%s", o->name,
                     o->alias ? ", " : "", o->alias ? o->alias : "",
                     o->arg ? " " : "", o->arg ? o->arg : "");
    fputs(left, out);
    if (width >= HELP_COLUMN - 1) {
        fputc('\n', out);
        width = 0;
    }
    fprintf(out, "%*s", HELP_COLUMN - width, "");
    while ((nl = strchr(text, '\n')) != NULL) {
        fprintf(out, "%.*s\n%*s", (int)(nl - text), text, HELP_COLUMN, "");
        text = nl + 1;
    }
    fprintf(out, "%s\n", text);
}

static void print_options(FILE *out, const cli_opt *o)
{
    for (; o && o->name; o++)
        print_option(out, o);
}

void cli_help_print(const cli_command *cmd, FILE *out)
{
    const cli_help *h = cmd->help;
    static const cli_opt help_option[] = {
        {.name = "-h", .alias = "--help", .help = "print this help and exit"},
        CLI_OPT_END};
    const cli_opt *own = cmd->options[0];
    int has_values = cmd->material || (own && own->name);
    const cli_opt *o;
    int i;

    fprintf(out, "usage: tsbrdf %s%s%s\n\n%s\n\n", cmd->name,
            h->usage[0] ? " " : "", h->usage, h->about);
    fputs("Options:\n", out);
    for (i = 0; i < CLI_MAX_TABLES && cmd->options[i]; i++)
        print_options(out, cmd->options[i]);
    /* -q and -v, which every command takes; -v says what it adds here. */
    for (o = cli_report_options; o->name; o++) {
        cli_opt row = *o;
        if (strcmp(o->name, "-v") == 0)
            row.help = h->verbose ? h->verbose
                                  : "accepted, as by every command; this "
                                    "one has\nno details to add";
        print_option(out, &row);
    }
    print_options(out, help_option);
    if (cmd->material) {
        fputs("\nMaterial options (values per channel take one number for "
              "all three, or R,G,B):\n",
              out);
        print_options(out, cli_material_options);
        fputs("\n  Every material option overrides the preset; what is not "
              "given keeps the\n"
              "  preset's value ('tsbrdf materials' shows them). The "
              "specular level is\n"
              "  given by at most one of --g, --specular, --ks (default: "
              "the preset's own\n"
              "  form and value); it is resolved last, from the final "
              "rho_d and c.\n",
              out);
    }
    if (has_values)
        fputs("\n  An option's value may follow as the next word or after "
              "'=' (--opt=VALUE).\n"
              "  A repeated option takes its last value. Words that read "
              "as numbers\n"
              "  (-30) are arguments, not options; '--' ends the options. "
              "Real numbers are\n"
              "  decimal or C99 hexadecimal (1e-3, 0x1p-3); integers "
              "(counts, sizes) are\n"
              "  decimal only (0x10 is an error).\n",
              out);
    fprintf(out, "\nExit status:\n%s\n", h->exit_status);
}
