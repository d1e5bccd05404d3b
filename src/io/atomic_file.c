/* atomic_file.c - output files that are either complete or absent, and the
 * diagnostics of functions that touch files.
 *
 * A bake writes 35 MB; a crash, a full disk or a cancel half way through
 * must not leave a truncated table where a renderer will find it, nor
 * destroy the table that was there before. So every output goes to a
 * temporary "<path>.tmp.XXXXXX" in the same directory (rename is atomic only
 * within one file system), is written whole and closed, and only then
 * renamed over the target (no fsync: see tsb_safe_commit). Any failure removes the temporary and leaves the target
 * as it was. */
#include "io.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

void tsb_diag_set(tsb_diag *diag, const char *fmt, ...)
{
    if (!diag) return;
    if (!fmt) {
        diag->message[0] = '\0';
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(diag->message, sizeof diag->message, fmt, ap);
    va_end(ap);
    if (n < 0) diag->message[0] = '\0'; /* an encoding error: say nothing */
}

const char *tsb_errno_text(int errnum, char *buf, size_t len)
{
    if (!buf || len == 0) return "";
    /* strerror() may use a static buffer; the library promises
     * reentrancy, so use strerror_r. Which strerror_r <string.h> declares
     * depends on the feature macros: the XSI one returns int, the GNU one
     * returns the text (which need not be in buf). */
#if defined(_GNU_SOURCE) || !(defined(_POSIX_C_SOURCE) && _POSIX_C_SOURCE >= 200112L)
    const char *t = strerror_r(errnum, buf, len);
    if (t != buf) snprintf(buf, len, "%s", t ? t : "unknown error");
#else
    if (strerror_r(errnum, buf, len) != 0)
        snprintf(buf, len, "error %d", errnum);
#endif
    return buf;
}

/* Sets diag to "cannot WHAT 'NAME': <system error>". */
static void diag_errno(tsb_diag *diag, const char *what, const char *name,
                       int errnum)
{
    char text[128];
    tsb_diag_set(diag, "cannot %s '%s': %s", what, name,
                 tsb_errno_text(errnum, text, sizeof text));
}

/* The process's umask without changing it. umask() can only be read by
 * setting it, and setting it twice races with every other thread that
 * creates files; Linux shows it in /proc/self/status instead. Elsewhere
 * assume the common 022. */
static mode_t current_umask(void)
{
    mode_t mask = 022;
    FILE *fp = fopen("/proc/self/status", "r");
    if (!fp) return mask;
    char line[256];
    while (fgets(line, sizeof line, fp)) {
        unsigned long v;
        if (sscanf(line, "Umask: %lo", &v) == 1) {
            mask = (mode_t)(v & 0777);
            break;
        }
    }
    fclose(fp);
    return mask;
}

/* The name the user knows the file by, for messages. */
static const char *target_name(const tsb_safe_file *f)
{
    return f->final_path ? f->final_path : "(temporary file)";
}

static void release(tsb_safe_file *f)
{
    free(f->final_path);
    free(f->temp_path);
    f->fp = NULL;
    f->final_path = NULL;
    f->temp_path = NULL;
}

tsb_status tsb_safe_open(tsb_safe_file *f, const char *path, tsb_diag *diag)
{
    if (!f) return TSB_ERR_NULL;
    f->fp = NULL;
    f->final_path = NULL;
    f->temp_path = NULL;
    if (!path) return TSB_ERR_NULL;
    tsb_diag_set(diag, "%s", "");
    if (path[0] == '\0') {
        diag_errno(diag, "create", path, ENOENT);
        return TSB_ERR_IO;
    }

    /* Renaming over a device or a directory would replace the node itself
     * (as root, "/dev/full" would become a regular file): only a regular
     * file, or nothing, may be replaced. A symbolic link to a regular file
     * is replaced by the new file, as with any atomic writer. */
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode))
            diag_errno(diag, "replace", path, EISDIR);
        else
            tsb_diag_set(diag, "cannot replace '%s': not a regular file", path);
        return TSB_ERR_IO;
    }

    static const char suffix[] = ".tmp.XXXXXX";
    size_t len = strlen(path);
    f->final_path = malloc(len + 1);
    f->temp_path = malloc(len + sizeof suffix);
    if (!f->final_path || !f->temp_path) {
        release(f);
        return TSB_ERR_NOMEM;
    }
    memcpy(f->final_path, path, len + 1);
    memcpy(f->temp_path, path, len);
    memcpy(f->temp_path + len, suffix, sizeof suffix);

    int fd = mkstemp(f->temp_path);
    if (fd < 0) {
        diag_errno(diag, "create", f->temp_path, errno);
        release(f);
        return TSB_ERR_IO;
    }
    /* Never 0, 1 or 2: if the embedding program closed one of those,
     * mkstemp returns it, and whatever the program then writes to its
     * stdout or stderr would land in the output. Move the temporary above
     * them, leaving the closed ones closed. */
    if (fd <= 2) {
        int high = fcntl(fd, F_DUPFD, 3);
        int e = errno;
        close(fd);
        if (high < 0) {
            unlink(f->temp_path);
            diag_errno(diag, "create", f->temp_path, e);
            release(f);
            return TSB_ERR_IO;
        }
        fd = high;
    }
    /* mkstemp makes the file 0600; it becomes the user's output, so give
     * it 0644 less the umask (fopen would give 0666 less the umask; we do
     * not make outputs group- or world-writable whatever the umask). */
    const char *what = "set the mode of";
    if (fchmod(fd, 0644 & ~current_umask()) == 0) {
        what = "open";
        f->fp = fdopen(fd, "wb");
        if (f->fp) return TSB_OK;
    }
    int e = errno;
    close(fd);
    unlink(f->temp_path);
    diag_errno(diag, what, f->temp_path, e);
    release(f);
    return TSB_ERR_IO;
}

/* Writes all n bytes at offset, or at the file position if offset < 0:
 * through EINTR and short writes, which a full disk or a signal cause. */
static tsb_status write_all(tsb_safe_file *f, const char *p, size_t n,
                            long long offset, tsb_diag *diag)
{
    const char *name = target_name(f);
    int fd = fileno(f->fp);
    while (n > 0) {
        /* Some systems fail writes above INT_MAX bytes; 1 GiB at a time. */
        size_t chunk = n < ((size_t)1 << 30) ? n : ((size_t)1 << 30);
        ssize_t w = offset < 0 ? write(fd, p, chunk)
                               : pwrite(fd, p, chunk, (off_t)offset);
        if (w < 0) {
            if (errno == EINTR) continue;
            diag_errno(diag, "write", name, errno);
            return TSB_ERR_IO;
        }
        if (w == 0) { /* no progress and no error: treat as a full device */
            diag_errno(diag, "write", name, ENOSPC);
            return TSB_ERR_IO;
        }
        p += w;
        n -= (size_t)w;
        if (offset >= 0) offset += w;
    }
    return TSB_OK;
}

tsb_status tsb_safe_write(tsb_safe_file *f, const void *data, size_t n,
                          tsb_diag *diag)
{
    if (!f || (!data && n > 0)) return TSB_ERR_NULL;
    if (!f->fp) return TSB_ERR_IO;
    /* Bytes go straight to the descriptor: stdio's fwrite reports a short
     * count after EINTR or a partial write without saying how much of its
     * buffer reached the file, so retrying through it could duplicate or
     * drop bytes. Flush first in case a caller used stdio on fp. */
    if (fflush(f->fp) != 0) {
        diag_errno(diag, "write", target_name(f), errno);
        return TSB_ERR_IO;
    }
    return write_all(f, data, n, -1, diag);
}

tsb_status tsb_safe_write_at(tsb_safe_file *f, const void *data, size_t n,
                             long long offset, tsb_diag *diag)
{
    if (!f || (!data && n > 0)) return TSB_ERR_NULL;
    if (!f->fp || offset < 0) return TSB_ERR_IO;
    return write_all(f, data, n, offset, diag);
}

tsb_status tsb_safe_commit(tsb_safe_file *f, tsb_diag *diag)
{
    if (!f) return TSB_ERR_NULL;
    if (!f->fp || !f->temp_path || !f->final_path) {
        tsb_safe_abort(f);
        return TSB_ERR_IO;
    }
    /* Every step is checked: on NFS the error often shows only at close.
     * There is no fsync, as dd and cp do none: the rename below makes the
     * file appear whole or not at all to every process, which is what we
     * promise; durability across a power failure is the file system's
     * (ext4 flushes a file renamed over another, auto_da_alloc). An fsync
     * here costs more than the whole bake (13 of 33 ms, measured). */
    int e = 0;
    if (fflush(f->fp) != 0) e = errno;
    if (fclose(f->fp) != 0 && !e) e = errno;
    f->fp = NULL;
    if (e) {
        diag_errno(diag, "write", f->final_path, e);
        tsb_safe_abort(f);
        return TSB_ERR_IO;
    }
    if (rename(f->temp_path, f->final_path) != 0) {
        char text[128];
        tsb_diag_set(diag, "cannot rename '%s' to '%s': %s", f->temp_path,
                     f->final_path, tsb_errno_text(errno, text, sizeof text));
        tsb_safe_abort(f);
        return TSB_ERR_IO;
    }
    release(f);
    return TSB_OK;
}

void tsb_safe_abort(tsb_safe_file *f)
{
    if (!f) return;
    if (f->fp) fclose(f->fp);
    if (f->temp_path) unlink(f->temp_path);
    release(f);
}
