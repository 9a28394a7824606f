/* RG_API marks the symbols exported from librocketgym; everything else is hidden. */
#ifndef RG_EXPORT_H
#define RG_EXPORT_H

#if defined(RG_STATIC)
#define RG_API
#elif defined(RG_BUILDING)
#define RG_API __attribute__((visibility("default")))
#else
#define RG_API
#endif

#endif
