/* api/plot/svg.c — the SVG 1.1 plot writer (api/plot/svg.h): the document, panels and their
 * axes, styles and drawing. Text, labels and the legend are in api/plot/svg_text.c, the axis
 * arithmetic in api/plot/axis.c. */
#include "api/plot/svg.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "api/plot/svg_int.h"

/* ---- document ------------------------------------------------------------------------- */

static void reserve_box(api_svg *s, double x0, double y0, double x1, double y1)
{
    if (s->n_boxes >= API_SVG_MAX_BOXES)
        return;
    double *b = s->boxes[s->n_boxes++];
    b[0] = x0;
    b[1] = y0;
    b[2] = x1;
    b[3] = y1;
}

void api_svg_reserve(api_svg *s, double x0, double y0, double x1, double y1)
{
    reserve_box(s, x0, y0, x1, y1);
}

void api_svg_begin(api_svg *s, double width, double height, const char *title, const char *subtitle)
{
    api_buf_init(&s->buf, API_BUF_MAX_DOC);
    s->width = width;
    s->height = height;
    s->n_nonfinite = 0;
    s->n_nonpos = 0;
    s->n_clip = 0;
    s->n_boxes = 0;
    api_buf *b = &s->buf;
    api_buf_puts(b, "<?xml version=\"1.0\" encoding=\"UTF-8\" standalone=\"no\"?>\n");
    api_buf_puts(b, "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"");
    api_buf_num(b, width);
    api_buf_puts(b, "\" height=\"");
    api_buf_num(b, height);
    api_buf_puts(b, "\" viewBox=\"0 0 ");
    api_buf_num(b, width);
    api_buf_puts(b, " ");
    api_buf_num(b, height);
    api_buf_puts(b, "\" font-family=\"" FONT "\">\n");
    if (title) {
        api_buf_puts(b, "<title>");
        api_buf_xml(b, title);
        api_buf_puts(b, "</title>\n");
    }
    api_buf_puts(b, "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n");
    /* Both shortened to the width (with an ellipsis; the full title is the <title>): a long
     * unit name must not run off the page. Bold text is ~10 % wider than the estimate. */
    char line[512];
    if (title) {
        snprintf(line, sizeof line, "%s", title);
        api_svg_fit_text(line, 15 * 1.1, width - 40);
        api_svg_text_px(s, width / 2, 24, 15, API_ANCHOR_MIDDLE, COLOR_TEXT, 1, 0, line);
        double tw = api_svg_text_width(line, 15 * 1.1);
        reserve_box(s, width / 2 - tw / 2, 10, width / 2 + tw / 2, 28);
    }
    if (subtitle && *subtitle) {
        snprintf(line, sizeof line, "%s", subtitle);
        api_svg_fit_text(line, 11, width - 40);
        api_svg_text_px(s, width / 2, 40, 11, API_ANCHOR_MIDDLE, "#666666", 0, 0, line);
        double tw = api_svg_text_width(line, 11);
        reserve_box(s, width / 2 - tw / 2, 30, width / 2 + tw / 2, 43);
    }
}

void api_svg_fini(api_svg *s)
{
    if (s)
        api_buf_fini(&s->buf);
}

core_code api_svg_end(api_svg *s, char **out, core_err *err)
{
    if (s->n_nonfinite || s->n_nonpos) {
        char note[160];
        int k = 0;
        if (s->n_nonfinite && s->n_nonpos)
            k = snprintf(note, sizeof note,
                         "note: %zu non-finite and %zu non-positive (log axis) points not drawn",
                         s->n_nonfinite, s->n_nonpos);
        else if (s->n_nonfinite)
            k = snprintf(note, sizeof note, "note: %zu non-finite point%s not drawn",
                         s->n_nonfinite, s->n_nonfinite == 1 ? "" : "s");
        else
            k = snprintf(note, sizeof note, "note: %zu non-positive point%s not drawn (log axis)",
                         s->n_nonpos, s->n_nonpos == 1 ? "" : "s");
        (void)k;
        api_buf_puts(&s->buf, "<g class=\"note\">");
        api_svg_text_px(s, 8, s->height - 8, 10, API_ANCHOR_START, COLOR_NOTE, 0, 0, note);
        api_buf_puts(&s->buf, "</g>\n");
    }
    api_buf_puts(&s->buf, "</svg>\n");
    return api_buf_take(&s->buf, out, "svg", err);
}

/* ---- panels --------------------------------------------------------------------------- */

static double clamp_px(double v)
{
    return v < -PX_LIMIT ? -PX_LIMIT : v > PX_LIMIT ? PX_LIMIT : v;
}

/* Fraction of the axis at value v, NAN when not representable. */
static double axis_frac(const api_axis *a, double v)
{
    if (!isfinite(v))
        return NAN;
    double t;
    if (a->log) {
        if (!(v > 0))
            return NAN;
        t = (log10(v) - log10(a->lo)) / (log10(a->hi) - log10(a->lo));
    } else {
        t = (v - a->lo) / (a->hi - a->lo);
    }
    if (!isfinite(t))
        return NAN;
    return a->reversed ? 1 - t : t;
}

double api_panel_px(const api_panel *p, double x)
{
    double t = axis_frac(&p->x, x);
    return isnan(t) ? NAN : clamp_px(p->x0 + t * p->w);
}

double api_panel_py(const api_panel *p, double y)
{
    double t = axis_frac(&p->y, y);
    return isnan(t) ? NAN : clamp_px(p->y0 + p->h - t * p->h);
}

/* Count a point that cannot be drawn, by reason. */
static void count_drop(api_svg *s, const api_panel *p, double x, double y)
{
    if (!isfinite(x) || !isfinite(y))
        s->n_nonfinite++;
    else if ((p->x.log && !(x > 0)) || (p->y.log && !(y > 0)))
        s->n_nonpos++;
    else
        s->n_nonfinite++; /* finite but overflowing the axis transform */
}

const char *api_svg_anchor_name(api_anchor a)
{
    return a == API_ANCHOR_MIDDLE ? "middle" : a == API_ANCHOR_END ? "end" : "start";
}

/* A tick label of a log axis: 10 with the exponent raised. */
static void log_label(
    api_svg *s, double x, double y, api_anchor anchor, double v, double size, const char *color)
{
    api_buf *b = &s->buf;
    int e = (int)lround(log10(v));
    api_buf_puts(b, "<text x=\"");
    api_buf_num(b, x);
    api_buf_puts(b, "\" y=\"");
    api_buf_num(b, y);
    api_buf_printf(b,
                   "\" font-size=\"%g\" text-anchor=\"%s\" fill=\"%s\">10<tspan dy=\"-5\" "
                   "font-size=\"%g\">%s%d</tspan></text>\n",
                   size, api_svg_anchor_name(anchor), color, size * 0.8,
                   e < 0 ? "\xE2\x88\x92" : "", e < 0 ? -e : e);
}

void api_svg_axes(api_svg *s, api_panel *p, const char *x_title, const char *y_title)
{
    api_buf *b = &s->buf;
    double tx[API_SVG_MAX_TICKS], ty[API_SVG_MAX_TICKS];
    size_t nx = api_axis_ticks(&p->x, tx, API_SVG_MAX_TICKS);
    size_t ny = api_axis_ticks(&p->y, ty, API_SVG_MAX_TICKS);
    double x1 = p->x0 + p->w, y1 = p->y0 + p->h;

    p->clip = s->n_clip++;
    api_buf_printf(b, "<defs><clipPath id=\"c%d\"><rect x=\"", p->clip);
    api_buf_num(b, p->x0 - 1);
    api_buf_puts(b, "\" y=\"");
    api_buf_num(b, p->y0 - 1);
    api_buf_puts(b, "\" width=\"");
    api_buf_num(b, p->w + 2);
    api_buf_puts(b, "\" height=\"");
    api_buf_num(b, p->h + 2);
    api_buf_puts(b, "\"/></clipPath></defs>\n");

    api_buf_puts(b, "<g class=\"grid\">\n");
    /* Minor decade grid on log axes: 2..9 times each decade. */
    if (p->x.log || p->y.log) {
        const api_axis *a = p->y.log ? &p->y : &p->x;
        for (double d = a->lo; d < a->hi * (1 - 1e-9); d *= 10) {
            for (int m = 2; m <= 9; m++) {
                double v = d * m;
                if (p->y.log) {
                    double py = api_panel_py(p, v);
                    api_svg_line_px(s, p->x0, py, x1, py, COLOR_GRID2, 1, NULL);
                } else {
                    double px = api_panel_px(p, v);
                    api_svg_line_px(s, px, p->y0, px, y1, COLOR_GRID2, 1, NULL);
                }
            }
        }
    }
    for (size_t i = 0; i < nx; i++) {
        double px = api_panel_px(p, tx[i]);
        api_svg_line_px(s, px, p->y0, px, y1, COLOR_GRID, 1, NULL);
    }
    for (size_t i = 0; i < ny; i++) {
        double py = api_panel_py(p, ty[i]);
        api_svg_line_px(s, p->x0, py, x1, py, COLOR_GRID, 1, NULL);
    }
    api_buf_puts(b, "</g>\n");

    api_buf_puts(b, "<g class=\"axes\">\n");
    api_style frame = {COLOR_FRAME, 1, NULL, NULL, 0};
    api_svg_rect_px(s, p->x0, p->y0, p->w, p->h, &frame);
    char lab[48];
    for (size_t i = 0; i < nx; i++) {
        double px = api_panel_px(p, tx[i]);
        api_svg_line_px(s, px, y1, px, y1 + 5, COLOR_FRAME, 1, NULL);
        if (p->x.no_labels) {
            continue;
        } else if (p->x.log) {
            log_label(s, px, y1 + 19, API_ANCHOR_MIDDLE, tx[i], 11, COLOR_TICK);
        } else {
            api_axis_label(&p->x, tx[i], lab, sizeof lab);
            api_svg_text_px(s, px, y1 + 18, 11, API_ANCHOR_MIDDLE, COLOR_TICK, 0, 0, lab);
        }
    }
    double wmax = 0;
    for (size_t i = 0; i < ny; i++) {
        double py = api_panel_py(p, ty[i]);
        api_svg_line_px(s, p->x0 - 5, py, p->x0, py, COLOR_FRAME, 1, NULL);
        if (p->y.no_labels) {
            continue;
        } else if (p->y.log) {
            log_label(s, p->x0 - 8, py + 4, API_ANCHOR_END, ty[i], 11, COLOR_TICK);
            wmax = fmax(wmax, 30);
        } else {
            api_axis_label(&p->y, ty[i], lab, sizeof lab);
            api_svg_text_px(s, p->x0 - 8, py + 4, 11, API_ANCHOR_END, COLOR_TICK, 0, 0, lab);
            wmax = fmax(wmax, api_svg_text_width(lab, 11));
        }
    }
    if (x_title)
        api_svg_text_px(s, p->x0 + p->w / 2, y1 + 38, 13, API_ANCHOR_MIDDLE, COLOR_TEXT, 0, 0,
                        x_title);
    if (y_title) {
        double ytx = p->x0 - 8 - wmax - 10;
        api_svg_text_px(s, ytx, p->y0 + p->h / 2, 13, API_ANCHOR_MIDDLE, COLOR_TEXT, 0, -90,
                        y_title);
    }
    api_buf_puts(b, "</g>\n");
}

void api_svg_axis_right(api_svg *s, const api_panel *p, double factor, const char *title)
{
    if (p->y.log || !(factor > 0))
        return;
    api_axis r;
    api_axis_nice(&r, p->y.lo * factor, p->y.hi * factor, 6);
    double t[API_SVG_MAX_TICKS];
    size_t n = api_axis_ticks(&r, t, API_SVG_MAX_TICKS);
    double x1 = p->x0 + p->w;
    double wmax = 0;
    char lab[48];
    api_buf_puts(&s->buf, "<g class=\"axis-right\">\n");
    for (size_t i = 0; i < n; i++) {
        double v = t[i] / factor;
        if (v < p->y.lo - 1e-9 * (p->y.hi - p->y.lo) || v > p->y.hi + 1e-9 * (p->y.hi - p->y.lo))
            continue;
        double py = api_panel_py(p, v);
        api_svg_line_px(s, x1, py, x1 + 5, py, COLOR_FRAME, 1, NULL);
        api_axis_label(&r, t[i], lab, sizeof lab);
        api_svg_text_px(s, x1 + 8, py + 4, 11, API_ANCHOR_START, COLOR_TICK, 0, 0, lab);
        wmax = fmax(wmax, api_svg_text_width(lab, 11));
    }
    if (title)
        api_svg_text_px(s, x1 + 8 + wmax + 16, p->y0 + p->h / 2, 13, API_ANCHOR_MIDDLE, COLOR_TEXT,
                        0, 90, title);
    api_buf_puts(&s->buf, "</g>\n");
}

void api_svg_clip_begin(
    api_svg *s, const api_panel *p, const char *cls, const char *data_name, const char *data_value)
{
    api_buf *b = &s->buf;
    api_buf_printf(b, "<g clip-path=\"url(#c%d)\"", p->clip);
    if (cls) {
        api_buf_puts(b, " class=\"");
        api_buf_xml(b, cls);
        api_buf_puts(b, "\"");
    }
    if (data_name && data_value) {
        api_buf_puts(b, " data-");
        api_buf_xml(b, data_name);
        api_buf_puts(b, "=\"");
        api_buf_xml(b, data_value);
        api_buf_puts(b, "\"");
    }
    api_buf_puts(b, ">\n");
}

void api_svg_group_begin(api_svg *s, const char *cls)
{
    api_buf_puts(&s->buf, "<g");
    if (cls) {
        api_buf_puts(&s->buf, " class=\"");
        api_buf_xml(&s->buf, cls);
        api_buf_puts(&s->buf, "\"");
    }
    api_buf_puts(&s->buf, ">\n");
}

void api_svg_group_end(api_svg *s)
{
    api_buf_puts(&s->buf, "</g>\n");
}

/* ---- styles and drawing --------------------------------------------------------------- */

const char *api_color(api_family family, size_t i)
{
    static const char *const forward[] = {"#1f4e9c", "#1b8a9e", "#6a5acd", "#0f6b58",
                                          "#5b8fd6", "#2aa198", "#24507a", "#4a64d8"};
    static const char *const backward[] = {"#c0392b", "#e07b00", "#b0307a", "#8a4b08",
                                           "#e8705f", "#7f1d1d", "#c98a00", "#d9488f"};
    static const char *const grey[] = {"#6b6b6b", "#8c8c8c", "#4d4d4d", "#a0a0a0"};
    static const char *const series[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e",
                                         "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
    switch (family) {
    case API_FAMILY_FORWARD:
        return forward[i % (sizeof forward / sizeof forward[0])];
    case API_FAMILY_BACKWARD:
        return backward[i % (sizeof backward / sizeof backward[0])];
    case API_FAMILY_GREY:
        return grey[i % (sizeof grey / sizeof grey[0])];
    default:
        return series[i % (sizeof series / sizeof series[0])];
    }
}

/* stroke/fill attributes of a style (leading space included). */
static void style_attrs(api_buf *b, const api_style *st)
{
    const char *stroke = st && st->stroke ? st->stroke : NULL;
    double w = st && st->width > 0 ? st->width : 1.5;
    if (stroke) {
        api_buf_puts(b, " stroke=\"");
        api_buf_xml(b, stroke);
        api_buf_puts(b, "\" stroke-width=\"");
        api_buf_num(b, w);
        api_buf_puts(b, "\"");
        if (st->dash) {
            api_buf_puts(b, " stroke-dasharray=\"");
            api_buf_xml(b, st->dash);
            api_buf_puts(b, "\"");
        }
    } else {
        api_buf_puts(b, " stroke=\"none\"");
    }
    if (st && st->fill) {
        api_buf_puts(b, " fill=\"");
        api_buf_xml(b, st->fill);
        api_buf_puts(b, "\"");
        if (st->opacity > 0 && st->opacity < 1) {
            api_buf_puts(b, " fill-opacity=\"");
            api_buf_num(b, st->opacity);
            api_buf_puts(b, "\"");
        }
    } else {
        api_buf_puts(b, " fill=\"none\"");
    }
}

void api_svg_xy(api_buf *b, double x, double y)
{
    api_buf_num(b, x);
    api_buf_puts(b, ",");
    api_buf_num(b, y);
}

size_t api_svg_polyline(api_svg *s,
                        const api_panel *p,
                        size_t n,
                        const double *x,
                        const double *y,
                        const api_style *st,
                        int arrow_end)
{
    api_buf *b = &s->buf;
    size_t pieces = 0;
    int open = 0;
    double lx = NAN, ly = NAN, px_prev = NAN, py_prev = NAN; /* last two distinct points */
    for (size_t i = 0; i < n; i++) {
        double px = api_panel_px(p, x[i]), py = api_panel_py(p, y[i]);
        if (isnan(px) || isnan(py)) {
            count_drop(s, p, x[i], y[i]);
            if (open) {
                api_buf_puts(b, "\"");
                style_attrs(b, &(api_style){st->stroke, st->width, st->dash, NULL, 0});
                api_buf_puts(b, " stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n");
                open = 0;
            }
            continue;
        }
        if (!open) {
            int next_ok =
                i + 1 < n && !isnan(api_panel_px(p, x[i + 1])) && !isnan(api_panel_py(p, y[i + 1]));
            if (!next_ok) {
                /* An isolated point: a dot, so it does not vanish. */
                double r = (st->width > 0 ? st->width : 1.5) * 1.2;
                api_buf_puts(b, "<circle cx=\"");
                api_buf_num(b, px);
                api_buf_puts(b, "\" cy=\"");
                api_buf_num(b, py);
                api_buf_puts(b, "\" r=\"");
                api_buf_num(b, r);
                api_buf_puts(b, "\"");
                style_attrs(b, &(api_style){NULL, 0, NULL, st->stroke, 0});
                api_buf_puts(b, "/>\n");
                pieces++;
                lx = px;
                ly = py;
                px_prev = py_prev = NAN;
                continue;
            }
            api_buf_puts(b, "<polyline points=\"");
            open = 1;
            pieces++;
            px_prev = py_prev = NAN;
        } else {
            api_buf_puts(b, " ");
        }
        api_svg_xy(b, px, py);
        if (px != lx || py != ly) {
            px_prev = lx;
            py_prev = ly;
            lx = px;
            ly = py;
        }
    }
    if (open) {
        api_buf_puts(b, "\"");
        style_attrs(b, &(api_style){st->stroke, st->width, st->dash, NULL, 0});
        api_buf_puts(b, " stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n");
    }
    if (arrow_end && !isnan(px_prev) && !isnan(lx))
        api_svg_arrow_px(s, px_prev, py_prev, lx, ly, 9, st->stroke ? st->stroke : COLOR_TEXT);
    return pieces;
}

void api_svg_polygon(
    api_svg *s, const api_panel *p, size_t n, const double *x, const double *y, const api_style *st)
{
    for (size_t i = 0; i < n; i++) {
        if (isnan(api_panel_px(p, x[i])) || isnan(api_panel_py(p, y[i]))) {
            count_drop(s, p, x[i], y[i]);
            return;
        }
    }
    if (n < 3)
        return;
    api_buf *b = &s->buf;
    api_buf_puts(b, "<polygon points=\"");
    for (size_t i = 0; i < n; i++) {
        if (i)
            api_buf_puts(b, " ");
        api_svg_xy(b, api_panel_px(p, x[i]), api_panel_py(p, y[i]));
    }
    api_buf_puts(b, "\"");
    style_attrs(b, st);
    api_buf_puts(b, "/>\n");
}

void api_svg_line(
    api_svg *s, const api_panel *p, double x1, double y1, double x2, double y2, const api_style *st)
{
    double a = api_panel_px(p, x1), c = api_panel_py(p, y1);
    double d = api_panel_px(p, x2), e = api_panel_py(p, y2);
    if (isnan(a) || isnan(c) || isnan(d) || isnan(e))
        return;
    api_svg_line_px(s, a, c, d, e, st->stroke, st->width > 0 ? st->width : 1.5, st->dash);
}

void api_svg_line_px(api_svg *s,
                     double x1,
                     double y1,
                     double x2,
                     double y2,
                     const char *stroke,
                     double width,
                     const char *dash)
{
    if (isnan(x1) || isnan(y1) || isnan(x2) || isnan(y2))
        return;
    api_buf *b = &s->buf;
    api_buf_puts(b, "<line x1=\"");
    api_buf_num(b, x1);
    api_buf_puts(b, "\" y1=\"");
    api_buf_num(b, y1);
    api_buf_puts(b, "\" x2=\"");
    api_buf_num(b, x2);
    api_buf_puts(b, "\" y2=\"");
    api_buf_num(b, y2);
    api_buf_puts(b, "\"");
    style_attrs(b, &(api_style){stroke, width, dash, NULL, 0});
    api_buf_puts(b, "/>\n");
}

void api_svg_rect_px(api_svg *s, double x, double y, double w, double h, const api_style *st)
{
    api_buf *b = &s->buf;
    api_buf_puts(b, "<rect x=\"");
    api_buf_num(b, x);
    api_buf_puts(b, "\" y=\"");
    api_buf_num(b, y);
    api_buf_puts(b, "\" width=\"");
    api_buf_num(b, w > 0 ? w : 0);
    api_buf_puts(b, "\" height=\"");
    api_buf_num(b, h > 0 ? h : 0);
    api_buf_puts(b, "\"");
    style_attrs(b, st);
    api_buf_puts(b, "/>\n");
}

void api_svg_marker_px(
    api_svg *s, double x, double y, api_marker m, double size, const char *stroke, const char *fill)
{
    if (isnan(x) || isnan(y) || m == API_MARKER_NONE)
        return;
    api_buf *b = &s->buf;
    double r = size / 2;
    api_style st = {stroke, 1.3, NULL, fill, 0};
    switch (m) {
    case API_MARKER_CIRCLE:
        api_buf_puts(b, "<circle cx=\"");
        api_buf_num(b, x);
        api_buf_puts(b, "\" cy=\"");
        api_buf_num(b, y);
        api_buf_puts(b, "\" r=\"");
        api_buf_num(b, r);
        api_buf_puts(b, "\"");
        break;
    case API_MARKER_SQUARE:
        api_buf_puts(b, "<rect x=\"");
        api_buf_num(b, x - r);
        api_buf_puts(b, "\" y=\"");
        api_buf_num(b, y - r);
        api_buf_puts(b, "\" width=\"");
        api_buf_num(b, size);
        api_buf_puts(b, "\" height=\"");
        api_buf_num(b, size);
        api_buf_puts(b, "\"");
        break;
    case API_MARKER_TRIANGLE:
        api_buf_puts(b, "<polygon points=\"");
        api_svg_xy(b, x, y - r * 1.15);
        api_buf_puts(b, " ");
        api_svg_xy(b, x - r, y + r * 0.85);
        api_buf_puts(b, " ");
        api_svg_xy(b, x + r, y + r * 0.85);
        api_buf_puts(b, "\"");
        break;
    case API_MARKER_DIAMOND:
        api_buf_puts(b, "<polygon points=\"");
        api_svg_xy(b, x, y - r * 1.2);
        api_buf_puts(b, " ");
        api_svg_xy(b, x + r, y);
        api_buf_puts(b, " ");
        api_svg_xy(b, x, y + r * 1.2);
        api_buf_puts(b, " ");
        api_svg_xy(b, x - r, y);
        api_buf_puts(b, "\"");
        break;
    case API_MARKER_CROSS:
    default:
        api_buf_puts(b, "<path d=\"M");
        api_svg_xy(b, x - r, y - r);
        api_buf_puts(b, "L");
        api_svg_xy(b, x + r, y + r);
        api_buf_puts(b, "M");
        api_svg_xy(b, x - r, y + r);
        api_buf_puts(b, "L");
        api_svg_xy(b, x + r, y - r);
        api_buf_puts(b, "\"");
        st.fill = NULL;
        st.width = 1.8;
        break;
    }
    style_attrs(b, &st);
    api_buf_puts(b, "/>\n");
}

void api_svg_arrow_px(
    api_svg *s, double x0, double y0, double x1, double y1, double len, const char *color)
{
    double dx = x1 - x0, dy = y1 - y0, d = hypot(dx, dy);
    if (!(d > 0) || !isfinite(d))
        return;
    dx /= d;
    dy /= d;
    double bx = x1 - len * dx, by = y1 - len * dy; /* base centre */
    double hw = len * 0.45;
    api_buf *b = &s->buf;
    api_buf_puts(b, "<polygon class=\"arrow\" points=\"");
    api_svg_xy(b, x1, y1);
    api_buf_puts(b, " ");
    api_svg_xy(b, bx - hw * dy, by + hw * dx);
    api_buf_puts(b, " ");
    api_svg_xy(b, bx + hw * dy, by - hw * dx);
    api_buf_puts(b, "\"");
    style_attrs(b, &(api_style){NULL, 0, NULL, color, 0});
    api_buf_puts(b, "/>\n");
}

int api_svg_marker(api_svg *s,
                   const api_panel *p,
                   double x,
                   double y,
                   api_marker m,
                   double size,
                   const char *stroke,
                   const char *fill)
{
    double px = api_panel_px(p, x), py = api_panel_py(p, y);
    if (isnan(px) || isnan(py)) {
        count_drop(s, p, x, y);
        return 0;
    }
    api_svg_marker_px(s, px, py, m, size, stroke, fill);
    return 1;
}
