/* status.c - the library's one status enum as text, and its version. */
#include "tsbrdf.h"

const char *tsb_version(void) { return TSB_VERSION_STRING; }

const char *tsb_strerror(tsb_status status)
{
    switch (status) {
    case TSB_OK: return "success";
    case TSB_ERR_NULL: return "a required argument is missing (NULL pointer)";
    case TSB_ERR_RANGE: return "a parameter is not finite or is out of range";
    case TSB_ERR_NOMEM: return "out of memory";
    case TSB_ERR_IO: return "input/output error";
    case TSB_ERR_FORMAT: return "the file is not in the expected format";
    case TSB_ERR_CANCELLED: return "cancelled";
    case TSB_ERR_DIVERGENT:
        return "the reflectance has no finite value here (masking is off at a grazing angle)";
    case TSB_ERR_UNKNOWN: return "unknown name";
    case TSB_ERR_EXR: return "the OpenEXR library reported an error";
    case TSB_ERR_DIRECTION: return "a direction vector is zero or not finite";
    case TSB_ERR_OVERFLOW:
        return "the reflectance exceeds the largest double here (both directions within ~1e-154 of grazing): the largest double is returned";
    }
    return "unknown status";
}
