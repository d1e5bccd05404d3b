/* test_cli_exr.c - "tsbrdf lobes" and "tsbrdf slice" from the outside
 * (cli_run.h): the files they write (read back with OpenEXR's C API and
 * compared with the library's pixel functions), every class of bad input
 * as a usage error naming the option, with nothing left on disk and an
 * existing file untouched, unwritable paths, signals, and the help. */
#include "cli_run.h"

#include "exr_read.h"
#include "tsb_files.h"

#include <tsbrdf.h>

#include <time.h>

typedef tsb_dir_fixture fixture;

static int setup(void **state)
{
    return tsb_dir_fixture_setup(state, "test-cli-exr", "out.exr");
}

static int teardown(void **state)
{
    return tsb_dir_fixture_teardown(state);
}

/* A run of CMD -o DIR/out.exr ARGS... that must fail with status and a
 * message containing needle, leaving the directory as it was (empty, or
 * holding the old out.exr when existing). */
static void bad_run_v(void **state, int existing, int status,
                      const char *needle, const char *const *args)
{
    fixture *f = *state;
    const char *argv[40];
    int n = 0;
    run_result r;

    if (existing) write_file(f->out, "old\n", 4);
    argv[n++] = args[0];
    argv[n++] = "-o";
    argv[n++] = f->out;
    for (int i = 1; args[i] && n < 39; i++) argv[n++] = args[i];
    argv[n] = NULL;
    run_v(&r, NULL, argv);
    assert_failed(&r, status, needle);
    assert_int_equal(count_entries(f->dir), existing ? 1 : 0);
    if (existing) {
        assert_file_is(f->out, "old\n");
        remove(f->out);
    }
    run_free(&r);
}
#define BAD(state, status, needle, ...)                                      \
    do {                                                                     \
        bad_run_v((state), 0, (status), (needle), ARGS(__VA_ARGS__));        \
        bad_run_v((state), 1, (status), (needle), ARGS(__VA_ARGS__));        \
    } while (0)

/* The default material as the program builds it. */
static void default_model(tsb_model *m)
{
    tsb_material mat;
    assert_int_equal(tsb_preset_material(tsb_preset_find(TSB_DEFAULT_PRESET), &mat),
                     TSB_OK);
    assert_int_equal(tsb_model_init(m, &mat, TSB_PATH_VECTOR), TSB_OK);
}

static void assert_part_names(const exr_file_data *d, const char *const *names)
{
    int n = 0;
    while (names[n]) n++;
    assert_int_equal(d->part_count, n);
    for (int p = 0; p < n; ++p) assert_string_equal(d->parts[p].name, names[p]);
}

/* ------------------------------------------------------------------ */
/* Good runs.                                                          */
/* ------------------------------------------------------------------ */

static void test_lobes_defaults(void **state)
{
    fixture *f = *state;
    static const double psi[] = { 10, 45, 60, 75 };
    run_result r;
    exr_file_data d;
    tsb_model m;
    RUN(&r, "lobes", "-o", f->out);
    assert_ok(&r);
    assert_string_equal(r.out, "");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 1);
    exr_file_read(f->out, &d);
    assert_part_names(&d, ARGS("psi_10", "psi_45", "psi_60", "psi_75"));
    default_model(&m);
    for (int p = 0; p < 4; ++p) {
        const exr_part_data *q = &d.parts[p];
        assert_int_equal(q->width, 256);
        assert_int_equal(q->height, 256);
        assert_int_equal(q->compression, EXR_COMPRESSION_NONE);
        int r_ch = exr_channel(q, "R"), a_ch = exr_channel(q, "A");
        assert_int_equal(q->type[r_ch], EXR_PIXEL_FLOAT);
        /* A few pixels against the library's pixel function. */
        static const int xy[][2] = { { 0, 0 }, { 128, 128 }, { 200, 100 }, { 40, 250 } };
        for (size_t i = 0; i < 4; ++i) {
            double px[4];
            size_t at = (size_t)xy[i][1] * 256 + (size_t)xy[i][0];
            assert_int_equal(tsb_lobe_pixel(&m, psi[p], 256, xy[i][0], xy[i][1], px),
                             TSB_OK);
            assert_true(exr_value(q, r_ch, at) == (double)(float)px[0]);
            assert_true(exr_value(q, a_ch, at) == px[3]);
        }
        assert_true(exr_double_attr(&d, p, "tsbrdf:psi_deg") == psi[p]);
        assert_string_equal(exr_string_attr(&d, p, "tsbrdf:effects"),
                            "fresnel,masking,diffuse");
    }
    exr_file_free(&d);
}

static void test_lobes_options(void **state)
{
    fixture *f = *state;
    run_result r;
    exr_file_data d;
    RUN(&r, "lobes", "--psi", "47.5,0,89.99", "--size=17", "--half",
        "--compression", "piz", "--threads", "2", "--output", f->out,
        "--material", "paper-mgo", "--effects", "fresnel,masking");
    assert_ok(&r);
    run_free(&r);
    exr_file_read(f->out, &d);
    assert_part_names(&d, ARGS("psi_47.5", "psi_0", "psi_89.99"));
    assert_int_equal(d.parts[0].width, 17);
    assert_int_equal(d.parts[0].compression, EXR_COMPRESSION_PIZ);
    assert_int_equal(d.parts[0].type[0], EXR_PIXEL_HALF);
    assert_string_equal(exr_string_attr(&d, 1, "tsbrdf:effects"), "fresnel,masking");
    exr_file_free(&d);
}

static void test_slice_defaults_and_options(void **state)
{
    fixture *f = *state;
    run_result r;
    exr_file_data d;
    tsb_model m;
    RUN(&r, "slice", "-o", f->out);
    assert_ok(&r);
    run_free(&r);
    exr_file_read(f->out, &d);
    assert_part_names(&d, ARGS("phid_90"));
    assert_int_equal(d.parts[0].width, 256);
    assert_int_equal(d.parts[0].height, 256);
    assert_string_equal(exr_string_attr(&d, 0, "tsbrdf:spacing"), "linear");
    exr_file_free(&d);

    RUN(&r, "slice", "-o", f->out, "--phi-d", "0,180,30", "--size", "90x45",
        "--square-theta-h", "--compression=zip");
    assert_ok(&r);
    run_free(&r);
    exr_file_read(f->out, &d);
    assert_part_names(&d, ARGS("phid_0", "phid_180", "phid_30"));
    assert_int_equal(d.parts[2].width, 90);
    assert_int_equal(d.parts[2].height, 45);
    assert_string_equal(exr_string_attr(&d, 2, "tsbrdf:spacing"), "square");
    default_model(&m);
    const exr_part_data *q = &d.parts[2];
    int g = exr_channel(q, "G");
    for (int y = 0; y < 45; y += 11)
        for (int x = 0; x < 90; x += 13) {
            double px[4];
            assert_int_equal(tsb_slice_pixel(&m, 30.0, 90, 45, 1, x, y, px), TSB_OK);
            assert_true(exr_value(q, g, (size_t)y * 90 + (size_t)x) == (double)(float)px[1]);
        }
    exr_file_free(&d);
    /* The last --size wins, H included. */
    RUN(&r, "slice", "-o", f->out, "--size", "20x10", "--size", "12");
    assert_ok(&r);
    run_free(&r);
    exr_file_read(f->out, &d);
    assert_int_equal(d.parts[0].width, 12);
    assert_int_equal(d.parts[0].height, 12);
    exr_file_free(&d);
    assert_int_equal(count_entries(f->dir), 1);
}

/* The same bytes whatever the number of threads. */
static void test_threads_same_bytes(void **state)
{
    fixture *f = *state;
    static const char *const comps[] = { "none", "zip", "piz" };
    char other[700];
    run_result r;
    snprintf(other, sizeof other, "%s/other.exr", f->dir);
    for (int c = 0; c < 3; ++c) {
        RUN(&r, "lobes", "-o", f->out, "--psi", "0,15,30,45,60,75,89", "--size", "64",
            "--compression", comps[c], "--threads", "1");
        assert_ok(&r);
        run_free(&r);
        RUN(&r, "lobes", "-o", other, "--psi", "0,15,30,45,60,75,89", "--size", "64",
            "--compression", comps[c], "--threads", "3");
        assert_ok(&r);
        run_free(&r);
        size_t a, b;
        char *x = read_whole(f->out, &a), *y = read_whole(other, &b);
        assert_int_equal(a, b);
        assert_memory_equal(x, y, a);
        free(x);
        free(y);
    }
}

/* ------------------------------------------------------------------ */
/* Bad input.                                                          */
/* ------------------------------------------------------------------ */

static void test_bad_psi(void **state)
{
    BAD(state, 2, "tsbrdf: lobes: --psi: '' has an empty item", "lobes", "--psi", "");
    BAD(state, 2, "--psi: '10,,45' has an empty item", "lobes", "--psi", "10,,45");
    BAD(state, 2, "--psi: '10,' has an empty item", "lobes", "--psi", "10,");
    BAD(state, 2, "--psi: 'ten' is not a number", "lobes", "--psi", "10,ten");
    BAD(state, 2, "--psi: '45 ' is not a number", "lobes", "--psi", "45 ");
    BAD(state, 2, "--psi: 'nan' is not a finite number", "lobes", "--psi", "nan");
    BAD(state, 2, "--psi: 'inf' is not a finite number", "lobes", "--psi", "10,inf");
    BAD(state, 2, "--psi: 90 is out of range: each psi must be in [0, 90) degrees",
        "lobes", "--psi", "10,90");
    BAD(state, 2, "--psi: -1 is out of range", "lobes", "--psi", "-1");
    BAD(state, 2, "--psi: 45 is given twice", "lobes", "--psi", "10,45,60,45");
    BAD(state, 2, "--psi: 0 and -0 are the same angle", "lobes", "--psi", "0,-0");
    BAD(state, 2, "would both be part 'psi_45'", "lobes", "--psi", "45,45.0000001");
    BAD(state, 2, "--psi needs a value", "lobes", "--psi");
}

static void test_bad_phi_d(void **state)
{
    BAD(state, 2, "tsbrdf: slice: --phi-d: 180.5 is out of range: each phi_d must be "
                  "in [0, 180] degrees", "slice", "--phi-d", "180.5");
    BAD(state, 2, "--phi-d: '' has an empty item", "slice", "--phi-d", "");
    BAD(state, 2, "--phi-d: 90 is given twice", "slice", "--phi-d", "90,90");
    /* --psi is not an option of slice, nor --phi-d of lobes. */
    BAD(state, 2, "unknown option '--psi'", "slice", "--psi", "45");
    BAD(state, 2, "unknown option '--phi-d'", "lobes", "--phi-d", "45");
    BAD(state, 2, "unknown option '--square-theta-h'", "lobes", "--square-theta-h");
}

static void test_bad_size(void **state)
{
    BAD(state, 2, "--size: 0 is out of range (must be 1 to 16384)", "lobes", "--size", "0");
    BAD(state, 2, "--size: 16385 is out of range", "lobes", "--size", "16385");
    BAD(state, 2, "--size: 99999999999999999999 is out of range", "lobes", "--size",
        "99999999999999999999");
    BAD(state, 2, "--size: '-5x' is not an integer", "lobes", "--size", "-5x");
    BAD(state, 2, "--size: 'big' is not an integer", "lobes", "--size", "big");
    BAD(state, 2, "--size: '64x64' is not an integer", "lobes", "--size", "64x64");
    BAD(state, 2, "--size: 00 is out of range", "slice", "--size", "00x5");
    /* hex is for reals only: 0x5 is neither 5 nor 0 by 5 */
    BAD(state, 2, "--size: '0x5' is not W or WxH (integers are decimal", "slice",
        "--size", "0x5");
    BAD(state, 2, "--size: 20000 is out of range", "slice", "--size", "5x20000");
    BAD(state, 2, "--size: '256x' is not W or WxH", "slice", "--size", "256x");
    BAD(state, 2, "--size: 'x256' is not W or WxH", "slice", "--size", "x256");
    BAD(state, 2, "--size: '2x3x4' is not W or WxH", "slice", "--size", "2x3x4");
    BAD(state, 2, "--size: '2.5' is not an integer", "slice", "--size", "2.5x4");
}

static void test_bad_other_options(void **state)
{
    BAD(state, 2, "--compression: 'lzw' is not one of none, rle, zips, zip, piz", "lobes",
        "--compression", "lzw");
    BAD(state, 2, "--compression: 'ZIP' is not one of", "slice", "--compression", "ZIP");
    BAD(state, 2, "--threads: 0 is out of range (must be 1 to 1024)", "lobes", "--threads",
        "0");
    BAD(state, 2, "--threads: 1025 is out of range", "slice", "--threads", "1025");
    BAD(state, 2, "--half takes no value", "lobes", "--half=1");
    BAD(state, 2, "--c: -1 is out of range", "lobes", "--c", "-1");
    BAD(state, 2, "unexpected argument 'extra'", "lobes", "extra");
    BAD(state, 2, "unknown option '--bogus'", "slice", "--bogus");
}

static void test_no_output(void **state)
{
    fixture *f = *state;
    run_result r;
    RUN(&r, "lobes", "--psi", "45");
    assert_failed(&r, 2, "tsbrdf: lobes: no output file (give -o FILE.exr)");
    run_free(&r);
    RUN(&r, "slice", "-o", "");
    assert_failed(&r, 2, "tsbrdf: slice: -o: the file name is empty");
    run_free(&r);
    RUN(&r, "slice", "-o");
    assert_failed(&r, 2, "-o needs a value");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 0);
}

static void test_unwritable(void **state)
{
    fixture *f = *state;
    char file[700], below[800];
    run_result r;
    RUN(&r, "lobes", "-o", "/nonexistent-dir/x.exr");
    assert_failed(&r, 1, "tsbrdf: lobes: /nonexistent-dir/x.exr: ");
    assert_contains(r.err, "No such file or directory");
    run_free(&r);
    snprintf(file, sizeof file, "%s/file", f->dir);
    snprintf(below, sizeof below, "%s/x.exr", file);
    write_file(file, "keep\n", 5);
    RUN(&r, "slice", "-o", below);
    assert_failed(&r, 1, "x.exr");
    assert_int_equal(count_entries(f->dir), 1);
    assert_file_is(file, "keep\n");
    run_free(&r);
    /* A directory as the target: refused, and left as it was. */
    assert_int_equal(mkdir(f->out, 0755), 0);
    RUN(&r, "lobes", "-o", f->out);
    assert_failed(&r, 1, "tsbrdf: lobes: ");
    assert_int_equal(count_entries(f->dir), 2);
    assert_int_equal(count_entries(f->out), 0);
    run_free(&r);
}

/* A signal during a long run: status 1, "interrupted", and the directory
 * as it was (with or without an old file). If the run had already
 * finished, the complete file stands. */
static void interrupt_run(void **state, int sig, int existing)
{
    fixture *f = *state;
    struct timespec pause = { 0, 150 * 1000 * 1000 };
    run_result r;
    if (existing) write_file(f->out, "old\n", 4);
    child c = spawn(ARGS("lobes", "-o", f->out, "--size", "2048", "--psi",
                         "0,5,10,15,20,25,30,35,40,45,50,55,60,65,70,75,80,85",
                         "--compression", "piz"),
                    NULL);
    nanosleep(&pause, NULL);
    kill(c.pid, sig);
    collect(&c, NULL, &r);
    if (r.status == 0) {
        assert_int_equal(count_entries(f->dir), 1);
        exr_file_data d;
        exr_file_read(f->out, &d);
        assert_int_equal(d.part_count, 18);
        exr_file_free(&d);
    } else {
        if (r.status != 128 + sig) assert_failed(&r, 1, "tsbrdf: lobes: interrupted");
        assert_int_equal(count_entries(f->dir), existing ? 1 : 0);
        if (existing) assert_file_is(f->out, "old\n");
    }
    run_free(&r);
}

static void test_sigint_keeps_old_file(void **state)
{
    interrupt_run(state, SIGINT, 1);
}

static void test_sigterm_new_file(void **state)
{
    interrupt_run(state, SIGTERM, 0);
}

/* Runs tool (a full path) with args; its exit status, and its standard
 * output in out (NUL-terminated, to be freed). */
static int run_tool(const char *tool, const char *const *args, char **out)
{
    char *argv[16];
    int fd[2], n = 0, status;
    argv[n++] = (char *)tool;
    for (int i = 0; args[i] && n < 15; i++) argv[n++] = (char *)args[i];
    argv[n] = NULL;
    assert_int_equal(pipe(fd), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int null = open("/dev/null", O_WRONLY);
        dup2(fd[1], 1);
        if (null >= 0) dup2(null, 2);
        close(fd[0]);
        close(fd[1]);
        execv(tool, argv);
        _exit(127);
    }
    close(fd[1]);
    size_t len = 0;
    *out = malloc(1);
    assert_non_null(*out);
    for (;;) {
        char buf[4096];
        ssize_t k = read(fd[0], buf, sizeof buf);
        if (k < 0 && errno == EINTR) continue;
        if (k <= 0) break;
        append(out, &len, buf, (size_t)k);
    }
    (*out)[len] = '\0';
    close(fd[0]);
    assert_int_equal(waitpid(pid, &status, 0), pid);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/* OpenEXR's own C++ tools (package openexr) accept the files: exrheader
 * reads every header, exrmultipart -separate every pixel. Skipped where
 * the tools are not installed. */
static void test_cpp_readers_accept(void **state)
{
    fixture *f = *state;
    static const char *const header = "/usr/bin/exrheader", *const multi = "/usr/bin/exrmultipart";
    char prefix[700], *out;
    run_result r;
    if (access(header, X_OK) != 0 || access(multi, X_OK) != 0) {
        print_message("exrheader or exrmultipart not installed: skipped\n");
        return;
    }
    snprintf(prefix, sizeof prefix, "%s/part", f->dir);
    static const char *const runs[][8] = {
        { "lobes", "--compression", "zip", NULL },
        { "lobes", "--half", "--compression", "piz", "--psi", "47.5", NULL },
        { "slice", "--phi-d", "0,90,180", "--size", "64x32", "--compression", "rle" },
    };
    for (size_t i = 0; i < 3; ++i) {
        const char *argv[12];
        int n = 0;
        for (int k = 0; k < 8 && runs[i][k]; ++k) argv[n++] = runs[i][k];
        argv[n++] = "-o";
        argv[n++] = f->out;
        argv[n] = NULL;
        run_v(&r, NULL, argv);
        assert_ok(&r);
        run_free(&r);
        assert_int_equal(run_tool(header, ARGS(f->out), &out), 0);
        assert_contains(out, i == 2 ? "phid_180" : i == 1 ? "psi_47.5" : "psi_75");
        assert_contains(out, "tsbrdf:s_per_sr");
        free(out);
        assert_int_equal(run_tool(multi, ARGS("-separate", "-i", f->out, "-o", prefix), &out), 0);
        free(out);
        remove_tree(f->dir);
        assert_int_equal(mkdir(f->dir, 0700), 0);
    }
}

/* The layout as formats/exr-lobes.md states it: one part is a single-part
 * file (no multi-part flag, no chunkCount: OpenEXR writes none there and
 * readers derive it), two or more a multi-part file whose every part
 * carries chunkCount. Checked on the bytes of the header. */
static void test_single_and_multi_part(void **state)
{
    fixture *f = *state;
    static const char *const runs[][6] = {
        { "lobes", "--psi", "30", NULL }, { "slice", "--phi-d", "90", NULL },
        { "lobes", "--psi", "30,40", NULL }, { "slice", "--phi-d", "0,180", NULL } };
    for (size_t i = 0; i < 4; ++i) {
        const char *argv[12];
        int n = 0;
        for (int k = 0; k < 6 && runs[i][k]; ++k) argv[n++] = runs[i][k];
        argv[n++] = "--size";
        argv[n++] = "8";
        argv[n++] = "-o";
        argv[n++] = f->out;
        argv[n] = NULL;
        run_result r;
        run_v(&r, NULL, argv);
        assert_ok(&r);
        run_free(&r);
        size_t len;
        char *data = read_whole(f->out, &len);
        assert_true(len > 8);
        unsigned version = (unsigned char)data[4] | (unsigned char)data[5] << 8 |
                           (unsigned char)data[6] << 16 | (unsigned)(unsigned char)data[7] << 24;
        int multi = (version & 0x1000u) != 0, counts = 0;
        for (size_t b = 0; b + 11 <= len; ++b)
            counts += memcmp(data + b, "chunkCount", 11) == 0;
        free(data);
        assert_int_equal(version & 0xffu, 2);
        if (i < 2) {
            assert_false(multi);
            assert_int_equal(counts, 0);
        } else {
            assert_true(multi);
            assert_int_equal(counts, 2);
        }
    }
}

/* Through the program: the A mask of the slices at phi_d = 0 and 180 is
 * what formats/exr-lobes.md says a reader recomputes from the angles
 * (s = theta_h + theta_d in binary64: A = 1 iff s < 90 at 0, s <= 90 at
 * 180), on a 90 x 90 grid whose centres land on the edge s = 90. */
static void test_slice_edge_mask(void **state)
{
    fixture *f = *state;
    run_result r;
    exr_file_data d;
    RUN(&r, "slice", "--phi-d", "0,180", "--size", "90", "-o", f->out);
    assert_ok(&r);
    run_free(&r);
    exr_file_read(f->out, &d);
    assert_int_equal(d.part_count, 2);
    int on_edge = 0;
    for (int p = 0; p < 2; ++p) {
        const exr_part_data *q = &d.parts[p];
        int a = exr_channel(q, "A");
        assert_true(a >= 0);
        for (int y = 0; y < 90; ++y)
            for (int x = 0; x < 90; ++x) {
                double th = (x + 0.5) / 90 * 90.0, td = (y + 0.5) / 90 * 90.0;
                double sum = th + td;
                int want = p == 0 ? sum < 90.0 : sum <= 90.0;
                on_edge += sum == 90.0;
                assert_true(exr_value(q, a, (size_t)y * 90 + (size_t)x) == (want ? 1.0 : 0.0));
            }
    }
    assert_true(on_edge > 10);
    exr_file_free(&d);
}

static void test_help(void **state)
{
    static const char *const lobes[] = { "-o", "--psi", "--size", "--half", "--compression",
                                         "--threads", "10,45,60,75", "psi_47.5",
                                         "--material", "Exit status", NULL };
    static const char *const slice[] = { "-o", "--phi-d", "--size", "W[xH]",
                                         "--square-theta-h", "--half", "--compression",
                                         "--threads", "phid_90", "theta_h", NULL };
    run_result r;
    (void)state;
    RUN(&r, "lobes", "--help");
    assert_ok(&r);
    for (int i = 0; lobes[i]; ++i) assert_contains(r.out, lobes[i]);
    run_free(&r);
    RUN(&r, "help", "slice");
    assert_ok(&r);
    for (int i = 0; slice[i]; ++i) assert_contains(r.out, slice[i]);
    run_free(&r);
    RUN(&r, "--help");
    assert_ok(&r);
    assert_contains(r.out, "lobes");
    assert_contains(r.out, "slice");
    run_free(&r);
}

#define T(name) cmocka_unit_test_setup_teardown(name, setup, teardown)

int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_lobes_defaults),
        T(test_lobes_options),
        T(test_slice_defaults_and_options),
        T(test_threads_same_bytes),
        T(test_bad_psi),
        T(test_bad_phi_d),
        T(test_bad_size),
        T(test_bad_other_options),
        T(test_no_output),
        T(test_unwritable),
        T(test_sigint_keeps_old_file),
        T(test_sigterm_new_file),
        T(test_cpp_readers_accept),
        T(test_single_and_multi_part),
        T(test_slice_edge_mask),
        T(test_help),
    };
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
