/* api/json_check.h — small checked accessors for cJSON trees (api/ internal helpers).
 *
 * Every getter looks up one member of an object by exact (case-sensitive) name and, when it
 * is missing although required, of the wrong type, or not a finite number, adds one error to
 * rep whose where is the member's JSON Pointer (RFC 6901) and whose detail is a short message
 * ("is required", "must be a number", "must be > 0"). JSON null counts as a wrong type.
 * Pointers are built from the parent's pointer (a NUL-terminated string, "" for the
 * document) and the member's key, escaped per RFC 6901 (~ -> ~0, / -> ~1); pointers longer
 * than API_PTR_MAX - 1 bytes are truncated.
 *
 * Detail convention: an error's detail may be "message" API_DETAIL_SEP "sentence"; the
 * message goes to a problem document's errors[].message and the sentence (one English
 * sentence naming the component) becomes the document's detail when it is the first error
 * (api/problem.c).
 *
 * Numbers with units ("1000 mm"): the server and the CLI convert them to plain numbers before
 * a document reaches these getters; which field has which dimension is api/quantity.c's
 * table. */
#ifndef API_JSON_CHECK_H
#define API_JSON_CHECK_H

#include <stddef.h>

#include <cjson/cJSON.h>

#include "api/limits.h"
#include "api/report.h"

#define API_DETAIL_SEP "\x1f" /* ASCII unit separator, see above */

typedef enum api_need { API_OPTIONAL = 0, API_REQUIRED } api_need;

/* Constraint on a number: any finite value, > 0, or >= 0. */
typedef enum api_sign { API_ANY = 0, API_POSITIVE, API_NONNEG } api_sign;

/* Result of a getter: the member is absent (and optional, or an error was added when
 * required), present and valid (*out set), or present and invalid (an error was added). */
typedef enum api_got { API_GOT_BAD = -1, API_GOT_ABSENT = 0, API_GOT_OK = 1 } api_got;

/* RFC 6901 escaping of one reference token: writes key with ~ as ~0 and / as ~1 into dst
 * (cap bytes incl. NUL, truncated if needed, always NUL-terminated when cap > 0). Returns
 * the length the full escaped token has (as snprintf), so a result >= cap means truncated. */
size_t api_json_pointer_escape(char *dst, size_t cap, const char *key);

/* dst = parent + "/" + escaped key (dst holds API_PTR_MAX bytes; may not alias parent). */
void api_ptr_key(char *dst, const char *parent, const char *key);
/* dst = parent + "/" + decimal i (dst holds API_PTR_MAX bytes; may not alias parent). */
void api_ptr_index(char *dst, const char *parent, size_t i);

/* Add an API_E_SCHEMA error at parent/key (key NULL: at parent itself). Returns
 * API_E_SCHEMA. */
core_code api_json_error(api_report *rep, const char *parent, const char *key, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Check that every member of obj is named in allowed[0..n_allowed) and occurs once;
 * adds "unknown member 'x'" / "duplicate member 'x'" at the member's pointer. Returns the
 * number of errors added. obj must be an object. */
size_t api_json_check_members(const cJSON *obj,
                              const char *ptr,
                              const char *const *allowed,
                              size_t n_allowed,
                              api_report *rep);

/* The value item itself (at pointer ptr) as a finite number obeying sign. */
api_got api_json_number_value(
    const cJSON *item, const char *ptr, api_sign sign, double *out, api_report *rep);

/* Member key of obj (an object at pointer ptr) as a finite number obeying sign. */
api_got api_json_get_number(const cJSON *obj,
                            const char *ptr,
                            const char *key,
                            api_need need,
                            api_sign sign,
                            double *out,
                            api_report *rep);

/* Member key as an integer in [min, max] (a JSON number with no fractional part). */
api_got api_json_get_integer(const cJSON *obj,
                             const char *ptr,
                             const char *key,
                             api_need need,
                             long min,
                             long max,
                             long *out,
                             api_report *rep);

/* Member key as a valid UTF-8 string of at most max_len bytes (0: no limit). *out borrows
 * the tree's storage. */
api_got api_json_get_string(const cJSON *obj,
                            const char *ptr,
                            const char *key,
                            api_need need,
                            size_t max_len,
                            const char **out,
                            api_report *rep);

/* Member key as an object. */
api_got api_json_get_object(const cJSON *obj,
                            const char *ptr,
                            const char *key,
                            api_need need,
                            const cJSON **out,
                            api_report *rep);

/* Member key as an array of at most max_n entries (checked before anything is allocated
 * per entry); *n gets its length. */
api_got api_json_get_array(const cJSON *obj,
                           const char *ptr,
                           const char *key,
                           api_need need,
                           size_t max_n,
                           const cJSON **out,
                           size_t *n,
                           api_report *rep);

/* Parse body (len bytes, need not be NUL-terminated) with cJSON_ParseWithLengthOpts (never
 * the global cJSON_GetErrorPtr, STYLE E3). Anything but whitespace after the value is an
 * error. NULL on failure after adding API_E_SYNTAX "invalid JSON at byte offset N" at ""
 * (cJSON also returns NULL when its malloc fails; that is reported the same way). The
 * caller frees the tree with cJSON_Delete. More than API_MAX_BODY_BYTES: NULL after adding
 * API_E_TOO_LARGE (413) at "", without parsing. */
cJSON *api_json_parse(const char *body, size_t len, api_report *rep);
/* 1 when JSON text holds U+0000 in a string or member name — a raw NUL byte or the escape
 * \u0000, which cJSON keeps and C then cuts the string at (a silently shortened name) — with
 * *pointer (size bytes) the JSON Pointer of the first such string ("" when it cannot be
 * located); else 0. api_json_parse refuses such documents (422 at the pointer). */
int api_json_find_nul(const char *text, size_t len, char *pointer, size_t size);

/* 1 when s (NUL-terminated) is well-formed UTF-8 (no overlongs, surrogates or > U+10FFFF). */
int api_utf8_valid(const char *s);

#endif
