/* cmd_info.c - "tsbrdf info": what a MERL table or an OpenEXR file holds,
 * as one readable report on stdout (tsb_info_read does the reading). */
#include "cli.h"

#include "driver.h"

#include <tsbrdf.h>
#include "inspect.h"
#include "io.h"

#include <stdlib.h>
#include <string.h>

static const cli_help help = {
    "FILE",
    "Describes FILE, a MERL .binary table, an RGL .bsdf file or any OpenEXR\n"
    "file (ours or anyone's), recognized by its content, not its name.\n\n"
    "For an RGL .bsdf file: the container version, the description (the\n"
    "model and its parameters, for ours), every field with its type, shape,\n"
    "offset and size, and its values; a truncated or malformed file (bad\n"
    "magic, a field beyond the end, misaligned, unknown type, a field\n"
    "Mitsuba needs missing or of the wrong shape) is an error.\n"
    "For an EXR file: every part with its data window, storage and\n"
    "compression, every attribute with its type and value, and every\n"
    "channel with its type. For a MERL table: the dimensions and the scale\n"
    "convention. Then, per channel, the range of the finite values and the\n"
    "number of cells that are zero (-0 included), negative, and not finite\n"
    "(NaN or infinite). Every chunk of an EXR file is read and decoded, so a\n"
    "truncated or damaged file is reported as such; the counts cover the\n"
    "full-resolution level of a tiled part; deep parts are listed but their\n"
    "values not read. A MERL table's values are the BRDF a reader sees\n"
    "(stored value times the channel's scale, 1/sr): the -1 'no data' of\n"
    "measured tables counts as negative.",
    "  0  the file was described\n"
    "  1  FILE is missing or unreadable, truncated or damaged, or none of\n"
    "     a MERL table, an RGL .bsdf and an OpenEXR file; standard output\n"
    "     not writable\n"
    "  2  a usage error: no FILE, more than one, or an unknown option",
    NULL};

/* 71303168 -> "71,303,168". */
static const char *grouped(long long v, char *buf, size_t len)
{
    char digits[32];
    int n = snprintf(digits, sizeof digits, "%lld", v < 0 ? -v : v);
    size_t o = 0;
    if (v < 0 && o + 1 < len) buf[o++] = '-';
    for (int i = 0; i < n && o + 2 < len; ++i) {
        if (i > 0 && (n - i) % 3 == 0) buf[o++] = ',';
        buf[o++] = digits[i];
    }
    buf[o] = '\0';
    return buf;
}

/* A value as the shortest text that reads back as the same number of the
 * channel's type (a float channel's 0.1f is "0.1", not its double). */
static const char *value_text(double v, const char *type, char *buf,
                              size_t len)
{
    int is_float = strcmp(type, "float") == 0 || strcmp(type, "half") == 0;
    if (strcmp(type, "uint") == 0) {
        snprintf(buf, len, "%.0f", v);
        return buf;
    }
    tsb_format_double(v, is_float ? TSB_NUMBER_FLOAT : TSB_NUMBER_SHORTEST,
                      buf, len);
    return buf;
}

/* "half" or "half (sampling 2 x 2)". */
static void type_text(const tsb_info_channel *ch, char *buf, size_t len)
{
    if (ch->x_sampling != 1 || ch->y_sampling != 1)
        snprintf(buf, len, "%s (sampling %d x %d)", ch->type, ch->x_sampling,
                 ch->y_sampling);
    else
        snprintf(buf, len, "%s", ch->type);
}

static void print_channels(const tsb_info_part *p, int deep)
{
    char type[64], lo[40], hi[40];
    int name_w = 1, type_w = 1;
    for (int c = 0; c < p->channel_count; ++c) {
        int n = (int)strlen(p->channels[c].name);
        type_text(&p->channels[c], type, sizeof type);
        if (n > name_w) name_w = n;
        if ((int)strlen(type) > type_w) type_w = (int)strlen(type);
    }
    for (int c = 0; c < p->channel_count; ++c) {
        const tsb_info_channel *ch = &p->channels[c];
        type_text(ch, type, sizeof type);
        if (deep) {
            printf("    %-*s  %-*s  values not read (deep data)\n", name_w,
                   ch->name, type_w, type);
            continue;
        }
        printf("    %-*s  %-*s  min %s  max %s  zeros %llu  negative %llu  "
               "non-finite %llu\n",
               name_w, ch->name, type_w, type,
               value_text(ch->min, ch->type, lo, sizeof lo),
               value_text(ch->max, ch->type, hi, sizeof hi), ch->zeros,
               ch->negatives, ch->nonfinite);
    }
}

static void print_merl(const tsb_info *info)
{
    const tsb_info_part *p = &info->parts[0];
    char size[32], cells[32];
    unsigned long long negatives = 0;

    printf("kind: MERL .binary table, %s bytes\n",
           grouped(info->file_size, size, sizeof size));
    printf("dims: %d x %d x %d (theta_h x theta_d x phi_d), planar RGB "
           "float64, little-endian\n",
           info->dims[0], info->dims[1], info->dims[2]);
    printf("values: the BRDF (1/sr) a reader sees, stored value x scale "
           "(R 1/1500, G 1.15/1500, B 1.66/1500)\n");
    printf("channels (%s cells each):\n",
           grouped(p->channel_count ? (long long)p->channels[0].count : 0,
                   cells, sizeof cells));
    print_channels(p, 0);
    for (int c = 0; c < p->channel_count; ++c)
        negatives += p->channels[c].negatives;
    if (negatives)
        printf("note: measured MERL tables hold -1 (no data) where a "
               "direction is below the horizon\n");
}

static void print_exr(const tsb_info *info)
{
    char size[32];
    printf("kind: OpenEXR, %d part%s, %s bytes\n", info->part_count,
           info->part_count == 1 ? "" : "s",
           grouped(info->file_size, size, sizeof size));
    for (int i = 0; i < info->part_count; ++i) {
        const tsb_info_part *p = &info->parts[i];
        int deep = strncmp(p->storage, "deep", 4) == 0;
        if (p->name[0])
            printf("part %d '%s': ", i, p->name);
        else
            printf("part %d: ", i);
        printf("%d x %d, %s, compression %s\n", p->width, p->height,
               p->storage, p->compression);
        printf("  attributes:\n");
        for (int a = 0; a < p->attr_count; ++a)
            printf("    %s (%s) %s\n", p->attrs[a].name, p->attrs[a].type,
                   p->attrs[a].value);
        printf("  channels:\n");
        print_channels(p, deep);
    }
}

/* An RGL .bsdf file: the container, the description, then each field with
 * its type, shape and place (the attributes after version and the
 * description, in field order) and its values (the channels). */
static void print_rgl(const tsb_info *info)
{
    const tsb_info_part *p = &info->parts[0];
    char size[32];
    const char *version = p->attr_count > 0 ? p->attrs[0].value : "?";
    printf("kind: RGL .bsdf (tensor_file %s), %d fields, %s bytes\n", version,
           p->channel_count, grouped(info->file_size, size, sizeof size));
    if (p->attr_count > 1)
        printf("description: %s\n", p->attrs[1].value);
    printf("fields:\n");
    for (int a = 2; a < p->attr_count; ++a)
        printf("  %s (%s) %s\n", p->attrs[a].name, p->attrs[a].type,
               p->attrs[a].value);
    printf("values:\n");
    print_channels(p, 0);
}

static int run(cli_base *b)
{
    tsb_info *info = NULL;
    tsb_diag diag;
    tsb_status st;

    if (b->nwords == 0) return cli_usage(b->cmd, "no file given (FILE)");

    diag.message[0] = '\0';
    st = tsb_info_read(b->words[0], &info, &diag);
    if (st != TSB_OK) return cli_status(b->cmd, b->words[0], st, &diag);
    printf("file: %s\n", b->words[0]);
    if (info->kind == TSB_INFO_MERL)
        print_merl(info);
    else if (info->kind == TSB_INFO_RGL)
        print_rgl(info);
    else
        print_exr(info);
    tsb_info_free(info);
    return CLI_OK;
}

/* It has no options of its own. */
const cli_command cli_info_command = {
    .name = "info", .summary = "describe a MERL table, an RGL .bsdf or an EXR file",
    .help = &help, .words = 1, .size = sizeof(cli_base), .run = run};
