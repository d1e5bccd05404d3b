/* threads.h - OpenMP's threads made before the work needs them. libgomp
 * ends the process (exit, its unprefixed "libgomp: Thread creation
 * failed") when it cannot create a thread of a parallel region, as under
 * 'ulimit -v', and the library's temporary would stay behind. So before
 * the work the program creates the threads itself, with plain pthreads of
 * the stack size libgomp will use (OMP_STACKSIZE, GOMP_STACKSIZE, else
 * the pthread default), all alive at once; if only k of n can be made, the
 * work runs with k (-v says so). It then runs one empty parallel region
 * of that many threads: libgomp keeps the threads of its pool for the
 * regions that follow, so the library's regions create none. */
#ifndef TSB_CLI_THREADS_H
#define TSB_CLI_THREADS_H

/* *threads: the --threads value (0: OpenMP's default). Lowers it to the
 * count that can be created (then nonzero). */
void cli_threads_ready(const char *cmd, int *threads);

#endif
