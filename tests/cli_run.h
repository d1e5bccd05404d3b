/* cli_run.h - running the tsbrdf program from a test: fork and exec (no
 * shell; under $TSB_CLI_WRAPPER if set, e.g. valgrind), with its standard
 * input fed and both outputs collected, and the checks every CLI test
 * makes (exit status, "tsbrdf: " diagnostics).
 * Shared by the test programs that run the program (test_cli.c,
 * test_info.c). Functions are static inline so that a program may use any
 * subset of them without warnings. */
#ifndef TSB_CLI_RUN_H
#define TSB_CLI_RUN_H

#include "tsb_test.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef TSB_CLI_PATH
#error "TSB_CLI_PATH names the tsbrdf program (set in tests/CMakeLists.txt)"
#endif

/* ------------------------------------------------------------------ */
/* Running the program.                                                */
/* ------------------------------------------------------------------ */

typedef struct run_opts {
    const char *input;       /* standard input, NULL: empty             */
    const char *tmpdir;      /* TMPDIR for the program, NULL: inherited */
    const char *stdout_path; /* stdout to this file instead of a pipe   */
    int close_fds;           /* bit n set: descriptor n (0-2) closed in
                                the program, as 'n<&-' in a shell      */
    int sigpipe_ignored;     /* 1: the program starts with SIGPIPE
                                ignored (else at its default)          */
} run_opts;

typedef struct run_result {
    int status;  /* exit status, or 128 + signal number */
    char *out;   /* standard output, NUL-terminated     */
    char *err;   /* standard error, NUL-terminated      */
    size_t out_len, err_len;
} run_result;

typedef struct child {
    pid_t pid;
    int in, out, err; /* our ends of its stdin, stdout, stderr */
} child;

static inline void child_exec(char *const argv[], const run_opts *o,
                              int in[2], int out[2], int err[2])
{
    sigset_t none;

    dup2(in[0], 0);
    dup2(out[1], 1);
    dup2(err[1], 2);
    if (o && o->stdout_path) {
        int fd = open(o->stdout_path, O_WRONLY);
        if (fd < 0 || dup2(fd, 1) < 0)
            _exit(126);
    }
    close(in[0]); close(in[1]); close(out[0]); close(out[1]);
    close(err[0]); close(err[1]);
    if (o && o->tmpdir)
        setenv("TMPDIR", o->tmpdir, 1);
    /* Whatever the test runner ignored or blocked, the program starts as
     * it would from a terminal. */
    signal(SIGPIPE, o && o->sigpipe_ignored ? SIG_IGN : SIG_DFL);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, NULL);
    for (int fd = 0; o && fd <= 2; fd++)
        if (o->close_fds & (1 << fd))
            close(fd);
    execvp(argv[0], argv); /* the path searched only for a wrapper */
    _exit(127);
}

/* The words of $TSB_CLI_WRAPPER (split at spaces), when it is set: the
 * program then runs under it, as in "valgrind -q PROGRAM ARGS..." (see
 * .ci/run). At most max words; returns how many. */
static inline int cli_wrapper(char **words, int max)
{
    static char copy[1024];
    const char *w = getenv("TSB_CLI_WRAPPER");
    char *p;
    int n = 0;

    if (!w || !*w || strlen(w) >= sizeof copy)
        return 0;
    strcpy(copy, w);
    for (p = strtok(copy, " "); p && n < max; p = strtok(NULL, " "))
        words[n++] = p;
    return n;
}

/* Starts the program with args (NULL-terminated, without the program). */
static inline child spawn(const char *const *args, const run_opts *o)
{
    char *argv[80];
    int in[2], out[2], err[2], n, i = 0;
    child c;

    n = cli_wrapper(argv, 16);
    argv[n++] = (char *)TSB_CLI_PATH;
    while (args[i] && n < 79)
        argv[n++] = (char *)args[i++];
    argv[n] = NULL;
    assert_int_equal(pipe(in), 0);
    assert_int_equal(pipe(out), 0);
    assert_int_equal(pipe(err), 0);
    c.pid = fork();
    assert_true(c.pid >= 0);
    if (c.pid == 0)
        child_exec(argv, o, in, out, err);
    close(in[0]);
    close(out[1]);
    close(err[1]);
    c.in = in[1];
    c.out = out[0];
    c.err = err[0];
    fcntl(c.in, F_SETFL, O_NONBLOCK);
    return c;
}

static inline void append(char **buf, size_t *len, const char *data,
                          size_t n)
{
    *buf = realloc(*buf, *len + n + 1);
    assert_non_null(*buf);
    memcpy(*buf + *len, data, n);
    *len += n;
    (*buf)[*len] = '\0';
}

/* Feeds input, reads both outputs until they close, and waits. */
static inline void collect(child *c, const char *input, run_result *r)
{
    size_t in_len = input ? strlen(input) : 0, in_done = 0;
    int wstatus;

    memset(r, 0, sizeof *r);
    append(&r->out, &r->out_len, "", 0);
    append(&r->err, &r->err_len, "", 0);
    if (in_len == 0) {
        close(c->in);
        c->in = -1;
    }
    while (c->out >= 0 || c->err >= 0) {
        struct pollfd p[3];
        int *fds[3], n = 0, i;
        if (c->in >= 0) { p[n].fd = c->in; p[n].events = POLLOUT; fds[n++] = &c->in; }
        if (c->out >= 0) { p[n].fd = c->out; p[n].events = POLLIN; fds[n++] = &c->out; }
        if (c->err >= 0) { p[n].fd = c->err; p[n].events = POLLIN; fds[n++] = &c->err; }
        if (poll(p, (nfds_t)n, -1) < 0) {
            assert_int_equal(errno, EINTR);
            continue;
        }
        for (i = 0; i < n; i++) {
            char buf[65536];
            ssize_t k;
            if (!p[i].revents)
                continue;
            if (*fds[i] == c->in) {
                k = write(c->in, input + in_done, in_len - in_done);
                if (k > 0)
                    in_done += (size_t)k;
                if ((k < 0 && errno != EAGAIN) || in_done == in_len) {
                    close(c->in); /* done, or the program stopped reading */
                    c->in = -1;
                }
                continue;
            }
            k = read(*fds[i], buf, sizeof buf);
            if (k > 0) {
                if (*fds[i] == c->out)
                    append(&r->out, &r->out_len, buf, (size_t)k);
                else
                    append(&r->err, &r->err_len, buf, (size_t)k);
            } else if (k == 0 || errno != EINTR) {
                close(*fds[i]);
                *fds[i] = -1;
            }
        }
    }
    if (c->in >= 0)
        close(c->in);
    assert_int_equal(waitpid(c->pid, &wstatus, 0), c->pid);
    r->status = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus)
                                   : 128 + WTERMSIG(wstatus);
}

/* The devices some tests point the program at must still be devices
 * after every run: a writer that replaced one would break the machine
 * (once in this project's history /dev/null became a regular file, cause
 * unknown; this finds the run that does it). */
static inline void assert_devices_intact(const char *const *args)
{
    static const char *const devices[] = { "/dev/null", "/dev/full", "/dev/zero" };
    for (size_t i = 0; i < sizeof devices / sizeof devices[0]; ++i) {
        struct stat st;
        if (stat(devices[i], &st) == 0 && !S_ISCHR(st.st_mode)) {
            print_error("%s is no longer a character device after running '%s %s'\n",
                        devices[i], args[0], args[1] ? args[1] : "");
            fail();
        }
    }
}

static inline void run_v(run_result *r, const run_opts *o,
                         const char *const *args)
{
    child c = spawn(args, o);
    collect(&c, o ? o->input : NULL, r);
    assert_devices_intact(args);
}

static inline void run_free(run_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

#define ARGS(...) ((const char *const[]){__VA_ARGS__, NULL})
#define RUN(r, ...) run_v((r), NULL, ARGS(__VA_ARGS__))
#define RUN_IN(r, text, ...)                                                 \
    do {                                                                     \
        run_opts o_ = {(text), NULL, NULL, 0, 0};                                  \
        run_v((r), &o_, ARGS(__VA_ARGS__));                                  \
    } while (0)

/* ------------------------------------------------------------------ */
/* Checks.                                                             */
/* ------------------------------------------------------------------ */

#define assert_contains(hay, needle)                                         \
    do {                                                                     \
        const char *h_ = (hay), *n_ = (needle);                              \
        if (!strstr(h_, n_)) {                                               \
            print_error("expected \"%s\" in:\n%s\n", n_, h_);                \
            fail();                                                          \
        }                                                                    \
    } while (0)

/* Every line of stderr is a diagnostic "tsbrdf: ...". */
static inline void assert_diagnostics(const char *err)
{
    const char *line = err;
    assert_true(err[0] != '\0');
    while (*line) {
        if (strncmp(line, "tsbrdf: ", 8) != 0) {
            print_error("a line of stderr does not start 'tsbrdf: ':\n%s\n",
                        err);
            fail();
        }
        line = strchr(line, '\n');
        if (!line)
            break;
        line++;
    }
}

/* A failed run: its status, nothing on stdout, the diagnostic. */
static inline void assert_failed(const run_result *r, int status,
                                 const char *needle)
{
    if (r->status != status) {
        print_error("exit status %d, expected %d; stderr:\n%s\n", r->status,
                    status, r->err);
        fail();
    }
    assert_string_equal(r->out, "");
    assert_diagnostics(r->err);
    assert_contains(r->err, needle);
    if (status == 2)
        assert_contains(r->err, "try 'tsbrdf");
}

static inline void assert_ok(const run_result *r)
{
    if (r->status != 0) {
        print_error("exit status %d; stderr:\n%s\n", r->status, r->err);
        fail();
    }
    assert_string_equal(r->err, "");
}

#endif
