/* driver.c - runs a subcommand (see driver.h). */
#include "driver.h"

#include "signals.h"
#include "startup.h"
#include "threads.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int cli_model(cli_base *b, tsb_path path, tsb_model *model)
{
    int rc = cli_material_build(&b->mat, b->cmd, path, model);
    if (rc == CLI_OK)
        cli_material_detail(&b->mat, b->cmd, model);
    return rc;
}

int cli_work_start(cli_base *b)
{
    if (cli_signals_install() != 0) {
        cli_error(b->cmd, "cannot install signal handlers: %s",
                  strerror(errno));
        return CLI_FAIL;
    }
    cli_threads_ready(b->cmd, &b->threads);
    if (b->self->describe)
        b->self->describe(b);
    cli_progress_begin(&b->progress, b->cmd);
    return CLI_OK;
}

/* work() under the signal handlers and the bar, and its ending. */
static int long_work(cli_base *b)
{
    const cli_command *cmd = b->self;
    tsb_diag diag;
    tsb_status st;
    int rc = cli_work_start(b);

    if (rc != CLI_OK)
        return rc;
    diag.message[0] = '\0';
    st = cmd->work(b, &diag);
    cli_progress_end(&b->progress, st == TSB_OK);
    /* A signal that came after the last progress call finds the file
     * complete and renamed: then the work has succeeded and it stays. */
    if (st == TSB_OK) {
        cli_detail_written(b->cmd, b->output,
                           cli_progress_elapsed(&b->progress));
        return CLI_OK;
    }
    if (cli_interrupted()) {
        cli_error(b->cmd, "interrupted");
        return CLI_FAIL;
    }
    if (st == TSB_ERR_CANCELLED) /* by a failed write to stdout, stderr */
        return cli_streams_fail(b->cmd);
    if (cmd->failed)
        return cmd->failed(b, st, &diag);
    return cli_status(b->cmd, b->output, st, &diag);
}

int cli_streams_fail(const char *cmd)
{
    /* With standard error unusable no message is possible. */
    if (!ferror(stderr) && cli_stdout_flush() != 0)
        cli_error(cmd, "cannot write to standard output: %s", cli_stdout_why());
    return CLI_FAIL;
}

/* The output of a run that failed at its end, if it is a regular file
 * (never a device such as /dev/null). */
static void remove_output(const char *path)
{
    struct stat st;
    if (path && lstat(path, &st) == 0 && S_ISREG(st.st_mode))
        remove(path);
}

int cli_drive(const cli_command *cmd, int argc, char **argv)
{
    cli_base *b = calloc(1, cmd->size);
    int rc;

    if (!b) {
        cli_error(cmd->name, "out of memory");
        return CLI_FAIL;
    }
    b->self = cmd;
    b->cmd = cmd->name;
    cli_material_init(&b->mat);
    if (cmd->init)
        cmd->init(b);
    rc = cli_parse(b, argc, argv);
    if (rc < 0) {
        rc = CLI_OK; /* the help was printed */
    } else if (rc == CLI_OK) {
        cli_report_init(b->quiet, b->verbose, b->progress_forced);
        if (!b->quiet)
            cli_startup_warn(NULL);
        rc = cmd->run(b);
        if (rc == CLI_OK && cmd->work)
            rc = long_work(b);
        /* A write to stdout or stderr that failed (closed, a closed pipe
         * with SIGPIPE ignored, a full disk) fails the run, and its
         * output goes: a file next to lost output is not what was asked
         * for. */
        if (rc == CLI_OK && cli_streams_failed()) {
            remove_output(b->output);
            rc = cli_streams_fail(b->cmd);
        }
    }
    free(b);
    return rc;
}
