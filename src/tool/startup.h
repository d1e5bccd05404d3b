/* startup.h - what the program puts right before anything else runs:
 *   - descriptors 0, 1 and 2 open (as gnulib's stdopen): each closed one
 *     is opened on /dev/null with the wrong mode (write-only for 0,
 *     read-only for 1 and 2), so any use of it fails with EBADF as a
 *     closed descriptor would, and no file the run creates can take its
 *     number (a table with progress lines in it, 'bake ... 2>&-');
 *   - OMP_NUM_THREADS checked before libgomp reads it: libgomp parses it
 *     when it is loaded, before main(), and prints its own unprefixed
 *     "libgomp: Invalid value ..." for a bad one (and takes 99999999999
 *     as a thread count). A value that is not a thread count 1 to 1024,
 *     or a comma-separated list of them, is taken out of the environment
 *     and the driver says so (cli_startup_warn), once, unless -q.
 * On glibc (ELF) this runs from .preinit_array, before any shared
 * library's constructor; elsewhere from the start of main(). */
#ifndef TSB_CLI_STARTUP_H
#define TSB_CLI_STARTUP_H

/* Runs the above once (later calls do nothing). Returns 0, or -1 if a
 * closed descriptor could not be put on /dev/null (errno set). */
int cli_startup(void);

/* The warning about OMP_NUM_THREADS, if there is one, under cmd's name
 * (NULL: none). */
void cli_startup_warn(const char *cmd);

#endif
