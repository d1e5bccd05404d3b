/* cmd_eval.c - "tsbrdf eval": rho (eq. 12) or the ratio of eq. (23) at
 * paper angles, from the command line or standard input. */
#include "cli.h"

#include "driver.h"
#include "triples.h"

#include <tsbrdf.h>

typedef struct eval_opts {
    cli_base base;
    int ratio;       /* --ratio                          */
    int pdf;         /* --pdf                            */
    int path;        /* --path: an index of paths[]      */
    tsb_model model;
} eval_opts;

/* In the order of tsb_path. */
static const char *const paths[] = {"vector", "paper", NULL};

static const cli_opt eval_options[] = {
    {.name = "--ratio", .type = CLI_FLAG,
     .field = offsetof(eval_opts, ratio),
     .help = "print eq. 23, rho(PSI; THETA, PHI) / rho(PSI; PSI, 0)\n"
             "instead of rho (needs PSI < 90)"},
    {.name = "--pdf", .type = CLI_FLAG, .field = offsetof(eval_opts, pdf),
     .help = "append the density (per unit solid angle) with\n"
             "which 'tsbrdf sample' draws THETA, PHI for PSI\n"
             "(tsb_pdf), for multiple importance sampling"},
    {.name = "--path", .type = CLI_ENUM, .arg = "vector|paper",
     .names = paths, .field = offsetof(eval_opts, path),
     .help = "how G / (cos psi cos theta) is computed: 'vector',\n"
             "the closed vector form (default), or 'paper', eq. 14\n"
             "with Table I and eqs. 21"},
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] [--ratio] [--pdf] [--path vector|paper]\n"
    "                   [PSI THETA PHI]",
    "Prints the BRDF rho of the material (1/sr, without a cosine factor, "
    "eq. 12)\n"
    "for light from incidence angle PSI and viewing direction (THETA, PHI), "
    "all\n"
    "in degrees, as one line 'R G B' with 17 significant digits (with --pdf\n"
    "'R G B PDF'). Any finite angle is accepted; directions below the\n"
    "horizon give 0 0 0.\n\n" CLI_TRIPLES_HELP,
    "  0  every triple was printed\n"
    "  1  a malformed line on standard input; a value with no finite limit\n"
    "     (masking off at a grazing direction); --ratio with PSI >= 90 or\n"
    "     with a reference rho(PSI; PSI, 0) of 0; standard output not\n"
    "     writable\n"
    "  2  a usage error: an unknown or bad option, a bad angle on the "
    "command\n"
    "     line, or a number of angles other than 0 or 3",
    CLI_VERBOSE_MATERIAL("eval")};

static int eval_one(void *p, const double a[3], long line)
{
    const eval_opts *e = p;
    double rgb[TSB_CHANNELS];
    tsb_status st;

    st = e->ratio ? tsb_eval_ratio_deg(&e->model, a[0], a[1], a[2], rgb)
                  : tsb_eval_deg(&e->model, a[0], a[1], a[2], rgb);
    if (st != TSB_OK) {
        char where[160];
        cli_triple_where(where, sizeof where, a, line);
        /* The library says TSB_ERR_DIVERGENT both when rho itself has no
         * finite value (masking off, grazing) and when the reference
         * rho(PSI; PSI, 0) is 0: rho alone tells them apart. */
        if (e->ratio && st == TSB_ERR_DIVERGENT &&
            tsb_eval_deg(&e->model, a[0], a[1], a[2], rgb) == TSB_OK) {
            cli_error(e->base.cmd,
                      "%s: eq. 23 has no value: the reference rho(PSI; PSI, "
                      "0) is 0 (no diffuse and no specular term)",
                      where);
            return CLI_FAIL;
        }
        cli_error(e->base.cmd, "%s: %s%s", where, tsb_strerror(st),
                  e->ratio && st == TSB_ERR_RANGE
                      ? " (the ratio of eq. 23 needs PSI < 90)"
                      : "");
        return CLI_FAIL;
    }
    if (e->pdf) {
        double pdf;
        tsb_vec3 w_i = tsb_dir_deg(a[0], 180.0), w_o = tsb_dir_deg(a[1], a[2]);
        st = tsb_pdf(&e->model, w_i, w_o, &pdf);
        /* light from below the horizon is never sampled: density 0 */
        if (st == TSB_ERR_RANGE && !(w_i.z > 0.0)) {
            pdf = 0.0;
            st = TSB_OK;
        }
        if (st != TSB_OK) {
            char where[160];
            cli_triple_where(where, sizeof where, a, line);
            cli_error(e->base.cmd, "%s: pdf: %s", where, tsb_strerror(st));
            return CLI_FAIL;
        }
        printf("%.17g %.17g %.17g %.17g\n", rgb[0], rgb[1], rgb[2], pdf);
        return ferror(stdout) ? CLI_FAIL : CLI_OK;
    }
    return cli_triple_print(rgb);
}

static int run(cli_base *b)
{
    eval_opts *e = (eval_opts *)b;
    int rc;

    if (b->nwords != 0 && b->nwords != 3)
        return cli_usage(b->cmd,
                         "give three angles PSI THETA PHI, or none to read "
                         "them from standard input (got %d)",
                         b->nwords);
    if ((rc = cli_model(b, (tsb_path)e->path, &e->model)) != CLI_OK)
        return rc;
    if (b->nwords == 0)
        return cli_triples_stdin(b->cmd, eval_one, e);
    {
        double a[3];
        rc = cli_triple_parse(b->cmd, b->words, a);
        return rc != CLI_OK ? rc : eval_one(e, a, 0);
    }
}

const cli_command cli_eval_command = {
    .name = "eval", .summary = "print rho (or eq. 23) at paper angles",
    .help = &help, .options = {eval_options}, .material = 1, .words = 3,
    .size = sizeof(eval_opts), .run = run};
