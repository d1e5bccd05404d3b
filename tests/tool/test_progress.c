/* test_progress.c - what the program prints on standard error besides its
 * errors, from the outside (cli_run.h): the progress of bake, lobes,
 * slice and bench with --progress into a pipe (plain lines "tsbrdf: CMD:
 * N% (T s)" up to 100%), none without it (stderr is a pipe here, not a
 * terminal), none with -q whatever else is given, the details of -v, the
 * options' spellings and where they are accepted, and SIGINT during a run
 * that shows its progress.
 *
 * Timing: the progress appears only once the work has taken 0.3 s, so
 * the tests set TSB_PROGRESS_DELAY=0 (show at once) or a huge value (never
 * show) and assert nothing that depends on how fast this machine is. */
#include "cli_run.h"

#include "tsb_files.h"

#include <tsbrdf.h>

#include <time.h>

typedef struct fixture {
    char dir[512];
    char out[600]; /* dir/out.binary */
    char exr[600]; /* dir/out.exr    */
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    if (!f)
        return -1;
    make_temp_dir(f->dir, sizeof f->dir, "test-progress");
    snprintf(f->out, sizeof f->out, "%s/out.binary", f->dir);
    snprintf(f->exr, sizeof f->exr, "%s/out.exr", f->dir);
    /* Shown at once unless a test says otherwise (the children inherit
     * the environment). */
    setenv("TSB_PROGRESS_DELAY", "0", 1);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
    remove_tree(f->dir);
    free(f);
    unsetenv("TSB_PROGRESS_DELAY");
    return 0;
}

/* The progress lines of cmd in err: every line of err is a diagnostic,
 * none holds a '\r' (no redraws into a pipe), the percentages of the
 * lines "tsbrdf: CMD: N% (T s)" grow, each a multiple of 10 with T >= 0,
 * and the last is 100. Returns how many there were. */
static int check_progress_lines(const char *err, const char *cmd)
{
    char head[64];
    const char *line = err;
    int count = 0, last = -1;

    snprintf(head, sizeof head, "tsbrdf: %s: ", cmd);
    assert_diagnostics(err);
    assert_null(strchr(err, '\r'));
    while (*line) {
        const char *eol = strchr(line, '\n');
        int pct;
        double t;
        char tail;
        assert_non_null(eol); /* every line is ended */
        if (strncmp(line, head, strlen(head)) == 0 &&
            sscanf(line + strlen(head), "%d%% (%lf s%c", &pct, &t, &tail) ==
                3 &&
            tail == ')') {
            assert_true(pct % 10 == 0 && pct >= 0 && pct <= 100);
            assert_true(pct > last);
            assert_true(t >= 0.0);
            last = pct;
            count++;
        }
        line = eol + 1;
    }
    if (last != 100) {
        print_error("no 100%% line for %s in:\n%s\n", cmd, err);
        fail();
    }
    return count;
}

/* ------------------------------------------------------------------ */
/* --progress into a pipe.                                             */
/* ------------------------------------------------------------------ */

static void test_bake_progress_lines(void **state)
{
    fixture *f = *state;
    run_result r;

    RUN(&r, "bake", "--supersample", "6", "--progress", "-o", f->out);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "");
    /* At least two steps: a bake reports 8100 rows when supersampling. */
    assert_true(check_progress_lines(r.err, "bake") >= 2);
    assert_int_equal(file_size(f->out), TSB_MERL_FILE_SIZE);
    assert_int_equal(count_entries(f->dir), 1);
    run_free(&r);
}

static void test_lobes_and_slice_progress_lines(void **state)
{
    fixture *f = *state;
    run_result r;

    RUN(&r, "lobes", "-o", f->exr, "--progress", "--size", "128", "--psi",
        "0,5,10,15,20,25,30,35,40,45,50,55,60,65,70,75,80,85");
    assert_int_equal(r.status, 0);
    assert_true(check_progress_lines(r.err, "lobes") >= 2);
    assert_true(file_size(f->exr) > 0);
    run_free(&r);

    RUN(&r, "slice", "-o", f->exr, "--phi-d", "0,45,90,135,180",
        "--size", "256", "--progress");
    assert_int_equal(r.status, 0);
    check_progress_lines(r.err, "slice");
    assert_int_equal(count_entries(f->dir), 1);
    run_free(&r);
}

static void test_bench_progress_lines(void **state)
{
    fixture *f = *state;
    run_opts o = {NULL, f->dir, NULL, 0, 0};
    run_result r;

    run_v(&r, &o,
          ARGS("bench", "--quick", "--threads-list", "1",
               "--supersample-list", "1", "--progress"));
    assert_int_equal(r.status, 0);
    /* A step per row at least: more than the ten lines of 10% steps. */
    assert_true(check_progress_lines(r.err, "bench") >= 5);
    /* The table on stdout is whole: the progress went to stderr. */
    assert_contains(r.out, "merl-write");
    assert_contains(r.out, "effects-lobes");
    assert_contains(r.out, "references:");
    assert_int_equal(count_entries(f->dir), 0);
    run_free(&r);
}

/* Without --progress, stderr a pipe: nothing, even at once. */
static void test_no_progress_into_a_pipe(void **state)
{
    fixture *f = *state;
    run_result r;

    RUN(&r, "bake", "--supersample", "2", "-o", f->out);
    assert_ok(&r);
    run_free(&r);
    RUN(&r, "lobes", "-o", f->exr, "--size", "64");
    assert_ok(&r);
    run_free(&r);
}

/* Work shorter than the delay shows nothing, even with --progress; the
 * delay is made huge so that no machine is slow enough to reach it. An
 * unreadable delay is the default, under which a quick run may or may
 * not print lines: only their form is checked. */
static void test_delay(void **state)
{
    fixture *f = *state;
    run_result r;

    setenv("TSB_PROGRESS_DELAY", "1e6", 1);
    RUN(&r, "bake", "--progress", "-o", f->out);
    assert_ok(&r);
    run_free(&r);
    RUN(&r, "lobes", "--progress", "-o", f->exr, "--size", "16");
    assert_ok(&r);
    run_free(&r);

    setenv("TSB_PROGRESS_DELAY", "soon", 1);
    RUN(&r, "lobes", "--progress", "-o", f->exr, "--size", "16", "--psi",
        "10");
    assert_int_equal(r.status, 0);
    if (r.err[0])
        check_progress_lines(r.err, "lobes");
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* -q.                                                                 */
/* ------------------------------------------------------------------ */

static void test_quiet(void **state)
{
    fixture *f = *state;
    run_result r, plain;

    /* -q wins over --progress and -v, in any order. */
    RUN(&r, "bake", "-q", "--progress", "-v", "--supersample", "4", "-o",
        f->out);
    assert_ok(&r);
    assert_int_equal(file_size(f->out), TSB_MERL_FILE_SIZE);
    run_free(&r);
    RUN(&r, "lobes", "--progress", "--verbose", "-o", f->exr, "--quiet");
    assert_ok(&r);
    run_free(&r);
    /* Data on stdout is not silenced: -q is about stderr. */
    RUN(&plain, "eval", "45", "30", "0");
    RUN(&r, "eval", "-q", "45", "30", "0");
    assert_ok(&r);
    assert_string_equal(r.out, plain.out);
    run_free(&r);
    run_free(&plain);
    RUN(&r, "materials", "-q");
    assert_ok(&r);
    assert_true(r.out[0] != '\0');
    run_free(&r);
}

/* Errors are still printed with -q, with their exit status. */
static void test_quiet_errors(void **state)
{
    fixture *f = *state;
    run_result r;

    RUN(&r, "bake", "-q", "--progress", "-o", "/nonexistent-dir/x.binary");
    assert_failed(&r, 1, "tsbrdf: bake: /nonexistent-dir/x.binary: ");
    run_free(&r);
    RUN(&r, "bake", "-q", "-o", f->out, "--c", "-1");
    assert_failed(&r, 2, "--c: -1 is out of range");
    run_free(&r);
    RUN(&r, "info", "-q", "/nonexistent-dir/x.binary");
    assert_failed(&r, 1, "tsbrdf: info: ");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 0);
}

/* ------------------------------------------------------------------ */
/* -v.                                                                 */
/* ------------------------------------------------------------------ */

static void test_verbose_bake(void **state)
{
    fixture *f = *state;
    char wrote[700];
    run_result r;

    RUN(&r, "bake", "-v", "-o", f->out);
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, "");
    assert_diagnostics(r.err);
    assert_contains(r.err, "tsbrdf: bake: material paper-al (the preset as it is)\n");
    assert_contains(r.err, "tsbrdf: bake: c = 0.05 per degree\n");
    assert_contains(r.err, "tsbrdf: bake: n = ");
    assert_contains(r.err, "tsbrdf: bake: k = ");
    assert_contains(r.err, "tsbrdf: bake: rho_d = ");
    assert_contains(r.err, "tsbrdf: bake: s = ");
    assert_contains(r.err, "tsbrdf: bake: effects fresnel,masking,diffuse\n");
    assert_contains(r.err, "tsbrdf: bake: path vector\n");
    assert_contains(r.err, "effects are not recorded");
    assert_contains(r.err, "tsbrdf: bake: threads ");
    snprintf(wrote, sizeof wrote, "tsbrdf: bake: wrote %s: 34992012 bytes in ",
             f->out);
    assert_contains(r.err, wrote);
    run_free(&r);

    /* What the options changed, and the effects that were on. */
    RUN(&r, "bake", "--verbose", "--effects", "fresnel,diffuse", "--c",
        "0.1", "--threads", "1", "--supersample", "2", "-o", f->out);
    assert_int_equal(r.status, 0);
    assert_contains(r.err, "material paper-al, changed by --c --effects\n");
    assert_contains(r.err, "tsbrdf: bake: c = 0.1 per degree\n");
    assert_contains(r.err, "tsbrdf: bake: effects fresnel,diffuse\n");
    assert_contains(r.err, "tsbrdf: bake: sample centre, 8 points per bin, horizon above\n");
    assert_contains(r.err, "tsbrdf: bake: threads 1\n");
    run_free(&r);
}

static void test_verbose_other_commands(void **state)
{
    fixture *f = *state;
    run_result r, plain;

    RUN(&r, "lobes", "-v", "-o", f->exr, "--psi", "10,47.5", "--size", "32",
        "--half", "--compression", "zip");
    assert_int_equal(r.status, 0);
    assert_diagnostics(r.err);
    assert_contains(r.err, "tsbrdf: lobes: material paper-al");
    assert_contains(r.err, "2 parts (psi 10,47.5), 32 x 32 pixels each, "
                           "half, compression zip");
    assert_contains(r.err, "tsbrdf: lobes: wrote ");
    run_free(&r);

    RUN(&r, "slice", "-v", "-o", f->exr, "--size", "16x8",
        "--square-theta-h");
    assert_int_equal(r.status, 0);
    assert_contains(r.err, "1 part (phi_d 90), 16 x 8 pixels each, float, "
                           "compression none, MERL spacing of theta_h");
    run_free(&r);

    /* eval: the material on stderr, the data unchanged on stdout. */
    RUN(&plain, "eval", "--material", "gold", "45", "30", "0");
    RUN(&r, "eval", "-v", "--material", "gold", "--path", "paper", "45",
        "30", "0");
    assert_int_equal(r.status, 0);
    assert_string_equal(r.out, plain.out);
    assert_contains(r.err, "tsbrdf: eval: material gold");
    assert_contains(r.err, "tsbrdf: eval: path paper\n");
    run_free(&r);
    run_free(&plain);

    /* A command with nothing to add accepts -v and adds nothing. */
    RUN(&r, "materials", "-v");
    assert_ok(&r);
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* Spellings and where the options are taken.                          */
/* ------------------------------------------------------------------ */

static void test_options_accepted(void **state)
{
    fixture *f = *state;
    run_result r;

    /* --progress only where there is progress. */
    RUN(&r, "eval", "--progress", "45", "30", "0");
    assert_failed(&r, 2, "tsbrdf: eval: unknown option '--progress'");
    run_free(&r);
    RUN(&r, "materials", "--progress");
    assert_failed(&r, 2, "unknown option '--progress'");
    run_free(&r);
    /* Flags take no value. */
    RUN(&r, "bake", "--progress=1", "-o", f->out);
    assert_failed(&r, 2, "--progress takes no value");
    run_free(&r);
    RUN(&r, "bake", "--quiet=yes", "-o", f->out);
    assert_failed(&r, 2, "-q takes no value");
    run_free(&r);
    /* Anywhere among the arguments, and after "--" they are arguments. */
    RUN(&r, "eval", "45", "-v", "30", "-q", "0");
    assert_ok(&r);
    run_free(&r);
    RUN(&r, "eval", "--", "-q", "30", "0");
    assert_failed(&r, 2, "");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 0);
}

static void test_help(void **state)
{
    static const char *const cmds[] = {"bake", "lobes", "slice", "bench"};
    run_result r;
    size_t i;
    (void)state;

    for (i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        RUN(&r, cmds[i], "--help");
        assert_ok(&r);
        assert_contains(r.out, "  --progress  ");
        assert_contains(r.out, "TSB_PROGRESS_DELAY");
        assert_contains(r.out, "  -q, --quiet  ");
        assert_contains(r.out, "  -v, --verbose  ");
        run_free(&r);
    }
    RUN(&r, "bake", "--help");
    assert_contains(r.out, "cannot record the\nmaterial, nor which effects");
    run_free(&r);
    RUN(&r, "eval", "--help");
    assert_ok(&r);
    assert_contains(r.out, "  -q, --quiet  ");
    assert_contains(r.out, "the resolved material");
    assert_null(strstr(r.out, "--progress"));
    run_free(&r);
    RUN(&r, "info", "--help");
    assert_contains(r.out, "  -v, --verbose  ");
    assert_contains(r.out, "no details to add");
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* SIGINT while the progress is shown.                                 */
/* ------------------------------------------------------------------ */

/* Reads c's stderr until a progress line has come (or 60 s passed, for
 * a run under valgrind):
 * the run is then surely under way, its handlers installed. */
static void wait_for_progress(child *c, char *buf, size_t len)
{
    size_t used = 0;

    buf[0] = '\0';
    while (used + 1 < len && !strstr(buf, "%")) {
        struct pollfd p;
        ssize_t k;
        p.fd = c->err;
        p.events = POLLIN;
        if (poll(&p, 1, 60000) <= 0)
            break;
        k = read(c->err, buf + used, len - 1 - used);
        if (k <= 0)
            break;
        used += (size_t)k;
        buf[used] = '\0';
    }
}

static void interrupt_with_progress(void **state, const char *const *args,
                                    const char *cmd, const char *path,
                                    int existing)
{
    fixture *f = *state;
    char first[4096], message[64];
    run_result r;
    child c;

    if (existing)
        write_file(path, "old\n", 4);
    c = spawn(args, NULL);
    wait_for_progress(&c, first, sizeof first);
    assert_non_null(strstr(first, "%"));
    kill(c.pid, SIGINT);
    collect(&c, NULL, &r);
    snprintf(message, sizeof message, "tsbrdf: %s: interrupted\n", cmd);
    /* The program ends by the signal (128 + SIGINT) either way. */
    assert_int_equal(r.status, 128 + SIGINT);
    if (!strstr(r.err, message)) {
        /* It had finished, file renamed, before the signal came. */
        assert_int_equal(count_entries(f->dir), 1);
    } else {
        assert_string_equal(r.out, "");
        if (r.err[0])
            assert_diagnostics(r.err);
        /* The message follows the last progress line, on its own. */
        assert_contains(r.err, message);
        assert_int_equal(count_entries(f->dir), existing ? 1 : 0);
        if (existing)
            assert_file_is(path, "old\n");
    }
    run_free(&r);
}

static void test_sigint_bake_with_progress(void **state)
{
    fixture *f = *state;
    interrupt_with_progress(state,
                            ARGS("bake", "--progress", "--supersample", "8",
                                 "-o", f->out),
                            "bake", f->out, 0);
    interrupt_with_progress(state,
                            ARGS("bake", "--progress", "-v", "--supersample",
                                 "8", "-o", f->out),
                            "bake", f->out, 1);
}

static void test_sigint_lobes_with_progress(void **state)
{
    fixture *f = *state;
    interrupt_with_progress(
        state,
        ARGS("lobes", "--progress", "-o", f->exr, "--size", "2048", "--psi",
             "0,5,10,15,20,25,30,35,40,45,50,55,60,65,70,75,80,85",
             "--compression", "piz"),
        "lobes", f->exr, 0);
}

#define T(name) cmocka_unit_test_setup_teardown(name, setup, teardown)

int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_bake_progress_lines),
        T(test_lobes_and_slice_progress_lines),
        T(test_bench_progress_lines),
        T(test_no_progress_into_a_pipe),
        T(test_delay),
        T(test_quiet),
        T(test_quiet_errors),
        T(test_verbose_bake),
        T(test_verbose_other_commands),
        T(test_options_accepted),
        T(test_help),
        T(test_sigint_bake_with_progress),
        T(test_sigint_lobes_with_progress),
    };
    signal(SIGPIPE, SIG_IGN);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
