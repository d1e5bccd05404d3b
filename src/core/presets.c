/* presets.c - the presets and where their constants come from.
 *
 * Optical constants are those of the design note (section 2): channels R, G,
 * B take 650, 550 and 450 nm; the paper's specimens are at 0.5 um. The
 * diffuse levels are our choice, stated here and in `tsbrdf materials`:
 * the paper gives only g = s / rho_d, not an absolute level. */
#include "core.h"

#include <string.h>

#define ALL3(v) { (v), (v), (v) }
#define PAPER_EFFECTS TSB_EFFECTS_ALL

static const tsb_preset presets[] = {
    { "paper-fig8",
      "Fig. 8: F = 1 (fresnel off), c = 0.05/deg, g = 2/3; rho_d = 0.2/sr",
      "Torrance & Sparrow 1967, Fig. 8 (c, g); diffuse level chosen by tsbrdf",
      { 0.05, ALL3(0.769), ALL3(6.078), ALL3(0.2), ALL3(0.0),
        TSB_EFFECT_MASKING | TSB_EFFECT_DIFFUSE },
      TSB_SPEC_G, ALL3(2.0 / 3.0), ALL3(0.5) },
    { "paper-al",
      "Fig. 9(a) aluminium at 0.5 um: n = 0.769, k = 6.078, g = 2/3, c = 0.05/deg; rho_d = 0.2/sr",
      "n, k: pbrt-v4 metal-Al / Mitsuba Al.spd (luxpop) at 500 nm; g, c: Torrance & Sparrow 1967, Fig. 9(a)",
      { 0.05, ALL3(0.769), ALL3(6.078), ALL3(0.2), ALL3(0.0), PAPER_EFFECTS },
      TSB_SPEC_G, ALL3(2.0 / 3.0), ALL3(0.5) },
    { "paper-mgo",
      "Fig. 9(b) magnesium oxide at 0.5 um: n = 1.7455, k = 0, g = 2, c = 0.05/deg; rho_d = 0.25/sr",
      "n: Stephens & Malitson 1952 at 500 nm; g, c: Torrance & Sparrow 1967, Fig. 9(b)",
      { 0.05, ALL3(1.7455), ALL3(0.0), ALL3(0.25), ALL3(0.0), PAPER_EFFECTS },
      TSB_SPEC_G, ALL3(2.0), ALL3(0.5) },
    { "aluminium",
      "aluminium, RGB at 650/550/450 nm, normalized k_s = 1, c = 0.05/deg; rho_d = 0.01/sr",
      "n, k: pbrt-v4 metal-Al / Mitsuba Al.spd (luxpop)",
      { 0.05, { 1.475, 0.959, 0.618 }, { 7.794, 6.687, 5.469 }, ALL3(0.01),
        ALL3(0.0), PAPER_EFFECTS },
      TSB_SPEC_KS, ALL3(1.0), { 0.65, 0.55, 0.45 } },
    { "gold",
      "gold, RGB at 650/550/450 nm, normalized k_s = 1, c = 0.05/deg; rho_d = 0.01/sr",
      "n, k: Johnson & Christy 1972",
      { 0.05, { 0.156, 0.424, 1.383 }, { 3.602, 2.472, 1.916 }, ALL3(0.01),
        ALL3(0.0), PAPER_EFFECTS },
      TSB_SPEC_KS, ALL3(1.0), { 0.65, 0.55, 0.45 } },
    { "silver",
      "silver, RGB at 650/550/450 nm, normalized k_s = 1, c = 0.05/deg; rho_d = 0.01/sr",
      "n, k: Johnson & Christy 1972",
      { 0.05, { 0.052, 0.060, 0.040 }, { 4.409, 3.597, 2.648 }, ALL3(0.01),
        ALL3(0.0), PAPER_EFFECTS },
      TSB_SPEC_KS, ALL3(1.0), { 0.65, 0.55, 0.45 } },
    { "copper",
      "copper, RGB at 650/550/450 nm, normalized k_s = 1, c = 0.05/deg; rho_d = 0.01/sr",
      "n, k: Johnson & Christy 1972",
      { 0.05, { 0.238, 1.007, 1.240 }, { 3.626, 2.582, 2.393 }, ALL3(0.01),
        ALL3(0.0), PAPER_EFFECTS },
      TSB_SPEC_KS, ALL3(1.0), { 0.65, 0.55, 0.45 } },
};

#define N_PRESETS (sizeof presets / sizeof presets[0])

size_t tsb_preset_count(void) { return N_PRESETS; }

const tsb_preset *tsb_preset_at(size_t i)
{
    return i < N_PRESETS ? &presets[i] : NULL;
}

const tsb_preset *tsb_preset_find(const char *name)
{
    if (!name) return NULL;
    for (size_t i = 0; i < N_PRESETS; ++i)
        if (strcmp(presets[i].name, name) == 0) return &presets[i];
    return NULL;
}

tsb_status tsb_preset_material(const tsb_preset *preset, tsb_material *m)
{
    if (!preset || !m) return TSB_ERR_NULL;
    *m = preset->material;
    return tsb_material_set_specular(m, preset->spec_mode, preset->spec_value);
}
