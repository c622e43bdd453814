/* api/buf.h — a capped, growing text buffer for the documents api/ writes (SVG, CSV), like
 * curl's dynbuf with its `toobig` limit (STYLE O6, S1).
 *
 * Errors are sticky: the first failed append (CORE_E_NOMEM, or CORE_E_LIMIT when the text
 * would exceed the cap) is recorded in `code` and every later append is a no-op, so writers
 * emit a whole document and check once at the end (api_buf_take). Caller's storage; the text
 * is heap memory from core_malloc. */
#ifndef API_BUF_H
#define API_BUF_H

#include <stddef.h>

#include "core/err.h"

/* Cap of a rendered SVG or CSV document: 16 MiB of text (a Campbell CSV of 10^4 speeds x 64
 * modes at ~60 bytes per cell is ~40 MB and is refused; typical documents are < 1 MiB). */
#define API_BUF_MAX_DOC ((size_t)16 << 20)

typedef struct api_buf {
    char *data;     /* NUL-terminated text once anything was appended; NULL before */
    size_t len;     /* bytes of text, without the NUL */
    size_t cap;     /* bytes allocated */
    size_t max;     /* hard cap on len */
    core_code code; /* CORE_OK, or the first failure (sticky) */
} api_buf;

/* Empty buffer whose text may grow to max bytes (max >= 1). No allocation yet. */
void api_buf_init(api_buf *b, size_t max);
/* Frees the text (unless taken). b may be NULL. */
void api_buf_fini(api_buf *b);

/* Append n bytes of s verbatim. */
void api_buf_append(api_buf *b, const char *s, size_t n);
/* Append the NUL-terminated s verbatim. */
void api_buf_puts(api_buf *b, const char *s);
/* Append formatted text (vsnprintf semantics; the C locale's "." decimal point, STYLE T2). */
void api_buf_printf(api_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Append a number as SVG wants it: %.6g; -0 is written as 0. v must be finite (a non-finite
 * value is an api bug: the buffer fails with CORE_E_INTERNAL). */
void api_buf_num(api_buf *b, double v);
/* Append a double so it reads back bit-identically (the shortest of %.15g, %.16g, %.17g that
 * round-trips), for CSV. v must be finite (else CORE_E_INTERNAL). */
void api_buf_exact(api_buf *b, double v);
/* Append user text s for XML character data or an attribute value: & < > " ' escaped,
 * control characters other than tab/newline and invalid UTF-8 sequences replaced by U+FFFD
 * (so the document stays well-formed whatever the input). s NULL appends nothing. */
void api_buf_xml(api_buf *b, const char *s);
/* Append text s as one CSV field (RFC 4180): quoted when it contains , " CR or LF (quotes
 * doubled), else verbatim; a field starting with = + - @ tab or CR is written as "'..." so a
 * spreadsheet shows it as text instead of running it (OWASP CSV injection). Every CSV writer
 * puts user text through here, numbers through api_buf_exact. s NULL appends an empty field. */
void api_buf_csv(api_buf *b, const char *s);

/* Hand the text over. CORE_OK: *out is the NUL-terminated text (an empty string when nothing
 * was appended), caller frees with api_free; b is left empty. Else *out is NULL, err says
 * why (where = `where`), and the text is freed. */
core_code api_buf_take(api_buf *b, char **out, const char *where, core_err *err);

#endif
