#include "rocketgym/version.h"
#include "rocketgym/error.h"

const char *rg_version(void) { return RG_VERSION_STRING; }

int rg_version_number(void) { return RG_VERSION_MAJOR * 10000 + RG_VERSION_MINOR * 100 + RG_VERSION_PATCH; }

const char *rg_strerror(int code)
{
    switch (code) {
    case RG_OK: return "success";
    case RG_EINVAL: return "invalid argument";
    case RG_ENOMEM: return "out of memory";
    case RG_EIO: return "input/output error";
    case RG_EPARSE: return "malformed file";
    case RG_ECONFIG: return "invalid value";
    case RG_ERANGE: return "action out of range";
    case RG_ELIMIT: return "size limit exceeded";
    case RG_ESTATE: return "call out of order";
    case RG_EMISMATCH: return "file made for another configuration";
    case RG_EVERSION: return "unknown file kind or version";
    case RG_ENUMERIC: return "non-finite number";
    case RG_ETHREAD: return "thread creation failed";
    default: return "unknown error";
    }
}
