/* progress.c - -q, -v and the progress bar (see progress.h). */
#include "progress.h"

#include "signals.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#ifdef _OPENMP
#include <omp.h> /* only to tell what the library's default will be */
#endif

static int quiet = 0, verbose = 0, forced = 0;

void cli_report_init(int q, int v, int f)
{
    quiet = q != 0;
    verbose = v != 0;
    forced = f != 0;
}

int cli_verbose(void)
{
    return verbose && !quiet;
}

void cli_detail(const char *cmd, const char *fmt, ...)
{
    va_list ap;

    if (!cli_verbose())
        return;
    va_start(ap, fmt);
    cli_verror(cmd, fmt, ap);
    va_end(ap);
}

void cli_detail_threads(const char *cmd, int threads)
{
    if (threads > 0)
        cli_detail(cmd, "threads %d", threads);
    else
#ifdef _OPENMP
        cli_detail(cmd, "threads %d (OpenMP's default: OMP_NUM_THREADS or "
                        "one per core)",
                   omp_get_max_threads());
#else
        cli_detail(cmd, "threads 1 (built without OpenMP)");
#endif
}

void cli_detail_written(const char *cmd, const char *path, double seconds)
{
    struct stat st;

    if (!cli_verbose())
        return;
    if (stat(path, &st) == 0)
        cli_detail(cmd, "wrote %s: %lld bytes in %.3f s", path,
                   (long long)st.st_size, seconds);
    else
        cli_detail(cmd, "wrote %s in %.3f s", path, seconds);
}

/* ------------------------------------------------------------------ */
/* The bar.                                                            */
/* ------------------------------------------------------------------ */

enum { SHOW_OFF = 0, SHOW_BAR, SHOW_LINES };

#define BAR_WIDTH 24
#define BAR_INTERVAL 0.1 /* seconds between two redraws at most */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* $TSB_PROGRESS_DELAY if it is a number of seconds >= 0 (tests set 0 to
 * see the progress of short runs), else the default. */
static double show_delay(void)
{
    const char *text = getenv("TSB_PROGRESS_DELAY");
    char *end;
    double d;

    if (!text || !*text)
        return CLI_PROGRESS_DELAY;
    d = strtod(text, &end);
    return *end == '\0' && d >= 0.0 && d <= 1e9 ? d : CLI_PROGRESS_DELAY;
}

/* The bar that a diagnostic must take off the screen first. */
static cli_progress *active = NULL;

static void draw_bar(cli_progress *p, double t)
{
    char line[160], bar[BAR_WIDTH + 1];
    int filled = (int)(p->done * BAR_WIDTH), len;

    memset(bar, '#', (size_t)filled);
    memset(bar + filled, '.', (size_t)(BAR_WIDTH - filled));
    bar[BAR_WIDTH] = '\0';
    /* The cursor stays at the end of the line: a ^C echoed by the
     * terminal then does not hide the bar. */
    len = snprintf(line, sizeof line, "\rtsbrdf: %s [%s] %3d%%  %.1f s",
                   p->cmd, bar, (int)(p->done * 100.0), t);
    if (len <= 0)
        return;
    if ((size_t)len >= sizeof line)
        len = (int)sizeof line - 1;
    fwrite(line, 1, (size_t)len, stderr);
    p->width = len - 1; /* not the '\r' */
    p->drawn_at = t;
    p->on_screen = p->shown = 1;
}

static void print_line(cli_progress *p, int step, double t)
{
    fprintf(stderr, "tsbrdf: %s: %d%% (%.1f s)\n", p->cmd, step * 10, t);
    p->step = step;
    p->shown = 1;
}

static void show(cli_progress *p, int finished)
{
    double t;
    int step;

    if (p->mode == SHOW_OFF)
        return;
    t = now() - p->start;
    if (t < p->delay)
        return; /* a moment: nothing to show yet */
    if (p->mode == SHOW_BAR) {
        if (!p->on_screen || finished || t - p->drawn_at >= BAR_INTERVAL)
            draw_bar(p, t);
        return;
    }
    /* floor, with a margin for a sum of steps that falls just short */
    step = (int)floor(p->done * 10.0 + 1e-9);
    if (step > p->step)
        print_line(p, step, t);
}

static void hide_active(void)
{
    if (active)
        cli_progress_hide(active);
}

void cli_progress_begin(cli_progress *p, const char *cmd)
{
    memset(p, 0, sizeof *p);
    p->cmd = cmd;
    p->start = now();
    p->delay = show_delay();
    p->hi = 1.0;
    p->step = -1;
    if (quiet)
        p->mode = SHOW_OFF;
    else if (isatty(2))
        p->mode = SHOW_BAR;
    else
        p->mode = forced ? SHOW_LINES : SHOW_OFF;
    if (p->mode == SHOW_BAR) {
        active = p;
        cli_diag_before(hide_active);
    }
}

static void move_to(cli_progress *p, double fraction)
{
    if (!(fraction >= 0.0)) /* NaN too */
        fraction = 0.0;
    if (fraction > 1.0)
        fraction = 1.0;
    if (fraction > p->done)
        p->done = fraction;
    show(p, 0);
}

int cli_progress_report(void *user, double fraction)
{
    cli_progress *p = user;

    move_to(p, p->lo + fraction * (p->hi - p->lo));
    return cli_progress_cancel(NULL, fraction);
}

void cli_progress_span(cli_progress *p, double lo, double hi)
{
    p->lo = lo;
    p->hi = hi;
    move_to(p, lo);
}

void cli_progress_hide(cli_progress *p)
{
    if (p->mode != SHOW_BAR || !p->on_screen)
        return;
    /* Blanks over the line rather than a terminal's escape sequence:
     * every terminal understands these. */
    fprintf(stderr, "\r%*s\r", p->width, "");
    p->on_screen = 0;
}

void cli_progress_end(cli_progress *p, int done)
{
    if (done && p->shown) {
        p->done = 1.0;
        show(p, 1);
    }
    if (p->on_screen) {
        fputc('\n', stderr);
        p->on_screen = 0;
    }
    if (active == p) {
        active = NULL;
        cli_diag_before(NULL);
    }
    p->mode = SHOW_OFF; /* a second end changes nothing */
}

double cli_progress_elapsed(const cli_progress *p)
{
    return now() - p->start;
}
