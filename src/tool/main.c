/* main.c - the tsbrdf program: the list of subcommands, the global
 * options (--help, --version) and the one place the exit status is
 * decided, after stdout has been flushed and checked. */
#include "cli.h"

#include "driver.h"
#include "signals.h"
#include "startup.h"

#include <tsbrdf.h>

#include <errno.h>
#include <signal.h>
#include <string.h>

/* In the order 'tsbrdf --help' lists them; each is defined in its file. */
static const cli_command *const commands[] = {
    &cli_eval_command,      &cli_bake_command,  &cli_lookup_command,
    &cli_lobes_command,     &cli_slice_command, &cli_info_command,
    &cli_albedo_command,    &cli_sample_command, &cli_plot_command,
    &cli_materials_command, &cli_bench_command,
};
#define COMMAND_COUNT (sizeof commands / sizeof commands[0])

static const cli_command *find_command(const char *name)
{
    size_t i;
    for (i = 0; i < COMMAND_COUNT; i++)
        if (strcmp(commands[i]->name, name) == 0)
            return commands[i];
    return NULL;
}

static void print_usage(FILE *out)
{
    size_t i;

    fputs("usage: tsbrdf COMMAND [OPTIONS] [ARGUMENTS]\n"
          "       tsbrdf help COMMAND | tsbrdf --help | tsbrdf --version\n\n"
          "Evaluates the Torrance-Sparrow (1967) BRDF and writes it as "
          "the files\n"
          "renderers and viewers read: MERL .binary tables and RGL .bsdf "
          "files\n"
          "(bake), OpenEXR lobe images and image slices (lobes, slice), "
          "SVG plots of\n"
          "the paper's figures (plot, and bench's report); or prints values "
          "(eval,\n"
          "lookup, albedo, info, sample, materials). Angles are in "
          "degrees: PSI is\n"
          "the incidence angle, THETA and PHI the viewing direction (PHI = "
          "0 on the\n"
          "specular side). Any finite angle is accepted; directions below "
          "the\n"
          "horizon give 0.\n\n"
          "Commands:\n",
          out);
    for (i = 0; i < COMMAND_COUNT; i++)
        fprintf(out, "  %-11s %s\n", commands[i]->name, commands[i]->summary);
    fputs("\nOptions:\n"
          "  -h, --help  print this help and exit\n"
          "  --version   print the version and exit\n\n"
          "'tsbrdf COMMAND --help' tells a command's options. Every "
          "command takes -q\n"
          "(nothing on standard error but errors) and -v (details "
          "there); bake,\n"
          "lobes, slice and bench show a progress bar when standard "
          "error is a\n"
          "terminal and the work takes longer than a moment (--progress: "
          "also\n"
          "elsewhere, as lines).\n\n"
          "Exit status:\n"
          "  0 success, 1 a runtime failure (a file, malformed input, "
          "standard\n"
          "  output or error not writable), 2 a usage error; a signal "
          "during bake,\n"
          "  lobes, slice or bench ends tsbrdf by that signal (128+N) once "
          "its\n"
          "  temporary is removed. Diagnostics go to standard error, each "
          "line\n"
          "  starting 'tsbrdf: '; data goes to standard output.\n",
          out);
}

/* "tsbrdf help [COMMAND]". */
static int run_help(int argc, char **argv)
{
    const cli_command *cmd;

    if (argc == 1) {
        print_usage(stdout);
        return CLI_OK;
    }
    if (argc > 2)
        return cli_usage("help", "too many arguments (give one command)");
    cmd = find_command(argv[1]);
    if (!cmd) {
        cli_error(NULL, "help: unknown command '%s'", argv[1]);
        return cli_hint(NULL);
    }
    cli_help_print(cmd, stdout);
    return CLI_OK;
}

static int dispatch(int argc, char **argv)
{
    const char *word = argc > 1 ? argv[1] : NULL;
    const cli_command *cmd;

    if (!word) {
        cli_error(NULL, "no command given");
        return cli_hint(NULL);
    }
    if (strcmp(word, "-h") == 0 || strcmp(word, "--help") == 0)
        return run_help(1, argv + 1);
    if (strcmp(word, "--version") == 0) {
        if (argc > 2)
            return cli_usage(NULL, "--version takes no arguments");
        printf("tsbrdf %s\n", tsb_version());
        return CLI_OK;
    }
    if (strcmp(word, "help") == 0)
        return run_help(argc - 1, argv + 1);
    if (word[0] == '-') {
        cli_error(NULL, "unknown option '%s'", word);
        return cli_hint(NULL);
    }
    cmd = find_command(word);
    if (!cmd) {
        cli_error(NULL, "unknown command '%s'", word);
        return cli_hint(NULL);
    }
    return cli_drive(cmd, argc - 1, argv + 1);
}

int main(int argc, char **argv)
{
    int rc;
    const char *name;

    /* Descriptors 0-2 open and OMP_NUM_THREADS checked (startup.h):
     * already done before libgomp's constructor where .preinit_array
     * exists, else now. */
    if (cli_startup() != 0) {
        /* Nothing can be printed reliably: a standard descriptor is
         * closed and /dev/null cannot take its place. */
        return CLI_FAIL;
    }
    cli_signals_startup();
    rc = dispatch(argc, argv);
    name = argc > 1 && find_command(argv[1]) ? argv[1] : NULL;

    /* Data that did not reach stdout (a full disk, a closed pipe) is a
     * failure even if the command itself succeeded; so is a diagnostic
     * that could not be written (no message is then possible). */
    if (cli_stdout_flush() != 0) {
        if (rc == CLI_OK)
            cli_error(name, "cannot write to standard output: %s",
                      cli_stdout_why());
        if (rc == CLI_OK)
            rc = CLI_FAIL;
    }
    if (ferror(stderr) && rc == CLI_OK)
        rc = CLI_FAIL;
    /* A signal during the work: everything is cleaned up, and the process
     * ends by that signal, as its default action would have (128 + N). */
    cli_signals_reraise();
    return rc;
}
