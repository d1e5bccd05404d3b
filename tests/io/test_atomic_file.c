/* test_atomic_file.c - the temporary-then-rename writer (atomic_file.c) and
 * tsb_diag_set: a target is either the complete new file or untouched,
 * and no temporary survives a failure. The tests run as root in CI, so
 * "unwritable" places are paths under a non-directory (/dev/null/x), a
 * device as the target, and a full file system (/dev/full, a tiny tmpfs). */
#include "tsb_test.h"

#include "io.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/mount.h>
#endif

typedef struct fixture {
    char dir[64];
    char path[128]; /* dir/out.binary */
} fixture;

static int setup(void **state)
{
    fixture *fx = calloc(1, sizeof *fx);
    if (!fx) return -1;
    strcpy(fx->dir, "/tmp/tsb_safe_XXXXXX");
    if (!mkdtemp(fx->dir)) {
        free(fx);
        return -1;
    }
    snprintf(fx->path, sizeof fx->path, "%s/out.binary", fx->dir);
    *state = fx;
    return 0;
}

/* Removes every entry of the directory (files, and empty directories). */
static void empty_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        char p[512];
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        if (unlink(p) != 0) rmdir(p);
    }
    closedir(d);
}

static int teardown(void **state)
{
    fixture *fx = *state;
    empty_dir(fx->dir);
    rmdir(fx->dir);
    free(fx);
    return 0;
}

/* Number of entries in dir whose name contains ".tmp.". */
static int count_temps(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strstr(e->d_name, ".tmp.")) ++n;
    closedir(d);
    return n;
}

static void write_text(const char *path, const char *text)
{
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    assert_int_equal(fputs(text, fp) >= 0, 1);
    assert_int_equal(fclose(fp), 0);
}

/* The whole content of a small file, NUL-terminated (static buffer). */
static const char *read_text(const char *path)
{
    static char buf[4096];
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    return buf;
}

static void test_commit_writes_file(void **state)
{
    fixture *fx = *state;
    mode_t old = umask(022); /* single-threaded test: umask is ours */
    tsb_safe_file f;
    tsb_diag d;
    assert_int_equal(tsb_safe_open(&f, fx->path, &d), TSB_OK);
    assert_non_null(f.fp);
    assert_string_equal(f.final_path, fx->path);
    /* The temporary is "<path>.tmp.XXXXXX", beside the target. */
    assert_int_equal(strncmp(f.temp_path, fx->path, strlen(fx->path)), 0);
    assert_string_not_equal(f.temp_path + strlen(fx->path), ".tmp.XXXXXX");
    assert_int_equal(strlen(f.temp_path), strlen(fx->path) + 11);
    assert_int_equal(count_temps(fx->dir), 1);
    assert_int_equal(tsb_safe_write(&f, "hello ", 6, &d), TSB_OK);
    assert_int_equal(tsb_safe_write(&f, "world", 5, &d), TSB_OK);
    assert_int_equal(tsb_safe_write(&f, NULL, 0, &d), TSB_OK);
    assert_int_equal(access(fx->path, F_OK), -1); /* not there until commit */
    assert_int_equal(tsb_safe_commit(&f, &d), TSB_OK);
    assert_null(f.fp);
    assert_null(f.temp_path);
    assert_string_equal(read_text(fx->path), "hello world");
    assert_int_equal(count_temps(fx->dir), 0);
    struct stat st;
    assert_int_equal(stat(fx->path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0644);
    /* Committing replaces an existing file. */
    assert_int_equal(tsb_safe_open(&f, fx->path, &d), TSB_OK);
    assert_int_equal(tsb_safe_write(&f, "new", 3, &d), TSB_OK);
    assert_int_equal(tsb_safe_commit(&f, &d), TSB_OK);
    assert_string_equal(read_text(fx->path), "new");
    umask(old);
}

static void test_mode_follows_umask(void **state)
{
    fixture *fx = *state;
    mode_t old = umask(077);
    tsb_safe_file f;
    assert_int_equal(tsb_safe_open(&f, fx->path, NULL), TSB_OK);
    assert_int_equal(tsb_safe_commit(&f, NULL), TSB_OK);
    struct stat st;
    assert_int_equal(stat(fx->path, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0600);
    umask(old);
}

static void test_write_at_any_order(void **state)
{
    fixture *fx = *state;
    tsb_safe_file f;
    tsb_diag d;
    assert_int_equal(tsb_safe_open(&f, fx->path, &d), TSB_OK);
    assert_int_equal(tsb_safe_write_at(&f, "world", 5, 6, &d), TSB_OK);
    assert_int_equal(tsb_safe_write_at(&f, "hello ", 6, 0, &d), TSB_OK);
    assert_int_equal(tsb_safe_write_at(&f, "x", 1, -1, &d), TSB_ERR_IO);
    assert_int_equal(tsb_safe_commit(&f, &d), TSB_OK);
    assert_string_equal(read_text(fx->path), "hello world");
}

static void test_abort_leaves_nothing(void **state)
{
    fixture *fx = *state;
    tsb_safe_file f;
    assert_int_equal(tsb_safe_open(&f, fx->path, NULL), TSB_OK);
    assert_int_equal(tsb_safe_write(&f, "partial", 7, NULL), TSB_OK);
    tsb_safe_abort(&f);
    assert_null(f.fp);
    assert_null(f.temp_path);
    assert_int_equal(access(fx->path, F_OK), -1);
    assert_int_equal(count_temps(fx->dir), 0);
    tsb_safe_abort(&f); /* twice is harmless */
    tsb_safe_abort(NULL);
}

/* An embedding program that closed descriptors 0, 1 and 2: the temporary
 * must not take one of them, or whatever the program then writes to
 * stdout or stderr lands in the output file. */
static void test_never_a_standard_descriptor(void **state)
{
    fixture *fx = *state;
    int saved[3];
    for (int fd = 0; fd < 3; ++fd) saved[fd] = dup(fd);
    for (int fd = 0; fd < 3; ++fd) assert_true(saved[fd] > 2);
    for (int closed = 1; closed < 8; ++closed) {
        for (int fd = 0; fd < 3; ++fd)
            if (closed & (1 << fd)) close(fd);
        tsb_safe_file f;
        tsb_status st = tsb_safe_open(&f, fx->path, NULL);
        int got = st == TSB_OK ? fileno(f.fp) : -1;
        if (st == TSB_OK) {
            tsb_safe_write(&f, "x", 1, NULL);
            st = tsb_safe_commit(&f, NULL);
        }
        /* the closed ones stay closed: the writer leaves them as it
         * found them */
        int still_closed = 1;
        for (int fd = 0; fd < 3; ++fd)
            if ((closed & (1 << fd)) && fcntl(fd, F_GETFD) != -1) still_closed = 0;
        for (int fd = 0; fd < 3; ++fd) dup2(saved[fd], fd);
        assert_int_equal(st, TSB_OK);
        assert_true(got > 2);
        assert_true(still_closed);
        assert_int_equal(count_temps(fx->dir), 0);
    }
    for (int fd = 0; fd < 3; ++fd) close(saved[fd]);
}

static void test_abort_keeps_existing(void **state)
{
    fixture *fx = *state;
    write_text(fx->path, "old table");
    tsb_safe_file f;
    assert_int_equal(tsb_safe_open(&f, fx->path, NULL), TSB_OK);
    assert_int_equal(tsb_safe_write(&f, "new", 3, NULL), TSB_OK);
    tsb_safe_abort(&f);
    assert_string_equal(read_text(fx->path), "old table");
    assert_int_equal(count_temps(fx->dir), 0);
}

static void test_missing_directory(void **state)
{
    fixture *fx = *state;
    char path[256];
    snprintf(path, sizeof path, "%s/no/such/dir/x.binary", fx->dir);
    tsb_safe_file f;
    tsb_diag d;
    assert_int_equal(tsb_safe_open(&f, path, &d), TSB_ERR_IO);
    assert_null(f.fp);
    assert_null(f.temp_path);
    char want[300];
    snprintf(want, sizeof want, "cannot create '%s.tmp.", path);
    assert_int_equal(strncmp(d.message, want, strlen(want)), 0);
    assert_non_null(strstr(d.message, "': No such file or directory"));
    tsb_safe_abort(&f); /* harmless after a failed open */
}

static void test_under_non_directory(void **state)
{
    (void)state;
    tsb_safe_file f;
    tsb_diag d;
    assert_int_equal(tsb_safe_open(&f, "/dev/null/x.binary", &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "cannot create '/dev/null/x.binary.tmp."));
    assert_non_null(strstr(d.message, "Not a directory"));
}

static void test_target_not_regular(void **state)
{
    fixture *fx = *state;
    tsb_safe_file f;
    tsb_diag d;
    /* A directory as the target: refused before anything is written. */
    assert_int_equal(tsb_safe_open(&f, fx->dir, &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "Is a directory"));
    /* A device: renaming over it would replace the device node itself
     * (root can create "/dev/full.tmp.*"), so it is refused. */
    assert_int_equal(tsb_safe_open(&f, "/dev/full", &d), TSB_ERR_IO);
    assert_string_equal(d.message, "cannot replace '/dev/full': not a regular file");
    struct stat st;
    assert_int_equal(stat("/dev/full", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    assert_int_equal(count_temps("/dev"), 0);
    /* The empty name. */
    assert_int_equal(tsb_safe_open(&f, "", &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "No such file or directory"));
}

/* Opens a safe file over an existing "old table" and points its stream at
 * /dev/full, where every write fails with ENOSPC. Returns the original
 * stream, which the caller closes. */
static FILE *open_on_full(fixture *fx, tsb_safe_file *f)
{
    write_text(fx->path, "old table");
    assert_int_equal(tsb_safe_open(f, fx->path, NULL), TSB_OK);
    FILE *orig = f->fp;
    f->fp = fopen("/dev/full", "wb");
    assert_non_null(f->fp);
    return orig;
}

/* The failure named the target and the cause, and left nothing behind. */
static void assert_enospc_clean(fixture *fx, const tsb_diag *d)
{
    char want[300];
    snprintf(want, sizeof want, "cannot write '%s': No space left on device", fx->path);
    assert_string_equal(d->message, want);
    assert_string_equal(read_text(fx->path), "old table");
    assert_int_equal(count_temps(fx->dir), 0);
}

static void test_write_enospc(void **state)
{
    fixture *fx = *state;
    if (access("/dev/full", W_OK) != 0) skip();
    tsb_safe_file f;
    tsb_diag d;
    FILE *orig = open_on_full(fx, &f);
    assert_int_equal(tsb_safe_write(&f, "data", 4, &d), TSB_ERR_IO);
    fclose(f.fp);
    f.fp = orig;
    tsb_safe_abort(&f);
    assert_enospc_clean(fx, &d);
}

/* Data held in stdio's buffer fails only at the flush in commit. */
static void test_commit_enospc(void **state)
{
    fixture *fx = *state;
    if (access("/dev/full", W_OK) != 0) skip();
    tsb_safe_file f;
    tsb_diag d;
    FILE *orig = open_on_full(fx, &f);
    assert_int_equal(fwrite("buffered", 1, 8, f.fp), 8); /* stays in the buffer */
    assert_int_equal(tsb_safe_commit(&f, &d), TSB_ERR_IO);
    assert_null(f.fp);
    assert_null(f.temp_path);
    fclose(orig);
    assert_enospc_clean(fx, &d);
}

/* A real full file system: a 64 KiB tmpfs, if this process may mount. */
static void test_full_filesystem(void **state)
{
#ifdef __linux__
    fixture *fx = *state;
    char mnt[128];
    snprintf(mnt, sizeof mnt, "%s/small", fx->dir);
    assert_int_equal(mkdir(mnt, 0755), 0);
    if (mount("tmpfs", mnt, "tmpfs", 0, "size=64k") != 0) {
        print_message("[  SKIP    ] cannot mount a tmpfs here (%s): the full-disk "
                      "case is covered by /dev/full only\n", strerror(errno));
        rmdir(mnt);
        skip();
    }
    char path[256];
    snprintf(path, sizeof path, "%s/x.binary", mnt);
    write_text(path, "old table");
    static char big[256 * 1024];
    memset(big, 0x5a, sizeof big);
    tsb_safe_file f;
    tsb_diag d;
    assert_int_equal(tsb_safe_open(&f, path, &d), TSB_OK);
    tsb_status st = tsb_safe_write(&f, big, sizeof big, &d);
    if (st == TSB_OK) st = tsb_safe_commit(&f, &d);
    else tsb_safe_abort(&f);
    assert_int_equal(st, TSB_ERR_IO);
    assert_non_null(strstr(d.message, "No space left on device"));
    assert_string_equal(read_text(path), "old table");
    assert_int_equal(count_temps(mnt), 0);
    unlink(path);
    assert_int_equal(umount2(mnt, MNT_DETACH), 0);
    rmdir(mnt);
#else
    (void)state;
    skip();
#endif
}

static void test_rename_failure(void **state)
{
    fixture *fx = *state;
    tsb_safe_file f;
    tsb_diag d;
    assert_int_equal(tsb_safe_open(&f, fx->path, &d), TSB_OK);
    assert_int_equal(tsb_safe_write(&f, "data", 4, &d), TSB_OK);
    /* The target becomes a non-empty directory before the commit. */
    assert_int_equal(mkdir(fx->path, 0755), 0);
    char inner[256];
    snprintf(inner, sizeof inner, "%s/keep", fx->path);
    write_text(inner, "x");
    assert_int_equal(tsb_safe_commit(&f, &d), TSB_ERR_IO);
    assert_non_null(strstr(d.message, "cannot rename '"));
    assert_int_equal(count_temps(fx->dir), 0);
    assert_string_equal(read_text(inner), "x");
    unlink(inner);
    rmdir(fx->path);
}

static void test_null_arguments(void **state)
{
    (void)state;
    tsb_safe_file f;
    assert_int_equal(tsb_safe_open(NULL, "x", NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_safe_open(&f, NULL, NULL), TSB_ERR_NULL);
    assert_null(f.fp);
    assert_int_equal(tsb_safe_write(NULL, "x", 1, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_safe_write(&f, NULL, 1, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_safe_write(&f, "x", 1, NULL), TSB_ERR_IO); /* not open */
    assert_int_equal(tsb_safe_commit(NULL, NULL), TSB_ERR_NULL);
    assert_int_equal(tsb_safe_commit(&f, NULL), TSB_ERR_IO);
}

static void test_diag_set(void **state)
{
    (void)state;
    tsb_diag d;
    tsb_diag_set(&d, "cannot %s '%s': %d", "write", "x", 5);
    assert_string_equal(d.message, "cannot write 'x': 5");
    tsb_diag_set(NULL, "ignored %d", 1); /* NULL is fine */
    tsb_diag_set(&d, NULL);
    assert_string_equal(d.message, "");
    /* Long text is cut, never overflowed, and stays terminated. */
    char longer[2000];
    memset(longer, 'a', sizeof longer - 1);
    longer[sizeof longer - 1] = '\0';
    tsb_diag_set(&d, "%s", longer);
    assert_int_equal(strlen(d.message), sizeof d.message - 1);
    char text[64];
    assert_string_equal(tsb_errno_text(ENOENT, text, sizeof text),
                        "No such file or directory");
    assert_string_equal(tsb_errno_text(ENOENT, NULL, 0), "");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_commit_writes_file, setup, teardown),
        cmocka_unit_test_setup_teardown(test_mode_follows_umask, setup, teardown),
        cmocka_unit_test_setup_teardown(test_write_at_any_order, setup, teardown),
        cmocka_unit_test_setup_teardown(test_abort_leaves_nothing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_abort_keeps_existing, setup, teardown),
        cmocka_unit_test_setup_teardown(test_never_a_standard_descriptor, setup, teardown),
        cmocka_unit_test_setup_teardown(test_missing_directory, setup, teardown),
        cmocka_unit_test(test_under_non_directory),
        cmocka_unit_test_setup_teardown(test_target_not_regular, setup, teardown),
        cmocka_unit_test_setup_teardown(test_write_enospc, setup, teardown),
        cmocka_unit_test_setup_teardown(test_commit_enospc, setup, teardown),
        cmocka_unit_test_setup_teardown(test_full_filesystem, setup, teardown),
        cmocka_unit_test_setup_teardown(test_rename_failure, setup, teardown),
        cmocka_unit_test(test_null_arguments),
        cmocka_unit_test(test_diag_set),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
