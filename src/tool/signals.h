/* signals.h - SIGINT and SIGTERM during long work (bake, bench): the
 * handler only sets a flag, and the library's progress callback turns the
 * flag into a cancel, so the library removes its temporary file itself and
 * returns TSB_ERR_CANCELLED. The state lives here, never in the library. */
#ifndef TSB_CLI_SIGNALS_H
#define TSB_CLI_SIGNALS_H

/* Installs the handlers (sigaction, no SA_RESTART). A signal that was
 * ignored when the program started (nohup, background jobs of a shell
 * without job control) stays ignored. Returns 0, or -1 with errno. */
int cli_signals_install(void);

/* The signal that arrived (SIGINT or SIGTERM), or 0. */
int cli_interrupted(void);

/* A tsb_progress_fn: nonzero (cancel) once a signal has arrived. */
int cli_progress_cancel(void *user, double fraction);

#endif
