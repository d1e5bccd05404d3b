/* signals.c - the interrupt flag of long commands (see signals.h). */
#include "signals.h"

#include <errno.h>

#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static volatile sig_atomic_t got_signal = 0;

/* Every catchable signal whose default action ends the process. SIGKILL
 * and SIGSTOP cannot be caught; SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT,
 * SIGTRAP and SIGSYS mean the program itself went wrong and keep their
 * default (a core to look at). */
static const int caught[] = {
    SIGHUP,  SIGINT,  SIGQUIT,   SIGPIPE, SIGTERM, SIGUSR1,
    SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ,
};
#define CAUGHT_COUNT (sizeof caught / sizeof caught[0])

static unsigned char ignored_at_start[CAUGHT_COUNT];
static int started = 0;

static void on_signal(int sig, siginfo_t *info, void *context)
{
    (void)context;
    /* The kernel's SIGXFSZ (a write past the file-size limit) is not a
     * request to stop: that write fails with EFBIG, and the run with it.
     * Linux sends it as from the process itself (SI_USER, our pid). */
    if (sig == SIGXFSZ && info &&
        (info->si_code > 0 ||
         (info->si_code == SI_USER && info->si_pid == getpid())))
        return;
    got_signal = sig;
}

void cli_signals_startup(void)
{
    size_t i;

    if (started)
        return;
    started = 1;
    for (i = 0; i < CAUGHT_COUNT; i++) {
        struct sigaction old;
        ignored_at_start[i] = sigaction(caught[i], NULL, &old) == 0 &&
                              old.sa_handler == SIG_IGN;
    }
    /* Past a file-size limit (ulimit -f) a write should fail with EFBIG,
     * which the writers clean up after like a full disk; SIGXFSZ's
     * default would kill us and leave the temporary behind. */
    signal(SIGXFSZ, SIG_IGN);
}

int cli_signals_install(void)
{
    size_t i;

    cli_signals_startup();
    for (i = 0; i < CAUGHT_COUNT; i++) {
        struct sigaction sa;

        if (ignored_at_start[i])
            continue;
        memset(&sa, 0, sizeof sa);
        sa.sa_sigaction = on_signal;
        /* All of them blocked while one is handled; no SA_RESTART: a
         * blocking call returns EINTR rather than carry on, and the work
         * stops at the next progress call either way. */
        sigfillset(&sa.sa_mask);
        sa.sa_flags = SA_SIGINFO;
        if (sigaction(caught[i], &sa, NULL) != 0)
            return -1;
    }
    return 0;
}

int cli_interrupted(void)
{
    return got_signal;
}

/* The errno of the first failed write to stdout seen (0: none yet): by
 * the end of the run errno is long overwritten, and the one message must
 * name this write's reason. */
static int stdout_errno;

static int note_stdout(int failed)
{
    if (failed && stdout_errno == 0) stdout_errno = errno ? errno : EIO;
    return failed;
}

int cli_stdout_flush(void)
{
    return note_stdout(fflush(stdout) != 0 || ferror(stdout)) ? -1 : 0;
}

const char *cli_stdout_why(void)
{
    return strerror(stdout_errno ? stdout_errno : EIO);
}

int cli_streams_failed(void)
{
    /* stderr is unbuffered: its error flag is set by the write that
     * failed. stdout is flushed to find out. */
    int out = cli_stdout_flush() != 0;
    return out || ferror(stderr);
}

int cli_progress_cancel(void *user, double fraction)
{
    (void)user;
    (void)fraction;
    return got_signal != 0 || ferror(stderr) || note_stdout(ferror(stdout) != 0);
}

void cli_signals_reraise(void)
{
    int sig = got_signal;
    sigset_t set;

    if (!sig)
        return;
    fflush(stdout);
    signal(sig, SIG_DFL);
    sigemptyset(&set);
    sigaddset(&set, sig);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    raise(sig);
    /* A SIGXFSZ or SIGPIPE that is blocked by the parent cannot be: the
     * mask was cleared above. Whatever else stops the raise, exit 1. */
    signal(sig, SIG_DFL);
}
