/* threads.c - creating OpenMP's threads up front (see threads.h). */
#include "threads.h"

#include "cli.h"
#include "progress.h"

#ifdef _OPENMP
#include <errno.h>
#include <omp.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* libgomp's reading of OMP_STACKSIZE: a size in KiB, or with a suffix
 * B, K, M or G. 0 if unset or not a size (libgomp then keeps the
 * pthread default, and so do we). */
static size_t stack_size_of(const char *name)
{
    const char *v = getenv(name);
    char *end;
    unsigned long long n;
    size_t shift = 10;

    if (!v)
        return 0;
    while (*v == ' ' || *v == '\t')
        v++;
    if (*v < '0' || *v > '9')
        return 0;
    n = strtoull(v, &end, 10);
    while (*end == ' ' || *end == '\t')
        end++;
    switch (*end) {
    case 'b': case 'B': shift = 0; end++; break;
    case 'k': case 'K': shift = 10; end++; break;
    case 'm': case 'M': shift = 20; end++; break;
    case 'g': case 'G': shift = 30; end++; break;
    default: break;
    }
    while (*end == ' ' || *end == '\t')
        end++;
    if (*end != '\0' || n > (~(size_t)0 >> shift))
        return 0;
    return (size_t)n << shift;
}

static pthread_mutex_t gate = PTHREAD_MUTEX_INITIALIZER;

/* Waits until every probe thread exists (the gate opens), then ends. */
static void *probe(void *arg)
{
    (void)arg;
    pthread_mutex_lock(&gate);
    pthread_mutex_unlock(&gate);
    return NULL;
}

/* How many of want - 1 extra threads can exist at once, plus this one;
 * err: the first failure's error. */
static int probe_threads(int want, int *err)
{
    pthread_t *t = malloc(sizeof *t * (size_t)want);
    pthread_attr_t attr;
    size_t stack = stack_size_of("OMP_STACKSIZE");
    int made = 0, i, e = 0;

    if (!stack)
        stack = stack_size_of("GOMP_STACKSIZE");
    if (!t) {
        *err = ENOMEM;
        return 1;
    }
    if (pthread_attr_init(&attr) != 0) {
        free(t);
        *err = ENOMEM;
        return 1;
    }
    if (stack)
        pthread_attr_setstacksize(&attr, stack);
    pthread_mutex_lock(&gate);
    while (made < want - 1) {
        e = pthread_create(&t[made], &attr, probe, NULL);
        if (e != 0)
            break;
        made++;
    }
    pthread_mutex_unlock(&gate);
    for (i = 0; i < made; i++)
        pthread_join(t[i], NULL);
    pthread_attr_destroy(&attr);
    free(t);
    *err = e;
    return made + 1;
}

void cli_threads_ready(const char *cmd, int *threads)
{
    int want = *threads > 0 ? *threads : omp_get_max_threads();
    int got, err = 0;

    if (want <= 1)
        return;
    got = probe_threads(want, &err);
    if (got < want) {
        /* At a limit: one stack's worth spare for what libgomp and the
         * work allocate next. */
        if (got > 1)
            got--;
        cli_detail(cmd, "threads: only %d of %d can be created (%s); the "
                        "work runs with %d",
                   got, want, strerror(err), got);
        *threads = got;
    }
    if (got > 1) {
        /* libgomp's pool now holds got - 1 threads for the regions that
         * follow; the barrier at the end is all this region does. */
#pragma omp parallel num_threads(got)
        {
        }
    }
}
#else
void cli_threads_ready(const char *cmd, int *threads)
{
    (void)cmd;
    (void)threads;
}
#endif
