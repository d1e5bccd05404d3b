/* cmd_albedo.c - "tsbrdf albedo": the directional-hemispherical
 * reflectance per channel for each incidence angle, with its quadrature
 * error estimate (one library call per angle). */
#include "cli.h"

#include "driver.h"
#include "numbers.h"

#include <tsbrdf.h>

#include <stdio.h>
#include <string.h>

#define TSB_STR_(x) #x
#define TSB_XSTR(x) TSB_STR_(x)

#define MAX_PSI 1024

typedef struct albedo_opts {
    cli_base base;
    double psi[MAX_PSI];
    int npsi, samples;
} albedo_opts;

static int take_psi(void *opts, const char *cmd, const cli_opt *o,
                    const char *value);

static const cli_opt albedo_options[] = {
    {.name = "--psi", .type = CLI_CALL, .arg = "LIST", .set = take_psi,
     .help = "incidence angles in degrees, each in [0, 90), comma-\n"
             "separated, at most 1024 (default 0,15,30,45,60,75,85)"},
    {.name = "--samples", .type = CLI_INT, .arg = "N", .lo = 16,
     .hi = TSB_ALBEDO_MAX_SAMPLES, .field = offsetof(albedo_opts, samples),
     .help = "Gauss-Legendre points per axis of the facet-normal\n"
             "integral, 16 <= N <= " TSB_XSTR(TSB_ALBEDO_MAX_SAMPLES)
             " (default " TSB_XSTR(TSB_ALBEDO_DEFAULT_SAMPLES) ")"},
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] [--psi LIST] [--samples N]",
    "Prints, for each incidence angle PSI, the directional-hemispherical\n"
    "reflectance A(PSI) = integral of rho cos(theta) over the outgoing\n"
    "hemisphere, per channel, and an estimate of its quadrature error:\n"
    "one line 'PSI A_R A_G A_B ERR_R ERR_G ERR_B' (the albedo with 17\n"
    "significant digits, the error estimates with 3)\n"
    "after a header line starting with '#'. The diffuse term gives\n"
    "pi rho_d exactly; the facet term is integrated over the facet normal\n"
    "(the error estimate is the larger difference between the rules with\n"
    "N, N/2 and N/4 points per axis). With the normalized form (--ks 1),\n"
    "fresnel and diffuse off, A <= 1 within the error at PSI = 0, and at\n"
    "every PSI with masking on (checked for c from 0.001 to 100); with\n"
    "masking off A grows toward grazing (1.7 at PSI = 85 for c = 0.05).\n"
    "Cost: about 1.3 N^2 evaluations per angle.",
    "  0  the table was printed\n"
    "  1  standard output not writable\n"
    "  2  a usage error: an unknown or bad option, an angle outside [0, 90),\n"
    "     an argument",
    CLI_VERBOSE_MATERIAL("albedo")};

/* A list of angles, each checked as it is read: [0, 90). */
static int take_psi(void *opts, const char *cmd, const cli_opt *o,
                    const char *value)
{
    albedo_opts *a = opts;
    int i;

    if (cli_double_list(cmd, o->name, value, CLI_NONNEG, a->psi, MAX_PSI,
                        &a->npsi) != 0)
        return -1;
    for (i = 0; i < a->npsi; ++i) {
        if (!(a->psi[i] < 90.0)) {
            cli_error(cmd, "%s: %g is out of range (must be in [0, 90))",
                      o->name, a->psi[i]);
            return -1;
        }
    }
    return 0;
}

static void init(cli_base *b)
{
    static const double psi[] = {0, 15, 30, 45, 60, 75, 85};
    albedo_opts *a = (albedo_opts *)b;

    memcpy(a->psi, psi, sizeof psi);
    a->npsi = (int)(sizeof psi / sizeof psi[0]);
    a->samples = TSB_ALBEDO_DEFAULT_SAMPLES;
}

static int run(cli_base *b)
{
    const albedo_opts *o = (const albedo_opts *)b;
    tsb_model model;
    int rc;

    if ((rc = cli_model(b, TSB_PATH_VECTOR, &model)) != CLI_OK)
        return rc;
    printf("# psi_deg albedo_R albedo_G albedo_B error_R error_G error_B (samples %d)\n", o->samples);
    for (int i = 0; i < o->npsi; ++i) {
        double a[TSB_CHANNELS], e[TSB_CHANNELS];
        tsb_status st = tsb_albedo_deg(&model, o->psi[i], o->samples, a, e);
        if (st != TSB_OK) return cli_status(b->cmd, "albedo", st, NULL);
        printf("%.17g %.17g %.17g %.17g %.3g %.3g %.3g\n", o->psi[i], a[0], a[1], a[2], e[0], e[1], e[2]);
    }
    return CLI_OK;
}

const cli_command cli_albedo_command = {
    .name = "albedo",
    .summary = "directional-hemispherical reflectance per psi", .help = &help,
    .options = {albedo_options}, .material = 1, .size = sizeof(albedo_opts),
    .init = init, .run = run};
