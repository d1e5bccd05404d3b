/* test_fuzz_regressions.c - the fuzz targets' functions (tests/fuzz/) on
 * every file of their seed corpus (tests/fuzz/corpus/TARGET) and of the
 * inputs that once made them crash (tests/fuzz/regressions/TARGET, each
 * named after what it found): no crash, and every contract the target
 * checks holds (a clean status and diagnostic). Under TSB_SANITIZE this
 * is the check that a fixed memory error stays fixed. */
#include "tsb_test.h"

#include "fuzz/fuzz.h"

#include <dirent.h>
#include <errno.h>
#include <string.h>

typedef const char *(*target_fn)(const uint8_t *data, size_t size);

/* The whole file in a buffer of exactly its size (so that a read past the
 * end is caught), or NULL for an empty file; *n is the size. */
static uint8_t *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    uint8_t *buf = NULL;
    long size;

    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    size = ftell(f);
    assert_true(size >= 0);
    rewind(f);
    *n = (size_t)size;
    if (size > 0) {
        buf = malloc((size_t)size);
        assert_non_null(buf);
        assert_int_equal(fread(buf, 1, (size_t)size, f), (size_t)size);
    }
    fclose(f);
    return buf;
}

/* Feeds every file of dir (a path under tests/fuzz) to fn; returns how
 * many there were (0 if dir does not exist, when must_exist is 0). */
static int feed_dir(const char *dir, target_fn fn, int must_exist)
{
    char path[4096];
    struct dirent *e;
    DIR *d;
    int count = 0;

    snprintf(path, sizeof path, "%s/tests/fuzz/%s", TSB_SOURCE_DIR, dir);
    d = opendir(path);
    if (!d) {
        if (must_exist || errno != ENOENT) {
            print_error("cannot open %s: %s\n", path, strerror(errno));
            fail();
        }
        return 0;
    }
    while ((e = readdir(d)) != NULL) {
        char file[8192];
        size_t n;
        uint8_t *data;
        const char *why;
        if (e->d_name[0] == '.')
            continue;
        snprintf(file, sizeof file, "%s/%s", path, e->d_name);
        data = slurp(file, &n);
        why = fn(data ? data : (const uint8_t *)"", n);
        free(data);
        if (why) {
            print_error("%s/%s: %s\n", dir, e->d_name, why);
            closedir(d);
            fail();
        }
        count++;
    }
    closedir(d);
    return count;
}

static void check_target(const char *name, target_fn fn)
{
    char dir[64];
    snprintf(dir, sizeof dir, "corpus/%s", name);
    assert_true(feed_dir(dir, fn, 1) > 0);
    snprintf(dir, sizeof dir, "regressions/%s", name);
    feed_dir(dir, fn, 0);
}

static void test_merl_read(void **state)
{
    (void)state;
    check_target("merl", fuzz_merl_read_one);
}

static void test_info(void **state)
{
    (void)state;
    check_target("info", fuzz_info_one);
}

static void test_numbers(void **state)
{
    (void)state;
    check_target("numbers", fuzz_numbers_one);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_merl_read),
        cmocka_unit_test(test_info),
        cmocka_unit_test(test_numbers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
