/* fuzz_file.c - the readers under test take a path: each input goes to one
 * regular file, made once and rewritten in place (see fuzz.h). */
#include "fuzz.h"

#include <string.h>
#include <unistd.h>

static char path[4096];
static int fd = -1;

static void remove_file(void)
{
    if (fd >= 0) {
        close(fd);
        unlink(path);
        fd = -1;
    }
}

const char *fuzz_file(const uint8_t *data, size_t size)
{
    size_t done = 0;

    if (fd < 0) {
        const char *dir = getenv("TMPDIR");
        if (!dir || !*dir)
            dir = "/tmp";
        if ((size_t)snprintf(path, sizeof path, "%s/tsbrdf-fuzz-XXXXXX",
                             dir) >= sizeof path)
            return NULL;
        fd = mkstemp(path);
        if (fd < 0)
            return NULL;
        atexit(remove_file);
    }
    if (ftruncate(fd, 0) != 0)
        return NULL;
    while (done < size) {
        ssize_t k = pwrite(fd, data + done, size - done, (off_t)done);
        if (k <= 0)
            return NULL;
        done += (size_t)k;
    }
    return path;
}
