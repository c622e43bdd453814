/* api/plot/svg.h — a small SVG 1.1 writer for engineering plots (STYLE S1, O6).
 *
 * The document goes into a capped api_buf (API_BUF_MAX_DOC; CORE_E_LIMIT beyond it) with
 * sticky errors, so a plot is written top to bottom and checked once in api_svg_end.
 * Coordinates are written %.6g; user strings (component names, titles) are XML-escaped;
 * data points that are not finite (or not positive on a log axis) are dropped — a polyline
 * is split there — counted, and a note saying so is printed in the plot. The output has
 * xmlns, version, width/height and a viewBox, so browsers and rsvg show it as it is; only
 * SVG 1.1 features are used (no CSS, no markers, no context-stroke).
 *
 * A plot is: api_svg_begin (title), per panel an api_panel with nice axes (api_axis_nice,
 * Heckbert's "Nice numbers for graph labels", Graphics Gems I, 1990: 1-2-5 steps, loose
 * labelling), api_svg_axes (grid, frame, ticks, labels, axis titles), data drawn inside
 * api_svg_clip_begin/api_svg_group_end, a legend, api_svg_end. */
#ifndef API_SVG_H
#define API_SVG_H

#include <stddef.h>

#include "api/buf.h"
#include "core/err.h"

#define API_SVG_WIDTH      800 /* px, the default document size */
#define API_SVG_HEIGHT     500
#define API_SVG_MAX_BOXES  256 /* labels remembered for overlap avoidance */
#define API_SVG_LEGEND_MAX 24  /* legend rows kept; more are summarised as "+N more" */
#define API_SVG_MAX_TICKS  64

/* ---- axes ----------------------------------------------------------------------------- */

typedef struct api_axis {
    double lo, hi; /* shown range in data units, lo < hi */
    double step;   /* tick spacing (linear axes); decades per labelled tick (log axes) */
    int log;       /* 1: log10 scale (lo, hi > 0, whole decades) */
    int reversed;  /* 1: lo at the top of a vertical axis / right of a horizontal one */
    int no_labels; /* 1: grid and tick marks only, the plot labels its categories itself */
} api_axis;

/* Heckbert's nice number: a 1, 2 or 5 times a power of ten near x > 0 — the nearest when
 * round is nonzero, else the smallest >= x. Returns 0 for x <= 0 or non-finite x. */
double api_nice_num(double x, int round);

/* Linear axis with loose nice labels covering [lo, hi] with about n_ticks (>= 2) ticks:
 * a->lo = floor(lo/d) d, a->hi = ceil(hi/d) d, d = nice(nice(hi - lo)/(n_ticks - 1)).
 * Degenerate or non-finite ranges become a sensible non-empty one ([0, 1], or +-10 % around
 * a single value). E.g. [0, 487], 5 ticks -> [0, 500] step 100. reversed is set to 0. */
void api_axis_nice(api_axis *a, double lo, double hi, int n_ticks);

/* Log axis over whole decades covering [lo, hi] (lo, hi > 0; otherwise [1, 10]); at most
 * ~8 labelled decades (a->step > 1 labels every step-th). */
void api_axis_log(api_axis *a, double lo, double hi);
/* A damping-ratio axis over data in [lo, hi]: always includes 0, treats |zeta| below 1e-9 as
 * zero (undamped units give round-off ratios that must not be drawn as a trend) and spans at
 * least 0.01, with 5 % padding. */
void api_axis_damping(api_axis *a, double lo, double hi);

/* The labelled tick values of a (ascending, at most max); returns how many. Values within
 * 1e-9 steps of zero are exactly 0, so labels never read "-1.1e-16". */
size_t api_axis_ticks(const api_axis *a, double *ticks, size_t max);

/* Tick label text of value v on axis a into out (size n): a fixed number of decimals that
 * suits the step ("0.5", "1.0", "1.5"), or %g-style for very large or small magnitudes. */
void api_axis_label(const api_axis *a, double v, char *out, size_t n);

/* An SI prefix for values up to maxabs (> 0) so that they read 1..999: *factor multiplies
 * the data (1e6 for micro), *prefix is "", "k", "M", "G", "m", "\u00b5" or "n". */
void api_si_prefix(double maxabs, double *factor, const char **prefix);

/* ---- the document --------------------------------------------------------------------- */

typedef struct api_svg {
    api_buf buf;
    double width, height;
    size_t n_nonfinite; /* data points dropped because not finite */
    size_t n_nonpos;    /* data points dropped from a log axis (<= 0) */
    int n_clip;         /* clip paths defined so far (ids c0, c1, ...) */
    size_t n_boxes;     /* label boxes placed (x0, y0, x1, y1 px) */
    double boxes[API_SVG_MAX_BOXES][4];
} api_svg;

/* Start a document width x height px into s (caller's storage; api_svg_end or
 * api_svg_fini releases it) with a white background and the title (escaped; NULL none)
 * centred at the top and an optional grey subtitle below it, each shortened with an ellipsis
 * to the width (the full title stays in the document's <title>). */
void api_svg_begin(
    api_svg *s, double width, double height, const char *title, const char *subtitle);

/* Close the document (writes the dropped-points note when points were dropped) and hand
 * it over: CORE_OK and *out NUL-terminated, caller frees with api_free; else *out NULL and
 * err (CORE_E_LIMIT, CORE_E_NOMEM, CORE_E_INTERNAL; where = "svg"). */
core_code api_svg_end(api_svg *s, char **out, core_err *err);

/* Free a document not handed over (after an error elsewhere). s may be NULL. */
void api_svg_fini(api_svg *s);

/* ---- panels --------------------------------------------------------------------------- */

/* A plot area at (x0, y0) px (top left), w x h px, with data axes x and y. */
typedef struct api_panel {
    double x0, y0, w, h;
    api_axis x, y;
    int clip; /* clip-path id, set by api_svg_axes */
} api_panel;

/* Data -> px. Non-finite (or <= 0 on a log axis) gives NAN. Results are clamped to
 * +-1e6 px so extreme data stays a sane coordinate. */
double api_panel_px(const api_panel *p, double x);
double api_panel_py(const api_panel *p, double y);

/* Grid lines, the frame, tick marks, tick labels (api_axis_label), axis titles (escaped,
 * units in the title, e.g. "speed (rpm)"; NULL for none) and the panel's clip path. */
void api_svg_axes(api_svg *s, api_panel *p, const char *x_title, const char *y_title);

/* A secondary vertical axis on the right edge for the same data in other units:
 * value_right = factor * value_left (e.g. 1/60 for rpm -> Hz), own nice ticks. Linear y
 * only. */
void api_svg_axis_right(api_svg *s, const api_panel *p, double factor, const char *title);

/* <g> clipped to the panel's plot area; class (may be NULL) and an extra data attribute
 * name/value (both may be NULL) for consumers and tests, e.g. class "mode", data-mode "3". */
void api_svg_clip_begin(
    api_svg *s, const api_panel *p, const char *cls, const char *data_name, const char *data_value);
/* <g> with a class (unclipped), closed by api_svg_group_end. */
void api_svg_group_begin(api_svg *s, const char *cls);
void api_svg_group_end(api_svg *s);

/* ---- styles and drawing --------------------------------------------------------------- */

typedef enum api_marker {
    API_MARKER_NONE = 0,
    API_MARKER_CIRCLE,
    API_MARKER_SQUARE,
    API_MARKER_TRIANGLE,
    API_MARKER_DIAMOND,
    API_MARKER_CROSS
} api_marker;

typedef struct api_style {
    const char *stroke; /* "#1f77b4"; NULL = none */
    double width;       /* px; 0 = 1.5 */
    const char *dash;   /* stroke-dasharray, e.g. "6 4"; NULL = solid */
    const char *fill;   /* NULL = none */
    double opacity;     /* fill-opacity; 0 = 1 */
} api_style;

/* Palettes readable on white. Whirl families: forward = blues/teals, backward =
 * reds/oranges, mixed and planar = greys; api_color_series = matplotlib's tab10. i wraps. */
typedef enum api_family {
    API_FAMILY_FORWARD = 0,
    API_FAMILY_BACKWARD,
    API_FAMILY_GREY,
    API_FAMILY_SERIES
} api_family;
const char *api_color(api_family family, size_t i);

/* The polyline through the n points (x[i], y[i]) in data units. Points that are not
 * representable are dropped and counted; the line is split there (a lone point between
 * gaps is drawn as a dot, a <circle>). arrow_end: 1 draws an arrowhead at the last drawn
 * point in the direction of travel. Returns the number of pieces drawn (polylines + dots). */
size_t api_svg_polyline(api_svg *s,
                        const api_panel *p,
                        size_t n,
                        const double *x,
                        const double *y,
                        const api_style *st,
                        int arrow_end);

/* A closed filled polygon (data units); dropped whole, and counted, if any point is not
 * representable. */
void api_svg_polygon(api_svg *s,
                     const api_panel *p,
                     size_t n,
                     const double *x,
                     const double *y,
                     const api_style *st);

/* A straight line between two data points (e.g. an excitation line), not counted as
 * dropped when off-scale: lines are clipped by their group. */
void api_svg_line(api_svg *s,
                  const api_panel *p,
                  double x1,
                  double y1,
                  double x2,
                  double y2,
                  const api_style *st);

/* Pixel-space primitives. */
void api_svg_line_px(api_svg *s,
                     double x1,
                     double y1,
                     double x2,
                     double y2,
                     const char *stroke,
                     double width,
                     const char *dash);
void api_svg_rect_px(api_svg *s, double x, double y, double w, double h, const api_style *st);
void api_svg_marker_px(api_svg *s,
                       double x,
                       double y,
                       api_marker m,
                       double size,
                       const char *stroke,
                       const char *fill);
/* Arrowhead of length len px at (x1, y1) pointing away from (x0, y0). */
void api_svg_arrow_px(
    api_svg *s, double x0, double y0, double x1, double y1, double len, const char *color);

/* A marker at a data point; returns 0 (and counts the point dropped) when not
 * representable, else 1. */
int api_svg_marker(api_svg *s,
                   const api_panel *p,
                   double x,
                   double y,
                   api_marker m,
                   double size,
                   const char *stroke,
                   const char *fill);

typedef enum api_anchor { API_ANCHOR_START = 0, API_ANCHOR_MIDDLE, API_ANCHOR_END } api_anchor;

/* Text at (x, y) px (baseline), escaped; weight 1 = bold; rotate in degrees about (x, y). */
void api_svg_text_px(api_svg *s,
                     double x,
                     double y,
                     double size,
                     api_anchor anchor,
                     const char *color,
                     int bold,
                     double rotate,
                     const char *text);

/* Estimated width in px of text at font size `size` (sans-serif, 0.58 em per character). */
double api_svg_text_width(const char *text, double size);

/* Shorten text in place (on a code-point boundary, ending in an ellipsis) so that its
 * estimated width at font size `size` is at most max_w px. The result is never longer in
 * bytes than the input. */
void api_svg_fit_text(char *text, double size, double max_w);

/* A label near the point (x, y) px that overlaps no earlier label: tries right-above,
 * right-below, left-above, left-below and further out, within the panel's area; skips
 * the label (returns 0) when none fits, else draws it, remembers its box and returns 1. */
int api_svg_label(api_svg *s,
                  const api_panel *p,
                  double x,
                  double y,
                  double size,
                  const char *color,
                  const char *text);

/* Remember a box (px) so later labels avoid it (legend, title). */
void api_svg_reserve(api_svg *s, double x0, double y0, double x1, double y1);

/* ---- legend --------------------------------------------------------------------------- */

typedef struct api_legend_entry {
    char label[72];
    api_style style; /* line swatch (stroke NULL: none) */
    api_marker marker;
    const char *marker_fill;
} api_legend_entry;

typedef struct api_legend {
    size_t n;      /* entries kept */
    size_t n_more; /* entries beyond API_SVG_LEGEND_MAX */
    api_legend_entry e[API_SVG_LEGEND_MAX];
} api_legend;

void api_legend_init(api_legend *l);
/* Add a row: label (copied, truncated to 71 bytes on a UTF-8 boundary), line style st
 * (may be NULL), marker with fill (NULL = white). */
void api_legend_add(
    api_legend *l, const char *label, const api_style *st, api_marker marker, const char *fill);
/* Width a legend box needs for its longest label, clamped to [min_w, max_w] px. */
double api_legend_width(const api_legend *l, double min_w, double max_w);
/* Draw the legend box with its top-left corner at (x, y) px, w px wide, at most max_h px
 * tall (rows that do not fit are summarised as "+N more"). Returns the height used. */
double api_svg_legend(api_svg *s, const api_legend *l, double x, double y, double w, double max_h);

#endif
