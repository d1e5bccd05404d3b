/* signals.c - the interrupt flag of long commands (see signals.h). */
#include "signals.h"

#include <signal.h>
#include <stddef.h>

static volatile sig_atomic_t got_signal = 0;

static void on_signal(int sig)
{
    got_signal = sig;
}

static int install(int sig)
{
    struct sigaction sa, old;

    if (sigaction(sig, NULL, &old) != 0)
        return -1;
    if (old.sa_handler == SIG_IGN)
        return 0;
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    /* No SA_RESTART: a blocking call returns EINTR rather than carry on,
     * and the work stops at the next progress call either way. */
    sa.sa_flags = 0;
    return sigaction(sig, &sa, NULL);
}

int cli_signals_install(void)
{
    if (install(SIGINT) != 0 || install(SIGTERM) != 0)
        return -1;
    return 0;
}

int cli_interrupted(void)
{
    return got_signal;
}

int cli_progress_cancel(void *user, double fraction)
{
    (void)user;
    (void)fraction;
    return got_signal != 0;
}
