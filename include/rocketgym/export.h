/* RG_API marks the symbols exported from the shared libraries (librocketgym, librocketgym_agents,
 * librocketgym_analysis); everything else is hidden. Static consumers get RG_STATIC from the
 * CMake targets; it changes nothing for GCC and Clang, which need no import attribute.
 * RG_PRINTF(f, a) marks a printf-like function (format argument f, first variadic a). */
#ifndef RG_EXPORT_H
#define RG_EXPORT_H

#if defined(RG_BUILDING) && !defined(RG_STATIC) && (defined(__GNUC__) || defined(__clang__))
#define RG_API __attribute__((visibility("default")))
#else
#define RG_API
#endif

#if defined(__GNUC__) || defined(__clang__)
#define RG_PRINTF(f, a) __attribute__((format(printf, f, a)))
#else
#define RG_PRINTF(f, a)
#endif

#endif
