/* api/buf.c — capped growing text buffer (see api/buf.h). */
#include "api/buf.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/mem.h"

void api_buf_init(api_buf *b, size_t max)
{
    b->data = NULL;
    b->len = 0;
    b->cap = 0;
    b->max = max ? max : 1;
    b->code = CORE_OK;
}

void api_buf_fini(api_buf *b)
{
    if (!b)
        return;
    core_free(b->data);
    b->data = NULL;
    b->len = b->cap = 0;
}

/* Make room for n more bytes plus the NUL. Returns 0 when the buffer is (now) failed. */
static int reserve(api_buf *b, size_t n)
{
    if (b->code != CORE_OK)
        return 0;
    if (n > b->max || b->len > b->max - n) {
        b->code = CORE_E_LIMIT;
        return 0;
    }
    size_t need = b->len + n + 1;
    if (need <= b->cap)
        return 1;
    /* Geometric growth (amortised O(1) appends), never beyond the cap plus its NUL. */
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < need)
        cap = cap > (b->max + 1) / 2 ? b->max + 1 : cap * 2;
    char *p = core_realloc(b->data, cap);
    if (!p) {
        b->code = CORE_E_NOMEM;
        return 0;
    }
    b->data = p;
    b->cap = cap;
    return 1;
}

void api_buf_append(api_buf *b, const char *s, size_t n)
{
    if (!reserve(b, n))
        return;
    if (n)
        memcpy(b->data + b->len, s, n);
    b->len += n;
    b->data[b->len] = '\0';
}

void api_buf_puts(api_buf *b, const char *s)
{
    api_buf_append(b, s, strlen(s));
}

void api_buf_printf(api_buf *b, const char *fmt, ...)
{
    if (b->code != CORE_OK)
        return;
    char small[256];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0) {
        b->code = CORE_E_INTERNAL;
        return;
    }
    if ((size_t)n < sizeof small) {
        api_buf_append(b, small, (size_t)n);
        return;
    }
    /* Long output: format straight into the buffer. */
    if (!reserve(b, (size_t)n))
        return;
    va_start(ap, fmt);
    vsnprintf(b->data + b->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)n;
}

void api_buf_num(api_buf *b, double v)
{
    if (!isfinite(v)) {
        if (b->code == CORE_OK)
            b->code = CORE_E_INTERNAL;
        return;
    }
    if (v == 0) /* also -0: "-0" in a coordinate is legal but noisy */
        v = 0;
    api_buf_printf(b, "%.6g", v);
}

void api_buf_exact(api_buf *b, double v)
{
    if (!isfinite(v)) {
        if (b->code == CORE_OK)
            b->code = CORE_E_INTERNAL;
        return;
    }
    char s[40];
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(s, sizeof s, "%.*g", prec, v);
        if (prec == 17 || strtod(s, NULL) == v)
            break;
    }
    api_buf_puts(b, s);
}

/* Length of the valid UTF-8 sequence at s (1..4), or 0 when the bytes there are not one
 * (overlong forms, surrogates and code points above U+10FFFF are invalid). */
static size_t utf8_len(const unsigned char *s)
{
    unsigned c = s[0];
    size_t n;
    unsigned cp;
    if (c < 0x80)
        return 1;
    if (c >= 0xC2 && c <= 0xDF) {
        n = 2;
        cp = c & 0x1F;
    } else if (c >= 0xE0 && c <= 0xEF) {
        n = 3;
        cp = c & 0x0F;
    } else if (c >= 0xF0 && c <= 0xF4) {
        n = 4;
        cp = c & 0x07;
    } else {
        return 0;
    }
    for (size_t i = 1; i < n; i++) {
        if ((s[i] & 0xC0) != 0x80)
            return 0; /* also stops at the NUL */
        cp = (cp << 6) | (s[i] & 0x3F);
    }
    if ((n == 3 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
        (n == 4 && (cp < 0x10000 || cp > 0x10FFFF)))
        return 0;
    return n;
}

void api_buf_xml(api_buf *b, const char *s)
{
    if (!s)
        return;
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        /* Copy the longest run that needs no escaping in one append. */
        const unsigned char *run = p;
        size_t n;
        while (*p && *p != '&' && *p != '<' && *p != '>' && *p != '"' && *p != '\'' &&
               (*p >= 0x20 || *p == '\t' || *p == '\n') && (n = utf8_len(p)) > 0)
            p += n;
        api_buf_append(b, (const char *)run, (size_t)(p - run));
        if (!*p)
            break;
        switch (*p) {
        case '&':
            api_buf_puts(b, "&amp;");
            break;
        case '<':
            api_buf_puts(b, "&lt;");
            break;
        case '>':
            api_buf_puts(b, "&gt;");
            break;
        case '"':
            api_buf_puts(b, "&quot;");
            break;
        case '\'':
            api_buf_puts(b, "&apos;");
            break;
        default: /* a control character or an invalid UTF-8 byte */
            api_buf_puts(b, "\xEF\xBF\xBD");
            break;
        }
        p++;
    }
}

void api_buf_csv(api_buf *b, const char *s)
{
    if (!s)
        return;
    /* OWASP "CSV Injection": a spreadsheet runs a cell that starts with = + - @ (or tab/CR,
     * which some strip first) as a formula; a leading ' makes it text, and the quotes keep
     * the ' inside the field */
    int formula = strchr("=+-@\t\r", s[0]) != NULL && s[0] != '\0';
    if (!formula && !strpbrk(s, ",\"\r\n")) {
        api_buf_puts(b, s);
        return;
    }
    api_buf_puts(b, formula ? "\"'" : "\"");
    for (const char *p = s; *p; p++) {
        if (*p == '"')
            api_buf_puts(b, "\"\"");
        else
            api_buf_append(b, p, 1);
    }
    api_buf_puts(b, "\"");
}

core_code api_buf_take(api_buf *b, char **out, const char *where, core_err *err)
{
    *out = NULL;
    if (b->code == CORE_OK && !b->data)
        api_buf_append(b, "", 0); /* an empty document is still a string */
    if (b->code != CORE_OK) {
        core_code code = b->code;
        api_buf_fini(b);
        b->code = code;
        if (code == CORE_E_LIMIT)
            return core_err_set(err, code, where, "the document would exceed %zu bytes", b->max);
        if (code == CORE_E_NOMEM)
            return core_err_set(err, code, where, "out of memory while writing the document");
        return core_err_set(err, code, where, "internal error while writing the document");
    }
    *out = b->data;
    b->data = NULL;
    b->len = b->cap = 0;
    return CORE_OK;
}
