/* exr_cmd.c - the common part of "tsbrdf lobes" and "tsbrdf slice" (see
 * exr_cmd.h). */
#include "exr_cmd.h"

#include "args.h"
#include "numbers.h"
#include "options.h"
#include "progress.h"
#include "signals.h"

#include <errno.h>
#include <string.h>

void cli_exr_init(cli_exr_args *a, const char *angle_option,
                  const double *angles, int count)
{
    memset(a, 0, sizeof *a);
    a->angle_option = angle_option;
    memcpy(a->angles, angles, sizeof *angles * (size_t)count);
    a->count = count;
}

/* In the order of tsb_exr_compression. */
static const char *const compressions[] = {"none", "rle", "zips", "zip",
                                           "piz", NULL};

/* Takes one of the common options (1: taken, -1: bad value, message
 * printed; 0: not one of them). */
static int take_common(cli_exr_args *a, const char *cmd, const cli_option *opt,
                       const char *value)
{
    int index;

    switch (opt->id) {
    case EXR_OUTPUT:
        a->output = value;
        return 1;
    case EXR_HALF:
        a->opt.pixel = TSB_EXR_HALF;
        return 1;
    case EXR_COMPRESSION:
        if (cli_choice(cmd, opt->name, value, compressions, &index) != 0)
            return -1;
        a->opt.compression = (tsb_exr_compression)index;
        return 1;
    case EXR_THREADS:
        return cli_int(cmd, opt->name, value, 1, TSB_MAX_THREADS,
                       &a->opt.threads) != 0 ? -1 : 1;
    }
    return 0;
}

int cli_exr_angles(cli_exr_args *a, const char *cmd, const char *value)
{
    /* Range, repeats and part names are the library's to check: it says
     * which value is wrong, before any file is made (cli_exr_write). */
    return cli_double_list(cmd, a->angle_option, value, CLI_ANY, a->angles,
                           TSB_EXR_MAX_PARTS, &a->count);
}

/* -v: what the file will hold. */
static void describe(const cli_exr_args *a, const char *cmd, int slice)
{
    static const char *const pixels[] = {"float", "half"};
    char list[256] = "";
    size_t used = 0;
    int i, w = a->opt.width ? a->opt.width : TSB_EXR_DEFAULT_SIZE;
    int h = slice ? (a->opt.height ? a->opt.height : w) : w;

    if (!cli_verbose())
        return;
    /* The angles as the part names spell them (%g); a long list ends in
     * "..." rather than fill the screen. */
    for (i = 0; i < a->count && used < sizeof list - 16; i++) {
        int n = snprintf(list + used, sizeof list - used, "%s%g",
                         i ? "," : "", a->angles[i]);
        if (n < 0)
            break;
        used += (size_t)n;
    }
    if (i < a->count && used < sizeof list - 4)
        strcpy(list + used, ",...");
    cli_detail(cmd, "output %s: %d part%s (%s %s), %d x %d pixels each, "
                    "%s, compression %s%s",
               a->output, a->count, a->count == 1 ? "" : "s",
               slice ? "phi_d" : "psi", list, w, h,
               pixels[a->opt.pixel == TSB_EXR_HALF],
               compressions[a->opt.compression],
               slice && a->opt.square_theta_h ? ", MERL spacing of theta_h"
                                              : "");
    cli_detail_threads(cmd, a->opt.threads);
}

/* Checks -o, installs the signal handlers and writes the file. */
static int write_file(cli_exr_args *a, const char *cmd, const tsb_model *model,
                      int slice)
{
    cli_progress progress;
    tsb_diag diag;
    tsb_status st;

    int rc = cli_output_check(cmd, a->output, ".exr");
    if (rc != CLI_OK)
        return rc;
    if (cli_signals_install() != 0) {
        cli_error(cmd, "cannot install signal handlers: %s", strerror(errno));
        return CLI_FAIL;
    }
    describe(a, cmd, slice);
    cli_progress_begin(&progress, cmd);
    a->opt.progress = cli_progress_report;
    a->opt.progress_user = &progress;
    diag.message[0] = '\0';
    st = slice ? tsb_slices_write(model, a->angles, a->count, &a->opt,
                                  a->output, &diag)
               : tsb_lobes_write(model, a->angles, a->count, &a->opt,
                                 a->output, &diag);
    cli_progress_end(&progress, st == TSB_OK);
    /* A signal after the last progress call finds the file complete and
     * renamed: then the run has succeeded and the file stays. */
    if (st == TSB_OK) {
        cli_detail_written(cmd, a->output, cli_progress_elapsed(&progress));
        return CLI_OK;
    }
    if (st == TSB_ERR_CANCELLED || cli_interrupted()) {
        cli_error(cmd, "interrupted");
        return CLI_FAIL;
    }
    /* Every other option was checked while parsing, so a range error is
     * about the angles: out of range, given twice, or two that %g prints
     * alike. It comes before any file is made. */
    if (st == TSB_ERR_RANGE)
        return cli_usage(cmd, "%s: %s", a->angle_option,
                         diag.message[0] ? diag.message : tsb_strerror(st));
    return cli_status(cmd, a->output, st, &diag);
}

int cli_exr_main(const cli_command *self, int argc, char **argv,
                 const cli_option *options, cli_exr_option_fn own,
                 cli_exr_args *a, int slice)
{
    const char *cmd = self->name, *value;
    const cli_option *opt;
    cli_material_args mat;
    cli_arg_kind kind;
    cli_args args;
    tsb_model model;
    int rc;

    cli_material_init(&mat);
    cli_args_init(&args, self, argc, argv, options, &mat, 0);
    while ((kind = cli_args_next(&args, &opt, &value)) == CLI_ARG_OPTION) {
        int taken = take_common(a, cmd, opt, value);
        if (taken < 0 || (taken == 0 && own(a, cmd, opt, value) != 0))
            return cli_hint(cmd);
    }
    if (kind != CLI_ARG_END)
        return kind == CLI_ARG_HELP ? CLI_OK : CLI_USAGE;
    rc = cli_material_build(&mat, cmd, TSB_PATH_VECTOR, &model);
    if (rc != CLI_OK)
        return rc;
    cli_material_detail(&mat, cmd, &model);
    return write_file(a, cmd, &model, slice);
}
