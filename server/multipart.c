/* server/multipart.c — multipart/form-data parts (see server/multipart.h). The whole body is
 * in memory (http.c collects it within the cap), so a part is a span of it: no copy. */
#include "server/multipart.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

int srv_multipart_is(const char *ct)
{
    while (ct && *ct == ' ')
        ct++;
    return ct && strncasecmp(ct, "multipart/form-data", 19) == 0 &&
           (ct[19] == '\0' || ct[19] == ';' || ct[19] == ' ');
}

/* First occurrence of needle (n bytes) in [p, end), or NULL. */
static const char *find(const char *p, const char *end, const char *needle, size_t n)
{
    while (p && end - p >= (ptrdiff_t)n) {
        p = memchr(p, needle[0], (size_t)(end - p) - n + 1);
        if (!p || memcmp(p, needle, n) == 0)
            return p;
        p++;
    }
    return NULL;
}

/* The boundary parameter into b ("--" prepended, as it appears in the body); its length or 0. */
static size_t boundary(const char *ct, char *b, size_t cap)
{
    const char *p = ct;
    for (; (p = strchr(p, ';')) != NULL; p++) {
        const char *q = p + 1;
        while (*q == ' ')
            q++;
        if (strncasecmp(q, "boundary=", 9) != 0)
            continue;
        q += 9;
        int quoted = *q == '"';
        q += quoted;
        size_t n = quoted ? strcspn(q, "\"") : strcspn(q, "; ");
        if (n == 0 || n > 70 || n + 3 > cap) /* RFC 2046: at most 70 characters */
            return 0;
        snprintf(b, cap, "--%.*s", (int)n, q);
        return n + 2;
    }
    return 0;
}

/* 1 when the part headers [h, he) name the form field `name`. */
static int names(const char *h, const char *he, const char *name)
{
    char want[96];
    int k = snprintf(want, sizeof want, "name=\"%s\"", name);
    for (const char *l = h; l < he;) {
        const char *le = find(l, he, "\r\n", 2);
        if (!le)
            le = he;
        if ((size_t)(le - l) > 20 && strncasecmp(l, "Content-Disposition:", 20) == 0) {
            for (const char *p = l; p + k <= le; p++)
                if (memcmp(p, want, (size_t)k) == 0 && (p == l || p[-1] == ' ' || p[-1] == ';'))
                    return 1;
        }
        l = le + 2;
    }
    return 0;
}

int srv_multipart_part(const char *content_type,
                       const char *body,
                       size_t len,
                       const char *name,
                       const char **data,
                       size_t *dlen)
{
    char b[80];
    size_t bn = boundary(content_type ? content_type : "", b, sizeof b);
    const char *end = body + len;
    if (!bn || !body)
        return -1;
    const char *p = find(body, end, b, bn); /* the first delimiter (after any preamble) */
    if (!p || (p != body && (p - body < 2 || memcmp(p - 2, "\r\n", 2) != 0)))
        return -1;
    for (;;) {
        p += bn;
        if (end - p >= 2 && memcmp(p, "--", 2) == 0)
            return 0; /* the close delimiter: no such part */
        const char *h = find(p, end, "\r\n", 2);
        const char *he = h ? find(h, end, "\r\n\r\n", 4) : NULL;
        if (!he)
            return -1;
        const char *c = he + 4;
        /* the part ends at CRLF + delimiter */
        const char *next = c;
        for (;;) {
            next = find(next, end, b, bn);
            if (!next)
                return -1;
            if (next - c >= 2 && memcmp(next - 2, "\r\n", 2) == 0)
                break;
            if (next == c)
                break; /* empty part: delimiter right after the headers' CRLF CRLF */
            next++;
        }
        if (names(h + 2, he + 2, name)) {
            *data = c;
            *dlen = next == c ? 0 : (size_t)(next - 2 - c);
            return 1;
        }
        p = next;
    }
}
