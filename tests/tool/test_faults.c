/* test_faults.c - the program under interrupts, disk faults and size limits,
 * from the outside (cli_run.h):
 *   - every catchable terminating signal (SIGHUP, SIGINT, SIGQUIT,
 *     SIGPIPE, SIGTERM, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF,
 *     SIGXCPU, SIGXFSZ) in the middle of bake, lobes, slice and bench
 *     --plot, with and without an existing output: "interrupted", the
 *     process ended by that signal (128 + N), no temporary left, an
 *     existing file byte for byte as it was, no partial new file; a
 *     signal ignored at the start stays ignored; a reader of stderr that
 *     goes away (SIGPIPE, or EPIPE with SIGPIPE ignored);
 *   - closed descriptors 0, 1, 2 (2>&-, >&-, 0<&-): a run that cannot
 *     write its progress or output fails with status 1 and leaves
 *     nothing; with -q it succeeds;
 *   - threads that cannot be created (RLIMIT_AS, 32 stacks of 16 MiB):
 *     never libgomp's own exit, no temporary left;
 *   - a full disk (a 4 MiB tmpfs), a file-size limit (RLIMIT_FSIZE), a
 *     read-only file system, a path under a regular file, and /dev/full as
 *     the output: exit status 1, a message that says why, nothing left,
 *     the old file unchanged, /dev/full still a device;
 *   - bounds: every size and count option has a maximum that its --help
 *     names, and one past it (or a huge value) is a usage error naming the
 *     maximum, refused before anything large is allocated: the program
 *     runs under RLIMIT_AS = 512 MiB, where a 16384^2 image (4 GiB) or a
 *     1024-part file could not even be allocated;
 *   - peak memory: the MERL bake and a 90-part 256 x 256 FLOAT lobe file
 *     stay within twice the size of the file they write (ru_maxrss); a
 *     compressed lobe or slice file, at any --threads (up to 1024, more
 *     threads than units of work), within twice its size or 64 MiB,
 *     whichever is larger.
 * The tests run as root in CI; where mount(2) is refused (EPERM in some
 * sandboxes) the tmpfs cases are skipped with a message, never passed.
 * Under $TSB_CLI_WRAPPER (valgrind) or AddressSanitizer the address-space
 * limit and the memory figures would measure the tool, not the program:
 * those parts are skipped, with a message. */
#include "cli_run.h"

#include "tsb_files.h"

#include <tsbrdf.h>

#include <ctype.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <time.h>
#ifdef __linux__
#include <sys/mount.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define TSB_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TSB_ASAN 1
#endif
#endif
#ifndef TSB_ASAN
#define TSB_ASAN 0
#endif

#define MIB ((rlim_t)1 << 20)
#define AS_LIMIT (512 * MIB) /* far below a 16384^2 RGBA image (4 GiB) */

typedef struct fixture {
    char dir[512];  /* a fresh directory for the run's files          */
    char out[600];  /* dir/out.binary                                    */
    char mnt[600];  /* dir/mnt while a tmpfs is mounted there, else "" */
} fixture;

static int setup(void **state)
{
    fixture *f = calloc(1, sizeof *f);
    if (!f) return -1;
    make_temp_dir(f->dir, sizeof f->dir, "test-faults");
    snprintf(f->out, sizeof f->out, "%s/out.binary", f->dir);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fixture *f = *state;
#ifdef __linux__
    if (f->mnt[0]) umount2(f->mnt, MNT_DETACH);
#endif
    remove_tree(f->dir);
    free(f);
    return 0;
}

/* ------------------------------------------------------------------ */
/* Files: content digests, temporaries, waiting for one to appear.     */
/* ------------------------------------------------------------------ */

/* A file's size and FNV-1a 64 hash of its content ({-1, 0}: absent). */
typedef struct digest {
    long long size;
    uint64_t hash;
} digest;

static digest digest_of(const char *path)
{
    digest d = {-1, 0};
    FILE *fp = fopen(path, "rb");
    unsigned char buf[65536];
    size_t n;

    if (!fp) return d;
    d.size = 0;
    d.hash = 14695981039346656037ull;
    while ((n = fread(buf, 1, sizeof buf, fp)) > 0) {
        for (size_t i = 0; i < n; i++)
            d.hash = (d.hash ^ buf[i]) * 1099511628211ull;
        d.size += (long long)n;
    }
    fclose(fp);
    return d;
}

static void assert_same_file(const char *path, digest before)
{
    digest now = digest_of(path);
    if (now.size != before.size || now.hash != before.hash) {
        print_error("'%s' changed: %lld bytes (hash %016llx), was %lld "
                    "(%016llx)\n", path, now.size,
                    (unsigned long long)now.hash, before.size,
                    (unsigned long long)before.hash);
        fail();
    }
}

/* Entries of dir whose name contains needle (-1: no such directory). */
static int count_named(const char *dir, const char *needle)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;

    if (!d) return -1;
    while ((e = readdir(d)) != NULL)
        if (strstr(e->d_name, needle)) n++;
    closedir(d);
    return n;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_ms(long ms)
{
    struct timespec t = {ms / 1000, (ms % 1000) * 1000000L};
    while (nanosleep(&t, &t) != 0 && errno == EINTR) {}
}

/* Waits until an entry of dir contains needle: 1, or 0 after timeout_s. */
static int wait_for_entry(const char *dir, const char *needle,
                          double timeout_s)
{
    double end = now_s() + timeout_s;
    while (now_s() < end) {
        if (count_named(dir, needle) > 0) return 1;
        sleep_ms(2);
    }
    return 0;
}

static void write_text(const char *path, const char *text)
{
    write_file(path, text, strlen(text));
}

/* "a,b,c,...": n numbers from start by step (%.17g), to be freed. */
static char *number_list(int n, double start, double step)
{
    char *s = malloc((size_t)n * 26 + 1), *p = s;
    assert_non_null(s);
    *p = '\0';
    for (int i = 0; i < n; i++)
        p += sprintf(p, "%s%.17g", i ? "," : "", start + step * i);
    return s;
}

/* ------------------------------------------------------------------ */
/* Running the program under resource limits.                          */
/* ------------------------------------------------------------------ */

/* The address-space limit is meaningful only for the program itself:
 * valgrind and ASan reserve far more than 512 MiB of their own. */
static rlim_t as_limit(void)
{
    static int told = 0;
    const char *w = getenv("TSB_CLI_WRAPPER");
    if (!TSB_ASAN && !(w && *w)) return AS_LIMIT;
    if (!told) {
        print_message("[  NOTE    ] under %s the program runs without "
                      "RLIMIT_AS: the checks still run, the proof that "
                      "nothing large is allocated first does not\n",
                      TSB_ASAN ? "AddressSanitizer" : "TSB_CLI_WRAPPER");
        told = 1;
    }
    return 0;
}

typedef struct limits {
    rlim_t as;     /* soft RLIMIT_AS of the program, 0: as ours     */
    rlim_t fsize;  /* soft RLIMIT_FSIZE, 0: as ours                 */
    int xfsz;      /* SIGXFSZ: 0 as ours, 1 ignored, 2 the default  */
} limits;

static void set_soft(int resource, rlim_t value, struct rlimit *old)
{
    struct rlimit lim;
    assert_int_equal(getrlimit(resource, old), 0);
    if (!value) return;
    lim = *old;
    lim.rlim_cur = lim.rlim_max == RLIM_INFINITY || value < lim.rlim_max
                       ? value : lim.rlim_max;
    assert_int_equal(setrlimit(resource, &lim), 0);
}

/* spawn() with the limits: a child inherits soft limits and an ignored
 * signal across exec, so they are set here around the fork (nothing is
 * allocated or written in between) and put back. */
static child spawn_limited(const char *const *args, const run_opts *o,
                           const limits *l)
{
    struct rlimit old_as, old_fsize;
    struct sigaction old_sa, sa;
    child c;

    set_soft(RLIMIT_AS, l->as, &old_as);
    set_soft(RLIMIT_FSIZE, l->fsize, &old_fsize);
    assert_int_equal(sigaction(SIGXFSZ, NULL, &old_sa), 0);
    if (l->xfsz) {
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = l->xfsz == 1 ? SIG_IGN : SIG_DFL;
        sigemptyset(&sa.sa_mask);
        assert_int_equal(sigaction(SIGXFSZ, &sa, NULL), 0);
    }
    c = spawn(args, o);
    sigaction(SIGXFSZ, &old_sa, NULL);
    setrlimit(RLIMIT_FSIZE, &old_fsize);
    setrlimit(RLIMIT_AS, &old_as);
    return c;
}

static void run_limited(run_result *r, const run_opts *o, const limits *l,
                        const char *const *args)
{
    child c = spawn_limited(args, o, l);
    collect(&c, o ? o->input : NULL, r);
}

/* ------------------------------------------------------------------ */
/* Mounting a small tmpfs (root only).                                 */
/* ------------------------------------------------------------------ */

/* Mounts a tmpfs of the given size on dir/mnt, or skips the test saying
 * why. */
static void mount_tmpfs(fixture *f, const char *options)
{
#ifdef __linux__
    snprintf(f->mnt, sizeof f->mnt, "%s/mnt", f->dir);
    assert_int_equal(mkdir(f->mnt, 0755), 0);
    if (mount("tmpfs", f->mnt, "tmpfs", 0, options) == 0) return;
    print_message("[  SKIP    ] cannot mount a tmpfs (%s) on '%s': %s; this "
                  "case needs root and mount(2)\n", options, f->mnt,
                  strerror(errno));
    rmdir(f->mnt);
    f->mnt[0] = '\0';
#else
    (void)f;
    (void)options;
    print_message("[  SKIP    ] tmpfs cases need Linux\n");
#endif
    skip();
}

/* Free blocks of the file system holding path. */
static unsigned long long free_blocks(const char *path)
{
    struct statvfs sv;
    assert_int_equal(statvfs(path, &sv), 0);
    return (unsigned long long)sv.f_bfree;
}

/* ------------------------------------------------------------------ */
/* Interrupts.                                                          */
/* ------------------------------------------------------------------ */

/* A small but real output of cmd at path, made by the program. */
static void make_existing(const char *cmd, const char *path)
{
    run_result r;
    if (strcmp(cmd, "bake") == 0)
        RUN(&r, "bake", "--format", "merl", "-o", path, "--c", "5");
    else if (strcmp(cmd, "lobes") == 0)
        RUN(&r, "lobes", "-o", path, "--size", "8", "--psi", "30");
    else
        RUN(&r, "slice", "-o", path, "--size", "8");
    assert_ok(&r);
    run_free(&r);
}

/* Every catchable signal whose default action ends the process: each
 * must remove what the run made and end it by the same signal. */
static const int end_signals[] = {
    SIGHUP,  SIGINT,  SIGQUIT,   SIGPIPE, SIGTERM, SIGUSR1,
    SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ,
};
#define END_SIGNALS (int)(sizeof end_signals / sizeof end_signals[0])

/* The status of a run ended by sig, with what it wrote on stderr. */
static void assert_ended_by(const run_result *r, int sig, const char *needle)
{
    if (r->status != 128 + sig) {
        print_error("exit status %d, expected %d (signal %d, %s); "
                    "stderr:\n%s\n", r->status, 128 + sig, sig,
                    strsignal(sig), r->err);
        fail();
    }
    assert_diagnostics(r->err);
    assert_contains(r->err, needle);
}

/* Starts cmd (its arguments write f->out), waits until its temporary is
 * there, so that the handlers are in place and the file half written,
 * sends sig 100 ms later and checks what is left: the process ended by
 * sig (128 + sig) after "interrupted", no temporary, an existing file
 * byte for byte as it was. Every run takes seconds, so it cannot have
 * finished. */
static void interrupt_case(fixture *f, const char *cmd,
                           const char *const *args, int sig, int existing)
{
    digest before = {-1, 0};
    char needle[64];
    run_result r;
    child c;
    int seen;

    remove(f->out);
    if (existing) {
        make_existing(cmd, f->out);
        before = digest_of(f->out);
        assert_true(before.size > 0);
    }
    c = spawn(args, NULL);
    seen = wait_for_entry(f->dir, ".tmp.", 20.0);
    sleep_ms(100);
    kill(c.pid, sig);
    collect(&c, NULL, &r);
    if (!seen) {
        print_error("%s never made its temporary (status %d):\n%s\n", cmd,
                    r.status, r.err);
        fail();
    }
    snprintf(needle, sizeof needle, "tsbrdf: %s: interrupted", cmd);
    assert_ended_by(&r, sig, needle);
    assert_string_equal(r.out, "");
    assert_int_equal(count_named(f->dir, ".tmp."), 0);
    assert_int_equal(count_entries(f->dir), existing ? 1 : 0);
    if (existing) assert_same_file(f->out, before);
    run_free(&r);
}

static void interrupt_bake(void **state, int sig, int existing)
{
    fixture *f = *state;
    interrupt_case(f, "bake",
                   ARGS("bake", "--supersample", "8", "-o", f->out), sig,
                   existing);
}

static void interrupt_lobes(void **state, int sig, int existing)
{
    fixture *f = *state;
    char *psi = number_list(90, 0, 1);
    interrupt_case(f, "lobes",
                   ARGS("lobes", "-o", f->out, "--psi", psi, "--size",
                        "1024", "--compression", "piz"),
                   sig, existing);
    free(psi);
}

static void interrupt_slice(void **state, int sig, int existing)
{
    fixture *f = *state;
    char *phi = number_list(19, 0, 10);
    interrupt_case(f, "slice",
                   ARGS("slice", "-o", f->out, "--phi-d", phi, "--size",
                        "2048"),
                   sig, existing);
    free(phi);
}

static void test_bake_sigint_existing(void **s) { interrupt_bake(s, SIGINT, 1); }
static void test_bake_sigint_new(void **s) { interrupt_bake(s, SIGINT, 0); }
static void test_bake_sigterm_existing(void **s) { interrupt_bake(s, SIGTERM, 1); }
static void test_bake_sigterm_new(void **s) { interrupt_bake(s, SIGTERM, 0); }
static void test_lobes_sigint_existing(void **s) { interrupt_lobes(s, SIGINT, 1); }
static void test_lobes_sigint_new(void **s) { interrupt_lobes(s, SIGINT, 0); }
static void test_lobes_sigterm_existing(void **s) { interrupt_lobes(s, SIGTERM, 1); }
static void test_lobes_sigterm_new(void **s) { interrupt_lobes(s, SIGTERM, 0); }
static void test_slice_sigint_existing(void **s) { interrupt_slice(s, SIGINT, 1); }
static void test_slice_sigint_new(void **s) { interrupt_slice(s, SIGINT, 0); }
static void test_slice_sigterm_existing(void **s) { interrupt_slice(s, SIGTERM, 1); }
static void test_slice_sigterm_new(void **s) { interrupt_slice(s, SIGTERM, 0); }

/* The other signals, each with an existing target for one command and a
 * new one for the next (SIGINT and SIGTERM have both above), so every
 * signal meets both cases and every command all signals. */
static void signal_sweep(void **state, int which)
{
    for (int i = 0; i < END_SIGNALS; i++) {
        int sig = end_signals[i], existing = (i + which) % 2;
        if (sig == SIGINT || sig == SIGTERM) continue;
        if (which == 0) interrupt_bake(state, sig, existing);
        else if (which == 1) interrupt_lobes(state, sig, existing);
        else interrupt_slice(state, sig, existing);
    }
}

static void test_bake_every_signal(void **s) { signal_sweep(s, 0); }
static void test_lobes_every_signal(void **s) { signal_sweep(s, 1); }
static void test_slice_every_signal(void **s) { signal_sweep(s, 2); }

/* A signal ignored when the program starts (nohup) stays ignored: the
 * run goes on to its complete file. */
static void test_ignored_signal_stays_ignored(void **state)
{
    fixture *f = *state;
    struct sigaction ign, old;
    run_result r;
    child c;
    double *table = NULL;

    memset(&ign, 0, sizeof ign);
    ign.sa_handler = SIG_IGN;
    sigemptyset(&ign.sa_mask);
    assert_int_equal(sigaction(SIGHUP, &ign, &old), 0);
    c = spawn(ARGS("bake", "--supersample", "2", "-o", f->out), NULL);
    sigaction(SIGHUP, &old, NULL);
    assert_true(wait_for_entry(f->dir, ".tmp.", 20.0));
    kill(c.pid, SIGHUP);
    collect(&c, NULL, &r);
    assert_ok(&r);
    assert_int_equal(tsb_merl_read(f->out, &table, NULL), TSB_OK);
    tsb_free(table);
    run_free(&r);
}

/* SIGPIPE as it comes, 'tsbrdf lobes --progress ... 2>&1 | head -1': the
 * reader of standard error goes away after the first progress line. With
 * SIGPIPE at its default the program ends by it, with SIGPIPE ignored
 * the write fails with EPIPE and the run with status 1; either way no
 * temporary, and an existing file unchanged. */
static void closed_pipe_case(fixture *f, int ignored, int existing)
{
    char *psi = number_list(90, 0, 1);
    run_opts o = {NULL, NULL, NULL, 0, ignored};
    digest before = {-1, 0};
    char buf[256];
    run_result r;
    child c;
    ssize_t k;

    remove(f->out);
    if (existing) {
        make_existing("lobes", f->out);
        before = digest_of(f->out);
    }
    setenv("TSB_PROGRESS_DELAY", "0", 1);
    c = spawn(ARGS("lobes", "--psi", psi, "--size", "512", "--progress",
                   "-o", f->out),
              &o);
    unsetenv("TSB_PROGRESS_DELAY");
    do k = read(c.err, buf, sizeof buf);
    while (k < 0 && errno == EINTR);
    assert_true(k > 0); /* the first progress line */
    close(c.err);
    c.err = -1;
    collect(&c, NULL, &r);
    if (ignored) {
        assert_int_equal(r.status, 1);
    } else if (r.status != 128 + SIGPIPE) {
        print_error("status %d, expected %d\n", r.status, 128 + SIGPIPE);
        fail();
    }
    assert_string_equal(r.out, "");
    assert_int_equal(count_named(f->dir, ".tmp."), 0);
    assert_int_equal(count_entries(f->dir), existing ? 1 : 0);
    if (existing) assert_same_file(f->out, before);
    run_free(&r);
    free(psi);
}

static void test_closed_pipe_sigpipe(void **state)
{
    closed_pipe_case(*state, 0, 0);
    closed_pipe_case(*state, 0, 1);
}

static void test_closed_pipe_sigpipe_ignored(void **state)
{
    closed_pipe_case(*state, 1, 1);
    closed_pipe_case(*state, 1, 0);
}

/* bench --plot: its private directory (under TMPDIR) is removed and the
 * plot, written only at the end, keeps its old content. */
static void interrupt_bench(void **state, int sig)
{
    fixture *f = *state;
    char tmp[640], plot[640];
    run_opts o = {NULL, tmp, NULL, 0, 0};
    digest before;
    run_result r;
    child c;
    int seen;

    snprintf(tmp, sizeof tmp, "%s/tmp", f->dir);
    snprintf(plot, sizeof plot, "%s/plot.svg", f->dir);
    assert_int_equal(mkdir(tmp, 0755), 0);
    write_text(plot, "<svg>an older plot</svg>\n");
    before = digest_of(plot);
    c = spawn(ARGS("bench", "--repeat", "1", "--plot", plot), &o);
    seen = wait_for_entry(tmp, "tsbrdf-bench.", 20.0);
    sleep_ms(100);
    kill(c.pid, sig);
    collect(&c, NULL, &r);
    assert_true(seen);
    assert_ended_by(&r, sig, "tsbrdf: bench: interrupted");
    assert_int_equal(count_entries(tmp), 0);
    assert_int_equal(count_entries(f->dir), 2); /* tmp, plot.svg */
    assert_same_file(plot, before);
    run_free(&r);
}

static void test_bench_sigint(void **s) { interrupt_bench(s, SIGINT); }
static void test_bench_sigterm(void **s) { interrupt_bench(s, SIGTERM); }
static void test_bench_sighup(void **s) { interrupt_bench(s, SIGHUP); }
static void test_bench_sigusr1(void **s) { interrupt_bench(s, SIGUSR1); }
static void test_bench_sigxcpu(void **s) { interrupt_bench(s, SIGXCPU); }

/* ------------------------------------------------------------------ */
/* Closed standard descriptors.                                         */
/* ------------------------------------------------------------------ */

/* 'tsbrdf CMD --progress ... 2>&-' (progress shown at once): the
 * progress cannot be written, so the run fails, status 1 and silently
 * (no stderr to say it on), with nothing left; before the fix the
 * progress lines could land in the output file itself. With -q nothing
 * is written to stderr, and the run succeeds. */
static void closed_stderr_case(fixture *f, const char *const *args,
                               int quiet)
{
    run_opts o = {NULL, NULL, NULL, 1 << 2, 0};
    run_result r;

    remove(f->out);
    setenv("TSB_PROGRESS_DELAY", "0", 1);
    run_v(&r, &o, args);
    unsetenv("TSB_PROGRESS_DELAY");
    if (quiet) {
        assert_int_equal(r.status, 0);
        assert_int_equal(count_entries(f->dir), 1);
    } else {
        if (r.status != 1) {
            print_error("'%s' with stderr closed: status %d, expected 1\n",
                        args[0], r.status);
            fail();
        }
        assert_int_equal(count_entries(f->dir), 0);
    }
    assert_string_equal(r.out, "");
    assert_string_equal(r.err, "");
    run_free(&r);
}

static void test_closed_stderr(void **state)
{
    fixture *f = *state;
    double *table = NULL;

    closed_stderr_case(f, ARGS("bake", "--supersample", "2", "--progress",
                               "-o", f->out), 0);
    closed_stderr_case(f, ARGS("lobes", "--size", "64", "--progress", "-o",
                               f->out), 0);
    closed_stderr_case(f, ARGS("slice", "--size", "64", "--progress", "-o",
                               f->out), 0);
    /* plot has no progress; -v writes to stderr */
    closed_stderr_case(f, ARGS("plot", "-v", "--figure", "rho", "-o",
                               f->out), 0);
    closed_stderr_case(f, ARGS("bake", "-q", "--supersample", "2",
                               "--progress", "-o", f->out), 1);
    assert_int_equal(tsb_merl_read(f->out, &table, NULL), TSB_OK);
    tsb_free(table);
    closed_stderr_case(f, ARGS("lobes", "-q", "--size", "64", "--progress",
                               "-o", f->out), 1);
}

/* eval >&-: its values cannot be written (status 1, said on stderr);
 * eval 0<&-: standard input cannot be read, said so. */
static void test_closed_stdout_stdin(void **state)
{
    run_opts out_closed = {NULL, NULL, NULL, 1 << 1, 0};
    run_opts in_closed = {NULL, NULL, NULL, 1 << 0, 0};
    run_result r;
    (void)state;

    run_v(&r, &out_closed, ARGS("eval", "10", "20", "30"));
    assert_failed(&r, 1, "cannot write to standard output");
    run_free(&r);
    run_v(&r, &out_closed, ARGS("materials"));
    assert_failed(&r, 1, "cannot write to standard output");
    run_free(&r);
    run_v(&r, &in_closed, ARGS("eval"));
    assert_failed(&r, 1, "cannot read standard input: Bad file descriptor");
    run_free(&r);
}

#ifndef TSB_HAVE_OPENMP
#define TSB_HAVE_OPENMP 0
#endif

/* ------------------------------------------------------------------ */
/* Threads that cannot be created.                                      */
/* ------------------------------------------------------------------ */

/* (ulimit -v 200000; OMP_STACKSIZE=16M tsbrdf bake --threads 32): 32
 * stacks of 16 MiB do not fit in 200 MB. libgomp would print its own
 * "Thread creation failed" and exit, leaving the temporary; the program
 * instead runs with the threads it can make (-v says how many), or fails
 * like any other lack of memory. */
static void thread_limit_case(fixture *f, const char *cmd,
                              const char *const *args)
{
    const limits l = {200000 * (rlim_t)1024, 0, 0};
    run_result r;

    remove(f->out);
    setenv("OMP_STACKSIZE", "16M", 1);
    run_limited(&r, NULL, &l, args);
    unsetenv("OMP_STACKSIZE");
    if (strstr(r.err, "libgomp")) {
        print_error("%s: libgomp's own message:\n%s\n", cmd, r.err);
        fail();
    }
    assert_int_equal(count_named(f->dir, ".tmp."), 0);
#if !TSB_HAVE_OPENMP
    /* a build without OpenMP runs on one thread whatever --threads says:
     * nothing to create, so it just works */
    assert_int_equal(r.status, 0);
    assert_int_equal(count_entries(f->dir), 1);
    run_free(&r);
    return;
#endif
    if (r.status == 0) {
        assert_contains(r.err, "threads: only ");
        assert_int_equal(count_entries(f->dir), 1);
    } else {
        assert_failed(&r, 1, "out of memory");
        assert_int_equal(count_entries(f->dir), 0);
    }
    run_free(&r);
}

static void test_thread_creation_fails(void **state)
{
    fixture *f = *state;
    double *table = NULL;

    if (!as_limit()) skip();
    thread_limit_case(f, "bake",
                      ARGS("bake", "-v", "--threads", "32", "-o", f->out));
    if (file_size(f->out) >= 0) {
        assert_int_equal(tsb_merl_read(f->out, &table, NULL), TSB_OK);
        tsb_free(table);
    }
    thread_limit_case(f, "lobes",
                      ARGS("lobes", "-v", "--threads", "64", "--size", "64",
                           "-o", f->out));
}

/* ------------------------------------------------------------------ */
/* Disk faults.                                                         */
/* ------------------------------------------------------------------ */

/* A run that must fail with status 1 and a message naming target (the
 * path given) and containing why, leaving dir with exactly `keep` (an existing file,
 * unchanged; NULL: nothing) and no temporary. */
static void fault_case(const char *dir, const char *keep, const limits *l,
                       const char *target, const char *why,
                       const char *const *args)
{
    digest before = {-1, 0};
    run_result r;

    if (keep) before = digest_of(keep);
    run_limited(&r, NULL, l, args);
    assert_failed(&r, 1, why);
    assert_contains(r.err, target);
    assert_int_equal(count_named(dir, ".tmp."), 0);
    assert_int_equal(count_entries(dir), keep ? 1 : 0);
    if (keep) assert_same_file(keep, before);
    run_free(&r);
}

static const limits no_limits = {0, 0, 0};

/* A 4 MiB tmpfs: none of the files fit (35 MB table, 64 MB lobes and
 * slices). The old file survives, and the space comes back. */
static void full_disk(void **state, const char *cmd, int replace)
{
    fixture *f = *state;
    char old[700], target[700];
    unsigned long long before;

    mount_tmpfs(f, "size=4m");
    snprintf(old, sizeof old, "%s/old", f->mnt);
    snprintf(target, sizeof target, "%s/%s", f->mnt, replace ? "old" : "new");
    write_text(old, "a small file that was there before\n");
    before = free_blocks(f->mnt);
    if (strcmp(cmd, "bake") == 0)
        fault_case(f->mnt, old, &no_limits, target, "No space left on device",
                   ARGS("bake", "--format", "merl", "-o", target));
    else if (strcmp(cmd, "lobes") == 0)
        fault_case(f->mnt, old, &no_limits, target, "No space left on device",
                   ARGS("lobes", "-o", target, "--size", "1024"));
    else
        fault_case(f->mnt, old, &no_limits, target, "No space left on device",
                   ARGS("slice", "-o", target, "--size", "2048",
                        "--phi-d", "0,90"));
    assert_true(free_blocks(f->mnt) == before);
}

static void test_full_disk_bake_replace(void **s) { full_disk(s, "bake", 1); }
static void test_full_disk_bake_new(void **s) { full_disk(s, "bake", 0); }
static void test_full_disk_lobes(void **s) { full_disk(s, "lobes", 0); }
static void test_full_disk_slice(void **s) { full_disk(s, "slice", 1); }

/* bench with TMPDIR on the full tmpfs: its table does not fit; its
 * directory goes, and a plot that was there stays. */
static void test_full_disk_bench(void **state)
{
    fixture *f = *state;
    char plot[700];
    run_opts o = {NULL, NULL, NULL, 0, 0};
    digest before;
    run_result r;

    mount_tmpfs(f, "size=4m");
    o.tmpdir = f->mnt;
    snprintf(plot, sizeof plot, "%s/plot.svg", f->mnt);
    write_text(plot, "<svg>an older plot</svg>\n");
    before = digest_of(plot);
    run_v(&r, &o, ARGS("bench", "--quick", "--plot", plot));
    assert_int_equal(r.status, 1);
    assert_diagnostics(r.err);
    assert_contains(r.err, "No space left on device");
    assert_int_equal(count_entries(f->mnt), 1);
    assert_same_file(plot, before);
    run_free(&r);
}

/* A write that fails for another reason: the file-size limit (ulimit -f,
 * 1 MiB) with SIGXFSZ ignored, so the write returns EFBIG. */
static void test_file_size_limit(void **state)
{
    fixture *f = *state;
    const limits l = {0, MIB, 1};
    char *psi = number_list(4, 10, 20);

    make_existing("bake", f->out);
    fault_case(f->dir, f->out, &l, f->out, "File too large",
               ARGS("bake", "--format", "merl", "-o", f->out));
    remove(f->out);
    make_existing("lobes", f->out);
    fault_case(f->dir, f->out, &l, f->out, "File too large",
               ARGS("lobes", "-o", f->out, "--size", "1024", "--psi", psi));
    fault_case(f->dir, f->out, &l, f->out, "File too large",
               ARGS("slice", "-o", f->out, "--size", "1024"));
    free(psi);
}

/* The same limit with SIGXFSZ at its default action, as after 'ulimit -f'
 * in a shell: the signal would kill the program in the middle of its
 * write and leave the temporary behind, unless the program ignores it and
 * lets the write fail with EFBIG. */
static void test_file_size_limit_default_sigxfsz(void **state)
{
    fixture *f = *state;
    const limits l = {0, MIB, 2};

    make_existing("bake", f->out);
    fault_case(f->dir, f->out, &l, f->out, "File too large",
               ARGS("bake", "--format", "merl", "-o", f->out));
    remove(f->out);
    fault_case(f->dir, NULL, &l, f->out, "File too large",
               ARGS("lobes", "-o", f->out, "--size", "1024"));
}

/* A read-only file system (the tmpfs remounted read-only): root cannot be
 * kept out of a directory by its permissions, but EROFS stops root too. */
static void test_read_only_filesystem(void **state)
{
    fixture *f = *state;
    char old[700], target[700];

    mount_tmpfs(f, "size=4m");
    snprintf(old, sizeof old, "%s/old", f->mnt);
    snprintf(target, sizeof target, "%s/new", f->mnt);
    write_text(old, "a small file that was there before\n");
#ifdef __linux__
    assert_int_equal(mount("tmpfs", f->mnt, "tmpfs", MS_REMOUNT | MS_RDONLY,
                           "size=4m"), 0);
#endif
    fault_case(f->mnt, old, &no_limits, old, "Read-only file system",
               ARGS("bake", "--format", "merl", "-o", old));
    fault_case(f->mnt, old, &no_limits, target, "Read-only file system",
               ARGS("lobes", "-o", target));
    fault_case(f->mnt, old, &no_limits, target, "Read-only file system",
               ARGS("slice", "-o", target));
}

/* A path under a regular file (ENOTDIR), which stops root as well. */
static void test_path_under_a_file(void **state)
{
    fixture *f = *state;
    char target[700];

    write_text(f->out, "a regular file\n");
    snprintf(target, sizeof target, "%s/x", f->out);
    fault_case(f->dir, f->out, &no_limits, target, "Not a directory",
               ARGS("bake", "--format", "merl", "-o", target));
    fault_case(f->dir, f->out, &no_limits, target, "Not a directory",
               ARGS("lobes", "-o", target));
    fault_case(f->dir, f->out, &no_limits, target, "Not a directory",
               ARGS("slice", "-o", target));
}

/* /dev/full as the output: the program must refuse it rather than rename
 * a regular file over the device (as root it could), and say so. */
static void dev_full_case(const char *why, const char *const *args)
{
    struct stat after;
    run_result r;

    run_v(&r, NULL, args);
    assert_failed(&r, 1, "'/dev/full'");
    assert_contains(r.err, why);
    assert_int_equal(stat("/dev/full", &after), 0);
    assert_true(S_ISCHR(after.st_mode));
    assert_int_equal(count_named("/dev", "full.tmp."), 0);
    run_free(&r);
}

static void test_dev_full(void **state)
{
    struct stat st;
    dev_t rdev;

    (void)state;
    if (stat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) {
        print_message("[  SKIP    ] no /dev/full character device here\n");
        skip();
    }
    rdev = st.st_rdev;
    dev_full_case("not a regular file", ARGS("bake", "--format", "merl", "-o", "/dev/full"));
    dev_full_case("not a regular file", ARGS("lobes", "-o", "/dev/full"));
    dev_full_case("not a regular file", ARGS("slice", "-o", "/dev/full"));
    dev_full_case("not a regular file",
                  ARGS("bench", "--quick", "--plot", "/dev/full"));
    dev_full_case("cannot replace '/dev/full'",
                  ARGS("plot", "-o", "/dev/full", "--figure", "rho"));
    assert_int_equal(stat("/dev/full", &st), 0);
    assert_true(S_ISCHR(st.st_mode) && st.st_rdev == rdev);
}

/* ------------------------------------------------------------------ */
/* Bounds.                                                              */
/* ------------------------------------------------------------------ */

/* The help text with every run of blanks and newlines made one space. */
static char *squash(const char *text)
{
    char *s = malloc(strlen(text) + 1), *p = s;
    assert_non_null(s);
    for (; *text; text++) {
        if (isspace((unsigned char)*text)) {
            if (p > s && p[-1] != ' ') *p++ = ' ';
        } else {
            *p++ = *text;
        }
    }
    *p = '\0';
    return s;
}

/* The row of option in a help text (from "  --opt " to the next line that
 * starts an option or a section), squashed; NULL if absent. */
static char *option_row(const char *help, const char *option)
{
    char head[64], *row, *out;
    const char *start, *end;

    snprintf(head, sizeof head, "\n  %s ", option);
    start = strstr(help, head);
    if (!start) return NULL;
    start++;
    for (end = strchr(start, '\n'); end && end[1] == ' ' && end[2] == ' ' &&
                                     end[3] == ' ';
         end = strchr(end + 1, '\n')) {}
    if (!end) end = start + strlen(start);
    row = malloc((size_t)(end - start) + 1);
    assert_non_null(row);
    memcpy(row, start, (size_t)(end - start));
    row[end - start] = '\0';
    out = squash(row);
    free(row);
    return out;
}

/* Where a maximum must be written: "<= MAX" or "to MAX" for a value, one
 * of a few phrasings for the length of a list. */
typedef enum { BOUND_VALUE, BOUND_COUNT, BOUND_ANYWHERE } bound_kind;

typedef struct documented {
    const char *cmd, *option;
    long max;
    bound_kind kind;
} documented;

static int names_max(const char *help, const char *row, long max,
                     bound_kind kind)
{
    static const char *const value_forms[] = {"<= %ld", "to %ld", NULL};
    static const char *const count_forms[] = {
        "at most %ld", "up to %ld", "%ld values", "%ld angles", "%ld parts",
        "%ld items", "%ld numbers", "%ld counts", "%ld levels", "%ld curves",
        NULL};
    const char *const *forms = kind == BOUND_VALUE ? value_forms : count_forms;
    const char *where = kind == BOUND_ANYWHERE ? help : row;
    char text[64];

    for (; where && *forms; forms++) {
        const char *at = where;
        snprintf(text, sizeof text, *forms, max);
        /* The whole number: "to 16" is not in "to 16384". */
        while ((at = strstr(at, text)) != NULL) {
            at += strlen(text);
            if (!isdigit((unsigned char)*at)) return 1;
        }
    }
    return 0;
}

/* Every size or count option's --help row names its maximum, the one the
 * library's header defines where it has one. All missing ones are listed
 * before the test fails. */
static void test_bounds_documented(void **state)
{
    static const documented cases[] = {
        {"bake", "--supersample", TSB_MAX_SUPERSAMPLE, BOUND_VALUE},
        {"bake", "--threads", TSB_MAX_THREADS, BOUND_VALUE},
        {"lobes", "--size", TSB_EXR_MAX_SIZE, BOUND_VALUE},
        {"lobes", "--threads", TSB_MAX_THREADS, BOUND_VALUE},
        {"lobes", "--psi", TSB_EXR_MAX_PARTS, BOUND_COUNT},
        {"slice", "--size", TSB_EXR_MAX_SIZE, BOUND_VALUE},
        {"slice", "--threads", TSB_MAX_THREADS, BOUND_VALUE},
        {"slice", "--phi-d", TSB_EXR_MAX_PARTS, BOUND_COUNT},
        {"albedo", "--samples", TSB_ALBEDO_MAX_SAMPLES, BOUND_VALUE},
        {"albedo", "--psi", 1024, BOUND_COUNT},
        {"bench", "--repeat", 1000, BOUND_VALUE},
        {"bench", "--threads-list", TSB_MAX_THREADS, BOUND_VALUE},
        {"bench", "--threads-list", 16, BOUND_COUNT},
        {"bench", "--supersample-list", TSB_MAX_SUPERSAMPLE, BOUND_VALUE},
        {"bench", "--supersample-list", 16, BOUND_COUNT},
        {"plot", "--psi", 20, BOUND_ANYWHERE},
        {"plot", "--phi", 20, BOUND_ANYWHERE},
    };
    int missing = 0;

    (void)state;
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const documented *c = &cases[i];
        run_result r;
        char *row, *help;

        RUN(&r, c->cmd, "--help");
        assert_ok(&r);
        row = option_row(r.out, c->option);
        help = squash(r.out);
        if (!row) {
            print_error("tsbrdf %s --help has no row for %s\n", c->cmd,
                        c->option);
            missing++;
        } else if (!names_max(help, row, c->max, c->kind)) {
            print_error("tsbrdf %s --help: %s does not name its maximum "
                        "%s%ld: \"%s\"\n", c->cmd, c->option,
                        c->kind == BOUND_VALUE ? "value " : "count ", c->max,
                        row);
            missing++;
        }
        free(row);
        free(help);
        run_free(&r);
    }
    assert_int_equal(missing, 0);
}

/* One bad value: a usage error naming the maximum, before anything is
 * written or allocated (RLIMIT_AS), the directory left empty. */
static void refused(fixture *f, const char *needle, const char *const *args)
{
    const limits l = {as_limit(), 0, 0};
    run_result r;

    run_limited(&r, NULL, &l, args);
    assert_failed(&r, 2, needle);
    assert_int_equal(count_entries(f->dir), 0);
    run_free(&r);
}

#define HUGE_INT "99999999999999999999" /* beyond long: strtol's ERANGE */
#define OVER_INT "2147483648"           /* beyond int                   */

/* An integer option, its range, and how its value is written ("%s", or
 * one side of slice's WxH). */
typedef struct int_option {
    const char *cmd, *option;
    long lo, hi;
    const char *format;
} int_option;

/* Each integer option one past its maximum, beyond int and beyond long:
 * "OPTION: VALUE is out of range (must be LO to HI)", cli_int's words. */
static void test_bounds_values(void **state)
{
    static const int_option options[] = {
        {"bake", "--supersample", 1, TSB_MAX_SUPERSAMPLE, "%s"},
        {"bake", "--threads", 1, TSB_MAX_THREADS, "%s"},
        {"lobes", "--size", 1, TSB_EXR_MAX_SIZE, "%s"},
        {"lobes", "--threads", 1, TSB_MAX_THREADS, "%s"},
        {"slice", "--size", 1, TSB_EXR_MAX_SIZE, "%s"},
        {"slice", "--size", 1, TSB_EXR_MAX_SIZE, "%sx16"},
        {"slice", "--size", 1, TSB_EXR_MAX_SIZE, "16x%s"},
        {"slice", "--threads", 1, TSB_MAX_THREADS, "%s"},
        {"albedo", "--samples", 16, TSB_ALBEDO_MAX_SAMPLES, "%s"},
        {"bench", "--repeat", 1, 1000, "%s"},
        {"bench", "--threads-list", 1, TSB_MAX_THREADS, "%s"},
        {"bench", "--supersample-list", 1, TSB_MAX_SUPERSAMPLE, "%s"},
    };
    fixture *f = *state;

    for (size_t i = 0; i < sizeof options / sizeof options[0]; i++) {
        const int_option *o = &options[i];
        char over[32], arg[64], needle[160];
        const char *values[3] = {over, OVER_INT, HUGE_INT};

        snprintf(over, sizeof over, "%ld", o->hi + 1);
        for (int v = 0; v < 3; v++) {
            snprintf(arg, sizeof arg, o->format, values[v]);
            snprintf(needle, sizeof needle,
                     "%s: %s is out of range (must be %ld to %ld)",
                     o->option, values[v], o->lo, o->hi);
            refused(f, needle, ARGS(o->cmd, o->option, arg));
        }
    }
}

/* Lists one value too long: "has more than MAX values". */
static void too_long(fixture *f, const char *cmd, const char *option,
                     int max, double start, double step)
{
    char *list = number_list(max + 1, start, step);
    char needle[64];

    snprintf(needle, sizeof needle, "has more than %d values", max);
    refused(f, needle, ARGS(cmd, option, list));
    free(list);
}

static void test_bounds_lists(void **state)
{
    fixture *f = *state;
    char plot[640];

    too_long(f, "lobes", "--psi", TSB_EXR_MAX_PARTS, 0, 0.08);
    too_long(f, "slice", "--phi-d", TSB_EXR_MAX_PARTS, 0, 0.16);
    too_long(f, "albedo", "--psi", 1024, 0, 0.08);
    too_long(f, "bench", "--threads-list", 16, 1, 1);
    too_long(f, "bench", "--supersample-list", 16, 1, 0);
    too_long(f, "plot", "--psi", 20, 0, 4);
    too_long(f, "plot", "--phi", 20, 0, 8);
    snprintf(plot, sizeof plot, "%s.svg", f->out);
    refused(f, "5 psi times 5 phi is more than 20 curves",
            ARGS("plot", "-o", plot, "--figure", "rho", "--psi",
                 "10,20,30,40,50", "--phi", "0,30,60,90,120"));
}

/* The maxima themselves are accepted, and still nothing large is
 * allocated before the next check: each run stops at a later usage error
 * (or at a missing directory) under the same RLIMIT_AS. */
static void test_bounds_maxima_accepted(void **state)
{
    fixture *f = *state;
    char size[32], wxh[64], threads[32], ss[32], missing[700];
    char *psi = number_list(TSB_EXR_MAX_PARTS, 0, 0.08);
    char *phi = number_list(TSB_EXR_MAX_PARTS, 0, 0.16);
    char *apsi = number_list(1024, 0, 0.08);
    char *tl = number_list(16, TSB_MAX_THREADS, 0);
    char *sl = number_list(16, TSB_MAX_SUPERSAMPLE, 0);
    const limits l = {as_limit(), 0, 0};
    run_result r;

    snprintf(size, sizeof size, "%d", TSB_EXR_MAX_SIZE);
    snprintf(wxh, sizeof wxh, "%dx%d", TSB_EXR_MAX_SIZE, TSB_EXR_MAX_SIZE);
    snprintf(threads, sizeof threads, "%d", TSB_MAX_THREADS);
    snprintf(ss, sizeof ss, "%d", TSB_MAX_SUPERSAMPLE);
    snprintf(missing, sizeof missing, "%s/no/such/dir.exr", f->dir);

    run_limited(&r, NULL, &l,
                ARGS("bake", "--supersample", ss, "--threads", threads));
    assert_failed(&r, 2, "no output file");
    run_free(&r);
    /* The library checks the size, then each angle, before any pixel. */
    run_limited(&r, NULL, &l,
                ARGS("lobes", "-o", f->out, "--size", size, "--threads",
                     threads, "--psi", "95"));
    assert_failed(&r, 2, "--psi: 95 is out of range");
    run_free(&r);
    run_limited(&r, NULL, &l,
                ARGS("slice", "-o", f->out, "--size", wxh, "--phi-d", "181"));
    assert_failed(&r, 2, "--phi-d: 181 is out of range");
    run_free(&r);
    /* 1024 parts of 16384^2 (4 TiB of pixels) stop at the temporary. */
    run_limited(&r, NULL, &l,
                ARGS("lobes", "-o", missing, "--size", size, "--psi", psi));
    assert_failed(&r, 1, "No such file or directory");
    run_free(&r);
    run_limited(&r, NULL, &l,
                ARGS("slice", "-o", missing, "--size", wxh, "--phi-d", phi));
    assert_failed(&r, 1, "No such file or directory");
    run_free(&r);
    run_limited(&r, NULL, &l,
                ARGS("albedo", "--psi", apsi, "--samples", "8192",
                     "--psi", "95"));
    assert_failed(&r, 2, "--psi: 95 is out of range");
    run_free(&r);
    run_limited(&r, NULL, &l,
                ARGS("bench", "--repeat", "1000", "--threads-list", tl,
                     "--supersample-list", sl, "--plot", ""));
    assert_failed(&r, 2, "--plot: the file name is empty");
    run_free(&r);
    assert_int_equal(count_entries(f->dir), 0);
    free(psi);
    free(phi);
    free(apsi);
    free(tl);
    free(sl);
}

/* This process's virtual size in bytes (0 if unknown). */
static rlim_t current_vm(void)
{
    FILE *fp = fopen("/proc/self/status", "r");
    char line[256];
    unsigned long kb = 0;

    if (!fp) return 0;
    while (fgets(line, sizeof line, fp))
        if (sscanf(line, "VmSize: %lu kB", &kb) == 1) break;
    fclose(fp);
    return (rlim_t)kb * 1024;
}

/* The library refuses options past its maxima before it creates or
 * allocates anything (in this process, also under RLIMIT_AS). */
static void test_bounds_library(void **state)
{
    fixture *f = *state;
    const rlim_t vm = current_vm(), as = vm ? as_limit() : 0;
    struct rlimit old;
    tsb_material mat;
    tsb_model m;
    tsb_exr_options eo;
    tsb_bake_options bo;
    tsb_diag d;
    double psi[TSB_EXR_MAX_PARTS + 1], a[3], e[3];
    char want[64];

    assert_int_equal(tsb_preset_material(tsb_preset_find(TSB_DEFAULT_PRESET),
                                         &mat), TSB_OK);
    assert_int_equal(tsb_model_init(&m, &mat, TSB_PATH_VECTOR), TSB_OK);
    for (int i = 0; i <= TSB_EXR_MAX_PARTS; i++) psi[i] = 0.08 * i;
    /* What this process has, plus the limit the program gets. */
    set_soft(RLIMIT_AS, as ? vm + as : 0, &old);

    memset(&eo, 0, sizeof eo);
    eo.width = TSB_EXR_MAX_SIZE + 1;
    assert_int_equal(tsb_lobes_write(&m, psi, 1, &eo, f->out, &d),
                     TSB_ERR_RANGE);
    snprintf(want, sizeof want, "1 to %d", TSB_EXR_MAX_SIZE);
    assert_contains(d.message, want);
    eo.width = 16;
    eo.height = TSB_EXR_MAX_SIZE + 1;
    assert_int_equal(tsb_slices_write(&m, psi, 1, &eo, f->out, &d),
                     TSB_ERR_RANGE);
    assert_contains(d.message, want);
    eo.height = 0;
    eo.threads = TSB_MAX_THREADS + 1;
    assert_int_equal(tsb_lobes_write(&m, psi, 1, &eo, f->out, &d),
                     TSB_ERR_RANGE);
    eo.threads = 0;
    assert_int_equal(tsb_lobes_write(&m, psi, TSB_EXR_MAX_PARTS + 1, &eo,
                                     f->out, &d), TSB_ERR_RANGE);
    snprintf(want, sizeof want, "1 to %d", TSB_EXR_MAX_PARTS);
    assert_contains(d.message, want);
    /* The largest image and the most parts, one angle bad: refused before
     * a pixel buffer or the file. */
    eo.width = TSB_EXR_MAX_SIZE;
    psi[TSB_EXR_MAX_PARTS - 1] = 95.0;
    assert_int_equal(tsb_lobes_write(&m, psi, TSB_EXR_MAX_PARTS, &eo, f->out,
                                     &d), TSB_ERR_RANGE);
    assert_contains(d.message, "95");

    memset(&bo, 0, sizeof bo);
    bo.supersample = TSB_MAX_SUPERSAMPLE + 1;
    assert_int_equal(tsb_merl_bake_file(&m, &bo, f->out, &d), TSB_ERR_RANGE);
    bo.supersample = 0;
    bo.threads = TSB_MAX_THREADS + 1;
    assert_int_equal(tsb_merl_bake_file(&m, &bo, f->out, &d), TSB_ERR_RANGE);
    assert_int_equal(tsb_albedo_deg(&m, 45.0, TSB_ALBEDO_MAX_SAMPLES + 1, a, e),
                     TSB_ERR_RANGE);
    setrlimit(RLIMIT_AS, &old);
    assert_int_equal(count_entries(f->dir), 0);
}

/* A line of standard input larger than the memory the program may use
 * (a 300 MB line, no newline, under RLIMIT_AS = 256 MiB): a runtime error
 * that says so, never a silent success with the line dropped. */
static void test_stdin_line_too_long(void **state)
{
    const size_t n = (size_t)300 << 20;
    const limits l = {256 * MIB, 0, 0};
    run_opts o = {NULL, NULL, NULL, 0, 0};
    run_result r;
    char *line;

    (void)state;
    if (!as_limit()) {
        print_message("[  SKIP    ] needs RLIMIT_AS on the program itself\n");
        skip();
    }
    line = malloc(n + 1);
    assert_non_null(line);
    memset(line, '1', n);
    line[n] = '\0';
    o.input = line;
    run_limited(&r, &o, &l, ARGS("eval"));
    free(line);
    if (r.status != 1) {
        print_error("eval with a %zu-byte line under RLIMIT_AS 256 MiB: "
                    "status %d, expected 1; stderr:\n%s\n", n, r.status,
                    r.err);
        fail();
    }
    assert_diagnostics(r.err);
    assert_contains(r.err, "standard input");
    run_free(&r);
}

/* ------------------------------------------------------------------ */
/* Peak memory.                                                         */
/* ------------------------------------------------------------------ */

/* Runs the program with args in a process of its own, whose only child it
 * is, so that RUSAGE_CHILDREN there is this run's: its exit status and
 * peak resident set in bytes. Standard error goes to err_path. */
static void measure(const char *const *args, const char *err_path,
                    int *status, long long *peak)
{
    char *argv[80];
    long long got[2] = {-1, -1};
    int fds[2], ws, n = 0;
    pid_t mid;

    argv[n++] = (char *)TSB_CLI_PATH;
    while (args[n - 1] && n < 79) {
        argv[n] = (char *)args[n - 1];
        n++;
    }
    argv[n] = NULL;
    assert_int_equal(pipe(fds), 0);
    mid = fork();
    assert_true(mid >= 0);
    if (mid == 0) {
        struct rusage ru;
        pid_t pid = fork();
        int w = 0;
        if (pid == 0) {
            int in = open("/dev/null", O_RDONLY);
            int out = open("/dev/null", O_WRONLY);
            int err = open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (in < 0 || out < 0 || err < 0) _exit(126);
            dup2(in, 0);
            dup2(out, 1);
            dup2(err, 2);
            signal(SIGINT, SIG_DFL);
            signal(SIGTERM, SIG_DFL);
            signal(SIGPIPE, SIG_DFL);
            execv(argv[0], argv);
            _exit(127);
        }
        if (pid < 0 || waitpid(pid, &w, 0) != pid ||
            getrusage(RUSAGE_CHILDREN, &ru) != 0)
            _exit(1);
        got[0] = WIFEXITED(w) ? WEXITSTATUS(w) : 128 + WTERMSIG(w);
        got[1] = (long long)ru.ru_maxrss * 1024; /* Linux: kilobytes */
        if (write(fds[1], got, sizeof got) != (ssize_t)sizeof got) _exit(1);
        _exit(0);
    }
    close(fds[1]);
    assert_int_equal(read(fds[0], got, sizeof got), (ssize_t)sizeof got);
    close(fds[0]);
    assert_int_equal(waitpid(mid, &ws, 0), mid);
    assert_true(WIFEXITED(ws) && WEXITSTATUS(ws) == 0);
    *status = (int)got[0];
    *peak = got[1];
}

/* The run succeeds, and its peak RSS is at most twice its output, or
 * floor bytes if that is larger. */
static void memory_case_floor(fixture *f, const char *what,
                              const char *output, long long floor,
                              const char *const *args)
{
    char err_path[640];
    long long peak, size;
    int status;

    snprintf(err_path, sizeof err_path, "%s/stderr.txt", f->dir);
    measure(args, err_path, &status, &peak);
    if (status != 0) {
        size_t n;
        char *err = read_whole(err_path, &n);
        print_error("%s: status %d:\n%s\n", what, status, err);
        free(err);
        fail();
    }
    size = file_size(output);
    print_message("[  MEMORY  ] %s: peak RSS %.1f MB, output %.1f MB "
                  "(%.3f x)\n", what, peak / 1e6, size / 1e6,
                  (double)peak / (double)size);
    assert_true(size > 0);
    if (peak > 2 * size && peak > floor) {
        print_error("%s: peak RSS %lld bytes > 2 x the output (%lld) and > "
                    "%lld\n", what, peak, size, floor);
        fail();
    }
    remove(output);
}

static void memory_case(fixture *f, const char *what, const char *output,
                        const char *const *args)
{
    memory_case_floor(f, what, output, 0, args);
}

#define MEMORY_FLOOR (64LL << 20)

/* Peak RSS under which nothing is measured (see test_peak_memory). */
static int memory_skipped(void)
{
    const char *w = getenv("TSB_CLI_WRAPPER");
    if (TSB_ASAN || (w && *w)) {
        print_message("[  SKIP    ] peak RSS under %s measures the tool, not "
                      "the program\n",
                      TSB_ASAN ? "AddressSanitizer" : "TSB_CLI_WRAPPER");
        return 1;
    }
    return 0;
}

static void test_peak_memory(void **state)
{
    fixture *f = *state;
    char table[640], lobes[640], *psi;

    /* (cmocka's skip() is not marked noreturn: allocate after it.) */
    if (memory_skipped()) {
        skip();
        return;
    }
    psi = number_list(90, 0, 1);
    snprintf(table, sizeof table, "%s/table.binary", f->dir);
    snprintf(lobes, sizeof lobes, "%s/lobes.exr", f->dir);
    memory_case(f, "bake", table, ARGS("bake", "--format", "merl", "-o", table));
    assert_int_equal(file_size(table), -1);
    memory_case(f, "lobes, 90 psi, 256, float, none", lobes,
                ARGS("lobes", "-o", lobes, "--psi", psi, "--size", "256"));
    /* The most threads that have work (one unit per part): the memory
     * held in flight is largest, and does not depend on the machine. */
    memory_case(f, "lobes, the same, --threads 90", lobes,
                ARGS("lobes", "-o", lobes, "--psi", psi, "--size", "256",
                     "--threads", "90"));
    free(psi);
}

/* Compressed files keep a compressor per thread, with scratch several
 * times a unit of work (PIZ: about 2 MiB), so the threads and units in
 * flight are bounded by a memory budget: max(2 x the output, 64 MiB),
 * at any --threads and compression. 90 threads, one unit per part: the
 * most that have work. */
static void test_peak_memory_compressed(void **state)
{
    fixture *f = *state;
    static const char *const names[] = { "piz", "zip", "zips", "rle" };
    char lobes[640], what[128], *psi, *phi;

    if (memory_skipped()) {
        skip();
        return;
    }
    psi = number_list(90, 0, 1);
    phi = number_list(90, 0, 2);
    snprintf(lobes, sizeof lobes, "%s/lobes.exr", f->dir);
    for (size_t i = 0; i < sizeof names / sizeof names[0]; ++i) {
        snprintf(what, sizeof what, "lobes, 90 psi, 256, %s, --threads 90",
                 names[i]);
        memory_case_floor(f, what, lobes, MEMORY_FLOOR,
                          ARGS("lobes", "-o", lobes, "--psi", psi, "--size",
                               "256", "--compression", names[i],
                               "--threads", "90"));
    }
    for (size_t i = 0; i < 2; ++i) {
        snprintf(what, sizeof what, "slice, 90 phi_d, %s, --threads 64",
                 names[i]);
        memory_case_floor(f, what, lobes, MEMORY_FLOOR,
                          ARGS("slice", "-o", lobes, "--phi-d", phi,
                               "--compression", names[i], "--threads", "64"));
    }
    memory_case_floor(f, "slice, 90 phi_d, none, --threads 64", lobes,
                      MEMORY_FLOOR,
                      ARGS("slice", "-o", lobes, "--phi-d", phi,
                           "--threads", "64"));
    /* More threads than units: as many as there are units, no more. */
    memory_case_floor(f, "lobes, 90 psi, 256, piz, --threads 1024", lobes,
                      MEMORY_FLOOR,
                      ARGS("lobes", "-o", lobes, "--psi", psi, "--size",
                           "256", "--compression", "piz", "--threads",
                           "1024"));
    /* The widest rows: one PIZ chunk (32 rows) is 8 MiB of pixels and its
     * compressor needs about four times that. */
    memory_case_floor(f, "slice, 8 phi_d, 16384 x 64, piz, --threads 1024",
                      lobes, MEMORY_FLOOR,
                      ARGS("slice", "-o", lobes, "--phi-d",
                           "0,20,40,60,80,100,120,140", "--size", "16384x64",
                           "--compression", "piz", "--threads", "1024"));
    free(psi);
    free(phi);
}

#define T(fn) cmocka_unit_test_setup_teardown(fn, setup, teardown)

int main(void)
{
    const struct CMUnitTest tests[] = {
        T(test_bake_sigint_existing),
        T(test_bake_sigint_new),
        T(test_bake_sigterm_existing),
        T(test_bake_sigterm_new),
        T(test_lobes_sigint_existing),
        T(test_lobes_sigint_new),
        T(test_lobes_sigterm_existing),
        T(test_lobes_sigterm_new),
        T(test_slice_sigint_existing),
        T(test_slice_sigint_new),
        T(test_slice_sigterm_existing),
        T(test_slice_sigterm_new),
        T(test_bake_every_signal),
        T(test_lobes_every_signal),
        T(test_slice_every_signal),
        T(test_ignored_signal_stays_ignored),
        T(test_closed_pipe_sigpipe),
        T(test_closed_pipe_sigpipe_ignored),
        T(test_bench_sigint),
        T(test_bench_sigterm),
        T(test_bench_sighup),
        T(test_bench_sigusr1),
        T(test_bench_sigxcpu),
        T(test_closed_stderr),
        T(test_closed_stdout_stdin),
        T(test_thread_creation_fails),
        T(test_full_disk_bake_replace),
        T(test_full_disk_bake_new),
        T(test_full_disk_lobes),
        T(test_full_disk_slice),
        T(test_full_disk_bench),
        T(test_file_size_limit),
        T(test_file_size_limit_default_sigxfsz),
        T(test_read_only_filesystem),
        T(test_path_under_a_file),
        T(test_dev_full),
        T(test_bounds_documented),
        T(test_bounds_values),
        T(test_bounds_lists),
        T(test_bounds_maxima_accepted),
        T(test_bounds_library),
        T(test_stdin_line_too_long),
        T(test_peak_memory),
        T(test_peak_memory_compressed),
    };
    struct rlimit no_core;
    signal(SIGPIPE, SIG_IGN); /* a program that stops reading its input */
    /* SIGQUIT, SIGXCPU and SIGXFSZ end the program with a core dump: none
     * is wanted from these runs. */
    if (getrlimit(RLIMIT_CORE, &no_core) == 0) {
        no_core.rlim_cur = 0;
        setrlimit(RLIMIT_CORE, &no_core);
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}
