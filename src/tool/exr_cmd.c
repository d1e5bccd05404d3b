/* exr_cmd.c - the common part of "tsbrdf lobes" and "tsbrdf slice" (see
 * exr_cmd.h). */
#include "exr_cmd.h"

#include <string.h>

/* In the order of tsb_exr_compression. */
static const char *const compressions[] = {"none", "rle", "zips", "zip",
                                           "piz", NULL};

const cli_opt cli_exr_options[] = {
    CLI_OPT_OUTPUT("FILE.exr",
                   "write the EXR file FILE.exr (required); it is\n"
                   "replaced only once the whole file is written"),
    {.name = "--half", .type = CLI_FLAG, .field = offsetof(cli_exr_opts, half),
     .help = "16-bit half channels (default: 32-bit float);\n"
             "values above 65504 become +inf"},
    {.name = "--compression", .type = CLI_ENUM, .arg = "NAME",
     .names = compressions, .field = offsetof(cli_exr_opts, compression),
     .help = "none (default), zip, piz, rle or zips: all\n"
             "lossless; the chunks are compressed in parallel"},
    CLI_OPT_THREADS("use N threads, 1 <= N <= 1024 (default: OpenMP's,\n"
                    "OMP_NUM_THREADS or one per core); the file is the\n"
                    "same byte for byte whatever N"),
    CLI_OPT_PROGRESS,
    CLI_OPT_END};

void cli_exr_init(cli_exr_opts *a, int slice, const char *angle_option,
                  const double *angles, int count)
{
    a->slice = slice;
    a->angle_option = angle_option;
    memcpy(a->angles, angles, sizeof *angles * (size_t)count);
    a->count = count;
}

int cli_exr_run(cli_base *b)
{
    cli_exr_opts *a = (cli_exr_opts *)b;
    int rc = cli_model(b, TSB_PATH_VECTOR, &a->model);

    return rc != CLI_OK ? rc : cli_output_check(b->cmd, b->output, ".exr");
}

/* -v: what the file will hold. */
void cli_exr_describe(cli_base *b)
{
    static const char *const pixels[] = {"float", "half"};
    const cli_exr_opts *a = (const cli_exr_opts *)b;
    char list[256] = "";
    size_t used = 0;
    int i, w = a->opt.width ? a->opt.width : TSB_EXR_DEFAULT_SIZE;
    int h = a->slice ? (a->opt.height ? a->opt.height : w) : w;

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
    cli_detail(b->cmd, "output %s: %d part%s (%s %s), %d x %d pixels each, "
                       "%s, compression %s%s",
               b->output, a->count, a->count == 1 ? "" : "s",
               a->slice ? "phi_d" : "psi", list, w, h, pixels[a->half],
               compressions[a->compression],
               a->slice && a->opt.square_theta_h ? ", MERL spacing of theta_h"
                                                 : "");
    cli_detail_threads(b->cmd, b->threads);
}

tsb_status cli_exr_work(cli_base *b, tsb_diag *diag)
{
    cli_exr_opts *a = (cli_exr_opts *)b;

    a->opt.pixel = a->half ? TSB_EXR_HALF : TSB_EXR_FLOAT;
    a->opt.compression = (tsb_exr_compression)a->compression;
    a->opt.threads = b->threads;
    a->opt.progress = cli_progress_report;
    a->opt.progress_user = &b->progress;
    return a->slice ? tsb_slices_write(&a->model, a->angles, a->count,
                                       &a->opt, b->output, diag)
                    : tsb_lobes_write(&a->model, a->angles, a->count,
                                      &a->opt, b->output, diag);
}

int cli_exr_failed(cli_base *b, tsb_status st, const tsb_diag *diag)
{
    const cli_exr_opts *a = (const cli_exr_opts *)b;

    /* Every other option was checked while parsing, so a range error is
     * about the angles: out of range, given twice, or two that %g prints
     * alike. It comes before any file is made. */
    if (st == TSB_ERR_RANGE)
        return cli_usage(b->cmd, "%s: %s", a->angle_option,
                         diag->message[0] ? diag->message : tsb_strerror(st));
    return cli_status(b->cmd, b->output, st, diag);
}
