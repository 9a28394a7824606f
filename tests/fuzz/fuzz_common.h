/* Shared helpers of the fuzz targets. */
#ifndef RG_FUZZ_COMMON_H
#define RG_FUZZ_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A copy of the input in a buffer of exactly size bytes (no NUL after it), so AddressSanitizer
 * catches any read past the length the loader was given. */
static inline char *rg_fuzz_copy(const uint8_t *data, size_t size)
{
    char *text = malloc(size ? size : 1);
    if (!text)
        abort();
    if (size)
        memcpy(text, data, size);
    return text;
}

/* Every error is a message that begins "LABEL: " (the file named first). */
static inline void rg_fuzz_check_error(const char *err, const char *label)
{
    size_t n = strlen(label);
    if (strncmp(err, label, n) != 0 || strncmp(err + n, ": ", 2) != 0 || !err[n + 2]) {
        fprintf(stderr, "error message does not name the file %s: '%s'\n", label, err);
        abort();
    }
}

#endif
