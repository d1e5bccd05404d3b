/* rng.c - splitmix64 (rng.h). */
#include "rng.h"

uint64_t cli_rng_u64(cli_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

double cli_rng_unit(cli_rng *r)
{
    return (double)(cli_rng_u64(r) >> 11) * (1.0 / 9007199254740992.0);
}
