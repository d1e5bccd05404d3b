/* cmd_eval.c - "tsbrdf eval": rho (eq. 12) or the ratio of eq. (23) at
 * paper angles, from the command line or standard input. */
#include "cli.h"

#include "args.h"
#include "options.h"
#include "triples.h"

#include <tsbrdf.h>

enum { EVAL_RATIO = 1, EVAL_PATH };

static const cli_option eval_options[] = {
    {"--ratio", NULL, NULL, EVAL_RATIO,
     "print eq. 23, rho(PSI; THETA, PHI) / rho(PSI; PSI, 0)\n"
     "instead of rho (needs PSI < 90)"},
    {"--path", NULL, "vector|paper", EVAL_PATH,
     "how G / (cos psi cos theta) is computed: 'vector',\n"
     "the closed vector form (default), or 'paper', eq. 14\n"
     "with Table I and eqs. 21"},
    {NULL, NULL, NULL, 0, NULL}};

const cli_help cli_eval_help = {
    "[MATERIAL OPTIONS] [--ratio] [--path vector|paper]\n"
    "                   [PSI THETA PHI]",
    "Prints the BRDF rho of the material (1/sr, without a cosine factor, "
    "eq. 12)\n"
    "for light from incidence angle PSI and viewing direction (THETA, PHI), "
    "all\n"
    "in degrees, as one line 'R G B' with 17 significant digits. Any finite\n"
    "angle is accepted; directions below the horizon give 0 0 0.\n\n" CLI_TRIPLES_HELP,
    eval_options, 1,
    "  0  every triple was printed\n"
    "  1  a malformed line on standard input; a value with no finite limit\n"
    "     (masking off at a grazing direction); --ratio with PSI >= 90 or\n"
    "     with every term off; standard output not writable\n"
    "  2  a usage error: an unknown or bad option, a bad angle on the "
    "command\n"
    "     line, or a number of angles other than 0 or 3",
    CLI_VERBOSE_MATERIAL("eval")};

typedef struct eval_ctx {
    const char *cmd;
    tsb_model model;
    int ratio;
} eval_ctx;

static int eval_one(void *p, const double a[3], long line)
{
    const eval_ctx *e = p;
    double rgb[TSB_CHANNELS];
    tsb_status st;

    st = e->ratio ? tsb_eval_ratio_deg(&e->model, a[0], a[1], a[2], rgb)
                  : tsb_eval_deg(&e->model, a[0], a[1], a[2], rgb);
    if (st != TSB_OK) {
        char where[160];
        cli_triple_where(where, sizeof where, a, line);
        cli_error(e->cmd, "%s: %s%s", where, tsb_strerror(st),
                  e->ratio && st == TSB_ERR_RANGE
                      ? " (the ratio of eq. 23 needs PSI < 90)"
                      : "");
        return CLI_FAIL;
    }
    return cli_triple_print(rgb);
}

int cli_eval(const cli_command *self, int argc, char **argv)
{
    static const char *const paths[] = {"vector", "paper", NULL};
    const char *cmd = self->name, *value;
    const cli_option *opt;
    cli_material_args mat;
    cli_arg_kind kind;
    cli_args args;
    eval_ctx e;
    int path = TSB_PATH_VECTOR, rc;

    e.cmd = cmd;
    e.ratio = 0;
    cli_material_init(&mat);
    cli_args_init(&args, self, argc, argv, eval_options, &mat, 3);
    while ((kind = cli_args_next(&args, &opt, &value)) == CLI_ARG_OPTION) {
        switch (opt->id) {
        case EVAL_RATIO:
            e.ratio = 1;
            break;
        case EVAL_PATH:
            if (cli_choice(cmd, opt->name, value, paths, &path) != 0)
                return cli_hint(cmd);
            break;
        }
    }
    if (kind != CLI_ARG_END)
        return kind == CLI_ARG_HELP ? CLI_OK : CLI_USAGE;
    if (args.nwords != 0 && args.nwords != 3)
        return cli_usage(cmd,
                         "give three angles PSI THETA PHI, or none to read "
                         "them from standard input (got %d)",
                         args.nwords);
    rc = cli_material_build(&mat, cmd, (tsb_path)path, &e.model);
    if (rc != CLI_OK)
        return rc;
    cli_material_detail(&mat, cmd, &e.model);
    if (args.nwords == 0)
        return cli_triples_stdin(cmd, eval_one, &e);
    {
        double a[3];
        rc = cli_triple_parse(cmd, args.words, a);
        return rc != CLI_OK ? rc : eval_one(&e, a, 0);
    }
}
