/* fuzz.h - what the fuzz targets share (tests/fuzz/README.md). Each target
 * is one function that takes an input and returns NULL when every contract
 * of the functions it called held, or the one that broke; memory errors and
 * undefined behaviour are the sanitizers' to find. libFuzzer calls it
 * through LLVMFuzzerTestOneInput (FUZZ_ENTRY); tests/test_fuzz_regressions.c
 * calls it on the seed corpus and on every crash found, in the normal
 * suite (built with TSB_FUZZ_NO_ENTRY). */
#ifndef TSB_FUZZ_H
#define TSB_FUZZ_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

const char *fuzz_merl_read_one(const uint8_t *data, size_t size);
const char *fuzz_info_one(const uint8_t *data, size_t size);
const char *fuzz_numbers_one(const uint8_t *data, size_t size);

/* A regular file of this process holding exactly data[0..size-1] (made on
 * the first call in $TMPDIR or /tmp, rewritten by each call, removed at
 * exit); NULL if it cannot be written. */
const char *fuzz_file(const uint8_t *data, size_t size);

/* A broken contract is a crash to libFuzzer: it then saves the input. */
#ifdef TSB_FUZZ_NO_ENTRY
#define FUZZ_ENTRY(fn)
#else
#define FUZZ_ENTRY(fn)                                                       \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);            \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)             \
    {                                                                        \
        const char *why = fn(data, size);                                    \
        if (why) {                                                           \
            fprintf(stderr, "%s: contract broken: %s\n", #fn, why);          \
            abort();                                                         \
        }                                                                    \
        return 0;                                                            \
    }
#endif

#endif
