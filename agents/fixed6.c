/* "%.6f" by integer arithmetic: x = M 2^E exactly, so x 10^6 rounds exactly to an integer. */
#include "fixed6.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

size_t rg_int64_text(char *out, int64_t v)
{
    char tmp[24];
    size_t n = 0, k = 0;
    uint64_t u = v < 0 ? 0 - (uint64_t)v : (uint64_t)v;
    do {
        tmp[n++] = (char)('0' + u % 10);
        u /= 10;
    } while (u);
    if (v < 0)
        out[k++] = '-';
    while (n)
        out[k++] = tmp[--n];
    return k;
}

int rg_fixed6(char *out, size_t room, double x)
{
#ifdef __SIZEOF_INT128__
    double a = fabs(x);
    if (a < 1e12 && room >= 24) { // at most 13 + 1 + 6 characters and the terminator
        int e;
        double f = frexp(a, &e); // a = f 2^e, f in [0.5, 1) (or 0)
        uint64_t m = (uint64_t)ldexp(f, 53);
        int s = 53 - e; // a = m 2^-s; s > 13 since a < 2^40
        unsigned __int128 n = (unsigned __int128)m * 1000000u, q = 0;
        if (s < 127) { // else a 10^6 < 2^73 2^-127: rounds to 0
            q = n >> s;
            unsigned __int128 r = n - (q << s), half = (unsigned __int128)1 << (s - 1);
            q += r > half || (r == half && (q & 1));
        }
        uint64_t units = (uint64_t)(q / 1000000u), frac = (uint64_t)(q % 1000000u);
        size_t k = 0;
        if (signbit(x))
            out[k++] = '-';
        k += rg_int64_text(out + k, (int64_t)units);
        out[k++] = '.';
        for (int d = 5; d >= 0; d--, frac /= 10)
            out[k + (size_t)d] = (char)('0' + frac % 10);
        k += 6;
        out[k] = '\0';
        return (int)k;
    }
#endif
    return snprintf(out, room, "%.6f", x);
}
