/* Internal: a stroke font of line segments (digits, A-Z, and . - + / : % space), so text is the
 * same on every machine and needs no font files. */
#ifndef RG_RENDER_FONT_H
#define RG_RENDER_FONT_H

#include <cairo.h>

/* Horizontal advance of one character, in units of the glyph height. */
#define RG_FONT_ADVANCE (6.0 / 6.0)

/* Adds the strokes of text to cr's path, the top-left of the first glyph at (x, y), glyphs
 * size pixels high (lowercase letters are drawn as capitals, unknown characters as spaces).
 * The caller strokes the path. */
void rg_font_path(cairo_t *cr, double x, double y, double size, const char *text);

#endif
