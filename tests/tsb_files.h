/* tsb_files.h - files and directories in tests: a fresh directory, its
 * entry count (to check that nothing was left behind), whole-file reads and
 * writes, removal. Static inline so that a program may use any subset. */
#ifndef TSB_FILES_H
#define TSB_FILES_H

#include "tsb_test.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Entries of dir other than "." and "..". */
static inline int count_entries(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;

    assert_non_null(d);
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            n++;
    closedir(d);
    return n;
}

static inline long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 ? (long)st.st_size : -1;
}

static inline void write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* The whole file, NUL-terminated (free it); *n is its size. */
static inline char *read_whole(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    size_t len = 0, k;
    char chunk[65536];

    assert_non_null(f);
    buf = malloc(1);
    assert_non_null(buf);
    while ((k = fread(chunk, 1, sizeof chunk, f)) > 0) {
        buf = realloc(buf, len + k + 1);
        assert_non_null(buf);
        memcpy(buf + len, chunk, k);
        len += k;
    }
    fclose(f);
    buf[len] = '\0';
    *n = len;
    return buf;
}

static inline void assert_file_is(const char *path, const char *text)
{
    size_t n;
    char *got = read_whole(path, &n);
    assert_int_equal(n, strlen(text));
    assert_memory_equal(got, text, n);
    free(got);
}

/* A new directory under $TMPDIR (or /tmp) named after the test. */
static inline void make_temp_dir(char *buf, size_t len, const char *name)
{
    const char *base = getenv("TMPDIR");
    snprintf(buf, len, "%s/tsbrdf-%s.XXXXXX", base && base[0] ? base : "/tmp",
             name);
    assert_non_null(mkdtemp(buf));
}

static inline void remove_tree(const char *path)
{
    DIR *d = opendir(path);
    struct dirent *e;

    if (!d) {
        remove(path);
        return;
    }
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        size_t n = strlen(path) + strlen(e->d_name) + 2;
        char *sub = malloc(n);
        assert_non_null(sub);
        snprintf(sub, n, "%s/%s", path, e->d_name);
        remove_tree(sub);
        free(sub);
    }
    closedir(d);
    rmdir(path);
}

/* The fixture of the CLI tests: a fresh directory per test and the path of
 * an output file in it. */
typedef struct tsb_dir_fixture {
    char dir[512];
    char out[600]; /* dir/OUT: where the command under test writes */
} tsb_dir_fixture;

static inline int tsb_dir_fixture_setup(void **state, const char *name,
                                        const char *out)
{
    tsb_dir_fixture *f = calloc(1, sizeof *f);
    if (!f)
        return -1;
    make_temp_dir(f->dir, sizeof f->dir, name);
    snprintf(f->out, sizeof f->out, "%s/%s", f->dir, out);
    *state = f;
    return 0;
}

static inline int tsb_dir_fixture_teardown(void **state)
{
    tsb_dir_fixture *f = *state;
    remove_tree(f->dir);
    free(f);
    return 0;
}

#endif
