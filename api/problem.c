/* api/problem.c — RFC 9457 problem documents (STYLE E6; docs/API.md "Errors").
 * The text is printed by cJSON and copied into core_malloc memory, so callers free it with
 * api_free like every api/ string, and fault injection covers the copy. */
#include "api/problem.h"

#include <stdio.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "api/json_check.h"
#include "core/mem.h"

int api_http_status(core_code code)
{
    switch (code) {
    case API_E_SYNTAX:
        return 400;
    case API_E_SCHEMA:
    case CORE_E_INVALID:
    case CORE_E_LIMIT:
        return 422;
    case API_E_TOO_LARGE:
        return 413;
    case API_E_MEDIA_TYPE:
        return 415;
    case SRV_E_NOT_FOUND:
        return 404;
    case SRV_E_METHOD:
        return 405;
    case SRV_E_CONFLICT:
        return 409;
    case SRV_E_QUEUE_FULL:
        return 503;
    case SRV_E_UNAUTHORIZED:
        return 401;
    case SRV_E_FORBIDDEN:
        return 403;
    case SRV_E_PRECONDITION:
        return 412;
    case SRV_E_NOT_ACCEPTABLE:
        return 406;
    case SRV_E_RATE_LIMITED:
        return 429;
    default:
        return 500;
    }
}

const char *api_status_title(int status)
{
    switch (status) {
    case 400:
        return "Bad Request";
    case 401:
        return "Unauthorized";
    case 403:
        return "Forbidden";
    case 404:
        return "Not Found";
    case 405:
        return "Method Not Allowed";
    case 406:
        return "Not Acceptable";
    case 408:
        return "Request Timeout";
    case 409:
        return "Conflict";
    case 410:
        return "Gone";
    case 412:
        return "Precondition Failed";
    case 428:
        return "Precondition Required";
    case 413:
        return "Content Too Large";
    case 414:
        return "URI Too Long";
    case 415:
        return "Unsupported Media Type";
    case 422:
        return "Unprocessable Content";
    case 429:
        return "Too Many Requests";
    case 431:
        return "Request Header Fields Too Large";
    case 500:
        return "Internal Server Error";
    case 501:
        return "Not Implemented";
    case 503:
        return "Service Unavailable";
    default:
        return status >= 500 ? "Internal Server Error" : "Bad Request";
    }
}

/* Copy src into dst (cap bytes) as one line of valid UTF-8: control characters (newlines
 * included, STYLE E6) become spaces, bytes of broken UTF-8 sequences (e.g. cut by an earlier
 * truncation) become '?', so cJSON never prints invalid JSON text. */
static void sanitize(char *dst, size_t cap, const char *src, size_t src_len)
{
    size_t o = 0;
    size_t i = 0;
    const unsigned char *s = (const unsigned char *)src;
    while (i < src_len && s[i] && o + 1 < cap) {
        unsigned c = s[i];
        size_t k = c < 0x80             ? 0
                   : (c & 0xe0) == 0xc0 ? 1
                   : (c & 0xf0) == 0xe0 ? 2
                   : (c & 0xf8) == 0xf0 ? 3
                                        : 9;
        if (k == 0) {
            dst[o++] = (c < 0x20 || c == 0x7f) ? ' ' : (char)c;
            i++;
            continue;
        }
        char seq[5] = {0};
        int ok = k <= 3 && o + k + 1 < cap;
        for (size_t j = 0; ok && j <= k; j++) {
            if (i + j >= src_len || (j > 0 && (s[i + j] & 0xc0) != 0x80))
                ok = 0;
            else
                seq[j] = (char)s[i + j];
        }
        if (ok && api_utf8_valid(seq)) {
            memcpy(dst + o, seq, k + 1);
            o += k + 1;
            i += k + 1;
        } else {
            dst[o++] = '?';
            i++;
        }
    }
    dst[o] = '\0';
}

/* Split an error's detail into its message and optional sentence (API_DETAIL_SEP). */
static void split_detail(const core_err *e, char *msg, size_t msg_cap, char *sent, size_t sent_cap)
{
    const char *sep = strstr(e->detail, API_DETAIL_SEP);
    size_t n = sep ? (size_t)(sep - e->detail) : strlen(e->detail);
    sanitize(msg, msg_cap, e->detail, n);
    if (sep)
        sanitize(sent, sent_cap, sep + 1, strlen(sep + 1));
    else
        sent[0] = '\0';
}

char *api_problem_json(
    int status, core_code code, const char *detail, const char *instance, const api_report *rep)
{
    char *out = NULL;
    cJSON *doc = cJSON_CreateObject();
    char text[512];
    char line[400];
    char msg[256];
    char sent[256];
    if (!doc)
        goto exit;
    size_t n_err = rep ? rep->n : 0;
    if (n_err > API_MAX_ERRORS)
        n_err = API_MAX_ERRORS;
    int derived = 0; /* detail taken from the first error: mention the others */

    if (detail) {
        sanitize(line, sizeof line, detail, strlen(detail));
    } else if (status >= 500 && status != 503) {
        /* The real text of an internal error goes to the log only (E6). */
        snprintf(line, sizeof line, "internal error; the server log has the details");
    } else if (n_err > 0) {
        derived = 1;
        split_detail(&rep->errors[0], msg, sizeof msg, sent, sizeof sent);
        if (sent[0])
            snprintf(line, sizeof line, "%s", sent);
        else if (rep->errors[0].where[0])
            snprintf(line, sizeof line, "%s: %s", rep->errors[0].where, msg);
        else
            snprintf(line, sizeof line, "%s", msg);
    } else {
        snprintf(line, sizeof line, "%s", api_status_title(status));
    }
    size_t dropped = rep ? rep->n_dropped : 0;
    size_t more = n_err + dropped > 0 ? n_err + dropped - 1 : 0;
    if (derived && more > 0 && dropped > 0)
        snprintf(text, sizeof text, "%s (and %zu more errors, %zu of them not listed)", line, more,
                 dropped);
    else if (derived && more > 0)
        snprintf(text, sizeof text, "%s (and %zu more %s)", line, more,
                 more == 1 ? "error" : "errors");
    else if (dropped > 0)
        snprintf(text, sizeof text, "%s (%zu further errors not listed)", line, dropped);
    else
        snprintf(text, sizeof text, "%s", line);
    sanitize(line, sizeof line, text, strlen(text));

    if (!cJSON_AddStringToObject(doc, "type", "about:blank") ||
        !cJSON_AddStringToObject(doc, "title", api_status_title(status)) ||
        !cJSON_AddNumberToObject(doc, "status", status) ||
        !cJSON_AddStringToObject(doc, "detail", line))
        goto exit;
    if (instance) {
        sanitize(text, sizeof text, instance, strlen(instance));
        if (!cJSON_AddStringToObject(doc, "instance", text))
            goto exit;
    }
    if (!cJSON_AddStringToObject(doc, "code", core_code_name(code)))
        goto exit;
    if (n_err > 0) {
        cJSON *arr = cJSON_AddArrayToObject(doc, "errors");
        if (!arr)
            goto exit;
        for (size_t i = 0; i < n_err; i++) {
            cJSON *item = cJSON_CreateObject();
            if (!item)
                goto exit;
            if (!cJSON_AddItemToArray(arr, item)) {
                cJSON_Delete(item); /* AddItemToArray takes ownership only on success (O2) */
                goto exit;
            }
            split_detail(&rep->errors[i], msg, sizeof msg, sent, sizeof sent);
            sanitize(text, sizeof text, rep->errors[i].where, strlen(rep->errors[i].where));
            if (!cJSON_AddStringToObject(item, "pointer", text) ||
                !cJSON_AddStringToObject(item, "message", msg))
                goto exit;
        }
    }
    char *printed = cJSON_PrintUnformatted(doc);
    if (!printed)
        goto exit;
    size_t len = strlen(printed);
    out = core_malloc(len + 1);
    if (out)
        memcpy(out, printed, len + 1);
    cJSON_free(printed);
exit:
    cJSON_Delete(doc);
    return out;
}
