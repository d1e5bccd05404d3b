/* cmd_materials.c - "tsbrdf materials": the presets with every constant
 * and where it comes from. */
#include "cli.h"

#include "driver.h"

#include <tsbrdf.h>

#include <string.h>

static const cli_help help = {
    "",
    "Lists the preset materials that --material NAME selects, one block\n"
    "each: name and summary; c (per degree); n and k (index n - ik) and the\n"
    "wavelength (um) they are taken at, per channel R, G, B; rho_d (1/sr);\n"
    "the specular level in the preset's own form (s, g or k_s) and the s\n"
    "(1/sr) it resolves to; the effects that are on; the source of the\n"
    "constants.",
    "  0  the list was printed\n"
    "  1  standard output not writable\n"
    "  2  a usage error: any option but -h, -q, -v, or an argument",
    NULL};

static void print_rgb(const char *label, const double v[TSB_CHANNELS],
                      const char *unit)
{
    printf("  %-11s %.10g, %.10g, %.10g%s\n", label, v[0], v[1], v[2], unit);
}

static const char *spec_form(tsb_spec_mode mode)
{
    switch (mode) {
    case TSB_SPEC_ABSOLUTE:
        return "s";
    case TSB_SPEC_G:
        return "g";
    case TSB_SPEC_KS:
        return "k_s";
    }
    return "?";
}

static void print_preset(const tsb_preset *p, const tsb_model *model)
{
    const tsb_material *m = &p->material;
    const double *v = p->spec_value;
    char effects[64];

    tsb_effects_format(m->effects, effects, sizeof effects);
    /* The default is the material every command starts from. */
    printf("%s%s\n  %-11s %s\n", p->name,
           strcmp(p->name, TSB_DEFAULT_PRESET) == 0 ? " (default)" : "",
           "summary", p->summary);
    printf("  %-11s %.10g per degree\n", "c", m->c);
    print_rgb("n", m->n, "");
    print_rgb("k", m->k, "");
    print_rgb("wavelength", p->wavelength_um, " um");
    print_rgb("rho_d", m->rho_d, " 1/sr");
    printf("  %-11s %s = %.10g, %.10g, %.10g\n", "specular",
           spec_form(p->spec_mode), v[0], v[1], v[2]);
    print_rgb("s", model->mat.s, " 1/sr");
    printf("  %-11s %s\n", "effects", effects);
    printf("  %-11s %s\n", "source", p->source);
}

static int run(cli_base *b)
{
    size_t i;

    for (i = 0; i < tsb_preset_count(); i++) {
        const tsb_preset *p = tsb_preset_at(i);
        cli_material_args mat;
        tsb_model model;
        int rc;

        /* s as --material NAME resolves it, by the same code. */
        cli_material_init(&mat);
        mat.preset = p->name;
        rc = cli_material_build(&mat, b->cmd, TSB_PATH_VECTOR, &model);
        if (rc != CLI_OK)
            return rc;
        if (i > 0)
            putchar('\n');
        print_preset(p, &model);
    }
    return CLI_OK;
}

/* It has no options of its own. */
const cli_command cli_materials_command = {
    .name = "materials", .summary = "list the preset materials",
    .help = &help, .size = sizeof(cli_base), .run = run};
