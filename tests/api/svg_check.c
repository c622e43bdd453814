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
    snprintf(path, sizeof path, "%s/tests/data/%s", t_srcdir(), rel);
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
