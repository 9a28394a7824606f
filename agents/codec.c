#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "codec.h"
#include "rocketgym/error.h"

static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

char *rg_pack(const void *data, size_t len)
{
    uLongf zlen = compressBound((uLong)len);
    unsigned char *z = malloc(zlen);
    if (!z || compress2(z, &zlen, data, (uLong)len, 6) != Z_OK) {
        free(z);
        return NULL;
    }
    size_t n = (size_t)zlen, olen = 4 * ((n + 2) / 3);
    char *out = malloc(olen + 1);
    if (!out) {
        free(z);
        return NULL;
    }
    size_t o = 0;
    for (size_t i = 0; i < n; i += 3) {
        uint32_t v = (uint32_t)z[i] << 16 | (i + 1 < n ? (uint32_t)z[i + 1] << 8 : 0) | (i + 2 < n ? z[i + 2] : 0);
        out[o++] = b64[(v >> 18) & 63];
        out[o++] = b64[(v >> 12) & 63];
        out[o++] = i + 1 < n ? b64[(v >> 6) & 63] : '=';
        out[o++] = i + 2 < n ? b64[v & 63] : '=';
    }
    out[o] = '\0';
    free(z);
    return out;
}

static int b64_value(char c)
{
    const char *p = c ? strchr(b64, c) : NULL;
    return p ? (int)(p - b64) : -1;
}

int rg_unpack(const char *text, void *out, size_t len)
{
    size_t n = strlen(text);
    if (n % 4)
        return RG_EPARSE;
    unsigned char *z = malloc(n / 4 * 3 + 1);
    if (!z)
        return RG_ENOMEM;
    size_t zl = 0;
    for (size_t i = 0; i < n; i += 4) {
        int v[4];
        for (size_t k = 0; k < 4; k++) {
            v[k] = text[i + k] == '=' && i + 4 == n && k >= 2 ? 0 : b64_value(text[i + k]);
            if (v[k] < 0) {
                free(z);
                return RG_EPARSE;
            }
        }
        uint32_t w = (uint32_t)v[0] << 18 | (uint32_t)v[1] << 12 | (uint32_t)v[2] << 6 | (uint32_t)v[3];
        z[zl++] = (unsigned char)(w >> 16);
        if (text[i + 2] != '=')
            z[zl++] = (unsigned char)(w >> 8);
        if (text[i + 3] != '=')
            z[zl++] = (unsigned char)w;
    }
    uLongf olen = (uLongf)len;
    int zrc = uncompress(out, &olen, z, (uLong)zl);
    free(z);
    return zrc == Z_OK && olen == (uLongf)len ? RG_OK : RG_EPARSE;
}
