/* api/plot/svg_text.c — text of the SVG writer (api/plot/svg.h): text, width estimates, labels
 * placed clear of each other, legends. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/plot/svg.h"
#include "api/plot/svg_int.h"

void api_svg_text_px(api_svg *s,
                     double x,
                     double y,
                     double size,
                     api_anchor anchor,
                     const char *color,
                     int bold,
                     double rotate,
                     const char *text)
{
    if (isnan(x) || isnan(y))
        return;
    api_buf *b = &s->buf;
    api_buf_puts(b, "<text x=\"");
    api_buf_num(b, x);
    api_buf_puts(b, "\" y=\"");
    api_buf_num(b, y);
    api_buf_puts(b, "\" font-size=\"");
    api_buf_num(b, size);
    api_buf_puts(b, "\"");
    if (anchor != API_ANCHOR_START)
        api_buf_printf(b, " text-anchor=\"%s\"", api_svg_anchor_name(anchor));
    if (bold)
        api_buf_puts(b, " font-weight=\"bold\"");
    if (rotate != 0) {
        api_buf_puts(b, " transform=\"rotate(");
        api_buf_num(b, rotate);
        api_buf_puts(b, " ");
        api_svg_xy(b, x, y);
        api_buf_puts(b, ")\"");
    }
    api_buf_puts(b, " fill=\"");
    api_buf_xml(b, color ? color : COLOR_TEXT);
    api_buf_puts(b, "\">");
    api_buf_xml(b, text);
    api_buf_puts(b, "</text>\n");
}

double api_svg_text_width(const char *text, double size)
{
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)text; p && *p; p++)
        if ((*p & 0xC0) != 0x80) /* count code points, not bytes */
            n++;
    return 0.58 * size * (double)n;
}

static int boxes_overlap(const double *a, const double *b)
{
    return a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3];
}

int api_svg_label(api_svg *s,
                  const api_panel *p,
                  double x,
                  double y,
                  double size,
                  const char *color,
                  const char *text)
{
    if (isnan(x) || isnan(y))
        return 0;
    double w = api_svg_text_width(text, size), h = size;
    /* Candidate baselines around the point: right/left x above/below, moving further
     * out in text-height steps. */
    for (int ring = 0; ring < 4; ring++) {
        for (int q = 0; q < 4; q++) {
            int right = q == 0 || q == 1, above = q == 0 || q == 2;
            double off = 5 + ring * (h + 2);
            double bx0 = right ? x + 5 : x - 5 - w;
            double by1 = above ? y - off : y + off + h; /* baseline */
            double box[4] = {bx0 - 1, by1 - h, bx0 + w + 1, by1 + 3};
            if (box[0] < p->x0 + 1 || box[2] > p->x0 + p->w - 1 || box[1] < p->y0 + 1 ||
                box[3] > p->y0 + p->h - 1)
                continue;
            int clash = 0;
            for (size_t i = 0; i < s->n_boxes && !clash; i++)
                clash = boxes_overlap(box, s->boxes[i]);
            if (clash)
                continue;
            if (ring > 0) { /* pushed away from its point: a leader says whose it is */
                double lx = right ? box[0] : box[2], ly = above ? box[3] : box[1];
                api_svg_line_px(s, x, y, lx, ly, "#777777", 0.6, NULL);
            }
            api_style halo = {NULL, 0, NULL, "#ffffff", 0.85};
            api_svg_rect_px(s, box[0], box[1], box[2] - box[0], box[3] - box[1], &halo);
            api_svg_text_px(s, bx0, by1, size, API_ANCHOR_START, color, 0, 0, text);
            api_svg_reserve(s, box[0], box[1], box[2], box[3]);
            return 1;
        }
    }
    return 0;
}

/* ---- legend --------------------------------------------------------------------------- */

void api_legend_init(api_legend *l)
{
    l->n = 0;
    l->n_more = 0;
}

/* Copy at most n - 1 bytes of src, cut on a UTF-8 boundary. */
static void copy_utf8(char *dst, size_t n, const char *src)
{
    size_t len = strlen(src);
    if (len >= n) {
        len = n - 1;
        while (len > 0 && ((unsigned char)src[len] & 0xC0) == 0x80)
            len--;
    }
    memcpy(dst, src, len);
    dst[len] = '\0';
}

void api_svg_fit_text(char *text, double size, double max_w)
{
    if (api_svg_text_width(text, size) <= max_w)
        return;
    /* Keep whole code points that fit with the ellipsis (3 bytes, replacing >= 1 byte). */
    size_t keep = (size_t)(max_w / (0.58 * size));
    keep = keep > 1 ? keep - 1 : 0;
    size_t bytes = 0, cps = 0;
    while (text[bytes] && cps < keep) {
        bytes++;
        while (((unsigned char)text[bytes] & 0xC0) == 0x80)
            bytes++;
        cps++;
    }
    size_t len = strlen(text);
    if (bytes + 3 > len) { /* the ellipsis must not be longer than what it replaces */
        while (bytes > 0 && bytes + 3 > len) {
            bytes--;
            while (bytes > 0 && ((unsigned char)text[bytes] & 0xC0) == 0x80)
                bytes--;
        }
    }
    memcpy(text + bytes, "\xE2\x80\xA6", 4);
}

double api_legend_width(const api_legend *l, double min_w, double max_w)
{
    double w = 0;
    for (size_t i = 0; i < l->n; i++)
        w = fmax(w, api_svg_text_width(l->e[i].label, 11));
    w += 50;
    return w < min_w ? min_w : w > max_w ? max_w : w;
}

void api_legend_add(
    api_legend *l, const char *label, const api_style *st, api_marker marker, const char *fill)
{
    if (l->n >= API_SVG_LEGEND_MAX) {
        l->n_more++;
        return;
    }
    api_legend_entry *e = &l->e[l->n++];
    copy_utf8(e->label, sizeof e->label, label ? label : "");
    if (st)
        e->style = *st;
    else
        e->style = (api_style){NULL, 0, NULL, NULL, 0};
    e->marker = marker;
    e->marker_fill = fill;
}

double api_svg_legend(api_svg *s, const api_legend *l, double x, double y, double w, double max_h)
{
    const double row = 17, pad = 6;
    size_t n = l->n, more = l->n_more;
    if (n == 0)
        return 0;
    size_t fit = (size_t)((max_h - 2 * pad) / row);
    if (fit < 1)
        fit = 1;
    if (n + (more ? 1 : 0) > fit) {
        size_t keep = fit > 1 ? fit - 1 : 0;
        more += n - keep;
        n = keep;
    }
    size_t rows = n + (more ? 1 : 0);
    double h = 2 * pad + row * (double)rows;
    api_buf_puts(&s->buf, "<g class=\"legend\">\n");
    api_style box = {"#bbbbbb", 1, NULL, "#ffffff", 0.92};
    api_svg_rect_px(s, x, y, w, h, &box);
    api_svg_reserve(s, x, y, x + w, y + h);
    double max_text = w - 46;
    for (size_t i = 0; i < n; i++) {
        const api_legend_entry *e = &l->e[i];
        double cy = y + pad + row * (double)i + row / 2;
        if (e->style.stroke)
            api_svg_line_px(s, x + 8, cy, x + 34, cy, e->style.stroke,
                            e->style.width > 0 ? e->style.width : 1.5, e->style.dash);
        else if (e->style.fill)
            api_svg_rect_px(s, x + 8, cy - 5, 26, 10, &e->style);
        if (e->marker != API_MARKER_NONE)
            api_svg_marker_px(s, x + 21, cy, e->marker, 8,
                              e->style.stroke ? e->style.stroke : COLOR_TEXT,
                              e->marker_fill ? e->marker_fill : "#ffffff");
        char lab[sizeof e->label];
        copy_utf8(lab, sizeof lab, e->label);
        api_svg_fit_text(lab, 11, max_text);
        api_svg_text_px(s, x + 40, cy + 4, 11, API_ANCHOR_START, COLOR_TEXT, 0, 0, lab);
    }
    if (more) {
        char t[48];
        snprintf(t, sizeof t, "+%zu more", more);
        double cy = y + pad + row * (double)n + row / 2;
        api_svg_text_px(s, x + 40, cy + 4, 11, API_ANCHOR_START, "#666666", 0, 0, t);
    }
    api_buf_puts(&s->buf, "</g>\n");
    return h;
}
