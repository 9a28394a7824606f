/* Animated GIFs of rendered frames, written durably (rg_ofile: a reader sees the whole file or
 * none). Frames are quantized to one fixed palette: the renderer's solid colours, kept exact, and
 * a 6x6x6 colour cube for the blended edges; the same frames give the same bytes. */
#ifndef RG_APPS_GIF_H
#define RG_APPS_GIF_H

#include <stddef.h>
#include <stdint.h>

typedef struct gif_writer gif_writer;

/* Starts a looping GIF of width x height frames at path, each shown for delay_cs hundredths of a
 * second. Returns 0, or a negative code with a message in err (the target is untouched). */
int gif_open(const char *path, int width, int height, int delay_cs, gif_writer **out, char *err, size_t errlen);

/* The temporary file g writes until its commit (rg_ofile_temp), or NULL. */
const char *gif_temp(const gif_writer *g);

/* Appends one frame: width * height * 3 bytes of RGB, row-major (rg_render_frame's layout). */
int gif_frame(gif_writer *g, const uint8_t *rgb, char *err, size_t errlen);

/* Finishes the file and moves it into place, then frees g. On failure nothing is left behind. */
int gif_commit(gif_writer *g, char *err, size_t errlen);

/* Drops the file and frees g; NULL is allowed. */
void gif_abort(gif_writer *g);

#endif
