/* test_cli.c - the tsbrdf program from the outside: it is run (fork and
 * execv, no shell) with each class of bad input, and every failure is
 * checked for its exit status, for a diagnostic that starts "tsbrdf: " and
 * says what is wrong, and for leaving nothing behind in the output's
 * directory. The good paths check known values, the stdin reader, the
 * help, and a bake -> lookup round trip.
 *
 * The tests run as root in CI, so permissions cannot make a write fail:
 * failing outputs are paths below a regular file, in a missing directory,
 * or a target that is a directory. */
#include "tsb_test.h"

#include <tsbrdf.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli_run.h"
#include "tsb_files.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ------------------------------------------------------------------ */
/* Fixtures: a fresh directory per test; one baked table per group.    */
/* ------------------------------------------------------------------ */

typedef tsb_dir_fixture fixture;

static int setup(void **state)
{
    return tsb_dir_fixture_setup(state, "test-cli", "out.binary");
}

static int teardown(void **state)
{
    return tsb_dir_fixture_teardown(state);
}

/* The table every lookup test reads: the default material, baked once. */
static char group_dir[512], table_path[600];

static int group_setup(void **state)
{
    run_result r;
    (void)state;
    make_temp_dir(group_dir, sizeof group_dir, "test-cli");
    snprintf(table_path, sizeof table_path, "%s/table.binary", group_dir);
    RUN(&r, "bake", "-o", table_path);
    if (r.status != 0) {
        fprintf(stderr, "bake for the lookup tests failed:\n%s", r.err);
        run_free(&r);
        return -1;
    }
    run_free(&r);
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    remove_tree(group_dir);
    return 0;
}

/* A bake that must fail with status and message and leave the fixture's
 * directory empty. args follow "bake -o DIR/out.binary". */
static void bad_bake_v(void **state, int status, const char *needle,
                       const char *const *args)
{
    fixture *f = *state;
    const char *argv[32] = {"bake", "-o", f->out};
    int n = 3, i;
    run_result r;

    for (i = 0; args[i] && n < 31; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    run_v(&r, NULL, argv);
    assert_failed(&r, status, needle);
    assert_int_equal(count_entries(f->dir), 0);
    run_free(&r);
}
#define BAD_BAKE(state, status, needle, ...)                                 \
    bad_bake_v((state), (status), (needle), ARGS(__VA_ARGS__))

/* Parses the one line "R G B" of an eval or lookup. */
static void parse_rgb(const char *text, double rgb[3])
{
    char tail;
    assert_int_equal(sscanf(text, "%lf %lf %lf%c", &rgb[0], &rgb[1],
                            &rgb[2], &tail),
                     4);
    assert_int_equal(tail, '\n');
}

/* ------------------------------------------------------------------ */
/* Commands, help, version.                                            */
/* ------------------------------------------------------------------ */

static void test_version(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "--version");
    assert_ok(&r);
    assert_string_equal(r.out, "tsbrdf " TSB_VERSION_STRING "\n");
    assert_string_equal(r.out, "tsbrdf 0.2.0\n");
    run_free(&r);
}

static void test_global_help(void **state)
{
    static const char *const names[] = {"eval", "bake", "lookup",
                                        "materials", "bench", "Exit status"};
    const char *forms[] = {"--help", "-h", "help"};
    size_t i, j;
    run_result r;
    (void)state;
    for (j = 0; j < 3; j++) {
        RUN(&r, forms[j]);
        assert_ok(&r);
        for (i = 0; i < sizeof names / sizeof names[0]; i++)
            assert_contains(r.out, names[i]);
        run_free(&r);
    }
}

/* Each command's help, by its three spellings, names every option. */
static void check_command_help(const char *cmd, const char *const *options)
{
    run_result a, b, c;
    int i;

    RUN(&a, cmd, "--help");
    RUN(&b, "help", cmd);
    RUN(&c, cmd, "-h");
    assert_ok(&a);
    assert_ok(&b);
    assert_ok(&c);
    assert_string_equal(a.out, b.out);
    assert_string_equal(a.out, c.out);
    assert_contains(a.out, "usage: tsbrdf ");
    assert_contains(a.out, cmd);
    assert_contains(a.out, "Exit status");
    assert_contains(a.out, "--help");
    for (i = 0; options[i]; i++)
        assert_contains(a.out, options[i]);
    run_free(&a);
    run_free(&b);
    run_free(&c);
}

#define MATERIAL_OPTIONS                                                     \
    "--material", "--c ", "--n ", "--k ", "--diffuse", "--g ",               \
        "--specular", "--ks", "--effects", "fresnel", "masking", "1/sr"

static void test_command_help(void **state)
{
    (void)state;
    check_command_help("eval", ARGS("--ratio", "--path", "vector", "paper",
                                    "PSI THETA PHI", "standard input",
                                    "'#'", MATERIAL_OPTIONS));
    check_command_help("bake", ARGS("-o", "--output", "--sample", "centre",
                                    "edge", "--supersample", "--threads",
                                    "SIGINT", "SIGTERM", "default",
                                    MATERIAL_OPTIONS));
    check_command_help("lookup", ARGS("FILE", "PSI THETA PHI",
                                      "standard input"));
    check_command_help("materials", ARGS("c", "wavelength"));
    check_command_help("bench", ARGS("--threads-list", "--supersample-list",
                                     "--repeat", "TMPDIR", "default 3"));
}

static void test_command_help_no_material(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "lookup", "--help");
    assert_ok(&r);
    assert_true(strstr(r.out, "--material") == NULL);
    run_free(&r);
}

static void test_unknown_command(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "frobnicate");
    assert_failed(&r, 2, "tsbrdf: unknown command 'frobnicate'");
    assert_contains(r.err, "try 'tsbrdf --help'");
    run_free(&r);
    RUN(&r, "help", "frobnicate");
    assert_failed(&r, 2, "unknown command 'frobnicate'");
    run_free(&r);
    RUN(&r, "--frobnicate");
    assert_failed(&r, 2, "unknown option '--frobnicate'");
    assert_contains(r.err, "try 'tsbrdf --help'");
    run_free(&r);
    RUN(&r, "--version", "extra");
    assert_failed(&r, 2, "--version");
    run_free(&r);
}

static void test_no_command(void **state)
{
    run_result r;
    child c;
    (void)state;
    c = spawn((const char *const[]){NULL}, NULL);
    collect(&c, NULL, &r);
    assert_failed(&r, 2, "no command");
    run_free(&r);
}

static void test_unknown_option(void **state)
{
    run_result r;
    BAD_BAKE(state, 2, "tsbrdf: bake: unknown option '--frob'", "--frob");
    BAD_BAKE(state, 2, "unknown option '--frob'", "--frob=1");
    BAD_BAKE(state, 2, "unknown option '-x'", "-x");
    /* An option of another command is unknown here. */
    BAD_BAKE(state, 2, "unknown option '--ratio'", "--ratio");
    RUN(&r, "eval", "--frob", "1", "2", "3");
    assert_failed(&r, 2, "tsbrdf: eval: unknown option '--frob'");
    assert_contains(r.err, "try 'tsbrdf eval --help'");
    run_free(&r);
    RUN(&r, "lookup", "--c", "1", "x.binary");
    assert_failed(&r, 2, "unknown option '--c'");
    run_free(&r);
    RUN(&r, "materials", "--material", "gold");
    assert_failed(&r, 2, "unknown option '--material'");
    run_free(&r);
    RUN(&r, "materials", "extra");
    assert_failed(&r, 2, "unexpected argument 'extra'");
    run_free(&r);
    /* A flag takes no value. */
    RUN(&r, "eval", "--ratio=1", "45", "45", "0");
    assert_failed(&r, 2, "--ratio takes no value");
    run_free(&r);
}

static void test_missing_value(void **state)
{
    fixture *f = *state;
    run_result r;
    BAD_BAKE(state, 2, "tsbrdf: bake: --c needs a value", "--c");
    BAD_BAKE(state, 2, "--threads needs a value", "--threads");
    RUN(&r, "bake", "--c", "0.1", "-o");
    assert_failed(&r, 2, "-o needs a value");
    run_free(&r);
    RUN(&r, "bake", "--c", "0.1");
    assert_failed(&r, 2, "no output file");
    run_free(&r);
    RUN(&r, "eval", "45", "45", "0", "--material");
    assert_failed(&r, 2, "--material needs a value");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 0);
}

static void test_not_a_number(void **state)
{
    BAD_BAKE(state, 2, "tsbrdf: bake: --c: 'abc' is not a number", "--c",
             "abc");
    BAD_BAKE(state, 2, "--c: '' is not a number", "--c=");
    BAD_BAKE(state, 2, "--c: '0.1x' is not a number", "--c", "0.1x");
    BAD_BAKE(state, 2, "--c: ' 0.1' is not a number", "--c", " 0.1");
    BAD_BAKE(state, 2, "--diffuse: 'x' is not a number", "--diffuse",
             "0.1,x,0.2");
    BAD_BAKE(state, 2, "--threads: '2.5' is not an integer", "--threads",
             "2.5");
    BAD_BAKE(state, 2, "--supersample: 'two' is not an integer",
             "--supersample", "two");
}

static void test_not_finite(void **state)
{
    BAD_BAKE(state, 2, "--c: 'nan' is not a finite number", "--c", "nan");
    BAD_BAKE(state, 2, "--c: 'inf' is not a finite number", "--c", "inf");
    BAD_BAKE(state, 2, "--c: '-inf' is not a finite number", "--c", "-inf");
    BAD_BAKE(state, 2, "--c: '1e999' is not a finite number", "--c",
             "1e999");
    BAD_BAKE(state, 2, "--n: 'NaN' is not a finite number", "--n",
             "1,NaN,1");
    BAD_BAKE(state, 2, "--g: 'infinity' is not a finite number", "--g",
             "infinity");
}

static void test_out_of_range(void **state)
{
    BAD_BAKE(state, 2, "tsbrdf: bake: --c: -1 is out of range (must be >= 0)",
             "--c", "-1");
    BAD_BAKE(state, 2, "--n: 0 is out of range (must be > 0)", "--n", "0");
    BAD_BAKE(state, 2, "--n: -1 is out of range (must be > 0)", "--n",
             "1,-1,1");
    BAD_BAKE(state, 2, "--k: -0.5 is out of range (must be >= 0)", "--k",
             "-0.5");
    BAD_BAKE(state, 2, "--diffuse: -1 is out of range", "--diffuse", "-1");
    BAD_BAKE(state, 2, "--specular: -1 is out of range", "--specular", "-1");
    BAD_BAKE(state, 2, "--supersample: 0 is out of range (must be 1 to 16)",
             "--supersample", "0");
    BAD_BAKE(state, 2, "--supersample: 17 is out of range (must be 1 to 16)",
             "--supersample", "17");
    BAD_BAKE(state, 2,
             "--supersample: 99999999999999999999 is out of range",
             "--supersample", "99999999999999999999");
    BAD_BAKE(state, 2, "--threads: 0 is out of range (must be 1 to 1024)",
             "--threads", "0");
    BAD_BAKE(state, 2, "--threads: 1025 is out of range", "--threads",
             "1025");
    BAD_BAKE(state, 2, "--threads: -2 is out of range", "--threads", "-2");
    /* Past the library's limits (tsb_material_check): named by it. */
    BAD_BAKE(state, 2, "invalid material: c", "--c", "1e5");
    BAD_BAKE(state, 2, "invalid material: n", "--n", "1e7");
}

static void test_conflicting_options(void **state)
{
    BAD_BAKE(state, 2, "--g and --specular cannot be used together", "--g",
             "1", "--specular", "1");
    BAD_BAKE(state, 2, "--specular and --ks cannot be used together",
             "--specular", "1", "--ks", "0.5");
    BAD_BAKE(state, 2, "--ks and --g cannot be used together", "--ks", "0.5",
             "--g=1");
    BAD_BAKE(state, 2, "--material given twice", "--material", "paper-al",
             "--material", "gold");
}

static void test_bad_lists(void **state)
{
    BAD_BAKE(state, 2, "--n: '1,2' has 2 values", "--n", "1,2");
    BAD_BAKE(state, 2, "--n: '1,2,3,4' has more than 3 values", "--n",
             "1,2,3,4");
    BAD_BAKE(state, 2, "--k: '1,,2' has an empty item", "--k", "1,,2");
    BAD_BAKE(state, 2, "--diffuse: ',' has an empty item", "--diffuse", ",");
    BAD_BAKE(state, 2, "--g: '1,2,' has an empty item", "--g", "1,2,");
}

static void test_bad_names(void **state)
{
    run_result r;
    BAD_BAKE(state, 2, "--material: unknown material 'nosuch'", "--material",
             "nosuch");
    RUN(&r, "eval", "--material", "nosuch", "45", "45", "0");
    assert_failed(&r, 2, "unknown material 'nosuch'");
    assert_contains(r.err, "paper-al");
    assert_contains(r.err, "gold");
    run_free(&r);
    BAD_BAKE(state, 2, "--effects: 'shadow' is not a list", "--effects",
             "shadow");
    BAD_BAKE(state, 2, "--effects: 'fresnel,fresnel' is not a list",
             "--effects", "fresnel,fresnel");
    BAD_BAKE(state, 2, "--effects: '' is not a list", "--effects=");
    BAD_BAKE(state, 2, "--sample: 'middle' is not one of centre, edge",
             "--sample", "middle");
    RUN(&r, "eval", "--path", "fast", "45", "45", "0");
    assert_failed(&r, 2, "--path: 'fast' is not one of vector, paper");
    run_free(&r);
}

static void test_bad_bench_options(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "bench", "--repeat", "0");
    assert_failed(&r, 2, "tsbrdf: bench: --repeat: 0 is out of range");
    run_free(&r);
    RUN(&r, "bench", "--threads-list", "0");
    assert_failed(&r, 2, "--threads-list: 0 is out of range");
    run_free(&r);
    RUN(&r, "bench", "--threads-list", "1,,2");
    assert_failed(&r, 2, "--threads-list: '1,,2' has an empty item");
    run_free(&r);
    RUN(&r, "bench", "--supersample-list", "17");
    assert_failed(&r, 2, "--supersample-list: 17 is out of range");
    run_free(&r);
    RUN(&r, "bench", "--frobnicate");
    assert_failed(&r, 2, "unknown option '--frobnicate'");
    run_free(&r);
    RUN(&r, "bench", "--c", "-1");
    assert_failed(&r, 2, "--c: -1 is out of range");
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* eval.                                                               */
/* ------------------------------------------------------------------ */

static void test_eval_ratio_specular_is_one(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "eval", "--material", "paper-fig8", "--ratio", "45", "45", "0");
    assert_ok(&r);
    assert_string_equal(r.out, "1 1 1\n");
    run_free(&r);
}

static void test_eval_below_horizon(void **state)
{
    static const char *const cases[][3] = {
        {"45", "100", "0"}, {"90", "30", "0"}, {"100", "30", "0"},
        {"45", "-95", "0"}, {"-120", "20", "10"}, {"45", "180", "0"}};
    size_t i;
    run_result r;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        RUN(&r, "eval", cases[i][0], cases[i][1], cases[i][2]);
        assert_ok(&r);
        assert_string_equal(r.out, "0 0 0\n");
        run_free(&r);
    }
}

static void test_eval_format(void **state)
{
    run_result r;
    double rgb[3];
    int i;
    (void)state;
    /* Negative angles are arguments, not options. */
    RUN(&r, "eval", "-30", "-20", "-170");
    assert_ok(&r);
    parse_rgb(r.out, rgb);
    for (i = 0; i < 3; i++)
        assert_true(rgb[i] > 0 && isfinite(rgb[i]));
    run_free(&r);
    RUN(&r, "eval", "--", "-30", "-20", "-170");
    assert_ok(&r);
    run_free(&r);
}

static void test_eval_angle_count(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "eval", "45");
    assert_failed(&r, 2, "give three angles PSI THETA PHI");
    run_free(&r);
    RUN(&r, "eval", "45", "45");
    assert_failed(&r, 2, "(got 2)");
    run_free(&r);
    RUN(&r, "eval", "45", "45", "0", "0");
    assert_failed(&r, 2, "unexpected argument '0'");
    run_free(&r);
    RUN(&r, "eval", "abc", "45", "0");
    assert_failed(&r, 2, "tsbrdf: eval: PSI: 'abc' is not a number");
    run_free(&r);
    RUN(&r, "eval", "45", "nan", "0");
    assert_failed(&r, 2, "THETA: 'nan' is not a finite number");
    run_free(&r);
    RUN(&r, "eval", "45", "0", "1e999");
    assert_failed(&r, 2, "PHI: '1e999' is not a finite number");
    run_free(&r);
}

static const char *const triples[][3] = {
    {"45", "45", "0"},   {"30", "60", "90"},  {"75", "80", "180"},
    {"10", "0", "0"},    {"60", "90", "0"},   {"45", "100", "0"},
    {"-30", "20", "-45"}, {"80", "85", "5"}, {"405", "45", "360"}};
#define NTRIPLES (sizeof triples / sizeof triples[0])

/* eval PSI THETA PHI with extra options; returns its stdout (malloc). */
static char *eval_args(const char *o1, const char *o2, const char *const t[3])
{
    run_result r;
    if (o1 && o2)
        RUN(&r, "eval", o1, o2, t[0], t[1], t[2]);
    else
        RUN(&r, "eval", t[0], t[1], t[2]);
    assert_ok(&r);
    free(r.err);
    return r.out;
}

/* CMD [FILE] with the triples on stdin prints what one run per triple on
 * the command line prints, in order. The input has blanks of every kind
 * around and between the numbers, CRLF, comments and blank lines, and no
 * newline at its end. */
static void check_stdin_matches_args(const char *cmd, const char *file)
{
    char input[2048] = "# psi theta phi\n\n";
    char *expect = NULL;
    size_t elen = 0, i;
    run_result r;

    append(&expect, &elen, "", 0);
    for (i = 0; i < NTRIPLES; i++) {
        const char *const *t = triples[i];
        if (file)
            RUN(&r, cmd, file, t[0], t[1], t[2]);
        else
            RUN(&r, cmd, t[0], t[1], t[2]);
        assert_ok(&r);
        append(&expect, &elen, r.out, r.out_len);
        run_free(&r);
        snprintf(input + strlen(input), sizeof input - strlen(input),
                 i % 3 == 0 ? "%s %s %s\n"
                 : i % 3 == 1 ? "  \t%s\t%s   %s  \r\n   \n"
                              : "%s %s %s\n  # comment\n",
                 t[0], t[1], t[2]);
    }
    input[strlen(input) - 1] = '\0';
    if (file)
        RUN_IN(&r, input, cmd, file);
    else
        RUN_IN(&r, input, cmd);
    assert_ok(&r);
    assert_string_equal(r.out, expect);
    run_free(&r);
    free(expect);
}

static void test_eval_stdin_matches_args(void **state)
{
    (void)state;
    check_stdin_matches_args("eval", NULL);
}

static void test_eval_stdin_malformed(void **state)
{
    static const struct {
        const char *bad, *message;
    } cases[] = {
        {"1 2", "standard input line 3: expected 3 numbers (PSI THETA PHI), "
                "found 2"},
        {"1 2 3 4", "standard input line 3: expected 3 numbers"},
        {"7", "standard input line 3: expected 3 numbers"},
        {"45 abc 0", "standard input line 3: 'abc' is not a number"},
        {"45,45,0", "standard input line 3: expected 3 numbers"},
        {"nan 0 0", "standard input line 3: 'nan' is not a finite number"},
        {"0 inf 0", "standard input line 3: 'inf' is not a finite number"},
        {"0 0 1e999", "standard input line 3: '1e999' is not a finite number"},
    };
    char *first = eval_args(NULL, NULL, triples[0]);
    char *second = eval_args(NULL, NULL, triples[1]);
    char expect[256];
    size_t i;
    (void)state;

    snprintf(expect, sizeof expect, "%s%s", first, second);
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char input[256];
        run_result r;
        snprintf(input, sizeof input, "45 45 0\n30 60 90\n%s\n10 0 0\n",
                 cases[i].bad);
        RUN_IN(&r, input, "eval");
        assert_int_equal(r.status, 1);
        /* The lines before the bad one are printed, nothing after it. */
        assert_string_equal(r.out, expect);
        assert_diagnostics(r.err);
        assert_contains(r.err, "tsbrdf: eval: ");
        assert_contains(r.err, cases[i].message);
        run_free(&r);
    }
    free(first);
    free(second);
}

static void test_eval_option_forms(void **state)
{
    const char *t[3] = {"30", "40", "10"};
    char *a = eval_args("--c", "0.1", t);
    char *b = eval_args("--c=0.1", "--c=0.1", t);
    char *base = eval_args(NULL, NULL, t);
    run_result r;
    (void)state;

    assert_string_equal(a, b);
    assert_string_not_equal(a, base);
    /* Last wins. */
    RUN(&r, "eval", "--c", "7", "30", "40", "10", "--c", "0.1");
    assert_ok(&r);
    assert_string_equal(r.out, a);
    run_free(&r);
    /* Hex and an underflow are numbers. */
    RUN(&r, "eval", "--c", "0x1.999999999999ap-4", "30", "40", "10");
    assert_ok(&r);
    assert_string_equal(r.out, a);
    run_free(&r);
    RUN(&r, "eval", "--c", "1e-400", "30", "40", "10");
    assert_ok(&r);
    run_free(&r);
    free(a);
    free(b);
    free(base);
}

/* --material is the base wherever it stands. */
static void test_eval_material_position(void **state)
{
    run_result a, b, c;
    (void)state;
    RUN(&a, "eval", "--c", "0.2", "--material", "paper-mgo", "30", "40",
        "10");
    RUN(&b, "eval", "--material", "paper-mgo", "--c", "0.2", "30", "40",
        "10");
    RUN(&c, "eval", "--material", "paper-mgo", "30", "40", "10");
    assert_ok(&a);
    assert_ok(&b);
    assert_ok(&c);
    assert_string_equal(a.out, b.out);
    assert_string_not_equal(a.out, c.out);
    run_free(&a);
    run_free(&b);
    run_free(&c);
}

/* The default material is the default preset; a full override of it
 * by options gives the same as naming it. */
static void test_eval_default_material(void **state)
{
    run_result a, b;
    (void)state;
    RUN(&a, "eval", "30", "40", "10");
    RUN(&b, "eval", "--material", TSB_DEFAULT_PRESET, "30", "40", "10");
    assert_ok(&a);
    assert_ok(&b);
    assert_string_equal(a.out, b.out);
    run_free(&a);
    run_free(&b);
}

/* The specular level forms: --specular S gives rho_d + S F G D/(..); with
 * diffuse off and the same S the value scales linearly. */
static void test_eval_specular_forms(void **state)
{
    run_result a, b, g;
    double ra[3], rb[3], rg[3];
    int i;
    (void)state;
    RUN(&a, "eval", "--effects", "fresnel,masking", "--specular", "0.1",
        "30", "40", "10");
    RUN(&b, "eval", "--effects", "fresnel,masking", "--specular", "0.2",
        "30", "40", "10");
    /* g = s / rho_d: --diffuse 0.5 --g 0.2 is s = 0.1. */
    RUN(&g, "eval", "--effects=fresnel,masking", "--diffuse", "0.5", "--g",
        "0.2", "30", "40", "10");
    assert_ok(&a);
    assert_ok(&b);
    assert_ok(&g);
    parse_rgb(a.out, ra);
    parse_rgb(b.out, rb);
    parse_rgb(g.out, rg);
    for (i = 0; i < 3; i++) {
        assert_true(ra[i] > 0);
        assert_close(rb[i], 2 * ra[i], 4 * DBL_EPSILON, 0);
        assert_close(rg[i], ra[i], 4 * DBL_EPSILON, 0);
    }
    run_free(&a);
    run_free(&b);
    run_free(&g);
}

static void test_eval_paths_agree(void **state)
{
    size_t i;
    (void)state;
    for (i = 0; i < NTRIPLES; i++) {
        char *v = eval_args("--path", "vector", triples[i]);
        char *p = eval_args("--path=paper", "--path=paper", triples[i]);
        double rv[3], rp[3];
        int c;
        parse_rgb(v, rv);
        parse_rgb(p, rp);
        for (c = 0; c < 3; c++)
            assert_close(rp[c], rv[c], 1e-12, 1e-300);
        free(v);
        free(p);
    }
}

/* Each line of err starts "tsbrdf: ", is shorter than 300 bytes and holds
 * no control character nor byte outside printable UTF-8 (the escapes of
 * diag.c's cli_quote stand for them). */
static void assert_short_lines(const char *err)
{
    const char *line = err;
    assert_diagnostics(err);
    while (*line) {
        const char *nl = strchr(line, '\n'), *p;
        assert_non_null(nl);
        if (nl - line >= 300) {
            print_error("a message of %d bytes: %.120s...\n", (int)(nl - line), line);
            fail();
        }
        for (p = line; p < nl; p++)
            assert_true((unsigned char)*p >= 0x20 && *p != 0x7f &&
                        (unsigned char)*p != 0xff && (unsigned char)*p != 0xfe);
        line = nl + 1;
    }
}

/* User text in a message is escaped and cut: a newline, an escape
 * sequence, bytes that are not UTF-8 and a 130 KB word, each as an
 * option value, an option name, a command, a material, an effect list,
 * an angle, a file to read and a file to write. */
static void test_messages_quote_user_text(void **state)
{
    fixture *f = *state;
    static const size_t big_len = 130000; /* under the kernel's 128 KiB
                                             limit of one argument */
    char *big = malloc(big_len + 1), *opt = malloc(big_len + 3);
    char out[1000];
    const char *texts[4];
    size_t i;

    assert_non_null(big);
    assert_non_null(opt);
    memset(big, 'a', big_len);
    big[big_len] = '\0';
    texts[0] = "x\ny";
    texts[1] = "\x1b[31mred";
    texts[2] = "\xff\xfe\xc3(";
    texts[3] = big;
    for (i = 0; i < 4; i++) {
        const char *t = texts[i];
        run_result r;
        snprintf(opt, big_len + 3, "--%s", t);
        snprintf(out, sizeof out, "%s/%.200s/x.binary", f->dir, t);
#define QUOTED(want, ...)                                                  \
        do {                                                                 \
            RUN(&r, __VA_ARGS__);                                            \
            assert_int_equal(r.status, want);                                \
            assert_short_lines(r.err);                                       \
            run_free(&r);                                                    \
        } while (0)
        QUOTED(2, "bake", "--c", t);
        QUOTED(2, "bake", "--threads", t);
        QUOTED(2, "bake", "--n", t, "-o", out);
        QUOTED(2, "bake", opt);
        QUOTED(2, t);
        QUOTED(2, "eval", "--material", t);
        QUOTED(2, "eval", "--effects", t);
        QUOTED(2, "eval", "1", "2", t);
        QUOTED(2, "eval", "1", "2", "3", t);
        QUOTED(2, "plot", "--figure", t, "-o", out);
        QUOTED(1, "info", t);
        QUOTED(1, "lookup", t, "1", "2", "3");
        QUOTED(1, "bake", "--format", "merl", "-o", i == 3 ? t : out);
#undef QUOTED
    }
    {
        run_result r;
        RUN(&r, "eval", "--c", "x\ny");
        assert_failed(&r, 2, "tsbrdf: eval: --c: 'x\\ny' is not a number\n");
        run_free(&r);
        RUN(&r, "eval", "--c", big);
        assert_failed(&r, 2, "--c: 'aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa...' "
                             "is not a number\n");
        run_free(&r);
    }
    free(big);
    free(opt);
}

/* The albedo lines of "tsbrdf albedo ARGS": psi[i], a[i] (channel R) and
 * err[i]; returns how many. */
static int albedo_rows(const char *const *args, double *psi, double *a,
                       double *err, int max)
{
    run_result r;
    const char *line;
    int n = 0;

    run_v(&r, NULL, args);
    assert_ok(&r);
    for (line = r.out; *line && n < max; line = strchr(line, '\n') + 1) {
        if (*line != '#') {
            double g, b, eg, eb;
            assert_int_equal(sscanf(line, "%lf %lf %lf %lf %lf %lf %lf", &psi[n],
                                    &a[n], &g, &b, &err[n], &eg, &eb), 7);
            n++;
        }
        if (!strchr(line, '\n'))
            break;
    }
    run_free(&r);
    return n;
}

/* What --ks's help (and the manuals) claim about the albedo, kept true:
 * fresnel off and k_s = 1 give an albedo <= 1 (within its error) at every
 * psi with masking on, for c from 0.001 to 100; at psi = 0 with masking
 * off too; and with masking off it passes 1 toward grazing. */
static void test_ks_albedo_claim(void **state)
{
    static const char *const cs[] = {"0.001", "0.01", "0.05", "0.2", "1",
                                     "10", "100"};
    double psi[8], a[8], err[8];
    size_t i;
    int k, n;
    (void)state;

    for (i = 0; i < sizeof cs / sizeof cs[0]; i++) {
        n = albedo_rows(ARGS("albedo", "--ks", "1", "--effects", "masking",
                             "--c", cs[i], "--psi", "0,30,60,85,89,89.9"),
                        psi, a, err, 8);
        assert_int_equal(n, 6);
        for (k = 0; k < n; k++) {
            if (!(a[k] <= 1.0 + err[k] + 1e-12)) {
                print_error("c %s psi %g: albedo %.17g (error %g)\n", cs[i],
                            psi[k], a[k], err[k]);
                fail();
            }
        }
        n = albedo_rows(ARGS("albedo", "--ks", "1", "--effects", "none",
                             "--c", cs[i], "--psi", "0"),
                        psi, a, err, 8);
        assert_int_equal(n, 1);
        assert_true(a[0] <= 1.0 + err[0] + 1e-12);
    }
    n = albedo_rows(ARGS("albedo", "--ks", "1", "--effects", "none", "--c",
                         "0.05", "--psi", "85"),
                    psi, a, err, 8);
    assert_int_equal(n, 1);
    assert_true(a[0] > 1.6 && a[0] < 1.8);
}

/* One rule for every number: reals take decimal and C99 hex (strtod),
 * integers decimal only, and the message says so. */
static void test_number_syntax_rule(void **state)
{
    run_result a, b;
    (void)state;
    RUN(&a, "eval", "--c", "0x1p-2", "--diffuse", "0x1.8p-1", "0x1.68p5",
        "30", "0");
    RUN(&b, "eval", "--c", "0.25", "--diffuse", "0.75", "45", "30", "0");
    assert_ok(&a);
    assert_ok(&b);
    assert_string_equal(a.out, b.out);
    run_free(&a);
    run_free(&b);
    RUN(&a, "slice", "--size", "0x10", "-o", "x.exr");
    assert_failed(&a, 2, "--size: '0x10' is not W or WxH (integers are decimal");
    run_free(&a);
    RUN(&a, "bake", "--threads", "0X2", "-o", "x.binary");
    assert_failed(&a, 2, "--threads: '0X2' is not an integer (integers are decimal");
    run_free(&a);
    RUN(&a, "albedo", "--samples", "1e3");
    assert_failed(&a, 2, "--samples: '1e3' is not an integer\n");
    run_free(&a);
    RUN(&a, "eval", "--help");
    assert_ok(&a);
    assert_contains(a.out, "decimal or C99 hexadecimal");
    assert_contains(a.out, "decimal only (0x10 is an error)");
    run_free(&a);
}

/* A file that is not there or not readable: the reason the system gives,
 * not "input/output error" before it. */
static void test_file_errors_say_why(void **state)
{
    fixture *f = *state;
    char missing[700];
    run_result r;

    snprintf(missing, sizeof missing, "%s/missing.binary", f->dir);
    RUN(&r, "lookup", missing, "45", "45", "0");
    assert_failed(&r, 1, ": cannot open '");
    assert_contains(r.err, "': No such file or directory\n");
    assert_true(strstr(r.err, "input/output error") == NULL);
    run_free(&r);
    RUN(&r, "info", missing);
    assert_failed(&r, 1, "No such file or directory");
    assert_true(strstr(r.err, "input/output error") == NULL);
    run_free(&r);
    RUN(&r, "bake", "-o", "/nonexistent-dir/x.binary");
    assert_failed(&r, 1, "No such file or directory");
    assert_true(strstr(r.err, "input/output error") == NULL);
    run_free(&r);
}

static void test_eval_runtime_errors(void **state)
{
    run_result r;
    (void)state;
    /* Eq. 23 has no reference at psi >= 90. */
    RUN(&r, "eval", "--ratio", "95", "30", "0");
    assert_failed(&r, 1, "tsbrdf: eval: at (95, 30, 0): ");
    assert_contains(r.err, "PSI < 90");
    run_free(&r);
    /* A zero reference is not masking at a grazing angle, and the
     * message says which it is. */
    RUN(&r, "eval", "--ratio", "--diffuse", "0", "--specular", "0", "45",
        "10", "0");
    assert_failed(&r, 1, "tsbrdf: eval: at (45, 10, 0): eq. 23 has no value: "
                         "the reference rho(PSI; PSI, 0) is 0");
    assert_true(strstr(r.err, "masking") == NULL);
    run_free(&r);
    RUN(&r, "eval", "--ratio", "--effects", "diffuse", "45", "90", "0");
    assert_failed(&r, 1, "tsbrdf: eval: at (45, 90, 0): ");
    assert_contains(r.err, "masking is off at a grazing angle");
    run_free(&r);
    /* Data that cannot be written is a failure. */
    {
        run_opts o = {NULL, NULL, "/dev/full", 0, 0};
        run_v(&r, &o, ARGS("eval", "45", "45", "0"));
        assert_int_equal(r.status, 1);
        assert_diagnostics(r.err);
        assert_contains(r.err, "tsbrdf: eval: cannot write to standard output");
        run_free(&r);
    }
}

/* ------------------------------------------------------------------ */
/* bake.                                                               */
/* ------------------------------------------------------------------ */

static void test_bake_unwritable(void **state)
{
    fixture *f = *state;
    char file[700], below[800];
    run_result r;

    RUN(&r, "bake", "-o", "/nonexistent-dir/x.binary");
    assert_failed(&r, 1, "tsbrdf: bake: /nonexistent-dir/x.binary: ");
    assert_true(access("/nonexistent-dir", F_OK) != 0);
    run_free(&r);

    /* A path below a regular file: no directory can be created there,
     * whoever runs the test. */
    snprintf(file, sizeof file, "%s/file", f->dir);
    snprintf(below, sizeof below, "%s/x.binary", file);
    write_file(file, "keep\n", 5);
    RUN(&r, "bake", "--output", below);
    assert_failed(&r, 1, "x.binary");
    assert_int_equal(count_entries(f->dir), 1);
    assert_file_is(file, "keep\n");
    run_free(&r);

    RUN(&r, "bake", "-o", "/proc/tsbrdf-test.binary");
    assert_failed(&r, 1, "tsbrdf: bake: /proc/tsbrdf-test.binary");
    assert_true(access("/proc/tsbrdf-test.binary", F_OK) != 0);
    run_free(&r);
}

/* A target that the final rename cannot replace (a directory with content):
 * the whole table is written, then the bake fails, and neither the target
 * nor anything beside it changes. */
static void test_bake_failure_keeps_target(void **state)
{
    fixture *f = *state;
    char keep[700];
    run_result r;

    assert_int_equal(mkdir(f->out, 0755), 0);
    snprintf(keep, sizeof keep, "%s/keep", f->out);
    write_file(keep, "old\n", 4);
    RUN(&r, "bake", "--threads", "2", "-o", f->out);
    assert_failed(&r, 1, "tsbrdf: bake: ");
    assert_int_equal(count_entries(f->dir), 1);
    assert_int_equal(count_entries(f->out), 1);
    assert_file_is(keep, "old\n");
    run_free(&r);

    /* A usage error does not touch an existing file either. */
    remove_tree(f->out);
    write_file(f->out, "old\n", 4);
    RUN(&r, "bake", "-o", f->out, "--c", "-1");
    assert_failed(&r, 2, "--c: -1 is out of range");
    assert_int_equal(count_entries(f->dir), 1);
    assert_file_is(f->out, "old\n");
    run_free(&r);
}

static void test_bake_file(void **state)
{
    size_t n;
    char *data;
    int32_t dims[3];
    (void)state;

    assert_int_equal(file_size(table_path), TSB_MERL_FILE_SIZE);
    assert_int_equal(file_size(table_path), 34992012L);
    data = read_whole(table_path, &n);
    memcpy(dims, data, sizeof dims); /* little-endian: this host is x86 */
    assert_int_equal(dims[0], 90);
    assert_int_equal(dims[1], 90);
    assert_int_equal(dims[2], 180);
    free(data);
    assert_int_equal(count_entries(group_dir), 1);
}

/* Sends sig to a slow bake after ~100 ms. The program ends by sig
 * (128 + sig). If the bake was still running it must leave the directory
 * as it was; if it had already finished, the complete table stands.
 * Either way no temporary. */
static void interrupt_bake(void **state, int sig, int existing)
{
    fixture *f = *state;
    struct timespec pause = {0, 100 * 1000 * 1000};
    run_result r;
    child c;

    if (existing)
        write_file(f->out, "old\n", 4);
    c = spawn(ARGS("bake", "--supersample", "8", "-o", f->out), NULL);
    nanosleep(&pause, NULL);
    kill(c.pid, sig);
    collect(&c, NULL, &r);
    assert_int_equal(r.status, 128 + sig);
    assert_string_equal(r.out, "");
    if (r.err[0])
        assert_diagnostics(r.err);
    if (!strstr(r.err, "interrupted") &&
        file_size(f->out) == TSB_MERL_FILE_SIZE) {
        /* The signal came once the table was complete and renamed. */
        assert_int_equal(count_entries(f->dir), 1);
    } else {
        /* Interrupted, or killed before its handlers were in place (a
         * very loaded machine): the bake had not begun. */
        assert_int_equal(count_entries(f->dir), existing ? 1 : 0);
        if (existing)
            assert_file_is(f->out, "old\n");
    }
    run_free(&r);
}

static void test_bake_sigint(void **state)
{
    interrupt_bake(state, SIGINT, 1);
}

static void test_bake_sigterm(void **state)
{
    interrupt_bake(state, SIGTERM, 1);
}

static void test_bake_sigint_new_file(void **state)
{
    interrupt_bake(state, SIGINT, 0);
}

/* ------------------------------------------------------------------ */
/* lookup.                                                             */
/* ------------------------------------------------------------------ */

/* lookup at paper angles equals eval at the centre of the bin MERL's
 * reader picks for them (the bake samples bin centres). */
/* RGL .bsdf through the program: the name or --format picks the kind, a
 * name that tells neither is a usage error, options of the other kind are
 * refused, the file is whole (its size, and info reads it as RGL) and the
 * same bytes for any thread count. */
static void test_bake_rgl(void **state)
{
    fixture *f = *state;
    char bsdf[700], dat[700], one[700];
    run_result r;

    snprintf(bsdf, sizeof bsdf, "%s/t.bsdf", f->dir);
    snprintf(dat, sizeof dat, "%s/t.dat", f->dir);
    snprintf(one, sizeof one, "%s/t1.bsdf", f->dir);
    RUN(&r, "bake", "-o", dat);
    assert_failed(&r, 2, "tsbrdf: bake: cannot tell the format");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 0);
    BAD_BAKE(state, 2, "--grid is for --format rgl", "--grid", "8");
    BAD_BAKE(state, 2, "--theta-count is for --format rgl", "--theta-count", "8");
    RUN(&r, "bake", "-o", bsdf, "--supersample", "2");
    assert_failed(&r, 2, "--supersample is for --format merl");
    run_free(&r);
    RUN(&r, "bake", "-o", bsdf, "--grid", "1");
    assert_failed(&r, 2, "--grid");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 0);

    RUN(&r, "bake", "-o", bsdf);
    assert_ok(&r);
    run_free(&r);
    assert_int_equal(file_size(bsdf), 26281920L);
    RUN(&r, "info", bsdf);
    assert_ok(&r);
    assert_contains(r.out, "kind: RGL .bsdf (tensor_file 1.0), 9 fields, 26,281,920 bytes");
    assert_contains(r.out, "Torrance-Sparrow");
    assert_contains(r.out, "  rgb (float32[1, 64, 3, 160, 160])");
    assert_null(strstr(r.out, "wavelengths"));
    run_free(&r);

    RUN(&r, "bake", "--format", "rgl", "--material", "gold", "--theta-count", "9",
        "--grid", "20", "--threads", "1", "-o", dat);
    assert_ok(&r);
    run_free(&r);
    RUN(&r, "bake", "--format=rgl", "--material", "gold", "--theta-count", "9",
        "--grid", "20", "--threads", "2", "-o", one);
    assert_ok(&r);
    run_free(&r);
    size_t n1, n2;
    char *a = read_whole(dat, &n1), *b = read_whole(one, &n2);
    assert_int_equal(n1, n2);
    assert_memory_equal(a, b, n1);
    free(a);
    free(b);
    /* a cut file is an error of info, not a description */
    write_file(dat, "tensor_file\0\1\0", 15);
    RUN(&r, "info", dat);
    assert_failed(&r, 1, "tsbrdf: info: ");
    run_free(&r);
}

/* tsbrdf sample: 'THETA PHI PDF R G B' per line, deterministic for a seed,
 * the pdf what eval --pdf gives for the same pair, and the estimator
 * mean(R cos THETA / PDF) the albedo within 4 standard errors. */
static void test_sample_command(void **state)
{
    run_result r, a, b, e;
    (void)state;
    RUN(&r, "sample");
    assert_failed(&r, 2, "tsbrdf: sample: give --psi DEG");
    run_free(&r);
    RUN(&r, "sample", "--psi", "90");
    assert_failed(&r, 2, "--psi");
    run_free(&r);
    RUN(&r, "sample", "--psi", "30", "-n", "0");
    assert_failed(&r, 2, "-n");
    run_free(&r);

    RUN(&a, "sample", "--psi", "30", "-n", "2000", "--seed", "7");
    RUN(&b, "sample", "--psi", "30", "--count=2000", "--seed", "7");
    assert_ok(&a);
    assert_ok(&b);
    assert_string_equal(a.out, b.out);
    run_free(&b);
    RUN(&b, "sample", "--psi", "30", "-n", "2000", "--seed", "8");
    assert_ok(&b);
    assert_true(strcmp(a.out, b.out) != 0);
    run_free(&b);

    /* each line: six numbers; the pdf agrees with eval --pdf at the pair */
    double sum = 0.0, sum2 = 0.0;
    int lines = 0, checked = 0;
    const char *p = a.out;
    while (*p) {
        double th, ph, pdf, rgb[3];
        int used = 0;
        assert_int_equal(sscanf(p, "%lf %lf %lf %lf %lf %lf%n", &th, &ph, &pdf,
                                &rgb[0], &rgb[1], &rgb[2], &used), 6);
        assert_true(pdf > 0.0 && isfinite(pdf));
        double w = th < 90.0 ? rgb[0] * cos(th * M_PI / 180.0) / pdf : 0.0;
        if (th >= 90.0) assert_true(rgb[0] == 0.0);
        sum += w;
        sum2 += w * w;
        if (lines < 5) {
            char t[32], f[32], got[4][64];
            snprintf(t, sizeof t, "%.17g", th);
            snprintf(f, sizeof f, "%.17g", ph);
            RUN(&e, "eval", "--pdf", "30", t, f);
            assert_ok(&e);
            assert_int_equal(sscanf(e.out, "%63s %63s %63s %63s", got[0], got[1],
                                    got[2], got[3]), 4);
            assert_close(strtod(got[3], NULL), pdf, 1e-9, 0);
            assert_close(strtod(got[0], NULL), rgb[0], 1e-9, 0);
            run_free(&e);
            ++checked;
        }
        ++lines;
        p += used;
        while (*p == '\n') ++p;
    }
    assert_int_equal(lines, 2000);
    assert_int_equal(checked, 5);
    double mean = sum / lines, se = sqrt((sum2 / lines - mean * mean) / lines);
    RUN(&r, "albedo", "--psi", "30");
    assert_ok(&r);
    const char *row = strstr(r.out, "\n30 ");
    assert_non_null(row);
    double albedo = strtod(row + 4, NULL);
    assert_true(fabs(mean - albedo) <= 4.0 * se);
    run_free(&r);
    run_free(&a);
    /* eval --pdf for light from below the horizon: density 0 */
    RUN(&r, "eval", "--pdf", "95", "30", "0");
    assert_ok(&r);
    assert_string_equal(r.out, "0 0 0 0\n");
    run_free(&r);
}

/* Through the program: a pair just above the horizon whose MERL bin
 * straddles it reads the model (not 0) by default, and 0 with --horizon
 * points, the rule before (psi = 86.11, theta = 89.92: bin centre below). */
static void test_bake_horizon_rule(void **state)
{
    fixture *f = *state;
    char pts[700];
    run_result r;
    double got[3];

    snprintf(pts, sizeof pts, "%s/points.binary", f->dir);
    RUN(&r, "bake", "--horizon", "points", "-o", pts);
    assert_ok(&r);
    run_free(&r);
    RUN(&r, "lookup", table_path, "86.11", "89.92", "0");
    assert_ok(&r);
    parse_rgb(r.out, got);
    assert_true(got[0] > 1.0 && got[1] > 1.0 && got[2] > 1.0);
    run_free(&r);
    RUN(&r, "lookup", pts, "86.11", "89.92", "0");
    assert_ok(&r);
    assert_string_equal(r.out, "0 0 0\n");
    run_free(&r);
    RUN(&r, "bake", "--horizon", "above", "--format", "rgl", "-o", pts);
    assert_failed(&r, 2, "--horizon is for --format merl");
    run_free(&r);
    remove(pts);
}

static void test_bake_lookup_round_trip(void **state)
{
    static const double angles[][3] = {
        {45, 45, 0}, {30, 60, 90}, {60, 20, 180}, {10, 80, -45},
        {75, 75, 0}, {5, 5, 170}, {50, 30, 20}};
    size_t i;
    (void)state;

    for (i = 0; i < sizeof angles / sizeof angles[0]; i++) {
        const double *a = angles[i];
        double th, ph, td, pd, p, t, q, got[3], want[3];
        char s[3][32], c[3][32];
        int bi, bj, bk, ch;
        tsb_vec3 wi, wo;
        run_result lr, er;

        tsb_merl_half_diff(a[0] * (M_PI / 180.0), M_PI, a[1] * (M_PI / 180.0),
                           a[2] * (M_PI / 180.0), &th, &ph, &td, &pd);
        tsb_merl_bins(th, td, pd, &bi, &bj, &bk);
        assert_int_equal(tsb_merl_sample_dirs(bi, bj, bk, TSB_SAMPLE_CENTRE,
                                              1, 0, 0, 0, &wi, &wo),
                         TSB_OK);
        assert_int_equal(tsb_angles_from_vectors(wi, wo, &p, &t, &q), TSB_OK);
        snprintf(s[0], 32, "%.17g", a[0]);
        snprintf(s[1], 32, "%.17g", a[1]);
        snprintf(s[2], 32, "%.17g", a[2]);
        snprintf(c[0], 32, "%.17g", p);
        snprintf(c[1], 32, "%.17g", t);
        snprintf(c[2], 32, "%.17g", q);
        RUN(&lr, "lookup", table_path, s[0], s[1], s[2]);
        RUN(&er, "eval", "--", c[0], c[1], c[2]);
        assert_ok(&lr);
        assert_ok(&er);
        parse_rgb(lr.out, got);
        parse_rgb(er.out, want);
        for (ch = 0; ch < 3; ch++) {
            assert_true(got[ch] > 0);
            assert_close(got[ch], want[ch], 1e-9, 1e-12);
        }
        run_free(&lr);
        run_free(&er);
    }
}

static void test_lookup_stdin_and_horizon(void **state)
{
    run_result r;
    (void)state;

    check_stdin_matches_args("lookup", table_path);
    RUN(&r, "lookup", table_path, "45", "100", "0");
    assert_ok(&r);
    assert_string_equal(r.out, "0 0 0\n");
    run_free(&r);

    RUN_IN(&r, "45 45 0\n45 x 0\n", "lookup", table_path);
    assert_int_equal(r.status, 1);
    assert_contains(r.err, "tsbrdf: lookup: standard input line 2: 'x'");
    run_free(&r);
}

static void test_lookup_usage(void **state)
{
    run_result r;
    (void)state;
    RUN(&r, "lookup");
    assert_failed(&r, 2, "tsbrdf: lookup: no table given");
    run_free(&r);
    RUN(&r, "lookup", table_path, "45", "45");
    assert_failed(&r, 2, "(got 2)");
    run_free(&r);
    RUN(&r, "lookup", table_path, "45", "45", "0", "1");
    assert_failed(&r, 2, "unexpected argument '1'");
    run_free(&r);
    RUN(&r, "lookup", table_path, "45", "inf", "0");
    assert_failed(&r, 2, "THETA: 'inf' is not a finite number");
    run_free(&r);
}

/* Writes the first n bytes of the baked table, then extra. */
static void write_variant(const char *path, const char *data, size_t n,
                          const char *extra, size_t extra_n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    if (extra_n)
        assert_int_equal(fwrite(extra, 1, extra_n, f), extra_n);
    assert_int_equal(fclose(f), 0);
}

static void test_lookup_bad_files(void **state)
{
    fixture *f = *state;
    char path[700], missing[700];
    size_t n;
    char *data = read_whole(table_path, &n);
    run_result r;

    snprintf(missing, sizeof missing, "%s/missing.binary", f->dir);
    RUN(&r, "lookup", missing, "45", "45", "0");
    assert_failed(&r, 1, "tsbrdf: lookup: ");
    assert_contains(r.err, "missing.binary");
    run_free(&r);

    /* A FIFO is refused at once, for lookup and info alike (they used to
     * block in open() forever: the test's own timeout would catch that). */
    snprintf(path, sizeof path, "%s/fifo.binary", f->dir);
    assert_int_equal(mkfifo(path, 0600), 0);
    RUN(&r, "lookup", path, "45", "45", "0");
    assert_failed(&r, 1, "tsbrdf: lookup: ");
    assert_contains(r.err, "not a regular file");
    run_free(&r);
    RUN(&r, "info", path);
    assert_failed(&r, 1, "tsbrdf: info: ");
    assert_contains(r.err, "not a regular file");
    run_free(&r);
    unlink(path);

    snprintf(path, sizeof path, "%s/bad.binary", f->dir);
    /* Truncated by one value, by most of it, to nothing; one byte too
     * many. */
    write_variant(path, data, n - 8, NULL, 0);
    RUN(&r, "lookup", path, "45", "45", "0");
    assert_failed(&r, 1, "tsbrdf: lookup: ");
    assert_contains(r.err, "bad.binary");
    run_free(&r);
    write_variant(path, data, 1000, NULL, 0);
    RUN(&r, "lookup", path, "45", "45", "0");
    assert_failed(&r, 1, "bad.binary");
    run_free(&r);
    write_variant(path, data, 0, NULL, 0);
    RUN(&r, "lookup", path, "45", "45", "0");
    assert_failed(&r, 1, "bad.binary");
    run_free(&r);
    write_variant(path, data, n, "x", 1);
    RUN(&r, "lookup", path, "45", "45", "0");
    assert_failed(&r, 1, "bad.binary");
    run_free(&r);
    /* The right size with a wrong header. */
    data[8] = (char)181;
    write_variant(path, data, n, NULL, 0);
    RUN_IN(&r, "45 45 0\n", "lookup", path);
    assert_failed(&r, 1, "bad.binary");
    run_free(&r);
    /* A directory. */
    RUN(&r, "lookup", f->dir, "45", "45", "0");
    assert_failed(&r, 1, "tsbrdf: lookup: ");
    run_free(&r);
    free(data);
}

/* ------------------------------------------------------------------ */
/* materials, bench.                                                   */
/* ------------------------------------------------------------------ */

static void test_materials(void **state)
{
    static const char *const names[] = {"paper-fig8", "paper-al", "paper-mgo",
                                        "aluminium",  "gold",     "silver",
                                        "copper"};
    size_t i;
    run_result r;
    (void)state;
    RUN(&r, "materials");
    assert_ok(&r);
    for (i = 0; i < sizeof names / sizeof names[0]; i++) {
        char line[64];
        snprintf(line, sizeof line, "\n%s", names[i]);
        /* A block starts with the name at the start of a line. */
        assert_true(strncmp(r.out, names[i], strlen(names[i])) == 0 ||
                    strstr(r.out, line) != NULL);
    }
    assert_contains(r.out, "source");
    assert_contains(r.out, "wavelength");
    assert_contains(r.out, "effects");
    run_free(&r);
}

static void test_bench_runs_and_cleans(void **state)
{
    fixture *f = *state;
    run_opts o = {NULL, f->dir, NULL, 0, 0};
    run_result r;

    run_v(&r, &o,
          ARGS("bench", "--quick", "--threads-list", "1", "--supersample-list", "1",
               "--repeat", "1"));
    assert_ok(&r);
    assert_contains(r.out, "merl-threads");
    assert_contains(r.out, "merl-write");
    assert_contains(r.out, "34992012");
    assert_int_equal(count_entries(f->dir), 0);
    run_free(&r);
}

/* OMP_NUM_THREADS that is not a thread count: libgomp reads it when it
 * is loaded, before main(), and would print its own unprefixed "libgomp:
 * Invalid value ..." (and take 99999999999 as a count). The program
 * checks it first: one "tsbrdf: OMP_NUM_THREADS: ..." warning, the value
 * ignored, the run as without it; -q: nothing. Good values say nothing. */
static void test_omp_num_threads(void **state)
{
    static const char *const bad[] = {"abc", "-3", "99999999999", "0",
                                      "", "4,", "2 x"};
    static const char *const good[] = {"1", "4", " 2 ", "2,1"};
    run_result r, ref;
    char want[256];
    size_t i;
    (void)state;

    RUN(&ref, "eval", "30", "20", "10");
    assert_ok(&ref);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        setenv("OMP_NUM_THREADS", bad[i], 1);
        RUN(&r, "eval", "30", "20", "10");
        assert_int_equal(r.status, 0);
        assert_string_equal(r.out, ref.out);
        snprintf(want, sizeof want,
                 "tsbrdf: OMP_NUM_THREADS: '%s' is not a thread count "
                 "(1 to 1024, or a comma-separated list of them); "
                 "ignored\n", bad[i]);
        assert_string_equal(r.err, want);
        run_free(&r);
        RUN(&r, "eval", "-q", "30", "20", "10");
        assert_ok(&r);
        run_free(&r);
        RUN(&r, "--version");
        assert_ok(&r);
        run_free(&r);
    }
    for (i = 0; i < sizeof good / sizeof good[0]; i++) {
        setenv("OMP_NUM_THREADS", good[i], 1);
        RUN(&r, "eval", "30", "20", "10");
        assert_ok(&r);
        assert_string_equal(r.out, ref.out);
        run_free(&r);
    }
    unsetenv("OMP_NUM_THREADS");
    run_free(&ref);
}

#define T(name) cmocka_unit_test_setup_teardown(name, setup, teardown)

int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_version),
        T(test_global_help),
        T(test_command_help),
        T(test_command_help_no_material),
        T(test_unknown_command),
        T(test_no_command),
        T(test_unknown_option),
        T(test_missing_value),
        T(test_not_a_number),
        T(test_not_finite),
        T(test_out_of_range),
        T(test_conflicting_options),
        T(test_bad_lists),
        T(test_bad_names),
        T(test_bad_bench_options),
        T(test_eval_ratio_specular_is_one),
        T(test_messages_quote_user_text),
        T(test_file_errors_say_why),
        T(test_ks_albedo_claim),
        T(test_number_syntax_rule),
        T(test_eval_below_horizon),
        T(test_eval_format),
        T(test_eval_angle_count),
        T(test_eval_stdin_matches_args),
        T(test_eval_stdin_malformed),
        T(test_eval_option_forms),
        T(test_eval_material_position),
        T(test_eval_default_material),
        T(test_eval_specular_forms),
        T(test_eval_paths_agree),
        T(test_eval_runtime_errors),
        T(test_bake_unwritable),
        T(test_bake_failure_keeps_target),
        T(test_bake_file),
        T(test_bake_sigint),
        T(test_bake_sigterm),
        T(test_bake_sigint_new_file),
        T(test_bake_rgl),
        T(test_bake_horizon_rule),
        T(test_sample_command),
        T(test_bake_lookup_round_trip),
        T(test_lookup_stdin_and_horizon),
        T(test_lookup_usage),
        T(test_lookup_bad_files),
        T(test_materials),
        T(test_bench_runs_and_cleans),
        T(test_omp_num_threads),
    };
    signal(SIGPIPE, SIG_IGN); /* a program that stops reading its input */
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
