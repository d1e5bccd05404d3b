/* signals.h - the catchable signals whose default action ends the
 * process (SIGHUP, SIGINT, SIGQUIT, SIGPIPE, SIGTERM, SIGUSR1, SIGUSR2,
 * SIGALRM, SIGVTALRM, SIGPROF, SIGXCPU, SIGXFSZ) during long work (bake,
 * lobes, slice, bench): the handler only records the signal, and the
 * library's progress callback turns the record into a cancel, so the
 * library removes its temporary file itself and returns
 * TSB_ERR_CANCELLED (bench removes its directory). Once everything is
 * cleaned up, main() ends the process by the same signal
 * (cli_signals_reraise), so the parent sees the signal's own status
 * (128 + N in a shell), as coreutils and curl do. The state lives here,
 * never in the library. */
#ifndef TSB_CLI_SIGNALS_H
#define TSB_CLI_SIGNALS_H

/* At the start of main(): records which of the signals were ignored when
 * the program started, and ignores SIGXFSZ for the whole run (a write
 * past 'ulimit -f' then fails with EFBIG, a write error like a full
 * disk). */
void cli_signals_startup(void);

/* Installs the handlers (sigaction, no SA_RESTART). A signal that was
 * ignored when the program started (nohup, background jobs of a shell
 * without job control) stays ignored. A SIGXFSZ that the kernel sends
 * (a write past the file-size limit) is ignored: the write fails with
 * EFBIG and the run fails with "File too large"; one sent by kill(1)
 * counts like the others. Returns 0, or -1 with errno. */
int cli_signals_install(void);

/* The signal that arrived, or 0. */
int cli_interrupted(void);

/* A tsb_progress_fn: nonzero (cancel) once a signal has arrived or once
 * writing to standard output or standard error has failed. */
int cli_progress_cancel(void *user, double fraction);

/* Nonzero once a write to standard output or standard error has failed
 * (flushes stdout first): the run has then failed. */
int cli_streams_failed(void);

/* fflush(stdout): 0, or -1 when stdout failed now or before; the errno of
 * the first failure is kept for cli_stdout_why(), the text every "cannot
 * write to standard output" message gives. */
int cli_stdout_flush(void);
const char *cli_stdout_why(void);

/* If a signal arrived: puts back its default action and raises it again
 * (the process ends by it); else returns. */
void cli_signals_reraise(void);

#endif
