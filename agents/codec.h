/* Internal: base64 text of zlib-compressed bytes, for tables inside JSON files. */
#ifndef RG_CODEC_H
#define RG_CODEC_H

#include <stddef.h>

/* Compresses len bytes with zlib and returns malloc'd NUL-terminated base64 text, or NULL. */
char *rg_pack(const void *data, size_t len);

/* Decodes base64 text and inflates exactly len bytes into out. Returns 0, or a negative code
 * (RG_EPARSE for bad base64, a corrupt stream or a length mismatch). */
int rg_unpack(const char *text, void *out, size_t len);

#endif
