/* The one place the version lives. The shared libraries' SONAMEs are lib<name>.so.RG_VERSION_MAJOR;
 * what bumps each part is the ABI policy of docs/c-library.md. */
#ifndef RG_VERSION_H
#define RG_VERSION_H

#include "rocketgym/export.h"

#define RG_VERSION_MAJOR 1
#define RG_VERSION_MINOR 0
#define RG_VERSION_PATCH 0
#define RG_VERSION_STRING "1.0.0"

#ifdef __cplusplus
extern "C" {
#endif

/* Returns the library's version as "MAJOR.MINOR.PATCH"; a static string, never freed. */
RG_API const char *rg_version(void);

/* Returns the library's version as MAJOR*10000 + MINOR*100 + PATCH. */
RG_API int rg_version_number(void);

#ifdef __cplusplus
}
#endif
#endif
