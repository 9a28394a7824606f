/* Internal: printf's "%.6f" and "%" PRId64, without printf (progress.csv's rows are most of what
 * rank 0 of train --mpi does that the other ranks do not). */
#ifndef RG_FIXED6_H
#define RG_FIXED6_H

#include <stddef.h>
#include <stdint.h>

/* Writes x as snprintf(out, room, "%.6f", x) does, byte for byte (in the default rounding mode),
 * and returns the same value. Values of magnitude below 1e12 are converted exactly here (round
 * half to even on the exact binary value, as glibc does); others, and nan and inf, by snprintf. */
int rg_fixed6(char *out, size_t room, double x);

/* Writes v in decimal into out (room for 21 bytes) and returns its length; no terminator. */
size_t rg_int64_text(char *out, int64_t v);

#endif
