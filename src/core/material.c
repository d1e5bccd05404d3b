/* material.c - material parameters: checks, the specular level in the
 * paper's g, the absolute s or the normalized k_s, and effect lists. */
#include "core.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int all_in(const double *v, double lo, double hi, int lo_open)
{
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        if (!isfinite(v[c]) || v[c] > hi) return 0;
        if (lo_open ? !(v[c] > lo) : !(v[c] >= lo)) return 0;
    }
    return 1;
}

const char *tsb_material_problem(const tsb_material *m)
{
    if (!m) return "material";
    if (!isfinite(m->c) || !(m->c >= 0.0) || m->c > TSB_MAX_C) return "c";
    if (!all_in(m->n, 0.0, TSB_MAX_INDEX, 1)) return "n";
    if (!all_in(m->k, 0.0, TSB_MAX_INDEX, 0)) return "k";
    if (!all_in(m->rho_d, 0.0, TSB_MAX_LEVEL, 0)) return "diffuse";
    if (!all_in(m->s, 0.0, TSB_MAX_LEVEL, 0)) return "specular";
    if (m->effects & ~TSB_EFFECTS_ALL) return "effects";
    return NULL;
}

tsb_status tsb_material_check(const tsb_material *m)
{
    if (!m) return TSB_ERR_NULL;
    return tsb_material_problem(m) ? TSB_ERR_RANGE : TSB_OK;
}

tsb_status tsb_material_set_specular(tsb_material *m, tsb_spec_mode mode,
                                     const double value[TSB_CHANNELS])
{
    if (!m || !value) return TSB_ERR_NULL;
    if (!all_in(value, 0.0, TSB_MAX_LEVEL, 0)) return TSB_ERR_RANGE;
    if (!isfinite(m->c) || !(m->c >= 0.0) || m->c > TSB_MAX_C) return TSB_ERR_RANGE;
    double z = mode == TSB_SPEC_KS ? tsb_facet_norm(m->c) : 1.0;
    for (int c = 0; c < TSB_CHANNELS; ++c) {
        switch (mode) {
        case TSB_SPEC_ABSOLUTE: m->s[c] = value[c]; break;
        case TSB_SPEC_G: m->s[c] = value[c] * m->rho_d[c]; break; /* eq. 13 */
        case TSB_SPEC_KS: m->s[c] = value[c] / (4.0 * z); break;
        default: return TSB_ERR_RANGE;
        }
    }
    return all_in(m->s, 0.0, TSB_MAX_LEVEL, 0) ? TSB_OK : TSB_ERR_RANGE;
}

static const struct { const char *name; unsigned bit; } effect_names[] = {
    { "fresnel", TSB_EFFECT_FRESNEL },
    { "masking", TSB_EFFECT_MASKING },
    { "diffuse", TSB_EFFECT_DIFFUSE },
};
#define N_EFFECTS (sizeof effect_names / sizeof effect_names[0])

size_t tsb_effects_format(unsigned effects, char *buf, size_t len)
{
    char text[64] = "";
    size_t used = 0;
    for (size_t i = 0; i < N_EFFECTS; ++i) {
        if (!(effects & effect_names[i].bit)) continue;
        used += (size_t)snprintf(text + used, sizeof text - used, "%s%s",
                                 used ? "," : "", effect_names[i].name);
    }
    if (!used) used = (size_t)snprintf(text, sizeof text, "none");
    if (buf && len) snprintf(buf, len, "%s", text);
    return used;
}

tsb_status tsb_effects_parse(const char *text, unsigned *effects)
{
    if (!text || !effects) return TSB_ERR_NULL;
    if (strcmp(text, "none") == 0) { *effects = 0; return TSB_OK; }
    unsigned set = 0;
    const char *p = text;
    for (;;) {
        const char *end = strchr(p, ',');
        size_t n = end ? (size_t)(end - p) : strlen(p);
        unsigned bit = 0;
        for (size_t i = 0; i < N_EFFECTS; ++i)
            if (strlen(effect_names[i].name) == n &&
                strncmp(p, effect_names[i].name, n) == 0)
                bit = effect_names[i].bit;
        if (!bit || (set & bit)) return TSB_ERR_UNKNOWN;
        set |= bit;
        if (!end) break;
        p = end + 1;
    }
    *effects = set;
    return TSB_OK;
}
