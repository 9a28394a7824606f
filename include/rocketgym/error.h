/* Error codes: 0 is success, every error is negative. */
#ifndef RG_ERROR_H
#define RG_ERROR_H

#include "rocketgym/export.h"

#define RG_OK 0
#define RG_EINVAL (-1)    /* an argument is invalid (NULL where not allowed, out of range) */
#define RG_ENOMEM (-2)    /* out of memory */
#define RG_EIO (-3)       /* a file could not be read or written */
#define RG_EPARSE (-4)    /* a file is not well-formed (JSON, CSV, zlib) */
#define RG_ECONFIG (-5)   /* a file is well-formed but a value is invalid */
#define RG_ERANGE (-6)    /* an action is outside the action space */
#define RG_ELIMIT (-7)    /* a size limit was exceeded */
#define RG_ESTATE (-8)    /* a call came in the wrong order (step before reset, after the end) */
#define RG_EMISMATCH (-9) /* a file was made for another configuration */
#define RG_EVERSION (-10) /* a file has an unknown kind or version */
#define RG_ENUMERIC (-11) /* a computation produced a non-finite number */
#define RG_ETHREAD (-12)  /* a worker thread could not be created */

#ifdef __cplusplus
extern "C" {
#endif

/* Returns a static English description of an error code; never NULL, never freed. */
RG_API const char *rg_strerror(int code);

#ifdef __cplusplus
}
#endif
#endif
