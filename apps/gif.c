/* The GIF writer over giflib's encoder and rg_ofile. */
#include "gif.h"

#include <gif_lib.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io.h"
#include "rocketgym/error.h"
#include "rocketgym/render.h"

#define CUBE 6 // levels per channel of the cube

struct gif_writer {
    GifFileType *gif;
    rg_ofile *file;
    char *path; // for messages
    int width, height, delay_cs;
    uint8_t lut[1 << 15]; // palette index of each 5-5-5 colour
    GifByteType *line;
};

static int write_out(GifFileType *gif, const GifByteType *data, int len)
{
    gif_writer *g = gif->UserData;
    if (len > 0 && rg_ofile_write(g->file, data, (size_t)len) != RG_OK)
        return 0; // giflib reports a short write as an error
    return len;
}

/* The palette: the renderer's colours first, then the cube; unused entries black. */
static void palette(GifColorType *map, int *count)
{
    int n = 0;
    for (int c = 0; c < RG_COLOUR_COUNT; c++, n++) {
        uint8_t rgb[3];
        rg_render_colour(c, rgb);
        map[n] = (GifColorType){rgb[0], rgb[1], rgb[2]};
    }
    for (int r = 0; r < CUBE; r++)
        for (int gg = 0; gg < CUBE; gg++)
            for (int b = 0; b < CUBE; b++, n++)
                map[n] = (GifColorType){(GifByteType)(r * 51), (GifByteType)(gg * 51), (GifByteType)(b * 51)};
    *count = n;
}

static int key(int r, int g, int b) { return (r >> 3) << 10 | (g >> 3) << 5 | (b >> 3); }

/* Nearest palette entry of every 5-5-5 colour; then each solid colour's own bucket maps to it. */
static void build_lut(gif_writer *g, const GifColorType *map, int count)
{
    for (int k = 0; k < 1 << 15; k++) {
        int r = (k >> 10) << 3 | 4, gg = (k >> 5 & 31) << 3 | 4, b = (k & 31) << 3 | 4, best = 0;
        long bestd = -1;
        for (int i = 0; i < count; i++) {
            long dr = r - map[i].Red, dg = gg - map[i].Green, db = b - map[i].Blue;
            long d = dr * dr + dg * dg + db * db;
            if (bestd < 0 || d < bestd)
                bestd = d, best = i;
        }
        g->lut[k] = (uint8_t)best;
    }
    for (int c = 0; c < RG_COLOUR_COUNT; c++)
        g->lut[key(map[c].Red, map[c].Green, map[c].Blue)] = (uint8_t)c;
}

const char *gif_temp(const gif_writer *g) { return rg_ofile_temp(g->file); }

/* "PATH: write failed: REASON" when the file's write failed (giflib only guesses "disk full?"),
 * else "PATH: gif: WHAT: giflib's message". */
static int gif_fail(const gif_writer *g, const rg_ofile *f, char *err, size_t errlen, const char *what, int code)
{
    int e = f ? rg_ofile_errno(f) : 0;
    if (err && errlen && e)
        snprintf(err, errlen, "%s: write failed: %s", g->path, strerror(e));
    else if (err && errlen)
        snprintf(err, errlen, "%s: gif: %s: %s", g->path, what, GifErrorString(code) ? GifErrorString(code) : "error");
    return RG_EIO;
}

int gif_open(const char *path, int width, int height, int delay_cs, gif_writer **out, char *err, size_t errlen)
{
    *out = NULL;
    gif_writer *g = calloc(1, sizeof *g);
    GifByteType *line = malloc((size_t)width);
    char *name = strdup(path);
    if (!g || !line || !name) {
        free(g);
        free(line);
        free(name);
        snprintf(err, errlen, "gif: out of memory");
        return RG_ENOMEM;
    }
    g->line = line;
    g->path = name;
    g->width = width;
    g->height = height;
    g->delay_cs = delay_cs;
    int rc = rg_ofile_open(path, 0, &g->file, err, errlen), code = 0;
    if (rc) {
        free(line);
        free(name);
        free(g);
        return rc;
    }
    GifColorType colours[256] = {{0, 0, 0}};
    int count;
    palette(colours, &count);
    build_lut(g, colours, count);
    ColorMapObject *map = GifMakeMapObject(256, colours);
    g->gif = map ? EGifOpen(g, write_out, &code) : NULL;
    if (!g->gif) {
        GifFreeMapObject(map);
        gif_fail(g, g->file, err, errlen, "cannot start the encoder", code);
        gif_abort(g);
        return RG_EIO;
    }
    EGifSetGifVersion(g->gif, true);
    static const GifByteType loop[3] = {1, 0, 0}; // NETSCAPE2.0: repeat forever
    int ok = EGifPutScreenDesc(g->gif, width, height, 8, 0, map) == GIF_OK &&
             EGifPutExtensionLeader(g->gif, APPLICATION_EXT_FUNC_CODE) == GIF_OK &&
             EGifPutExtensionBlock(g->gif, 11, "NETSCAPE2.0") == GIF_OK &&
             EGifPutExtensionBlock(g->gif, 3, loop) == GIF_OK && EGifPutExtensionTrailer(g->gif) == GIF_OK;
    GifFreeMapObject(map);
    if (!ok) {
        gif_fail(g, g->file, err, errlen, "cannot start", g->gif->Error);
        gif_abort(g);
        return RG_EIO;
    }
    *out = g;
    return RG_OK;
}

int gif_frame(gif_writer *g, const uint8_t *rgb, char *err, size_t errlen)
{
    GraphicsControlBlock gcb = {DISPOSAL_UNSPECIFIED, false, g->delay_cs, NO_TRANSPARENT_COLOR};
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    if (EGifPutExtension(g->gif, GRAPHICS_EXT_FUNC_CODE, 4, ext) != GIF_OK ||
        EGifPutImageDesc(g->gif, 0, 0, g->width, g->height, false, NULL) != GIF_OK)
        return gif_fail(g, g->file, err, errlen, "frame", g->gif->Error);
    for (int y = 0; y < g->height; y++) {
        const uint8_t *p = rgb + (size_t)y * (size_t)g->width * 3;
        for (int x = 0; x < g->width; x++, p += 3)
            g->line[x] = g->lut[key(p[0], p[1], p[2])];
        if (EGifPutLine(g->gif, g->line, g->width) != GIF_OK)
            return gif_fail(g, g->file, err, errlen, "frame", g->gif->Error);
    }
    return RG_OK;
}

int gif_commit(gif_writer *g, char *err, size_t errlen)
{
    int code = 0, rc = RG_OK;
    int ok = EGifCloseFile(g->gif, &code) == GIF_OK;
    g->gif = NULL;
    rg_ofile *f = g->file;
    if (!ok) {
        rc = gif_fail(g, f, err, errlen, "cannot finish", code);
        rg_ofile_abort(f);
    } else {
        rc = rg_ofile_commit(f, err, errlen);
    }
    free(g->line);
    free(g->path);
    free(g);
    return rc;
}

void gif_abort(gif_writer *g)
{
    if (!g)
        return;
    if (g->gif)
        EGifCloseFile(g->gif, NULL);
    rg_ofile_abort(g->file);
    free(g->line);
    free(g->path);
    free(g);
}
