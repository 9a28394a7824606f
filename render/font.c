/* The stroke font: each glyph is polylines on a grid 4 wide and 6 high (y down), written as
 * digit pairs "xy", polylines separated by spaces. */
#include "font.h"

#include <ctype.h>

static const char *glyph(int c)
{
    static const char *const digits[10] = {"0040460600 0640", "1120 2026 1636", "004043030646", "00404606 0343",
                                           "000343 4046",     "400003434606",   "400006464303", "004016",
                                           "0040460600 0343", "430300404606"};
    static const char *const letters[26] = {"0602204246 0343", "06003041423303 3344453606",
                                            "40000646",        "06003041453606",
                                            "40000646 0333",   "400006 0333",
                                            "400006464323",    "0006 4046 0343",
                                            "0040 2026 0646",  "40460604",
                                            "0006 400346",     "000646",
                                            "0600234046",      "06004640",
                                            "0040460600",      "0600404303",
                                            "0040460600 2446", "0600404303 1346",
                                            "400003434606",    "0040 2026",
                                            "00064640",        "002640",
                                            "0016233640",      "0046 4006",
                                            "002340 2326",     "00400646"};
    if (c >= '0' && c <= '9')
        return digits[c - '0'];
    if (c >= 'A' && c <= 'Z')
        return letters[c - 'A'];
    switch (c) {
    case '.': return "2526";
    case '-': return "0343";
    case '+': return "0343 2125";
    case '/': return "0640";
    case ':': return "2122 2425";
    case '%': return "0640 0010 3646";
    default: return "";
    }
}

void rg_font_path(cairo_t *cr, double x, double y, double size, const char *text)
{
    const double u = size / 6.0;
    for (; *text; text++, x += RG_FONT_ADVANCE * size) {
        const char *g = glyph(toupper((unsigned char)*text));
        int first = 1;
        for (; *g; g++) {
            if (*g == ' ') {
                first = 1;
                continue;
            }
            double px = x + (g[0] - '0') * u, py = y + (g[1] - '0') * u;
            g++;
            if (first)
                cairo_move_to(cr, px, py);
            else
                cairo_line_to(cr, px, py);
            first = 0;
        }
    }
}
