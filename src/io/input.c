/* input.c - opening a file to read: the one way the readers (tsb_merl_read,
 * the inspector behind `tsbrdf info`) open their input.
 *
 * Only a regular file will do: a MERL table is judged by its size and EXR
 * parts are read at their offsets. And it is refused before anything
 * waits on it: open() of a FIFO with no writer blocks forever (`mkfifo f;
 * tsbrdf info f`), so the file is opened with O_NONBLOCK, which never
 * blocks in open(), checked with fstat, and only then made blocking again
 * for the reads. O_NOCTTY: a terminal named as input never becomes the
 * process's controlling terminal. */
#include "io.h"

#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

int tsb_open_input(const char *path, tsb_diag *diag)
{
    char text[128];
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    if (fd < 0) {
        tsb_diag_set(diag, "cannot open '%s': %s", path,
                     tsb_errno_text(errno, text, sizeof text));
        return -1;
    }
    struct stat sb;
    int bad = fstat(fd, &sb) != 0 ? errno : !S_ISREG(sb.st_mode) ? -1 : 0;
    if (!bad) {
        int flags = fcntl(fd, F_GETFL);
        if (flags == -1 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) == -1) bad = errno;
    }
    if (bad) {
        tsb_diag_set(diag, "cannot read '%s': %s", path,
                     bad > 0 ? tsb_errno_text(bad, text, sizeof text)
                     : S_ISDIR(sb.st_mode)
                         ? tsb_errno_text(EISDIR, text, sizeof text)
                         : "not a regular file");
        close(fd);
        return -1;
    }
    return fd;
}
