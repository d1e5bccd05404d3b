/* triples.h - the angles PSI THETA PHI of eval and lookup: three words on
 * the command line, or one triple per line of standard input. */
#ifndef TSB_CLI_TRIPLES_H
#define TSB_CLI_TRIPLES_H

#include <stddef.h>

/* The help paragraph both commands print about standard input. */
#define CLI_TRIPLES_HELP                                                     \
    "With no angles, reads standard input: one 'PSI THETA PHI' a line,\n"    \
    "numbers separated by blanks, and prints one line for each, in order.\n" \
    "Lines that are empty or blank and lines whose first non-blank\n"        \
    "character is '#' are skipped. A malformed line (not exactly three\n"    \
    "finite numbers) stops the command with exit status 1 and a message\n"   \
    "naming its line number; the lines before it have been printed. A\n"  \
    "line may be at most 4096 bytes long."

/* The longest line read from standard input, in bytes (newline excluded). */
#define CLI_MAX_LINE 4096

/* Handles one triple; line is its line number on standard input, 0 for
 * the command line. Returns CLI_OK to go on, else the exit status. */
typedef int (*cli_triple_fn)(void *ctx, const double angles[3], long line);

/* Parses the three command-line words (usage error: CLI_USAGE). */
int cli_triple_parse(const char *cmd, const char *const words[3],
                     double angles[3]);

/* Calls each() for every triple on standard input. CLI_FAIL on a
 * malformed line or a read error, else what each() returned. */
int cli_triples_stdin(const char *cmd, cli_triple_fn each, void *ctx);

/* Prints one result line "R G B" with 17 significant digits. CLI_FAIL
 * once stdout has failed (main() reports it), so a long input stops early
 * rather than compute into a full disk. */
int cli_triple_print(const double rgb[3]);

/* "(45, 30, 0)" for messages, and "line 3: " prefixes. */
void cli_triple_where(char *buf, size_t len, const double angles[3],
                      long line);

#endif
