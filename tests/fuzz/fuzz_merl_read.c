/* fuzz_merl_read.c - tsb_merl_read() and tsb_merl_lookup() on any input.
 *
 * The first byte of an input says how the rest (the content) reaches the
 * reader, so that one target covers its three ways in:
 *   2  a regular file of exactly TSB_MERL_FILE_SIZE bytes starting with
 *      the content (at most 1 MiB), zeros after it: the header decides,
 *      and a table read back is checked against what was written (35 MB
 *      read per input: the slow mode, so only this one value selects it);
 *   other even values: a regular file holding the content, judged by its
 *      size alone;
 *   odd values: a pipe giving the content (at most 64 KiB), judged by what
 *      it gives: the header first, then a short body or extra bytes.
 * Every input also looks up a zero table at angles taken from the content
 * (any doubles: NaN, infinities, huge), which must stay inside the table.
 * Contracts checked: TSB_OK exactly when a table is given back, and only
 * when mode 2 has the header 90 90 180; otherwise an I/O, format or
 * memory status with a diagnostic. */
#include "fuzz.h"

#include <tsbrdf.h>

#include <fcntl.h>
#include <string.h>
#include <unistd.h>

#define PIPE_MAX 65536
#define OVERLAY_MAX (1 << 20)

/* The full-size file of mode 2: made once, sparse; each input overwrites
 * its beginning and clears what the previous one left beyond it. */
static char full_path[4096];
static int full_fd = -1;
static size_t full_dirty;

static void remove_full(void)
{
    if (full_fd >= 0) {
        close(full_fd);
        unlink(full_path);
        full_fd = -1;
    }
}

static int write_at(int fd, const void *buf, size_t n, off_t at)
{
    const unsigned char *p = buf;
    while (n > 0) {
        ssize_t k = pwrite(fd, p, n, at);
        if (k <= 0)
            return -1;
        p += k;
        n -= (size_t)k;
        at += k;
    }
    return 0;
}

static const char *full_file(const uint8_t *content, size_t n)
{
    static const uint8_t zeros[4096];

    if (full_fd < 0) {
        const char *dir = getenv("TMPDIR");
        if (!dir || !*dir)
            dir = "/tmp";
        if ((size_t)snprintf(full_path, sizeof full_path,
                             "%s/tsbrdf-fuzz-merl-XXXXXX",
                             dir) >= sizeof full_path)
            return NULL;
        full_fd = mkstemp(full_path);
        if (full_fd < 0)
            return NULL;
        atexit(remove_full);
        if (ftruncate(full_fd, TSB_MERL_FILE_SIZE) != 0)
            return NULL;
    }
    if (write_at(full_fd, content, n, 0) != 0)
        return NULL;
    while (full_dirty > n) {
        size_t k = full_dirty - n < sizeof zeros ? full_dirty - n : sizeof zeros;
        if (write_at(full_fd, zeros, k, (off_t)(full_dirty - k)) != 0)
            return NULL;
        full_dirty -= k;
    }
    full_dirty = n;
    return full_path;
}

/* Looks up a few fixed directions and the ones the content spells (four
 * doubles at a time); every index must fall inside the table. */
static void lookups(const double *table, const uint8_t *content, size_t n)
{
    static const double fixed[][4] = {
        {0, 0, 0, 0}, {0.5, 0, 0.5, 3.14159}, {1.5707963, 1, 0.1, -2},
        {-1, 7, 1e300, -1e300}};
    double a[4], rgb[3];
    size_t i;

    for (i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
        tsb_merl_lookup(table, fixed[i][0], fixed[i][1], fixed[i][2],
                        fixed[i][3], rgb);
    for (i = 0; i + sizeof a <= n && i < 4 * sizeof a; i += sizeof a) {
        memcpy(a, content + i, sizeof a);
        tsb_merl_lookup(table, a[0], a[1], a[2], a[3], rgb);
    }
}

static const double *zero_table(void)
{
    static double *t;
    if (!t)
        t = calloc(TSB_MERL_VALUES, sizeof *t);
    return t;
}

/* Whether the file of mode 2 starts with the header 90 90 180: the
 * content, then the zeros after it. */
static int header_ok(const uint8_t *c, size_t n)
{
    static const uint8_t want[12] = {90, 0, 0, 0, 90, 0, 0, 0, 180, 0, 0, 0};
    uint8_t got[12] = {0};
    memcpy(got, c, n < sizeof got ? n : sizeof got);
    return memcmp(got, want, sizeof want) == 0;
}

/* The table read back holds the content's doubles, then zeros. */
static const char *check_table(const double *t, const uint8_t *c, size_t n)
{
    size_t values = n > 12 ? (n - 12) / 8 : 0, probe[3], i;

    probe[0] = 0;
    probe[1] = values > 0 ? values - 1 : 0;
    probe[2] = values + 1 < TSB_MERL_VALUES ? values + 1 : TSB_MERL_VALUES - 1;
    for (i = 0; i < 3; i++) {
        uint8_t want[8] = {0};
        size_t at = 12 + 8 * probe[i];
        if (at < n)
            memcpy(want, c + at, n - at < 8 ? n - at : 8);
        if (memcmp(&t[probe[i]], want, 8) != 0)
            return "a value read back differs from the file's";
    }
    return NULL;
}

const char *fuzz_merl_read_one(const uint8_t *data, size_t size)
{
    const uint8_t *content = data + 1;
    size_t n = size > 0 ? size - 1 : 0;
    int mode = size == 0 ? 0 : data[0] == 2 ? 2 : data[0] % 2, p[2] = {-1, -1};
    char pipe_path[64];
    const char *path = NULL, *why = NULL;
    const double *zeros = zero_table();
    double *table = NULL;
    tsb_diag diag;
    tsb_status st;

    if (zeros)
        lookups(zeros, content, n);
    if (mode == 0) {
        path = fuzz_file(content, n);
    } else if (mode == 1) {
        if (n > PIPE_MAX)
            n = PIPE_MAX;
        if (pipe(p) != 0)
            return NULL;
        fcntl(p[1], F_SETFL, O_NONBLOCK);
        if (n == 0 || write(p[1], content, n) == (ssize_t)n) {
            snprintf(pipe_path, sizeof pipe_path, "/proc/self/fd/%d", p[0]);
            path = pipe_path;
        }
        close(p[1]); /* the reader then sees the end after the content */
    } else {
        if (n > OVERLAY_MAX)
            n = OVERLAY_MAX;
        path = full_file(content, n);
    }
    if (!path) { /* the machine, not the reader: nothing to judge */
        if (p[0] >= 0)
            close(p[0]);
        return NULL;
    }

    memset(&diag, 'x', sizeof diag); /* the reader must terminate it */
    st = tsb_merl_read(path, &table, &diag);
    if (p[0] >= 0)
        close(p[0]);
    if (!memchr(diag.message, '\0', sizeof diag.message))
        why = "the diagnostic is not NUL-terminated";
    else if ((st == TSB_OK) != (table != NULL))
        why = "the status and the table disagree";
    else if (st == TSB_OK && !(mode == 2 && header_ok(content, n)))
        why = "a table was read from a file that is not one";
    else if (st != TSB_OK && mode == 2 && header_ok(content, n))
        why = "a full-size file with a valid header was refused";
    else if (st != TSB_OK && st != TSB_ERR_IO && st != TSB_ERR_FORMAT &&
             st != TSB_ERR_NOMEM)
        why = "a status the reader does not document";
    else if (st != TSB_OK && diag.message[0] == '\0')
        why = "a failure without a diagnostic";
    else if (st == TSB_OK)
        why = check_table(table, content, n);
    if (table)
        lookups(table, content, n);
    tsb_free(table);
    return why;
}

FUZZ_ENTRY(fuzz_merl_read_one)
