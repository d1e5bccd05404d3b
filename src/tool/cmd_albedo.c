/* cmd_albedo.c - "tsbrdf albedo": the directional-hemispherical
 * reflectance per channel for each incidence angle, with its quadrature
 * error estimate (one library call per angle). */
#include "cli.h"

#include "args.h"
#include "numbers.h"
#include "options.h"

#include <tsbrdf.h>

#include <stdio.h>
#include <string.h>

enum { ALBEDO_PSI = 1, ALBEDO_SAMPLES };

#define TSB_STR_(x) #x
#define TSB_XSTR(x) TSB_STR_(x)

static const cli_option albedo_options[] = {
    {"--psi", NULL, "LIST", ALBEDO_PSI,
     "incidence angles in degrees, each in [0, 90), comma-\n"
     "separated, at most 1024 (default 0,15,30,45,60,75,85)"},
    {"--samples", NULL, "N", ALBEDO_SAMPLES,
     "Gauss-Legendre points per axis of the facet-normal\n"
     "integral, 16 <= N <= " TSB_XSTR(TSB_ALBEDO_MAX_SAMPLES)
     " (default " TSB_XSTR(TSB_ALBEDO_DEFAULT_SAMPLES) ")"},
    {NULL, NULL, NULL, 0, NULL}};

const cli_help cli_albedo_help = {
    "[MATERIAL OPTIONS] [--psi LIST] [--samples N]",
    "Prints, for each incidence angle PSI, the directional-hemispherical\n"
    "reflectance A(PSI) = integral of rho cos(theta) over the outgoing\n"
    "hemisphere, per channel, and an estimate of its quadrature error:\n"
    "one line 'PSI A_R A_G A_B ERR_R ERR_G ERR_B' (the albedo with 17\n"
    "significant digits, the error estimates with 3)\n"
    "after a header line starting with '#'. The diffuse term gives\n"
    "pi rho_d exactly; the facet term is integrated over the facet normal\n"
    "(the error estimate is the larger difference between the rules with\n"
    "N, N/2 and N/4 points per axis). With the normalized form (--ks 1)\n"
    "and fresnel off, A <= 1 within the error. Cost: about 1.3 N^2\n"
    "evaluations per angle.",
    albedo_options, 1,
    "  0  the table was printed\n"
    "  1  standard output not writable\n"
    "  2  a usage error: an unknown or bad option, an angle outside [0, 90),\n"
    "     an argument",
    CLI_VERBOSE_MATERIAL("albedo")};

#define MAX_PSI 1024

int cli_albedo(const cli_command *self, int argc, char **argv)
{
    const char *cmd = self->name, *value;
    const cli_option *opt;
    cli_material_args mat;
    cli_arg_kind kind;
    cli_args args;
    tsb_model model;
    double psi[MAX_PSI] = { 0, 15, 30, 45, 60, 75, 85 };
    int npsi = 7, samples = TSB_ALBEDO_DEFAULT_SAMPLES, rc;

    cli_material_init(&mat);
    cli_args_init(&args, self, argc, argv, albedo_options, &mat, 0);
    while ((kind = cli_args_next(&args, &opt, &value)) == CLI_ARG_OPTION) {
        switch (opt->id) {
        case ALBEDO_PSI:
            if (cli_double_list(cmd, "--psi", value, CLI_NONNEG, psi, MAX_PSI, &npsi) != 0)
                return cli_hint(cmd);
            for (int i = 0; i < npsi; ++i)
                if (!(psi[i] < 90.0))
                    return cli_usage(cmd, "--psi: %g is out of range (must be in [0, 90))", psi[i]);
            break;
        case ALBEDO_SAMPLES:
            if (cli_int(cmd, "--samples", value, 16, TSB_ALBEDO_MAX_SAMPLES, &samples) != 0)
                return cli_hint(cmd);
            break;
        }
    }
    if (kind != CLI_ARG_END) return kind == CLI_ARG_HELP ? CLI_OK : CLI_USAGE;
    if ((rc = cli_material_build(&mat, cmd, TSB_PATH_VECTOR, &model)) != CLI_OK)
        return rc;
    cli_material_detail(&mat, cmd, &model);

    printf("# psi_deg albedo_R albedo_G albedo_B error_R error_G error_B (samples %d)\n", samples);
    for (int i = 0; i < npsi; ++i) {
        double a[TSB_CHANNELS], e[TSB_CHANNELS];
        tsb_status st = tsb_albedo_deg(&model, psi[i], samples, a, e);
        if (st != TSB_OK) return cli_status(cmd, "albedo", st, NULL);
        printf("%.17g %.17g %.17g %.17g %.3g %.3g %.3g\n", psi[i], a[0], a[1], a[2], e[0], e[1], e[2]);
    }
    return CLI_OK;
}
