/* options.c - the MATERIAL OPTIONS of every command (see options.h). */
#include "options.h"

#include "args.h"
#include "numbers.h"
#include "progress.h"

#include <string.h>

/* The library's limits, spelled in help as the header defines them. */
#define TSB_STR_(x) #x
#define TSB_XSTR(x) TSB_STR_(x)

static int take_preset(void *opts, const char *cmd, const cli_opt *o,
                       const char *value);
static int take_specular(void *opts, const char *cmd, const cli_opt *o,
                         const char *value);
static int take_effects(void *opts, const char *cmd, const cli_opt *o,
                        const char *value);

/* A value per channel into m.FIELD, lower bound BOUND, m.has_FIELD set. */
#define MAT_RGB(name_, arg_, bound_, field_, help_)                          \
    {.name = name_, .type = CLI_RGB, .arg = arg_, .lo = bound_,              \
     .field = offsetof(cli_base, mat.field_),                                \
     .count = offsetof(cli_base, mat.has_##field_), .help = help_}
/* One of --g, --specular, --ks: the mode is the row's lo. */
#define MAT_SPEC(name_, arg_, mode_, help_)                                  \
    {.name = name_, .type = CLI_CALL, .arg = arg_, .lo = mode_,              \
     .set = take_specular, .help = help_}

const cli_opt cli_material_options[] = {
    {.name = "--material", .type = CLI_CALL, .arg = "NAME", .set = take_preset,
     .help = "start from preset NAME (default " TSB_DEFAULT_PRESET
     "; see 'tsbrdf\n"
     "materials'); wherever it stands, it is the base the\n"
     "options below change; it may be given only once"},
    {.name = "--c", .type = CLI_REAL, .arg = "C", .lo = CLI_NONNEG,
     .field = offsetof(cli_base, mat.c), .count = offsetof(cli_base, mat.has_c),
     .help = "facet slope constant of eq. 5, per degree,\n"
     "0 <= C <= " TSB_XSTR(TSB_MAX_C)},
    MAT_RGB("--n", "N[,N,N]", CLI_POSITIVE, n,
            "real part of the index n - ik, per channel R,G,B,\n"
            "0 < N <= " TSB_XSTR(TSB_MAX_INDEX)),
    MAT_RGB("--k", "K[,K,K]", CLI_NONNEG, k,
            "absorption index k, 0 <= K <= " TSB_XSTR(TSB_MAX_INDEX)),
    MAT_RGB("--diffuse", "R[,G,B]", CLI_NONNEG, diffuse,
            "diffuse reflectance rho_d, 1/sr, 0 <= R <= " TSB_XSTR(TSB_MAX_LEVEL)),
    MAT_SPEC("--g", "G[,G,G]", TSB_SPEC_G,
             "the paper's g (eq. 13): specular s = g * rho_d,\n"
             "channel by channel, G >= 0"),
    MAT_SPEC("--specular", "S[,S,S]", TSB_SPEC_ABSOLUTE,
             "the specular constant s itself, 1/sr,\n"
             "0 <= S <= " TSB_XSTR(TSB_MAX_LEVEL)),
    MAT_SPEC("--ks", "K[,K,K]", TSB_SPEC_KS,
             "normalized specular level: s = k_s / (4 Z(c)),\n"
             "K >= 0; with fresnel off, k_s <= 1 keeps the facet\n"
             "term's albedo <= 1 at normal incidence, and at\n"
             "every psi with masking on (checked for c from\n"
             "0.001 to 100); with masking off it grows toward\n"
             "grazing (1.7 at psi = 85 for c = 0.05)"),
    {.name = "--effects", .type = CLI_CALL, .arg = "LIST", .set = take_effects,
     .help = "exactly the terms that are on: a comma list of\n"
     "fresnel, masking, diffuse, or 'none'"},
    CLI_OPT_END};

void cli_material_init(cli_material_args *m)
{
    memset(m, 0, sizeof *m);
}

/* "unknown material 'x' (known: a, b, ...)" from the library's list. */
static void unknown_preset(const char *cmd, const char *name)
{
    char list[512] = "";
    size_t i;

    for (i = 0; i < tsb_preset_count(); i++) {
        if (i > 0)
            strncat(list, ", ", sizeof list - strlen(list) - 1);
        strncat(list, tsb_preset_at(i)->name, sizeof list - strlen(list) - 1);
    }
    cli_error(cmd, "--material: unknown material '%s' (known: %s)", CLI_Q(name),
              list);
}

static int take_preset(void *opts, const char *cmd, const cli_opt *o,
                       const char *value)
{
    cli_material_args *m = &((cli_base *)opts)->mat;

    (void)o;
    /* It is the base whatever its position, so a second one could only
     * be a mistake. */
    if (m->preset) {
        cli_error(cmd, "--material given twice ('%s' and '%s')", CLI_Q(m->preset),
                  CLI_Q(value));
        return -1;
    }
    if (!tsb_preset_find(value)) {
        unknown_preset(cmd, value);
        return -1;
    }
    m->preset = value;
    return 0;
}

static int take_specular(void *opts, const char *cmd, const cli_opt *o,
                         const char *value)
{
    cli_material_args *m = &((cli_base *)opts)->mat;

    /* The three forms are one quantity: two of them would contradict
     * each other, so this is an error rather than "last wins". */
    if (m->spec_option && strcmp(m->spec_option, o->name) != 0) {
        cli_error(cmd, "%s and %s cannot be used together (both set the "
                       "specular level)",
                  m->spec_option, o->name);
        return -1;
    }
    if (cli_double_rgb(cmd, o->name, value, CLI_NONNEG, m->spec) != 0)
        return -1;
    m->spec_option = o->name;
    m->spec_mode = (tsb_spec_mode)o->lo;
    return 0;
}

static int take_effects(void *opts, const char *cmd, const cli_opt *o,
                        const char *value)
{
    cli_material_args *m = &((cli_base *)opts)->mat;

    (void)o;
    if (tsb_effects_parse(value, &m->effects) != TSB_OK) {
        cli_error(cmd,
                  "--effects: '%s' is not a list of fresnel, masking, "
                  "diffuse (each at most once) or 'none'",
                  CLI_Q(value));
        return -1;
    }
    m->has_effects = 1;
    return 0;
}

int cli_material_changed(const cli_material_args *m)
{
    return m->has_c || m->has_n || m->has_k || m->has_diffuse ||
           m->has_effects || m->spec_option != NULL;
}

static void copy3(double to[TSB_CHANNELS], const double from[TSB_CHANNELS])
{
    memcpy(to, from, sizeof(double) * TSB_CHANNELS);
}

void cli_material_detail(const cli_material_args *a, const char *cmd,
                         const tsb_model *model)
{
    const tsb_material *m = &model->mat;
    const char *name = a->preset ? a->preset : TSB_DEFAULT_PRESET;
    char changed[96] = "", effects[64];

    if (!cli_verbose())
        return;
    snprintf(changed, sizeof changed, "%s%s%s%s%s%s%s",
             a->has_c ? " --c" : "", a->has_n ? " --n" : "",
             a->has_k ? " --k" : "", a->has_diffuse ? " --diffuse" : "",
             a->has_effects ? " --effects" : "",
             a->spec_option ? " " : "",
             a->spec_option ? a->spec_option : "");
    tsb_effects_format(m->effects, effects, sizeof effects);
    cli_detail(cmd, "material %s%s%s", name,
               changed[0] ? ", changed by" : " (the preset as it is)",
               changed);
    cli_detail(cmd, "c = %.10g per degree", m->c);
    cli_detail(cmd, "n = %.10g, %.10g, %.10g", m->n[0], m->n[1], m->n[2]);
    cli_detail(cmd, "k = %.10g, %.10g, %.10g", m->k[0], m->k[1], m->k[2]);
    cli_detail(cmd, "rho_d = %.10g, %.10g, %.10g 1/sr", m->rho_d[0],
               m->rho_d[1], m->rho_d[2]);
    cli_detail(cmd, "s = %.10g, %.10g, %.10g 1/sr", m->s[0], m->s[1],
               m->s[2]);
    cli_detail(cmd, "effects %s", effects);
    cli_detail(cmd, "path %s",
               model->path == TSB_PATH_PAPER ? "paper" : "vector");
}

int cli_material_build(const cli_material_args *a, const char *cmd,
                       tsb_path path, tsb_model *model)
{
    const tsb_preset *p =
        tsb_preset_find(a->preset ? a->preset : TSB_DEFAULT_PRESET);
    tsb_material m;
    const char *problem;
    tsb_status st;

    if (!p) /* only if the library lost its default preset */
        return cli_usage(cmd, "no material '%s'",
                         a->preset ? a->preset : TSB_DEFAULT_PRESET);
    m = p->material;
    if (a->has_c)
        m.c = a->c;
    if (a->has_n)
        copy3(m.n, a->n);
    if (a->has_k)
        copy3(m.k, a->k);
    if (a->has_diffuse)
        copy3(m.rho_d, a->diffuse);
    if (a->has_effects)
        m.effects = a->effects;
    /* Last, so that g multiplies the final rho_d and k_s uses the final
     * c: a preset given by g keeps its g when --diffuse changes rho_d. */
    st = a->spec_option
             ? tsb_material_set_specular(&m, a->spec_mode, a->spec)
             : tsb_material_set_specular(&m, p->spec_mode, p->spec_value);
    if (st == TSB_OK)
        st = tsb_model_init(model, &m, path);
    if (st != TSB_OK) {
        problem = tsb_material_problem(&m);
        return cli_usage(cmd, "invalid material: %s: %s",
                         problem ? problem : "specular", tsb_strerror(st));
    }
    return CLI_OK;
}
