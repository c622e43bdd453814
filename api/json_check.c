/* api/json_check.c — checked cJSON accessors with JSON Pointers (see api/json_check.h). */
#include "api/json_check.h"

#include "api/limits.h"
#include "core/mem.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

size_t api_json_pointer_escape(char *dst, size_t cap, const char *key)
{
    size_t n = 0;
    for (const char *p = key ? key : ""; *p; p++) {
        const char *rep = NULL;
        if (*p == '~')
            rep = "~0";
        else if (*p == '/')
            rep = "~1";
        size_t k = rep ? 2 : 1;
        /* Never split an escape: a truncated "~" would be an invalid pointer. */
        if (cap > 0 && n + k < cap) {
            if (rep)
                memcpy(dst + n, rep, 2);
            else
                dst[n] = *p;
        } else if (cap > 0 && n < cap) {
            cap = n + 1; /* stop writing; keep counting */
        }
        n += k;
    }
    if (cap > 0)
        dst[n < cap ? n : cap - 1] = '\0';
    return n;
}

void api_ptr_key(char *dst, const char *parent, const char *key)
{
    int n = snprintf(dst, API_PTR_MAX, "%s/", parent ? parent : "");
    if (n < 0 || (size_t)n >= API_PTR_MAX)
        return;
    api_json_pointer_escape(dst + n, API_PTR_MAX - (size_t)n, key);
}

void api_ptr_index(char *dst, const char *parent, size_t i)
{
    snprintf(dst, API_PTR_MAX, "%s/%zu", parent ? parent : "", i);
}

core_code api_json_error(api_report *rep, const char *parent, const char *key, const char *fmt, ...)
{
    char ptr[API_PTR_MAX];
    if (key)
        api_ptr_key(ptr, parent, key);
    else
        snprintf(ptr, sizeof ptr, "%s", parent ? parent : "");
    char msg[sizeof(((core_err *)0)->detail)];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return api_report_add(rep, API_E_SCHEMA, ptr, "%s", msg);
}

size_t api_json_check_members(const cJSON *obj,
                              const char *ptr,
                              const char *const *allowed,
                              size_t n_allowed,
                              api_report *rep)
{
    /* One counter per allowed name keeps this linear in the member count, whatever a client
     * sends (an object of a million duplicate keys fits in a body). */
    unsigned char seen[64] = {0};
    size_t n_err = 0;
    if (n_allowed > sizeof seen)
        n_allowed = sizeof seen;
    for (const cJSON *m = obj ? obj->child : NULL; m; m = m->next) {
        const char *key = m->string ? m->string : "";
        size_t j = 0;
        while (j < n_allowed && strcmp(allowed[j], key) != 0)
            j++;
        if (j == n_allowed) {
            api_json_error(rep, ptr, key, "unknown member '%.80s'", key);
            n_err++;
        } else if (seen[j]++) {
            seen[j] = 2; /* saturate */
            api_json_error(rep, ptr, key, "duplicate member '%s'", key);
            n_err++;
        }
    }
    return n_err;
}

api_got api_json_number_value(
    const cJSON *item, const char *ptr, api_sign sign, double *out, api_report *rep)
{
    if (!cJSON_IsNumber(item)) {
        api_json_error(rep, ptr, NULL, "must be a number");
        return API_GOT_BAD;
    }
    double v = item->valuedouble;
    if (!isfinite(v)) {
        api_json_error(rep, ptr, NULL, "must be a finite number");
        return API_GOT_BAD;
    }
    if (sign == API_POSITIVE && !(v > 0)) {
        api_json_error(rep, ptr, NULL, "must be > 0 (got %g)", v);
        return API_GOT_BAD;
    }
    if (sign == API_NONNEG && !(v >= 0)) {
        api_json_error(rep, ptr, NULL, "must be >= 0 (got %g)", v);
        return API_GOT_BAD;
    }
    *out = v;
    return API_GOT_OK;
}

/* The member, or NULL after adding "is required" when need says so. */
static const cJSON *
member(const cJSON *obj, const char *ptr, const char *key, api_need need, api_report *rep)
{
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (!m && need == API_REQUIRED)
        api_json_error(rep, ptr, key, "is required");
    return m;
}

api_got api_json_get_number(const cJSON *obj,
                            const char *ptr,
                            const char *key,
                            api_need need,
                            api_sign sign,
                            double *out,
                            api_report *rep)
{
    const cJSON *m = member(obj, ptr, key, need, rep);
    if (!m)
        return API_GOT_ABSENT;
    char p[API_PTR_MAX];
    api_ptr_key(p, ptr, key);
    return api_json_number_value(m, p, sign, out, rep);
}

api_got api_json_get_integer(const cJSON *obj,
                             const char *ptr,
                             const char *key,
                             api_need need,
                             long min,
                             long max,
                             long *out,
                             api_report *rep)
{
    const cJSON *m = member(obj, ptr, key, need, rep);
    if (!m)
        return API_GOT_ABSENT;
    char p[API_PTR_MAX];
    api_ptr_key(p, ptr, key);
    double v;
    if (api_json_number_value(m, p, API_ANY, &v, rep) != API_GOT_OK)
        return API_GOT_BAD;
    if (v != floor(v)) {
        api_json_error(rep, p, NULL, "must be an integer (got %g)", v);
        return API_GOT_BAD;
    }
    /* Compare as doubles: v may lie far outside long's range. */
    if (v < (double)min || v > (double)max) {
        api_json_error(rep, p, NULL, "must be an integer in [%ld, %ld] (got %g)", min, max, v);
        return API_GOT_BAD;
    }
    *out = (long)v;
    return API_GOT_OK;
}

api_got api_json_get_string(const cJSON *obj,
                            const char *ptr,
                            const char *key,
                            api_need need,
                            size_t max_len,
                            const char **out,
                            api_report *rep)
{
    const cJSON *m = member(obj, ptr, key, need, rep);
    if (!m)
        return API_GOT_ABSENT;
    if (!cJSON_IsString(m) || !m->valuestring) {
        api_json_error(rep, ptr, key, "must be a string");
        return API_GOT_BAD;
    }
    if (!api_utf8_valid(m->valuestring)) {
        api_json_error(rep, ptr, key, "must be valid UTF-8");
        return API_GOT_BAD;
    }
    size_t len = strlen(m->valuestring);
    if (max_len > 0 && len > max_len) {
        api_json_error(rep, ptr, key, "must be at most %zu bytes long (got %zu)", max_len, len);
        return API_GOT_BAD;
    }
    *out = m->valuestring;
    return API_GOT_OK;
}

api_got api_json_get_object(const cJSON *obj,
                            const char *ptr,
                            const char *key,
                            api_need need,
                            const cJSON **out,
                            api_report *rep)
{
    const cJSON *m = member(obj, ptr, key, need, rep);
    if (!m)
        return API_GOT_ABSENT;
    if (!cJSON_IsObject(m)) {
        api_json_error(rep, ptr, key, "must be an object");
        return API_GOT_BAD;
    }
    *out = m;
    return API_GOT_OK;
}

api_got api_json_get_array(const cJSON *obj,
                           const char *ptr,
                           const char *key,
                           api_need need,
                           size_t max_n,
                           const cJSON **out,
                           size_t *n,
                           api_report *rep)
{
    const cJSON *m = member(obj, ptr, key, need, rep);
    if (!m)
        return API_GOT_ABSENT;
    if (!cJSON_IsArray(m)) {
        api_json_error(rep, ptr, key, "must be an array");
        return API_GOT_BAD;
    }
    size_t count = 0;
    for (const cJSON *e = m->child; e; e = e->next)
        count++;
    if (count > max_n) {
        api_json_error(rep, ptr, key, "must have at most %zu entries (got %zu)", max_n, count);
        return API_GOT_BAD;
    }
    *out = m;
    *n = count;
    return API_GOT_OK;
}

int api_utf8_valid(const char *s)
{
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        unsigned c = *p;
        size_t k;
        unsigned long cp;
        if (c < 0x80) {
            p++;
            continue;
        } else if ((c & 0xe0) == 0xc0) {
            k = 1;
            cp = c & 0x1f;
        } else if ((c & 0xf0) == 0xe0) {
            k = 2;
            cp = c & 0x0f;
        } else if ((c & 0xf8) == 0xf0) {
            k = 3;
            cp = c & 0x07;
        } else {
            return 0;
        }
        for (size_t i = 1; i <= k; i++) {
            if ((p[i] & 0xc0) != 0x80)
                return 0; /* also stops at the NUL */
            cp = (cp << 6) | (p[i] & 0x3f);
        }
        static const unsigned long min_cp[4] = {0, 0x80, 0x800, 0x10000};
        if (cp < min_cp[k] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
            return 0;
        p += k + 1;
    }
    return 1;
}

/* ---- U+0000 in strings ------------------------------------------------------------------ */

#define NUL_MARK "\xEF\xBF\xBF" /* U+FFFF, what the marked places parse to */

/* Append one JSON Pointer token (RFC 6901: ~ as ~0, / as ~1) to p. */
static void ptr_token(char *p, size_t size, const char *tok)
{
    size_t n = strlen(p);
    if (n + 1 < size)
        p[n++] = '/';
    for (; *tok && n + 2 < size; tok++) {
        if (*tok == '~' || *tok == '/') {
            p[n++] = '~';
            p[n++] = *tok == '~' ? '0' : '1';
        } else {
            p[n++] = *tok;
        }
    }
    p[n < size ? n : size - 1] = '\0';
}

/* Depth-first: 1 when item (at pointer p) or a descendant holds the mark; p extended. */
static int find_mark(const cJSON *item, char *p, size_t size)
{
    size_t keep = strlen(p);
    if (cJSON_IsString(item) && strstr(item->valuestring, NUL_MARK))
        return 1;
    int i = 0;
    for (const cJSON *c = item->child; c; c = c->next, i++) {
        char idx[24];
        if (cJSON_IsObject(item)) {
            ptr_token(p, size, c->string ? c->string : "");
            if (c->string && strstr(c->string, NUL_MARK))
                return 1;
        } else {
            snprintf(idx, sizeof idx, "%d", i);
            ptr_token(p, size, idx);
        }
        if (find_mark(c, p, size))
            return 1;
        p[keep] = '\0';
    }
    return 0;
}

int api_json_find_nul(const char *text, size_t len, char *pointer, size_t size)
{
    size_t raw = 0;
    int found = 0;
    pointer[0] = '\0';
    for (size_t i = 0; i < len; i++) {
        if (text[i] == '\0') {
            raw++;
            found = 1;
        } else if (text[i] == '\\' && i + 1 < len) {
            found |= i + 5 < len && text[i + 1] == 'u' && memcmp(text + i + 2, "0000", 4) == 0;
            i++; /* the escaped character never starts another escape */
        }
    }
    if (!found)
        return 0;
    /* the same text with every U+0000 made U+FFFF, parsed to find where it sits */
    char *copy = core_malloc(len + 2 * raw + 1);
    if (!copy)
        return 1; /* refused at the document */
    size_t o = 0;
    for (size_t i = 0; i < len; i++) {
        if (text[i] == '\0') {
            memcpy(copy + o, NUL_MARK, 3);
            o += 3;
        } else if (text[i] == '\\' && i + 1 < len) {
            int esc = i + 5 < len && text[i + 1] == 'u' && memcmp(text + i + 2, "0000", 4) == 0;
            memcpy(copy + o, esc ? "\\uffff" : text + i, esc ? 6 : 2);
            o += esc ? 6 : 2;
            i += esc ? 5 : 1;
        } else {
            copy[o++] = text[i];
        }
    }
    copy[o] = '\0';
    cJSON *doc = cJSON_ParseWithLengthOpts(copy, o, NULL, 0);
    if (doc && !find_mark(doc, pointer, size))
        pointer[0] = '\0';
    cJSON_Delete(doc);
    core_free(copy);
    return 1;
}

cJSON *api_json_parse(const char *body, size_t len, api_report *rep)
{
    const char *end = NULL;
    cJSON *root = NULL;
    if (len > API_MAX_BODY_BYTES) {
        api_report_add(rep, API_E_TOO_LARGE, "",
                       "the document has %zu bytes; at most %u are accepted", len,
                       API_MAX_BODY_BYTES);
        return NULL;
    }
    if (body && len > 0)
        root = cJSON_ParseWithLengthOpts(body, len, &end, 0);
    if (!root) {
        size_t off = end && end >= body ? (size_t)(end - body) : 0;
        api_report_add(rep, API_E_SYNTAX, "", "invalid JSON at byte offset %zu", off);
        return NULL;
    }
    /* cJSON stops right after the first value: only JSON whitespace (RFC 8259) may follow */
    while (end < body + len && (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r'))
        end++;
    if (end != body + len) {
        api_report_add(rep, API_E_SYNTAX, "",
                       "invalid JSON at byte offset %zu (data after the document)",
                       (size_t)(end - body));
        cJSON_Delete(root);
        return NULL;
    }
    char where[API_PTR_MAX];
    if (api_json_find_nul(body, len, where, sizeof where)) {
        api_report_add(rep, API_E_SCHEMA, where,
                       "must not contain U+0000 (\\u0000): it would cut the text short");
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}
