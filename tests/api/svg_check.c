/* tests/api/svg_check.c — see svg_check.h. */
#include "tests/api/svg_check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tests/t.h"

#define MAX_DEPTH 64

static int is_name_char(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == ':' || c == '.';
}

/* p at '&': length of a valid entity reference, else 0. */
static size_t entity(const char *p)
{
    static const char *const named[] = {"&amp;", "&lt;", "&gt;", "&quot;", "&apos;"};
    for (size_t i = 0; i < sizeof named / sizeof named[0]; i++)
        if (strncmp(p, named[i], strlen(named[i])) == 0)
            return strlen(named[i]);
    if (p[1] == '#') {
        size_t n = 2;
        while (p[n] && p[n] != ';' && n < 12)
            n++;
        return p[n] == ';' && n > 2 ? n + 1 : 0;
    }
    return 0;
}

int t_svg_well_formed(const char *doc)
{
    char stack[MAX_DEPTH][32];
    size_t depth = 0, roots = 0;
    const char *p = doc;
    if (!p)
        return 0;
    while (*p) {
        if (*p == '&') {
            size_t n = entity(p);
            if (!n)
                return 0;
            p += n;
            continue;
        }
        if (*p == '>')
            return 0;
        if (*p != '<') {
            p++;
            continue;
        }
        if (strncmp(p, "<?", 2) == 0) {
            p = strstr(p, "?>");
            if (!p)
                return 0;
            p += 2;
            continue;
        }
        if (strncmp(p, "<!--", 4) == 0) {
            p = strstr(p, "-->");
            if (!p)
                return 0;
            p += 3;
            continue;
        }
        int closing = p[1] == '/';
        p += closing ? 2 : 1;
        char name[32];
        size_t n = 0;
        while (is_name_char(*p) && n + 1 < sizeof name)
            name[n++] = *p++;
        name[n] = '\0';
        if (n == 0)
            return 0;
        if (closing) {
            while (*p == ' ')
                p++;
            if (*p != '>' || depth == 0 || strcmp(stack[depth - 1], name) != 0)
                return 0;
            depth--;
            p++;
            continue;
        }
        /* attributes */
        int self = 0;
        for (;;) {
            while (*p == ' ' || *p == '\n' || *p == '\t')
                p++;
            if (*p == '>') {
                p++;
                break;
            }
            if (p[0] == '/' && p[1] == '>') {
                self = 1;
                p += 2;
                break;
            }
            if (!is_name_char(*p))
                return 0;
            while (is_name_char(*p))
                p++;
            if (*p != '=' || (p[1] != '"' && p[1] != '\''))
                return 0;
            char q = p[1];
            p += 2;
            while (*p && *p != q) {
                if (*p == '<')
                    return 0;
                if (*p == '&') {
                    size_t e = entity(p);
                    if (!e)
                        return 0;
                    p += e;
                    continue;
                }
                p++;
            }
            if (*p != q)
                return 0;
            p++;
        }
        if (depth == 0) {
            roots++;
            if (strcmp(name, "svg") != 0)
                return 0;
        }
        if (!self) {
            if (depth >= MAX_DEPTH)
                return 0;
            memcpy(stack[depth++], name, n + 1);
        }
    }
    return depth == 0 && roots == 1;
}

size_t t_count(const char *hay, const char *needle)
{
    size_t n = 0, len = strlen(needle);
    if (!hay || !len)
        return 0;
    for (const char *p = strstr(hay, needle); p; p = strstr(p + len, needle))
        n++;
    return n;
}

char *t_read_data(const char *rel, size_t *len)
{
    char path[1024];
    snprintf(path, sizeof path, "tests/data/%s", rel);
    return t_read_file(path, len);
}

char *t_read_file(const char *rel, size_t *len)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", t_srcdir(), rel);
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = NULL;
    size_t cap = 0, n = 0;
    for (;;) {
        if (n + 4096 + 1 > cap) {
            cap = cap ? 2 * cap : 8192;
            char *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = nb;
        }
        size_t got = fread(buf + n, 1, 4096, f);
        n += got;
        if (got < 4096)
            break;
    }
    fclose(f);
    buf[n] = '\0';
    if (len)
        *len = n;
    return buf;
}

/* Attribute `name` of the tag starting at tag (up to its '>') as a number; NAN when absent. */
static double attr_num(const char *tag, const char *end, const char *name)
{
    char key[40];
    snprintf(key, sizeof key, " %s=\"", name);
    const char *p = strstr(tag, key);
    if (!p || p > end)
        return NAN;
    return strtod(p + strlen(key), NULL);
}

static int attr_is(const char *tag, const char *end, const char *name, const char *value)
{
    char key[80];
    snprintf(key, sizeof key, " %s=\"%s\"", name, value);
    const char *p = strstr(tag, key);
    return p && p < end;
}

size_t t_svg_text_boxes(const char *doc, t_text_box *out, size_t max)
{
    size_t n = 0;
    int axis_depth[MAX_DEPTH]; /* per open <g>: 1 when it is an axes group */
    size_t depth = 0;
    int in_axis = 0;
    for (const char *p = doc ? strchr(doc, '<') : NULL; p; p = strchr(p + 1, '<')) {
        const char *end = strchr(p, '>');
        if (!end)
            break;
        if (strncmp(p, "<g", 2) == 0 && (p[2] == ' ' || p[2] == '>')) {
            int ax = attr_is(p, end, "class", "axes") || attr_is(p, end, "class", "axis-right");
            if (end[-1] != '/' && depth < MAX_DEPTH) {
                axis_depth[depth++] = ax;
                in_axis += ax;
            }
            continue;
        }
        if (strncmp(p, "</g>", 4) == 0) {
            if (depth)
                in_axis -= axis_depth[--depth];
            continue;
        }
        if (strncmp(p, "<text", 5) != 0 || p[5] != ' ')
            continue;
        double x = attr_num(p, end, "x"), y = attr_num(p, end, "y");
        double size = attr_num(p, end, "font-size");
        if (isnan(size))
            size = 12;
        /* content: code points outside tags, an entity one character */
        const char *close = strstr(end, "</text>");
        if (!close)
            break;
        size_t chars = 0, k = 0;
        char text[80];
        for (const char *c = end + 1; c < close; c++) {
            if (*c == '<') {
                c = strchr(c, '>');
                if (!c || c > close)
                    break;
                continue;
            }
            if (k + 1 < sizeof text)
                text[k++] = *c;
            if (*c == '&') {
                const char *semi = strchr(c, ';');
                if (semi && semi < close) {
                    for (const char *q = c + 1; q <= semi && k + 1 < sizeof text; q++)
                        text[k++] = *q;
                    c = semi;
                }
                chars++;
            } else if (((unsigned char)*c & 0xC0) != 0x80) {
                chars++;
            }
        }
        text[k] = '\0';
        double w = 0.6 * size * (double)chars, a0 = 0;
        if (attr_is(p, end, "text-anchor", "middle"))
            a0 = -w / 2;
        else if (attr_is(p, end, "text-anchor", "end"))
            a0 = -w;
        double rot = 0;
        const char *tr = strstr(p, " transform=\"rotate(");
        if (tr && tr < end)
            rot = strtod(tr + strlen(" transform=\"rotate("), NULL);
        t_text_box b;
        if (rot < -45) { /* (dx, dy) -> (dy, -dx) */
            b = (t_text_box){x - 0.8 * size, y - (a0 + w), x + 0.2 * size, y - a0, 0, ""};
        } else if (rot > 45) { /* (dx, dy) -> (-dy, dx) */
            b = (t_text_box){x - 0.2 * size, y + a0, x + 0.8 * size, y + a0 + w, 0, ""};
        } else {
            b = (t_text_box){x + a0, y - 0.8 * size, x + a0 + w, y + 0.2 * size, 0, ""};
        }
        b.axis = in_axis > 0;
        memcpy(b.text, text, k + 1);
        if (n < max)
            out[n] = b;
        n++;
        p = close;
    }
    return n;
}

static void report_add(char *report, size_t n, const char *a, const char *how, const char *b)
{
    if (!report || !n)
        return;
    size_t used = strlen(report);
    if (used + 1 < n)
        snprintf(report + used, n - used, "[%s] %s%s%s%s; ", a, how, b[0] ? " [" : "", b,
                 b[0] ? "]" : "");
}

size_t t_svg_text_overlaps(
    const char *doc, double width, double height, int axis_only, char *report, size_t n)
{
    enum { MAX = 2048 };
    t_text_box *b = malloc(MAX * sizeof *b);
    size_t found = 0;
    if (report && n)
        report[0] = '\0';
    if (!b)
        return 1;
    const char *ws = doc ? strstr(doc, " width=\"") : NULL,
               *hs = doc ? strstr(doc, " height=\"") : NULL;
    if (width <= 0) /* the root's size (the first width / height attributes) */
        width = ws ? strtod(ws + 8, NULL) : 0;
    if (height <= 0)
        height = hs ? strtod(hs + 9, NULL) : 0;
    size_t nb = t_svg_text_boxes(doc, b, MAX);
    if (nb > MAX)
        nb = MAX;
    const double tol = 0.5;
    for (size_t i = 0; i < nb; i++) {
        if ((b[i].x0 < -tol || b[i].y0 < -tol || b[i].x1 > width + tol || b[i].y1 > height + tol)) {
            found++;
            report_add(report, n, b[i].text, "outside the document", "");
        }
        for (size_t j = i + 1; j < nb; j++) {
            if (axis_only && !b[i].axis && !b[j].axis)
                continue;
            double ox = fmin(b[i].x1, b[j].x1) - fmax(b[i].x0, b[j].x0);
            double oy = fmin(b[i].y1, b[j].y1) - fmax(b[i].y0, b[j].y0);
            if (ox > tol && oy > tol) {
                found++;
                report_add(report, n, b[i].text, "overlaps", b[j].text);
            }
        }
    }
    free(b);
    return found;
}
