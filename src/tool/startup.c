/* startup.c - descriptors 0-2 and OMP_NUM_THREADS before main (see
 * startup.h). */
#include "startup.h"

#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int done = 0, result = 0, saved_errno = 0;
static char *bad_threads = NULL; /* the value taken out, or NULL */

static int std_open(void)
{
    int fd;

    /* In order, so that open() returns the lowest free number: fd. */
    for (fd = 0; fd <= 2; fd++) {
        int got;
        if (fcntl(fd, F_GETFD) != -1 || errno != EBADF)
            continue;
        got = open("/dev/null", fd == 0 ? O_WRONLY : O_RDONLY);
        if (got < 0)
            return -1;
        if (got != fd) { /* cannot happen: fd was the lowest free one */
            close(got);
            errno = EBADF;
            return -1;
        }
    }
    return 0;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' ||
           c == '\r';
}

/* A thread count 1 to TSB_MAX_THREADS, or a comma-separated list of them
 * (libgomp's nesting levels), spaces allowed around each. */
static int thread_list_ok(const char *s)
{
    for (;;) {
        long n = 0;
        int digits = 0;

        while (is_space(*s))
            s++;
        while (*s >= '0' && *s <= '9') {
            n = n * 10 + (*s++ - '0');
            if (n > TSB_MAX_THREADS)
                return 0;
            digits++;
        }
        if (!digits || n < 1)
            return 0;
        while (is_space(*s))
            s++;
        if (*s == '\0')
            return 1;
        if (*s++ != ',')
            return 0;
    }
}

/* envp: the environment array itself (before libc's initialization,
 * when getenv() does not see it yet), or NULL: getenv(), unsetenv(). */
static void check_omp_num_threads(char **envp)
{
    static const char name[] = "OMP_NUM_THREADS=";
    const char *v = NULL;
    char **p;

    if (!envp) {
        v = getenv("OMP_NUM_THREADS");
        if (v && !thread_list_ok(v)) {
            bad_threads = strdup(v);
            unsetenv("OMP_NUM_THREADS");
        }
        return;
    }
    /* Every entry of that name goes (as unsetenv would), the array closed
     * up in place: libc then takes this array as its environ. */
    for (p = envp; *p;) {
        if (strncmp(*p, name, sizeof name - 1) == 0) {
            v = *p + sizeof name - 1;
            if (thread_list_ok(v)) {
                p++;
                continue;
            }
            if (!bad_threads)
                bad_threads = strdup(v);
            for (char **q = p; *q; q++)
                q[0] = q[1];
            continue;
        }
        p++;
    }
}

static int startup(char **envp)
{
    if (done)
        return result;
    done = 1;
    result = std_open();
    saved_errno = errno;
    check_omp_num_threads(envp);
    errno = saved_errno;
    return result;
}

int cli_startup(void)
{
    return startup(NULL);
}

void cli_startup_warn(const char *cmd)
{
    static int told = 0;

    if (!bad_threads || told)
        return;
    told = 1;
    cli_error(cmd, "OMP_NUM_THREADS: '%s' is not a thread count (1 to %d, "
                   "or a comma-separated list of them); ignored",
              bad_threads, TSB_MAX_THREADS);
}

#if defined(__GLIBC__) && defined(__ELF__)
/* Before the constructors of the shared libraries (libgomp's reads
 * OMP_NUM_THREADS): the dynamic loader runs the program's .preinit_array
 * first. */
static void preinit(int argc, char **argv, char **envp)
{
    (void)argc;
    (void)argv;
    startup(envp);
}
__attribute__((section(".preinit_array"), used))
static void (*const preinit_entry)(int, char **, char **) = preinit;
#endif
