/* fuzz_info.c - tsb_info_read() (tsbrdf info) on any file: the input is the
 * whole file. Mostly EXR: the seeds are small valid files (scanline and
 * tiled, multi-part, half and float, each lossless compression) that the
 * fuzzer damages; inputs with the MERL header reach the MERL path, whose
 * tables are never of full size here (fuzz_merl_read covers those).
 * Contracts checked: TSB_OK exactly when a description is given back, a
 * failure has a documented status and a diagnostic, and every field of a
 * description is sane (text NUL-terminated, counts matching the arrays);
 * reading every field lets AddressSanitizer check the arrays' bounds. */
#include "fuzz.h"

#include <tsbrdf.h>
#include "inspect.h"

#include <string.h>

#define TERMINATED(s) (memchr((s), '\0', sizeof(s)) != NULL)

static const char *check_channel(const tsb_info_channel *c)
{
    if (!TERMINATED(c->name) || !TERMINATED(c->type))
        return "a channel's name or type is not NUL-terminated";
    if (c->zeros > c->count || c->negatives > c->count ||
        c->nonfinite > c->count)
        return "a channel counts more special cells than cells";
    if (c->min > c->max)
        return "a channel's min is above its max";
    return NULL;
}

static const char *check_info(const tsb_info *info)
{
    int i, j;

    if (info->kind != TSB_INFO_MERL && info->kind != TSB_INFO_EXR)
        return "an unknown kind";
    if (info->part_count < 0 || (info->part_count > 0 && !info->parts))
        return "the part count and the parts disagree";
    for (i = 0; i < info->part_count; i++) {
        const tsb_info_part *p = &info->parts[i];
        if (!TERMINATED(p->name) || !TERMINATED(p->storage) ||
            !TERMINATED(p->compression))
            return "a part's text is not NUL-terminated";
        if (p->channel_count < 0 || (p->channel_count > 0 && !p->channels) ||
            p->attr_count < 0 || (p->attr_count > 0 && !p->attrs))
            return "a part's counts and arrays disagree";
        for (j = 0; j < p->channel_count; j++) {
            const char *why = check_channel(&p->channels[j]);
            if (why)
                return why;
        }
        for (j = 0; j < p->attr_count; j++) {
            const tsb_info_attr *a = &p->attrs[j];
            if (!TERMINATED(a->name) || !TERMINATED(a->type) ||
                !TERMINATED(a->value))
                return "an attribute's text is not NUL-terminated";
        }
    }
    return NULL;
}

const char *fuzz_info_one(const uint8_t *data, size_t size)
{
    const char *path = fuzz_file(data, size), *why = NULL;
    tsb_info *info = (tsb_info *)&why; /* must be set to NULL on failure */
    tsb_diag diag;
    tsb_status st;

    if (!path)
        return NULL;
    memset(&diag, 'x', sizeof diag);
    st = tsb_info_read(path, &info, &diag);
    if (!TERMINATED(diag.message))
        why = "the diagnostic is not NUL-terminated";
    else if ((st == TSB_OK) != (info != NULL))
        why = "the status and the description disagree";
    else if (st != TSB_OK && st != TSB_ERR_IO && st != TSB_ERR_FORMAT &&
             st != TSB_ERR_NOMEM)
        why = "a status the reader does not document";
    else if (st != TSB_OK && diag.message[0] == '\0')
        why = "a failure without a diagnostic";
    else if (st == TSB_OK)
        why = check_info(info);
    if (st == TSB_OK)
        tsb_info_free(info);
    return why;
}

FUZZ_ENTRY(fuzz_info_one)
