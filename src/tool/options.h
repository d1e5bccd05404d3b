/* options.h - the MATERIAL OPTIONS, the same for every command that takes
 * them: one option table the parser (args.c) reads into the cli_base of
 * the command, then turned into a checked model in one fixed order
 * (cli_material_build). */
#ifndef TSB_CLI_OPTIONS_H
#define TSB_CLI_OPTIONS_H

#include "cli.h"

#include <tsbrdf.h>

/* What the user gave; every value already range-checked. */
typedef struct cli_material_args {
    const char *preset;          /* --material, NULL: TSB_DEFAULT_PRESET */
    int has_c, has_n, has_k, has_diffuse, has_effects;
    double c;
    double n[TSB_CHANNELS], k[TSB_CHANNELS], diffuse[TSB_CHANNELS];
    unsigned effects;
    const char *spec_option;     /* "--g", "--specular", "--ks" or NULL  */
    tsb_spec_mode spec_mode;
    double spec[TSB_CHANNELS];
} cli_material_args;

/* The table of material options (for the parser and the help); its
 * fields are those of the cli_base (args.h). */
extern const cli_opt cli_material_options[];

/* Nothing given: the default preset as it is. */
void cli_material_init(cli_material_args *m);

/* Whether any option changed the preset. */
int cli_material_changed(const cli_material_args *m);

/* The start of the -v row of a command's help (cli_help.verbose) that
 * takes the material options: what cli_material_detail() prints. */
#define CLI_VERBOSE_MATERIAL(cmd)                                            \
    "print on standard error, each line 'tsbrdf: " cmd ":\n"                 \
    "...', the resolved material: preset, the options\n"                   \
    "that changed it, c, n, k, rho_d, s, effects, path"

/* The model: the preset (or the default), then --c, --n, --k, --diffuse,
 * --effects, then the specular level (the user's --g/--specular/--ks, else
 * the preset's own form and value) resolved last so that g sees the final
 * rho_d and k_s the final c. Returns CLI_OK, or CLI_USAGE after printing
 * which parameter the library found out of range. */
int cli_material_build(const cli_material_args *m, const char *cmd,
                       tsb_path path, tsb_model *model);

/* With -v: the model that cli_material_build() made of m, one line each:
 * the preset and the options that changed it, c, n, k, rho_d, s, the
 * effects and the path (what CLI_VERBOSE_MATERIAL announces). */
void cli_material_detail(const cli_material_args *m, const char *cmd,
                         const tsb_model *model);

#endif
