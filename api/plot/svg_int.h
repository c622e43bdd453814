/* api/plot/svg_int.h — what the files of the SVG writer share (api/plot/svg.c: document,
 * panels, drawing; api/plot/svg_text.c: text, labels, legend; STYLE L4). Not for the plots,
 * which see api/plot/svg.h only. */
#ifndef API_PLOT_SVG_INT_H
#define API_PLOT_SVG_INT_H

#include "api/buf.h"
#include "api/plot/svg.h"

#define FONT        "DejaVu Sans, Helvetica, Arial, sans-serif"
#define COLOR_TEXT  "#222222"
#define COLOR_TICK  "#333333"
#define COLOR_FRAME "#555555"
#define COLOR_GRID  "#e3e3e3"
#define COLOR_GRID2 "#f1f1f1"
#define COLOR_NOTE  "#b00020"
#define PX_LIMIT    1e6 /* clamp of pixel coordinates */

/* The SVG text-anchor value of a: "start", "middle", "end". */
const char *api_svg_anchor_name(api_anchor a);
/* "x,y" of a point, as every coordinate of the document is written. */
void api_svg_xy(api_buf *b, double x, double y);

#endif
