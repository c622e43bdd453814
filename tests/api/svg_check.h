/* tests/api/svg_check.h — helpers for tests of generated SVG/XML text. */
#ifndef TESTS_API_SVG_CHECK_H
#define TESTS_API_SVG_CHECK_H

#include <stddef.h>

/* 1 when doc is well-formed XML as our writer produces it: one <svg> root, every element
 * closed in order (or self-closed), attribute values quoted without '<', every '&' an
 * entity, no stray '>' in text; else 0. */
int t_svg_well_formed(const char *doc);

/* Occurrences of needle in hay (non-overlapping). */
size_t t_count(const char *hay, const char *needle);

/* Contents of file tests/data/<rel> under t_srcdir(), NUL-terminated, *len its length;
 * NULL when unreadable. Free with free(). */
char *t_read_data(const char *rel, size_t *len);
/* The same for any file of the tree (rel to t_srcdir(), e.g. "examples/kaplan_45mw.json"). */
char *t_read_file(const char *rel, size_t *len);

#endif

/* Estimated box of one <text> element of a document our writer produced (px). */
typedef struct t_text_box {
    double x0, y0, x1, y1;
    int axis;      /* 1: inside <g class="axes"> or <g class="axis-right"> (ticks, titles) */
    char text[80]; /* the text content (tags dropped, entities kept), truncated */
} t_text_box;

/* Text boxes of doc's <text> elements, estimated from font size and character count: width
 * 0.6 em per code point (DejaVu Sans digits are 0.64 em, lower case ~0.55 em), from 0.8 em
 * above the baseline to 0.2 em below it, placed by text-anchor and turned by a
 * rotate(+-90 x y) transform. Up to max boxes into out; returns how many <text> there are. */
size_t t_svg_text_boxes(const char *doc, t_text_box *out, size_t max);

/* Pairs of intersecting text boxes (overlap > 0.5 px both ways) — with axis_only, only pairs
 * where one box is an axis text (tick label or axis title), else every pair (data labels,
 * legend, notes too) — plus texts reaching outside [0, width] x [0, height]; each found one is
 * described in report (size n, may be NULL). Returns how many. width or height <= 0: the
 * document's own (the <svg> root's attributes). */
size_t t_svg_text_overlaps(
    const char *doc, double width, double height, int axis_only, char *report, size_t n);
