/* cmd_lookup.c - "tsbrdf lookup": values of a MERL .binary table at paper
 * angles, read back exactly as MERL's own reader does (nearest bin). */
#include "cli.h"

#include "driver.h"
#include "triples.h"

#include <tsbrdf.h>

#include <math.h>

/* M_PI is XSI, not C99/POSIX; the literal is the same double. */
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static const cli_help help = {
    "FILE [PSI THETA PHI]",
    "Reads the MERL .binary table FILE and prints, as one line 'R G B' with\n"
    "17 significant digits, the value of the bin that holds the direction\n"
    "pair, exactly as MERL's reader (BRDFRead.cpp lookup_brdf_val) computes\n"
    "it: nearest bin, no interpolation, stored value times the channel's\n"
    "scale. The light is at theta_in = PSI, phi_in = 180 degrees (w_i =\n"
    "(-sin PSI, 0, cos PSI)), the viewer at theta_out = THETA, phi_out = "
    "PHI.\n"
    "Directions below the horizon give 0 0 0, as in eval.\n\n" CLI_TRIPLES_HELP,
    "  0  every triple was printed\n"
    "  1  FILE is missing, unreadable, of the wrong size or not a MERL "
    "table;\n"
    "     a malformed line on standard input; standard output not writable\n"
    "  2  a usage error: an unknown option, no FILE, a bad angle on the\n"
    "     command line, or a number of angles other than 0 or 3",
    NULL};

typedef struct lookup_ctx {
    const double *table;
} lookup_ctx;

static double rad(double deg)
{
    return deg * (M_PI / 180.0);
}

static int lookup_one(void *p, const double a[3], long line)
{
    const lookup_ctx *l = p;
    double rgb[3] = {0, 0, 0};
    tsb_pair pair;

    (void)line;
    /* The horizon as the model (and so the bake) sees it, reduced exactly
     * in degrees; the angles are finite, so this cannot fail. */
    if (tsb_pair_from_angles(a[0], a[1], a[2], &pair) == TSB_OK && pair.above)
        tsb_merl_lookup(l->table, rad(a[0]), M_PI, rad(a[1]), rad(a[2]), rgb);
    return cli_triple_print(rgb);
}

static int run(cli_base *b)
{
    const char *cmd = b->cmd;
    double *table = NULL, a[3];
    lookup_ctx l;
    tsb_diag diag;
    tsb_status st;
    int rc;

    if (b->nwords == 0)
        return cli_usage(cmd, "no table given (FILE [PSI THETA PHI])");
    if (b->nwords != 1 && b->nwords != 4)
        return cli_usage(cmd,
                         "give three angles PSI THETA PHI after FILE, or "
                         "none to read them from standard input (got %d)",
                         b->nwords - 1);
    if (b->nwords == 4 &&
        (rc = cli_triple_parse(cmd, b->words + 1, a)) != CLI_OK)
        return rc;

    diag.message[0] = '\0';
    st = tsb_merl_read(b->words[0], &table, &diag);
    if (st != TSB_OK)
        return cli_status(cmd, b->words[0], st, &diag);
    l.table = table;
    rc = b->nwords == 4 ? lookup_one(&l, a, 0)
                        : cli_triples_stdin(cmd, lookup_one, &l);
    tsb_free(table);
    return rc;
}

/* It has no options of its own. */
const cli_command cli_lookup_command = {
    .name = "lookup", .summary = "read values back from a MERL .binary table",
    .help = &help, .words = 4, .size = sizeof(cli_base), .run = run};
