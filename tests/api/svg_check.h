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

#endif
