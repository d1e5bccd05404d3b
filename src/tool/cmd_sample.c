/* cmd_sample.c - "tsbrdf sample": directions drawn by the library's
 * importance sampler (tsb_sample_dir) for light from PSI, one line each:
 * what a renderer's BRDF sampling gives, to check or to reuse. */
#include "cli.h"

#include "driver.h"
#include "rng.h"

#include <tsbrdf.h>

#include <stdint.h>
#include <stdio.h>

typedef struct sample_opts {
    cli_base base;
    double psi;
    int psi_given;
    int count;
    int seed;
    tsb_model model;
} sample_opts;

static const cli_opt sample_options[] = {
    {.name = "--psi", .type = CLI_REAL, .arg = "DEG",
     .field = offsetof(sample_opts, psi), .count = offsetof(sample_opts, psi_given),
     .help = "the incidence angle, degrees, 0 <= DEG < 90 (required)"},
    {.name = "-n", .alias = "--count", .type = CLI_INT, .arg = "COUNT", .lo = 1,
     .hi = 100000000, .field = offsetof(sample_opts, count),
     .help = "draw COUNT directions, 1 <= COUNT <= 10^8 (default 10)"},
    {.name = "--seed", .type = CLI_INT, .arg = "N", .lo = 0, .hi = 2147483647,
     .field = offsetof(sample_opts, seed),
     .help = "the seed of the random numbers, 0 <= N < 2^31\n"
             "(default 1967): the same seed gives the same lines"},
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] --psi DEG [-n COUNT] [--seed N]",
    "Draws COUNT outgoing directions for light from incidence angle PSI by\n"
    "the library's importance sampling (tsb_sample_dir: the facet\n"
    "distribution D mixed with a cosine lobe for the diffuse term, each as\n"
    "the material's effects call for it) and prints one line per direction:\n"
    "'THETA PHI PDF R G B', THETA and PHI in degrees in the paper's frame\n"
    "(PHI = 0 on the specular side), PDF the density per unit solid angle\n"
    "(what 'tsbrdf eval --pdf' gives for the pair), R G B the BRDF there,\n"
    "17 significant digits, so that R cos(THETA) / PDF is a Monte Carlo\n"
    "estimate of the albedo. A direction reflected below the horizon\n"
    "(THETA > 90) has R = G = B = 0: it carries no weight. The numbers come\n"
    "from splitmix64 seeded with --seed, three per line: the output is the\n"
    "same for a seed on any machine and any number of threads.",
    "  0  every line was printed\n"
    "  1  standard output not writable\n"
    "  2  a usage error: --psi missing or out of range, a bad option",
    CLI_VERBOSE_MATERIAL("sample")};

static void init(cli_base *b)
{
    sample_opts *o = (sample_opts *)b;
    o->count = 10;
    o->seed = 1967;
}

static int run(cli_base *b)
{
    sample_opts *o = (sample_opts *)b;
    int rc;

    if (!o->psi_given) return cli_usage(b->cmd, "give --psi DEG");
    if (!(o->psi >= 0.0 && o->psi < 90.0))
        return cli_usage(b->cmd, "--psi: %.17g is not in [0, 90)", o->psi);
    if ((rc = cli_model(b, TSB_PATH_VECTOR, &o->model)) != CLI_OK) return rc;
    tsb_vec3 w_i = tsb_dir_deg(o->psi, 180.0);
    cli_rng rng = { (uint64_t)o->seed };
    for (int n = 0; n < o->count; ++n) {
        double u1 = cli_rng_unit(&rng), u2 = cli_rng_unit(&rng), u3 = cli_rng_unit(&rng);
        double pdf, rho[TSB_CHANNELS], psi, theta, phi;
        tsb_vec3 w_o;
        tsb_status st = tsb_sample_dir(&o->model, w_i, u1, u2, u3, &w_o, &pdf, rho);
        if (st != TSB_OK && st != TSB_ERR_OVERFLOW && st != TSB_ERR_DIVERGENT) {
            cli_error(b->cmd, "sample %d: %s", n + 1, tsb_strerror(st));
            return CLI_FAIL;
        }
        if (tsb_angles_from_vectors(w_i, w_o, &psi, &theta, &phi) != TSB_OK) {
            cli_error(b->cmd, "sample %d: %s", n + 1,
                      tsb_strerror(TSB_ERR_DIRECTION));
            return CLI_FAIL;
        }
        printf("%.17g %.17g %.17g %.17g %.17g %.17g\n", theta, phi, pdf, rho[0],
               rho[1], rho[2]);
        if (ferror(stdout)) return CLI_FAIL;
    }
    return CLI_OK;
}

const cli_command cli_sample_command = {
    .name = "sample", .summary = "draw directions by importance sampling",
    .help = &help, .options = {sample_options}, .material = 1,
    .size = sizeof(sample_opts), .init = init, .run = run};
