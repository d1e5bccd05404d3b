/* cmd_lobes.c - "tsbrdf lobes": the material's lobe at each incidence
 * angle psi as one part of an EXR file, over the half-vector disk, in one
 * library call (tsb_lobes_write) that writes a temporary and renames it at
 * the end. */
#include "cli.h"

#include "exr_cmd.h"

#include <tsbrdf.h>

static const cli_opt lobes_options[] = {
    CLI_EXR_ANGLES("--psi",
                   "incidence angles in degrees, each in [0, 90), no\n"
                   "two alike, at most 1024, one part each in this\n"
                   "order (default 10,45,60,75, the paper's Fig. 2 set)"),
    {.name = "--size", .type = CLI_INT, .arg = "N", .lo = 1,
     .hi = TSB_EXR_MAX_SIZE, .field = offsetof(cli_exr_opts, opt.width),
     .help = "N x N pixels per part, 1 <= N <= 16384 (default 256)"},
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] -o FILE.exr [--psi LIST] [--size N]\n"
    "                   [--half] [--compression NAME] [--threads N]\n"
    "                   [--progress]",
    "Writes the BRDF lobe of the material at each incidence angle psi as a\n"
    "multi-part EXR file, one part per psi named psi_<psi> (psi printed with\n"
    "%g: psi_45, psi_47.5). Each part is N x N pixels over the half-vector\n"
    "disk: pixel (x, y), x to the right and y down, has its centre at\n"
    "(u, v) = (2 (x + 0.5) / N - 1, 1 - 2 (y + 0.5) / N); where\n"
    "u^2 + v^2 < 1 the half vector is h = (u, v, sqrt(1 - u^2 - v^2)), with\n"
    "w_i = (-sin psi, 0, cos psi) and w_o = 2 (w_i . h) h - w_i (u points to\n"
    "the forward side of the plane of incidence). Channels R, G, B hold rho\n"
    "(1/sr, no cosine factor); A is 1 inside the disk where w_o is above the\n"
    "horizon, else 0 with R = G = B = 0. Header attributes tsbrdf:* record\n"
    "the model, its parameters with their units, the effects, the mapping,\n"
    "psi and the version.\n\n" CLI_EXR_FILE_HELP,
    CLI_EXR_EXIT_STATUS, CLI_EXR_VERBOSE("lobes")};

static void init(cli_base *b)
{
    static const double fig2[] = {10.0, 45.0, 60.0, 75.0};
    cli_exr_init((cli_exr_opts *)b, 0, "--psi", fig2, 4);
}

const cli_command cli_lobes_command = CLI_EXR_COMMAND(
    "lobes", "write EXR lobe images, one part per incidence angle", &help,
    lobes_options, init);
