/* progress.h - what the program tells on standard error besides its
 * errors: the detail of -v, the silence of -q, and the progress bar of
 * long work (bake, lobes, slice, bench).
 *
 * -q, -v and --progress are read by the parser (args.c) for every
 * command, wherever they stand, and hold for the whole run (one command
 * per process, so the state lives here, as the signal flag does in
 * signals.c; the driver hands them over). -q wins over -v and
 * --progress, whatever the order: a script that asks for quiet gets it.
 *
 * The bar is drawn only if standard error is a terminal or --progress was
 * given, never with -q, and only once the work has taken longer than a
 * moment (CLI_PROGRESS_DELAY seconds, or $TSB_PROGRESS_DELAY), so a quick
 * run prints nothing. On a terminal it is one line redrawn in place
 * ("tsbrdf: bake [#####.....]  45%  0.8 s") at most ten times a second and
 * ended by a newline; elsewhere (--progress into a pipe or a log) it is a
 * plain line "tsbrdf: bake: 40% (0.8 s)" at each 10% step, up to 100%. */
#ifndef TSB_CLI_PROGRESS_H
#define TSB_CLI_PROGRESS_H

#include "cli.h"

#include <stdarg.h>

#define CLI_PROGRESS_DELAY 0.3 /* seconds before the bar appears */

/* Records -q, -v and --progress (nonzero: given) for the whole run. */
void cli_report_init(int quiet, int verbose, int forced);

/* -v was given and -q was not: the caller may prepare details. */
int cli_verbose(void);

/* With -v (and without -q): "tsbrdf: CMD: message" on stderr. */
void cli_detail(const char *cmd, const char *fmt, ...) CLI_PRINTF(2, 3);

/* With -v: "threads N", or OpenMP's default and what it comes to here
 * (threads as the library's options take it: 0 is the default). */
void cli_detail_threads(const char *cmd, int threads);

/* With -v: "wrote PATH: N bytes in T s" (N from stat). */
void cli_detail_written(const char *cmd, const char *path, double seconds);

/* The progress of one long piece of work. */
typedef struct cli_progress {
    const char *cmd;
    int mode;          /* off, a bar redrawn in place, or plain lines */
    double start;      /* CLOCK_MONOTONIC seconds at cli_progress_begin */
    double delay;      /* nothing is shown before start + delay         */
    double lo, hi;     /* where the library's fraction 0..1 maps to     */
    double done;       /* the largest fraction reached, 0..1            */
    double drawn_at;   /* the time of the last draw                     */
    int step;          /* lines: the last 10% step printed, -1: none    */
    int on_screen;     /* the bar's line is drawn and not ended         */
    int width;         /* the characters of that line                   */
    int shown;         /* anything was printed                          */
} cli_progress;

/* Starts the clock of cmd's work; decides whether and how to show it. */
void cli_progress_begin(cli_progress *p, const char *cmd);

/* A tsb_progress_fn (user: a cli_progress): shows the fraction, and asks
 * the library to cancel once a signal arrived (signals.h)
 * (cli_progress_cancel, signals.c). */
int cli_progress_report(void *user, double fraction);

/* Work made of several library calls (bench): the fractions reported
 * from now on map into [lo, hi] of the whole; the bar moves to lo. The
 * shown fraction never goes back. */
void cli_progress_span(cli_progress *p, double lo, double hi);

/* Takes the bar off the screen before other output to the same terminal
 * (rows on stdout); the next report draws it again. */
void cli_progress_hide(cli_progress *p);

/* Ends the work: done nonzero shows 100% if anything was shown, and the
 * bar's line is ended either way, so what follows starts a line. */
void cli_progress_end(cli_progress *p, int done);

/* Seconds since cli_progress_begin. */
double cli_progress_elapsed(const cli_progress *p);

#endif
