/* test_bench.c - "tsbrdf bench" from the outside, for its structure only,
 * never its speed: the CSV has exactly its header and six fields a row,
 * every task appears with the settings --quick gives it, every number
 * parses, the human table names its references, --plot writes well-formed
 * XML with one <polyline> and one legend text per task that has errors,
 * and nothing is left in $TMPDIR. Runs --quick (about a second a run). */
#define _DEFAULT_SOURCE /* mknod, makedev */
#include "cli_run.h"
#include "tsb_files.h"

#include <ctype.h>
#include <stdlib.h>
#include <string.h>
#include <sys/sysmacros.h>
#include <time.h>

static char dir[512], tmp[600], svg[600];
static run_result csv_run, table_run;

/* The tasks of every run, and the settings --quick gives some of them. */
static const char *const tasks[] = {
    "G",          "rho",         "merl-lookup",       "merl-binmean",
    "merl-write", "merl-threads", "lobes-size",       "lobes-pixel",
    "lobes-compression", "albedo", "effects-merl",    "effects-lobes",
    "rgl-bake",   "batch"};
#define NTASKS (sizeof tasks / sizeof tasks[0])

static const char *const quick_rows[] = {
    "G,paper,",           "G,vector,",          "rho,paper,",
    "rho,vector,",        "merl-lookup,centre,", "merl-lookup,ss2,",
    "merl-binmean,centre,", "merl-binmean,ss2,", "merl-write,write,",
    "merl-threads,t1 centre,", "merl-threads,t2 ss2,", "lobes-size,64,",
    "lobes-size,128,",    "lobes-pixel,float,", "lobes-pixel,half,",
    "lobes-compression,none,", "lobes-compression,zip,",
    "lobes-compression,piz,", "albedo,16,",     "albedo,256,",
    "effects-merl,all on,", "effects-merl,fresnel off,",
    "effects-merl,masking off,", "effects-merl,diffuse off,",
    "effects-lobes,all on,", "effects-lobes,diffuse off,",
    "rgl-bake,64x160,", "batch,tsb_eval,", "batch,tsb_eval_n,", "batch,tsb_eval_soa,",
    "batch,tsb_sample_dir,", "batch,tsb_sample_dir_n,"};

#define HEADER "task,setting,seconds,bytes,max_rel_err,rms_rel_err"

/* ------------------------------------------------------------------ */
/* CSV.                                                                */
/* ------------------------------------------------------------------ */

/* Splits line (modified) at commas into at most max fields; returns the
 * count (more than max: max + 1). */
static int split_fields(char *line, char **field, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        char *comma = strchr(p, ',');
        if (n == max)
            return max + 1;
        field[n++] = p;
        if (!comma)
            return n;
        *comma = '\0';
        p = comma + 1;
    }
}

/* An empty field, or a number read whole by strtod (inf allowed: a
 * divergent error is a value too; NaN is not). */
static void assert_number_or_empty(const char *text, int integer)
{
    char *end;
    double v;
    if (text[0] == '\0')
        return;
    if (integer) {
        long long n = strtoll(text, &end, 10);
        if (*end != '\0' || n < 0) {
            print_error("'%s' is not a byte count\n", text);
            fail();
        }
        return;
    }
    v = strtod(text, &end);
    if (*end != '\0' || isnan(v) || v < 0) {
        print_error("'%s' is not a non-negative number\n", text);
        fail();
    }
}

static void test_csv_header_and_fields(void **state)
{
    char *copy = strdup(csv_run.out), *line, *save = NULL;
    int rows = 0;
    (void)state;
    assert_ok(&csv_run);
    assert_non_null(copy);
    assert_true(strncmp(copy, HEADER "\n", sizeof HEADER) == 0);
    line = strtok_r(copy, "\n", &save); /* the header */
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        char *f[7] = {NULL, NULL, NULL, NULL, NULL, NULL, NULL};
        int n = split_fields(line, f, 6);
        if (n != 6) {
            print_error("row %d has %d fields\n", rows + 1, n);
            fail();
        }
        assert_true(f[0][0] != '\0'); /* task   */
        assert_true(f[1][0] != '\0'); /* setting */
        assert_true(f[2][0] != '\0'); /* every row is timed */
        assert_number_or_empty(f[2], 0);
        assert_number_or_empty(f[3], 1);
        assert_number_or_empty(f[4], 0);
        assert_number_or_empty(f[5], 0);
        /* The two errors come together or not at all. */
        assert_int_equal(f[4][0] == '\0', f[5][0] == '\0');
        rows++;
    }
    assert_true(rows >= (int)(sizeof quick_rows / sizeof quick_rows[0]));
    free(copy);
}

static void test_csv_tasks_and_settings(void **state)
{
    size_t i;
    char want[64];
    (void)state;
    for (i = 0; i < NTASKS; i++) {
        snprintf(want, sizeof want, "\n%s,", tasks[i]);
        assert_contains(csv_run.out, want);
    }
    for (i = 0; i < sizeof quick_rows / sizeof quick_rows[0]; i++) {
        snprintf(want, sizeof want, "\n%s", quick_rows[i]);
        assert_contains(csv_run.out, want);
    }
    /* --quick stops the lobes at 128 and the albedo at 256. */
    assert_true(strstr(csv_run.out, "\nlobes-size,256,") == NULL);
    assert_true(strstr(csv_run.out, "\nalbedo,512,") == NULL);
    /* Errors where they apply, empty where they do not. */
    assert_contains(csv_run.out, "\nmerl-write,write,");
    assert_true(strstr(csv_run.out, "\nlobes-compression,zip,") != NULL);
}

/* ------------------------------------------------------------------ */
/* The human table.                                                    */
/* ------------------------------------------------------------------ */

static void test_table_and_references(void **state)
{
    size_t i;
    char want[64];
    (void)state;
    assert_ok(&table_run);
    assert_contains(table_run.out, "task ");
    assert_contains(table_run.out, " setting ");
    assert_contains(table_run.out, " seconds ");
    assert_contains(table_run.out, " bytes ");
    assert_contains(table_run.out, " max_rel_err ");
    assert_contains(table_run.out, " rms_rel_err\n");
    assert_contains(table_run.out, "\nreferences:\n");
    assert_contains(table_run.out, "long double paper path");
    assert_contains(table_run.out, "bin mean, 16^3 stratified");
    assert_contains(table_run.out, "seed 1967");
    for (i = 0; i < NTASKS; i++) {
        snprintf(want, sizeof want, "\n%s ", tasks[i]);
        assert_contains(table_run.out, want);
    }
}

/* ------------------------------------------------------------------ */
/* The plot.                                                           */
/* ------------------------------------------------------------------ */

/* A minimal XML check: declaration, then elements that nest and close,
 * one root <svg>, text without a bare '<' or a stray '&'. Counts the
 * <polyline> elements and collects the contents of <text> elements
 * (markup inside them, as <tspan>, is dropped) into texts, one a line. */
static void check_xml(const char *doc, int *polylines, char *texts,
                      size_t texts_len)
{
    char stack[64][32];
    int depth = 0, roots = 0, in_text = 0;
    const char *p = doc;
    size_t tl = 0;

    *polylines = 0;
    texts[0] = '\0';
    assert_true(strncmp(p, "<?xml ", 6) == 0);
    p = strstr(p, "?>");
    assert_non_null(p);
    p += 2;
    while (*p) {
        if (*p == '<') {
            const char *end = strchr(p, '>');
            char name[32];
            size_t n = 0;
            int closing = p[1] == '/';
            const char *q = p + 1 + closing;
            assert_non_null(end);
            while (q < end && (isalnum((unsigned char)*q) || *q == '-' ||
                               *q == ':') && n < sizeof name - 1)
                name[n++] = *q++;
            name[n] = '\0';
            assert_true(n > 0);
            if (closing) {
                assert_true(depth > 0);
                assert_string_equal(stack[depth - 1], name);
                depth--;
                if (strcmp(name, "text") == 0) {
                    in_text = 0;
                    if (tl + 1 < texts_len) {
                        texts[tl++] = '\n';
                        texts[tl] = '\0';
                    }
                }
            } else {
                int empty = end[-1] == '/';
                if (depth == 0) {
                    roots++;
                    assert_string_equal(name, "svg");
                }
                if (strcmp(name, "polyline") == 0)
                    (*polylines)++;
                if (!empty) {
                    assert_true(depth < 64);
                    strcpy(stack[depth++], name);
                    if (strcmp(name, "text") == 0)
                        in_text = 1;
                }
            }
            p = end + 1;
            continue;
        }
        if (*p == '&') {
            static const char *const entities[] = {"&amp;", "&lt;", "&gt;",
                                                   "&quot;", "&apos;"};
            size_t i;
            for (i = 0; i < 5 && strncmp(p, entities[i], strlen(entities[i]));
                 i++)
                ;
            assert_true(i < 5);
        }
        if (*p == '>')
            fail_msg("a bare '>' in text");
        if (in_text && tl + 1 < texts_len) {
            texts[tl++] = *p;
            texts[tl] = '\0';
        }
        if (depth == 0 && !isspace((unsigned char)*p))
            fail_msg("text outside the root element");
        p++;
    }
    assert_int_equal(depth, 0);
    assert_int_equal(roots, 1);
}

static void test_plot_is_wellformed(void **state)
{
    char *doc, *texts, *copy, *line, *save = NULL;
    const char *with_errors[NTASKS];
    size_t n, nerr = 0, i;
    int polylines;
    (void)state;

    assert_ok(&csv_run);
    doc = read_whole(svg, &n);
    texts = malloc(n + 1);
    assert_non_null(texts);
    check_xml(doc, &polylines, texts, n + 1);
    assert_contains(doc, "<svg ");
    assert_contains(doc, "xmlns=\"http://www.w3.org/2000/svg\"");

    /* The tasks with an error in the CSV: one series each. */
    copy = strdup(csv_run.out);
    assert_non_null(copy);
    line = strtok_r(copy, "\n", &save);
    while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
        char *f[7] = {NULL, NULL, NULL, NULL, NULL, NULL, NULL};
        assert_int_equal(split_fields(line, f, 6), 6);
        if (f[4][0] == '\0')
            continue;
        for (i = 0; i < nerr && strcmp(with_errors[i], f[0]) != 0; i++)
            ;
        if (i == nerr) {
            for (i = 0; i < NTASKS && strcmp(tasks[i], f[0]) != 0; i++)
                ;
            assert_true(i < NTASKS);
            with_errors[nerr++] = tasks[i];
        }
    }
    assert_true(nerr >= 9); /* G rho merl x2 lobes x2 albedo effects x2 */
    assert_int_equal(polylines, (int)nerr);
    for (i = 0; i < nerr; i++) {
        /* A legend text starts with the task's name. */
        char want[64];
        snprintf(want, sizeof want, "\n%s", with_errors[i]);
        if (strncmp(texts, with_errors[i], strlen(with_errors[i])) != 0)
            assert_contains(texts, want);
    }
    assert_contains(texts, "seconds\n");
    assert_contains(texts, "max relative error\n");
    free(copy);
    free(texts);
    free(doc);
}

/* ------------------------------------------------------------------ */
/* Files and failures.                                                 */
/* ------------------------------------------------------------------ */

static void test_nothing_left(void **state)
{
    (void)state;
    assert_int_equal(count_entries(tmp), 0); /* the bench's TMPDIR */
    /* dir holds tmp and the plot, no temporary of the plot. */
    assert_int_equal(count_entries(dir), 2);
    assert_true(file_size(svg) > 0);
}

static void test_bad_plot_target(void **state)
{
    char missing[700];
    run_result r;
    (void)state;
    snprintf(missing, sizeof missing, "%s/no/such/dir/p.svg", dir);
    /* Found before the run, not after it. */
    RUN(&r, "bench", "--quick", "--plot", missing);
    assert_failed(&r, 1, "tsbrdf: bench: --plot: cannot write in '");
    run_free(&r);
    RUN(&r, "bench", "--quick", "--plot", dir);
    assert_failed(&r, 1, "Is a directory");
    run_free(&r);
    RUN(&r, "bench", "--plot=");
    assert_failed(&r, 2, "--plot: the file name is empty");
    run_free(&r);
    RUN(&r, "bench", "--csv=yes");
    assert_failed(&r, 2, "--csv takes no value");
    run_free(&r);
    RUN(&r, "bench", "--material", "unobtainium");
    assert_failed(&r, 2, "unknown material 'unobtainium'");
    run_free(&r);
}

/* Standard output a full device (a /dev/full-like node the test makes,
 * never /dev/full itself): exit 1 and exactly one message, naming ENOSPC,
 * not a second one with whatever errno the end of the run left. */
static void test_full_stdout(void **state)
{
    char node[700], sub[700];
    run_opts o;
    run_result r;
    const char *nl;
    (void)state;
    snprintf(node, sizeof node, "%s/full", dir);
    snprintf(sub, sizeof sub, "%s/full-tmp", dir);
    if (mknod(node, S_IFCHR | 0666, makedev(1, 7)) != 0) {
        print_message("[  SKIP    ] mknod refused (%s): needs root\n",
                      strerror(errno));
        return;
    }
    assert_int_equal(mkdir(sub, 0700), 0);
    memset(&o, 0, sizeof o);
    o.tmpdir = sub;
    o.stdout_path = node;
    run_v(&r, &o, ARGS("bench", "--quick", "--repeat", "1", "-q"));
    assert_int_equal(r.status, 1);
    assert_diagnostics(r.err);
    nl = strchr(r.err, '\n');
    assert_non_null(nl);
    assert_true(nl[1] == '\0'); /* one line */
    assert_string_equal(r.err, "tsbrdf: bench: cannot write to standard "
                               "output: No space left on device\n");
    run_free(&r);
    assert_int_equal(count_entries(sub), 0);
    rmdir(sub);
    unlink(node);
}

/* SIGTERM half a second into a full run (which takes tens of seconds):
 * "interrupted", the program ended by SIGTERM (128 + 15), no plot, and
 * the temporary directory removed. */
static void test_signal_cleans_up(void **state)
{
    char sub[700], never[700];
    struct timespec half = {0, 500000000L};
    run_opts o;
    run_result r;
    child c;
    (void)state;
    snprintf(sub, sizeof sub, "%s/sig", dir);
    snprintf(never, sizeof never, "%s/never.svg", dir);
    assert_int_equal(mkdir(sub, 0700), 0);
    memset(&o, 0, sizeof o);
    o.tmpdir = sub;
    c = spawn(ARGS("bench", "--plot", never), &o);
    nanosleep(&half, NULL);
    assert_int_equal(kill(c.pid, SIGTERM), 0);
    collect(&c, NULL, &r);
    assert_int_equal(r.status, 128 + SIGTERM);
    assert_diagnostics(r.err);
    assert_contains(r.err, "tsbrdf: bench: interrupted");
    assert_int_equal(count_entries(sub), 0);
    assert_int_equal(file_size(never), -1);
    run_free(&r);
    rmdir(sub);
}

static void test_help(void **state)
{
    static const char *const words[] = {
        "--csv", "--plot", "--quick", "--repeat", "--threads-list",
        "--supersample-list", "--material", HEADER, "TMPDIR", "SIGINT",
        "long double paper path", "8192"};
    run_result r;
    size_t i;
    (void)state;
    RUN(&r, "bench", "--help");
    assert_ok(&r);
    for (i = 0; i < sizeof words / sizeof words[0]; i++)
        assert_contains(r.out, words[i]);
    for (i = 0; i < NTASKS; i++)
        assert_contains(r.out, tasks[i]);
    run_free(&r);
}

static int group_setup(void **state)
{
    run_opts o;
    (void)state;
    make_temp_dir(dir, sizeof dir, "test-bench");
    snprintf(tmp, sizeof tmp, "%s/tmp", dir);
    snprintf(svg, sizeof svg, "%s/plot.svg", dir);
    if (mkdir(tmp, 0700) != 0)
        return -1;
    memset(&o, 0, sizeof o);
    o.tmpdir = tmp;
    run_v(&csv_run, &o,
          ARGS("bench", "--quick", "--csv", "--plot", svg));
    run_v(&table_run, &o, ARGS("bench", "--quick", "--repeat", "1"));
    return 0;
}

static int group_teardown(void **state)
{
    (void)state;
    run_free(&csv_run);
    run_free(&table_run);
    remove_tree(dir);
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_csv_header_and_fields),
        cmocka_unit_test(test_csv_tasks_and_settings),
        cmocka_unit_test(test_table_and_references),
        cmocka_unit_test(test_plot_is_wellformed),
        cmocka_unit_test(test_nothing_left),
        cmocka_unit_test(test_bad_plot_target),
        cmocka_unit_test(test_signal_cleans_up),
        cmocka_unit_test(test_full_stdout),
        cmocka_unit_test(test_help),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
