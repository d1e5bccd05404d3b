/* rng.h - the program's one random number generator: splitmix64 (Steele,
 * Lea and Flood 2014), the same numbers for a seed on every machine. bench
 * draws its pairs and bins with it, sample its directions. */
#ifndef TSB_CLI_RNG_H
#define TSB_CLI_RNG_H

#include <stdint.h>

typedef struct cli_rng {
    uint64_t s; /* the state; set it to the seed */
} cli_rng;

/* The next 64 bits. */
uint64_t cli_rng_u64(cli_rng *r);
/* Uniform in [0, 1): the top 53 bits. */
double cli_rng_unit(cli_rng *r);

#endif
