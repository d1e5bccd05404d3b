/* cmd_slice.c - "tsbrdf slice": Burley's image slices of the material,
 * theta_h across and theta_d down, one EXR part per phi_d, in one library
 * call (tsb_slices_write). */
#include "cli.h"

#include "exr_cmd.h"
#include "numbers.h"

#include <tsbrdf.h>

#include <stdlib.h>
#include <string.h>

static int take_size(void *opts, const char *cmd, const cli_opt *o,
                     const char *value);

static const cli_opt slice_options[] = {
    CLI_EXR_ANGLES("--phi-d",
                   "difference azimuths phi_d in degrees, each in\n"
                   "[0, 180], no two alike, at most 1024, one part\n"
                   "each in this order (default 90)"),
    {.name = "--size", .type = CLI_CALL, .arg = "W[xH]", .set = take_size,
     .help = "W x H pixels per part (H = W if not given), each\n"
             "1 to 16384 (default 256)"},
    {.name = "--square-theta-h", .type = CLI_FLAG,
     .field = offsetof(cli_exr_opts, opt.square_theta_h),
     .help = "the MERL spacing of theta_h, ((x + 0.5) / W)^2 * 90\n"
             "degrees (default: linear, (x + 0.5) / W * 90)"},
    CLI_OPT_END};

static const cli_help help = {
    "[MATERIAL OPTIONS] -o FILE.exr [--phi-d LIST] [--size W[xH]]\n"
    "                   [--square-theta-h] [--half] [--compression NAME]\n"
    "                   [--threads N] [--progress]",
    "Writes Burley's image slices of the material, as Disney BRDF Explorer\n"
    "shows them, as a multi-part EXR file, one part per phi_d named\n"
    "phid_<phi_d> (printed with %g: phid_90). Each part is W x H pixels:\n"
    "theta_h grows along x and theta_d downward along y, both from 0 to 90\n"
    "degrees at pixel centres, theta_h = (x + 0.5) / W * 90 (or\n"
    "((x + 0.5) / W)^2 * 90 with --square-theta-h) and\n"
    "theta_d = (y + 0.5) / H * 90. The directions are those of the inverse\n"
    "MERL mapping (phi_h = 0), as 'tsbrdf bake' samples them. Channels R, G,\n"
    "B hold rho (1/sr, no cosine factor); A is 1 where both directions are\n"
    "above the horizon, else 0 with R = G = B = 0. Header attributes tsbrdf:*\n"
    "record the model, its parameters with their units, the effects, the\n"
    "mapping, phi_d and the version.\n\n" CLI_EXR_FILE_HELP,
    CLI_EXR_EXIT_STATUS, CLI_EXR_VERBOSE("slice")};

/* "W" or "WxH". */
static int parse_size(const char *cmd, const char *what, const char *text,
                      int *width, int *height)
{
    const char *x = strchr(text, 'x');
    char *w;
    int rc;

    /* "0x10" would read as 0 by 10: integers are decimal, say so. */
    if (text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
        cli_error(cmd, "%s: '%s' is not W or WxH (integers are decimal; 0x "
                  "is for reals)", what, CLI_Q(text));
        return -1;
    }
    if (!x)
        return cli_int(cmd, what, text, 1, TSB_EXR_MAX_SIZE, width) != 0 ? -1 : 0;
    if (x == text || x[1] == '\0' || strchr(x + 1, 'x')) {
        cli_error(cmd, "%s: '%s' is not W or WxH", what, CLI_Q(text));
        return -1;
    }
    w = malloc((size_t)(x - text) + 1);
    if (!w) {
        cli_error(cmd, "%s: out of memory", what);
        return -1;
    }
    memcpy(w, text, (size_t)(x - text));
    w[x - text] = '\0';
    rc = cli_int(cmd, what, w, 1, TSB_EXR_MAX_SIZE, width);
    free(w);
    if (rc == 0)
        rc = cli_int(cmd, what, x + 1, 1, TSB_EXR_MAX_SIZE, height);
    return rc != 0 ? -1 : 0;
}

static int take_size(void *opts, const char *cmd, const cli_opt *o,
                     const char *value)
{
    tsb_exr_options *opt = &((cli_exr_opts *)opts)->opt;

    opt->height = 0; /* a repeated --size takes its last value */
    return parse_size(cmd, o->name, value, &opt->width, &opt->height);
}

static void init(cli_base *b)
{
    static const double burley[] = {90.0};
    cli_exr_init((cli_exr_opts *)b, 1, "--phi-d", burley, 1);
}

const cli_command cli_slice_command = CLI_EXR_COMMAND(
    "slice", "write EXR image slices (theta_h x theta_d) per phi_d", &help,
    slice_options, init);
